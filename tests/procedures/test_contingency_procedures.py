"""The star tracker blinding contingency procedures (Keil & Herfort) end to end: the Mars Express
STR-blinding slews (FCP-MX0100) and Rosetta's ESM recovery (FCP-AC0512) recover the simulated
truth; bad inputs stop with one clear message, through the CLI as an operator meets it."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np

from tests.conftest import REPO

MX0100 = REPO / "procedures" / "mars-express" / "FCP-MX0100.yaml"
AC0512 = REPO / "procedures" / "rosetta" / "FCP-AC0512.yaml"
MX_TIMES = ["--param", "t_slew_x=200000", "--param", "t_upload=190000", "--param", "t_frozen=117200"]
# the drift the simulation section of FCP-MX0100 puts in (estimated wrt true, rad)
MX_DRIFT = np.array([0.001047197551, -0.001396263402, 0.00872664626])


def _outputs(run_dir, step_id):
    report = json.loads((run_dir / "report.json").read_text())
    return {k: v["value"] for k, v in next(s for s in report["steps"] if s.get("id") == step_id)["outputs"].items()}


def test_mars_express_slews_recover_the_simulated_drift_and_bias(invoke, tmp_path):
    result = invoke("dry-run", MX0100, *MX_TIMES, "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    attitude = _outputs(tmp_path / "run", "attitude")
    drift = np.array(attitude["drift_axis"]) * attitude["drift_angle"]
    np.testing.assert_allclose(drift, MX_DRIFT, atol=math.radians(0.001))  # 1 mdeg, beam 500 mdeg
    elapsed = 200000 - 117200
    np.testing.assert_allclose(attitude["residual_bias"], MX_DRIFT / elapsed, atol=math.radians(0.001) / elapsed)
    earth = _outputs(tmp_path / "run", "earth")
    assert earth["used_x"] >= 20 and earth["used_y"] >= 20
    assert attitude["amplification"] == 1 / math.sin(attitude["separation"])


def test_esm_recovery_recovers_the_simulated_bias_and_earth_phase(invoke, tmp_path):
    result = invoke("dry-run", AC0512, "--param", "t_period_change=100000", "--param", "t_window=110000",
                    "--param", "t_update=140000", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    esm = _outputs(tmp_path / "run", "esm")
    assert abs(esm["bias"] - 4.8e-6) < 3 * esm["bias_sigma"]  # the simulation's b_true - b_onboard
    # the Earth crossed at 110000 + 2500 s with an on-board phase of 0.3 rad, gaining 4.8e-6 rad/s
    assert abs(esm["earth_phase"] - (0.3 + 4.8e-6 * (140000 - 112500))) < math.radians(0.1)
    assert esm["peak_count"] == 4


def test_slew_missing_the_earth_is_a_clear_error_through_fcp_dry_run(tmp_path):
    # a nominal attitude that does not point the HGA at the Earth: the slews never cross it
    done = subprocess.run([sys.executable, "-m", "fcp", "dry-run", str(MX0100), *MX_TIMES,
                           "--param", "q_nominal=1,0,0,0", "--out", str(tmp_path / "run")],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 1, done.stdout + done.stderr
    assert "Traceback" not in done.stderr
    assert ("FCP-MX0100.yaml:169: step 'earth' (contingency.earth_direction_from_slews): slew about X (y excursion): "
            "the signal strength peaks at the edge of the excursion (-1.0026 deg, range -1.0026 deg to +1.0010 deg), "
            "so the other branch is missing: the slew does not cross the Earth direction; enlarge the amplitude or "
            "re-centre the slew") in done.stderr
    assert not (tmp_path / "run").exists()


def test_sas_outside_its_validity_range_through_fcp_dry_run(invoke, tmp_path):
    # a Sun direction with theta_y beyond the 22 deg pyramid angle: one y cell is unlit
    result = invoke("dry-run", MX0100, *MX_TIMES, "--param", "sun_direction=0.6,-0.2,0.77", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert ("step 'theta_y' (contingency.sas_sun_angle): SAS: Sun outside the validity range |theta| <= alpha = "
            "22.0 deg (Eq. 3): one cell current is 0 (unlit), V_n = -1.0000; use the other angle of the SAS or slew "
            "the Sun towards its zenith") in result.output
    assert not (tmp_path / "run" / "tc_stack.json").exists()


def test_esm_record_too_short_for_three_peaks_is_refused_before_the_run(invoke, tmp_path):
    # three peaks at the 2 h period need 6 h of record (the algorithm's own message: test_contingency.py)
    result = invoke("dry-run", AC0512, "--param", "t_period_change=100000", "--param", "t_window=110000",
                    "--param", "t_update=140000", "--param", "duration=4", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert "--param: parameter 'duration': 4 is below the minimum 6 h" in result.output
