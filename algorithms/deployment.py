"""Galileo FOC solar array deployment monitoring and recovery slews (Lopez Merida et al. §2), SAM monitoring (§3).

The S/C angular momentum L = I w (Eq. 1) is conserved without external torque.  From the rate TM,
three estimators are computed with the stowed, one-wing-deployed and deployed inertia matrices;
the one that keeps the value L had before the deployment (stowed) tells the deployment status:
after a successful deployment ``L_est,deploy`` matches ``L_est,stowed`` before it; with one wing
stowed it is ``L_est,1-deploy`` that does (Lopez Merida et al. §2.2, S/C 261 and 262).

Conventions
-----------
Frames and units
    S/C body frame (solar arrays along +Y and -Y), rates in rad/s, inertias in kg.m^2 about the
    centre of mass, momenta in N.m.s, times in s (OBT).
Magnitudes
    The estimators compare |I w|: the body components of L nutate (the body rotates) but its
    magnitude is invariant for the right inertia, whatever the nutation; with a wrong inertia
    |I w| oscillates at the nutation frequency, whence the tolerance.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare

__all__ = [
    "STATUSES", "angular_momentum_estimators", "predicted_rate_after_deployment", "deployment_status",
    "recovery_slews", "sam_monitoring", "consumption_trend",
]

#: Deployment status codes of :func:`deployment_status`.
STATUSES = ("stowed", "one_wing", "both", "inconsistent")


def _inertia(name: str, value) -> np.ndarray:
    m = np.asarray(value, dtype=float)
    if m.shape != (3, 3) or not np.all(np.isfinite(m)):
        raise AlgorithmInputError(f"{name}: expected a finite 3x3 inertia matrix in kg.m^2, got shape {m.shape}")
    if not np.allclose(m, m.T, rtol=0, atol=1e-9 * np.max(np.abs(m))):
        raise AlgorithmInputError(f"{name}: expected a symmetric inertia matrix")
    if np.min(np.linalg.eigvalsh(m)) <= 0.0:
        raise AlgorithmInputError(f"{name}: expected a positive definite inertia matrix")
    return m


def _rates(rates, minimum: int = 1) -> np.ndarray:
    w = np.asarray(rates, dtype=float)
    if w.ndim == 1 and w.shape == (3,):
        w = w[None, :]
    if w.ndim != 2 or w.shape[1] != 3:
        raise AlgorithmInputError(f"rates: expected shape (N, 3) (rad/s about X, Y, Z), got {np.shape(rates)}")
    if not np.all(np.isfinite(w)):
        raise AlgorithmInputError("rates: expected finite rates, got NaN or infinity")
    if w.shape[0] < minimum:
        raise AlgorithmInputError(
            f"rates: expected at least {minimum} samples for the estimator, got {w.shape[0]} "
            "(record a longer rate window)")
    return w


def angular_momentum_estimators(rates, inertia_stowed, inertia_one_wing, inertia_deployed) -> np.ndarray:
    """|L_est| = |I w| for the three deployment configurations (Lopez Merida et al. §2.1, Eq. 1).

    Parameters
    ----------
    rates : ndarray, shape (N, 3), rad/s
        Body rates (gyro TM).
    inertia_stowed, inertia_one_wing, inertia_deployed : ndarray, shape (3, 3), kg.m^2
        The manufacturer's inertia matrices (one wing: either, by the symmetry of the arrays).

    Returns
    -------
    ndarray, shape (N, 3), N.m.s
        Columns L_est,stowed, L_est,1-deploy, L_est,deploy; for one rate they are ordered as
        Eq. 6 whenever the inertias are (deploying adds inertia).
    """
    w = _rates(rates)
    mats = [_inertia(n, v) for n, v in (("inertia_stowed", inertia_stowed), ("inertia_one_wing", inertia_one_wing),
                                        ("inertia_deployed", inertia_deployed))]
    return np.column_stack([np.linalg.norm(w @ m.T, axis=1) for m in mats])


@declare(
    summary="Rate after a change of inertia with L conserved (Eq. 5 about a main axis)",
    reference="seed 004 §2.1, Eq. 5",
    inputs={"rate_before": Port("rad/s", (3,), "body rate before"),
            "inertia_before": Port("kg.m^2", (3, 3), "inertia before"), "inertia_after": Port("kg.m^2", (3, 3), "inertia after")},
    outputs={"rate_after": Port("rad/s", (3,), "predicted body rate after")},
)
def predicted_rate_after_deployment(rate_before, inertia_before, inertia_after) -> np.ndarray:
    """Rate after a change of inertia with L conserved: ``w_aft = I_aft^-1 I_bef w_bef``.

    About a main inertia axis a this is Eq. 5, ``w_a,aft = I_a,bef w_a,bef / I_a,aft`` (Lopez Merida et al.
    §2.1); the matrix form holds for any axis (nutation then follows).  rad/s in and out.
    """
    w = np.asarray(rate_before, dtype=float)
    if w.shape != (3,) or not np.all(np.isfinite(w)):
        raise AlgorithmInputError(f"rate_before: expected a finite rate vector of shape (3,), got {np.shape(rate_before)}")
    before = _inertia("inertia_before", inertia_before)
    after = _inertia("inertia_after", inertia_after)
    return np.linalg.solve(after, before @ w)


class DeploymentStatus(NamedTuple):
    """Deployment status over time (Lopez Merida et al. §2).

    Attributes
    ----------
    estimators : ndarray, shape (N, 3), N.m.s
        Running medians of |L_est| (stowed, one wing, deployed).
    reference : float, N.m.s
        L before the deployment: L_est,stowed over the reference window.
    relative_errors : ndarray, shape (N, 3)
        |estimator - reference| / reference.
    status : ndarray, shape (N,), int
        0 stowed, 1 one wing, 2 both deployed, 3 inconsistent (no estimator within the tolerance).
    final_status : int
        Status of the last ``window`` samples (their most frequent one).
    final_status_name : str
    max_rate_reference : float, rad/s
        Largest |w| over the reference window (the deployment needs less than 6 deg/s, §2.1).
    times : ndarray, shape (N,), s
        Time of each sample from the first.
    """

    estimators: np.ndarray
    reference: float
    relative_errors: np.ndarray
    status: np.ndarray
    final_status: int
    final_status_name: str
    max_rate_reference: float
    times: np.ndarray


def _running_median(values: np.ndarray, window: int) -> np.ndarray:
    if window <= 1:
        return values
    pad = window // 2
    padded = np.pad(values, ((pad, window - 1 - pad), (0, 0)), mode="edge")
    from numpy.lib.stride_tricks import sliding_window_view

    return np.median(sliding_window_view(padded, window, axis=0), axis=-1)


INERTIA_PORTS = {
    "inertia_stowed": Port("kg.m^2", (3, 3), "inertia, solar arrays stowed"),
    "inertia_one_wing": Port("kg.m^2", (3, 3), "inertia, one wing deployed"),
    "inertia_deployed": Port("kg.m^2", (3, 3), "inertia, both wings deployed"),
}


@declare(
    summary="Deployment status over time from L = I w for the stowed, one-wing and deployed inertias",
    reference="seed 004 §2 (Eq. 1, 6)",
    inputs={"rates": Port("rad/s", (None, 3), "gyro rates, from before the deployment"), **INERTIA_PORTS,
            "reference_samples": Port("1", (), "samples at the start with the arrays stowed"),
            "tolerance": Port("1", (), "relative tolerance of the matching estimator (nutation, noise)"),
            "window": Port("1", (), "running-median length, samples"),
            "sample_period_s": Port("s", (), "TM sampling period (output times)")},
    outputs={"estimators": Port("N.m.s", (None, 3), "|L_est| stowed, one wing, deployed (running medians)"),
             "reference": Port("N.m.s", (), "L before the deployment"),
             "relative_errors": Port("1", (None, 3), "relative error of each estimator"),
             "status": Port("1", (None,), "0 stowed, 1 one wing, 2 both, 3 inconsistent"),
             "final_status": Port("1", (), "status at the end of the window (code)"),
             "final_status_name": Port("1", (), "stowed, one_wing, both or inconsistent", kind="string"),
             "max_rate_reference": Port("rad/s", (), "largest |w| before the deployment"),
             "times": Port("s", (None,), "time from the first sample")},
)
def deployment_status(rates, inertia_stowed, inertia_one_wing, inertia_deployed, reference_samples, tolerance=0.05,
                      window=9, sample_period_s=1.0) -> DeploymentStatus:
    """Decision over time: stowed / one wing / both deployed / inconsistent (Lopez Merida et al. §2).

    Parameters
    ----------
    rates : ndarray, shape (N, 3), rad/s
        Rate TM from before the deployment (the first ``reference_samples`` samples, arrays stowed)
        to after it, without thruster actuation in between (the thrusters change L).
    inertia_stowed, inertia_one_wing, inertia_deployed : ndarray, shape (3, 3), kg.m^2
    reference_samples : int
        Samples at the start with the arrays stowed, giving L (median of L_est,stowed).
    tolerance : float
        Largest relative error of the matching estimator: the gyro noise plus the nutational
        oscillation of the estimators of the wrong configurations (a few %).
    window : int
        Running-median length (samples), against noise and the deployment "artifact" peak.
    sample_period_s : float
        TM sampling period, for the output times (s from the first sample).
    """
    n_ref = int(reference_samples)
    w = _rates(rates, minimum=max(n_ref + 1, 2))
    if n_ref < 1:
        raise AlgorithmInputError(f"reference_samples: expected at least 1 sample before the deployment, got {n_ref}")
    if not 0.0 < tolerance < 0.5:
        raise AlgorithmInputError(f"tolerance: expected a relative tolerance in (0, 0.5), got {tolerance:g}")
    est = _running_median(angular_momentum_estimators(w, inertia_stowed, inertia_one_wing, inertia_deployed), int(window))
    reference = float(np.median(est[:n_ref, 0]))
    if not reference > 0.0:
        raise AlgorithmInputError("rates: the S/C does not rotate before the deployment (L = 0): nothing to monitor")
    errors = np.abs(est - reference) / reference
    status = np.where(np.min(errors, axis=1) <= tolerance, np.argmin(errors, axis=1), 3)
    tail = status[-max(int(window), 1):]
    final = int(np.bincount(tail, minlength=4).argmax())
    return DeploymentStatus(est, reference, errors, status, final, STATUSES[final],
                            float(np.max(np.linalg.norm(w[:n_ref], axis=1))), np.arange(w.shape[0]) * float(sample_period_s))


class RecoverySlews(NamedTuple):
    """X-axis slews that light the stowed wing (Lopez Merida et al. §2.3).

    Attributes
    ----------
    total_angle : float, rad
        Rotation about +X (right-handed) that brings the Sun ``elevation`` above the stowed
        wing's face.
    angles : ndarray, shape (K,), rad
        The slews: ``max_step`` each and the remainder last (S/C 261: 10, 10, 5 deg).
    sun_after : ndarray, shape (3,)
        Sun direction in the body frame after the slews.
    """

    total_angle: float
    angles: np.ndarray
    sun_after: np.ndarray


@declare(
    summary="X-axis slews lighting the stowed wing, in steps of at most max_step",
    reference="seed 004 §2.3",
    inputs={"sun_body": Port("1", (3,), "S/C-to-Sun direction, body frame"),
            "stowed_side": Port("1", (), "+1: +Y wing stowed, -1: -Y wing"),
            "elevation": Port("rad", (), "Sun elevation wanted on the stowed wing's face"),
            "max_step": Port("rad", (), "largest slew")},
    outputs={"total_angle": Port("rad", (), "rotation about +X"), "angles": Port("rad", (None,), "the slews"),
             "sun_after": Port("1", (3,), "Sun direction in the body frame after the slews")},
)
def recovery_slews(sun_body, stowed_side, elevation, max_step) -> RecoverySlews:
    """Smallest rotation about X lighting the stowed wing, split into slews of at most ``max_step``.

    ``sun_body`` S/C-to-Sun unit vector in the body frame (SAM: -Z), ``stowed_side`` +1 for the +Y
    wing, -1 for -Y; ``elevation`` (rad) the Sun elevation wanted above that face (the face normal
    is ``stowed_side * Y``).  Rotating the body by theta about X turns the body-frame Sun by
    -theta: ``s' = R_x(theta)^T s``.
    """
    s = np.asarray(sun_body, dtype=float)
    if s.shape != (3,) or not np.all(np.isfinite(s)) or np.linalg.norm(s) == 0.0:
        raise AlgorithmInputError(f"sun_body: expected a non-zero Sun direction of shape (3,), got {sun_body!r}")
    s = s / np.linalg.norm(s)
    side = float(stowed_side)
    if side not in (1.0, -1.0):
        raise AlgorithmInputError(f"stowed_side: expected +1 (+Y wing) or -1 (-Y wing), got {stowed_side!r}")
    if not 0.0 <= elevation < math.pi / 2 or not max_step > 0.0:
        raise AlgorithmInputError(f"elevation, max_step: expected 0 <= elevation < 90 deg and max_step > 0, got {elevation}, {max_step}")
    rho = math.hypot(s[1], s[2])
    if rho < math.sin(elevation) + 1e-12:
        raise AlgorithmInputError(
            f"sun_body: the Sun is {math.degrees(math.asin(min(rho, 1.0))):.1f} deg from the X axis plane; no rotation about X "
            f"gives it {math.degrees(elevation):.1f} deg of elevation on the wing (slew about another axis first)")
    # in the YZ plane: s = rho (cos phi, sin phi); after the slew phi' = phi - theta, and the
    # elevation on the face is asin(side * rho cos phi'), i.e. phi' = +-acos(sin(el) / (side rho))
    phi = math.atan2(s[2], s[1])
    target = math.acos(max(-1.0, min(1.0, side * math.sin(elevation) / rho)))
    candidates = []
    for phi_t in (target, -target):
        theta = (phi - phi_t + math.pi) % (2 * math.pi) - math.pi
        candidates.append(theta)
    lit = side * s[1] >= math.sin(elevation) - 1e-12
    theta = 0.0 if lit else min(candidates, key=abs)
    count = int(math.floor(abs(theta) / max_step + 1e-9))
    angles = [math.copysign(max_step, theta)] * count
    rest = abs(theta) - count * max_step
    if rest > 1e-9:
        angles.append(math.copysign(rest, theta))
    c, sn = math.cos(theta), math.sin(theta)
    after = np.array([s[0], c * s[1] + sn * s[2], -sn * s[1] + c * s[2]])
    return RecoverySlews(theta, np.array(angles), after)


class SamMonitoring(NamedTuple):
    """SAM thresholds over a TM window (Lopez Merida et al. §2.1, §3).

    Attributes
    ----------
    max_rate : float, rad/s
        Largest |w| (6 deg/s before the deployment, 2 deg/s to enter Sun acquisition).
    mean_sun_deviation : float, rad
        Largest running mean (over ``average_s``) of the Sun angle from -Z.
    max_sun_deviation : float, rad
        Largest instantaneous Sun angle from -Z (Sun maintenance dead-band: 25 deg).
    z_rate_deviation : float
        Largest |w_z / w_target - 1| (actuation beyond 20 %).
    """

    max_rate: float
    mean_sun_deviation: float
    max_sun_deviation: float
    z_rate_deviation: float


@declare(
    summary="SAM quantities over a TM window: rate magnitude, Sun deviation from -Z (instantaneous, 1000 s mean), Z rate deviation",
    reference="seed 004 §2.1, §3",
    inputs={"rates": Port("rad/s", (None, 3), "gyro rates"), "sun_body": Port("1", (None, 3), "Sun direction, body frame (CSS/GYR)"),
            "target_z_rate": Port("rad/s", (), "SAM spin rate target about Z"),
            "sample_period_s": Port("s", (), "TM sampling period"), "average_s": Port("s", (), "Sun deviation averaging time")},
    outputs={"max_rate": Port("rad/s", (), "largest |w|"), "mean_sun_deviation": Port("rad", (), "largest running mean of the Sun deviation"),
             "max_sun_deviation": Port("rad", (), "largest Sun deviation"),
             "z_rate_deviation": Port("1", (), "largest |w_z / target - 1|")},
)
def sam_monitoring(rates, sun_body, target_z_rate, sample_period_s=1.0, average_s=1000.0) -> SamMonitoring:
    """Quantities the SAM thresholds of Lopez Merida et al. §3 apply to, over a TM window.

    ``rates`` (N, 3) rad/s, ``sun_body`` (N, 3) Sun direction in the body frame (CSS/GYR estimate),
    ``target_z_rate`` the SAM spin rate about -Z (rad/s, signed as w_z), ``average_s`` the 1000 s of
    the Sun-deviation average.
    """
    w = _rates(rates, minimum=2)
    s = np.asarray(sun_body, dtype=float)
    if s.shape != w.shape or not np.all(np.isfinite(s)):
        raise AlgorithmInputError(f"sun_body: expected shape {w.shape} like the rates, got {s.shape}")
    norms = np.linalg.norm(s, axis=1)
    if np.any(norms == 0.0):
        raise AlgorithmInputError("sun_body: expected non-zero Sun directions (Sun not visible in the CSS?)")
    if target_z_rate == 0.0:
        raise AlgorithmInputError("target_z_rate: expected a non-zero SAM spin rate")
    deviation = np.arccos(np.clip(-s[:, 2] / norms, -1.0, 1.0))
    k = max(1, min(w.shape[0], int(round(average_s / sample_period_s))))
    running = np.convolve(deviation, np.ones(k) / k, mode="valid")
    return SamMonitoring(float(np.max(np.linalg.norm(w, axis=1))), float(np.max(running)), float(np.max(deviation)),
                         float(np.max(np.abs(w[:, 2] / target_z_rate - 1.0))))


class ConsumptionTrend(NamedTuple):
    """Linear propellant trend over the SAM book-keeping points (Lopez Merida et al. §3, Fig. 6-7).

    Attributes
    ----------
    rate_g_per_day : float
        Consumption trend, g/day (positive when propellant decreases).
    consumed_kg : float
        First minus last mass.
    mean_rate_g_per_day : float
        consumed / elapsed days (the seed's 367 g / 67 days = 5.5 g/day).
    residual_kg : float
        RMS of the masses about the fitted line.
    """

    rate_g_per_day: float
    consumed_kg: float
    mean_rate_g_per_day: float
    residual_kg: float


@declare(
    summary="Linear propellant consumption trend over book-keeping points (g/day)",
    reference="seed 004 §3",
    inputs={"times_s": Port("s", (None,), "dates of the book-keeping points"),
            "masses_kg": Port("kg", (None,), "propellant masses")},
    outputs={"rate_g_per_day": Port("g/day", (), "fitted consumption rate"),
             "consumed_kg": Port("kg", (), "first minus last mass"),
             "mean_rate_g_per_day": Port("g/day", (), "consumed / elapsed days"),
             "residual_kg": Port("kg", (), "RMS about the line")},
)
def consumption_trend(times_s, masses_kg) -> ConsumptionTrend:
    """Least-squares line through the book-keeping masses after each autonomous actuation."""
    t = np.asarray(times_s, dtype=float)
    m = np.asarray(masses_kg, dtype=float)
    if t.ndim != 1 or t.shape != m.shape or t.size < 3:
        raise AlgorithmInputError(f"times_s, masses_kg: expected at least 3 book-keeping points of the same length, got {t.shape}, {m.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(m))) or not np.all(np.diff(t) > 0):
        raise AlgorithmInputError("times_s: expected finite, strictly increasing dates")
    days = (t - t[0]) / 86400.0
    slope, intercept = np.polyfit(days, m, 1)
    residual = float(np.sqrt(np.mean((m - (slope * days + intercept)) ** 2)))
    consumed = float(m[0] - m[-1])
    return ConsumptionTrend(float(-slope * 1000.0), consumed, consumed * 1000.0 / float(days[-1]), residual)
