"""Simulated TM of the star tracker blinding contingencies (Keil & Herfort), for round trips and dry runs.

Truth -> measurements: the ground station signal strength of a rotationally symmetric beam for a
true boresight and Earth direction, the SAS cell currents under Lambert's law, the attitude TM of
the HGA slews (estimated attitude with control noise, true attitude drifted from it), and the
MGA signal and on-board phase of Rosetta's Earth Strobing Mode.  Conventions as
:mod:`fcp.algorithms.contingency` (``R_true = R_est @ delta``, drift = E wrt T).
"""
from __future__ import annotations

import math

import numpy as np

from fcp.algorithms.contingency import SAS_PYRAMID_ANGLE, hga_slew_profile
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.hga_signal import beam_loss_db
from fcp.algorithms.ports import OBT_CHANNEL, Port, channel, simulator
from fcp.algorithms.quaternion import from_axis_angle, qmul, to_matrix


def ground_station_signal(q_true, boresight, earth_direction, half_power_angle, peak_db=-120.0, noise_db=0.0,
                          pattern="gaussian", rng=None, floor_db=None) -> np.ndarray:
    """Signal strength (dB) received for true attitudes ``q_true`` (n, 4) wrt J2000, the true
    boresight (3,) in the HGA = S/C frame and the S/C-to-Earth direction (3,) J2000 (or (n, 3)).
    ``floor_db``: the receiver noise floor, added in power."""
    q = np.atleast_2d(np.asarray(q_true, dtype=float))
    e = np.asarray(earth_direction, dtype=float)
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    e_sc = np.einsum("nji,nj->ni", to_matrix(q), np.broadcast_to(e, (q.shape[0], 3)))
    return signal_from_directions(e_sc, boresight, half_power_angle, peak_db, noise_db, pattern, rng, floor_db)


def signal_from_directions(earth_sc, boresight, half_power_angle, peak_db=-120.0, noise_db=0.0, pattern="gaussian",
                           rng=None, floor_db=None) -> np.ndarray:
    """:func:`ground_station_signal` from the Earth directions (n, 3) in the HGA frame."""
    e_sc = np.atleast_2d(np.asarray(earth_sc, dtype=float))
    e_sc = e_sc / np.linalg.norm(e_sc, axis=1, keepdims=True)
    b = np.asarray(boresight, dtype=float)
    b = b / np.linalg.norm(b)
    off = np.arctan2(np.linalg.norm(np.cross(e_sc, b), axis=1), e_sc @ b)
    s = peak_db - beam_loss_db(off, half_power_angle, pattern)
    if floor_db is not None:
        s = 10.0 * np.log10(10.0 ** (s / 10.0) + 10.0 ** (floor_db / 10.0))
    if noise_db:
        s = s + (rng or np.random.default_rng(0)).normal(0.0, noise_db, s.shape)
    return s


def sas_cell_normals(pyramid_angle=SAS_PYRAMID_ANGLE) -> np.ndarray:
    """Normals of the cells facing +x, -x, +y, -y in the SAS frame (rows): the faces make the
    pyramid angle alpha with the plane perpendicular to the zenith (Keil & Herfort Fig. 5)."""
    c, s = math.cos(pyramid_angle), math.sin(pyramid_angle)
    return np.array([[c, 0, s], [-c, 0, s], [0, c, s], [0, -c, s]])


def sas_currents(sun_sc, sas_to_sc=np.eye(3), pyramid_angle=SAS_PYRAMID_ANGLE, gains=(1, 1, 1, 1), i0=1.0,
                 noise=0.0, rng=None) -> np.ndarray:
    """Cell currents (n, 4) [+x, -x, +y, -y] for Sun directions (n, 3) in the S/C frame: Lambert's
    law ``i0 * gain * max(0, s . n)`` (unlit cells give 0), plus white noise of ``noise``."""
    s = np.atleast_2d(np.asarray(sun_sc, dtype=float))
    s = s / np.linalg.norm(s, axis=1, keepdims=True)
    s_sas = s @ np.asarray(sas_to_sc, dtype=float)
    v = i0 * np.asarray(gains, dtype=float) * np.maximum(0.0, s_sas @ sas_cell_normals(pyramid_angle).T)
    if noise:
        v = np.maximum(0.0, v + (rng or np.random.default_rng(0)).normal(0.0, noise, v.shape))
    return v


def _small_rotations(rng, n: int, sigma: float) -> np.ndarray:
    v = rng.normal(0.0, sigma, (n, 3))
    angle = np.linalg.norm(v, axis=1)
    axis = np.where(angle[:, None] > 0, v / np.where(angle > 0, angle, 1.0)[:, None], [1.0, 0.0, 0.0])
    return from_axis_angle(axis, angle)


@simulator(
    summary="TM of the HGA slews about X then Y and the SAS: estimated attitude with control noise, ground station "
            "signal of the true (drifted) boresight, SAS currents",
    reference="seed 003 §3, §4",
    inputs={"q_nominal": Port("1", (4,), "nominal attitude"),
            "earth_direction": Port("1", (3,), "S/C-to-Earth, J2000"),
            "sun_direction": Port("1", (3,), "S/C-to-Sun, J2000"),
            "boresight": Port("1", (3,), "true HGA boresight, S/C frame"),
            "drift": Port("rad", (3,), "true drift (estimated wrt true frame), rotation vector"),
            "sas_to_sc": Port("1", (3, 3), "SAS axes in the S/C frame"),
            "half_power_angle": Port("rad", (), "3 dB half cone"),
            "amplitude": Port("rad", (), "slew amplitude"), "slew_duration": Port("s", (), "duration of one slew"),
            "dt": Port("s", (), "sampling period"), "gap": Port("s", (), "hold between the slews"),
            "hold": Port("s", (), "hold after the slews"),
            "t_start": Port("s", (), "OBT of the X slew start", kind="time"),
            "noise_db": Port("1", (), "signal noise (dB)"),
            "seed": Port("1", (), "random seed")},
    channels={**OBT_CHANNEL, **{f"q{i}": channel("1", f"estimated attitude q{i}") for i in range(4)},
              "agc": channel("1", "ground station signal strength (dB)"),
              "sas_xp": channel("A", "SAS cell +x current"), "sas_xm": channel("A", "SAS cell -x current"),
              "sas_yp": channel("A", "SAS cell +y current"), "sas_ym": channel("A", "SAS cell -y current")},
)
def simulate_blinding_tm(q_nominal, earth_direction, sun_direction, boresight, drift, sas_to_sc,
                         half_power_angle=math.radians(0.5), amplitude=math.radians(1.0), slew_duration=1800.0,
                         dt=10.0, gap=600.0, hold=300.0, t_start=0.0, peak_db=-120.0, noise_db=0.05,
                         control_noise=math.radians(0.006), sas_gains=(1, 1, 1, 1), sas_noise=0.0, seed=1) -> dict:
    """TM of the Mars Express STR-blinding slews (Keil & Herfort §3, Fig. 2) and the SAS after them.

    From ``t_start``: the slew about X (``slew_duration``), ``gap``, the slew about Y, then
    ``hold`` at the nominal attitude.  The estimated attitude (TM) is the commanded one times a
    white control error of ``control_noise`` (6 mdeg, §3.2); the true attitude is the estimated
    one turned back by ``drift`` (rotation vector of the estimated wrt the true frame, rad, S/C
    frame).  ``agc``: ground station signal strength (dB) of the true boresight; ``sas_*``: cell
    currents at the true attitude.  Channels: obt, q0..q3, agc, sas_xp, sas_xm, sas_yp, sas_ym.
    """
    rng = np.random.default_rng(int(seed))
    q0 = np.asarray(q_nominal, dtype=float)
    drift = np.asarray(drift, dtype=float)
    if drift.shape != (3,):
        raise AlgorithmInputError(f"drift: expected a rotation vector (3,), got shape {drift.shape}")
    px = hga_slew_profile(q0, [1.0, 0.0, 0.0], amplitude, slew_duration, dt)
    py = hga_slew_profile(q0, [0.0, 1.0, 0.0], amplitude, slew_duration, dt)
    n_gap, n_hold = int(round(gap / dt)), int(round(hold / dt))
    # the X slew ends at slew_duration, the Y slew starts at slew_duration + gap (both on the dt grid)
    cmd = np.concatenate([px.quaternions, np.tile(q0, (n_gap - 1, 1)), py.quaternions, np.tile(q0, (n_hold, 1))])
    n = cmd.shape[0]
    obt = float(t_start) + dt * np.arange(n)
    q_est = qmul(cmd, _small_rotations(rng, n, control_noise / math.sqrt(3.0)))
    angle = float(np.linalg.norm(drift))
    axis = drift / angle if angle > 0 else np.array([1.0, 0.0, 0.0])
    q_delta = from_axis_angle(-axis, angle)  # true wrt estimated
    q_true = qmul(q_est, np.broadcast_to(q_delta, (n, 4)))
    agc = ground_station_signal(q_true, boresight, earth_direction, half_power_angle, peak_db, noise_db, rng=rng)
    sun = np.asarray(sun_direction, dtype=float)
    sun_sc = np.einsum("nji,j->ni", to_matrix(q_true), sun / np.linalg.norm(sun))
    v = sas_currents(sun_sc, sas_to_sc, gains=sas_gains, noise=sas_noise, rng=rng)
    return {"obt": obt, "q0": q_est[:, 0], "q1": q_est[:, 1], "q2": q_est[:, 2], "q3": q_est[:, 3], "agc": agc,
            "sas_xp": v[:, 0], "sas_xm": v[:, 1], "sas_yp": v[:, 2], "sas_ym": v[:, 3]}


@simulator(
    summary="TM of Rosetta's Earth Strobing Mode: MGA signal at the ground station and on-board phase",
    reference="seed 003 §6",
    inputs={"commanded_period": Port("s", (), "commanded rotation period"),
            "residual_bias": Port("rad/s", (), "true b_true - b_onboard about the Sun line"),
            "strobing_angle": Port("rad", (), "Earth strobing angle (Sun-Earth separation)"),
            "half_power_angle": Port("rad", (), "MGA 3 dB half cone"),
            "duration": Port("s", (), "record length"), "dt": Port("s", (), "sampling period"),
            "t_start": Port("s", (), "OBT of the first sample", kind="time"),
            "first_peak": Port("s", (), "time of the first Earth passage from t_start"),
            "phase_error": Port("rad", (), "on-board phase at the first passage"),
            "seed": Port("1", (), "random seed")},
    channels={**OBT_CHANNEL, "mga_agc": channel("1", "MGA signal strength at the ground station (dB)"),
              "phase": channel("rad", "on-board guidance phase angle")},
)
def simulate_esm_tm(commanded_period=7200.0, residual_bias=0.0, strobing_angle=math.radians(60.0),
                    half_power_angle=math.radians(5.0), duration=4 * 7200.0, dt=10.0, t_start=0.0,
                    first_peak=1800.0, phase_error=0.3, peak_db=-130.0, floor_db=-160.0, noise_db=0.1,
                    seed=1) -> dict:
    """TM of Rosetta's Earth Strobing Mode at the commanded period (Keil & Herfort §6, Fig. 8).

    The MGA boresight (+X) turns on the cone of half angle ``strobing_angle`` about the Sun line,
    through the Earth; the true rate is the commanded ``2 pi / P`` minus ``residual_bias``
    (``b_true - b_onboard``, rad/s).  The Earth is crossed at ``t_start + first_peak``; the on-board
    phase (channel ``phase``, rad in [0, 2 pi)) is the true phase plus ``phase_error`` (rad) at
    that time and gains ``residual_bias`` per second on it.  Channels: obt, mga_agc (dB), phase.
    """
    rng = np.random.default_rng(int(seed))
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    w_true = 2 * math.pi / float(commanded_period) - float(residual_bias)
    phi = w_true * (t - first_peak)  # true phase from the Earth
    beta = float(strobing_angle)
    cos_d = np.cos(beta) ** 2 + np.sin(beta) ** 2 * np.cos(phi)
    off = np.arccos(np.clip(cos_d, -1.0, 1.0))
    s = peak_db - beam_loss_db(off, half_power_angle, "gaussian")
    s = 10.0 * np.log10(10.0 ** (s / 10.0) + 10.0 ** (floor_db / 10.0)) + rng.normal(0.0, noise_db, n)
    est = (phi + phase_error + float(residual_bias) * (t - first_peak)) % (2 * math.pi)
    return {"obt": float(t_start) + t, "mga_agc": s, "phase": est}
