"""FCP-AC0040 (GSP/FPAP slew) and FCP-AC0044 (inertia calibration slew) end to end: the uploaded
segments, decoded from the TC stack itself, reproduce the slew profile within the thresholds."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fcp.algorithms import gyro_simulator, slew
from fcp.algorithms.chebyshev import Segment, evaluate_segment
from fcp.algorithms.mil1750a import decode1750
from fcp.algorithms.quaternion import from_axis_angle

from tests.conftest import REPO
from fcp.tm.telemetry import write_tm_csv

AC0040 = REPO / "procedures" / "rosetta" / "FCP-AC0040.yaml"
AC0044 = REPO / "procedures" / "rosetta" / "FCP-AC0044.yaml"
Q_FINAL = from_axis_angle(np.array([0.3, 0.5, 0.8]) / np.linalg.norm([0.3, 0.5, 0.8]), math.radians(60))
WHEELS = [80.9, 102.0, 105.6]  # rad/s: the seed's H_RWinit (§14.5.1) over the representative I_W
J_SC = [[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]]  # RO-MMT-TN-2180 §13.4.2
B = [[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]]  # RO-MMT-TN-2180 §14.3.1


def _args(phase="gsp", **extra):
    params = {"guidance_phase": phase, "q_initial": "1,0,0,0", "q_final": ",".join(repr(float(x)) for x in Q_FINAL),
              "t_start": "100000", "t_upload": "99000", "sun_direction": "0.8,0.6,0", "earth_direction": "0.9,0,-0.43589"}
    params.update(extra)
    return [a for k, v in params.items() for a in ("--param", f"{k}={v}")]


def _uploaded_segments(stack: dict) -> list[Segment]:
    """Segments rebuilt from the encoded words of TC(172,100), as the spacecraft decodes them."""
    (tc,) = [c for c in stack["commands"] if c["command"] == "GRD_GUID.set_segments_initialisation"]
    p = {x["name"]: x for x in tc["parameters"]}
    assert tc["service"] == {"type": 172, "subtype": 100}
    segments = []
    for i in range(p["nb_segments"]["value"]):
        degree = int(p["deg_poly"]["value"][i])
        words = [p[name]["raw"][i][: degree + 1] for name in ("coeff_scal", "coeff_vect_x", "coeff_vect_y", "coeff_vect_z")]
        coefficients = np.array([[decode1750(w) for w in row] for row in words])
        segments.append(Segment(float(p["segment_start_time"]["raw"][i]), float(p["segment_end_time"]["raw"][i]),
                                degree, coefficients, {}))
    return segments


@pytest.mark.slow
@pytest.mark.parametrize("phase,t_ramp", [("gsp", 0.0), ("fpap", 15.0)])
def test_uploaded_segments_reproduce_the_slew(invoke, tmp_path, phase, t_ramp):
    result = invoke("dry-run", AC0040, *_args(phase), "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    segments = _uploaded_segments(stack)
    # contiguous and covering
    assert segments[0].start == 100000.0
    assert all(a.end == b.start for a, b in zip(segments, segments[1:]))
    profile = slew.slew_profile([1, 0, 0, 0], Q_FINAL, J_SC, 0.108, B, 30.0, WHEELS, 0.1, t_ramp=t_ramp,
                                sun_direction=[0.8, 0.6, 0])
    assert segments[-1].end == 100000.0 + math.ceil(profile.t_slew)
    times = 100000.0 + profile.times[:-1]  # the grid samples (the last one is t_S, held until the grid)
    worst = 0.0
    for seg in segments:
        inside = (times >= seg.start) & (times <= seg.end)
        q = evaluate_segment(seg, times[inside])
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        truth = profile.quaternions[:-1][inside]
        dots = np.abs(np.sum(q * truth, axis=1)).clip(max=1.0)
        worst = max(worst, float(np.max(2 * np.arccos(dots))))
    assert worst <= math.radians(0.01)  # thd_angle, RO-MMT-TN-2180 §5.2.2.2
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    slew_step = next(s for s in report["steps"] if s["id"] == "slew")
    assert slew_step["inputs"]["t_ramp"]["value"] == t_ramp
    assert slew_step["outputs"]["t_slew"]["value"] == pytest.approx(profile.t_slew, abs=1e-9)
    for plot in ("angle", "rates", "wheels"):
        assert (tmp_path / "run" / "plots" / f"{plot}.png").exists()


def test_hga_off_line_calls_fcp_ac0450(invoke, tmp_path):
    result = invoke("dry-run", AC0040, *_args("fpap", hga_tracking="false"), "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    assert [c["command"] for c in stack["commands"]] == ["APME.rotate_and_hold", "GRD_GUID.set_segments_initialisation"]
    assert stack["commands"][0]["via"] == "FCP-AC0450"
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    assert "Sub-procedure **FCP-AC0450**" in checklist


def test_commanded_attitude_discontinuity_holds(invoke, approve, tmp_path):
    approve(AC0040)
    tm = gyro_simulator.simulate_pointing_tm(from_axis_angle([0, 0, 1], math.radians(0.05)), WHEELS, t_end=100000.0)
    path = tmp_path / "pointing.csv"
    write_tm_csv(path, "obt", tm["obt"], {"NACW0W06": tm["w_a"], "NACW0W0I": tm["w_b"], "NACW0W0U": tm["w_c"],
                                          "NACG0Q00": tm["q0"], "NACG0Q01": tm["q1"], "NACG0Q02": tm["q2"], "NACG0Q03": tm["q3"]})
    result = invoke("run", AC0040, *_args(), "--tm", path, "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'continuity_previous'" in result.output
    assert "deg(steps.previous.angle) = 0.05 deg, limit le 0.01 deg" in result.output


@pytest.mark.slow
def test_inertia_calibration_slew_reaches_the_rates(invoke, tmp_path):
    result = invoke("dry-run", AC0044, "--param", "q_initial=1,0,0,0", "--param", "t_start=200000",
                    "--param", "t_upload=199000", "--param", "sun_direction=1,0,0", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    checks = {c["id"]: c for c in report["checks"]}
    assert checks["rate_x_reached"]["worst"] >= 0.05 and checks["rate_y_reached"]["worst"] >= 0.2
    assert checks["rate_z_reached"]["worst"] >= 0.05
    assert checks["segments_accuracy"]["limit"] == 0.1  # relaxed accuracy, RO-MMT-TN-2180 §13.2.1
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    for constraint in ("SADE maximum speed level to level 4", "Inhibit the linear range Sun pointing", "HGA to a fixed position"):
        assert constraint in checklist


def test_inertia_calibration_slew_too_small_holds(invoke, tmp_path):
    result = invoke("dry-run", AC0044, "--param", "q_initial=1,0,0,0", "--param", "t_start=200000",
                    "--param", "t_upload=199000", "--param", "sun_direction=1,0,0", "--param", "angles=2,20,30")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'rate_x_reached'" in result.output
