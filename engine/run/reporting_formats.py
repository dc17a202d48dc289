"""``fcp validate --format``: the problems of a validation as text, JSON, SARIF, GitHub annotations or JUnit.

Text is for people (``file:line:col: message``). The machine formats are for the CI of procedure
repositories: SARIF 2.1.0 for code scanning, GitHub workflow commands (annotations on the diff at
file:line:col), JUnit XML (GitLab, Jenkins: one test case per procedure file) and JSON
(schemas/validate_result.schema.json). Each problem gets a rule id naming its class (the table
RULES below), so that code scanning groups them and a repository can filter them.
"""
from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from fcp.errors import Problem

FORMATS = ("text", "json", "sarif", "github", "junit")
SARIF_SCHEMA_URI = "https://json.schemastore.org/sarif-2.1.0.json"


@dataclass(frozen=True)
class Rule:
    id: str
    name: str
    description: str
    pattern: re.Pattern


def _rule(rule_id: str, name: str, description: str, pattern: str) -> Rule:
    return Rule(rule_id, name, description, re.compile(pattern))


# Classes of problems, the first whose pattern matches the message wins (so the specific classes
# come before the general ones). The messages are written by the validator for people; the class
# is read from them here so that the validator keeps one message per mistake and no second code.
RULES = (
    _rule("FCP001", "yaml-syntax", "The file is not readable YAML (syntax, encoding, duplicate key, unreadable file).",
          r"invalid YAML|not UTF-8|file not found|cannot read|expected a YAML file|mapping key|duplicate key|alias"),
    _rule("FCP002", "unknown-key", "A key the procedure schema does not know (often a typo).", r"unknown key '"),
    _rule("FCP003", "missing-key", "A key, input or parameter the procedure must give is missing.", r"missing (required key|input|parameter)"),
    _rule("FCP004", "order", "A value is used before the step that produces it, or a cycle.",
          r"used before|not produced yet|calls itself"),
    _rule("FCP005", "duplicate", "Two things have the same name or id.", r"duplicate"),
    _rule("FCP006", "unknown-reference", "A name that refers to nothing: parameter, TM item, step, output, algorithm, TC, mnemonic, procedure, phase.",
          r"unknown |is not registered|has no output|no procedure|no phase|no case for|is never"),
    _rule("FCP007", "unit", "A unit mismatch or a bare number where a quantity with a unit is expected.",
          r"unit|bare number"),
    _rule("FCP008", "shape", "An array of the wrong shape.", r"shape|rectangular|array|vector|matrix"),
    _rule("FCP009", "range", "A value outside its declared range or bounds.", r"outside|range|bound|minimum|maximum|negative"),
    _rule("FCP010", "expression", "An expression that cannot be parsed or evaluated.", r"expression|syntax|operator|parse"),
    _rule("FCP011", "type", "A value of the wrong kind (number, boolean, string, date, enum value).", r"expected|is not |accepted form"),
    _rule("FCP000", "procedure", "Any other mistake in a procedure.", r""),
)
RULE_INDEX = {rule.id: index for index, rule in enumerate(RULES)}


def rule_of(problem: Problem) -> Rule:
    """The class of a problem (a validator may also set ``problem.rule`` to a rule id itself)."""
    explicit = getattr(problem, "rule", None)
    if explicit in RULE_INDEX:
        return RULES[RULE_INDEX[explicit]]
    return next(rule for rule in RULES if rule.pattern.search(problem.message))


@dataclass
class FileResult:
    """What validating one procedure file gave."""

    path: str
    problems: list[Problem] = field(default_factory=list)
    procedure_id: str | None = None
    version: str | None = None
    steps: int | None = None
    hint: str | None = None

    @property
    def valid(self) -> bool:
        return not self.problems


def summary_line(results: list[FileResult]) -> str:
    valid = sum(r.valid for r in results)
    return f"{valid} of {len(results)} procedures valid"


def render(results: list[FileResult], fmt: str, version: str) -> str:
    """The whole report in a machine format (everything goes to standard output)."""
    return {"json": _json, "sarif": _sarif, "github": _github, "junit": _junit}[fmt](results, version)


def _problem_dict(problem: Problem) -> dict:
    return {"file": problem.file, "line": problem.line, "column": problem.col,
            "rule": rule_of(problem).id, "message": problem.message}


def _json(results: list[FileResult], version: str) -> str:
    document = {
        "tool": "fcp", "version": version, "valid": all(r.valid for r in results),
        "summary": {"files": len(results), "valid": sum(r.valid for r in results),
                    "invalid": sum(not r.valid for r in results), "problems": sum(len(r.problems) for r in results)},
        "files": [{"path": r.path, "valid": r.valid,
                   "procedure": {"id": r.procedure_id, "version": r.version, "steps": r.steps} if r.valid else None,
                   "problems": [_problem_dict(p) for p in r.problems], "hint": r.hint} for r in results],
    }
    return json.dumps(document, indent=2)


def _relative_path(file: str) -> str | None:
    """The file relative to the current folder (the repository root in CI), None when outside it."""
    try:
        relative = os.path.relpath(Path(file).resolve(), Path.cwd().resolve())
    except ValueError:  # another drive (Windows)
        return None
    return None if relative.startswith("..") else Path(relative).as_posix()


def _artifact_location(file: str) -> dict:
    relative = _relative_path(file)
    if relative is not None:
        return {"uri": relative, "uriBaseId": "%SRCROOT%"}
    return {"uri": Path(file).resolve().as_uri()}


def _sarif(results: list[FileResult], version: str) -> str:
    sarif_results = []
    for result in results:
        for problem in result.problems:
            rule = rule_of(problem)
            location = {"artifactLocation": _artifact_location(problem.file)}
            if problem.line is not None:
                location["region"] = {"startLine": problem.line, **({"startColumn": problem.col} if problem.col else {})}
            text = problem.message + (f" Hint: {result.hint}" if result.hint else "")
            sarif_results.append({"ruleId": rule.id, "ruleIndex": RULE_INDEX[rule.id], "level": "error",
                                  "message": {"text": text}, "locations": [{"physicalLocation": location}]})
    rules = [{"id": r.id, "name": r.name, "shortDescription": {"text": r.description},
              "defaultConfiguration": {"level": "error"}} for r in RULES]
    document = {
        "$schema": SARIF_SCHEMA_URI, "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "fcp", "version": version, "rules": rules}},
            "originalUriBaseIds": {"%SRCROOT%": {"uri": Path.cwd().resolve().as_uri() + "/"}},
            "columnKind": "unicodeCodePoints",  # PyYAML counts columns in characters
            "results": sarif_results,
        }],
    }
    return json.dumps(document, indent=2)


def _escape_data(text: str) -> str:
    """GitHub workflow command data: %, CR and LF are escaped (one annotation per command line)."""
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def _github(results: list[FileResult], version: str) -> str:
    lines = []
    for result in results:
        for problem in result.problems:
            properties = [f"file={_escape_property(_relative_path(problem.file) or problem.file)}"]
            if problem.line is not None:
                properties.append(f"line={problem.line}")
                if problem.col is not None:
                    properties.append(f"col={problem.col}")
            rule = rule_of(problem)
            properties.append(f"title={_escape_property(f'fcp {rule.id} {rule.name}')}")
            message = problem.message + (f"\nHint: {result.hint}" if result.hint else "")
            lines.append(f"::error {','.join(properties)}::{_escape_data(message)}")
    lines.append(summary_line(results))
    return "\n".join(lines)


def _junit(results: list[FileResult], version: str) -> str:
    from xml.etree import ElementTree  # imported where used: only the JUnit format needs it (start-up, issue 7)

    failures = sum(not r.valid for r in results)
    suites = ElementTree.Element("testsuites", name="fcp validate", tests=str(len(results)), failures=str(failures), errors="0")
    suite = ElementTree.SubElement(suites, "testsuite", name="fcp validate", tests=str(len(results)),
                                   failures=str(failures), errors="0", skipped="0")
    properties = ElementTree.SubElement(suite, "properties")
    ElementTree.SubElement(properties, "property", name="fcp.version", value=version)
    for result in results:
        case = ElementTree.SubElement(suite, "testcase", classname="fcp.validate", name=result.path, file=result.path)
        if not result.valid:
            first = result.problems[0]
            failure = ElementTree.SubElement(case, "failure", message=str(first), type=rule_of(first).id)
            failure.text = "\n".join([*(f"{p} [{rule_of(p).id}]" for p in result.problems),
                                      *([f"Hint: {result.hint}"] if result.hint else [])])
    ElementTree.indent(suites)
    return ElementTree.tostring(suites, encoding="unicode", xml_declaration=True)


def write_junit(path: Path, suite_name: str, cases: list[tuple[str, str, str | None, str | None]]) -> None:
    """A JUnit report of (classname, name, failure message or None, failure details) test cases."""
    from xml.etree import ElementTree  # imported where used (start-up of the other commands, issue 7)

    failures = sum(message is not None for _, _, message, _ in cases)
    suites = ElementTree.Element("testsuites", name=suite_name, tests=str(len(cases)), failures=str(failures), errors="0")
    suite = ElementTree.SubElement(suites, "testsuite", name=suite_name, tests=str(len(cases)),
                                   failures=str(failures), errors="0", skipped="0")
    for classname, name, message, details in cases:
        case = ElementTree.SubElement(suite, "testcase", classname=classname, name=name)
        if message is not None:
            failure = ElementTree.SubElement(case, "failure", message=message, type="failure")
            failure.text = details or message
    ElementTree.indent(suites)
    path.write_text(ElementTree.tostring(suites, encoding="unicode", xml_declaration=True) + "\n", encoding="utf-8")
