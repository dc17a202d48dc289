"""``fcp test CASES.yaml``: dry-run cases and golden TC stacks for any procedures folder."""
from __future__ import annotations

import pytest

import json
import shutil
from pathlib import Path

from tests.conftest import REPO
from tests.junit_structure import check_junit

AC0410 = REPO / "procedures" / "rosetta" / "FCP-AC0410.yaml"
SUN_AHEAD = 'FCP-AC0410:\n  sun_ahead: {q_target: "1,0,0,0", sun_direction: "0.9,0.1,-0.3"}\n'


def _repository(tmp_path: Path, cases: str = SUN_AHEAD) -> Path:
    """A mission repository: its procedures (on the Rosetta databases) and its CASES.yaml."""
    repo = tmp_path / "mission"
    (repo / "procedures").mkdir(parents=True)
    shutil.copy(AC0410, repo / "procedures" / "FCP-AC0410.yaml")
    (repo / "cases.yaml").write_text(cases)
    return repo


def test_update_writes_the_goldens_then_the_cases_pass(invoke, tmp_path):
    repo = _repository(tmp_path)
    first = invoke("test", repo / "cases.yaml", "--update")
    golden = repo / "golden" / "FCP-AC0410__sun_ahead.tc_stack.json"
    assert first.exit_code == 0, first.output
    assert f"UPDATED FCP-AC0410__sun_ahead: wrote {golden}" in first.output
    assert json.loads(golden.read_text())["dry_run"] is True
    second = invoke("test", repo / "cases.yaml", "--junit", tmp_path / "report.xml")
    assert second.exit_code == 0, second.output
    assert second.output.splitlines() == ["PASSED  FCP-AC0410__sun_ahead", "1 passed, 0 failed"]
    cases = check_junit((tmp_path / "report.xml").read_text())
    assert cases == [{"name": "sun_ahead", "classname": "fcp.test.FCP-AC0410", "failure": None}]


def test_a_mismatch_shows_the_diff_of_the_stacks(invoke, tmp_path):
    repo = _repository(tmp_path)
    assert invoke("test", repo / "cases.yaml", "--update").exit_code == 0
    golden = repo / "golden" / "FCP-AC0410__sun_ahead.tc_stack.json"
    reviewed = golden.read_text()
    old_line = next(line for line in reviewed.splitlines() if '"hex"' in line)
    tampered = old_line.replace('"0x', '"0xFF')
    golden.write_text(reviewed.replace(old_line, tampered, 1))
    result = invoke("test", repo / "cases.yaml", "--junit", tmp_path / "report.xml")
    assert result.exit_code == 1
    assert f"FAILED  FCP-AC0410__sun_ahead: TC stack differs from {golden}" in result.output
    assert "--- FCP-AC0410__sun_ahead.tc_stack.json (golden)" in result.output
    assert "+++ FCP-AC0410__sun_ahead.tc_stack.json (this run)" in result.output
    assert f"-{tampered}" in result.output.splitlines()
    assert f"+{old_line}" in result.output.splitlines()
    assert result.output.splitlines()[-1] == "0 passed, 1 failed"
    (case,) = check_junit((tmp_path / "report.xml").read_text())
    assert case["failure"]["message"] == f"TC stack differs from {golden}"
    assert f"+{old_line}" in case["failure"]["text"]


def test_missing_golden_fails_with_the_way_to_create_it(invoke, tmp_path):
    repo = _repository(tmp_path)
    result = invoke("test", repo / "cases.yaml", "--golden", tmp_path / "reviewed")
    assert result.exit_code == 1
    assert (f"FAILED  FCP-AC0410__sun_ahead: no golden stack {tmp_path / 'reviewed' / 'FCP-AC0410__sun_ahead.tc_stack.json'}: "
            "review the stack and create it with --update") in result.output


@pytest.mark.slow
def test_strict_fails_a_case_with_warnings(invoke, tmp_path):
    cases = tmp_path / "cases.yaml"
    cases.write_text('FCP-AC0600:\n  rcs_orb_off: {mode: out_of_plane, rcs_orb_switched_on: "false"}\n')
    (tmp_path / "golden").mkdir()
    shutil.copy(REPO / "tests" / "golden" / "FCP-AC0600__rcs_orb_off.tc_stack.json", tmp_path / "golden")
    lenient = invoke("test", cases)
    assert lenient.exit_code == 0, lenient.output
    assert "PASSED  FCP-AC0600__rcs_orb_off: warning rcs_orb_on" in lenient.output
    strict = invoke("test", cases, "--strict")
    assert strict.exit_code == 1
    assert "FAILED  FCP-AC0600__rcs_orb_off: 1 warning(s) with --strict: rcs_orb_on" in strict.output


def test_unknown_procedure_and_bad_parameter_fail_their_case_only(invoke, tmp_path):
    repo = _repository(tmp_path, SUN_AHEAD + "FCP-AC0999:\n  nothing: {}\n"
                       + 'FCP-AC0450:\n  bad: {q_target: "1,0,0"}\n')
    result = invoke("test", repo / "cases.yaml", "--update")
    assert result.exit_code == 1
    lines = result.output.splitlines()
    assert lines[0].startswith("UPDATED FCP-AC0410__sun_ahead")
    assert lines[1] == (f"FAILED  FCP-AC0999__nothing: {repo / 'cases.yaml'}:4: no procedure 'FCP-AC0999' under {repo} "
                        "(give its id or a path relative to cases.yaml)")
    assert lines[2] == "FAILED  FCP-AC0450__bad: the dry run failed"
    assert "q_target" in lines[3]
    assert lines[-1] == "1 passed, 2 failed"


def test_cases_file_is_checked_against_its_schema(invoke, tmp_path):
    cases = tmp_path / "cases.yaml"
    cases.write_text("FCP-AC0410:\n  sun_ahead: [1, 2]\n")
    result = invoke("test", cases)
    assert result.exit_code == 1
    assert result.output.startswith(f"{cases}:2:14: FCP-AC0410.sun_ahead:")
    assert "Hint: CASES.yaml maps procedure ids to case names to parameters" in result.output


def test_missing_cases_file(invoke, tmp_path):
    result = invoke("test", tmp_path / "none.yaml")
    assert result.exit_code == 1
    assert result.output == f"{tmp_path / 'none.yaml'}: no such cases file: give the CASES.yaml of the procedures to dry-run\n"


def test_a_case_stopped_by_a_hold_check_fails(invoke, tmp_path):
    cases = tmp_path / "cases.yaml"
    cases.write_text('FCP-AC0600:\n  too_much: {mode: out_of_plane, delta_h_sc: "0,0,30"}\n')
    result = invoke("test", cases, "--update")
    assert result.exit_code == 1
    assert result.output.splitlines()[0] == ("FAILED  FCP-AC0600__too_much: stopped by hold check 'one_offloading_cycle' "
                                             "(Every |delta H_RW| within the one-cycle limit): no TC stack")
    assert not (tmp_path / "golden").exists()
