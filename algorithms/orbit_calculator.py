"""Galileo FOC on-board orbit calculator: command generation, on-board emulation and check (seed 004 §4-5).

The on-board orbit calculator propagates the S/C (and the Sun and the Moon) with a *linear*
Keplerian model: osculating elements at a reference time t0 (ECI J2000, the sixth element being the
mean anomaly) plus their time derivatives, computed on ground from the elements at t0 and at
t1 = t0 + 7 days (seed 004 §4).  On board, the mean anomaly is turned into a true anomaly with the
series of Eq. 7, ``nu = M + 2 e sin M + 5/4 e^2 sin 2M``, accurate for Galileo's near-circular
operational orbit and not for the e ~ 0.23 injection orbit of FOC L3: the FD check tool, emulating
it, found a ~450 km along-track error (seed 004 §4, Fig. 9-11).

Conventions
-----------
Frame
    ECI J2000 (EME2000); DE421's ICRF axes for the Sun and the Moon (frame bias ~1e-7 rad,
    negligible against the direction thresholds).
Units
    km, km/s (the unit of FD orbit files and of the command), angles in rad, times in s.
Elements
    ``[a_km, e, i, raan, argp, mean_anomaly]``; angles wrapped to [0, 2 pi), as the command carries
    them (the seed's [0, 360) deg).  Rates per second, ``[da/dt, de/dt, di/dt, draan/dt, dargp/dt,
    dM/dt]``.
Time
    Offsets in seconds from t0 (elapsed seconds; the UTC -> TDB conversion is done once at t0 for
    DE421, since TDB - UTC changes by less than 2 ms over the 7-day interval when no leap second
    falls in it).
RTN errors
    On-board minus FD position in the FD orbit's local frame: R along r, N along h = r x v,
    T = N x R (along-track, positive in the direction of motion).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError

__all__ = [
    "MU_EARTH_KM3_S2", "true_anomaly", "onboard_true_anomaly", "anomaly_error_over_orbit",
    "elements_from_state", "position_from_elements", "fd_orbit", "OrbitCommand", "generate_command",
    "propagate_command", "CommandCheck", "check_command",
]

#: Geocentric gravitational parameter (km^3/s^2), EGM96/WGS84 value.
MU_EARTH_KM3_S2 = 398600.4418
#: Lunar gravitational parameter (km^3/s^2), DE421 value.
MU_MOON_KM3_S2 = 4902.800066
#: Earth's J2 and equatorial radius (EGM96), for the FD reference orbit of the dry runs.
J2_EARTH = 1.08262668e-3
R_EARTH_KM = 6378.137
_TWO_PI = 2.0 * math.pi
_DAY_S = 86400.0


def _eccentricity(e) -> np.ndarray:
    values = np.asarray(e, dtype=float)
    if not np.all(np.isfinite(values)):
        raise AlgorithmInputError(f"e: expected a finite eccentricity, got {e!r}")
    if np.any((values < 0.0) | (values >= 1.0)):
        bad = float(values[(values < 0.0) | (values >= 1.0)].flat[0])
        raise AlgorithmInputError(
            f"e: expected an elliptic orbit, 0 <= e < 1, got e = {bad:g} (the on-board orbit "
            "calculator and Kepler's equation here are defined for closed orbits only)")
    return values


def _mean_anomaly(mean_anomaly) -> np.ndarray:
    m = np.asarray(mean_anomaly, dtype=float)
    if not np.all(np.isfinite(m)):
        raise AlgorithmInputError("mean_anomaly: expected finite angles in rad, got NaN or infinity")
    return m


def true_anomaly(mean_anomaly, e):
    """Exact true anomaly from the mean anomaly: Kepler's equation solved to machine precision.

    Parameters
    ----------
    mean_anomaly : float or ndarray, rad
        Any real value; the result lies in the same revolution (``nu - M`` in (-pi, pi)), so
        ``true_anomaly(M + 2 pi k, e) = true_anomaly(M, e) + 2 pi k``.
    e : float or ndarray, 0 <= e < 1
        Eccentricity (broadcast against ``mean_anomaly``).

    Returns
    -------
    float or ndarray, rad

    Newton's iteration on ``E - e sin E = M`` from ``E = M`` (``E = pi`` with the sign of M for
    e >= 0.8, Danby), M reduced to [-pi, pi), until the step is below 4 ulp of pi, then
    ``nu = 2 atan2(sqrt(1+e) sin(E/2), sqrt(1-e) cos(E/2))``, continuous in E.
    """
    ecc_arr = _eccentricity(e)
    m = _mean_anomaly(mean_anomaly)
    m, ecc_arr = np.broadcast_arrays(m, ecc_arr)
    turns = np.floor((m + math.pi) / _TWO_PI)
    reduced = m - turns * _TWO_PI
    big = np.where(reduced >= 0.0, math.pi, -math.pi)
    anomaly = np.where(ecc_arr >= 0.8, big, reduced)
    for _ in range(60):
        step = (anomaly - ecc_arr * np.sin(anomaly) - reduced) / (1.0 - ecc_arr * np.cos(anomaly))
        anomaly = anomaly - step
        if np.all(np.abs(step) <= 4.0 * np.finfo(float).eps * math.pi):
            break
    nu = 2.0 * np.arctan2(np.sqrt(1.0 + ecc_arr) * np.sin(anomaly / 2.0),
                          np.sqrt(1.0 - ecc_arr) * np.cos(anomaly / 2.0))
    result = nu + turns * _TWO_PI
    return float(result) if result.ndim == 0 else result


def onboard_true_anomaly(mean_anomaly, e):
    """True anomaly as the Galileo FOC on-board software computes it (seed 004 §4, Eq. 7).

    ``nu = M + 2 e sin M + 5/4 e^2 sin 2M`` (rad), the series of the equation of the centre to
    second order in e; its error is O(e^3): ~0.9 deg at e = 0.23, zero at perigee and apogee.
    Same arguments as :func:`true_anomaly`; e >= 1 is refused there too (the series has no meaning
    for an open orbit).
    """
    ecc_arr = _eccentricity(e)
    m = _mean_anomaly(mean_anomaly)
    result = m + 2.0 * ecc_arr * np.sin(m) + 1.25 * ecc_arr ** 2 * np.sin(2.0 * m)
    return float(result) if np.ndim(result) == 0 else result


class AnomalyError(NamedTuple):
    """True anomaly error of Eq. 7 over one revolution (seed 004 §4, Fig. 10-11).

    Attributes
    ----------
    true_anomaly : ndarray, shape (N,), rad
        Exact true anomaly of each sample, [0, 2 pi).
    difference : ndarray, shape (N,), rad
        Exact minus on-board (Eq. 7) true anomaly.
    along_track_km : ndarray, shape (N,), km
        The arc ``r * difference`` at the exact radius.
    max_difference : float, rad
        Largest |difference|.
    max_along_track_km : float, km
        Largest |along_track_km|.
    true_anomaly_at_max : ndarray, shape (2,), rad
        True anomaly of the largest |difference| in each half orbit (outbound, inbound).
    """

    true_anomaly: np.ndarray
    difference: np.ndarray
    along_track_km: np.ndarray
    max_difference: float
    max_along_track_km: float
    true_anomaly_at_max: np.ndarray


def anomaly_error_over_orbit(a_km, e, samples=3601) -> AnomalyError:
    """The seed's on-the-fly script: exact vs on-board true anomaly over one revolution.

    ``samples`` mean anomalies evenly spaced over [0, 2 pi]; ``r = a (1 - e^2) / (1 + e cos nu)``.
    """
    if not (math.isfinite(a_km) and a_km > 0.0):
        raise AlgorithmInputError(f"a_km: expected a positive semi-major axis in km, got {a_km!r}")
    ecc = float(_eccentricity(e))
    n = int(samples)
    if n < 9:
        raise AlgorithmInputError(f"samples: expected at least 9 samples over the orbit, got {n}")
    m = np.linspace(0.0, _TWO_PI, n)
    nu = true_anomaly(m, ecc)
    diff = nu - onboard_true_anomaly(m, ecc)
    r = a_km * (1.0 - ecc ** 2) / (1.0 + ecc * np.cos(nu))
    arc = r * diff
    half = nu <= math.pi
    at_max = np.array([nu[half][np.argmax(np.abs(diff[half]))], nu[~half][np.argmax(np.abs(diff[~half]))]])
    return AnomalyError(np.remainder(nu, _TWO_PI), diff, arc, float(np.max(np.abs(diff))),
                        float(np.max(np.abs(arc))), at_max)


# --------------------------------------------------------------------------------------------
# Elements <-> state
# --------------------------------------------------------------------------------------------

def _vectors(name: str, values, count: int | None = None) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise AlgorithmInputError(f"{name}: expected shape (N, 3), got {np.shape(values)}")
    if count is not None and arr.shape[0] != count:
        raise AlgorithmInputError(f"{name}: expected {count} rows (one per time), got {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        raise AlgorithmInputError(f"{name}: expected finite values, got NaN or infinity")
    return arr


def elements_from_state(r_km, v_km_s, mu_km3_s2=MU_EARTH_KM3_S2) -> np.ndarray:
    """Osculating Keplerian elements of a state (seed 004 §4: what the command carries at t0).

    Parameters
    ----------
    r_km, v_km_s : array_like, shape (3,) or (N, 3)
        Position (km) and velocity (km/s), ECI J2000.
    mu_km3_s2 : float
        Gravitational parameter of the central body (plus the orbiting one, for the Sun and Moon).

    Returns
    -------
    ndarray, shape (6,) or (N, 6)
        ``[a_km, e, i, raan, argp, M]``, angles in rad wrapped to [0, 2 pi).  For e < 1e-11 the
        perigee is undefined: argp = 0 and M is the argument of latitude.
    """
    single = np.ndim(r_km) == 1
    r = _vectors("r_km", r_km)
    v = _vectors("v_km_s", v_km_s, r.shape[0])
    rn = np.linalg.norm(r, axis=1)
    if np.any(rn <= 0.0):
        raise AlgorithmInputError("r_km: expected a non-zero position, got the centre of the Earth")
    h = np.cross(r, v)
    hn = np.linalg.norm(h, axis=1)
    if np.any(hn <= 1e-12 * rn * np.linalg.norm(v, axis=1)):
        raise AlgorithmInputError("r_km, v_km_s: degenerate (rectilinear) state, position parallel to velocity")
    energy = 0.5 * np.sum(v * v, axis=1) - mu_km3_s2 / rn
    if np.any(energy >= 0.0):
        raise AlgorithmInputError(
            "r_km, v_km_s: expected a closed orbit (negative energy), got an escape state "
            "(e >= 1); the on-board orbit calculator cannot carry it")
    a = -mu_km3_s2 / (2.0 * energy)
    e_vec = np.cross(v, h) / mu_km3_s2 - r / rn[:, None]
    ecc = np.linalg.norm(e_vec, axis=1)
    inc = np.arccos(np.clip(h[:, 2] / hn, -1.0, 1.0))
    node = np.cross(np.array([0.0, 0.0, 1.0]), h)
    nn = np.linalg.norm(node, axis=1)
    if np.any(nn <= 1e-12 * hn):
        raise AlgorithmInputError(
            "r_km, v_km_s: equatorial orbit (i = 0 or 180 deg), the ascending node is undefined; "
            "the command's Keplerian elements need an inclined orbit")
    raan = np.arctan2(node[:, 1], node[:, 0])
    # argument of latitude u from the node line, in the orbit plane
    p_hat = node / nn[:, None]
    q_hat = np.cross(h / hn[:, None], p_hat)
    u = np.arctan2(np.sum(r * q_hat, axis=1), np.sum(r * p_hat, axis=1))
    circular = ecc < 1e-11
    argp = np.where(circular, 0.0, np.arctan2(np.sum(e_vec * q_hat, axis=1), np.sum(e_vec * p_hat, axis=1)))
    # The perigee of a nearly circular orbit is known to ~eps/e rad only (e_vec is the difference of
    # two vectors of norm ~1, each rounded to a few eps): within 2^8 eps/e of the node, argp is
    # rounding noise that differs from one CPU to another (9.0e-13 or 8.5e-13 rad at e = 2e-4 for
    # one orbit with two BLAS kernels) and would reach the orbit calculator TC as another word. It
    # is the node: argp = 0, the anomaly counted from the node, which moves the perigee, and the
    # position, by at most a 2^8 eps (2 micrometres at 30,000 km).
    argp = np.where(np.abs(argp) * ecc <= 2.0**8 * np.finfo(float).eps, 0.0, argp)
    nu = u - argp
    ecc_anom = 2.0 * np.arctan2(np.sqrt(1.0 - ecc) * np.sin(nu / 2.0), np.sqrt(1.0 + ecc) * np.cos(nu / 2.0))
    mean = ecc_anom - ecc * np.sin(ecc_anom)
    out = np.column_stack([a, ecc, inc, np.remainder(raan, _TWO_PI), np.remainder(argp, _TWO_PI),
                           np.remainder(mean, _TWO_PI)])
    return out[0] if single else out


def position_from_elements(elements, nu) -> np.ndarray:
    """Position (km, ECI) on the conic of ``elements`` ``[a, e, i, raan, argp, ...]`` at true anomaly nu.

    ``elements`` shape (6,) or (N, 6), ``nu`` (rad) broadcast against its rows; returns (N, 3).
    """
    el = np.atleast_2d(np.asarray(elements, dtype=float))
    a, e, inc, raan, argp = (el[:, k] for k in range(5))
    nu = np.asarray(nu, dtype=float)
    r = a * (1.0 - e ** 2) / (1.0 + e * np.cos(nu))
    u = argp + nu
    cu, su, co, so, ci, si = np.cos(u), np.sin(u), np.cos(raan), np.sin(raan), np.cos(inc), np.sin(inc)
    return np.column_stack([r * (co * cu - so * su * ci), r * (so * cu + co * su * ci), r * su * si])


def _state_from_elements(elements, mu) -> tuple[np.ndarray, np.ndarray]:
    a, e, inc, raan, argp, m = (float(x) for x in elements)
    nu = true_anomaly(m, e)
    p = a * (1.0 - e * e)
    r = p / (1.0 + e * math.cos(nu))
    rot = _perifocal_to_eci(inc, raan, argp)
    r_pf = np.array([r * math.cos(nu), r * math.sin(nu), 0.0])
    v_pf = math.sqrt(mu / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])
    return rot @ r_pf, rot @ v_pf


def _perifocal_to_eci(inc, raan, argp) -> np.ndarray:
    co, so, ci, si, cw, sw = (math.cos(raan), math.sin(raan), math.cos(inc), math.sin(inc),
                              math.cos(argp), math.sin(argp))
    return np.array([[co * cw - so * sw * ci, -co * sw - so * cw * ci, so * si],
                     [so * cw + co * sw * ci, -so * sw + co * cw * ci, -co * si],
                     [sw * si, cw * si, ci]])


class FdOrbit(NamedTuple):
    """FD reference orbit on a regular grid (ECI J2000).

    Attributes
    ----------
    times : ndarray, shape (N,), s from the epoch
    positions : ndarray, shape (N, 3), km
    velocities : ndarray, shape (N, 3), km/s
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray


def fd_orbit(a_km, e, i_rad, raan_rad, argp_rad, mean_anomaly_rad, duration_s, step_s) -> FdOrbit:
    """FD orbit from osculating elements at the epoch: numerical propagation with Earth's J2.

    Stands in for the FD orbit file (the orbit determination's prediction) in the dry runs and
    tests: J2 makes the node and perigee drift (~ -0.04 and +0.05 deg/day for the FOC L3
    injection orbit), so the command's decay rates and the check interval are exercised.
    DOP853 with rtol 1e-11 (position error well below 1 m over 7 days for a 12-h orbit).
    """
    from scipy.integrate import solve_ivp

    elements = np.array([a_km, e, i_rad, raan_rad, argp_rad, mean_anomaly_rad], dtype=float)
    if not np.all(np.isfinite(elements)):
        raise AlgorithmInputError("elements: expected finite values, got NaN or infinity")
    _eccentricity(e)
    if not a_km * (1.0 - e) > R_EARTH_KM:
        raise AlgorithmInputError(
            f"a_km, e: expected a perigee above the Earth's surface ({R_EARTH_KM} km), got "
            f"a (1 - e) = {a_km * (1.0 - e):.1f} km")
    if not (duration_s > 0.0 and step_s > 0.0):
        raise AlgorithmInputError(f"duration_s, step_s: expected positive values, got {duration_s}, {step_s}")
    count = int(round(duration_s / step_s))
    if count > 200_000:
        raise AlgorithmInputError(f"duration_s / step_s: expected at most 200000 samples, got {count} (use a larger step)")
    times = np.arange(count + 1) * float(step_s)
    r0, v0 = _state_from_elements(elements, MU_EARTH_KM3_S2)
    k = 1.5 * J2_EARTH * MU_EARTH_KM3_S2 * R_EARTH_KM ** 2

    def rhs(_t, y):
        x, yy, z = y[:3]
        r2 = x * x + yy * yy + z * z
        r = math.sqrt(r2)
        f = 5.0 * z * z / r2
        c = -MU_EARTH_KM3_S2 / (r2 * r)
        j = k / (r2 * r2 * r)
        return [y[3], y[4], y[5],
                c * x + j * x * (f - 1.0), c * yy + j * yy * (f - 1.0), c * z + j * z * (f - 3.0)]

    sol = solve_ivp(rhs, (0.0, times[-1]), np.concatenate([r0, v0]), method="DOP853", t_eval=times,
                    rtol=1e-11, atol=1e-9)
    return FdOrbit(times, sol.y[:3].T.copy(), sol.y[3:].T.copy())


# --------------------------------------------------------------------------------------------
# The command
# --------------------------------------------------------------------------------------------

class OrbitCommand(NamedTuple):
    """On-board orbit calculator parameters (seed 004 §4).

    Attributes
    ----------
    elements, rates : ndarray, shape (6,)
        S/C elements at t0 ``[a_km, e, i, raan, argp, M]`` (angles in [0, 2 pi)) and their rates
        per second.
    sun_elements, sun_rates, moon_elements, moon_rates : ndarray, shape (6,)
        The same for the geocentric orbits of the Sun and of the Moon (DE421).
    interval_s : float
        t1 - t0 (7 days by default).
    epoch_tdb_s : float
        t0, TDB seconds since J2000.
    """

    elements: np.ndarray
    rates: np.ndarray
    sun_elements: np.ndarray
    sun_rates: np.ndarray
    moon_elements: np.ndarray
    moon_rates: np.ndarray
    interval_s: float
    epoch_tdb_s: float = 0.0


def _rates(el0: np.ndarray, el1: np.ndarray, dt: float, mu: float) -> np.ndarray:
    """Element rates from t0 to t1, the angles defined in [0, 2 pi) (seed 004 §4).

    The node and perigee move by much less than half a turn in 7 days: their difference is taken
    in (-pi, pi].  The mean anomaly makes many revolutions (14 for a 12-h orbit): the number of
    whole turns is the one that brings the rate closest to the mean motion sqrt(mu/a^3) - a plain
    difference of wrapped angles would give a rate off by 2 pi k / 7 days.
    """
    diff = el1 - el0
    for k in (2, 3, 4):
        diff[k] = (diff[k] + math.pi) % _TWO_PI - math.pi
    mean_motion = 0.5 * (math.sqrt(mu / el0[0] ** 3) + math.sqrt(mu / el1[0] ** 3))
    turns = round((mean_motion * dt - diff[5]) / _TWO_PI)
    diff[5] += turns * _TWO_PI
    return diff / dt


def _body_states(tdb0_s: float, offsets: np.ndarray, target: int) -> tuple[np.ndarray, np.ndarray]:
    """Geocentric position (km) and velocity (km/s, central differences at +-30 s) from DE421."""
    from fcp.algorithms import ephemerides as eph

    de = eph.load_de421()

    def geo(t):
        earth = de.position_km(eph.EMB, eph.EARTH, t)
        if target == eph.MOON:
            return de.position_km(eph.EMB, eph.MOON, t) - earth
        return de.position_km(eph.SSB, eph.SUN, t) - de.position_km(eph.SSB, eph.EMB, t) - earth

    t = tdb0_s + np.asarray(offsets, dtype=float)
    h = 30.0
    return geo(t), (geo(t + h) - geo(t - h)) / (2.0 * h)


def _sun_moon(tdb0_s: float, interval_s: float):
    from fcp.algorithms import ephemerides as eph

    out = []
    for target, mu in ((eph.SUN, eph.MU_SUN_KM3_S2 + MU_EARTH_KM3_S2), (eph.MOON, MU_EARTH_KM3_S2 + MU_MOON_KM3_S2)):
        r, v = _body_states(tdb0_s, np.array([0.0, interval_s]), target)
        el = elements_from_state(r, v, mu)
        out += [el[0], _rates(el[0].copy(), el[1], interval_s, mu)]
    return out


def _fd_index(times: np.ndarray, t: float, name: str) -> int:
    k = int(np.argmin(np.abs(times - t)))
    if abs(times[k] - t) > 1e-6 * max(1.0, abs(t)):
        raise AlgorithmInputError(
            f"{name}: expected the FD orbit to have a sample at {t:.0f} s from its start, found "
            f"the nearest at {times[k]:.0f} s (give an orbit covering t0 .. t1 on a grid that contains t1)")
    return k


def _fd(times, positions, velocities):
    t = np.asarray(times, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise AlgorithmInputError(f"times: expected at least 2 samples of the FD orbit, got shape {t.shape}")
    if not np.all(np.diff(t) > 0.0):
        raise AlgorithmInputError("times: expected strictly increasing FD orbit times")
    return t, _vectors("positions", positions, t.size), _vectors("velocities", velocities, t.size)


def generate_command(times, positions, velocities, epoch_tdb_s, interval_s=7 * _DAY_S) -> OrbitCommand:
    """On-board orbit calculator command from the FD orbit (seed 004 §4).

    Parameters
    ----------
    times : ndarray, shape (N,), s
        FD orbit times from t0 (the first sample is t0; t0 + interval_s must be a sample).
    positions, velocities : ndarray, shape (N, 3), km and km/s, ECI J2000
    epoch_tdb_s : float
        t0 as TDB seconds since J2000 (for the Sun and Moon from DE421).
    interval_s : float
        t1 - t0, default 7 days (seed 004 §4).

    Returns
    -------
    OrbitCommand
        Osculating elements at t0 (mean anomaly as sixth element, angles in [0, 2 pi)) and the
        rates from t0 to t1, for the S/C, the Sun and the Moon.
    """
    t, r, v = _fd(times, positions, velocities)
    if not interval_s > 0.0:
        raise AlgorithmInputError(f"interval_s: expected a positive interval, got {interval_s}")
    k0 = _fd_index(t, t[0], "times")
    k1 = _fd_index(t, t[0] + interval_s, "interval_s")
    el = elements_from_state(r[[k0, k1]], v[[k0, k1]])
    rates = _rates(el[0].copy(), el[1], interval_s, MU_EARTH_KM3_S2)
    sun_el, sun_rates, moon_el, moon_rates = _sun_moon(float(epoch_tdb_s), float(interval_s))
    # The TC carries IEEE 754 single precision (representative encoding): the command is made of
    # the values the spacecraft receives, so that the check emulates exactly what flies (the
    # rounding moves the S/C by ~0.1 km over the 7 days, mostly through the rate of M, i.e. 1 %
    # of the 10 km along-track threshold).
    single = [np.asarray(x, dtype=np.float32).astype(float)
              for x in (el[0], rates, sun_el, sun_rates, moon_el, moon_rates)]
    return OrbitCommand(*single, float(interval_s), float(epoch_tdb_s))


def propagate_command(elements, rates, offsets, exact=False) -> np.ndarray:
    """On-board propagation of the commanded parameters (the FD check tool's emulation, seed 004 §4).

    ``elements(t) = elements + rates * t``, angles wrapped to [0, 2 pi); true anomaly from Eq. 7
    (:func:`onboard_true_anomaly`), or from Kepler's equation with ``exact=True`` (what a correct
    on-board model would give).  ``offsets`` (s from t0) shape (N,); returns positions (N, 3), km.
    """
    el0 = np.asarray(elements, dtype=float)
    rt = np.asarray(rates, dtype=float)
    if el0.shape != (6,) or rt.shape != (6,):
        raise AlgorithmInputError(f"elements, rates: expected shape (6,), got {el0.shape} and {rt.shape}")
    dt = np.atleast_1d(np.asarray(offsets, dtype=float))
    el = el0[None, :] + rt[None, :] * dt[:, None]
    el[:, 2:] = np.remainder(el[:, 2:], _TWO_PI)
    _eccentricity(el[:, 1])
    nu = (true_anomaly if exact else onboard_true_anomaly)(el[:, 5], el[:, 1])
    return position_from_elements(el, nu)


class CommandCheck(NamedTuple):
    """Check of an on-board orbit calculator command against the FD orbit (seed 004 §4).

    Attributes
    ----------
    offsets : ndarray, shape (N,), s from t0
    rtn_errors : ndarray, shape (N, 3), km
        On-board minus FD position: radial, along-track, cross-track.
    position_errors : ndarray, shape (N,), km
    along_track_at_uplink : float, km
        Along-track error at the uplink (execution) time.
    max_along_track, max_radial, max_cross_track, max_position_error : float, km
        Largest |error| over the check interval.
    jump : float, km
        Distance between the positions of this command and of the previous one at the uplink
        time (0 when no previous command is given).
    sun_depointing, moon_depointing : ndarray, shape (N,), rad
        Angle between the on-board and the DE421 Earth-Sun / Earth-Moon directions.
    max_sun_depointing, max_moon_depointing : float, rad
    """

    offsets: np.ndarray
    rtn_errors: np.ndarray
    position_errors: np.ndarray
    along_track_at_uplink: float
    max_along_track: float
    max_radial: float
    max_cross_track: float
    max_position_error: float
    jump: float
    sun_depointing: np.ndarray
    moon_depointing: np.ndarray
    max_sun_depointing: float
    max_moon_depointing: float


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1))


def check_command(command: OrbitCommand, times, positions, velocities, epoch_tdb_s, uplink_offset_s=0.0,
                  previous: OrbitCommand | None = None, previous_epoch_offset_s=0.0) -> CommandCheck:
    """Errors of the on-board propagation of ``command`` w.r.t. the FD orbit over its samples.

    Parameters
    ----------
    command : OrbitCommand
    times, positions, velocities : FD orbit (s from t0, km, km/s), the check interval
    epoch_tdb_s : float
        t0, TDB seconds since J2000 (DE421 Sun and Moon).
    uplink_offset_s : float
        Execution time of the command, s from t0 (within the FD orbit).
    previous : OrbitCommand, optional
        The command in use on board, for the jump at the uplink time.
    previous_epoch_offset_s : float
        t0 of the previous command minus t0 of this one (s, usually negative).
    """
    t, r, v = _fd(times, positions, velocities)
    if not t[0] <= uplink_offset_s <= t[-1]:
        raise AlgorithmInputError(
            f"uplink_offset_s: expected the uplink within the FD orbit [{t[0]:.0f}, {t[-1]:.0f}] s "
            f"from t0, got {uplink_offset_s:.0f} s")
    onboard = propagate_command(command.elements, command.rates, t)
    diff = onboard - r
    radial = r / np.linalg.norm(r, axis=1)[:, None]
    normal = np.cross(r, v)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    along = np.cross(normal, radial)
    rtn = np.column_stack([np.sum(diff * radial, axis=1), np.sum(diff * along, axis=1), np.sum(diff * normal, axis=1)])
    along_up = float(np.interp(uplink_offset_s, t, rtn[:, 1]))
    jump = 0.0
    if previous is not None:
        here = propagate_command(command.elements, command.rates, [uplink_offset_s])
        there = propagate_command(previous.elements, previous.rates, [uplink_offset_s - previous_epoch_offset_s])
        jump = float(np.linalg.norm(here - there))
    from fcp.algorithms import ephemerides as eph

    sun_true, _ = _body_states(float(epoch_tdb_s), t, eph.SUN)
    moon_true, _ = _body_states(float(epoch_tdb_s), t, eph.MOON)
    sun_dev = _angle(propagate_command(command.sun_elements, command.sun_rates, t), sun_true)
    moon_dev = _angle(propagate_command(command.moon_elements, command.moon_rates, t), moon_true)
    pos = np.linalg.norm(diff, axis=1)
    return CommandCheck(t, rtn, pos, along_up, float(np.max(np.abs(rtn[:, 1]))), float(np.max(np.abs(rtn[:, 0]))),
                        float(np.max(np.abs(rtn[:, 2]))), float(np.max(pos)), jump, sun_dev, moon_dev,
                        float(np.max(sun_dev)), float(np.max(moon_dev)))


# --------------------------------------------------------------------------------------------
# Procedure-facing forms (UTC dates, the previous command as the TC gave it)
# --------------------------------------------------------------------------------------------

def _tdb(utc, name: str) -> float:
    from fcp.algorithms import ephemerides as eph

    try:
        return float(eph.utc_to_tdb_seconds([utc])[0])
    except AlgorithmInputError as exc:
        raise AlgorithmInputError(f"{name}: {exc}") from None


def command_from_fd_orbit(times, positions, velocities, epoch_utc, interval_s=7 * _DAY_S) -> OrbitCommand:
    """:func:`generate_command` with t0 as a UTC date (ISO 8601 with Z), the FD orbit's first sample."""
    return generate_command(times, positions, velocities, _tdb(epoch_utc, "epoch_utc"), interval_s)


def check_fd_orbit_command(command: OrbitCommand, times, positions, velocities, epoch_utc, uplink_utc) -> CommandCheck:
    """:func:`check_command` with t0 and the uplink (execution) time as UTC dates."""
    t0 = _tdb(epoch_utc, "epoch_utc")
    return check_command(command, times, positions, velocities, t0, _tdb(uplink_utc, "uplink_utc") - t0)


def command_jump(command: OrbitCommand, previous_command, epoch_utc, previous_epoch_utc, uplink_utc) -> float:
    """Distance (km) between the on-board positions of the new and of the previous command at the uplink.

    ``previous_command`` : array_like, shape (2, 6)
        The previous command as uplinked: row 0 the elements ``[a_km, e, i, raan, argp, M]`` (rad),
        row 1 their rates (per s); ``previous_epoch_utc`` its t0.
    """
    prev = np.asarray(previous_command, dtype=float)
    if prev.shape != (2, 6) or not np.all(np.isfinite(prev)):
        raise AlgorithmInputError(
            f"previous_command: expected shape (2, 6), elements then rates, finite, got shape {prev.shape}")
    if not prev[0, 0] > 0.0:
        raise AlgorithmInputError(
            f"previous_command: expected a positive semi-major axis (km) in row 0, got {prev[0, 0]:g} "
            "(give the previous command's parameters, or do not check the jump)")
    t0 = _tdb(epoch_utc, "epoch_utc")
    up = _tdb(uplink_utc, "uplink_utc") - t0
    here = propagate_command(command.elements, command.rates, [up])
    there = propagate_command(prev[0], prev[1], [up + t0 - _tdb(previous_epoch_utc, "previous_epoch_utc")])
    return float(np.linalg.norm(here - there))
