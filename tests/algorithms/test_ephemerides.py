"""Ephemerides inputs of TC(172,97) (RO-MMT-TN-2180 §5.2.2.1): DE421, UTC->TDB, S/C trajectories."""
from __future__ import annotations

import datetime as dt
import math

import numpy as np
import pytest
from scipy import integrate, optimize

from fcp.algorithms import ephemerides as eph
from fcp.algorithms import timescales
from fcp.algorithms.errors import AlgorithmInputError

AU_KM = 149_597_870.7  # IAU 2012 B2, exact
KM = 1.0
METER = 1e-3 * KM
SECOND = 1.0
HOUR = 3600.0 * SECOND
DAY = 86400.0 * SECOND


def earth_sun_distance_km(tdb_s):
    sun, earth = eph.sun_earth_positions(tdb_s)
    return np.linalg.norm(earth - sun, axis=1)


def extremum_of_distance(first_utc: str, last_utc: str, sign: float) -> tuple[float, float]:
    """(TDB s, km) of the minimum (sign=+1) or maximum (sign=-1) Earth-Sun distance in a window:
    hourly scan, then a bounded 1-D refinement around the best hour."""
    start, end = eph.utc_to_tdb_seconds([first_utc, last_utc])
    grid = np.arange(start, end, HOUR)
    best = grid[np.argmin(sign * earth_sun_distance_km(grid))]
    result = optimize.minimize_scalar(lambda t: sign * earth_sun_distance_km(t)[0],
                                      bounds=(best - 2 * HOUR, best + 2 * HOUR), method="bounded",
                                      options={"xatol": 1.0 * SECOND})
    return result.x, sign * result.fun


# --- DE421 against independent values ---------------------------------------------------------
# Perihelion and aphelion of 2020 as published by the US Naval Observatory (Astronomical
# Applications Dept., "Earth's Seasons and Apsides") and by the IMCCE, widely reproduced (e.g.
# timeanddate.com): perihelion 2020-01-05 07:48 UTC at 0.9832436 au (147,091,144 km), aphelion
# 2020-07-04 11:35 UTC at 1.0166943 au.  The published times are rounded to the minute.

def test_de421_perihelion_2020_matches_usno():
    when_tdb, distance_km = extremum_of_distance("2020-01-01T00:00:00Z", "2020-02-01T00:00:00Z", +1)
    assert abs(when_tdb - eph.utc_to_tdb_seconds("2020-01-05T07:48:00Z")) < 1 * HOUR
    assert abs(distance_km - 147_091_144 * KM) < 1_000 * KM
    assert abs(distance_km - 0.9832436 * AU_KM) < 1_000 * KM


def test_de421_aphelion_2020_matches_usno():
    when_tdb, distance_km = extremum_of_distance("2020-06-20T00:00:00Z", "2020-07-20T00:00:00Z", -1)
    assert abs(when_tdb - eph.utc_to_tdb_seconds("2020-07-04T11:35:00Z")) < 1 * HOUR
    assert abs(distance_km - 1.0166943 * AU_KM) < 1_000 * KM


def test_earth_moon_barycentre_offset():
    """|Earth - EMB| averages ~4,670 km (mean lunar distance 384,400 km / (1 + 81.30)), and the
    Earth sits opposite the Moon at 1/81.30057 of its EMB distance (DE421 Earth/Moon mass ratio)."""
    de = eph.load_de421()
    start = eph.utc_to_tdb_seconds("2020-01-01T00:00:00Z")
    t = start + np.linspace(0.0, 365.25 * DAY, 2000)
    earth = de.position_km(eph.EMB, eph.EARTH, t)
    moon = de.position_km(eph.EMB, eph.MOON, t)
    offset = np.linalg.norm(earth, axis=1)
    assert abs(offset.mean() - 4_670 * KM) < 50 * KM
    assert offset.min() > 4_300 * KM and offset.max() < 4_950 * KM
    np.testing.assert_allclose(earth, -moon / 81.30057, atol=1 * METER)


def test_sun_earth_positions_is_earth_emb_sum_and_vectorised():
    de = eph.load_de421()
    t = np.array([0.0, 1.0e8, -3.0e8])
    sun, earth = eph.sun_earth_positions(t)
    assert sun.shape == earth.shape == (3, 3)
    emb = de.position_km(eph.SSB, eph.EMB, t)
    np.testing.assert_allclose(earth, emb + de.position_km(eph.EMB, eph.EARTH, t), atol=1e-6 * KM)
    _, one_earth = eph.sun_earth_positions(1.0e8)
    np.testing.assert_array_equal(one_earth[0], earth[1])
    # the Sun is within ~2 solar radii of the SSB
    assert np.all(np.linalg.norm(sun, axis=1) < 2.2e6 * KM)


def test_load_de421_is_cached():
    assert eph.load_de421() is eph.load_de421()
    assert eph.load_de421().path.name == "de421.bsp"


def test_time_outside_de421_coverage():
    with pytest.raises(AlgorithmInputError) as err:
        eph.sun_earth_positions([0.0, 2.0e9, 3.0e9])
    assert str(err.value) == (
        "tdb_s: expected times within DE421 coverage [-3169195200, 1696852800] s TDB from J2000 "
        "(1899-07-29 .. 2053-10-09), got 2 outside, first 2000000000 s (use times within the "
        "coverage)")


def test_sun_earth_positions_rejects_nan_and_2d():
    with pytest.raises(AlgorithmInputError, match=r"^tdb_seconds_from_j2000: expected finite "
                                                  r"times, got 1 non-finite$"):
        eph.sun_earth_positions([0.0, math.nan])
    with pytest.raises(AlgorithmInputError, match=r"expected shape \(N,\), got \(2, 2\)$"):
        eph.sun_earth_positions(np.zeros((2, 2)))


# --- UTC -> TDB ---------------------------------------------------------------------------------

def test_leap_second_table_around_the_last_leap_second():
    assert eph.tai_minus_utc_s("2017-01-01T00:00:00Z") == 37
    assert eph.tai_minus_utc_s("2016-12-31T23:59:59Z") == 36
    assert eph.tai_minus_utc_s("2016-12-31T23:59:60.5Z") == 36
    assert eph.tai_minus_utc_s("1972-01-01T00:00:00Z") == 10
    assert eph.tai_minus_utc_s("1999-01-01T00:00:00Z") == 32
    with pytest.warns(timescales.LeapSecondTableWarning, match="beyond the validity of the leap-second table"):
        assert eph.tai_minus_utc_s("2030-06-01T00:00:00Z") == 37  # the last value, with a warning
    np.testing.assert_array_equal(
        eph.tai_minus_utc_s(["2012-06-30T23:59:59Z", "2012-07-01T00:00:00Z"]), [34, 35])


def test_leap_second_lengthens_the_utc_minute():
    before, leap, after = eph.utc_to_tdb_seconds(
        ["2016-12-31T23:59:59Z", "2016-12-31T23:59:60Z", "2017-01-01T00:00:00Z"])
    assert after - before == pytest.approx(2.0 * SECOND, abs=1e-6)
    assert after - leap == pytest.approx(1.0 * SECOND, abs=1e-6)


def test_j2000_epoch_in_utc():
    """J2000 = 2000-01-01T12:00:00 TT = 11:58:55.816 UTC (TAI - UTC = 32 s); TDB - TT < 2 ms."""
    assert abs(eph.utc_to_tdb_seconds("2000-01-01T11:58:55.816Z")) < 2e-3 * SECOND


def test_tdb_minus_tt_periodic_term():
    """TDB - TT is +1.657 ms near g = 90 deg (early April) and -1.657 ms near g = 270 deg."""
    days = np.arange(0.0, 366.0)
    utc = [(dt.datetime(2021, 1, 1, tzinfo=dt.timezone.utc) + dt.timedelta(days=d)) for d in days]
    tdb = eph.utc_to_tdb_seconds(utc)
    tt = (dt.datetime(2021, 1, 1) - dt.datetime(2000, 1, 1, 12)).total_seconds() + 37 + 32.184
    tdb_minus_tt = tdb - (tt + days * DAY)
    assert tdb_minus_tt.max() == pytest.approx(1.657e-3, abs=1e-6)
    assert tdb_minus_tt.min() == pytest.approx(-1.657e-3, abs=1e-6)
    assert 60 < days[np.argmax(tdb_minus_tt)] < 120


def test_datetime_and_string_agree():
    moment = dt.datetime(2020, 1, 5, 7, 48, 0, 250000, tzinfo=dt.timezone.utc)
    assert eph.utc_to_tdb_seconds(moment) == eph.utc_to_tdb_seconds("2020-01-05T07:48:00.25Z")
    shifted = moment.astimezone(dt.timezone(dt.timedelta(hours=2)))
    assert eph.utc_to_tdb_seconds(shifted) == eph.utc_to_tdb_seconds(moment)


@pytest.mark.parametrize("value, message", [
    ("1971-12-31T23:59:59Z",
     "utc: UTC date '1971-12-31T23:59:59Z' is before 1972-01-01T00:00:00Z, the start of the "
     "leap-second table (before 1972 UTC had fractional-second steps and a rate offset); "
     "give TDB seconds directly"),
    ("2020-01-05T07:48:00",
     "utc: UTC date '2020-01-05T07:48:00' must end with Z (ISO 8601, e.g. 2004-03-02T07:17:44.5Z)"),
    ("2020-02-30T00:00:00Z",
     "utc: '2020-02-30T00:00:00Z' is not an ISO 8601 date: day is out of range for month "
     "(expected e.g. 2004-03-02T07:17:44.5Z)"),
    ("2020-12-31T23:59:60Z",
     "utc: '2020-12-31T23:59:60Z' is not a valid UTC time of day (seconds = 60 exist only "
     "in the last minute of a leap-second day, such as 2016-12-31T23:59:60Z)"),
    (dt.datetime(2020, 1, 1),
     "utc: expected a timezone-aware UTC datetime, got the naive 2020-01-01T00:00:00 (UTC and "
     "on-board time are distinct: pass tzinfo=datetime.timezone.utc)"),
])
def test_bad_utc(value, message):
    with pytest.raises(AlgorithmInputError) as err:
        eph.utc_to_tdb_seconds(value)
    assert str(err.value) == message


# --- trajectory CSV -----------------------------------------------------------------------------

def write(tmp_path, text: str):
    path = tmp_path / "trajectory.csv"
    path.write_text(text, encoding="utf-8")
    return path


def test_read_trajectory_csv_utc_and_tdb(tmp_path):
    path = write(tmp_path, "# Rosetta, heliocentric J2000 equatorial\n"
                           "utc, x_km, y_km, z_km\n"
                           "2020-01-01T00:00:00Z,1.5e8,0,0\n"
                           "\n"
                           "2020-01-01T01:00:00Z,1.5e8,1000.5,-2\n")
    trajectory = eph.read_trajectory_csv(path)
    np.testing.assert_array_equal(
        trajectory.tdb_s, eph.utc_to_tdb_seconds(["2020-01-01T00:00:00Z", "2020-01-01T01:00:00Z"]))
    np.testing.assert_array_equal(trajectory.sc_helio_km, [[1.5e8, 0, 0], [1.5e8, 1000.5, -2]])
    assert trajectory.source == str(path)
    tdb = eph.read_trajectory_csv(write(tmp_path, "tdb_s,x_km,y_km,z_km\n0,1,2,3\n60,4,5,6\n"))
    np.testing.assert_array_equal(tdb.tdb_s, [0.0, 60.0])


@pytest.mark.parametrize("text, message", [
    ("t,x,y,z\n0,1,2,3\n",
     "{path}:1: expected the header 'utc,x_km,y_km,z_km' or 'tdb_s,x_km,y_km,z_km', found a first row "
     "of 4 fields with other names (positions are heliocentric J2000 equatorial in km; rename the columns)"),
    ("tdb_s,x_km,y_km,z_km\n0,1,2,3\n60,1,2,3\n60,1,2,3\n",
     "{path}:4: expected strictly increasing times, found the time of line 3 again (remove one of the "
     "two rows)"),
    ("utc,x_km,y_km,z_km\n2020-01-01T00:00:00Z,1,2,3\n2020-01-01T00:00:00.000Z,1,2,3\n",
     "{path}:3: expected strictly increasing times, found the time of line 2 again (remove one of the "
     "two rows)"),
    ("tdb_s,x_km,y_km,z_km\n0,1,2,3\n120,1,2,3\n# comment\n60,1,2,3\n",
     "{path}:5: expected strictly increasing times, found a time before that of line 3 (sort the "
     "rows by time)"),
    ("tdb_s,x_km,y_km,z_km\n0,1,2,3\n60,1,nan,3\n",
     "{path}:3: expected a finite number in column y_km, found NaN or infinity (fill the gap or "
     "remove the row)"),
    ("tdb_s,x_km,y_km,z_km\n0,1,2,3\n60,1,,3\n",
     "{path}:3: expected a number in column y_km, found an empty cell"),
    ("tdb_s,x_km,y_km,z_km\n0,1,2,3\n60,1,secret,3\n",
     "{path}:3: expected a number in column y_km, found a cell that is not a number"),
    ("tdb_s,x_km,y_km,z_km\n0,1,2,3\n60,1,2\n",
     "{path}:3: expected 4 fields (tdb_s,x_km,y_km,z_km), found 3 (one time and three coordinates "
     "per row)"),
    ("utc,x_km,y_km,z_km\n2020-01-01 00:00:00,1,2,3\n",
     "{path}:2: expected an ISO 8601 UTC time with Z in column utc (such as 2020-01-05T07:48:00Z, on "
     "or after 1972), found a cell that is not one"),
    ("tdb_s,x_km,y_km,z_km\n0,1,2,3\n",
     "{path}: expected at least 2 trajectory rows, found 1 (give the trajectory over the whole "
     "ephemerides window)"),
    ("# nothing\n",
     "{path}: expected a header 'utc,x_km,y_km,z_km' or 'tdb_s,x_km,y_km,z_km', found an empty "
     "file"),
])
def test_read_trajectory_csv_errors(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(AlgorithmInputError) as err:
        eph.read_trajectory_csv(path)
    assert str(err.value) == message.format(path=path)


def test_trajectory_errors_never_quote_the_file(tmp_path):
    # the path is a procedure parameter: pointed at a file that is not a trajectory (a password
    # file), the message must not print its content
    path = tmp_path / "passwd"
    path.write_text("root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n")
    with pytest.raises(AlgorithmInputError) as err:
        eph.read_trajectory_csv(path)
    assert str(err.value) == (
        f"{path}:1: expected the header 'utc,x_km,y_km,z_km' or 'tdb_s,x_km,y_km,z_km', found a first row "
        "of 1 field with other names (positions are heliocentric J2000 equatorial in km; rename the columns)")


def test_a_fifo_or_a_device_is_refused_as_trajectory(tmp_path):
    import os

    fifo = tmp_path / "trajectory.csv"
    os.mkfifo(fifo)
    with pytest.raises(AlgorithmInputError) as err:
        eph.read_trajectory_csv(fifo)
    assert str(err.value) == (
        f"{fifo}: expected a regular trajectory file (CSV or CCSDS OEM), got a FIFO (named pipe) (give the path of the file)")
    with pytest.raises(AlgorithmInputError) as err:
        eph.read_trajectory_csv("/dev/zero")
    assert str(err.value) == (
        "/dev/zero: expected a regular trajectory file (CSV or CCSDS OEM), got a device or special file (give the path of the file)")


def test_a_trajectory_over_the_size_bound_is_refused(tmp_path, monkeypatch):
    path = write(tmp_path, "tdb_s,x_km,y_km,z_km\n" + "".join(f"{60 * k},1,2,3\n" for k in range(100)))
    size = path.stat().st_size
    with pytest.raises(AlgorithmInputError) as err:
        eph.read_trajectory_csv(path, max_bytes=1000)
    assert str(err.value) == (
        f"{path}: expected a trajectory file of at most 1000 bytes, got {size} bytes (sample the trajectory "
        "on the arc's grid only, or raise the bound with FCP_MAX_TRAJECTORY_SIZE=SIZE)")
    monkeypatch.setenv("FCP_MAX_TRAJECTORY_SIZE", "1K")
    with pytest.raises(AlgorithmInputError):
        eph.read_trajectory_csv(path)
    monkeypatch.setenv("FCP_MAX_TRAJECTORY_SIZE", "2K")
    assert eph.read_trajectory_csv(path).tdb_s.size == 100


def test_read_trajectory_csv_missing_file(tmp_path):
    path = tmp_path / "missing.csv"
    with pytest.raises(AlgorithmInputError) as err:
        eph.read_trajectory_csv(path)
    assert str(err.value) == (
        f"{path}: expected a readable trajectory file (CSV or CCSDS OEM), got No such file or directory "
        "(check the path)")


# --- Keplerian propagation ----------------------------------------------------------------------

ROSETTA_LIKE = eph.KeplerianElements(a_km=1.6 * AU_KM, e=0.35, i_rad=0.12, raan_rad=1.1,
                                     argp_rad=2.3, mean_anomaly_rad=0.4, epoch_tdb_s=6.0e8)


def test_circular_orbit_returns_to_start_after_one_period():
    elements = eph.KeplerianElements(1.0 * AU_KM, 0.0, 0.3, 0.5, 0.0, 1.0, 0.0)
    period = 2.0 * math.pi * math.sqrt(elements.a_km**3 / eph.MU_SUN_KM3_S2)
    assert period == pytest.approx(365.2568983 * DAY, rel=1e-6)  # Gaussian year, 1 au
    start, half, end = eph.keplerian_positions(elements, [10.0, 10.0 + period / 2, 10.0 + period])
    np.testing.assert_allclose(end, start, rtol=0, atol=1 * METER)
    np.testing.assert_allclose(half, -start, rtol=0, atol=1 * METER)
    radii = np.linalg.norm(eph.keplerian_positions(elements, np.linspace(0, period, 50)), axis=1)
    np.testing.assert_allclose(radii, AU_KM, rtol=0, atol=1 * METER)


def test_energy_and_angular_momentum_are_conserved():
    el = ROSETTA_LIKE
    r, v = eph.keplerian_state(el, el.epoch_tdb_s + np.linspace(-400, 400, 801) * DAY)
    energy = 0.5 * np.sum(v**2, axis=1) - eph.MU_SUN_KM3_S2 / np.linalg.norm(r, axis=1)
    np.testing.assert_allclose(energy, -eph.MU_SUN_KM3_S2 / (2 * el.a_km), rtol=1e-12)
    h = np.cross(r, v)
    h_expected = math.sqrt(eph.MU_SUN_KM3_S2 * el.a_km * (1 - el.e**2))
    np.testing.assert_allclose(np.linalg.norm(h, axis=1), h_expected, rtol=1e-12)
    np.testing.assert_allclose(h, np.broadcast_to(h[0], h.shape), rtol=0, atol=1e-10 * h_expected)


def test_elements_are_ecliptic_rotated_to_equatorial():
    """The orbit normal in ecliptic axes is (sin i sin Omega, -sin i cos Omega, cos i), and the
    perihelion (M = 0) lies at a (1 - e) along P; equatorial -> ecliptic is R1(+eps)."""
    el = ROSETTA_LIKE._replace(mean_anomaly_rad=0.0)
    r, v = eph.keplerian_state(el, [el.epoch_tdb_s])
    eps = math.radians(23.0 + 26.0 / 60 + 21.448 / 3600)
    equatorial_to_ecliptic = np.array([[1, 0, 0], [0, math.cos(eps), math.sin(eps)],
                                       [0, -math.sin(eps), math.cos(eps)]])
    normal = equatorial_to_ecliptic @ np.cross(r[0], v[0])
    normal /= np.linalg.norm(normal)
    i, node, w = el.i_rad, el.raan_rad, el.argp_rad
    np.testing.assert_allclose(
        normal, [math.sin(i) * math.sin(node), -math.sin(i) * math.cos(node), math.cos(i)],
        atol=1e-14)
    perihelion = equatorial_to_ecliptic @ r[0]
    node_direction = np.array([math.cos(node), math.sin(node), 0.0])
    assert np.linalg.norm(perihelion) == pytest.approx(el.a_km * (1 - el.e), rel=1e-14)
    assert math.acos(perihelion @ node_direction / np.linalg.norm(perihelion)) == \
        pytest.approx(w, abs=1e-12)


def test_keplerian_matches_two_body_integration_over_30_days():
    el = ROSETTA_LIKE
    t = el.epoch_tdb_s + np.linspace(0.0, 30.0 * DAY, 31)
    r, v = eph.keplerian_state(el, t)

    def two_body(_, y):
        position = y[:3]
        return np.concatenate([y[3:], -eph.MU_SUN_KM3_S2 * position / np.linalg.norm(position)**3])

    solution = integrate.solve_ivp(two_body, (t[0], t[-1]), np.concatenate([r[0], v[0]]),
                                   method="DOP853", t_eval=t, rtol=1e-13, atol=1e-9)
    assert solution.success
    error_km = np.linalg.norm(solution.y[:3].T - r, axis=1)
    assert error_km.max() < 1 * METER


def test_kepler_equation_solved_for_high_eccentricity():
    rng = np.random.default_rng(20240501)
    for e in (0.0, 0.5, 0.9, 0.99, 0.999999):
        m = rng.uniform(-20.0, 20.0, 2000)
        ecc = eph._solve_kepler(m, e)
        residual = np.remainder(ecc - e * np.sin(ecc) - m + np.pi, 2 * np.pi) - np.pi
        assert np.max(np.abs(residual)) < 1e-12


def test_elements_as_mapping():
    as_dict = ROSETTA_LIKE._asdict()
    np.testing.assert_array_equal(eph.keplerian_positions(as_dict, [6.0e8, 6.1e8]),
                                  eph.keplerian_positions(ROSETTA_LIKE, [6.0e8, 6.1e8]))


@pytest.mark.parametrize("change, message", [
    ({"e": 1.2},
     "elements.e: expected an elliptic orbit, 0 <= e < 1, got e = 1.2 (parabolic and hyperbolic "
     "orbits are not propagated here: give the trajectory as a CSV file instead)"),
    ({"e": 1.0},
     "elements.e: expected an elliptic orbit, 0 <= e < 1, got e = 1 (parabolic and hyperbolic "
     "orbits are not propagated here: give the trajectory as a CSV file instead)"),
    ({"a_km": -1.0}, "elements.a_km: expected a positive semi-major axis in km, got -1"),
    ({"i_rad": math.nan}, "elements: expected finite values, got non-finite ['i_rad']"),
])
def test_bad_elements(change, message):
    with pytest.raises(AlgorithmInputError) as err:
        eph.keplerian_positions(ROSETTA_LIKE._replace(**change), [0.0])
    assert str(err.value) == message


def test_elements_mapping_with_wrong_keys():
    elements = dict(ROSETTA_LIKE._asdict(), inclination_deg=7.0)
    del elements["i_rad"]
    with pytest.raises(AlgorithmInputError) as err:
        eph.keplerian_positions(elements, [0.0])
    assert str(err.value) == (
        "elements: expected the keys a_km, e, i_rad, raan_rad, argp_rad, mean_anomaly_rad, "
        "epoch_tdb_s, got missing ['i_rad'] and unknown ['inclination_deg'] (angles in rad, a in "
        "km, epoch in TDB s)")


# --- the profile X of §5.2.2.1 ------------------------------------------------------------------

def test_relative_directions_layout():
    """Columns 0-2: Earth->S/C = S/C - Earth (heliocentric); columns 3-5: Sun->S/C = S/C."""
    t = eph.utc_to_tdb_seconds(["2020-01-05T07:48:00Z", "2020-07-04T11:35:00Z"])
    sun, earth = eph.sun_earth_positions(t)
    earth_helio = earth - sun
    offset = np.array([1.0e6, -2.0e5, 3.0e4])
    values = eph.relative_directions(t, earth_helio + offset)
    assert values.shape == (2, 6)
    np.testing.assert_allclose(values[:, :3], np.broadcast_to(offset, (2, 3)), atol=1e-6 * KM)
    np.testing.assert_array_equal(values[:, 3:], earth_helio + offset)
    # a S/C at the Sun's centre sees the Earth... from the Sun: Earth->S/C = -(Earth - Sun)
    at_sun = eph.relative_directions(t, np.zeros((2, 3)))
    np.testing.assert_allclose(np.linalg.norm(at_sun[:, :3], axis=1), [147_091_144, 152_095_295],
                               atol=1_000 * KM)


def test_relative_directions_from_kepler_and_csv_agree(tmp_path):
    t = ROSETTA_LIKE.epoch_tdb_s + np.arange(0.0, 5 * DAY, DAY)
    sc = eph.keplerian_positions(ROSETTA_LIKE, t)
    path = tmp_path / "trajectory.csv"
    rows = "".join(",".join(repr(float(v)) for v in (ti, *xyz)) + "\n" for ti, xyz in zip(t, sc))
    path.write_text("tdb_s,x_km,y_km,z_km\n" + rows, encoding="utf-8")
    trajectory = eph.read_trajectory_csv(path)
    np.testing.assert_array_equal(eph.relative_directions(trajectory.tdb_s, trajectory.sc_helio_km),
                                  eph.relative_directions(t, sc))


def test_relative_directions_bad_shapes():
    with pytest.raises(AlgorithmInputError) as err:
        eph.relative_directions([0.0, 60.0], np.zeros((3, 3)))
    assert str(err.value) == \
        "sc_helio_km: expected shape (2, 3) (one position per time), got (3, 3)"
    with pytest.raises(AlgorithmInputError) as err:
        eph.relative_directions([0.0, 60.0], [[1.0, 2.0, 3.0], [1.0, math.inf, 3.0]])
    assert str(err.value) == (
        "sc_helio_km: expected finite positions, got non-finite values in 1 rows, first row 1 "
        "(fill the gaps in the trajectory)")


def test_arc_of_too_many_samples_is_refused_before_allocating():
    elements = dict(a_km=2.0e8, e=0.25, i_rad=0.01, raan_rad=0.7, argp_rad=1.0, mean_anomaly_rad=0.2,
                    epoch_utc="2004-03-02T07:17:44Z", start_utc="2004-06-01T00:00:00Z")
    with pytest.raises(AlgorithmInputError) as err:
        eph.keplerian_arc(**elements, duration_s=1e10, step_s=1e-320)
    assert str(err.value) == (
        "the arc of 1e+10 s at 9.99989e-321 s gives too many samples, more than the 600000 an arc may hold "
        "(a year at 60 s is 525601): coarsen the step to at least 16667 s or shorten the arc to at most 5.99992e-315 s")
    # the bound itself is allowed: a year at 60 s (525,601 samples) stays below it
    assert 365 * 86400 / 60 + 1 <= eph.MAX_ARC_SAMPLES
