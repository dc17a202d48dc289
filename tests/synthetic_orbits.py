"""Synthetic heliocentric orbits for the segmentation tests and bench/bench_chebyshev.py: two
Keplerian ellipses (a S/C passing 1.5e6 km from the Earth, and the Earth), written out so that the
profiles do not depend on the project's propagator they would otherwise test."""
from __future__ import annotations

import numpy as np

AU_KM = 149_597_870.7
MU_SUN_KM3_S2 = 1.32712440018e11
DAY_S = 86400.0
EARTH = {"a": 1.0 * AU_KM, "e": 0.0167, "inc": 0.0, "node": 0.0, "argp": 1.8, "m0": 0.0}


def kepler_km(t_s, a, e, inc, node, argp, m0):
    """Heliocentric positions (N, 3) km of a Keplerian ellipse (mean anomaly m0 at t = 0)."""
    mean = m0 + np.sqrt(MU_SUN_KM3_S2 / a**3) * np.asarray(t_s, dtype=float)
    ecc = mean.copy()
    for _ in range(12):  # Newton on Kepler's equation E - e sin E = M
        ecc -= (ecc - e * np.sin(ecc) - mean) / (1.0 - e * np.cos(ecc))
    cn, sn, ci, si, cw, sw = (np.cos(node), np.sin(node), np.cos(inc), np.sin(inc),
                              np.cos(argp), np.sin(argp))
    p_axis = np.array([cn * cw - sn * sw * ci, sn * cw + cn * sw * ci, sw * si])
    q_axis = np.array([-cn * sw - sn * cw * ci, -sn * sw + cn * cw * ci, cw * si])
    return (np.outer(a * (np.cos(ecc) - e), p_axis)
            + np.outer(a * np.sqrt(1.0 - e * e) * np.sin(ecc), q_axis))


def spacecraft_elements(t_ca_s, a=1.2 * AU_KM, e=0.2, inc=0.02, u_ca=np.pi / 6):
    """Elements of an S/C ellipse crossing the Earth's orbit where the Earth is at t_ca_s,
    missing it out of plane by about r sin(inc) sin(u_ca) (1.5e6 km)."""
    earth = kepler_km([t_ca_s], **EARTH)[0]
    r1 = np.linalg.norm(earth)
    nu1 = np.arccos((a * (1 - e * e) / r1 - 1) / e)
    ecc1 = 2 * np.arctan(np.sqrt((1 - e) / (1 + e)) * np.tan(nu1 / 2))
    m1 = ecc1 - e * np.sin(ecc1)
    return {"a": a, "e": e, "inc": inc, "node": np.arctan2(earth[1], earth[0]) - u_ca,
            "argp": u_ca - nu1, "m0": m1 - np.sqrt(MU_SUN_KM3_S2 / a**3) * t_ca_s}


def relative_positions(t, t_ca_s):
    """(N, 6) km at times ``t`` (s): Earth->S/C then Sun->S/C."""
    sc = kepler_km(t, **spacecraft_elements(t_ca_s))
    return np.hstack([sc - kepler_km(t, **EARTH), sc])


def kepler_velocity_km_s(t_s, a, e, inc, node, argp, m0):
    """Velocities (N, 3) km/s of :func:`kepler_km`: dE/dt = n / (1 - e cos E) applied to the
    derivative of its perifocal position (for the OEM tests, whose states carry velocities)."""
    n = np.sqrt(MU_SUN_KM3_S2 / a**3)
    mean = m0 + n * np.asarray(t_s, dtype=float)
    ecc = mean.copy()
    for _ in range(12):
        ecc -= (ecc - e * np.sin(ecc) - mean) / (1.0 - e * np.cos(ecc))
    cn, sn, ci, si, cw, sw = (np.cos(node), np.sin(node), np.cos(inc), np.sin(inc),
                              np.cos(argp), np.sin(argp))
    p_axis = np.array([cn * cw - sn * sw * ci, sn * cw + cn * sw * ci, sw * si])
    q_axis = np.array([-cn * sw - sn * cw * ci, -sn * sw + cn * cw * ci, cw * si])
    rate = n / (1.0 - e * np.cos(ecc))
    return (np.outer(-a * np.sin(ecc) * rate, p_axis)
            + np.outer(a * np.sqrt(1.0 - e * e) * np.cos(ecc) * rate, q_axis))
