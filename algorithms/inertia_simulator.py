"""Simulated TM of the inertia calibration slew (RO-MMT-TN-2180 §13.2, §13.4), for round trips and dry runs.

Used instead of the seed's ROSACE simulator.  The truth is a rigid S/C with three reaction wheels
and the two solar arrays turning about S/C Y (their own inertia about Y, their rate set by the SADE
speed level), free of external torque: the total angular momentum is exactly conserved in the
inertial frame, whatever the control does.  An 8 Hz attitude controller (PD on the attitude error,
feed-forward of the guidance acceleration and compensation of the gyroscopic torque, both with the
on-board inertia) makes the S/C follow a guidance profile, either FCP-AC0044's (its
``slew.slew_sequence`` output) or the seed's reference slew (:func:`reference_slew_profile`).
The S/C inertia may drift slowly (the solar arrays' motion, §13.4.2).

The TM is then measured from the truth (:func:`measure_slew`): gyro rates as the IMP gives them
(accumulated angle with angular random walk and read-out noise, quantised to its lsb, differenced
at the TM rate; :class:`fcp.algorithms.gyro_simulator.GyroModel`), scaled by the noise
amplification factor of the gyro configuration (RO-MMT-TN-2180 §13.4.4 run 5); wheel speeds with
tachometer noise, turned into the on-board S/C-axes momentum estimate; the gyro-stellar attitude
estimate with white noise per axis.  Everything random comes from one seeded numpy Generator.

Conventions: quaternions scalar first, S/C w.r.t. inertial (``to_matrix(q) @ v_sc == v_inertial``),
Hamilton product; rates and momenta in S/C axes (rad/s, N.m.s); wheel quantities in the wheel
frame ``h_wheel = sc_to_rw @ h_sc`` (RO-MMT-TN-2180 §14.3.1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import finite, positive_number
from fcp.algorithms.gyro_simulator import REF13_GYRO, GyroModel
from fcp.algorithms.ports import GYRO_CHANNELS, OBT_CHANNEL, Port, channel, simulator
from fcp.algorithms.quaternion import qconj, qmul

__all__ = ["REFERENCE_RATE_MAX", "REFERENCE_STARTS", "REFERENCE_DURATIONS", "REPRESENTATIVE_TRUE_INERTIA",
           "SADE_LEVEL_4_RATE", "SADE_LEVEL_5_RATE", "SADE_MODES", "SlewProfile", "SlewTruth", "SlewNoise",
           "reference_slew_profile", "simulate_slew", "measure_slew", "simulate_calibration_slew_tm",
           "simulate_pre_slew_tm"]

#: Peak rates of the seed's reference slew about X, Y, Z (rad/s), RO-MMT-TN-2180 §13.4.1.
REFERENCE_RATE_MAX = (1.5e-3, 3.5e-3, 1.5e-3)
#: Starts of its X, Y, Z single-axis slews from the GSP entry (s): 585, 738.75 and 892.5 s of the
#: seed's simulation, GSP entered at 584.875 s (Table 13.4-1), taken as 585 s.
REFERENCE_STARTS = (0.0, 153.75, 307.5)
#: Their durations (s): 585-892.5, 738.75-1046.25, 892.5-1200 s.
REFERENCE_DURATIONS = (307.5, 307.5, 307.5)
#: A true inertia like the seed's (kg.m^2): its estimate of §13.4.2 minus its error matrix |dJ|,
#: with signs chosen by fcp (the seed prints absolute errors) -- REPRESENTATIVE.
REPRESENTATIVE_TRUE_INERTIA = ((17404.4, 24.7, 168.8), (24.7, 1693.3, 0.8), (168.8, 0.8, 17391.9))
#: SADE speed levels 4 and 5 (rad/s), RO-MMT-TN-2180 §13.2.2: 0.05 and 0.3 deg/s.
SADE_LEVEL_4_RATE = math.radians(0.05)
SADE_LEVEL_5_RATE = math.radians(0.3)
#: ``off``: arrays fixed (run 3); ``limited``: tracking at level 4 at most, a steady 0.05 deg/s
#: (reference run); ``unlimited``: autonomous tracking oscillating between levels 4 and 5 (run 4).
SADE_MODES = ("off", "limited", "unlimited")
# Period of the level 4/5 oscillation (s): REPRESENTATIVE, the seed gives none.
_SADE_OSCILLATION_PERIOD_S = 20.0


@dataclass(frozen=True)
class SlewProfile:
    """A guidance profile: ``times`` (s from its start, shape (n,)), ``quaternions`` (n, 4) and body
    ``rates`` (n, 3, rad/s)."""

    times: np.ndarray
    quaternions: np.ndarray
    rates: np.ndarray


@dataclass(frozen=True)
class SlewTruth:
    """What the S/C really did, at the TM dates.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time from the slew start (s); negative before it (inertial pointing at rest).
    q, q_ref : ndarray, shape (n, 4)
        True and commanded attitude.
    rate, rate_ref : ndarray, shape (n, 3)
        True and commanded body rates (rad/s).
    h_wheels : ndarray, shape (n, 3)
        Wheel angular momentum, S/C axes (N.m.s).
    h_sa : ndarray, shape (n, 3)
        Angular momentum of the arrays' rotation relative to the body, S/C axes (N.m.s).
    angle : ndarray, shape (n, 3)
        Integral of the body rate since the first sample (rad), what the gyros accumulate.
    inertia : ndarray, shape (n, 3, 3)
        True S/C inertia at each date (kg.m^2).
    momentum_inertial : ndarray, shape (n, 3)
        Total angular momentum in inertial axes (N.m.s): constant up to the integration error.
    f_tm : float
        TM rate (Hz).
    """

    t: np.ndarray
    q: np.ndarray
    q_ref: np.ndarray
    rate: np.ndarray
    rate_ref: np.ndarray
    h_wheels: np.ndarray
    h_sa: np.ndarray
    angle: np.ndarray
    inertia: np.ndarray
    momentum_inertial: np.ndarray
    f_tm: float


@dataclass(frozen=True)
class SlewNoise:
    """Measurement errors of the calibration TM.

    Attributes
    ----------
    gyro : GyroModel
        IMP gyro model; default ref. [13]'s values (tests on the real IMP), with which the seed's
        least squares is not biased by the rate noise (see tests/algorithms/test_inertia.py).
    gyro_factor : float
        Noise amplification factor of the gyro configuration, on the standard deviation
        (1 for configuration 1; RO-MMT-TN-2180 §13.4.4 run 5 uses a configuration of factor 16).
    tacho_noise_rad_s : float
        Wheel tachometer noise, 1 sigma per sample (rad/s) -- REPRESENTATIVE.
    attitude_noise_rad : float
        Gyro-stellar attitude estimation error, 1 sigma per axis and sample (rad) -- REPRESENTATIVE.
    """

    gyro: GyroModel = REF13_GYRO
    gyro_factor: float = 1.0
    tacho_noise_rad_s: float = 0.01
    attitude_noise_rad: float = 1.0e-5


# the wording inertia_simulator gives the shared finite check
_NOT_A_MATRIX = "{name}: expected a finite 3 x 3 matrix, got shape {shape}"
_matrix3 = partial(finite, shape=(3, 3), wrong_shape=_NOT_A_MATRIX, not_finite=_NOT_A_MATRIX)


def _inertia(name: str, value) -> np.ndarray:
    m = _matrix3(name, value)
    if not np.allclose(m, m.T, rtol=0, atol=1e-9 * np.abs(m).max()) or np.linalg.eigvalsh(m).min() <= 0:
        raise AlgorithmInputError(f"{name}: expected a symmetric positive definite inertia matrix (kg.m^2), "
                                  f"got {m.tolist()}")
    return m


def _expq(rotation: np.ndarray) -> np.ndarray:
    """Quaternion of the rotation vector(s) ``rotation`` (rad), shape (..., 3) -> (..., 4)."""
    angle = np.linalg.norm(rotation, axis=-1, keepdims=True)
    half = 0.5 * angle
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(angle > 1e-12, np.sin(half) / np.where(angle > 0, angle, 1.0), 0.5)
    return np.concatenate((np.cos(half), scale * rotation), axis=-1)


def reference_slew_profile(rate_max=REFERENCE_RATE_MAX, starts=REFERENCE_STARTS,
                           durations=REFERENCE_DURATIONS, dt: float = 0.125,
                           q_initial=(1.0, 0.0, 0.0, 0.0)) -> SlewProfile:
    """The seed's reference slew (§13.4.1): overlapping single-axis slews about X, Y then Z.

    Each axis' body rate is ``rate_max[i] sin^2(pi (t - starts[i]) / durations[i])`` on its
    interval (zero rate and acceleration at both ends), so it rotates by
    ``rate_max[i] durations[i] / 2``; the attitude is the exact integral of the body rates,
    ``q(t + dt) = q(t) exp(omega dt / 2)`` with omega at mid-step.  Separated slews (run 2) are
    ``starts`` without overlap.

    Parameters
    ----------
    rate_max : array_like, shape (3,)
        Peak rate about X, Y, Z (rad/s); 0 leaves an axis at rest.
    starts, durations : array_like, shape (3,)
        Start (s from the profile start) and duration (s) of each axis' slew.
    dt : float
        Sample interval (s).
    q_initial : array_like, shape (4,)
        Attitude at the start (S/C w.r.t. inertial, scalar first).
    """
    w_max = np.asarray(rate_max, dtype=float)
    t0 = np.asarray(starts, dtype=float)
    length = np.asarray(durations, dtype=float)
    for name, v in (("rate_max", w_max), ("starts", t0), ("durations", length)):
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise AlgorithmInputError(f"{name}: expected 3 finite values (X, Y, Z), got shape {v.shape}")
    if np.any(length <= 0) or np.any(t0 < 0):
        raise AlgorithmInputError(f"starts, durations: expected starts >= 0 and durations > 0 s, got "
                                  f"{t0.tolist()} and {length.tolist()}")
    dt = positive_number("dt", dt)
    end = float(np.max(t0 + length))
    times = np.arange(int(math.ceil(end / dt - 1e-9)) + 1) * dt

    def rates_at(t):
        tau = (np.asarray(t)[..., None] - t0) / length
        inside = (tau >= 0) & (tau <= 1)
        return np.where(inside, w_max * np.sin(np.pi * tau) ** 2, 0.0)

    rates = rates_at(times)
    steps = _expq(rates_at(times[:-1] + 0.5 * dt) * dt)
    q = np.empty((times.size, 4))
    q[0] = np.asarray(q_initial, dtype=float) / np.linalg.norm(q_initial)
    for k in range(times.size - 1):
        q[k + 1] = qmul(q[k], steps[k])
    return SlewProfile(times, q, rates)


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _qmul1(p, q):
    p0, p1, p2, p3 = p
    q0, q1, q2, q3 = q
    return np.array([p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3, p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
                     p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1, p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0])


def _sade_rate(mode: str, t: np.ndarray) -> np.ndarray:
    if mode == "off":
        return np.zeros_like(t)
    if mode == "limited":
        return np.full_like(t, SADE_LEVEL_4_RATE)
    high = np.floor(t / (0.5 * _SADE_OSCILLATION_PERIOD_S)) % 2 == 1
    return np.where(high, SADE_LEVEL_5_RATE, SADE_LEVEL_4_RATE)


def simulate_slew(times, quaternions, rates, inertia, h_wheels_0, onboard_inertia=None,
                  inertia_change=None, sade: str = "limited", sa_inertia_y: float = 100.0,
                  t_before: float = 30.0, t_after: float = 30.0, f_tm: float = 8.0,
                  bandwidth: float = 0.1, damping: float = 0.8) -> SlewTruth:
    """Closed-loop rigid-body simulation of a slew following a guidance profile.

    State ``(q, H_b, angle)``: attitude, total angular momentum in S/C axes and the integrated
    body rate.  ``dH_b/dt = -omega x H_b`` (no external torque, so ``to_matrix(q) @ H_b`` is
    constant), ``dq/dt = q [0, omega] / 2``, ``omega = J(t)^-1 (H_b - h_wheels - h_sa)``.  The
    controller runs at ``f_tm``: a wheel torque held over each period (zero-order hold),
    ``T = J_ob (domega_ref - Kp theta_err - Kd (omega - omega_ref)) + omega x (J_ob omega + h_wheels)``
    with ``Kp = bandwidth^2``, ``Kd = 2 damping bandwidth``; the wheels take ``dh/dt = -T``.
    The arrays' momentum ``h_sa = [0, sa_inertia_y * sade_rate(t), 0]`` changes by steps of the
    SADE rate, which the body takes as an impulse (internal torque).  Integration: one RK4 step
    per TM period.

    Parameters
    ----------
    times, quaternions, rates : array_like, shapes (m,), (m, 4), (m, 3)
        Guidance profile from its start (s, S/C w.r.t. inertial, rad/s); linearly interpolated,
        held at its ends.
    inertia : array_like, shape (3, 3)
        True S/C inertia at the start (kg.m^2).
    h_wheels_0 : array_like, shape (3,)
        Wheel momentum before the slew, S/C axes (N.m.s).
    onboard_inertia : array_like, shape (3, 3), optional
        Inertia the controller uses (default: the true one).
    inertia_change : array_like, shape (3, 3), optional
        Change of the true inertia over the simulated span, linear in time (kg.m^2).
    sade : {"off", "limited", "unlimited"}
        SADE speed limitation (:data:`SADE_MODES`).
    sa_inertia_y : float
        Inertia of both arrays about their rotation axis (kg.m^2) -- REPRESENTATIVE.
    t_before, t_after : float
        Inertial pointing at rest before the slew, and after its end (s).
    f_tm : float
        TM and control rate (Hz).
    bandwidth, damping : float
        Controller natural frequency (rad/s) and damping ratio -- REPRESENTATIVE.
    """
    t_prof = np.asarray(times, dtype=float)
    q_prof = np.asarray(quaternions, dtype=float)
    w_prof = np.asarray(rates, dtype=float)
    if t_prof.ndim != 1 or t_prof.size < 2 or q_prof.shape != (t_prof.size, 4) or w_prof.shape != (t_prof.size, 3):
        raise AlgorithmInputError(
            f"times, quaternions, rates: expected shapes (m,), (m, 4), (m, 3) with m >= 2, got "
            f"{t_prof.shape}, {q_prof.shape}, {w_prof.shape}")
    if not (np.all(np.isfinite(t_prof)) and np.all(np.isfinite(q_prof)) and np.all(np.isfinite(w_prof))
            and np.all(np.diff(t_prof) > 0)):
        raise AlgorithmInputError("times, quaternions, rates: expected finite values and increasing times")
    j0 = _inertia("inertia", inertia)
    j_ob = j0 if onboard_inertia is None else _inertia("onboard_inertia", onboard_inertia)
    dj = np.zeros((3, 3)) if inertia_change is None else _matrix3("inertia_change", inertia_change)
    h_w = np.asarray(h_wheels_0, dtype=float)
    if h_w.shape != (3,) or not np.all(np.isfinite(h_w)):
        raise AlgorithmInputError(f"h_wheels_0: expected 3 finite values in N.m.s (S/C axes), got shape {h_w.shape}")
    if sade not in SADE_MODES:
        raise AlgorithmInputError(f"sade: expected one of {', '.join(SADE_MODES)}, got {sade!r}")
    f_tm = positive_number("f_tm", f_tm)
    t_before = positive_number("t_before", t_before, allow_zero=True)
    t_after = positive_number("t_after", t_after, allow_zero=True)
    sa_inertia_y = positive_number("sa_inertia_y", sa_inertia_y, allow_zero=True)
    dt = 1.0 / f_tm
    kp, kd = bandwidth ** 2, 2.0 * damping * bandwidth

    span = t_prof[-1] - t_prof[0] + t_before + t_after
    n = int(math.floor(span * f_tm + 1e-9)) + 1
    t = t_prof[0] - t_before + np.arange(n) * dt
    rel = t - t_prof[0]

    def inertia_at(tt):
        return j0 + dj * ((np.asarray(tt) - t[0]) / span)[..., None, None]

    # guidance at the TM dates (the controller's reference) and its acceleration
    q_ref = np.stack([np.interp(t, t_prof, q_prof[:, i]) for i in range(4)], axis=1)
    q_ref /= np.linalg.norm(q_ref, axis=1, keepdims=True)
    w_ref = np.stack([np.interp(t, t_prof, w_prof[:, i], left=0.0, right=0.0) for i in range(3)], axis=1)
    dw_ref = np.gradient(w_ref, dt, axis=0)
    h_sa = np.zeros((n, 3))
    h_sa[:, 1] = sa_inertia_y * _sade_rate(sade, rel)
    # inverse inertia at the start, middle and end of each step, for RK4
    inv_start = np.linalg.inv(inertia_at(t))
    inv_mid = np.linalg.inv(inertia_at(t + 0.5 * dt))

    q = np.empty((n, 4))
    big_h = np.empty((n, 3))
    angle = np.zeros((n, 3))
    wheels = np.empty((n, 3))
    rate = np.empty((n, 3))
    q[0] = q_ref[0]
    wheels[0] = h_w
    big_h[0] = h_w + h_sa[0]  # at rest: the wheels' and the arrays' momentum
    for k in range(n):
        hk, qk, ak = big_h[k], q[k], angle[k]
        w = inv_start[k] @ (hk - wheels[k] - h_sa[k])
        rate[k] = w
        if k == n - 1:
            break
        err = _qmul1(qconj(q_ref[k]), qk)
        theta = 2.0 * math.copysign(1.0, err[0]) * err[1:]
        torque = j_ob @ (dw_ref[k] - kp * theta - kd * (w - w_ref[k])) + _cross(w, j_ob @ w + wheels[k])
        hw_k, hsa_k = wheels[k], h_sa[k]

        def deriv(qq, hh, tau, inv):
            ww = inv @ (hh - (hw_k - torque * tau) - hsa_k)
            return 0.5 * _qmul1(qq, (0.0, ww[0], ww[1], ww[2])), -_cross(ww, hh), ww

        inv_end = inv_start[k + 1]
        k1 = deriv(qk, hk, 0.0, inv_start[k])
        k2 = deriv(qk + 0.5 * dt * k1[0], hk + 0.5 * dt * k1[1], 0.5 * dt, inv_mid[k])
        k3 = deriv(qk + 0.5 * dt * k2[0], hk + 0.5 * dt * k2[1], 0.5 * dt, inv_mid[k])
        k4 = deriv(qk + dt * k3[0], hk + dt * k3[1], dt, inv_end)
        qn = qk + dt / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        q[k + 1] = qn / math.sqrt(qn @ qn)
        big_h[k + 1] = hk + dt / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        angle[k + 1] = ak + dt / 6.0 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
        wheels[k + 1] = hw_k - torque * dt
        # the step of the SADE rate at t_(k+1) is an internal impulse: H_b is continuous, omega jumps
    pure = np.concatenate((np.zeros((n, 1)), big_h), axis=1)
    inertial = qmul(qmul(q, pure), qconj(q))[:, 1:]
    return SlewTruth(t=rel, q=q, q_ref=q_ref, rate=rate, rate_ref=w_ref, h_wheels=wheels, h_sa=h_sa,
                     angle=angle, inertia=inertia_at(t), momentum_inertial=inertial, f_tm=f_tm)


def measure_slew(truth: SlewTruth, sc_to_rw, wheel_inertia: float, noise: SlewNoise = SlewNoise(),
                 seed=0) -> dict[str, np.ndarray]:
    """The calibration TM of a simulated slew: what the ground gets (RO-MMT-TN-2180 §13.3.2).

    Returns
    -------
    dict of str to ndarray
        ``t`` (s from the slew start, shape (n,)), ``rate`` (n, 3, imp_orb_rate_meas, rad/s: the
        gyro angle differenced over the TM period ending at each date), ``q_est`` (n, 4,
        stl_est_gys_pred_qua), ``h_sc`` (n, 3, rwao_sc_meas_ang_mom_vect, N.m.s, from the measured
        wheel speeds), ``wheel_speeds`` (n, 3, measured, wheel frame, rad/s).
    """
    b = _matrix3("sc_to_rw", sc_to_rw)
    if abs(np.linalg.det(b)) < 1e-9:
        raise AlgorithmInputError("sc_to_rw: expected an invertible S/C-to-wheel matrix (three wheels spanning the axes)")
    i_w = positive_number("wheel_inertia", wheel_inertia)
    factor = positive_number("gyro_factor", noise.gyro_factor)
    tacho = positive_number("tacho_noise_rad_s", noise.tacho_noise_rad_s, allow_zero=True)
    att = positive_number("attitude_noise_rad", noise.attitude_noise_rad, allow_zero=True)
    rng = np.random.default_rng(seed)
    n = truth.t.size
    dt = 1.0 / truth.f_tm
    gyro = noise.gyro
    # the IMP counts the accumulated angle of each axis (noise, then the lsb); the rate TM is the
    # count difference over the TM period ending at each date (one period before the first
    # sample, the S/C turns at its first rate)
    angle = np.concatenate((truth.angle[:1] - truth.rate[:1] * dt, truth.angle))
    angle = angle + rng.uniform(0.0, gyro.lsb_rad, 3)
    angle += factor * np.cumsum(rng.normal(0.0, gyro.arw_rad_sqrt_s * math.sqrt(dt), angle.shape), axis=0)
    angle += factor * rng.normal(0.0, gyro.read_out_noise_rad, angle.shape)
    counts = np.round(angle / gyro.lsb_rad)
    rate = np.diff(counts, axis=0) * (gyro.lsb_rad / dt)

    speeds_true = truth.h_wheels @ b.T / i_w
    speeds = speeds_true + rng.normal(0.0, tacho, (n, 3))
    h_sc = np.linalg.solve(b, (speeds * i_w).T).T

    errors = _expq(rng.normal(0.0, att, (n, 3)))
    q_est = qmul(truth.q, errors)
    q_est /= np.linalg.norm(q_est, axis=1, keepdims=True)
    return {"t": truth.t.copy(), "rate": rate, "q_est": q_est, "h_sc": h_sc, "wheel_speeds": speeds}


_SLEW_TM_CHANNELS = {
    **OBT_CHANNEL, **{f"q{i}": channel("1", f"commanded attitude q{i} (scalar first)") for i in range(4)},
    **{f"w_{w}": channel("rad/s", f"measured speed of RWA {w.upper()}, wheel frame") for w in "abc"},
    **GYRO_CHANNELS, **{f"q_est{i}": channel("1", f"gyro-stellar estimated attitude q{i}") for i in range(4)},
    **{f"h_sc_{a}": channel("N.m.s", f"on-board wheel momentum estimate, S/C {a.upper()}") for a in "xyz"},
    "aocms_phase": channel("1", "AOCMS phase: WDP, GSP", "string")}
_SLEW_TM_SETTINGS = {
    "true_inertia": Port("kg.m^2", (3, 3), "true S/C inertia at the slew start"),
    "onboard_inertia": Port("kg.m^2", (3, 3), "inertia of the controller's feed-forward"),
    "inertia_change": Port("kg.m^2", (3, 3), "true inertia change over the TM span (solar arrays)"),
    "sade": Port("1", (), "SADE speed limitation: off, limited (level 4), unlimited", kind="string"),
    "gyro_factor": Port("1", (), "noise amplification factor of the gyro configuration (on sigma)"),
    "gyro_read_out_noise": Port("rad", (), "gyro read-out noise on the accumulated angle, 1 sigma"),
    "gyro_arw": Port("deg/h^0.5", (), "gyro angular random walk"),
    "gyro_lsb": Port("rad", (), "gyro angle quantisation step"),
    "tacho_noise": Port("rad/s", (), "wheel tachometer noise, 1 sigma"),
    "attitude_noise": Port("rad", (), "attitude estimation noise per axis, 1 sigma"),
    "t_before": Port("s", (), "inertial pointing at rest before the slew"),
    "t_after": Port("s", (), "attitude hold after the slew"),
    "seed": Port("1", (), "random seed of every noise")}


@simulator(
    summary="TM of the inertia calibration slew: rigid body, wheels and arrays following the profile, gyro, "
            "tachometer and attitude estimation noise",
    reference="seed 000 §13.2, §13.4",
    inputs={"times": Port("s", (None,), "profile times from the slew start"),
            "quaternions": Port("1", (None, 4), "attitude profile, scalar first"),
            "rates": Port("rad/s", (None, 3), "profile body rates"),
            "t_start": Port("s", (), "OBT of the GSP entry (slew start)", kind="time"),
            "wheel_speeds": Port("rad/s", (3,), "wheel speeds before the slew, wheel frame"),
            "sc_to_rw": Port("1", (3, 3), "S/C to wheel frame matrix"),
            "wheel_inertia": Port("kg.m^2", (), "inertia of each wheel"),
            **_SLEW_TM_SETTINGS},
    channels=_SLEW_TM_CHANNELS,
)
def simulate_calibration_slew_tm(times, quaternions, rates, t_start: float, wheel_speeds,
                                 sc_to_rw, wheel_inertia: float, true_inertia=REPRESENTATIVE_TRUE_INERTIA,
                                 onboard_inertia=None, inertia_change=None, sade: str = "limited",
                                 gyro_factor: float = 1.0, gyro_read_out_noise: float = REF13_GYRO.read_out_noise_rad,
                                 gyro_arw: float = REF13_GYRO.arw_deg_sqrt_h, gyro_lsb: float = REF13_GYRO.lsb_rad,
                                 tacho_noise: float = 0.01, attitude_noise: float = 1.0e-5,
                                 t_before: float = 30.0, t_after: float = 30.0, f_tm: float = 8.0,
                                 seed: int = 0) -> dict[str, np.ndarray]:
    """TM of the FCP-AC0044 slew for dry runs and campaigns: every channel of the procedure's TM.

    The S/C rests at the profile's first attitude for ``t_before`` s (NM/WDP), follows the profile
    from ``t_start`` (OBT of the GSP entry, s) and holds its last attitude for ``t_after`` s.

    Channels (shape (n,)): ``obt`` (s); ``q0``..``q3`` (commanded attitude); ``w_a``, ``w_b``,
    ``w_c`` (measured wheel speeds, wheel frame, rad/s); ``rate_x``..``rate_z`` (gyro, rad/s);
    ``q_est0``..``q_est3`` (gyro-stellar estimate); ``h_sc_x``..``h_sc_z`` (on-board wheel
    momentum estimate, S/C axes, N.m.s); ``aocms_phase`` (``WDP`` then ``GSP`` from ``t_start``).

    The settings a sensitivity campaign varies (RO-MMT-TN-2180 Table 13.4-2): ``true_inertia``,
    ``inertia_change``, ``sade``, ``gyro_factor`` and the gyro model (``gyro_read_out_noise`` rad,
    ``gyro_arw`` deg/sqrt(h), ``gyro_lsb`` rad), ``tacho_noise`` (rad/s), ``attitude_noise`` (rad),
    ``seed``; the slew rates are those of the profile (FCP-AC0044's ``angles``).
    """
    t_prof = np.asarray(times, dtype=float)
    b = _matrix3("sc_to_rw", sc_to_rw)
    speeds0 = np.asarray(wheel_speeds, dtype=float)
    if speeds0.shape != (3,) or not np.all(np.isfinite(speeds0)):
        raise AlgorithmInputError(f"wheel_speeds: expected 3 finite values in rad/s (RWA A, B, C), got shape {speeds0.shape}")
    i_w = positive_number("wheel_inertia", wheel_inertia)
    h0 = np.linalg.solve(b, speeds0 * i_w)
    truth = simulate_slew(t_prof - t_prof[0], quaternions, rates, true_inertia, h0, onboard_inertia=onboard_inertia,
                          inertia_change=inertia_change, sade=sade, t_before=t_before, t_after=t_after, f_tm=f_tm)
    gyro = GyroModel(read_out_noise_rad=positive_number("gyro_read_out_noise", gyro_read_out_noise, allow_zero=True),
                     arw_deg_sqrt_h=positive_number("gyro_arw", gyro_arw, allow_zero=True),
                     lsb_rad=positive_number("gyro_lsb", gyro_lsb))
    noise = SlewNoise(gyro=gyro, gyro_factor=gyro_factor, tacho_noise_rad_s=tacho_noise,
                      attitude_noise_rad=attitude_noise)
    if float(seed) != int(seed) or int(seed) < 0:
        raise AlgorithmInputError(f"seed: expected a non-negative integer, got {seed!r}")
    tm = measure_slew(truth, b, i_w, noise, seed=int(seed))
    obt = float(t_start) + truth.t
    out: dict[str, np.ndarray] = {"obt": obt}
    for i in range(4):
        out[f"q{i}"] = truth.q_ref[:, i]
    for i, name in enumerate(("w_a", "w_b", "w_c")):
        out[name] = tm["wheel_speeds"][:, i]
    for i, axis in enumerate("xyz"):
        out[f"rate_{axis}"] = tm["rate"][:, i]
    for i in range(4):
        out[f"q_est{i}"] = tm["q_est"][:, i]
    for i, axis in enumerate("xyz"):
        out[f"h_sc_{axis}"] = tm["h_sc"][:, i]
    out["aocms_phase"] = np.where(truth.t < 0, "WDP", "GSP")
    return out


@simulator(
    summary="TM of the inertial pointing before the inertia calibration slew (NM/WDP)",
    reference="seed 000 §13.4.1",
    inputs={"q_attitude": Port("1", (4,), "attitude, scalar first"),
            "wheel_speeds": Port("rad/s", (3,), "wheel speeds, wheel frame"),
            "sc_to_rw": Port("1", (3, 3), "S/C to wheel frame matrix"),
            "wheel_inertia": Port("kg.m^2", (), "inertia of each wheel"),
            "t_end": Port("s", (), "OBT of the last sample", kind="time"),
            "seed": Port("1", (), "random seed of the gyro noise")},
    channels=_SLEW_TM_CHANNELS,
)
def simulate_pre_slew_tm(q_attitude, wheel_speeds, sc_to_rw, wheel_inertia: float, t_end: float = 100000.0,
                         duration: float = 60.0, f_tm: float = 8.0, seed: int = 0) -> dict[str, np.ndarray]:
    """TM of the inertial pointing before the slew (NM/WDP): the channels of
    :func:`simulate_calibration_slew_tm`, the S/C at rest at ``q_attitude``, over
    ``[t_end - duration, t_end]``; the commanded attitude, wheel speeds and gyro channels are those
    of :func:`fcp.algorithms.gyro_simulator.simulate_pointing_tm` for the same seed."""
    from fcp.algorithms.gyro_simulator import simulate_pointing_tm

    tm = simulate_pointing_tm(q_attitude, wheel_speeds, t_end=t_end, duration=duration, f_tm=f_tm, seed=int(seed))
    b = _matrix3("sc_to_rw", sc_to_rw)
    i_w = positive_number("wheel_inertia", wheel_inertia)
    phase = tm.pop("aocms_phase")
    for i in range(4):
        tm[f"q_est{i}"] = tm[f"q{i}"].copy()
    h_sc = np.linalg.solve(b, np.stack([tm["w_a"], tm["w_b"], tm["w_c"]]) * i_w)
    for i, axis in enumerate("xyz"):
        tm[f"h_sc_{axis}"] = h_sc[i]
    tm["aocms_phase"] = phase  # last, as simulate_calibration_slew_tm orders its channels
    return tm
