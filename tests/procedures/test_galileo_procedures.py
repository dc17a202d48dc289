"""Galileo FOC procedures (Lopez Merida et al.) end to end through the CLI: holds, waivers and bad inputs."""
from __future__ import annotations

import json

from tests.conftest import REPO

GALILEO = REPO / "procedures" / "galileo-foc"
GA0501 = GALILEO / "FCP-GA0501.yaml"
# FOC L3 injection orbit (Lopez Merida et al.: e ~ 0.23, 12-h period); angles representative
LEOP = ["--param", "epoch_utc=2014-08-23T19:10:00Z", "--param", "uplink_utc=2014-08-23T19:41:40Z",
        "--param", "a=26191", "--param", "e=0.2328", "--param", "i=49.8", "--param", "raan=52",
        "--param", "argp=56", "--param", "mean_anomaly=100"]


def test_leop_orbit_command_is_rejected_by_the_along_track_check(invoke, tmp_path):
    """Lopez Merida et al. §4: with e ~ 0.23 the on-board Eq. 7 puts the S/C ~100-450 km off along-track."""
    result = invoke("dry-run", GA0501, *LEOP, "--out", tmp_path / "run")
    assert result.exit_code == 3, result.output
    assert "STOPPED by hold check 'along_track_at_uplink'" in result.output
    assert not (tmp_path / "run" / "tc_stack.json").exists()
    stopped = json.loads((tmp_path / "run" / "report.json").read_text())["stopped_by"]
    assert stopped["unit"] == "km" and stopped["limit"] == 10.0 and stopped["value"] > 10.0


def test_leop_command_uplinked_under_a_waiver_as_in_leop(invoke, tmp_path):
    """The seed's decision: the discrepancy understood, the command uplinked anyway."""
    result = invoke("dry-run", GA0501, *LEOP, "--waive", "along_track_at_uplink",
                    "--reason", "Eq. 7 error understood (seed 004 §4), no ground fix possible",
                    "--waive", "interval_error", "--reason", "same cause", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    checks = {c["id"]: c for c in report["checks"]}
    assert checks["along_track_at_uplink"]["status"] == "waived"
    assert 10.0 < checks["along_track_at_uplink"]["value"] < 460.0
    assert 400.0 < checks["interval_error"]["value"] < 600.0
    assert (tmp_path / "run" / "plots" / "position_error.png").is_file()


def test_uplink_outside_the_check_interval_is_a_clear_error(invoke, tmp_path):
    args = [a.replace("2014-08-23T19:41:40Z", "2014-09-05T00:00:00Z") for a in LEOP]
    result = invoke("dry-run", GA0501, *args, "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert "uplink_offset_s: expected the uplink within the FD orbit [0, 604800] s from t0, got" in result.output


GA0701 = GALILEO / "FCP-GA0701.yaml"


def test_manoeuvre_evaluation_recovers_the_simulated_off_modulation(invoke, tmp_path):
    """Round trip: the simulator fires the thrusters 10, 12, 8, 11 % less than commanded."""
    result = invoke("dry-run", GA0701, "--param", "dv_target=0.8", "--param", "dv_measured=0.72", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    steps = {s["id"]: s for s in report["steps"] if s.get("id")}
    outputs = steps["off_modulation"]["outputs"]
    assert [round(v, 6) for v in outputs["percent"]["value"]] == [10.0, 12.0, 8.0, 11.0]
    assert steps["calibration_update"]["outputs"]["eta"]["value"] == 0.72 / 0.8 * 0.95
    assert abs(steps["propellant"]["outputs"]["discrepancy"]["value"]) < 0.03
    assert (tmp_path / "run" / "plots" / "propellant.png").is_file()


def test_wrong_pressurant_mass_is_a_clear_error_through_the_cli(invoke, tmp_path):
    result = invoke("dry-run", GA0701, "--param", "dv_target=0.8", "--param", "helium_mass=0.5", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert "pressure_bar, helium_mass_kg: the helium alone would fill the tank" in result.output


def test_rate_window_too_short_for_the_estimator_through_the_cli(invoke, tmp_path):
    result = invoke("dry-run", GALILEO / "FCP-GA0201.yaml", "--param", "t_start=1000", "--param", "duration=60",
                    "--param", "reference_duration=100", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert "rates: expected at least 201 samples for the estimator, got 121 (record a longer rate window)" in result.output


def test_one_wing_stowed_is_flagged_with_the_recovery_procedure(invoke, tmp_path):
    result = invoke("dry-run", GALILEO / "FCP-GA0201.yaml", "--param", "t_start=1000",
                    "--param", "simulated_scenario=one_wing_stowed", "--out", tmp_path / "run")
    assert result.exit_code == 0
    assert "WARNING both_wings_deployed" in result.output and "= one_wing, limit eq both" in result.output
    assert "FCP-GA0211" in (tmp_path / "run" / "checklist.md").read_text()


def test_sam_book_keeping_recovers_the_simulated_consumption(invoke, tmp_path):
    result = invoke("dry-run", GALILEO / "FCP-GA0301.yaml", "--param", "t_start=100000", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    steps = {s["id"]: s for s in json.loads((tmp_path / "run" / "report.json").read_text())["steps"] if s.get("id")}
    consumed = steps["actuations"]["outputs"]["consumed"]["value"]
    # each simulated actuation: two thrusters, 2.5 s each, at 0.45 g/s x sqrt(P / 22 bar), the tank
    # at ~8.3 bar with 30 kg left: 1.38 g
    assert len(consumed) >= 5 and all(abs(c - 1.382e-3) < 0.005e-3 for c in consumed)
    assert 4.0 < steps["trend"]["outputs"]["rate_g_per_day"]["value"] < 6.0
