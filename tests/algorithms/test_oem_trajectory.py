"""CCSDS OEM trajectories (fcp.algorithms.oem_trajectory, ephemerides.trajectory_arc): read through
the `oem` package, dated through fcp's timescales, interpolated as the segment metadata says, and
every bad file a message with its line.  Orbits from tests/synthetic_orbits.py (written out
independently of the project's propagator); TDB of the file dates from astropy."""
from __future__ import annotations

import dataclasses
import gzip
import math

import numpy as np
import pytest

from fcp.algorithms import ephemerides as eph
from fcp.algorithms import oem_trajectory as ot
from fcp.algorithms import timescales
from fcp.algorithms.errors import AlgorithmInputError

from tests import oem_files
from tests.oem_files import Segment, calendar, line_of
from tests.synthetic_orbits import DAY_S, kepler_km, kepler_velocity_km_s, spacecraft_elements

KM = 1.0
METRE = 1e-3 * KM
ORBIT = spacecraft_elements(1.4e8)  # a = 1.2 AU, e = 0.2: 1.6e8 km from the Sun, 33 km/s
START = "2004-06-01T00:00:00"
# astropy's TDB (ERFA's full series) and fcp's (TT + 0.001657 s sin g) differ by up to 50 us
# (test_the_tdb_approximation_is_within_50_us_of_erfa): 1.8 m at the 36 km/s of this orbit
DATING = 50e-6 * 36.0 * KM


def states(tdb_s):
    return np.hstack([kepler_km(tdb_s, **ORBIT), kepler_velocity_km_s(tdb_s, **ORBIT)])


def segment(start=START, step_s=3600.0, count=49, system="UTC", **kw) -> Segment:
    epochs = calendar(start, step_s, count)
    return Segment(epochs, states(oem_files.tdb_seconds(epochs, system)), system=system, **kw)


def in_memory(tdb, method, degree, step_s):
    """An OemSegment of the orbit sampled every step_s from tdb[0] (no file)."""
    epochs = tdb[0] - 10 * step_s + step_s * np.arange(int((tdb[-1] - tdb[0]) / step_s) + 21)
    s = states(epochs)
    return ot.OemSegment(1, 5, "SUN", "EME2000", "TDB", epochs, s[:, :3], s[:, 3:], np.arange(epochs.size),
                         float(epochs[0]), float(epochs[-1]), "", method, degree)


# --- interpolation --------------------------------------------------------------------------------

@pytest.mark.parametrize("method, degree, steps_days", [
    ("LAGRANGE", 3, (2, 1)), ("LAGRANGE", 5, (4, 2, 1)), ("LAGRANGE", 7, (4, 2)),
    ("HERMITE", 3, (2, 1)), ("HERMITE", 5, (4, 2)), ("LINEAR", 1, (4, 2, 1)),
])
def test_interpolation_error_on_a_keplerian_orbit_falls_as_step_to_the_degree_plus_one(method, degree, steps_days):
    # the error of a degree-d interpolant is O(h^(d+1)): halving the step divides it by 2^(d+1)
    # (Lagrange 3: 16, Hermite 5: 64, linear: 4); a wrong node, weight or window breaks the ratio
    t = 1.4e8 + np.linspace(-15 * DAY_S, 15 * DAY_S, 1201)
    errors = []
    for days in steps_days:
        got = ot.interpolate(in_memory(t, method, degree, days * DAY_S), t, str)
        errors.append(float(np.max(np.linalg.norm(got - kepler_km(t, **ORBIT), axis=1))))
    assert errors[-1] > 0.02 * METRE  # 20 x the rounding floor (~1 mm), so the ratio is the truncation's
    order = 2.0 ** (degree + 1)
    for coarse, fine in zip(errors, errors[1:]):
        assert 0.75 * order < coarse / fine < 1.25 * order


def test_lagrange_and_hermite_agree_with_scipy():
    from scipy.interpolate import BarycentricInterpolator, KroghInterpolator

    rng = np.random.default_rng(7)
    nodes = 1.4e8 + np.sort(rng.uniform(0, 8 * DAY_S, 8))
    at = np.array([nodes[3] + 0.3 * (nodes[4] - nodes[3])])
    y, dy = kepler_km(nodes, **ORBIT), kepler_velocity_km_s(nodes, **ORBIT)
    lagrange = ot.lagrange_interpolate(nodes[None], y[None], at)[0]
    np.testing.assert_allclose(lagrange, BarycentricInterpolator(nodes - nodes[0], y)(at - nodes[0])[0], rtol=1e-12)
    hermite = ot.hermite_interpolate(nodes[None, 2:6], y[None, 2:6], dy[None, 2:6], at)[0]
    krogh = KroghInterpolator(np.repeat(nodes[2:6] - nodes[2], 2), np.stack([y[2:6], dy[2:6]], 1).reshape(8, 3))
    np.testing.assert_allclose(hermite, krogh(at - nodes[2])[0], rtol=1e-11)


@pytest.mark.slow
def test_our_interpolation_gives_the_oem_readers_own(tmp_path):
    # the reader's interpolator (astropy dates, ~1.5 ms a date) and fcp's vectorised one: same
    # windows (8 states for LAGRANGE 7, 4 for HERMITE 7), same positions
    from astropy.time import Time
    import oem

    for method in ("LAGRANGE", "HERMITE"):
        path = oem_files.write(tmp_path / f"{method}.oem", [segment(step_s=6 * 3600.0, count=41, system="TDB",
                                                                    interpolation=method, degree=7)])
        ours = ot.read_oem(path).segments[0]
        t = ours.tdb_s[0] + np.linspace(0.01, 0.99, 23) * (ours.tdb_s[-1] - ours.tdb_s[0])
        library = oem.OrbitEphemerisMessage.open(path)
        theirs = np.array([library(Time(2451545.0, x / DAY_S, format="jd", scale="tdb")).position for x in t])
        np.testing.assert_allclose(ot.interpolate(ours, t, str), theirs, rtol=0, atol=1 * METRE * 1e-3)


# --- reading: encodings, time systems, segments ----------------------------------------------------

def test_kvn_and_the_readers_xml_give_the_same_trajectory(tmp_path):
    import oem

    kvn = oem_files.write(tmp_path / "t.oem", [segment(), segment(start="2004-06-03T06:00:00", center="EARTH",
                                                                  interpolation="HERMITE", degree=5)])
    xml = tmp_path / "t.xml"
    oem.OrbitEphemerisMessage.convert(kvn, xml, "xml")  # the reader's own writer (NDM/XML)
    a, b = ot.read_oem(kvn), ot.read_oem(xml)
    assert (a.encoding, b.encoding) == ("KVN", "XML")
    for x, y in zip(a.segments, b.segments, strict=True):
        np.testing.assert_allclose(x.tdb_s, y.tdb_s, rtol=0, atol=1e-6)  # the writer keeps microseconds
        np.testing.assert_allclose(x.position_km, y.position_km, rtol=1e-14)
        assert (x.center, x.ref_frame, x.interpolation, x.degree) == (y.center, y.ref_frame, y.interpolation, y.degree)
    assert a.segments[1].where == f"segment 2 (line {line_of(kvn, 'META_START', 2)})"
    assert b.segments[1].line == line_of(xml, "    <segment>", 2)


@pytest.mark.parametrize("system", ["UTC", "TAI", "TT", "TDB", "GPS"])
def test_every_time_system_gives_the_orbit(tmp_path, system):
    # the same orbit dated in each time system: the arc (a UTC grid, off the file's dates except in
    # UTC) is the orbit to the dating agreement with astropy; TT read as UTC would be 2100 km off
    path = oem_files.write(tmp_path / "t.oem", [segment(system=system, step_s=1800.0, count=97)])
    arc = eph.trajectory_arc(path, "2004-06-01T03:00:00Z", 86400.0, 600.0)
    truth = kepler_km(arc.tdb_s, **ORBIT)
    assert np.max(np.linalg.norm(arc.values[:, 3:] - truth, axis=1)) < DATING


def test_a_utc_file_across_a_leap_second(tmp_path):
    # states every 30 s of calendar through 2016-12-31T23:59:60: the one from 23:59:60 to 00:00:30 lasts 31 s
    epochs = calendar("2016-12-31T23:57:00", 30.0, 6) + ["2016-12-31T23:59:60.000000"] + \
        calendar("2017-01-01T00:00:30", 30.0, 5)
    path = oem_files.write(tmp_path / "t.oem", [Segment(epochs, states(oem_files.tdb_seconds(epochs, "UTC")))])
    s = ot.read_oem(path).segments[0]
    np.testing.assert_allclose(np.diff(s.tdb_s), [30] * 6 + [31] + [30] * 4, atol=1e-6)
    arc = eph.trajectory_arc(path, "2016-12-31T23:58:10Z", 200.0, 10.0)
    assert np.max(np.linalg.norm(arc.values[:, 3:] - kepler_km(arc.tdb_s, **ORBIT), axis=1)) < DATING


def test_segments_with_other_centres_and_frames_join_into_one_heliocentric_arc(tmp_path):
    # segment 1 heliocentric EME2000, segment 2 geocentric ICRF, segment 3 barycentric: DE421 brings
    # each to the Sun, and the arc crosses the boundaries without interpolating across them
    t2 = oem_files.tdb_seconds(calendar("2004-06-02T00:00:00", 3600.0, 25), "UTC")
    t3 = oem_files.tdb_seconds(calendar("2004-06-03T00:00:00", 3600.0, 25), "UTC")

    def helio_earth(t):  # position and velocity (central difference over 1 s) of the Earth from the Sun
        sun, earth = eph.sun_earth_positions(t)
        ahead, behind = (np.subtract(*eph.sun_earth_positions(t + d)[::-1]) for d in (0.5, -0.5))
        return np.hstack([earth - sun, ahead - behind])

    geocentric = states(t2) - helio_earth(t2)  # Hermite uses the velocities: geocentric ones
    sun3 = eph.sun_earth_positions(t3).sun_ssb_km
    barycentric = states(t3) + np.hstack([sun3, np.zeros_like(sun3)])  # the Sun's 13 m/s is not used by Lagrange
    path = oem_files.write(tmp_path / "t.oem", [
        segment(count=25),
        Segment(calendar("2004-06-02T00:00:00", 3600.0, 25), geocentric, center="EARTH", frame="ICRF", interpolation="HERMITE", degree=5),
        Segment(calendar("2004-06-03T00:00:00", 3600.0, 25), barycentric, center="SOLAR SYSTEM BARYCENTER"),
    ])
    arc = eph.trajectory_arc(path, "2004-06-01T00:00:00Z", 3 * DAY_S, 900.0)
    assert np.max(np.linalg.norm(arc.values[:, 3:] - kepler_km(arc.tdb_s, **ORBIT), axis=1)) < DATING


# --- dates outside the file or its useable windows -------------------------------------------------

def test_a_date_after_the_file_names_it_and_the_covered_span(tmp_path):
    path = oem_files.write(tmp_path / "t.oem", [segment(count=25)])  # one day
    with pytest.raises(AlgorithmInputError) as error:
        eph.trajectory_arc(path, "2004-06-01T12:00:00Z", DAY_S, 3600.0)
    assert str(error.value) == (
        f"{path}: the arc date 2004-06-02T01:00:00.000Z (46800 s after the arc start) is outside the trajectory, "
        "which covers segment 1 (line 5) from 2004-06-01T00:00:00.000000 to 2004-06-02T00:00:00.000000 UTC (give a "
        "trajectory over the whole arc, or shorten the arc)")


def test_a_date_outside_the_useable_window_or_between_segments(tmp_path):
    path = oem_files.write(tmp_path / "t.oem", [
        segment(count=25, useable=("2004-06-01T02:00:00", "2004-06-01T22:00:00"), system="TDB"),
        segment(start="2004-06-03T00:00:00", count=25, system="TDB")])
    with pytest.raises(AlgorithmInputError) as error:  # inside START_TIME..STOP_TIME, before the useable start
        eph.trajectory_arc(path, "2004-06-01T00:58:55.816Z", 7200.0, 600.0)
    assert str(error.value) == (
        f"{path}: the arc date 2004-06-01T00:58:55.816Z (0 s after the arc start; 2004-06-01T01:00:00.001 TDB in the "
        "file's time system) is outside the trajectory, which covers segment 1 (line 5) from 2004-06-01T02:00:00 to "
        f"2004-06-01T22:00:00 TDB (useable window); segment 2 (line {line_of(path, 'META_START', 2)}) from "
        "2004-06-03T00:00:00.000000 to 2004-06-04T00:00:00.000000 TDB (give a trajectory over the whole arc, or "
        "shorten the arc)")
    with pytest.raises(AlgorithmInputError) as error:  # in the gap between the segments
        eph.trajectory_arc(path, "2004-06-01T12:00:00Z", 2 * DAY_S, 3600.0)
    assert "the arc date 2004-06-01T22:00:00.000Z (36000 s after the arc start; 2004-06-01T22:01:04.185 TDB" in str(error.value)


def test_no_interpolation_in_the_metadata_means_its_own_dates_only(tmp_path):
    path = oem_files.write(tmp_path / "t.oem", [segment(interpolation=None)])
    assert eph.trajectory_arc(path, "2004-06-01T00:00:00Z", DAY_S, 3600.0).values.shape == (25, 6)
    with pytest.raises(AlgorithmInputError) as error:
        eph.trajectory_arc(path, "2004-06-01T00:00:00Z", DAY_S, 1800.0)
    assert str(error.value) == (
        "segment 1 (line 5): no state at 2004-06-01T00:30:00.000Z (1800 s after the arc start) and no INTERPOLATION "
        "in its metadata (give INTERPOLATION and INTERPOLATION_DEGREE, or states on the arc's grid)")


def test_a_segment_shorter_than_its_interpolation_needs(tmp_path):
    path = oem_files.write(tmp_path / "t.oem", [segment(count=5, degree=7)])
    with pytest.raises(AlgorithmInputError) as error:
        eph.trajectory_arc(path, "2004-06-01T00:00:00Z", 4 * 3600.0, 1800.0)
    assert str(error.value) == (
        "segment 1 (line 5): LAGRANGE of degree 7 needs 8 states around a date, the segment has 5 (give more states "
        "or a lower INTERPOLATION_DEGREE)")


# --- frames and centres ---------------------------------------------------------------------------

@pytest.mark.parametrize("change, message", [
    ({"frame": "ITRF2000"}, "expected REF_FRAME EME2000, ICRF or GCRF (J2000 equatorial axes), found 'ITRF2000' "
                            "(ask flight dynamics for the trajectory in EME2000)"),
    ({"center": "MARS BARYCENTER"}, "expected CENTER_NAME SUN, EARTH or SOLAR SYSTEM BARYCENTER (the bodies DE421 "
                                    "brings to the Sun), found 'MARS BARYCENTER' (ask flight dynamics for a "
                                    "heliocentric trajectory)"),
])
def test_a_wrong_frame_or_centre_names_the_segment_and_what_was_expected(tmp_path, change, message):
    path = oem_files.write(tmp_path / "t.oem", [segment(count=25), segment(start="2004-06-02T00:00:00", count=25, **change)])
    assert eph.trajectory_arc(path, "2004-06-01T00:00:00Z", 12 * 3600.0, 3600.0).values.shape == (13, 6)  # segment 1 only
    with pytest.raises(AlgorithmInputError) as error:
        eph.trajectory_arc(path, "2004-06-01T00:00:00Z", 2 * DAY_S, 3600.0)
    assert str(error.value) == (f"{path}: segment 2 (line {line_of(path, 'META_START', 2)}), used from the arc date 2004-06-02T01:00:00.000Z "
                                f"(90000 s after the arc start): {message}")


# --- malformed files: the line and what was expected -----------------------------------------------

def _good(tmp_path):
    return oem_files.write(tmp_path / "t.oem", [segment(count=9)])


def _edit(path, old, new):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old, new, line, message", [
    ("CCSDS_OEM_VERS = 2.0", "CCSDS_OPM_VERS = 2.0", lambda p: 1,
     "expected the keyword CCSDS_OEM_VERS on the first line (CCSDS 502.0-B), found a line that is not one"),
    ("2004-06-01T02:00:00.000000 ", "2004-06-01T02:00:00.000000 1.0 ", lambda p: line_of(p, "2004-06-01T02:00:00"),
     "expected as many numbers as the segment's first state (6, or 9 with accelerations) (CCSDS 502.0-B), found a "
     "line that is not one"),
    ("ORIGINATOR = FCP TESTS", "ORIGINATOR FCP TESTS", lambda p: 3,
     "expected a header line 'KEYWORD = value' or META_START (CCSDS 502.0-B), found a line that is not one"),
    ("TIME_SYSTEM = UTC", "TIME_SYSTEM = UTC\nTIME_SYSTEM = UTC", lambda p: 11,
     "expected each keyword once per section (CCSDS 502.0-B), found one repeated"),
    ("2004-06-01T03:00:00.000000", "2004-06-01T03:00:0x.000000", lambda p: line_of(p, "2004-06-01T03:00:0x"),
     "expected the state's EPOCH in UTC as a CCSDS time, found a text that is not a CCSDS ASCII time (expected e.g. "
     "2004-06-01T00:00:00.000 or 2004-153T00:00:00.000)"),
    ("2004-06-01T03:00:00.000000", "2004-06-31T03:00:00.000000", lambda p: line_of(p, "2004-06-31"),
     "expected the state's EPOCH in UTC as a CCSDS time, found a text that is not a date: day is out of range for "
     "month (expected e.g. 2004-06-01T00:00:00.000 or 2004-153T00:00:00.000)"),
    ("2004-06-01T04:00:00.000000", "2004-06-01T01:30:00.000000", lambda p: line_of(p, "2004-06-01T01:30"),
     "expected epochs increasing within segment 1, found one not after the state before"),
    ("REF_FRAME = EME2000\n", "", lambda p: 5, "segment 1: expected the metadata keyword REF_FRAME (CCSDS 502.0-B)"),
    ("START_TIME = 2004-06-01T00:00:00.000000", "START_TIME = 2004-06-02T00:00:00.000000", lambda p: line_of(p, "START_TIME"),
     "segment 1: expected START_TIME at or before STOP_TIME, found it after"),
    ("STOP_TIME", "USEABLE_START_TIME = 2004-06-01T01:00:00\nSTOP_TIME", lambda p: line_of(p, "USEABLE_START_TIME"),
     "segment 1: expected USEABLE_STOP_TIME with USEABLE_START_TIME, found it alone"),
    ("STOP_TIME", "USEABLE_START_TIME = 2004-06-01T03:00:00\nUSEABLE_STOP_TIME = 2004-06-01T02:00:00\nSTOP_TIME",
     lambda p: line_of(p, "USEABLE_START_TIME"), "segment 1: expected USEABLE_START_TIME at or before USEABLE_STOP_TIME, found it after"),
    ("STOP_TIME", "USEABLE_START_TIME = 2004-05-31T00:00:00\nUSEABLE_STOP_TIME = 2004-06-01T02:00:00\nSTOP_TIME",
     lambda p: line_of(p, "USEABLE_START_TIME"), "segment 1: expected the useable window inside START_TIME .. STOP_TIME, "
                                                 "found USEABLE_START_TIME outside"),
    ("TIME_SYSTEM = UTC", "TIME_SYSTEM = UT1", lambda p: line_of(p, "TIME_SYSTEM"),
     "segment 1: expected TIME_SYSTEM UTC, TAI, TT, TDB, GPS, found 'UT1' (UT1, TCB, TCG, MET and spacecraft clocks "
     "need data an OEM does not carry: convert the epochs to one of those)"),
    ("INTERPOLATION = LAGRANGE", "INTERPOLATION = SPLINE", lambda p: line_of(p, "INTERPOLATION ="),
     "segment 1: expected INTERPOLATION LAGRANGE, HERMITE, LINEAR, found 'SPLINE' (ask for the trajectory with one of "
     "those, or sampled on the arc's grid)"),
    ("INTERPOLATION_DEGREE = 7", "INTERPOLATION_DEGREE = 40", lambda p: line_of(p, "INTERPOLATION_DEGREE"),
     "segment 1: expected INTERPOLATION_DEGREE an integer from 1 to 15, found 40"),
])
def test_malformed_kvn_names_the_line_and_what_was_expected(tmp_path, old, new, line, message):
    path = _edit(_good(tmp_path), old, new)
    with pytest.raises(AlgorithmInputError) as error:
        ot.read_oem(path)
    assert str(error.value) == f"{path}:{line(path)}: {message}"


@pytest.mark.parametrize("second, key, message", [
    ({"start": START}, "META_START", "segment 2: expected it to start at or after the end of segment 1 (segments in time "
                                     "order, not overlapping, CCSDS 502.0-B), found it earlier"),
    ({"start": "2004-06-02T00:00:00", "system": "TT"}, "TIME_SYSTEM = TT",
     "segment 2: expected the TIME_SYSTEM of segment 1 in every segment (one object, one time system per OEM, "
     "CCSDS 502.0-B), found another"),
])
def test_segments_that_break_the_rules_between_them(tmp_path, second, key, message):
    path = oem_files.write(tmp_path / "t.oem", [segment(count=9), segment(count=9, **second)])
    with pytest.raises(AlgorithmInputError) as error:
        ot.read_oem(path)
    line = line_of(path, key, 2) if key == "META_START" else line_of(path, key)
    assert str(error.value) == f"{path}:{line}: {message}"


def test_malformed_xml_names_the_line(tmp_path):
    import oem

    xml = tmp_path / "t.xml"
    oem.OrbitEphemerisMessage.convert(_good(tmp_path), xml, "xml")
    text = xml.read_text()
    broken = tmp_path / "broken.xml"
    broken.write_text(text.replace("</REF_FRAME>", "</REF_FRAM>", 1))
    with pytest.raises(AlgorithmInputError) as error:
        ot.read_oem(broken)
    assert str(error.value).startswith(f"{broken}:{line_of(broken, '        <REF_FRAME>')}: expected well-formed XML "
                                       "(NDM/XML OEM), found a syntax error at column")
    bad_epoch = tmp_path / "epoch.xml"
    bad_epoch.write_text(text.replace("2004-06-01T03:00:00.000000", "2004-06-01T03:00:00.0x0000", 1))
    with pytest.raises(AlgorithmInputError) as error:
        ot.read_oem(bad_epoch)
    state = [n for n, line in enumerate(bad_epoch.read_text().splitlines(), start=1) if "0x0000" in line][0] - 1
    assert str(error.value) == (f"{bad_epoch}:{state}: expected the state's EPOCH in UTC as a CCSDS time, found a "
                                "text that is not a CCSDS ASCII time (expected e.g. 2004-06-01T00:00:00.000 or "
                                "2004-153T00:00:00.000)")


def test_messages_never_quote_the_file(tmp_path):
    # the path is a procedure parameter: a file that is not an OEM (a key, a password) is never echoed
    path = tmp_path / "secret"
    path.write_text("CCSDS_OEM_VERS = 2.0\nhunter2 s3cr3t\n")
    with pytest.raises(AlgorithmInputError) as error:
        ot.read_oem(path)
    assert "hunter2" not in str(error.value) and "s3cr3t" not in str(error.value)
    assert str(error.value) == (f"{path}:2: expected a header line 'KEYWORD = value' or META_START (CCSDS 502.0-B), "
                                "found a line that is not one")


def test_size_bound_and_compressed_files(tmp_path, monkeypatch):
    path = oem_files.write(tmp_path / "t.oem", [segment(count=25)])
    size = path.stat().st_size
    monkeypatch.setenv("FCP_MAX_TRAJECTORY_SIZE", "2K")
    with pytest.raises(AlgorithmInputError) as error:
        eph.trajectory_arc(path, "2004-06-01T00:00:00Z", DAY_S, 3600.0)
    assert str(error.value) == (
        f"{path}: expected a trajectory file of at most 2048 bytes, got {size} bytes (sample the trajectory on the "
        "arc's grid only, or raise the bound with FCP_MAX_TRAJECTORY_SIZE=SIZE)")
    monkeypatch.delenv("FCP_MAX_TRAJECTORY_SIZE")
    packed = tmp_path / "t.oem.gz"
    packed.write_bytes(gzip.compress(path.read_bytes()))
    with pytest.raises(AlgorithmInputError) as error:
        eph.trajectory_arc(packed, "2004-06-01T00:00:00Z", DAY_S, 3600.0)
    assert str(error.value) == (f"{packed}: expected an OEM as text (KVN or XML), found a gzip-compressed file (decompress "
                                "it first: the size bound of trajectory files applies to the text)")


def test_day_of_year_dates_and_the_ccsds_time_parser():
    doy, calendar_date = (timescales.parse_calendar(t, "TT") for t in ("2004-153T00:00:00", "2004-06-01T00:00:00"))
    assert (doy.ordinal, doy.seconds_of_day) == (calendar_date.ordinal, calendar_date.seconds_of_day)
    with pytest.raises(timescales.UtcError) as error:
        timescales.parse_calendar("2003-366T00:00:00", "UTC")
    assert str(error.value) == ("not a date: day of year 366 does not exist in 2003 (expected e.g. "
                                "2004-06-01T00:00:00.000 or 2004-153T00:00:00.000)")
    with pytest.raises(timescales.UtcError) as error:
        timescales.parse_calendar("2016-12-31T23:59:60", "TT")
    assert "seconds = 60 do not exist in TT" in str(error.value)
    # TDB -> TT -> TDB and TAI, GPS: the offsets of their definitions
    tdb = timescales.tdb_seconds(timescales.parse_calendar("2004-06-01T00:00:00", "TAI"), "TAI")
    assert timescales.format_in_system(tdb, "TAI") == "2004-06-01T00:00:00.000 TAI"
    assert timescales.format_in_system(tdb, "GPS") == "2004-05-31T23:59:41.000 GPS"
    assert timescales.format_in_system(tdb, "TT") == "2004-06-01T00:00:32.184 TT"
    assert timescales.format_in_system(tdb, "UTC") == "2004-05-31T23:59:28.000Z"
    assert math.isclose(tdb - timescales.tdb_seconds(timescales.parse_calendar("2004-06-01T00:00:32.184", "TT"), "TT"),
                        0.0, abs_tol=1e-9)
    texts = calendar("2016-12-31T23:59:00", 20.0, 5)
    for system in timescales.TIME_SYSTEMS:  # the vectorised conversion of the epochs: the same floats
        dates = [timescales.parse_calendar(t, system) for t in texts]
        assert timescales.tdb_seconds_array(dates, system).tolist() == [timescales.tdb_seconds(d, system) for d in dates]
    utc = [timescales.parse_calendar(t, "UTC") for t in texts]
    assert timescales.tdb_seconds_array(utc, "UTC").tolist() == list(eph.utc_to_tdb_seconds([t + "Z" for t in texts]))


def test_the_oem_trajectory_dataclass_is_frozen(tmp_path):
    s = ot.read_oem(_good(tmp_path)).segments[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.center = "EARTH"


@pytest.mark.slow
def test_the_tdb_approximation_is_within_50_us_of_erfa():
    # fcp's TDB - TT (one periodic term) against ERFA's full series, 1995-2035: the DATING tolerance above
    import erfa

    tt = np.linspace(-5, 35, 20001) * 365.25 * DAY_S
    full = erfa.dtdb(2451545.0, tt / DAY_S, 0.0, 0.0, 0.0, 0.0)
    worst = float(np.max(np.abs(timescales.tt_to_tdb_seconds(tt) - tt - full)))
    assert 40e-6 < worst < 50e-6


def test_a_date_outside_many_segments_lists_the_neighbours_not_all(tmp_path):
    segments = [segment(start=f"2004-06-{day:02d}T00:00:00", count=13, system="TDB") for day in range(1, 11)]  # 10 half days
    path = oem_files.write(tmp_path / "t.oem", segments)
    with pytest.raises(AlgorithmInputError) as error:  # 2004-06-05T18:00 UTC: in the gap after segment 5
        eph.trajectory_arc(path, "2004-06-05T06:00:00Z", DAY_S, 3600.0)
    lines = [line_of(path, "META_START", k) for k in (1, 5, 6, 10)]
    window = "2004-06-{0:02d}T00:00:00.000000 to 2004-06-{0:02d}T12:00:00.000000 TDB"
    assert str(error.value).endswith(
        f"is outside the trajectory, which covers segment 1 (line {lines[0]}) from {window.format(1)}; 3 more segments; "
        f"segment 5 (line {lines[1]}) from {window.format(5)}; segment 6 (line {lines[2]}) from {window.format(6)}; "
        f"3 more segments; segment 10 (line {lines[3]}) from {window.format(10)} (give a trajectory over the whole arc, "
        "or shorten the arc)")


def test_crlf_and_form_feeds_keep_the_line_numbers(tmp_path):
    # the reader splits lines as Python's text mode does (\n, \r\n, \r); a form feed inside a
    # COMMENT is no line break for it, nor for fcp's line numbers
    path = _good(tmp_path)
    text = path.read_text().replace("ORIGINATOR = FCP TESTS", "COMMENT a\fb\nORIGINATOR = FCP TESTS")
    bad = text.replace("2004-06-01T03:00:00.000000", "2004-06-01T03:00:0x.000000", 1)
    line = [n for n, x in enumerate(bad.split("\n"), start=1) if "03:00:0x" in x][0]
    path.write_bytes(bad.replace("\n", "\r\n").encode())
    with pytest.raises(AlgorithmInputError) as error:
        ot.read_oem(path)
    assert str(error.value).startswith(f"{path}:{line}: expected the state's EPOCH in UTC as a CCSDS time")
