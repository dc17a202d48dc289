"""The procedures that take a trajectory file, run by `fcp dry-run` in a subprocess on a CCSDS OEM
and on the equivalent CSV: the TC stacks are the same — bit for bit when the OEM holds the arc's
dates, within the interpolation error (measured here, and stated in each test) when fcp interpolates
it — and every refused file is one message, exit 1 and no run folder."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from fcp.algorithms import ephemerides as eph

from tests import oem_files
from tests.conftest import REPO
from tests.oem_files import Segment, calendar
from tests.synthetic_orbits import DAY_S, kepler_km, kepler_velocity_km_s, spacecraft_elements

ROSETTA = REPO / "procedures" / "rosetta"
AC0172 = ROSETTA / "FCP-AC0172.yaml"
BASE_0172 = ["--param", "start_utc=2004-06-01T00:00:00Z", "--param", "obt_at_start=8000000", "--param", "t_upload=7990000"]
ORBIT = spacecraft_elements(1.4e8)
KM = 1.0


def fcp(tmp_path, *args) -> subprocess.CompletedProcess:
    env = {**os.environ, "FCP_ARCHIVE": str(tmp_path / "archive.sqlite")}
    return subprocess.run([sys.executable, "-m", "fcp", *map(str, args)], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)


def commands(run) -> list[dict]:
    return json.loads((run / "tc_stack.json").read_text())["commands"]


def states(tdb_s):
    return np.hstack([kepler_km(tdb_s, **ORBIT), kepler_velocity_km_s(tdb_s, **ORBIT)])


def write_csv(path, tdb_s):
    xyz = kepler_km(tdb_s, **ORBIT)
    path.write_text("tdb_s,x_km,y_km,z_km\n" + "".join(
        f"{float(t)!r},{float(x)!r},{float(y)!r},{float(z)!r}\n" for t, (x, y, z) in zip(tdb_s, xyz)))
    return path


def arc_dates(start_utc, duration_s, step_s):
    return eph.utc_to_tdb_seconds(start_utc) + step_s * np.arange(int(duration_s // step_s) + 1)


def parameter_values(command) -> dict:
    return {p["name"]: np.asarray(p["value"], dtype=float) for p in command["parameters"]
            if not isinstance(p["value"], str) and not (isinstance(p["value"], list) and p["value"] and isinstance(p["value"][0], str))}


@pytest.mark.slow
def test_ac0172_oem_on_the_arc_grid_kvn_and_xml_give_the_csv_stack_bit_for_bit(tmp_path):
    import oem

    tdb = arc_dates("2004-06-01T00:00:00Z", 14 * DAY_S, 3600.0)
    csv = write_csv(tmp_path / "trajectory.csv", tdb)
    kvn = oem_files.write(tmp_path / "trajectory.oem", [
        Segment([oem_files.tdb_text(t) for t in tdb], states(tdb), system="TDB", interpolation="HERMITE", degree=5)])
    xml = tmp_path / "trajectory.xml"
    oem.OrbitEphemerisMessage.convert(kvn, xml, "xml")  # the reader's writer: epochs to the microsecond
    stacks = []
    for name, path in (("csv", csv), ("kvn", kvn), ("xml", xml)):
        done = fcp(tmp_path, "dry-run", AC0172, "--param", "source=file", "--param", f"trajectory_file={path}",
                   *BASE_0172, "--out", tmp_path / name)
        assert done.returncode == 0, done.stdout + done.stderr
        stacks.append(commands(tmp_path / name))
    assert stacks[1] == stacks[0] and stacks[2] == stacks[0]


@pytest.mark.slow
def test_ac0172_interpolated_oem_gives_the_csv_stack_within_the_interpolation_error(tmp_path):
    # the OEM every 12 h (LAGRANGE 5), starting 5 h 17 min before the arc: no arc date is a state
    # date.  Position change over the arc (in-process, same reader): about 1e-3 km here, mostly the
    # 50 us by which astropy (which dated the states) and fcp disagree on TDB, then the truncation; the
    # Chebyshev least-squares coefficients move by at most twice the largest position change, plus
    # one MIL-STD-1750A step (2^-23 relative) where the rounding falls the other way.
    tdb = arc_dates("2004-06-01T00:00:00Z", 14 * DAY_S, 3600.0)
    csv = write_csv(tmp_path / "trajectory.csv", tdb)
    epochs = calendar("2004-05-31T18:43:00", 12 * 3600.0, 31)
    path = oem_files.write(tmp_path / "trajectory.oem", [
        Segment(epochs, states(oem_files.tdb_seconds(epochs, "UTC")), interpolation="LAGRANGE", degree=5)])
    from_oem = eph.trajectory_arc(path, "2004-06-01T00:00:00Z", 14 * DAY_S, 3600.0)
    from_csv = eph.trajectory_arc(csv, "2004-06-01T00:00:00Z", 14 * DAY_S, 3600.0)
    interpolation_error = float(np.max(np.abs(from_oem.values - from_csv.values)))
    # the dating agreement of astropy (which dated the states) and fcp: 50 us at 36 km/s
    assert 1e-4 * KM < interpolation_error < 0.05 * KM + 50e-6 * 36.0 * KM
    runs = {}
    for name, trajectory in (("csv", csv), ("oem", path)):
        done = fcp(tmp_path, "dry-run", AC0172, "--param", "source=file", "--param", f"trajectory_file={trajectory}",
                   *BASE_0172, "--out", tmp_path / name)
        assert done.returncode == 0, done.stdout + done.stderr
        runs[name] = parameter_values(commands(tmp_path / name)[0])
    a, b = runs["oem"], runs["csv"]
    for name in ("nb_segments", "segment_start_time", "segment_end_time", "deg_earth", "deg_sun", "tc_date"):
        np.testing.assert_array_equal(a[name], b[name])
    for name in (f"coeff_{body}_to_sc_pos_{axis}" for body in ("earth", "sun") for axis in "xyz"):
        bound = 2 * interpolation_error + np.abs(b[name]) * 2.0**-23
        assert np.all(np.abs(a[name] - b[name]) <= bound), name


@pytest.mark.slow
def test_ac0021_geocentric_hermite_oem_gives_the_heliocentric_csv_attitude(tmp_path):
    # GSEP transition: positions every 60 s over 480 s.  The OEM is geocentric ICRF every 10 min
    # (HERMITE 5, geocentric velocities); DE421 brings it to the Sun.  The attitude depends on the
    # Earth and Sun directions: a position error d at distance r turns them by d / r rad.
    start = "2004-06-01T00:00:00Z"
    tdb = arc_dates(start, 480.0, 60.0)
    csv = write_csv(tmp_path / "trajectory.csv", tdb)
    epochs = calendar("2004-05-31T23:20:00", 600.0, 10)
    t = oem_files.tdb_seconds(epochs, "UTC")

    def earth_state(x):
        sun, earth = eph.sun_earth_positions(x)
        ahead, behind = (np.subtract(*eph.sun_earth_positions(x + d)[::-1]) for d in (0.5, -0.5))
        return np.hstack([earth - sun, ahead - behind])

    path = oem_files.write(tmp_path / "trajectory.oem", [
        Segment(epochs, states(t) - earth_state(t), center="EARTH", frame="ICRF", interpolation="HERMITE", degree=5)])
    from_oem, from_csv = (eph.trajectory_arc(p, start, 480.0, 60.0) for p in (path, csv))
    error = float(np.max(np.abs(from_oem.values - from_csv.values)))
    assert error < 50e-6 * 36.0 * KM  # dating agreement only: Hermite 5 on 10 min steps is exact to a micrometre
    turn = 2 * error / min(from_csv.earth_distance_km, from_csv.sun_distance_km)
    values = []
    for name, trajectory in (("csv", csv), ("oem", path)):
        done = fcp(tmp_path, "dry-run", ROSETTA / "FCP-AC0021.yaml", "--param", "x_axis_option=Earth",
                   "--param", "y_axis_option=SSCE", "--param", f"transition_utc={start}", "--param", "source=file",
                   "--param", f"trajectory_file={trajectory}", "--out", tmp_path / name)
        assert done.returncode == 0, done.stdout + done.stderr
        values.append({c["command"]: parameter_values(c) for c in commands(tmp_path / name)})
    np.testing.assert_allclose(values[1]["GUID_MGR.set_commanded_attitude"]["q"],
                               values[0]["GUID_MGR.set_commanded_attitude"]["q"], rtol=0, atol=turn + 1e-15)
    assert values[1].keys() == values[0].keys()


@pytest.mark.slow
def test_ac0061_three_segment_oem_gives_the_csv_threshold(tmp_path):
    # 540 days at 1 day: three segments (heliocentric, barycentric ICRF, heliocentric HERMITE), TDB,
    # every 2 days; the SHM threshold (AU) moves by the position error over 1 au at most
    start = "2009-11-14T00:00:00Z"
    tdb = arc_dates(start, 540 * DAY_S, DAY_S)
    csv = write_csv(tmp_path / "trajectory.csv", tdb)
    bounds = [tdb[0], tdb[180], tdb[360], tdb[-1]]  # useable windows meeting at arc dates
    segments = []
    for k, (lo, hi) in enumerate(zip(bounds, bounds[1:])):
        t = np.arange(lo - 6 * DAY_S, hi + 6 * DAY_S + 1.0, 2 * DAY_S)
        s = states(t)
        if k == 1:
            s = s + np.hstack([eph.sun_earth_positions(t).sun_ssb_km, np.zeros((t.size, 3))])
        segments.append(Segment([oem_files.tdb_text(x) for x in t], s, system="TDB",
                                center="SOLAR SYSTEM BARYCENTER" if k == 1 else "SUN", frame="ICRF" if k == 1 else "EME2000",
                                interpolation="HERMITE" if k == 2 else "LAGRANGE", degree=7,
                                useable=(oem_files.tdb_text(lo), oem_files.tdb_text(hi))))
    path = oem_files.write(tmp_path / "trajectory.oem", segments)
    from_oem, from_csv = (eph.trajectory_arc(p, start, 540 * DAY_S, DAY_S) for p in (path, csv))
    error = float(np.max(np.abs(from_oem.values - from_csv.values)))
    assert error < 0.01 * KM
    values = []
    for name, trajectory in (("csv", csv), ("oem", path)):
        done = fcp(tmp_path, "dry-run", ROSETTA / "FCP-AC0061.yaml", "--param", f"start_utc={start}",
                   "--param", "source=file", "--param", f"trajectory_file={trajectory}", "--out", tmp_path / name)
        assert done.returncode == 0, done.stdout + done.stderr
        values.append(parameter_values(commands(tmp_path / name)[0]))
    (name,) = values[0].keys()
    assert math.isclose(values[1][name], values[0][name], rel_tol=0, abs_tol=2 * error / 1.495978707e8 + 1e-15)


@pytest.mark.slow
@pytest.mark.parametrize("edit, message", [
    (None, "{path}: the arc date 2004-06-11T01:00:00.000Z (867600 s after the arc start) is outside the trajectory, "
           "which covers segment 1 (line 5) from 2004-06-01T00:00:00.000000 to 2004-06-11T00:00:00.000000 UTC (give a "
           "trajectory over the whole arc, or shorten the arc)"),
    (("CENTER_NAME = SUN", "CENTER_NAME = MARS"),
     "{path}: segment 1 (line 5), used from the arc date 2004-06-01T00:00:00.000Z (0 s after the arc start): expected "
     "CENTER_NAME SUN, EARTH or SOLAR SYSTEM BARYCENTER (the bodies DE421 brings to the Sun), found 'MARS' (ask flight "
     "dynamics for a heliocentric trajectory)"),
    (("META_STOP", "META_STOP\nMETA_STOP"),
     "{path}:{line}: expected a state 'EPOCH X Y Z X_DOT Y_DOT Z_DOT' (6 or 9 numbers after the epoch) (CCSDS "
     "502.0-B), found a line that is not one"),
])
def test_refused_oem_through_dry_run(tmp_path, edit, message):
    epochs = calendar("2004-06-01T00:00:00", 6 * 3600.0, 61 if edit else 41)  # 15 days, or 10 for a 14-day arc
    path = oem_files.write(tmp_path / "trajectory.oem", [Segment(epochs, states(oem_files.tdb_seconds(epochs, "UTC")))])
    line = None
    if edit:
        text = path.read_text()
        path.write_text(text.replace(*edit, 1))
        line = oem_files.line_of(path, "META_STOP") + 1
    done = fcp(tmp_path, "dry-run", AC0172, "--param", "source=file", "--param", f"trajectory_file={path}",
               *BASE_0172, "--out", tmp_path / "run")
    assert done.returncode == 1, done.stdout + done.stderr
    assert done.stdout + done.stderr == (f"{AC0172}:101: step 'file' (ephemerides.trajectory_arc): "
                                         + message.format(path=path, line=line) + "\n")
    assert not (tmp_path / "run").exists()
