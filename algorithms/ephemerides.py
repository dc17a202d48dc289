"""Earth, Sun and spacecraft positions for the ephemerides upload TC(172,97) (RO-MMT-TN-2180 §5.2.2.1).

The on-board ephemerides are Chebyshev segments of the Earth->S/C and Sun->S/C position vectors in
km (RO-MMT-TN-2180 §5.2.3.1).  This module makes the profile ``X = [X_Ex, X_Ey, X_Ez, X_Sx, X_Sy, X_Sz]``
those segments are fitted to: :func:`relative_directions` returns exactly the ``values`` that
``algorithms.chebyshev.fit_segments(..., kind="ephemeris")`` takes.

Conventions
-----------
Frame
    J2000 equatorial, realised by DE421's ICRF axes.  EME2000 (the dynamical J2000 frame the TC is
    defined in) and the ICRF differ by a frame bias of about 20 mas (~1e-7 rad); at the 0.01 deg
    (1.7e-4 rad) direction thresholds of §5.2.2.1 it is negligible, so no rotation is applied.
Units
    Positions in km (the unit of the TC, an exception to SI made by the seed), velocities in km/s,
    times in s, angles in rad.
Time
    The time variable is TDB seconds since J2000, i.e. since 2000-01-01T12:00:00 TDB (the SPICE
    "ephemeris time"): ``jd_tdb = 2451545.0 + tdb_s / 86400``.  UTC enters only through
    :func:`utc_to_tdb_seconds` (see its docstring for the approximation and its accuracy).
Positions
    Geometric positions: light-time and aberration are not modelled.  For an Earth->S/C distance of
    1 au the light-time (500 s) moves the apparent Earth by ~15,000 km, i.e. ~1e-4 rad; this is the
    geometry the on-board guidance expects (it propagates the polynomials as positions), not an
    apparent direction for an instrument.
Spacecraft trajectory
    Heliocentric: the S/C position w.r.t. the centre of the Sun (not the solar system barycentre),
    J2000 equatorial, km, from a CSV file (:func:`read_trajectory_csv`) or from heliocentric
    Keplerian elements (:func:`keplerian_positions`).

This module is the subject's entry point (DE421, Keplerian orbits, the relative directions and the
arcs of the procedure steps); its parts, importable from here: :mod:`fcp.algorithms._ephemerides_time`
(UTC to TDB) and :mod:`fcp.algorithms.trajectory_files` (the CSV trajectories and the size bound of
trajectory files, shared with :mod:`fcp.algorithms.oem_trajectory`).
"""
from __future__ import annotations

import atexit
import functools
import importlib.resources
import math
from collections.abc import Mapping
from pathlib import Path
from typing import NamedTuple

import numpy as np
from jplephem.exceptions import OutOfRangeError
from jplephem.spk import SPK

from fcp.algorithms import oem_trajectory, timescales
from fcp.algorithms._ephemerides_time import _DAY_S, _utc_date, tai_minus_utc_s, utc_to_tdb_seconds
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.trajectory_files import (DEFAULT_MAX_TRAJECTORY_BYTES, MAX_TRAJECTORY_SIZE_ENV,  # noqa: F401
                                             Trajectory, max_trajectory_bytes, open_trajectory, read_trajectory_csv)

__all__ = [
    "MU_SUN_KM3_S2", "OBLIQUITY_J2000_RAD", "SSB", "SUN", "EMB", "EARTH", "MOON",
    "De421", "load_de421", "SunEarthPositions", "sun_earth_positions",
    "tai_minus_utc_s", "utc_to_tdb_seconds",
    "Trajectory", "read_trajectory_csv",
    "KeplerianElements", "KeplerState", "keplerian_state", "keplerian_positions",
    "relative_directions",
]

#: Heliocentric gravitational parameter (km^3/s^2), IAU 2009 / DE421 value.
MU_SUN_KM3_S2 = 1.32712440018e11
#: Obliquity of the ecliptic at J2000, 84381.448 arcsec (IAU 1976), in rad.
OBLIQUITY_J2000_RAD = math.radians(84381.448 / 3600.0)
#: NAIF integer codes of the DE421 bodies used here.
SSB, EMB, SUN, MOON, EARTH = 0, 3, 10, 301, 399

_J2000_JD = 2451545.0

# --------------------------------------------------------------------------------------------
# DE421
# --------------------------------------------------------------------------------------------

class De421:
    """JPL DE421 (ICRF axes, positions in km) over ``jplephem.spk.SPK``.

    Attributes
    ----------
    path : pathlib.Path
        The packaged ``skyfield_data/data/de421.bsp``.
    kernel : jplephem.spk.SPK
        The opened kernel; its segments are type 2 (Chebyshev position) relative to a centre.
    start_tdb_s, end_tdb_s : float
        Coverage of the kernel (1899-07-29 .. 2053-10-09), TDB seconds since J2000.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self.kernel = SPK.open(str(path))
        segment = self.kernel[SSB, SUN]
        self.start_tdb_s = (segment.start_jd - _J2000_JD) * _DAY_S
        self.end_tdb_s = (segment.end_jd - _J2000_JD) * _DAY_S

    def position_km(self, center: int, target: int, tdb_s: np.ndarray) -> np.ndarray:
        """Position of ``target`` w.r.t. ``center`` (one DE421 segment), shape (N, 3), km.

        ``tdb_s`` has shape (N,), TDB seconds since J2000.  Split into whole days and fraction
        (``tdb`` + ``tdb2``) so that no precision is lost in the Julian date.
        """
        days = np.floor(tdb_s / _DAY_S)
        fraction = (tdb_s - days * _DAY_S) / _DAY_S
        try:
            xyz = self.kernel[center, target].compute(_J2000_JD + days, fraction)
        except OutOfRangeError as exc:
            bad = np.atleast_1d(tdb_s)[np.atleast_1d(exc.out_of_range_times)]
            raise AlgorithmInputError(
                f"tdb_s: expected times within DE421 coverage [{self.start_tdb_s:.0f}, "
                f"{self.end_tdb_s:.0f}] s TDB from J2000 (1899-07-29 .. 2053-10-09), got "
                f"{bad.size} outside, first {bad[0]:.0f} s (use times within the coverage)"
            ) from None
        return np.asarray(xyz, dtype=float).reshape(3, -1).T

    def __repr__(self) -> str:
        return f"De421({str(self.path)!r})"


@functools.lru_cache(maxsize=1)
def load_de421() -> De421:
    """The DE421 ephemeris packaged by ``skyfield-data`` (opened once, then cached).

    Located with ``importlib.resources.files("skyfield_data")``; nothing is downloaded.
    (``skyfield_data.get_skyfield_data_path()`` is not used: it emits a RuntimeWarning.)
    """
    path = Path(str(importlib.resources.files("skyfield_data") / "data" / "de421.bsp"))
    if not path.is_file():
        raise AlgorithmInputError(
            f"DE421: expected the file {path}, found nothing (reinstall the skyfield-data "
            "package: pip install --force-reinstall skyfield-data)")
    de421 = De421(path)
    # The kernel stays open (memory-mapped) for the life of the process; close it explicitly at
    # exit rather than leave it to the garbage collector, which reports an unclosed file.
    atexit.register(de421.kernel.close)
    return de421


class SunEarthPositions(NamedTuple):
    """Sun and Earth w.r.t. the solar system barycentre, ICRF/J2000 equatorial.

    Attributes
    ----------
    sun_ssb_km : ndarray, shape (N, 3), km
    earth_ssb_km : ndarray, shape (N, 3), km
    """

    sun_ssb_km: np.ndarray
    earth_ssb_km: np.ndarray


def sun_earth_positions(tdb_seconds_from_j2000) -> SunEarthPositions:
    """Sun and Earth (geocentre) positions w.r.t. the solar system barycentre from DE421.

    Parameters
    ----------
    tdb_seconds_from_j2000 : array_like, shape (N,) (a scalar counts as N = 1)
        TDB seconds since 2000-01-01T12:00:00 TDB.

    Returns
    -------
    SunEarthPositions
        ``(sun_ssb_km, earth_ssb_km)``, each shape (N, 3), km, ICRF axes.  Earth is the sum of
        the DE421 segments SSB->EMB (0, 3) and EMB->Earth (3, 399); Sun is segment (0, 10).
    """
    tdb = _times("tdb_seconds_from_j2000", tdb_seconds_from_j2000)
    de = load_de421()
    sun = de.position_km(SSB, SUN, tdb)
    earth = de.position_km(SSB, EMB, tdb) + de.position_km(EMB, EARTH, tdb)
    return SunEarthPositions(sun, earth)


# --------------------------------------------------------------------------------------------
# Spacecraft trajectory from heliocentric Keplerian elements
# --------------------------------------------------------------------------------------------

class KeplerianElements(NamedTuple):
    """Heliocentric osculating elements, mean ecliptic and equinox of J2000.

    Attributes
    ----------
    a_km : float
        Semi-major axis (km), > 0.
    e : float
        Eccentricity, 0 <= e < 1 (elliptic orbits only).
    i_rad : float
        Inclination to the ecliptic (rad).
    raan_rad : float
        Longitude of the ascending node Omega (rad).
    argp_rad : float
        Argument of perihelion omega (rad).
    mean_anomaly_rad : float
        Mean anomaly M0 at the epoch (rad).
    epoch_tdb_s : float
        Epoch of M0, TDB seconds since J2000.
    """

    a_km: float
    e: float
    i_rad: float
    raan_rad: float
    argp_rad: float
    mean_anomaly_rad: float
    epoch_tdb_s: float


class KeplerState(NamedTuple):
    """Heliocentric J2000 equatorial state: position_km (N, 3), km; velocity_km_s (N, 3), km/s."""

    position_km: np.ndarray
    velocity_km_s: np.ndarray


def _elements(elements) -> KeplerianElements:
    if isinstance(elements, Mapping):
        missing = [f for f in KeplerianElements._fields if f not in elements]
        unknown = [k for k in elements if k not in KeplerianElements._fields]
        if missing or unknown:
            raise AlgorithmInputError(
                f"elements: expected the keys {', '.join(KeplerianElements._fields)}, got "
                f"missing {missing} and unknown {unknown} (angles in rad, a in km, epoch in TDB s)")
        elements = KeplerianElements(**{f: elements[f] for f in KeplerianElements._fields})
    elif not isinstance(elements, KeplerianElements):
        raise AlgorithmInputError(
            f"elements: expected KeplerianElements or a mapping of its fields, got "
            f"{type(elements).__name__}")
    try:
        values = KeplerianElements(*(float(v) for v in elements))
    except (TypeError, ValueError):
        raise AlgorithmInputError(f"elements: expected numbers, got {tuple(elements)}") from None
    bad = [f for f, v in zip(values._fields, values) if not math.isfinite(v)]
    if bad:
        raise AlgorithmInputError(f"elements: expected finite values, got non-finite {bad}")
    if not values.a_km > 0.0:
        raise AlgorithmInputError(
            f"elements.a_km: expected a positive semi-major axis in km, got {values.a_km:g}")
    if not 0.0 <= values.e < 1.0:
        raise AlgorithmInputError(
            f"elements.e: expected an elliptic orbit, 0 <= e < 1, got e = {values.e:g} "
            "(parabolic and hyperbolic orbits are not propagated here: give the trajectory as a "
            "CSV file instead)")
    return values


def _solve_kepler(mean_anomaly: np.ndarray, e: float) -> np.ndarray:
    """Eccentric anomaly E with ``E - e sin E = M``, vectorised Newton iteration.

    Start at ``E = M`` (e < 0.8) or ``E = pi`` with the sign of M (Danby's choice for high e),
    M reduced to [-pi, pi]; Newton converges monotonically from there for every e < 1."""
    m = np.remainder(mean_anomaly + np.pi, 2.0 * np.pi) - np.pi
    ecc = np.where(m >= 0.0, np.pi, -np.pi) if e >= 0.8 else m.copy()
    for _ in range(50):
        step = (ecc - e * np.sin(ecc) - m) / (1.0 - e * np.cos(ecc))
        ecc = ecc - step
        if np.all(np.abs(step) < 1e-14):
            break
    return ecc


def keplerian_state(elements, tdb_seconds) -> KeplerState:
    """Heliocentric two-body state from Keplerian elements, J2000 equatorial.

    ``M = M0 + n (t - epoch)``, ``n = sqrt(mu_sun / a^3)`` with ``mu_sun = 1.32712440018e11``
    km^3/s^2; Kepler's equation by Newton's method.  The perifocal state is rotated to the
    ecliptic by ``R3(-Omega) R1(-i) R3(-omega)``, then to the equator by ``R1(-eps)``, with
    ``eps = 84381.448 arcsec`` (obliquity of J2000): ``y_eq = y cos eps - z sin eps``,
    ``z_eq = y sin eps + z cos eps``.

    Parameters
    ----------
    elements : KeplerianElements or mapping with its field names
    tdb_seconds : array_like, shape (N,), s
        TDB seconds since J2000.

    Returns
    -------
    KeplerState
        ``position_km`` (N, 3) km and ``velocity_km_s`` (N, 3) km/s.
    """
    el = _elements(elements)
    t = _times("tdb_seconds", tdb_seconds)
    n = math.sqrt(MU_SUN_KM3_S2 / el.a_km**3)
    ecc = _solve_kepler(el.mean_anomaly_rad + n * (t - el.epoch_tdb_s), el.e)
    cos_e, sin_e = np.cos(ecc), np.sin(ecc)
    root = math.sqrt(1.0 - el.e**2)
    p_perifocal = np.stack([el.a_km * (cos_e - el.e), el.a_km * root * sin_e], axis=1)
    rate = n * el.a_km / (1.0 - el.e * cos_e)
    v_perifocal = np.stack([-rate * sin_e, rate * root * cos_e], axis=1)
    # columns: perihelion direction P and Q (perpendicular, in the orbit plane), ecliptic frame
    co, so = math.cos(el.raan_rad), math.sin(el.raan_rad)
    cw, sw = math.cos(el.argp_rad), math.sin(el.argp_rad)
    ci, si = math.cos(el.i_rad), math.sin(el.i_rad)
    pq_ecliptic = np.array([
        [co * cw - so * sw * ci, -co * sw - so * cw * ci],
        [so * cw + co * sw * ci, -so * sw + co * cw * ci],
        [sw * si, cw * si],
    ])
    ce, se = math.cos(OBLIQUITY_J2000_RAD), math.sin(OBLIQUITY_J2000_RAD)
    ecliptic_to_equatorial = np.array([[1.0, 0.0, 0.0], [0.0, ce, -se], [0.0, se, ce]])
    pq = ecliptic_to_equatorial @ pq_ecliptic
    return KeplerState(p_perifocal @ pq.T, v_perifocal @ pq.T)


def keplerian_positions(elements, tdb_seconds) -> np.ndarray:
    """Heliocentric J2000 equatorial positions (N, 3), km, of :func:`keplerian_state`."""
    return keplerian_state(elements, tdb_seconds).position_km


# --------------------------------------------------------------------------------------------
# The profile of TC(172,97)
# --------------------------------------------------------------------------------------------

def relative_directions(times_tdb, sc_helio_km) -> np.ndarray:
    """Earth->S/C and Sun->S/C positions: the profile X of RO-MMT-TN-2180 §5.2.2.1.

    ``Earth->S/C = sc_helio - (earth_ssb - sun_ssb)`` (both heliocentric) and
    ``Sun->S/C = sc_helio``, DE421 geometric positions (no light-time), J2000 equatorial.

    Parameters
    ----------
    times_tdb : array_like, shape (N,), s
        TDB seconds since J2000.
    sc_helio_km : array_like, shape (N, 3), km
        S/C position w.r.t. the centre of the Sun at those times.

    Returns
    -------
    ndarray, shape (N, 6), km
        ``[X_Ex, X_Ey, X_Ez, X_Sx, X_Sy, X_Sz]`` per time: the ``values`` taken by
        ``algorithms.chebyshev.fit_segments(..., kind="ephemeris")``.
    """
    t = _times("times_tdb", times_tdb)
    sc = np.asarray(sc_helio_km, dtype=float)
    if sc.ndim == 1 and sc.shape == (3,) and t.size == 1:
        sc = sc[None, :]
    if sc.shape != (t.size, 3):
        raise AlgorithmInputError(
            f"sc_helio_km: expected shape ({t.size}, 3) (one position per time), got {sc.shape}")
    if not np.all(np.isfinite(sc)):
        rows = np.flatnonzero(~np.all(np.isfinite(sc), axis=1))
        raise AlgorithmInputError(
            f"sc_helio_km: expected finite positions, got non-finite values in {rows.size} rows, "
            f"first row {rows[0]} (fill the gaps in the trajectory)")
    sun, earth = sun_earth_positions(t)
    return np.hstack([sc - (earth - sun), sc])


def _times(name: str, values) -> np.ndarray:
    """A finite 1-D float array of times (a scalar becomes shape (1,))."""
    try:
        t = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise AlgorithmInputError(
            f"{name}: expected TDB seconds since J2000 as numbers, got {values!r} (convert UTC "
            "with utc_to_tdb_seconds)") from None
    if t.ndim == 0:
        t = t[None]
    if t.ndim != 1:
        raise AlgorithmInputError(f"{name}: expected shape (N,), got {t.shape}")
    if not np.all(np.isfinite(t)):
        raise AlgorithmInputError(
            f"{name}: expected finite times, got {int(np.sum(~np.isfinite(t)))} non-finite")
    return t


class EphemerisArc(NamedTuple):
    """An arc of Earth->S/C and Sun->S/C positions on a uniform grid, ready for segmentation."""

    offsets: np.ndarray  # (N,) s from the arc start
    tdb_s: np.ndarray  # (N,) TDB seconds from J2000
    values: np.ndarray  # (N, 6) km: Earth->S/C then Sun->S/C, J2000 equatorial
    earth_distance_km: float  # smallest |Earth->S/C| over the arc
    sun_distance_km: float  # smallest |Sun->S/C| over the arc


#: Most samples of one arc.  Every sample costs about 0.8 kB through positions, fitting and checks
#: (10 years at 60 s, 5.3 million samples, took 4.2 GB); a year at 60 s is 525,601 samples.
MAX_ARC_SAMPLES = 600_000


def _grid(start_utc, duration_s: float, step_s: float) -> tuple[np.ndarray, np.ndarray]:
    if not (math.isfinite(duration_s) and duration_s > 0 and math.isfinite(step_s) and step_s > 0):
        raise AlgorithmInputError(
            f"duration_s, step_s: expected positive durations in s, got {duration_s!r} and {step_s!r}")
    # counted before anything is allocated: duration 1e6 days at 1 s would ask for 614 PiB
    ratio = duration_s / step_s
    if not ratio + 1 <= MAX_ARC_SAMPLES:
        count = f"{math.floor(ratio + 1e-9) + 1}" if math.isfinite(ratio) else "too many"
        raise AlgorithmInputError(
            f"the arc of {duration_s:g} s at {step_s:g} s gives {count} samples, more than the "
            f"{MAX_ARC_SAMPLES} an arc may hold (a year at 60 s is 525601): coarsen the step to at least "
            f"{math.ceil(duration_s / (MAX_ARC_SAMPLES - 1))} s or shorten the arc to at most "
            f"{step_s * (MAX_ARC_SAMPLES - 1):g} s")
    n = int(math.floor(ratio + 1e-9)) + 1
    if n < 9:
        raise AlgorithmInputError(
            f"the arc of {duration_s:g} s at {step_s:g} s gives {n} samples: at least 9 are needed "
            "(max_order + 2); lengthen the arc or shorten the step")
    offsets = np.arange(n) * float(step_s)
    return offsets, utc_to_tdb_seconds(start_utc) + offsets


def _arc(offsets, tdb, sc_helio) -> EphemerisArc:
    values = relative_directions(tdb, sc_helio)
    return EphemerisArc(offsets, tdb, values, float(np.min(np.linalg.norm(values[:, :3], axis=1))),
                        float(np.min(np.linalg.norm(values[:, 3:], axis=1))))


_ARC_OUTPUTS = {
    "offsets": Port("s", (None,), "time from the arc start"),
    "values": Port("km", (None, 6), "Earth->S/C then Sun->S/C positions, J2000"),
    "earth_distance_km": Port("km", (), "smallest Earth-S/C distance over the arc"),
    "sun_distance_km": Port("km", (), "smallest Sun-S/C distance over the arc"),
}
_ARC_GRID = {
    "start_utc": Port("s", (), "arc start (UTC)", kind="utc"),
    "duration_s": Port("s", (), "arc duration"),
    "step_s": Port("s", (), "sampling step of the arc"),
}


@declare(
    summary="Earth->S/C and Sun->S/C positions for a heliocentric Keplerian orbit (Sun, Earth: DE421)",
    reference="seed 000 §5.2.2.1",
    inputs={"a_km": Port("km", (), "semi-major axis"), "e": Port("1", (), "eccentricity (< 1)"),
            "i_rad": Port("rad", (), "inclination on the J2000 ecliptic"),
            "raan_rad": Port("rad", (), "longitude of the ascending node"),
            "argp_rad": Port("rad", (), "argument of perihelion"),
            "mean_anomaly_rad": Port("rad", (), "mean anomaly at the epoch"),
            "epoch_utc": Port("s", (), "epoch of the elements (UTC)", kind="utc"), **_ARC_GRID},
    outputs=_ARC_OUTPUTS,
)
def keplerian_arc(a_km, e, i_rad, raan_rad, argp_rad, mean_anomaly_rad, epoch_utc, start_utc,
                  duration_s, step_s) -> EphemerisArc:
    """Arc for a S/C on a heliocentric Keplerian orbit (elements at ``epoch_utc``, ecliptic J2000),
    from ``start_utc`` over ``duration_s`` every ``step_s``; Sun and Earth from DE421."""
    elements = KeplerianElements(float(a_km), float(e), float(i_rad), float(raan_rad), float(argp_rad),
                                 float(mean_anomaly_rad), float(utc_to_tdb_seconds(epoch_utc)))
    offsets, tdb = _grid(start_utc, float(duration_s), float(step_s))
    return _arc(offsets, tdb, keplerian_positions(elements, tdb))


#: REF_FRAME values accepted in an OEM trajectory: the J2000 equatorial axes of the on-board
#: ephemerides (EME2000; ICRF and its geocentric GCRF differ from it by the ~20 mas frame bias, see
#: the module docstring).
OEM_FRAMES = ("EME2000", "ICRF", "GCRF")
#: CENTER_NAME values accepted in an OEM trajectory: the bodies DE421 brings to the Sun.
OEM_CENTERS = ("SUN", "EARTH", "SOLAR SYSTEM BARYCENTER")


@declare(
    summary="Earth->S/C and Sun->S/C positions for a S/C trajectory file (heliocentric J2000 CSV, or CCSDS OEM)",
    reference="seed 000 §5.2.2.1",
    inputs={"path": Port("1", (), "trajectory file: CSV (utc or tdb_s, x_km, y_km, z_km) on the grid, or CCSDS OEM (KVN/XML), interpolated", kind="string"), **_ARC_GRID},
    outputs=_ARC_OUTPUTS,
)
def trajectory_arc(path, start_utc, duration_s, step_s) -> EphemerisArc:
    """Arc for a S/C trajectory file on the grid ``start_utc + k step_s``.

    A CSV file (see :func:`read_trajectory_csv`) is sampled at its own dates: every grid date must
    be one of the file (no interpolation is made).  A CCSDS OEM (KVN or XML, recognised by its
    content; :mod:`fcp.algorithms.oem_trajectory`) is interpolated as each segment's metadata says,
    inside the segments' useable windows; its segments must be in one of :data:`OEM_FRAMES`, centred
    on one of :data:`OEM_CENTERS` (an Earth- or barycentre-centred position becomes heliocentric with
    DE421)."""
    offsets, tdb = _grid(start_utc, float(duration_s), float(step_s))  # bounded before the file is read
    path = Path(path)
    with open_trajectory(path, max_trajectory_bytes()) as handle:
        head = handle.read(64)
    if oem_trajectory.is_oem(head):
        return _arc(offsets, tdb, _oem_positions(path, start_utc, offsets, tdb))
    trajectory = read_trajectory_csv(path)
    index = np.searchsorted(trajectory.tdb_s, tdb)
    found = (index < trajectory.tdb_s.size) & (np.abs(trajectory.tdb_s[np.minimum(index, trajectory.tdb_s.size - 1)] - tdb) < 1e-3)
    if not np.all(found):
        first = int(np.argmin(found))
        raise AlgorithmInputError(
            f"{path}: no position at the arc date {first * float(step_s):g} s after {start_utc} "
            f"(TDB {tdb[first]:.3f} s); the file must hold a position at every step of the arc "
            "(fcp does not interpolate trajectory CSV files): export it on the arc's grid, or as a CCSDS OEM")
    return _arc(offsets, tdb, trajectory.sc_helio_km[index])


def _oem_positions(path: Path, start_utc, offsets: np.ndarray, tdb: np.ndarray) -> np.ndarray:
    """Heliocentric J2000 positions (N, 3), km, of an OEM trajectory at ``tdb``."""
    trajectory = oem_trajectory.read_oem(path)
    system = trajectory.segments[0].time_system
    start = timescales.utc_seconds(_utc_date(start_utc, "start_utc"))

    def describe(k: int) -> str:
        written = f"; {timescales.format_in_system(tdb[k], system)} in the file's time system" if system != "UTC" else ""
        after = f"{offsets[k]:.3f}".rstrip("0").rstrip(".")
        return f"{timescales.format_utc(start + offsets[k])} ({after} s after the arc start{written})"

    owner = np.full(tdb.size, -1)
    for k, segment in enumerate(trajectory.segments):
        inside = (owner < 0) & (tdb >= segment.start_tdb_s - oem_trajectory.WINDOW_EDGE_S) \
            & (tdb <= segment.stop_tdb_s + oem_trajectory.WINDOW_EDGE_S)
        owner[inside] = k
    if np.any(owner < 0):
        raise AlgorithmInputError(
            f"{path}: the arc date {describe(int(np.argmax(owner < 0)))} is outside the trajectory, which covers "
            f"{trajectory.covered(tdb[np.argmax(owner < 0)])} (give a trajectory over the whole arc, or shorten the arc)")
    out = np.empty((tdb.size, 3))
    for k in np.unique(owner):
        segment, rows = trajectory.segments[k], np.flatnonzero(owner == k)
        first = describe(int(rows[0]))
        if segment.ref_frame not in OEM_FRAMES:
            raise AlgorithmInputError(
                f"{path}: {segment.where}, used from the arc date {first}: expected REF_FRAME "
                f"{', '.join(OEM_FRAMES[:-1])} or {OEM_FRAMES[-1]} (J2000 equatorial axes), found "
                f"{oem_trajectory.shown(segment.ref_frame)} (ask flight dynamics for the trajectory in EME2000)")
        if segment.center not in OEM_CENTERS:
            raise AlgorithmInputError(
                f"{path}: {segment.where}, used from the arc date {first}: expected CENTER_NAME "
                f"{', '.join(OEM_CENTERS[:-1])} or {OEM_CENTERS[-1]} (the bodies DE421 brings to the Sun), found "
                f"{oem_trajectory.shown(segment.center)} (ask flight dynamics for a heliocentric trajectory)")
        positions = oem_trajectory.interpolate(segment, tdb[rows], lambda j: describe(int(rows[j])))
        if segment.center != "SUN":
            sun, earth = sun_earth_positions(tdb[rows])
            positions = positions + (earth - sun if segment.center == "EARTH" else -sun)
        out[rows] = positions
    return out
