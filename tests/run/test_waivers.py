"""Waivers mean exactly what they say: each applies (recorded) or is refused before the run starts;
one that turned out not to matter is recorded as unused and said so (engine/run/waivers.py)."""
from __future__ import annotations

import pytest

import json

from tests.conftest import AC0600

CHECKS = ("one_offloading_cycle, h_ref_in_range, wol_entered, wol_exited, rcs_orb_on, f1_in_predicted_range, "
          "f2_in_predicted_range, damping_order_of_magnitude")


def test_waiver_of_a_tc_range_check_is_refused_and_says_why(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "RWA_A.set_cmd_ang_mom.ang_mom.range",
                    "--reason", "x", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == (
        "--waive: 'RWA_A.set_cmd_ang_mom.ang_mom.range' is the range check of a TC parameter (range [-37.8, 37.8] "
        "N.m.s), which cannot be waived: a value outside the TC database range is refused or misread on board; "
        "correct the parameters or inputs that produce it\n")
    assert not (tmp_path / "run").exists()


def test_waiver_with_a_positional_id_of_yesterday_is_refused(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "preparation_7.ang_mom.range",
                    "--reason", "x", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == (f"--waive: no check 'preparation_7.ang_mom.range' in FCP-AC0600; checks that can be "
                             f"waived: {CHECKS}\n")


def test_waiver_of_an_unknown_check_suggests_the_closest(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "one_offloading_cyle", "--reason", "x")
    assert result.exit_code == 1
    assert result.output == (f"--waive: no check 'one_offloading_cyle' in FCP-AC0600 (did you mean "
                             f"'one_offloading_cycle'?); checks that can be waived: {CHECKS}\n")


def test_waiver_of_a_step_that_is_not_a_check_is_refused(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "RWA_A.set_cmd_ang_mom", "--reason", "x")
    assert result.exit_code == 1
    assert result.output == ("--waive: 'RWA_A.set_cmd_ang_mom' is a tc step, not a check: only check and verify "
                             f"steps can be waived (checks: {CHECKS})\n")


def test_every_inapplicable_waiver_is_reported_at_once(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "nothing", "--reason", "x",
                    "--waive", "WOL_MGR.switch_on", "--reason", "y")
    assert result.exit_code == 1
    assert result.output.splitlines() == [
        f"--waive: no check 'nothing' in FCP-AC0600; checks that can be waived: {CHECKS}",
        f"--waive: 'WOL_MGR.switch_on' is a tc step, not a check: only check and verify steps can be waived "
        f"(checks: {CHECKS})"]


def test_the_same_check_waived_twice_is_refused(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "one_offloading_cycle", "--reason", "a",
                    "--waive", "one_offloading_cycle", "--reason", "b", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == ("--waive: check 'one_offloading_cycle' is waived twice: give one --waive "
                             "one_offloading_cycle with one --reason\n")
    assert not (tmp_path / "run").exists()


@pytest.mark.slow
def test_waiver_of_a_check_that_passed_is_recorded_unused_and_said(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "one_offloading_cycle",
                    "--reason", "flight director", "--operator", "SPACON-1", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert ("  UNUSED WAIVER one_offloading_cycle: the check passed; the waiver is recorded as unused "
            "(reason: flight director)\n") in result.output
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert report["waivers"] == [{"check": "one_offloading_cycle", "reason": "flight director", "operator": "SPACON-1",
                                  "status": "unused", "note": "the check passed"}]
    check = next(c for c in report["checks"] if c["id"] == "one_offloading_cycle")
    assert check["status"] == "passed" and "waiver" not in check
    assert ("`one_offloading_cycle` waived by SPACON-1: flight director (UNUSED: the check passed)"
            in (tmp_path / "run" / "checklist.md").read_text())


def test_waiver_of_a_check_of_a_phase_not_run_is_recorded_unused(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--phase", "preparation",
                    "--waive", "f1_in_predicted_range", "--reason", "x", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert report["waivers"] == [{"check": "f1_in_predicted_range", "reason": "x", "operator": None, "status": "unused",
                                  "note": "the check was not reached (phase not run or run stopped before it)"}]


def test_tm_for_a_phase_the_procedure_does_not_have_is_refused(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--tm", "bogus=file.csv", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == ("--tm: no phase 'bogus' in FCP-AC0600 (phases: preparation, execution, evaluation): "
                             "use --tm PHASE=FILE with one of them, or --tm FILE for every phase\n")
