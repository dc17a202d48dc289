"""Procedures of issue 9 (RO-MMT-TN-2180 §2, §3, §6, §7, §8): the commanded quaternions decoded from the
TC stack are checked against geometry simulated independently (DE421, a simulated encounter)."""
from __future__ import annotations

import json
import math

import numpy as np

from fcp.algorithms import ephemerides
from fcp.algorithms.quaternion import rotate, to_matrix
from fcp.language.quantise import quantised

from tests.conftest import REPO

ROSETTA = REPO / "procedures" / "rosetta"
KEPLER = dict(a_km=2.0e8, e=0.25, i_rad=math.radians(0.5), raan_rad=math.radians(40.0), argp_rad=math.radians(60.0),
              mean_anomaly_rad=math.radians(10.0), epoch_utc="2004-03-02T07:17:44Z")

# a Steins-like encounter: 800 km at 8.6 km/s, LOS measured one hour before the closest approach
V_REL = np.array([5154.590518444025, -6013.688938184696, 3350.4838369886165])
R_CA = np.cross(V_REL, [0.0, 0.0, 1.0])
R_CA = R_CA / np.linalg.norm(R_CA) * 800e3
T_CA = 100000000
AFM = ["--param", "v_rel=" + ",".join(repr(float(x)) for x in V_REL),
       "--param", "los=0.6187834793491831,-0.6822221209276847,0.3894611449187845",
       "--param", "los_utc=2008-09-05T17:38:00Z", "--param", "d_min=800", "--param", f"t_entry={T_CA - 1200}",
       "--param", f"t_ca={T_CA}", "--param", f"t_exit={T_CA + 1200}"]
Q_AFM_INIT = "0.3090163867588773,-0.22176122925150588,0.5065659370943391,-0.7737711427102223"


def _stack(path):
    return json.loads((path / "tc_stack.json").read_text())


def _q(command, name="q"):
    return np.array(next(p for p in command["parameters"] if p["name"] == name)["value"], dtype=float)


def _computed(run, command, name="q"):
    """The engineering value of a TC parameter bound to a step output (``steps.ID.OUTPUT``), from
    report.json: the stack carries it quantised to the parameter's encoding (engine/language/quantise.py),
    which is checked here, and the geometry is checked on the value computed."""
    p = next(p for p in command["parameters"] if p["name"] == name)
    _, step, output = p["binding"].split(".")
    report = json.loads((run / "report.json").read_text())
    value = np.array(next(s for s in report["steps"] if s["id"] == step)["outputs"][output]["value"], dtype=float)
    np.testing.assert_array_equal(np.array(p["value"], dtype=float), quantised(value, p["encoding"]))
    return value


def _los(t):
    r = R_CA + V_REL * (t - T_CA)
    return -r / np.linalg.norm(r)


def test_gsep_reference_attitude_points_x_at_the_earth(invoke, tmp_path):
    result = invoke("dry-run", ROSETTA / "FCP-AC0021.yaml", "--param", "x_axis_option=Earth", "--param", "y_axis_option=SSCE",
                    "--param", "transition_utc=2004-06-01T00:00:00Z", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    attitude, options = _stack(tmp_path / "run")["commands"]
    assert options["command"] == "GUID_MGR.set_guiding_options"
    m = to_matrix(_computed(tmp_path / "run", attitude))
    arc = ephemerides.keplerian_arc(**KEPLER, start_utc="2004-06-01T00:00:00Z", duration_s=480.0, step_s=60.0)
    earth, sun = arc.values[0, :3], arc.values[0, 3:]
    assert np.allclose(m[:, 0], -earth / np.linalg.norm(earth), atol=1e-12)
    normal = np.cross(earth, sun)
    assert np.allclose(m[:, 1], normal / np.linalg.norm(normal), atol=1e-12)  # North: the E x S side
    checks = {c["id"]: c for c in json.loads((tmp_path / "run" / "report.json").read_text())["checks"]}
    assert checks["ssce_earth_distance"]["status"] == "passed"


def test_gsep_ssce_near_the_earth_is_stopped(invoke, tmp_path):
    # S/C 30,000 km from the Earth: SSCE forbidden (RO-MMT-TN-2180 §3.2.2, 40,000 km)
    start = "2005-03-04T12:00:00Z"
    tdb = ephemerides.utc_to_tdb_seconds(start) + 60.0 * np.arange(9)
    sun, earth = ephemerides.sun_earth_positions(tdb)
    sc = earth - sun + np.array([0.0, 30000.0, 0.0])
    path = tmp_path / "near_earth.csv"
    path.write_text("tdb_s,x_km,y_km,z_km\n" + "".join(f"{float(t)!r},{float(x)!r},{float(y)!r},{float(z)!r}\n" for t, (x, y, z) in zip(tdb, sc)))
    result = invoke("dry-run", ROSETTA / "FCP-AC0021.yaml", "--param", "x_axis_option=Earth", "--param", "y_axis_option=SSCE",
                    "--param", f"transition_utc={start}", "--param", "source=file", "--param", f"trajectory_file={path}",
                    "--out", tmp_path / "run")
    assert result.exit_code == 3, result.output
    assert "STOPPED by hold check 'ssce_earth_distance'" in result.output
    assert not (tmp_path / "run" / "tc_stack.json").exists()


def test_afm_exit_attitude_points_z_ast_at_the_asteroid(invoke, tmp_path):
    result = invoke("dry-run", ROSETTA / "FCP-AC0030.yaml", *AFM, "--param", f"q_fpap_exit={Q_AFM_INIT}", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    commands = {c["command"]: c for c in _stack(tmp_path / "run")["commands"]}
    q_exit = _q(commands["GUID_MGR.set_commanded_attitude"])
    assert np.allclose(rotate(q_exit, [0.0, 0.0, 1.0]), _los(T_CA + 1200), atol=1e-9)
    q_init = np.array([float(x) for x in Q_AFM_INIT.split(",")])
    assert np.allclose(rotate(q_init, [0.0, 0.0, 1.0]), _los(T_CA - 1200), atol=1e-9)
    flyby = {p["name"]: p["value"] for p in commands["AFM_GUID.set_flyby_parameters"]["parameters"]}
    assert flyby["t_ca"] == T_CA and flyby["d_min"] == 800e3


def test_afm_discontinuous_fpap_exit_is_stopped(invoke, tmp_path):
    q = np.array([float(x) for x in Q_AFM_INIT.split(",")])
    turned = np.array([math.cos(math.radians(0.02)), math.sin(math.radians(0.02)), 0.0, 0.0])
    from fcp.algorithms.quaternion import qmul

    off = qmul(q, turned)
    result = invoke("dry-run", ROSETTA / "FCP-AC0030.yaml", *AFM, "--param", "q_fpap_exit=" + ",".join(repr(float(x)) for x in off),
                    "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'fpap_afm_continuity'" in result.output


def test_afm_asteroid_on_the_velocity_line_is_a_clear_error(invoke, tmp_path):
    los = ",".join(repr(float(x)) for x in V_REL / np.linalg.norm(V_REL))
    args = [a if not a.startswith("los=") else f"los={los}" for a in AFM]
    result = invoke("dry-run", ROSETTA / "FCP-AC0030.yaml", *args, "--param", f"q_fpap_exit={Q_AFM_INIT}", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert ("los, v_rel: the asteroid is on the velocity line at 2008-09-05T17:38:00.000Z (angle between LOS and V_rel "
            "0.0000 deg from 0/180): no fly-by plane is defined") in result.output
    assert "Traceback" not in result.output


def test_shm_threshold_keeps_the_sun_within_5_deg_beyond_it(invoke, tmp_path):
    result = invoke("dry-run", ROSETTA / "FCP-AC0061.yaml", "--param", "start_utc=2009-11-14T00:00:00Z", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    (command,) = _stack(tmp_path / "run")["commands"]
    distance_km = float(_computed(tmp_path / "run", command, "distance"))
    elements = dict(a_km=3.74e8, e=0.6042, i_rad=math.radians(5.0), raan_rad=math.radians(50.93), argp_rad=0.0,
                    mean_anomaly_rad=math.radians(0.2), epoch_utc="2009-11-13T07:45:00Z")
    arc = ephemerides.keplerian_arc(**elements, start_utc="2009-11-14T00:00:00Z", duration_s=540 * 86400.0, step_s=86400.0)
    z_ecl = np.array([0.0, -math.sin(ephemerides.OBLIQUITY_J2000_RAD), math.cos(ephemerides.OBLIQUITY_J2000_RAD)])
    # independent of fcp.algorithms.guidance: X at the Earth, Y the ecliptic normal made perpendicular to X
    x = -arc.values[:, :3] / np.linalg.norm(arc.values[:, :3], axis=1, keepdims=True)
    y = z_ecl - x * (x @ z_ecl)[:, None]
    y /= np.linalg.norm(y, axis=1, keepdims=True)
    to_sun = -arc.values[:, 3:] / np.linalg.norm(arc.values[:, 3:], axis=1, keepdims=True)
    out_of_xz = np.degrees(np.arcsin(np.abs(np.sum(to_sun * y, axis=1))))
    distance = np.linalg.norm(arc.values[:, :3], axis=1)
    assert np.all(out_of_xz[distance > distance_km] <= 5.0)
    computed = distance_km - 0.05 * 149597870.7  # the upload adds the 0.05 AU margin
    assert np.max(distance[out_of_xz > 5.0]) == np.float64(computed) or math.isclose(np.max(distance[out_of_xz > 5.0]), computed, rel_tol=1e-9)
    assert (tmp_path / "run" / "plots" / "earth_distance.png").exists()


SPM_ELEMENTS = dict(a_km=3.74e8, e=0.6042, i_rad=math.radians(5.0), raan_rad=math.radians(50.93), argp_rad=0.0,
                    mean_anomaly_rad=math.radians(0.2), epoch_utc="2009-11-13T07:45:00Z")


def test_spm_entry_attitude_puts_the_max_inertia_axis_on_the_spin(invoke, tmp_path):
    result = invoke("dry-run", ROSETTA / "FCP-AC0026.yaml", "--param", "entry_utc=2011-06-08T00:00:00Z",
                    "--param", "spin_direction=0.3,0.9,0.3", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    (command,) = _stack(tmp_path / "run")["commands"]
    m = to_matrix(_computed(tmp_path / "run", command, "q_entry"))
    inertia = np.array([[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]])
    axis = np.linalg.eigh(inertia)[1][:, 2]
    axis = axis if axis[0] > 0 else -axis
    spin = np.array([0.3, 0.9, 0.3]) / np.linalg.norm([0.3, 0.9, 0.3])
    assert math.acos(min(1.0, float((m @ axis) @ spin))) < axis[1] ** 2 + 1e-9  # first order, as on board
    arc = ephemerides.keplerian_arc(**SPM_ELEMENTS, start_utc="2011-06-08T00:00:00Z", duration_s=480.0, step_s=60.0)
    earth = -arc.values[0, :3] / np.linalg.norm(arc.values[0, :3])
    assert abs(float((m.T @ earth)[1])) <= abs(axis[1]) + 1e-9  # Earth in the XZ plane up to the y misalignment


def test_spm_spin_along_the_earth_is_a_clear_error(invoke, tmp_path):
    arc = ephemerides.keplerian_arc(**SPM_ELEMENTS, start_utc="2011-06-08T00:00:00Z", duration_s=480.0, step_s=60.0)
    earth = -arc.values[0, :3] / np.linalg.norm(arc.values[0, :3])
    result = invoke("dry-run", ROSETTA / "FCP-AC0026.yaml", "--param", "entry_utc=2011-06-08T00:00:00Z",
                    "--param", "spin_direction=" + ",".join(repr(float(x)) for x in earth),
                    "--param", "min_spin_earth_angle=0", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert ("sc_to_earth, spin_direction: the Earth direction is parallel to the spin direction at "
            "2011-06-08T00:00:00.000Z") in result.output


def test_nsh_plan_table_on_the_checklist_and_initial_sa_angle(invoke, tmp_path):
    result = invoke("dry-run", ROSETTA / "FCP-AC0070.yaml", "--param", "start_utc=2009-11-14T00:00:00Z", "--param", "dead_band=1",
                    "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    (command,) = _stack(tmp_path / "run")["commands"]
    assert command["command"] == "SADE.rotate_and_hold"
    arc = ephemerides.keplerian_arc(**SPM_ELEMENTS, start_utc="2009-11-14T00:00:00Z", duration_s=360 * 86400.0, step_s=86400.0)
    e, s = arc.values[:, :3], arc.values[:, 3:]
    ssce = np.degrees(np.arccos(np.sum(e * s, axis=1) / np.linalg.norm(e, axis=1) / np.linalg.norm(s, axis=1)))
    a = 15.0 - math.sqrt(2) * 2.0 / 2  # G4 minus the +-1 deg excursion
    falling = ssce[1] < ssce[0]
    angle = float(_computed(tmp_path / "run", command, "angle"))
    assert math.isclose(math.degrees(angle), ssce[0] - a if falling else ssce[0] + a, abs_tol=1e-9)
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    table = [line.strip() for line in checklist.splitlines() if line.strip().startswith(("NSH entry:", "re-orientation "))]
    assert table[0].startswith("NSH entry: 2009-11-14T00:00Z (day 0.0)")
    assert len(table) >= 2 and all(" SA angle " in line for line in table)
    assert (tmp_path / "run" / "plots" / "ssce.png").exists()
    assert "<pre>NSH entry: 2009-11-14T00:00Z" in (tmp_path / "run" / "checklist.html").read_text()


def test_nsh_dead_band_beyond_the_g4_limit_is_stopped(invoke, tmp_path):
    result = invoke("dry-run", ROSETTA / "FCP-AC0070.yaml", "--param", "start_utc=2009-11-14T00:00:00Z", "--param", "dead_band=11",
                    "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'dead_band_admissible'" in result.output
