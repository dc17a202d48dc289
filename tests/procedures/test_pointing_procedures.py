"""FCP-AC0410 / FCP-AC0450: target angles, prohibited zones, TCs."""
from __future__ import annotations

import json
import math

from fcp.language.quantise import quantised

from tests.conftest import REPO

AC0410 = REPO / "procedures" / "rosetta" / "FCP-AC0410.yaml"
AC0450 = REPO / "procedures" / "rosetta" / "FCP-AC0450.yaml"


def test_sa_target_angle_is_commanded(invoke, tmp_path):
    result = invoke("dry-run", AC0410, "--param", "q_target=1,0,0,0", "--param", "sun_direction=0.9,0.1,-0.3", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    (command,) = stack["commands"]
    assert command["command"] == "SADE.rotate_and_hold"
    angle = command["parameters"][0]
    assert angle["value"] == quantised(math.atan2(0.3, 0.9), angle["encoding"])  # Sun in the body XZ plane at 18.4 deg
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert next(s for s in report["steps"] if s["id"] == "sa")["outputs"]["angle"]["value"] == math.atan2(0.3, 0.9)
    aspect = next(c for c in report["checks"] if c["id"] == "solar_aspect")
    assert aspect["worst"] == math.degrees(math.asin(0.1 / math.sqrt(0.91)))  # 6.02 deg < 10 deg
    assert aspect["status"] == "passed"


def test_sa_target_in_a_prohibited_zone_holds(invoke, tmp_path):
    # Sun behind the S/C: the SA would have to turn to about -177 deg, inside [165, 195] deg
    result = invoke("dry-run", AC0410, "--param", "q_target=1,0,0,0", "--param", "sun_direction=-1,0,0.05", "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'sa_not_prohibited'" in result.output
    assert not (tmp_path / "run" / "tc_stack.json").exists()


def test_hga_target_angles(invoke, tmp_path):
    # 45 deg about +Y: the Earth at body -Z... rebuilt from the commanded angles
    result = invoke("dry-run", AC0450, "--param", "q_target=0.9238795325112867,0,0.3826834323650898,0",
                    "--param", "earth_direction=0.2,0.1,-0.97", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    (command,) = json.loads((tmp_path / "run" / "tc_stack.json").read_text())["commands"]
    az, el = (p["value"] for p in command["parameters"])
    from fcp.algorithms.quaternion import to_matrix
    import numpy as np

    q = np.array([0.9238795325112867, 0, 0.3826834323650898, 0])
    e = np.array([0.2, 0.1, -0.97]) / np.linalg.norm([0.2, 0.1, -0.97])
    body = to_matrix(q).T @ e
    assert np.allclose([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)], body, atol=1e-12)


def test_hga_elevation_in_a_prohibited_zone_holds(invoke, tmp_path):
    result = invoke("dry-run", AC0450, "--param", "q_target=1,0,0,0", "--param", "earth_direction=0.3,0,0.9", "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'elevation_not_prohibited'" in result.output
