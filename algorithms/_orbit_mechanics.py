"""Keplerian orbits as the on-board orbit calculator sees them (Lopez Merida et al. §4), part of
:mod:`fcp.algorithms.orbit_calculator` (import from there): the exact and the on-board (Eq. 7) true
anomaly, osculating elements and states, and the FD reference orbit propagated with J2.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare


#: Geocentric gravitational parameter (km^3/s^2), EGM96/WGS84 value.
MU_EARTH_KM3_S2 = 398600.4418
#: Lunar gravitational parameter (km^3/s^2), DE421 value.
MU_MOON_KM3_S2 = 4902.800066
#: Earth's J2 and equatorial radius (EGM96), for the FD reference orbit of the dry runs.
J2_EARTH = 1.08262668e-3
R_EARTH_KM = 6378.137
_TWO_PI = 2.0 * math.pi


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
    """True anomaly as the Galileo FOC on-board software computes it (Lopez Merida et al. §4, Eq. 7).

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
    """True anomaly error of Eq. 7 over one revolution (Lopez Merida et al. §4, Fig. 10-11).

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


@declare(
    summary="Exact minus on-board (Eq. 7) true anomaly over one revolution, and the along-track arc",
    reference="seed 004 §4 (Eq. 7, Fig. 10-11)",
    inputs={"a_km": Port("km", (), "semi-major axis"), "e": Port("1", (), "eccentricity (< 1)"),
            "samples": Port("1", (), "mean anomalies over the revolution")},
    outputs={"true_anomaly": Port("rad", (None,), "exact true anomaly"),
             "difference": Port("rad", (None,), "exact minus Eq. 7"),
             "along_track_km": Port("km", (None,), "r times the difference"),
             "max_difference": Port("rad", (), "largest |difference|"),
             "max_along_track_km": Port("km", (), "largest |arc|"),
             "true_anomaly_at_max": Port("rad", (2,), "true anomaly of the largest difference, each half orbit")},
)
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
    """Osculating Keplerian elements of a state (Lopez Merida et al. §4: what the command carries at t0).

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


@declare(
    summary="FD reference orbit from osculating elements (numerical propagation with J2)",
    reference="seed 004 §4 (the FD orbit file the command is made from and checked against)",
    inputs={"a_km": Port("km", (), "semi-major axis"), "e": Port("1", (), "eccentricity (< 1)"),
            "i_rad": Port("rad", (), "inclination, ECI J2000"), "raan_rad": Port("rad", (), "right ascension of the ascending node"),
            "argp_rad": Port("rad", (), "argument of perigee"), "mean_anomaly_rad": Port("rad", (), "mean anomaly at the epoch"),
            "duration_s": Port("s", (), "orbit duration"), "step_s": Port("s", (), "sampling step")},
    outputs={"times": Port("s", (None,), "time from the epoch"), "positions": Port("km", (None, 3), "ECI J2000"),
             "velocities": Port("km/s", (None, 3), "ECI J2000")},
)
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
