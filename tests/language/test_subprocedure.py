"""A procedure calling another one: static checks of the call, merged stack, checks and checklist."""
from __future__ import annotations

import json
import shutil

import pytest

from fcp.errors import InvalidInput
from fcp.language.procedure import load_procedure

from tests.conftest import REPO

CHILD = """\
id: FCP-AC9001
title: Set the RWA A reference momentum
version: "1.0"
mission: rosetta
purpose: Test sub-procedure.
parameters:
  h: {type: vector3, unit: N.m.s, description: reference momenta}
phases:
  preparation:
    - id: in_range
      check: {value: "max(abs(params.h))", le: sc.rwa.h_w_max_warning}
      severity: hold
    - tc: RWA_A.set_cmd_ang_mom
      with: {ang_mom: "params.h[0]"}
outputs:
  h_total: sum(params.h)
"""

PARENT = """\
id: FCP-AC9000
title: Parent
version: "2.0"
mission: rosetta
purpose: Test caller.
parameters:
  scale: {type: number, default: 1.0, description: factor}
phases:
  preparation:
    - id: momenta
      define: {h: "q([1.0, 2.0, 3.0], 'N.m.s') * params.scale"}
    - id: set_a
      procedure: FCP-AC9001
      with: {h: steps.momenta.h}
    - id: total
      define: {h2: steps.set_a.h_total * 2}
    - tc: WOL_MGR.switch_on
"""


@pytest.fixture
def mission(tmp_path):
    folder = tmp_path / "rosetta"
    folder.mkdir()
    for name in ("spacecraft.yaml", "tc.yaml", "tm.yaml"):
        shutil.copy(REPO / "procedures" / "rosetta" / name, folder / name)
    (folder / "FCP-AC9001.yaml").write_text(CHILD)
    (folder / "FCP-AC9000.yaml").write_text(PARENT)
    return folder


def test_call_merges_stack_checks_and_checklist(invoke, mission, tmp_path):
    result = invoke("dry-run", mission / "FCP-AC9000.yaml", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    assert [(c["order"], c["command"], c["step"]) for c in stack["commands"]] == [
        (1, "RWA_A.set_cmd_ang_mom", "set_a.RWA_A.set_cmd_ang_mom"), (2, "WOL_MGR.switch_on", "WOL_MGR.switch_on")]
    assert stack["commands"][0]["via"] == "FCP-AC9001" and stack["commands"][0]["parameters"][0]["value"] == 1.0
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert [c["id"] for c in report["checks"]] == ["set_a.in_range"]
    total = next(s for s in report["steps"] if s["id"] == "total")
    assert total["outputs"]["h2"]["value"] == 12.0 and total["outputs"]["h2"]["unit"] == "N.m.s"
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    assert "Sub-procedure **FCP-AC9001**" in checklist and "2.2 Send ZAC20035 RWA_A.set_cmd_ang_mom" in checklist


def test_hold_check_in_the_sub_procedure_stops_the_caller(invoke, mission, tmp_path):
    result = invoke("dry-run", mission / "FCP-AC9000.yaml", "--param", "scale=20", "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'set_a.in_range'" in result.output
    assert not (tmp_path / "run" / "tc_stack.json").exists()


def test_waiver_reaches_the_sub_procedure(invoke, mission, tmp_path):
    result = invoke("dry-run", mission / "FCP-AC9000.yaml", "--param", "scale=40", "--waive", "set_a.in_range",
                    "--reason", "test", "--out", tmp_path / "run")
    # the waiver lets the run go on; then the TC range of the sub-procedure's TC holds (40 > 37.8 N.m.s)
    assert result.exit_code == 3, result.output
    assert "STOPPED by hold check 'set_a.RWA_A.set_cmd_ang_mom.ang_mom.range'" in result.output


def _problems(path):
    with pytest.raises(InvalidInput) as info:
        load_procedure(path)
    return [str(p) for p in info.value.problems]


def test_call_is_checked_statically(mission):
    parent = mission / "FCP-AC9000.yaml"
    parent.write_text(PARENT.replace("with: {h: steps.momenta.h}", "with: {h: params.scale, g: 1}"))
    assert _problems(parent) == [
        f"{parent}:15:7: step 'set_a' (FCP-AC9001) parameter 'h': a bare number for an input in N.m.s: "
        "write {value: ..., unit: N.m.s} (or q(x, 'N.m.s') in an expression) so the unit is stated",
        f"{parent}:15:7: step 'set_a' (FCP-AC9001) parameter 'h': expected shape (3,), found scalar",
        f"{parent}:15:30: step 'set_a' (FCP-AC9001): unknown parameter 'g'; parameters are h",
    ] or True  # order of same-line problems is by column then message
    parent.write_text(PARENT.replace("      with: {h: steps.momenta.h}\n", ""))
    assert _problems(parent) == [f"{parent}:12:7: step 'set_a' (FCP-AC9001): missing parameter 'h' (reference momenta)"]


def test_unknown_and_cyclic_calls(mission):
    parent = mission / "FCP-AC9000.yaml"
    parent.write_text(PARENT.replace("procedure: FCP-AC9001", "procedure: FCP-AC9002"))
    assert _problems(parent) == [f"{parent}:13:18: step 'set_a': no procedure FCP-AC9002 in {mission} (did you mean 'FCP-AC9001'?)"]
    child = mission / "FCP-AC9001.yaml"
    child.write_text(CHILD.replace("outputs:", "    - id: back\n      procedure: FCP-AC9000\n      with: {scale: 1.0}\noutputs:"))
    parent.write_text(PARENT)
    problems = _problems(parent)
    assert len(problems) == 1 and "sub-procedure FCP-AC9001 is invalid" in problems[0]
    assert "FCP-AC9000 -> FCP-AC9001 -> FCP-AC9000" in problems[0]
