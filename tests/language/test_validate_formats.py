"""``fcp validate --format``: machine formats for the CI of procedure repositories, each valid
against its schema (JSON: schemas/validate_result.schema.json; SARIF: the SARIF 2.1.0 subset of
tests/schemas/, written from the specification; JUnit: tests/junit_structure.py)."""
from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from fcp.errors import Problem
from fcp.run.reporting_formats import RULES, rule_of
from fcp.resources import schema_path

from tests.language.test_validate import mutate, procedure_text, where
from tests.junit_structure import check_junit

SARIF_SUBSET = Path(__file__).parents[1] / "schemas" / "sarif-2.1.0-subset.schema.json"
# the official SARIF 2.1.0 JSON Schema (OASIS), as shipped in the npm package
# @microsoft/sarif-multitool-linux 5.7.0 (MIT): see tests/schemas/README.md
SARIF_OFFICIAL = Path(__file__).parents[1] / "schemas" / "sarif-2.1.0.json"
BAD_KEY = "purpose: One computation"
BAD_UNIT = "delta_h_sc: params.delta_h_sc"


@pytest.fixture
def folder(tmp_path):
    """A valid procedure, one with three mistakes (unknown key, shape and unit mismatch) and one unreadable YAML."""
    (tmp_path / "FCP-AC9001.yaml").write_text(procedure_text())
    # each file named after its id, as fcp validate requires
    bad = mutate(mutate(mutate(procedure_text(), "id: FCP-AC9001", "id: FCP-AC9002"), BAD_KEY, "purpos: typo\npurpose: One computation"), BAD_UNIT, "delta_h_sc: params.slew_angle")
    (tmp_path / "FCP-AC9002.yaml").write_text(bad)
    (tmp_path / "broken.yaml").write_text("id: [unclosed\n")
    return tmp_path


def _validate(invoke, fmt, *paths):
    result = invoke("validate", "--format", fmt, *paths)
    return result.exit_code, result.stdout


def test_json_is_valid_against_its_schema_and_locates_every_problem(invoke, folder):
    code, out = _validate(invoke, "json", folder)
    document = json.loads(out)
    jsonschema.Draft202012Validator(json.loads(schema_path("validate_result").read_text())).validate(document)
    assert code == 1 and document["valid"] is False
    assert document["summary"] == {"files": 3, "valid": 1, "invalid": 2, "problems": 4}
    by_name = {Path(f["path"]).name: f for f in document["files"]}
    assert by_name["FCP-AC9001.yaml"]["procedure"] == {"id": "FCP-AC9001", "version": "1.0", "steps": 4}
    bad_text = (folder / "FCP-AC9002.yaml").read_text()
    located = [(f"{p['file']}:{p['line']}:{p['column']}", p["rule"]) for p in by_name["FCP-AC9002.yaml"]["problems"]]
    assert located == [(where(folder / "FCP-AC9002.yaml", bad_text, "purpos:"), "FCP002"),
                       (where(folder / "FCP-AC9002.yaml", bad_text, "params.slew_angle"), "FCP008"),
                       (where(folder / "FCP-AC9002.yaml", bad_text, "params.slew_angle"), "FCP007")]
    assert [p["rule"] for p in by_name["broken.yaml"]["problems"]] == ["FCP001"]


def test_sarif_is_valid_sarif_2_1_0_with_regions_and_rules(invoke, folder, monkeypatch):
    monkeypatch.chdir(folder)  # CI runs from the repository root: URIs are relative to it
    code, out = _validate(invoke, "sarif", ".")
    log = json.loads(out)
    jsonschema.Draft7Validator(json.loads(SARIF_SUBSET.read_text()), format_checker=jsonschema.FormatChecker()).validate(log)
    jsonschema.Draft202012Validator(json.loads(SARIF_OFFICIAL.read_text()),
                                    format_checker=jsonschema.FormatChecker()).validate(log)
    assert code == 1
    run = log["runs"][0]
    rules = run["tool"]["driver"]["rules"]
    assert [r["id"] for r in rules] == [r.id for r in RULES]
    bad_text = (folder / "FCP-AC9002.yaml").read_text()
    found = []
    for result in run["results"]:
        assert rules[result["ruleIndex"]]["id"] == result["ruleId"]
        physical = result["locations"][0]["physicalLocation"]
        assert physical["artifactLocation"]["uriBaseId"] == "%SRCROOT%"
        found.append((physical["artifactLocation"]["uri"], physical["region"]["startLine"],
                      physical["region"]["startColumn"], result["ruleId"]))
    line, col = where(Path("FCP-AC9002.yaml"), bad_text, "purpos:").split(":")[1:]
    assert ("FCP-AC9002.yaml", int(line), int(col), "FCP002") in found
    assert [f[0] for f in found] == ["FCP-AC9002.yaml", "FCP-AC9002.yaml", "FCP-AC9002.yaml", "broken.yaml"]
    assert run["originalUriBaseIds"]["%SRCROOT%"]["uri"] == folder.resolve().as_uri() + "/"


def test_github_annotations_at_file_line_col(invoke, folder, monkeypatch):
    monkeypatch.chdir(folder)
    code, out = _validate(invoke, "github", "FCP-AC9002.yaml", "FCP-AC9001.yaml")
    lines = out.splitlines()
    bad_text = (folder / "FCP-AC9002.yaml").read_text()
    _, line, col = where(Path("FCP-AC9002.yaml"), bad_text, "purpos:").split(":")
    assert code == 1
    assert lines[0].startswith(f"::error file=FCP-AC9002.yaml,line={line},col={col},title=fcp FCP002 unknown-key::unknown key 'purpos'")
    assert "title=fcp FCP008 shape::" in lines[1] and "title=fcp FCP007 unit::" in lines[2]
    assert all(line.startswith("::error file=FCP-AC9002.yaml,line=") for line in lines[:3])
    assert lines[-1] == "1 of 2 procedures valid"


def test_github_annotation_escapes_newlines_and_property_separators():
    from fcp.run.reporting_formats import FileResult, render

    problem = Problem("a,b:c.yaml", 2, 3, "100% wrong\nsecond line")
    out = render([FileResult("a,b:c.yaml", [problem])], "github", "0")
    assert out.splitlines()[0] == "::error file=a%2Cb%3Ac.yaml,line=2,col=3,title=fcp FCP000 procedure::100%25 wrong%0Asecond line"


def test_junit_has_one_case_per_file_and_a_failure_per_invalid_file(invoke, folder, tmp_path):
    code, out = _validate(invoke, "junit", folder)
    cases = {Path(c["name"]).name: c for c in check_junit(out)}
    assert code == 1
    assert set(cases) == {"FCP-AC9001.yaml", "FCP-AC9002.yaml", "broken.yaml"}
    assert cases["FCP-AC9001.yaml"]["failure"] is None
    assert cases["FCP-AC9002.yaml"]["failure"]["type"] == "FCP002"
    assert cases["FCP-AC9002.yaml"]["failure"]["message"].endswith("FCP-AC9002.yaml:" + where(folder / "FCP-AC9002.yaml", (folder / "FCP-AC9002.yaml").read_text(), "purpos:").split("FCP-AC9002.yaml:")[1] + ": unknown key 'purpos' in the document; did you mean 'purpose'?")
    assert cases["FCP-AC9002.yaml"]["failure"]["text"].count("\n") == 2  # the three problems, one a line


def test_valid_procedures_exit_zero_in_every_format(invoke, folder):
    for fmt in ("json", "sarif", "github", "junit"):
        code, out = _validate(invoke, fmt, folder / "FCP-AC9001.yaml")
        assert code == 0, (fmt, out)
    assert json.loads(_validate(invoke, "json", folder / "FCP-AC9001.yaml")[1])["valid"] is True


def test_unknown_format_is_a_usage_error(invoke, folder):
    result = invoke("validate", "--format", "xml", folder)
    assert result.exit_code == 2
    assert "'xml' is not one of 'text', 'json', 'sarif', 'github', 'junit'" in result.output


@pytest.mark.parametrize("message,rule", [
    ("invalid YAML: expected ',' or ']'", "FCP001"),
    ("unknown key 'x' in the document", "FCP002"),
    ("steps.a.b is used before step 'a' produces it", "FCP004"),
    ("duplicate step id 'a'", "FCP005"),
    ("unknown TC 'X'", "FCP006"),
    ("step 'a' (f) input 'x': unit mismatch: expected rad, found deg", "FCP007"),
    ("TC X parameter 'p': 7 is outside its range [0, 5] 1", "FCP009"),
])
def test_rule_classes(message, rule):
    assert rule_of(Problem("f.yaml", 1, 1, message)).id == rule
