"""Large angle attitude slew profiles under reaction-wheel constraints (seed 000 chapter 4).

A single-axis slew turns the spacecraft from ``Q_i`` to ``Q_f`` about the constant Euler axis
``E`` by ``phi_f`` (§4.2.1).  The Euler acceleration ``phi''`` is bang-coast-bang in NM/GSP
(``t_R = 0``) and has linear torque ramps of duration ``t_R`` in NM/FPAP; its peak ``alpha``
comes from the wheel torque limit (§4.2.4.4), the on-time ``t_on`` from the slew time ``t_S``
(§4.2.4.6), and ``t_S`` is the first value of the grid ``t_S,min + k dt_S`` for which the wheel
speeds, predicted by conservation of angular momentum, stay within ``H_Wmax / I_W`` at every
sample.  The result also carries the system-level constraints of §4.2.2.5 (SADE, APME, SAS) as
structured value / limit / margin records.

Conventions: quaternions as :mod:`algorithms.quaternion` (scalar first, ``to_matrix(q)`` has the
body axes expressed in the inertial frame as columns, Hamilton product); ``E`` and the body rate
are expressed in the spacecraft frame (the same in the initial and in every current attitude,
since ``E`` is the rotation axis); wheel speeds in the wheel frame (rad/s); SI units throughout,
the §4.2.2.5 limits in deg/s, deg/s/min and deg converted once below.

Corrections to the seed's piecewise profile (each proved by a continuity test in
tests/algorithms/test_slew.py) are marked ``SEED SLIP`` where they are made.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import finite
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import UNIT_TOLERANCE, axis_angle, from_axis_angle, qconj, qmul, rotate, to_matrix

__all__ = [
    "SADE_Y_RATE_LIMIT", "APME_RATE_LIMIT", "APME_ACCELERATION_LIMIT", "SAS_ASPECT_ANGLE_LIMIT",
    "MAX_SLEW_TIME_S", "ConstraintResult", "SlewProfile", "slew_axis_angle", "max_acceleration",
    "minimum_slew_time", "on_time", "euler_angle_profile", "wheel_rates_seed", "slew_profile",
    "SlewSequence", "slew_sequence",
]

_DEG = math.pi / 180.0
#: §4.2.2.5: SADE speed level 6 in GSP, i.e. 0.5 deg/s about the S/C Y axis (rad/s).
SADE_Y_RATE_LIMIT = 0.5 * _DEG
#: §4.2.2.5: APME maximum speed with HGA Earth tracking kept, 0.5 deg/s about every axis (rad/s).
APME_RATE_LIMIT = 0.5 * _DEG
#: §4.2.2.5: APME, 0.1 deg/s/min angular acceleration (rad/s^2).
APME_ACCELERATION_LIMIT = 0.1 * _DEG / 60.0
#: §4.2.2.5: solar aspect angle seen by the arrays-mounted SAS, 10 deg (rad).
SAS_ASPECT_ANGLE_LIMIT = 10.0 * _DEG
#: Longest slew time searched when the initial wheel momentum alone, seen from the turning S/C,
#: exceeds the wheel speed limit somewhere along the slew (the seed's loop would never end if no
#: slew time worked).  Otherwise the search ends by itself: see :func:`slew_profile`.
MAX_SLEW_TIME_S = 3 * 3600.0
# Samples per candidate of the first screening of a block of candidate slew times, and the most
# (candidates x samples x 3) wheel speeds evaluated at once by the t_S search (memory bound).
_COARSE_SAMPLES = 48
_MAX_ELEMENTS = 3_000_000


@dataclass(frozen=True)
class ConstraintResult:
    """One §4.2.2.5 system-level constraint, evaluated over the whole slew.

    Attributes
    ----------
    name : str
        ``sade_y_rate``, ``apme_rate``, ``apme_acceleration`` or ``sas_aspect_angle``.
    value : float
        Worst value over the slew (``unit``).
    limit : float
        Upper limit (``unit``).
    unit : str
        ``rad/s``, ``rad/s^2`` or ``rad`` (SI; convert to degrees at the edges).
    margin : float
        ``limit - value``: negative when violated.
    passed : bool
        ``value <= limit``.
    description : str
        What is checked and why, with the seed reference.
    """

    name: str
    value: float
    limit: float
    unit: str
    margin: float
    passed: bool
    description: str


@dataclass(frozen=True)
class _ProfileTables:
    """The tables every attitude profile has (see :class:`SlewProfile` for their meaning)."""

    times: np.ndarray = field(compare=False, repr=False)
    quaternions: np.ndarray = field(compare=False, repr=False)
    rates: np.ndarray = field(compare=False, repr=False)
    accelerations: np.ndarray = field(compare=False, repr=False)
    angles: np.ndarray = field(compare=False, repr=False)
    wheel_rates: np.ndarray = field(compare=False, repr=False)


@dataclass(frozen=True)
class SlewProfile(_ProfileTables):
    """A slew profile: the §4.2.3 tables plus everything needed to check and plot it.

    Attributes
    ----------
    times : ndarray, shape (n,)
        Time from the slew start (s): ``0, dt, 2 dt, ...`` and ``t_slew`` as the last sample.
    quaternions : ndarray, shape (n, 4)
        Absolute attitude ``qmul(q_initial, from_axis_angle(E, phi(t)))`` (the seed's
        ``Q_abs(t) = Q_i . Q(t)``, TabQ); the last one equals ``q_final`` up to sign.
    rates : ndarray, shape (n, 3)
        S/C body rate ``phi'(t) E`` in the S/C frame (rad/s).
    accelerations : ndarray, shape (n,)
        Euler acceleration ``phi''(t)`` (rad/s^2).
    angles : ndarray, shape (n,)
        Euler angle ``phi(t)`` (rad), from 0 to ``euler_angle``.
    wheel_rates : ndarray, shape (n, 3)
        Predicted wheel speeds in the wheel frame (rad/s), §4.2.4.6.
    t_on, t_slew, t_ramp : float
        On-time, slew time ``t_S``, ramp time ``t_R`` (s).
    euler_axis : ndarray, shape (3,)
        Unit Euler axis ``E`` in the S/C frame.
    euler_angle : float
        ``phi_f`` (rad), in ``(0, pi]`` after the §4.2.4.2 flip.
    alpha : float
        Peak Euler acceleration (rad/s^2), §4.2.4.4.
    wheel_rate_limit : float
        ``Omega_Wmax = H_Wmax / I_W`` (rad/s), §4.2.4.3.
    kind : str
        ``"GSP"`` (``t_ramp == 0``, bang-coast-bang) or ``"FPAP"`` (linear torque ramps).
    constraints : tuple of ConstraintResult
        §4.2.2.5: ``sade_y_rate``, ``apme_rate``, ``apme_acceleration`` and, when a Sun
        direction was given, ``sas_aspect_angle``.
    """

    t_on: float
    t_slew: float
    t_ramp: float
    euler_axis: np.ndarray = field(compare=False)
    euler_angle: float
    alpha: float
    wheel_rate_limit: float
    kind: str
    constraints: tuple[ConstraintResult, ...] = ()

    def constraint(self, name: str) -> ConstraintResult:
        """The constraint called ``name``."""
        for result in self.constraints:
            if result.name == name:
                return result
        known = ", ".join(c.name for c in self.constraints)
        raise KeyError(f"no constraint {name!r} in this slew profile (known: {known})")


# ---------------------------------------------------------------- input checks

def _number(x, name: str, unit: str, *, positive: bool = False, non_negative: bool = False) -> float:
    try:
        value = float(np.asarray(x, dtype=float).reshape(()))
    except (TypeError, ValueError):
        raise AlgorithmInputError(f"{name}: expected a number ({unit}), got "
                                  f"{np.asarray(x).shape if hasattr(x, '__len__') else x!r}") from None
    if not math.isfinite(value):
        raise AlgorithmInputError(f"{name}: expected a finite number ({unit}), got {value}")
    if positive and value <= 0.0:
        raise AlgorithmInputError(f"{name}: expected a positive number ({unit}), got {value:g}")
    if non_negative and value < 0.0:
        raise AlgorithmInputError(f"{name}: expected a number >= 0 ({unit}), got {value:g}")
    return value


def _wheel_inertia(x) -> float:
    """``I_W`` as a number, given as one (kg.m^2) or as the seed gives it: the 3x3 diagonal matrix
    ``diag(I_W1, I_W2, I_W3)`` with ``I_W1 = I_W2 = I_W3`` (seed 000 §4.2.2.2)."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise AlgorithmInputError(f"wheel_inertia: expected a number or a 3x3 diagonal matrix (kg.m^2), got "
                                  f"{type(x).__name__}") from None
    if a.shape == ():
        return _number(a, "wheel_inertia", "kg.m^2", positive=True)
    if a.shape != (3, 3):
        raise AlgorithmInputError(f"wheel_inertia: expected a number or a 3x3 diagonal matrix (kg.m^2), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise AlgorithmInputError(f"wheel_inertia: expected finite values (kg.m^2), got {a.tolist()}")
    diagonal = np.diag(a)
    if np.any(a - np.diag(diagonal) != 0.0):
        raise AlgorithmInputError(f"wheel_inertia: expected a diagonal matrix diag(I_W, I_W, I_W) (kg.m^2), got "
                                  f"off-diagonal terms in {a.tolist()}")
    if not np.allclose(diagonal, diagonal[0], rtol=1e-9, atol=0.0):
        raise AlgorithmInputError(
            f"wheel_inertia: the wheel inertias differ (I_W1, I_W2, I_W3 = {', '.join(f'{v:g}' for v in diagonal)} kg.m^2); "
            "the slew equations take I_W1 = I_W2 = I_W3 (seed 000 §4.2.2.2): give one value, or equal diagonal terms")
    return _number(diagonal[0], "wheel_inertia", "kg.m^2", positive=True)


def _fixed_array(x, name: str, shape: tuple[int, ...], what: str) -> np.ndarray:
    return finite(name, x, shape, not_numbers="{name}: expected {what} of numbers, got {type}",
                  wrong_shape="{name}: expected {what} of shape {expected}, got shape {shape}", what=what)


def _unit_vector(x, name: str, what: str) -> np.ndarray:
    v = _fixed_array(x, name, (3,), what)
    norm = float(np.linalg.norm(v))
    if abs(norm - 1.0) > UNIT_TOLERANCE:
        raise AlgorithmInputError(f"{name}: expected a unit vector (|v| = 1 within {UNIT_TOLERANCE:g}), "
                                  f"got |v| = {norm:.9g} (normalise it: v / numpy.linalg.norm(v))")
    return v / norm


def _unit_q(x, name: str) -> np.ndarray:
    q = _fixed_array(x, name, (4,), "a quaternion [q0, q1, q2, q3] (scalar first)")
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > UNIT_TOLERANCE:
        raise AlgorithmInputError(f"{name}: expected a unit quaternion (|q| = 1 within {UNIT_TOLERANCE:g}), "
                                  f"got |q| = {norm:.9g} (normalise it: q / numpy.linalg.norm(q))")
    return q / norm


def _inertia(x) -> np.ndarray:
    inertia = _fixed_array(x, "sc_inertia", (3, 3), "a 3 x 3 inertia matrix (kg.m^2)")
    if np.abs(inertia - inertia.T).max() > 1e-9 * np.abs(inertia).max():
        raise AlgorithmInputError("sc_inertia: expected a symmetric inertia matrix (kg.m^2), got "
                                  f"I - I^T up to {np.abs(inertia - inertia.T).max():.3g} (use the same "
                                  "products of inertia above and below the diagonal)")
    smallest = float(np.linalg.eigvalsh(inertia).min())
    if smallest <= 0.0:
        raise AlgorithmInputError("sc_inertia: expected a positive definite inertia matrix (kg.m^2), "
                                  f"got a principal moment {smallest:.6g} (check units and signs)")
    return inertia


def _sc_to_wheel(x) -> np.ndarray:
    b = _fixed_array(x, "sc_to_wheel", (3, 3), "a 3 x 3 S/C-to-wheel matrix B")
    if np.linalg.cond(b) > 1e12:
        raise AlgorithmInputError("sc_to_wheel: expected an invertible S/C-to-wheel matrix B (the three "
                                  "wheels used during the slew must span the three axes), got a "
                                  f"singular one (condition number {np.linalg.cond(b):.3g})")
    return b


# ---------------------------------------------------------------- the pieces of §4.2.4

def slew_axis_angle(q_initial, q_final) -> tuple[np.ndarray, float]:
    """Euler axis and angle of the slew from ``q_initial`` to ``q_final`` (§4.2.4.2).

    The relative attitude is ``Q = qmul(qconj(q_initial), q_final)``, so that
    ``q_final == qmul(q_initial, from_axis_angle(E, phi_f))`` up to sign (the composition of
    §4.2.4.6); ``E`` is therefore in the S/C frame.  When ``phi_f > pi`` the seed flips
    ``phi_f = 2 pi - phi_f``, ``E = -E`` (seed lines 824-826): the short way round.

    Returns
    -------
    axis : ndarray, shape (3,)
    angle : float
        rad, in ``[0, pi]``.
    """
    qi = _unit_q(q_initial, "q_initial")
    qf = _unit_q(q_final, "q_final")
    axis, angle = axis_angle(qmul(qconj(qi), qf))
    return axis, float(angle)


def max_acceleration(sc_inertia, sc_to_wheel, t_w_max: float, axis) -> float:
    """``alpha = T_Wmax / max_i |(B I_SC E)_i|`` (rad/s^2), §4.2.4.4.

    The wheel torque of a rigid rotation ``phi'' E`` (gyroscopic terms neglected) is
    ``T_W = -B I_SC phi'' E`` in the wheel frame; ``alpha`` is the largest ``phi''`` for which no
    wheel exceeds ``T_Wmax``.
    """
    return float(t_w_max / np.abs(np.asarray(sc_to_wheel) @ np.asarray(sc_inertia) @ np.asarray(axis)).max())


def minimum_slew_time(t_ramp: float, phi_f: float, alpha: float) -> float:
    """Shortest slew, no coast (``t_S = 2 t_on``): ``t_R + sqrt(t_R^2 + 4 phi_f / alpha)`` (s), §4.2.4.5."""
    return t_ramp + math.sqrt(t_ramp * t_ramp + 4.0 * phi_f / alpha)


def on_time(t_slew, t_ramp: float, phi_f: float, alpha: float):
    """On-time ``t_on`` of a slew of duration ``t_slew`` (s), §4.2.4.6; broadcasts over ``t_slew``.

    ``t_on`` is the smaller root of ``phi_f = alpha (t_on - t_R)(t_S - t_on)`` (coast rate times
    ``t_S - t_on``), the seed's ``1/2 [t_S + t_R - sqrt((t_R + t_S)^2 - 4 (t_R t_S + phi_f/alpha))]``.
    It is computed as ``2 c / (t_S + t_R + sqrt(D))`` with ``c = t_R t_S + phi_f/alpha`` and
    ``D = (t_S - t_R)^2 - 4 phi_f/alpha`` (the same root, product of roots ``c``) to avoid the
    cancellation of the printed form for long slews; ``D`` is clipped at 0, its value at the
    minimum slew time for ``t_R = 0``.
    """
    t_s = np.asarray(t_slew, dtype=float)
    c = t_ramp * t_s + phi_f / alpha
    root = np.sqrt(np.maximum((t_s - t_ramp) ** 2 - 4.0 * phi_f / alpha, 0.0))
    result = 2.0 * c / (t_s + t_ramp + root)
    return float(result) if result.ndim == 0 else result


# The piecewise profiles of §4.2.4.6, one function per branch of the seed (seed line of phi(t)):
# (t, t_S, t_on, alpha, t_R, phi_f) -> (phi'', phi', phi), on the samples of that branch only.

def _gsp_accelerate(t, t_s, t_on, a, r, phi_f):                          # line 928
    return np.full_like(t, a), a * t, 0.5 * a * t * t


def _gsp_coast(t, t_s, t_on, a, r, phi_f):                               # line 936
    return np.zeros_like(t), a * t_on, a * t_on * (t - 0.5 * t_on)


def _gsp_decelerate(t, t_s, t_on, a, r, phi_f):                          # line 944
    # SEED SLIP (line 942): the deceleration rate is printed "-alpha t", which would jump from
    # alpha t_on to -alpha (t_S - t_on) and end at -alpha t_S instead of 0.  The rate that
    # decelerates at -alpha down to 0 at t_S is alpha (t_S - t), the derivative of the printed
    # (correct) angle -alpha/2 (t_S - t)^2 + phi_f.
    u = t_s - t
    return np.full_like(t, -a), a * u, phi_f - 0.5 * a * u * u


def _fpap_ramp_up(t, t_s, t_on, a, r, phi_f):                            # line 956
    return a * t / r, a * t * t / (2 * r), a * t * t * t / (6 * r)


def _fpap_accelerate(t, t_s, t_on, a, r, phi_f):                         # line 964
    u = t - r / 2
    return np.full_like(t, a), a * u, a * (0.5 * u * u + r * r / 24)


def _fpap_ramp_down(t, t_s, t_on, a, r, phi_f):                          # line 972
    u = t - t_on
    return (-a * u / r, -a * (u * u / (2 * r) - t_on + r),
            -a * (u * u * u / (6 * r) - (t_on - r) * (t - t_on / 2)))


def _fpap_coast(t, t_s, t_on, a, r, phi_f):                              # line 980
    # SEED SLIP (line 980): the coast angle is printed alpha (t_on - t_R)(t - t_R/2) + phi_f/2,
    # which is not phi_f/2 at mid-slew and jumps at t_on and t_S - t_on.  The profile is
    # antisymmetric about t_S/2 (phi(t_S - t) = phi_f - phi(t)), so the coast passes phi_f/2 at
    # t_S/2: alpha (t_on - t_R)(t - t_S/2) + phi_f/2, as the next branch (line 988) already has.
    rate = a * (t_on - r)
    return np.zeros_like(t), rate, rate * (t - t_s / 2) + phi_f / 2


def _fpap_ramp_down_2(t, t_s, t_on, a, r, phi_f):                        # line 988
    u = t - t_s + t_on
    return (-a * u / r, -a * (u * u / (2 * r) - t_on + r),
            -a * (u * u * u / (6 * r) - (t_on - r) * (t - t_s / 2)) + phi_f / 2)


def _fpap_decelerate(t, t_s, t_on, a, r, phi_f):                         # line 996
    u = t - t_s + r / 2
    return np.full_like(t, -a), -a * u, -0.5 * a * (u * u + r * r / 12) + phi_f


def _fpap_ramp_up_2(t, t_s, t_on, a, r, phi_f):                          # line 1004
    u = t - t_s
    return a * u / r, a * u * u / (2 * r), a * u * u * u / (6 * r) + phi_f


_GSP = (_gsp_accelerate, _gsp_coast, _gsp_decelerate)
_FPAP = (_fpap_ramp_up, _fpap_accelerate, _fpap_ramp_down, _fpap_coast, _fpap_ramp_down_2,
         _fpap_decelerate, _fpap_ramp_up_2)


def euler_angle_profile(t, t_slew, t_on, t_ramp: float, alpha: float, phi_f: float):
    """Euler acceleration, rate and angle ``(phi'', phi', phi)`` at times ``t`` (§4.2.4.6).

    ``t``, ``t_slew`` and ``t_on`` broadcast together (the t_S search evaluates a block of
    candidate slew times at once).  ``t_ramp == 0`` gives the GSP bang-coast-bang profile,
    otherwise the FPAP one with linear ramps of ``t_ramp``, which needs
    ``2 t_ramp <= t_on <= t_slew / 2``.  As in the seed's ``If t < ... Else If`` chain, a sample
    belongs to the first branch whose end it has not reached; the branch ends being
    non-decreasing, that is the number of ends ``<= t``.

    Returns
    -------
    acc, rate, angle : ndarray
        rad/s^2, rad/s, rad; shape of the broadcast inputs.
    """
    t, t_s, t_on = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (t, t_slew, t_on)))
    r = float(t_ramp)
    if r == 0.0:
        branches, ends = _GSP, (t_on, t_s - t_on)
    else:
        branches, ends = _FPAP, (np.full_like(t, r), t_on - r, t_on, t_s - t_on, t_s - t_on + r, t_s - r)
    branch = np.zeros(t.shape, dtype=np.int8)
    for end in ends:
        branch += t >= end
    acc, rate, angle = np.empty(t.shape), np.empty(t.shape), np.empty(t.shape)
    for index, evaluate in enumerate(branches):
        here = branch == index
        if here.any():
            acc[here], rate[here], angle[here] = evaluate(t[here], t_s[here], t_on[here], alpha, r, phi_f)
    return acc, rate, angle


def wheel_rates_seed(relative_quaternions, rates, sc_inertia, wheel_inertia: float, sc_to_wheel,
                     omega_w0, axis) -> np.ndarray:
    """Wheel speeds ``B C(Q) B^-1 Omega_w0 - I_W^-1 B I_SC phi' E`` as printed in §4.2.4.6 (rad/s).

    Reading of the seed: ``Q(t)`` is the attitude of the current S/C frame with respect to the
    initial one, named ``(q1, q2, q3, q4)`` there with ``q1 = cos(phi/2)`` the scalar (our
    ``[q0, q1, q2, q3]``, indices shifted by one), and ``C(Q)`` (line 1020, ``2 (q2 q3 + q1 q4)``
    in row 1, column 2) is ``to_matrix(Q).T``: it takes components in the initial S/C frame to
    components in the current one.  The total
    angular momentum is inertially fixed, so its components in the turning S/C frame are
    ``C(Q)`` times the initial ones, ``B^-1 I_W Omega_w0`` (initial rate zero); ``Omega_w0`` is in
    the wheel frame, ``B`` takes S/C components to wheel components (not orthonormal for the
    Rosetta pyramid: ``B^-1`` is a true inverse).

    Parameters
    ----------
    relative_quaternions : ndarray, shape (n, 4)
        ``Q(t) = from_axis_angle(E, phi(t))``.
    rates : ndarray, shape (n,)
        ``phi'(t)`` (rad/s).

    Returns
    -------
    ndarray, shape (n, 3)
    """
    b = np.asarray(sc_to_wheel, dtype=float)
    c = np.swapaxes(to_matrix(relative_quaternions), -1, -2)
    h0_sc = np.linalg.solve(b, np.asarray(omega_w0, dtype=float))
    coupling = b @ np.asarray(sc_inertia, dtype=float) @ np.asarray(axis, dtype=float) / wheel_inertia
    return np.einsum("ij,njk,k->ni", b, c, h0_sc) - np.asarray(rates)[:, None] * coupling


def _trig_extrema(p, r, u, phi_f: float):
    """Min and max of ``p + r cos(phi) + u sin(phi)`` over ``phi`` in ``[0, phi_f]`` (elementwise).

    Returns ``(minimum, phi_at_min, maximum, phi_at_max)``.
    """
    p, r, u = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (p, r, u)))
    star = np.arctan2(u, r)
    candidates = np.stack([np.zeros_like(star), np.full_like(star, phi_f), star, star + np.pi,
                           star - np.pi], axis=-1)
    inside = (candidates >= 0.0) & (candidates <= phi_f)
    candidates = np.where(inside, candidates, 0.0)
    values = p[..., None] + r[..., None] * np.cos(candidates) + u[..., None] * np.sin(candidates)
    i_min = np.argmin(values, axis=-1)[..., None]
    i_max = np.argmax(values, axis=-1)[..., None]
    take = np.take_along_axis
    return (take(values, i_min, -1)[..., 0], take(candidates, i_min, -1)[..., 0],
            take(values, i_max, -1)[..., 0], take(candidates, i_max, -1)[..., 0])


def _sample_times(t_slew: float, dt: float) -> np.ndarray:
    k = int(math.floor(t_slew / dt))
    times = dt * np.arange(k + 1)
    if t_slew - times[-1] > 1e-9 * max(1.0, t_slew):
        return np.append(times, t_slew)
    times[-1] = t_slew
    return times


# ---------------------------------------------------------------- the whole processing

def _max_abs(attribute: str, axis: int | None = None) -> Callable[[Any], float]:
    def select(result) -> float:
        values = np.abs(getattr(result, attribute))
        return float(np.max(values if axis is None else values[:, axis]))

    return select


def _constraint(name: str) -> Callable[[Any], float]:
    return lambda result: result.constraint(name).value


_SLEW_INPUTS = {
    "q_initial": Port("1", (4,), "attitude at the slew start, wrt J2000, scalar first"),
    "q_final": Port("1", (4,), "attitude at the slew end"),
    "sc_inertia": Port("kg.m^2", (3, 3), "S/C inertia I_SC"),
    "wheel_inertia": Port("kg.m^2", (), "reaction wheel inertia I_W: a number, or the seed's diag(I_W, I_W, I_W)",
                          also_shapes=((3, 3),)),
    "sc_to_wheel": Port("1", (3, 3), "B, S/C frame to wheel frame"),
    "h_w_max": Port("N.m.s", (), "largest wheel angular momentum allowed (with margin)"),
    "omega_w0": Port("rad/s", (3,), "wheel speeds at the slew start, wheel frame (TM)"),
    "t_w_max": Port("N.m", (), "largest wheel torque allowed (with margin)"),
    "t_ramp": Port("s", (), "torque ramp time t_R (0: GSP bang-coast-bang; 15 s typical in FPAP)"),
    "dt_s": Port("s", (), "slew time search step"),
    "dt": Port("s", (), "profile time step"),
    "sun_direction": Port("1", (3,), "S/C-to-Sun direction, J2000, for the SA solar aspect angle"),
}
_SLEW_OUTPUTS = {
    "times": Port("s", (None,), "time from the slew start"),
    "quaternions": Port("1", (None, 4), "attitude profile (TabQ)"),
    "angles": Port("rad", (None,), "Euler angle phi(t)"),
    "rates": Port("rad/s", (None, 3), "S/C body rates"),
    "wheel_rates": Port("rad/s", (None, 3), "predicted wheel speeds, wheel frame"),
    "t_slew": Port("s", (), "slew time t_S (smallest on the dt_S grid meeting the wheel bound)"),
    "t_on": Port("s", (), "on-time t_on"),
    "euler_axis": Port("1", (3,), "Euler axis E, S/C frame"),
    "euler_angle": Port("rad", (), "Euler angle phi_f"),
    "alpha": Port("rad/s^2", (), "largest Euler acceleration"),
    "wheel_rate_limit": Port("rad/s", (), "Omega_Wmax = H_Wmax / I_W"),
    "max_wheel_rate": Port("rad/s", (), "largest |wheel speed| along the profile"),
    "max_rate_x": Port("rad/s", (), "largest |rate| about S/C X"),
    "max_rate_y": Port("rad/s", (), "largest |rate| about S/C Y (SADE level 6: 0.5 deg/s)"),
    "max_rate_z": Port("rad/s", (), "largest |rate| about S/C Z"),
    "max_rate": Port("rad/s", (), "largest rate about any S/C axis (APME: 0.5 deg/s)"),
    "max_acceleration": Port("rad/s^2", (), "largest angular acceleration (APME: 0.1 deg/s/min)"),
    "solar_aspect_angle": Port("rad", (), "largest SA solar aspect angle along the profile (10 deg)"),
}
_SLEW_EXTRACT = {
    "max_wheel_rate": _max_abs("wheel_rates"),
    "max_rate_x": _max_abs("rates", 0), "max_rate_y": _max_abs("rates", 1), "max_rate_z": _max_abs("rates", 2),
    "max_rate": _constraint("apme_rate"), "max_acceleration": _constraint("apme_acceleration"),
    "solar_aspect_angle": _constraint("sas_aspect_angle"),
}


@declare(
    summary="Single-axis slew profile (GSP or FPAP) within the wheel momentum and torque limits",
    reference="seed 000 §4",
    inputs=_SLEW_INPUTS,
    outputs=_SLEW_OUTPUTS,
    extract=_SLEW_EXTRACT,
)
def slew_profile(q_initial, q_final, sc_inertia, wheel_inertia, sc_to_wheel, h_w_max, omega_w0,
                 t_w_max, t_ramp=0.0, dt_s=1.0, dt=1.0, sun_direction=None) -> SlewProfile:
    """Ground-commanded single-axis slew from ``q_initial`` to ``q_final`` (seed 000 §4.2.4).

    Processing, as the seed: Euler axis and angle of ``qmul(qconj(q_initial), q_final)`` with the
    ``phi_f > pi`` flip; ``Omega_Wmax = H_Wmax / I_W``; ``alpha = T_Wmax / max|B I_SC E|``;
    ``t_S`` starts at its minimum ``t_R + sqrt(t_R^2 + 4 phi_f / alpha)`` and grows by ``dt_s``
    until every wheel speed, at every sample ``0, dt, 2 dt, ..., t_S``, satisfies
    ``|Omega_w,i(t)| <= Omega_Wmax``; ``t_on`` follows from ``t_S``.  The result is the smallest
    ``t_S`` of the grid ``t_S,min + k dt_s`` meeting the bound (``t_S - dt_s`` violates it).

    Wheel speeds (§4.2.4.6): ``Omega_w(t) = B C(Q(t)) B^-1 Omega_w0 - I_W^-1 B I_SC phi'(t) E``,
    where ``Q(t) = from_axis_angle(E, phi(t))`` is the current S/C attitude with respect to the
    initial one and ``C(Q) = to_matrix(Q).T`` (the seed's printed matrix) takes initial-frame
    components to current-frame components: the inertially fixed momentum, initially
    ``B^-1 I_W Omega_w0``, seen from the turning S/C.  ``omega_w0`` is in the wheel frame.  In the
    search, ``B C(Q) B^-1 Omega_w0`` is evaluated as ``a + b cos(phi) + c sin(phi)`` (Rodrigues'
    formula for ``C``; the same numbers, see tests), vectorised over all samples of a block of
    candidate ``t_S``.

    Samples are ``0, dt, 2 dt, ...`` below ``t_S`` and ``t_S`` itself: the seed's loop
    ``While t <= t_S`` stops at the last multiple of ``dt``, but the guidance polynomials need the
    final attitude, and the wheel bound is checked on the same samples.  The S/C starts at rest
    (``phi'(0) = 0``, as the seed assumes for the initial momentum).

    The seed's scan of ``t_S`` is kept (first grid point that passes), computed in blocks of
    candidates screened on a subset of their samples first (``_first_feasible``); unlike the
    seed's loop it always ends: in FPAP because ``t_on`` decreases with ``t_S`` and must stay
    ``>= 2 t_R``; otherwise, when the initial momentum alone keeps every wheel below the limit
    all along the slew, just past the ``t_S`` from which the rate term surely fits the remaining
    margin; and if it does not, at ``MAX_SLEW_TIME_S``, with an error.  A wheel beyond the limit
    at the start or at the end (S/C at rest) is an error at once.

    Parameters
    ----------
    q_initial, q_final : array_like, shape (4,)
        Initial and desired attitude of the S/C frame w.r.t. the inertial frame (scalar first).
    sc_inertia : array_like, shape (3, 3)
        S/C inertia in the S/C frame (kg.m^2); the seed's is diagonal, a full symmetric matrix is
        accepted (the equations are linear in it).
    wheel_inertia : float or array_like, shape (3, 3)
        ``I_W1 = I_W2 = I_W3`` (kg.m^2), as a number or as the seed's diagonal matrix
        ``diag(I_W, I_W, I_W)``; unequal or off-diagonal terms are refused.
    sc_to_wheel : array_like, shape (3, 3)
        ``B``, S/C frame to wheel frame, for the three wheels used during the slew.
    h_w_max : float
        Maximum allowable wheel angular momentum (N.m.s), typically 30 (§4.2.2.5).
    omega_w0 : array_like, shape (3,)
        Initial wheel speeds in the wheel frame (rad/s), from TM.
    t_w_max : float
        Maximum allowable wheel torque (N.m), typically 0.1 (§4.2.2.5).
    t_ramp : float
        Ramp time ``t_R`` (s): 0 in GSP, typically 15 in FPAP.
    dt_s : float
        Slew-time increment of the search (s).
    dt : float
        Sampling step of the output tables (s), ``dt <= dt_s``.
    sun_direction : array_like, shape (3,), optional
        Unit S/C-to-Sun direction in the inertial frame; adds the SAS solar aspect constraint.

    Returns
    -------
    SlewProfile

    Raises
    ------
    AlgorithmInputError
        Bad input; ``t_on < 2 t_R`` (the ramps do not fit); no slew time keeps the wheels within
        ``Omega_Wmax``.
    """
    qi = _unit_q(q_initial, "q_initial")
    qf = _unit_q(q_final, "q_final")
    inertia = _inertia(sc_inertia)
    i_w = _wheel_inertia(wheel_inertia)
    b = _sc_to_wheel(sc_to_wheel)
    h_max = _number(h_w_max, "h_w_max", "N.m.s", positive=True)
    omega0 = _fixed_array(omega_w0, "omega_w0", (3,), "a wheel-frame speed vector (rad/s)")
    torque = _number(t_w_max, "t_w_max", "N.m", positive=True)
    t_r = _number(t_ramp, "t_ramp", "s", non_negative=True)
    step_s = _number(dt_s, "dt_s", "s", positive=True)
    step = _number(dt, "dt", "s", positive=True)
    if step > step_s:
        raise AlgorithmInputError(f"dt: expected dt <= dt_s (seed 000 §4.2.2.4), got dt = {step:g} s > "
                                  f"dt_s = {step_s:g} s (lower dt or raise dt_s)")
    sun = None if sun_direction is None else _unit_vector(sun_direction, "sun_direction",
                                                          "an inertial S/C-to-Sun unit vector")

    axis, phi_f = slew_axis_angle(qi, qf)
    if phi_f < 1e-9:
        raise AlgorithmInputError(f"q_final: expected an attitude different from q_initial, got an Euler "
                                  f"angle of {phi_f:.3g} rad between them (nothing to slew)")
    omega_max = h_max / i_w
    alpha = max_acceleration(inertia, b, torque, axis)

    wheel = _WheelSpeeds.of(axis, inertia, i_w, b, omega0)
    wheel.check_ends(phi_f, omega_max)

    t_s0 = minimum_slew_time(t_r, phi_f, alpha)
    t_on0 = on_time(t_s0, t_r, phi_f, alpha)
    if t_on0 < 2.0 * t_r:
        raise AlgorithmInputError(
            f"t_ramp too long for this slew: the on-time t_on = {t_on0:.6g} s of the shortest slew "
            f"(t_S = {t_s0:.6g} s, phi_f = {phi_f / _DEG:.6g} deg, alpha = {alpha:.6g} rad/s^2) is "
            f"below 2 t_ramp = {2 * t_r:.6g} s (seed 000 §4.2.4.6): lower t_ramp to at most "
            f"{math.sqrt(phi_f / (2 * alpha)):.6g} s or lower t_w_max to at most "
            f"{torque * phi_f / (2 * t_r * t_r * alpha):.6g} N.m")

    candidates, t_ons, sure = _search_grid(t_s0, step_s, t_r, phi_f, alpha, wheel, omega_max)
    index = _first_feasible(candidates, t_ons, t_r, alpha, phi_f, step, omega_max, wheel)
    if index is None:
        last = candidates[-1] if len(candidates) else t_s0
        if t_r > 0.0 and (sure is None or sure > last):
            raise AlgorithmInputError(
                f"t_ramp too long for this slew: keeping the wheels within Omega_Wmax = {omega_max:.6g} "
                f"rad/s needs a slew longer than {last:.6g} s, where the on-time would fall below "
                f"2 t_ramp = {2 * t_r:.6g} s (seed 000 §4.2.4.6): lower t_ramp or t_w_max, off-load "
                f"the wheels (omega_w0) or raise h_w_max")
        worst, worst_phi = wheel.worst_at_rest(phi_f)
        i = int(np.argmax(worst))
        raise AlgorithmInputError(
            f"omega_w0: no slew time up to {last:.6g} s keeps every wheel within Omega_Wmax = "
            f"{omega_max:.6g} rad/s: the initial wheel momentum seen from the turning S/C alone "
            f"reaches {worst[i]:.6g} rad/s on wheel {i + 1} at phi = {worst_phi[i] / _DEG:.4g} deg: "
            f"off-load the wheels before the slew or raise h_w_max")
    t_slew, t_on = float(candidates[index]), float(t_ons[index])

    times = _sample_times(t_slew, step)
    acc, rate, angle = euler_angle_profile(times, t_slew, t_on, t_r, alpha, phi_f)
    relative = from_axis_angle(axis, angle)
    quaternions = qmul(qi, relative)
    rates = rate[:, None] * axis
    wheels = wheel_rates_seed(relative, rate, inertia, i_w, b, omega0, axis)
    constraints = _constraints(axis, phi_f, alpha, t_on, t_r, qi, sun)
    return SlewProfile(
        times=_frozen(times), quaternions=_frozen(quaternions), rates=_frozen(rates),
        accelerations=_frozen(acc), angles=_frozen(angle), wheel_rates=_frozen(wheels),
        t_on=t_on, t_slew=t_slew, t_ramp=t_r, euler_axis=_frozen(axis), euler_angle=phi_f,
        alpha=alpha, wheel_rate_limit=omega_max, kind="GSP" if t_r == 0.0 else "FPAP",
        constraints=constraints)


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class _WheelSpeeds:
    """``Omega_w(t) = a + b cos(phi) + c sin(phi) - k phi'``: §4.2.4.6 with Rodrigues' ``C(Q)``.

    ``C(Q(t)) = R(E, -phi)`` gives ``B C B^-1 Omega_w0 = a + b cos(phi) + c sin(phi)`` with
    ``h = B^-1 Omega_w0``, ``a = (E.h) B E``, ``b = Omega_w0 - a``, ``c = -B (E x h)``;
    ``k = I_W^-1 B I_SC E``.  All shape (3,), wheel frame, rad/s (``k``: rad/s per rad/s).
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    k: np.ndarray

    @classmethod
    def of(cls, axis, inertia, wheel_inertia, sc_to_wheel, omega_w0) -> "_WheelSpeeds":
        h = np.linalg.solve(sc_to_wheel, omega_w0)
        a = float(axis @ h) * (sc_to_wheel @ axis)
        return cls(a=a, b=omega_w0 - a, c=-sc_to_wheel @ np.cross(axis, h),
                   k=sc_to_wheel @ inertia @ axis / wheel_inertia)

    def speeds(self, angle, rate) -> np.ndarray:
        angle, rate = np.asarray(angle)[..., None], np.asarray(rate)[..., None]
        return self.a + np.cos(angle) * self.b + np.sin(angle) * self.c - rate * self.k

    def worst_at_rest(self, phi_f: float) -> tuple[np.ndarray, np.ndarray]:
        """Per wheel, ``max |a + b cos(phi) + c sin(phi)|`` over ``[0, phi_f]`` and where (rad)."""
        low, phi_low, high, phi_high = _trig_extrema(self.a, self.b, self.c, phi_f)
        return np.maximum(-low, high), np.where(-low > high, phi_low, phi_high)

    def check_ends(self, phi_f: float, omega_max: float) -> None:
        """The S/C is at rest at both ends: no slew time helps if a wheel is beyond the limit there."""
        for label, phi in (("at the slew start (omega_w0)", 0.0), ("at the slew end", phi_f)):
            speeds = self.speeds(phi, 0.0)
            if np.abs(speeds).max() > omega_max:
                i = int(np.argmax(np.abs(speeds)))
                raise AlgorithmInputError(
                    f"omega_w0: the wheel speeds {label} exceed Omega_Wmax = h_w_max / wheel_inertia "
                    f"= {omega_max:.6g} rad/s whatever the slew time (wheel {i + 1}: {speeds[i]:.6g} "
                    f"rad/s, the S/C being at rest there): off-load the wheels before the slew or "
                    f"raise h_w_max")


def _search_grid(t_s0, dt_s, t_r, phi_f, alpha, wheel: _WheelSpeeds, omega_max):
    """Candidate slew times ``t_s0 + k dt_s``, their on-times, and the t_S sure to work (or None).

    The grid stops where the search must end: in FPAP where ``t_on`` falls below ``2 t_R``
    (``t_on`` decreases with ``t_S``; ``t_on = 2 t_R`` at ``t_S = 2 t_R + phi_f / (alpha t_R)``).
    If the initial momentum alone leaves every wheel a margin ``m_i`` all along the slew, any
    ``t_S >= 2 phi_f / min_i(m_i / |k_i|)`` works (``max phi' = phi_f / (t_S - t_on) <= 2 phi_f / t_S``):
    the grid stops at the first point beyond it.  Otherwise it stops at ``MAX_SLEW_TIME_S``.
    """
    worst, _ = wheel.worst_at_rest(phi_f)
    spare = omega_max - worst
    t_s_end = 2.0 * t_r + phi_f / (alpha * t_r) if t_r > 0.0 else math.inf
    sure = None
    if np.all(spare > 0.0):
        with np.errstate(divide="ignore"):
            rate_allowed = float(np.min(np.where(wheel.k != 0.0, spare / np.abs(wheel.k), np.inf)))
        sure = max(t_s0, 2.0 * phi_f / rate_allowed)
        t_s_end = min(t_s_end, sure + dt_s)
    else:
        t_s_end = min(t_s_end, max(MAX_SLEW_TIME_S, t_s0))
    count = max(1, int(math.floor((t_s_end - t_s0) / dt_s)) + 1)
    candidates = t_s0 + dt_s * np.arange(count)
    t_ons = np.atleast_1d(on_time(candidates, t_r, phi_f, alpha))
    usable = t_ons >= 2.0 * t_r
    return candidates[usable], t_ons[usable], sure


def _first_feasible(candidates, t_ons, t_r, alpha, phi_f, dt, omega_max, wheel: _WheelSpeeds):
    """Index of the first candidate slew time whose sampled wheel speeds stay within the limit.

    Candidates are taken in blocks of growing size (64, 128, ... within ``_MAX_ELEMENTS``).  A
    block is first screened on ``_COARSE_SAMPLES`` of each candidate's own samples (a subset of
    them: a violation there is a violation), as one (candidates x samples) array; the survivors
    are then checked on all their samples, in order, until one passes.  The answer is the seed's:
    the first candidate that passes on every sample.
    """
    start, size = 0, 64
    while start < len(candidates):
        block = slice(start, start + size)
        survivors = start + np.flatnonzero(_passes(candidates[block], t_ons[block], dt, t_r, alpha,
                                                   phi_f, omega_max, wheel, coarse=True))
        group = 1
        while len(survivors):
            rows = survivors[:group]
            ok = _passes(candidates[rows], t_ons[rows], dt, t_r, alpha, phi_f, omega_max, wheel)
            if ok.any():
                return int(rows[np.argmax(ok)])
            survivors = survivors[group:]
            group = max(1, min(2 * group, _MAX_ELEMENTS // (3 * int(candidates[rows[-1]] / dt + 2))))
        start += size
        size = min(2 * size, _MAX_ELEMENTS // (3 * (_COARSE_SAMPLES + 1)))
    return None


def _passes(t_slews, t_ons, dt, t_r, alpha, phi_f, omega_max, wheel: _WheelSpeeds, coarse=False):
    """Per candidate slew time: are the wheel speeds within the limit at its samples?

    Row i holds the samples ``j dt <= t_S,i`` and ``t_S,i`` itself: all of them, padded by
    repeating ``t_S,i``, or (``coarse``) ``_COARSE_SAMPLES`` of them spread over the slew.
    """
    count = np.floor(t_slews / dt).astype(int) + 1          # samples j dt, j = 0 .. count - 1
    if coarse:
        j = np.floor(np.arange(_COARSE_SAMPLES) / _COARSE_SAMPLES * count[:, None])
    else:
        j = np.broadcast_to(np.arange(count.max()), (len(count), count.max()))
    times = np.minimum(dt * np.concatenate([j, count[:, None]], axis=1), t_slews[:, None])
    _, rate, angle = euler_angle_profile(times, t_slews[:, None], t_ons[:, None], t_r, alpha, phi_f)
    return np.all(np.abs(wheel.speeds(angle, rate)) <= omega_max, axis=(1, 2))


def _constraints(axis, phi_f, alpha, t_on, t_r, qi, sun) -> tuple[ConstraintResult, ...]:
    """§4.2.2.5 constraints, as continuous-time maxima of the profile (not only at the samples).

    The body rate is ``phi' E`` with ``max phi' = alpha (t_on - t_R)`` (the coast rate) and the
    angular acceleration ``phi'' E`` with ``max |phi''| = alpha``.
    """
    rate_max = alpha * (t_on - t_r)
    results = [
        _result("sade_y_rate", rate_max * abs(axis[1]), SADE_Y_RATE_LIMIT, "rad/s",
                "max |rate about S/C Y| <= 0.5 deg/s: SADE speed level 6 with the SADMs in autonomous "
                "tracking (seed 000 §4.2.2.5)"),
        _result("apme_rate", rate_max * float(np.abs(axis).max()), APME_RATE_LIMIT, "rad/s",
                "max |rate about every S/C axis| <= 0.5 deg/s: APME maximum speed with HGA Earth "
                "tracking kept (seed 000 §4.2.2.5)"),
        _result("apme_acceleration", alpha, APME_ACCELERATION_LIMIT, "rad/s^2",
                "max |angular acceleration| <= 0.1 deg/s/min: APME with HGA Earth tracking kept; "
                "magnitude of the acceleration vector, which bounds its component about any axis "
                "(seed 000 §4.2.2.5)"),
    ]
    if sun is not None:
        # cos(aspect) = s . X(t) with X(t) = R(E, phi) x in the initial S/C frame (Rodrigues):
        # p + r cos(phi) + u sin(phi); its minimum over [0, phi_f] is the largest aspect angle.
        s0 = rotate(qconj(qi), sun)
        p = axis[0] * float(axis @ s0)
        cos_min = _trig_extrema(p, s0[0] - p, float(s0 @ np.cross(axis, [1.0, 0.0, 0.0])), phi_f)[0]
        aspect_max = math.acos(min(1.0, max(-1.0, float(cos_min))))
        results.append(_result(
            "sas_aspect_angle", aspect_max, SAS_ASPECT_ANGLE_LIMIT, "rad",
            "max angle between the S/C X axis and the Sun direction <= 10 deg: arrays-mounted SAS "
            "linear range, else disable surveillance G4 and use G5 (seed 000 §4.2.2.5)"))
    return tuple(results)


def _result(name, value, limit, unit, description) -> ConstraintResult:
    value = float(value)
    return ConstraintResult(name=name, value=value, limit=limit, unit=unit, margin=limit - value,
                            passed=value <= limit, description=description)


@dataclass(frozen=True)
class SlewSequence(_ProfileTables):
    """Single-axis slews one after the other, as one profile on one time grid (seed 000 §13.2.2:
    "sequencing for instance 3 single-axis rotations" for the inertia calibration).

    Each slew starts from the attitude and the wheel speeds the previous one ends with, and
    occupies a whole number of ``dt`` steps (after its ``t_slew`` the attitude holds until the
    next grid point), so that the concatenated profile keeps the uniform grid the guidance
    segments need.  ``angles`` is the Euler angle of the running slew; the constraints are the
    worst over all slews.
    """

    t_slew: float
    wheel_rate_limit: float
    profiles: tuple[SlewProfile, ...] = field(compare=False, repr=False)
    constraints: tuple[ConstraintResult, ...] = ()

    constraint = SlewProfile.constraint


@declare(
    summary="Single-axis slews in sequence (e.g. about X, Y then Z for the inertia calibration)",
    reference="seed 000 §4, §13.2",
    inputs={**{k: v for k, v in _SLEW_INPUTS.items() if k != "q_final"},
            "axes": Port("1", (None, 3), "rotation axis of each slew, S/C frame"),
            "angles": Port("rad", (None,), "rotation angle of each slew")},
    outputs={k: v for k, v in _SLEW_OUTPUTS.items() if k not in ("t_on", "euler_axis", "euler_angle", "alpha")},
    extract=_SLEW_EXTRACT,
)
def slew_sequence(q_initial, axes, angles, sc_inertia, wheel_inertia, sc_to_wheel, h_w_max, omega_w0,
                  t_w_max, t_ramp=0.0, dt_s=1.0, dt=1.0, sun_direction=None) -> SlewSequence:
    """Slews about ``axes[k]`` (S/C frame) by ``angles[k]`` (rad) in sequence (see SlewSequence).

    Parameters are those of :func:`slew_profile`, with ``axes`` shape (k, 3) and ``angles`` shape
    (k,) instead of ``q_final``.
    """
    axes = np.asarray(axes, dtype=float)
    angles = np.asarray(angles, dtype=float)
    if axes.ndim != 2 or axes.shape[1] != 3 or angles.shape != (axes.shape[0],) or axes.shape[0] == 0:
        raise AlgorithmInputError(
            f"axes, angles: expected shapes (k, 3) and (k,) with k >= 1, got {axes.shape} and {angles.shape}")
    q = _unit_q(q_initial, "q_initial")
    wheels = np.asarray(omega_w0, dtype=float)
    parts: list[dict[str, np.ndarray]] = []
    profiles = []
    offset = 0.0
    for k, (axis, angle) in enumerate(zip(axes, angles)):
        q_final = qmul(q, from_axis_angle(axis, angle))
        try:
            profile = slew_profile(q, q_final, sc_inertia, wheel_inertia, sc_to_wheel, h_w_max, wheels, t_w_max,
                                   t_ramp=t_ramp, dt_s=dt_s, dt=dt, sun_direction=sun_direction)
        except AlgorithmInputError as exc:
            raise AlgorithmInputError(f"slew {k + 1} of the sequence (axis {axis.tolist()}, {math.degrees(angle):g} deg): {exc}") from None
        profiles.append(profile)
        n = profile.times.size
        times = profile.times.copy()
        if n >= 2 and times[-1] - times[-2] < dt * (1 - 1e-9):
            times[-1] = times[-2] + dt  # hold q_final until the grid point
        start = 0 if k == 0 else 1  # the first sample repeats the previous slew's last one
        parts.append({"times": offset + times[start:], "quaternions": profile.quaternions[start:],
                      "rates": profile.rates[start:], "accelerations": profile.accelerations[start:],
                      "angles": profile.angles[start:], "wheel_rates": profile.wheel_rates[start:]})
        offset += times[-1]
        q = profile.quaternions[-1]
        wheels = profile.wheel_rates[-1]
    joined = {key: _frozen(np.concatenate([p[key] for p in parts])) for key in parts[0]}
    worst = []
    for first in profiles[0].constraints:
        values = [p.constraint(first.name).value for p in profiles]
        value = max(values)
        worst.append(ConstraintResult(first.name, value, first.limit, first.unit, first.limit - value,
                                      value <= first.limit, first.description + " (worst slew of the sequence)"))
    return SlewSequence(t_slew=float(offset), wheel_rate_limit=profiles[0].wheel_rate_limit,
                        profiles=tuple(profiles), constraints=tuple(worst), **joined)
