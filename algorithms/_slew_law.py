"""The slew law of RO-MMT-TN-2180 §4.2.4, part of :mod:`fcp.algorithms.slew` (conventions and the SEED
SLIP corrections there; import from there): the input checks of a slew, its Euler axis and angle,
acceleration, minimum slew time and on-time, the piecewise Euler angle profile of NM/GSP and
NM/FPAP, and the wheel speeds the seed predicts along it.
"""
from __future__ import annotations

import math

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import finite
from fcp.algorithms.quaternion import UNIT_TOLERANCE, axis_angle, qconj, qmul, to_matrix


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
    ``diag(I_W1, I_W2, I_W3)`` with ``I_W1 = I_W2 = I_W3`` (RO-MMT-TN-2180 §4.2.2.2)."""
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
