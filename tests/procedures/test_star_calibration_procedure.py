"""FCP-AC0220 (STR / CAM misalignments, RO-MMT-TN-2180 §12) through the engine and the real `fcp`
command: the packet TM round trip, the plausibility warning, and a degenerate star field."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from fcp.algorithms import star_calibration as sc
from fcp.algorithms import star_simulator as sim
from fcp.algorithms.errors import AlgorithmInputError
from fcp.language.registry import SIMULATOR_CHANNELS
from fcp.tm.telemetry import write_tm_csv

REPO = Path(__file__).resolve().parents[2]
AC0220 = REPO / "procedures" / "rosetta" / "FCP-AC0220.yaml"
SC = yaml.safe_load((REPO / "procedures" / "rosetta" / "spacecraft.yaml").read_text())["data"]["star_calibration"]
Q = {name: np.array(SC[name]["value"], dtype=float) for name in
     ("str_to_sat_qua_a", "str_to_sat_qua_b", "cam_to_sat_qua_a", "cam_to_sat_qua_b")}
DEG = np.pi / 180
FCP = [sys.executable, "-m", "fcp"]


def packet_tm(n_attitudes, t_start=300000.0, delta_str_a=(0.0, -0.1 * DEG, 0.2 * DEG), seed=0):
    plan = sc.attitude_plan(n_attitudes, Q["cam_to_sat_qua_a"], t_start)
    wa = sc.cam_star_windows(plan.q_cmd, Q["cam_to_sat_qua_a"], epoch_jyear=2014.0)
    wb = sc.cam_star_windows(plan.q_cmd, Q["cam_to_sat_qua_b"], epoch_jyear=2014.0)
    tm = sim.simulate_calibration_tm(plan.q_cmd, plan.hold_start, t_start, plan.window_duration, Q["str_to_sat_qua_a"],
                                     Q["str_to_sat_qua_b"], Q["cam_to_sat_qua_a"], Q["cam_to_sat_qua_b"], wa.u,
                                     wa.valid, wb.u, wb.valid, epoch_jyear=2014.0, delta_str_a=delta_str_a, seed=seed)
    return plan, wa, wb, tm


def test_simulator_makes_the_channels_the_registry_declares():
    *_, tm = packet_tm(3)
    assert set(tm) - {"obt"} == set(SIMULATOR_CHANNELS["star_simulator.calibration_tm"])
    assert set(sim.calibration_channels()) == set(SIMULATOR_CHANNELS["star_simulator.calibration_tm"])


def test_packet_round_trip_str_a():
    """Simulated packets -> the hold windows -> calibrate_pair recovers the seed's misalignment."""
    plan, wa, _, tm = packet_tm(40)
    str_a = np.column_stack([tm[f"str_a_s{j}_{f}"] for j in range(1, 10) for f in ("ux", "uy", "uz", "x", "y")])
    cam_rows = np.flatnonzero(tm["cam_a_w1_x"] != "")
    cam_a = np.column_stack([tm[f"cam_a_w{j}_{f}"][cam_rows].astype(float) for j in range(1, 6) for f in "xy"])
    result = sc.calibrate_pair(plan.q_cmd, plan.hold_start, 300000.0, Q["str_to_sat_qua_a"], str_a, 1.0, 100,
                               Q["cam_to_sat_qua_a"], cam_a, 0.1, 10, wa.u, wa.valid)
    truth = np.array([0.0, -0.1, 0.2]) * DEG
    assert np.all(np.abs(result.delta - truth) < 3 * result.sigma)
    assert np.all(np.abs(result.delta - truth)[:2] < 0.005 * DEG)
    assert result.n_rows == 40 * 17  # method="attitude": 2 x (5 + 5) - 3 rows per attitude
    np.testing.assert_allclose(result.q_new, sc.correct_alignment(Q["str_to_sat_qua_a"], result.delta))


def test_hold_outside_the_tm_window_is_named():
    plan, wa, _, tm = packet_tm(3)
    str_a = np.column_stack([tm[f"str_a_s{j}_{f}"] for j in range(1, 10) for f in ("ux", "uy", "uz", "x", "y")])
    with pytest.raises(AlgorithmInputError) as info:
        sc.calibrate_pair(plan.q_cmd, plan.hold_start, 300000.0, Q["str_to_sat_qua_a"], str_a[:500], 1.0, 100,
                          Q["cam_to_sat_qua_a"], np.zeros((71, 10)), 0.1, 10, wa.u, wa.valid)
    assert str(info.value) == ("STR A packet: hold 3 (100 samples from OBT 300600 s) is outside the TM window of 500 "
                               "samples from OBT 300000 s: record TM covering every hold")


def run_fcp(*args, cwd):
    env = {**os.environ, "FCP_ARCHIVE": str(Path(cwd) / "runs.sqlite")}
    return subprocess.run([*FCP, *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=300)


def test_dry_run_with_too_few_stars_names_the_attitude(tmp_path):
    result = run_fcp("dry-run", str(AC0220), "--param", "t_start=300000", "--param", "n_attitudes=6",
                     "--param", "catalogue_mag_max=3", cwd=tmp_path)
    assert result.returncode == 1
    line = AC0220.read_text().splitlines().index("    - id: windows_a") + 1
    assert result.stderr.strip() == (
        f"{AC0220}:{line}: step 'windows_a' (star_calibration.cam_star_windows): attitude 1 of 6: 0 star(s) of "
        "magnitude <= 3 in the 4.9 deg CAM A field (bore-sight RA 68.75 deg, Dec 56.44 deg), at least 3 needed: "
        "move this attitude to a denser star field (or raise the catalogue magnitude limit)")
    assert not list(tmp_path.glob("fcp-runs/*/tc_stack.json"))


@pytest.mark.slow
def test_run_on_recorded_tm_warns_on_an_implausible_misalignment(tmp_path):
    """A 1 deg STR A misalignment: the estimate and the TC follow it, flagged by the warn check."""
    mapping = yaml.safe_load(AC0220.read_text())["simulation"]["tm"]
    *_, tm = packet_tm(6, delta_str_a=(0.0, 0.0, 1.0 * DEG), seed=3)
    path = tmp_path / "pass.csv"
    write_tm_csv(path, "obt", tm["obt"], {m: tm[c] for m, c in mapping.items()})
    out = tmp_path / "run"
    result = run_fcp("run", str(AC0220), "--param", "t_start=300000", "--param", "n_attitudes=6", "--tm", str(path),
                     "--allow-unapproved", "--out", str(out), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    report = json.loads((out / "report.json").read_text())
    checks = {c["id"]: c for c in report["checks"]}
    assert checks["str_a_plausible"]["passed"] is False and checks["str_a_plausible"]["severity"] == "warn"
    assert checks["str_b_plausible"]["passed"] is True and checks["cam_b_plausible"]["passed"] is True
    delta = next(s for s in report["steps"] if s.get("id") == "str_a")["outputs"]["delta"]["value"]
    assert np.degrees(delta[2]) == pytest.approx(1.0, abs=0.1)
    stack = json.loads((out / "tc_stack.json").read_text())
    assert [c["command"] for c in stack["commands"]][-3:] == [
        "AOCMS_COMMON.set_str_to_sat_qua_a", "AOCMS_COMMON.set_str_to_sat_qua_b", "AOCMS_COMMON.set_cam_to_sat_qua_b"]


@pytest.mark.slow
def test_a_window_of_mnemonics_not_sampled_together_is_refused(tmp_path):
    """A TM window of several mnemonics (a packet's fields) is one matrix: a field that comes from
    another TM file at other dates is refused with the fields named, and nothing is written."""
    mapping = yaml.safe_load(AC0220.read_text())["simulation"]["tm"]
    *_, tm = packet_tm(6, seed=3)
    columns = {m: tm[c] for m, c in mapping.items()}
    moved = {"STRA_S1_X": columns.pop("STRA_S1_X")}
    write_tm_csv(tmp_path / "pass.csv", "obt", tm["obt"], columns)
    write_tm_csv(tmp_path / "late.csv", "obt", tm["obt"] + 0.01, moved)
    out = tmp_path / "run"
    result = run_fcp("run", str(AC0220), "--param", "t_start=300000", "--param", "n_attitudes=6",
                     "--tm", str(tmp_path / "pass.csv"), "--tm", str(tmp_path / "late.csv"),
                     "--allow-unapproved", "--out", str(out), cwd=tmp_path)
    assert result.returncode == 1
    assert result.stderr.strip() == (
        f"{AC0220}: tm.str_a_packet: the window's mnemonics must be sampled together: STRA_S1_UX has 1601 "
        "samples in the window, STRA_S1_X has 1600: export them sampled together")
    assert not out.exists()
