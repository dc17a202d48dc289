"""Thruster / ΔV procedures (RO-MMT-TN-2180 chapters 9-11): TCs from the algorithms, byte-identical
stacks from run to run, the efficiency map on the checklist, clear errors through fcp dry-run."""
from __future__ import annotations

import pytest

import json

import numpy as np

from fcp.algorithms import thrusters as thr
from fcp.language.quantise import quantised

from tests.conftest import REPO
from tests.algorithms.test_thrusters import config

ROSETTA = REPO / "procedures" / "rosetta"
AC0032 = ROSETTA / "FCP-AC0032.yaml"


@pytest.mark.slow
def test_ac0032_uplinks_the_best_optimum_direction_and_shows_the_map(invoke, tmp_path):
    runs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        result = invoke("dry-run", AC0032, "--param", "map_step=2", "--out", out)
        assert result.exit_code == 0, result.output
        runs.append(out)
    assert (runs[0] / "tc_stack.json").read_bytes() == (runs[1] / "tc_stack.json").read_bytes()
    (command,) = json.loads((runs[0] / "tc_stack.json").read_text())["commands"]
    direction = np.array(command["parameters"][0]["value"])  # the value as its encoding carries it
    a = config()[:, :8]
    ratio = thr.min_on_ratio(0.005, 0.002, 0.010, 0.05, 1.5)
    best = thr.optimum_directions(a, ratio, step_deg=2.0)[0]
    np.testing.assert_array_equal(direction, quantised(best.direction, command["parameters"][0]["encoding"]))
    checklist = (runs[0] / "checklist.md").read_text()
    assert "![plots/efficiency_map.png](plots/efficiency_map.png)" in checklist
    assert "optima.azimuth_deg" in checklist and "optima.elevation_deg" in checklist
    assert (runs[0] / "plots" / "efficiency_map.png").stat().st_size > 10_000


def test_ac0032_a_bad_thruster_selection_is_one_clear_message(invoke, tmp_path):
    result = invoke("dry-run", AC0032, "--param", "nom_used_thr=AAAC", "--param", "map_step=10",
                    "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert "used_thr: expected 12 elements each 'A', 'B' or '0'" in result.output
    assert "Traceback" not in result.output


AC0310 = ROSETTA / "FCP-AC0310.yaml"
AC0320 = ROSETTA / "FCP-AC0320.yaml"


def test_ac0310_uplinks_the_ratio_vectors_of_both_configurations(invoke, tmp_path):
    result = invoke("dry-run", AC0310, "--param", "thrust_direction=0.3,-0.5,0.8", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    (command,) = json.loads((tmp_path / "run" / "tc_stack.json").read_text())["commands"]
    nom, red = (np.array(p["value"]) for p in command["parameters"])
    assert {p["encoding"] for p in command["parameters"]} == {"mil1750a32"}
    ratio = thr.min_on_ratio(0.005, 0.002, 0.010, 0.05, 1.5)
    for used, sent in (("A" * 12, nom), ("B" * 12, red)):
        expected = thr.vectored_thrust_ratios(config(used), [0.3, -0.5, 0.8], False, ratio)
        np.testing.assert_array_equal(sent, quantised(expected.ratios, "mil1750a32"))
        assert np.max(sent) == 1.0 and np.all(sent[8:] == 0)


def test_ac0310_a_forced_direction_is_flagged_on_the_checklist(invoke, tmp_path):
    result = invoke("dry-run", AC0310, "--param", "thrust_direction=1,0,0", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    assert "**nom_achievable**" in checklist and "FAILED (WARNING)" in checklist


def test_ac0320_stacks_are_byte_identical_and_carry_the_algorithm_tables(invoke, tmp_path):
    outs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        result = invoke("dry-run", AC0320, "--param", "nom_used_thr=AABAAAAAAAAA",
                        "--param", "red_used_thr=BBABBBBBBBBB", "--out", out)
        assert result.exit_code == 0, result.output
        outs.append((out / "tc_stack.json").read_bytes())
    assert outs[0] == outs[1]
    stack = json.loads(outs[0])
    tables = next(c for c in stack["commands"] if c["command"] == "RCS_ORB.set_act_tables")
    sent = {p["name"]: np.array(p["value"]) for p in tables["parameters"]}
    encoding = {p["name"]: p["encoding"] for p in tables["parameters"]}
    from tests.algorithms.test_thrusters import rcs
    expected = rcs("AABAAAAAAAAA", "BBABBBBBBBBB")
    np.testing.assert_array_equal(sent["nom_act_table"], quantised(expected.nom["act_table"], encoding["nom_act_table"]))
    np.testing.assert_array_equal(sent["red_burn_act_table_xy"],
                                  quantised(expected.red["burn_act_table_xy"], encoding["red_burn_act_table_xy"]))
    checklist = (tmp_path / "run0" / "checklist.md").read_text()
    assert "share TDC modules ['TDC1A', 'TDC1B']" in checklist


def test_ac0320_holds_when_a_configuration_cannot_give_three_axis_torque(invoke, tmp_path):
    result = invoke("dry-run", AC0320, "--param", "red_used_thr=B00000BBBBBB", "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'red_three_axis'" in result.output
    assert not (tmp_path / "run" / "tc_stack.json").exists()
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    assert "`red_capability.missing` = -X, -Z, +X, +Y, +Z" in checklist


AC0300 = ROSETTA / "FCP-AC0300.yaml"


def test_ac0300_uplinks_the_disturbing_torque_with_its_sign_and_the_size_effect_matrices(invoke, tmp_path):
    result = invoke("dry-run", AC0300, "--param", "com=0.03,0.01,1.1", "--param", "blow_down_factor=0.7",
                    "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    stack = {c["command"]: {p["name"]: np.array(p["value"]) for p in c["parameters"]}
             for c in json.loads((tmp_path / "run" / "tc_stack.json").read_text())["commands"]}
    assert {p["encoding"] for c in json.loads((tmp_path / "run" / "tc_stack.json").read_text())["commands"]
            for p in c["parameters"] if p["name"] in ("disturb_trq", "ang_acc_coef_mat")} == {"mil1750a32"}
    com = np.array([0.03, 0.01, 1.1])
    np.testing.assert_array_equal(stack["AOCMS.set_burn_disturbing_torque"]["disturb_trq"],
                                  quantised(thr.burn_disturbing_torque(config(com=com), 0.7), "mil1750a32"))
    from fcp.algorithms.accelerometers import size_effect_matrices
    from tests.algorithms.test_accelerometers import ACC
    for imp in "abc":
        aac, rsc, rpc = size_effect_matrices(ACC["positions"][f"imp_{imp}"]["value"], com,
                                             ACC["sc_to_imp"][f"imp_{imp}"]["value"])
        sent = stack[f"IMP_SWR.set_size_effect_{imp}"]
        np.testing.assert_array_equal(sent["ang_acc_coef_mat"], quantised(aac, "mil1750a32"))
        np.testing.assert_array_equal(sent["rate_square_coef_mat"], quantised(rsc, "mil1750a32"))
        np.testing.assert_array_equal(sent["rate_product_coef_mat"], quantised(rpc, "mil1750a32"))


def test_ac0300_needs_the_four_minus_z_thrusters(invoke, tmp_path):
    result = invoke("dry-run", AC0300, "--param", "nom_used_thr=AAAAAAAAA0AA", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert "the burn parameters need the four -Z thrusters 9-12" in result.output
    assert "Traceback" not in result.output


AC0640 = ROSETTA / "FCP-AC0640.yaml"


def _report_step(run, step_id):
    report = json.loads((run / "report.json").read_text())
    return next(s for s in report["steps"] if s["id"] == step_id)


def test_ac0640_takes_ctrl_period_from_tm_and_fires_the_minus_z_thrusters(invoke, approve, tmp_path):
    approve(AC0640)  # fcp run runs approved content only (tests/run/test_approvals.py)
    tm = tmp_path / "tm.csv"
    tm.write_text("obt,NACR0P00\n" + "".join(f"{990 + k},0.125\n" for k in range(11)))
    result = invoke("run", AC0640, "--param", "thrust_direction=0,0,1", "--param", "map_step=10",
                    "--tm", tm, "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    ratio = _report_step(tmp_path / "run", "ratio")["outputs"]["ratio"]["value"]
    assert ratio == thr.min_on_ratio(0.005, 0.002, 0.010, 1.0, 0.125)
    (command,) = json.loads((tmp_path / "run" / "tc_stack.json").read_text())["commands"]
    nom = np.array(command["parameters"][0]["value"])
    assert np.all(nom[:8] == 0) and np.max(nom[8:]) == 1.0      # only -Z pods: the cheapest +Z
