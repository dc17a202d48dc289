"""FCP-AC0044 evaluation (RO-MMT-TN-2180 §13.3): dry runs on the simulated slew TM, end to end."""
from __future__ import annotations

import pytest

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from fcp.algorithms.inertia import inertia_errors
from fcp.language.quantise import quantised

REPO = Path(__file__).resolve().parents[2]
AC0044 = REPO / "procedures" / "rosetta" / "FCP-AC0044.yaml"
BASE = ("--param", "q_initial=1,0,0,0", "--param", "t_start=200000", "--param", "t_upload=199000",
        "--param", "sun_direction=1,0,0")
# sc.inertia_calibration.simulation.true_inertia (representative) and sc.slew.sc_inertia
TRUE = np.array([[17404.4, 24.7, 168.8], [24.7, 1693.3, 0.8], [168.8, 0.8, 17391.9]])


def _steps(run: Path) -> dict:
    report = json.loads((run / "report.json").read_text())
    return {s["id"]: s for s in report["steps"] if s.get("id")}, {c["id"]: c for c in report["checks"]}


def _estimate(steps) -> np.ndarray:
    return np.array(steps["inertia"]["outputs"]["inertia"]["value"])


@pytest.mark.slow
def test_evaluation_recovers_the_simulated_inertia(invoke, approve, tmp_path):
    result = invoke("dry-run", AC0044, *BASE, "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    steps, checks = _steps(tmp_path / "run")
    errors = inertia_errors(_estimate(steps), TRUE)
    assert errors.max_diagonal_percent < 1.0 and errors.max_cross < 50.0
    for name in ("reference_at_rest", "estimate_plausible", "accuracy_requirement", "cross_goal",
                 "onboard_diagonal_within_requirement", "onboard_cross_within_goal"):
        assert checks[name]["status"] == "passed", name
    # the comparison is the on-board matrix's, in percent and kg.m^2
    comparison = steps["comparison"]["outputs"]
    assert comparison["diagonal_percent"]["unit"] == "%" and comparison["cross"]["unit"] == "kg.m^2"
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    tc = stack["commands"][-1]
    assert tc["command"] == "AOCMS_COMMON.set_sc_inertia_matrix" and tc["parameters"][0]["shape"] == [3, 3]
    np.testing.assert_array_equal(tc["parameters"][0]["value"], quantised(_estimate(steps), tc["parameters"][0]["encoding"]))
    plots = {p.name for p in (tmp_path / "run" / "plots").iterdir()}
    assert {"tm_inputs_attitude.png", "tm_inputs_rates.png", "tm_inputs_wheel_momentum.png", "residuals.png"} <= plots
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    assert "AOCMS_COMMON.set_sc_inertia_matrix" in checklist and "Calibrated diagonal moments accurate to 3 %" in checklist
    _evaluation_on_recorded_slew_tm(invoke, approve, tmp_path, steps)


@pytest.mark.slow
def test_simulation_settings_vary_from_the_command_line(invoke, tmp_path):
    # what a campaign varies: a lower Y slew (angles) gives a larger J22 error than the
    # reference (RO-MMT-TN-2180 Table 13.4-2, run 6); the preparation's rate check is not run with
    # --phase evaluation
    errors = {}
    for name, extra in (("reference", ()), ("low_y", ("--param", "angles=30,3,30"))):
        result = invoke("dry-run", AC0044, *BASE, *extra, "--phase", "evaluation", "--out", tmp_path / name)
        assert result.exit_code == 0, result.output
        steps, _ = _steps(tmp_path / name)
        errors[name] = np.abs(inertia_errors(_estimate(steps), TRUE).diagonal_percent)
    assert errors["low_y"][1] > errors["reference"][1]


@pytest.mark.slow
def test_slew_without_y_rate_through_dry_run(tmp_path):
    env = dict(os.environ, FCP_ARCHIVE=str(tmp_path / "archive.sqlite"))
    process = subprocess.run(
        [sys.executable, "-m", "fcp", "dry-run", str(AC0044), *BASE, "--param", "angles=30,0.001,30",
         "--phase", "evaluation", "--out", str(tmp_path / "run")],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300)
    assert process.returncode == 1, process.stdout + process.stderr
    lines = [line for line in process.stderr.splitlines() if "inertia.estimate_inertia" in line]
    assert len(lines) == 1, process.stderr
    line = lines[0]
    assert line.startswith(f"{AC0044}:") or line.startswith("procedures/rosetta/FCP-AC0044.yaml:")
    assert line.split(": ", 1)[1].startswith(
        "step 'inertia' (inertia.estimate_inertia): rate: the slew does not excite the S/C Y axis (rms rate ")
    assert line.endswith("J22 cannot be estimated; expected a rate well above the gyro noise about every "
                         "axis (seed 000 §13.2.2: at least 0.05 deg/s about X and Z, 0.2 deg/s about Y): "
                         "slew about every axis within the TM window")
    assert not (tmp_path / "run").exists()


def _evaluation_on_recorded_slew_tm(invoke, approve, tmp_path, dry_steps):
    # the operator's evaluation after the dump: fcp run --phase evaluation on the slew TM file (the
    # dry run's); the window starts window_before s before the GSP entry found in it, and the
    # profile (its duration) is recomputed from the wheel speeds and attitude of the last sample
    # before it
    approve(AC0044)
    result = invoke("run", AC0044, *BASE, "--phase", "evaluation", "--tm", tmp_path / "run" / "tm_simulated_execution.csv",
                    "--out", tmp_path / "recorded")
    assert result.exit_code == 0, result.output
    steps, _ = _steps(tmp_path / "recorded")
    np.testing.assert_array_equal(_estimate(steps), _estimate(dry_steps))
    report = json.loads((tmp_path / "recorded" / "report.json").read_text())
    items = report["telemetry"]["items"]
    t_slew = dry_steps["slew"]["outputs"]["t_slew"]["value"]
    assert items["rate_y"]["kind"] == "window"
    assert items["rate_y"]["start"]["seconds"] == 200000.0 - 10.0
    assert items["rate_y"]["end"]["seconds"] == 200000.0 + t_slew + 10.0
    assert items["rate_y"]["samples"] == steps["inertia"]["outputs"]["samples"]["value"] == round((t_slew + 20.0) * 8) + 1
    # the wheel speeds of the profile: the last sample before the GSP entry, from the slew TM
    assert items["wheel_speeds"]["samples"][0]["time"]["seconds"] == 200000.0 - 0.125
