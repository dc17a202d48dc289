"""NaN and infinity: a check or a TC parameter that is not finite fails with its own message,
never passes and cannot be waived; numpy's warnings stay off the terminal; canonical JSON refuses
them."""
from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pytest

from fcp.run import canonical
from fcp.run.archive import RunArchive

from tests.conftest import REPO

TEMPLATE = """\
id: FCP-AC9300
title: Non-finite values
version: "1.0"
mission: rosetta
purpose: Test.
parameters:
  x: {{type: number, default: -1.0, description: a number}}
phases:
  preparation:
    - id: root
      define: {{r: "{expression}"}}
    - id: judged
      check: {{value: "{check_value}", {comparison}}}
      severity: {severity}
    - tc: RWA_A.set_cmd_ang_mom
      with: {{ang_mom: "{tc_value}"}}
"""


@pytest.fixture
def procedure(tmp_path, approve):
    """write(...) writes the test procedure and approves it (each content needs its approval)."""
    folder = tmp_path / "rosetta"
    folder.mkdir()
    for name in ("spacecraft.yaml", "tc.yaml", "tm.yaml"):
        shutil.copy(REPO / "procedures" / "rosetta" / name, folder / name)

    def write(expression="sqrt(params.x)", comparison="ne: 0.0", severity="hold", tc_value="1.0 * q(1.0, 'N.m.s')",
              check_value="steps.root.r"):
        path = folder / "FCP-AC9300.yaml"
        path.write_text(TEMPLATE.format(expression=expression, comparison=comparison, severity=severity,
                                        tc_value=tc_value, check_value=check_value))
        return approve(path)

    return write


def _report(folder):
    return json.loads((folder / "report.json").read_text())


@pytest.mark.slow
@pytest.mark.parametrize(("expression", "comparison", "word"), [
    ("sqrt(params.x)", "ne: 0.0", "NaN"),            # NaN != 0 is true: the defect of issue 6
    ("exp(-1000.0 * params.x)", "ge: 0.0", "+inf"),  # +inf >= 0 is true
    ("log(params.x + 1.0)", "le: 0.0", "-inf"),     # -inf <= 0 is true
    ("sqrt(params.x)", "between: [-1.0, 1.0]", "NaN"),
])
def test_non_finite_check_value_fails_the_hold_check(invoke, procedure, tmp_path, expression, comparison, word):
    result = invoke("run", procedure(expression, comparison), "--out", tmp_path / "run")
    assert result.exit_code == 3, result.output
    assert f"STOPPED by hold check 'judged' (check judged): steps.root.r: value is {word} (limit " in result.output
    assert "No TC stack was written" in result.output
    assert not list((tmp_path / "run").glob("*stack*"))
    check = _report(tmp_path / "run")["checks"][0]
    assert check["status"] == "failed" and check["passed"] is False and check["problem"] == f"value is {word}"
    assert check["value"] == {"NaN": "NaN", "+inf": "Infinity", "-inf": "-Infinity"}[word]
    assert RunArchive().runs()[0].status == "stopped"


def test_numpy_warnings_go_to_the_report_not_the_terminal(invoke, procedure, tmp_path):
    result = invoke("run", procedure(), "--out", tmp_path / "run")
    assert "RuntimeWarning" not in result.output and "invalid value" not in result.output
    assert "engine" not in result.output
    root = next(s for s in _report(tmp_path / "run")["steps"] if s["id"] == "root")
    assert root["numerical_warnings"] == ["invalid value encountered in sqrt"]


def test_nan_check_cannot_be_waived(invoke, procedure, tmp_path):
    result = invoke("run", procedure(), "--waive", "judged", "--reason", "looks fine", "--out", tmp_path / "run")
    assert result.exit_code == 3
    check = _report(tmp_path / "run")["checks"][0]
    assert check["status"] == "failed" and "waiver" not in check
    assert check["waiver_refused"] == "value is NaN: a non-finite value cannot be waived"


def test_nan_warn_check_is_a_failed_warning_not_a_pass(invoke, procedure, tmp_path):
    result = invoke("run", procedure(severity="warn"), "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert "WARNING judged: check judged: steps.root.r: value is NaN (limit ne 0)" in result.output
    assert _report(tmp_path / "run")["warnings"] == ["judged"]


@pytest.mark.slow
@pytest.mark.parametrize(("tc_value", "word"), [("steps.root.r * q(1.0, 'N.m.s')", "NaN"),
                                                ("q(1.0, 'N.m.s') * exp(-1000.0 * params.x)", "+inf")])
def test_non_finite_tc_parameter_is_a_failed_hold_check(invoke, procedure, tmp_path, tc_value, word):
    path = procedure(comparison="le: 0.0", tc_value=tc_value, check_value="params.x")  # the check passes
    result = invoke("run", path, "--out", tmp_path / "run")
    assert result.exit_code == 3, result.output
    # the TC step is named after its TC (stable step ids), so is its range check
    assert (f"STOPPED by hold check 'RWA_A.set_cmd_ang_mom.ang_mom.range' (TC RWA_A.set_cmd_ang_mom parameter ang_mom "
            f"within its range): {tc_value}: value is {word} (limit between") in result.output
    assert not list((tmp_path / "run").glob("*stack*"))
    result = invoke("run", path, "--waive", "RWA_A.set_cmd_ang_mom.ang_mom.range", "--reason", "x", "--out", tmp_path / "run2")
    # not waivable either: a waiver of a TC range check is refused before the run (engine/run/waivers.py)
    assert result.exit_code == 1, result.output
    assert "is the range check of a TC parameter" in result.output and "cannot be waived" in result.output
    assert not (tmp_path / "run2").exists()


def test_canonical_json_refuses_nan_and_inf_and_says_where():
    for number, word in ((math.nan, "NaN"), (math.inf, "+inf"), (-np.inf, "-inf")):
        with pytest.raises(canonical.NonFiniteNumber) as caught:
            canonical.dumps({"commands": [{"value": np.array([1.0, number])}]})
        assert str(caught.value) == f"commands[0].value[1]: value is {word}, which JSON cannot carry"
        with pytest.raises(canonical.NonFiniteNumber):
            canonical.sha256({"x": number})
    assert canonical.plain([math.nan, math.inf, -math.inf], nonfinite="text") == ["NaN", "Infinity", "-Infinity"]


def test_report_of_a_nan_run_follows_its_schema(invoke, procedure, tmp_path):
    import jsonschema
    from referencing import Registry, Resource

    from fcp.resources import schema_path

    schemas = {name: json.loads(schema_path(name).read_text()) for name in ("tc_stack", "report")}
    registry = Registry().with_resources(
        [(s["$id"], Resource.from_contents(s)) for s in schemas.values()]
        + [("tc_stack.schema.json", Resource.from_contents(schemas["tc_stack"]))])
    assert invoke("run", procedure(), "--out", tmp_path / "run").exit_code == 3
    jsonschema.Draft202012Validator(schemas["report"], registry=registry).validate(_report(tmp_path / "run"))


def test_stack_hash_refuses_integers_that_rfc_8785_cannot_carry():
    with pytest.raises(canonical.NotCanonical) as caught:
        canonical.sha256({"parameters": {"n": 2**60}})
    assert str(caught.value) == (f"parameters.n: integer {2**60} is beyond 2^53 - 1, which RFC 8785 (IEEE double "
                                 "numbers) cannot carry exactly")
    assert canonical.sha256({"n": 2**53 - 1}) == canonical.sha256({"n": float(2**53 - 1)})


NON_FINITE_VALUES = ["sqrt(params.x)", "exp(-1000.0 * params.x)", "log(params.x + 1.0)",
                     "array([1.0, sqrt(params.x), 3.0])", "sqrt(params.x) * 0.0", "array([exp(-1000.0 * params.x), 0.5])"]


@pytest.mark.slow
def test_fuzz_no_comparison_passes_a_non_finite_value(invoke, procedure, tmp_path):
    """Property (seeded hypothesis, few examples: each is a run): whatever the comparison and the
    limit, a check whose value holds a NaN or inf fails with its problem named."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    runs = iter(range(10**6))

    @settings(max_examples=14, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
    @given(value=st.sampled_from(NON_FINITE_VALUES), op=st.sampled_from(["lt", "le", "gt", "ge", "eq", "ne", "between"]),
           limit=st.floats(-1e6, 1e6, allow_nan=False))
    def check(value, op, limit):
        comparison = f"between: [{limit}, {limit + 1.0}]" if op == "between" else f"{op}: {limit}"
        out = tmp_path / f"run{next(runs)}"
        result = invoke("run", procedure(expression=value, comparison=comparison), "--out", out)
        assert result.exit_code == 3, result.output
        judged = _report(out)["checks"][0]
        assert judged["status"] == "failed" and judged["problem"].startswith("value ")
        assert not list(out.glob("*stack*"))

    check()
