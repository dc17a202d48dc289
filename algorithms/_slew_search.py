"""The search of the slew time t_S (RO-MMT-TN-2180 §4.2.4.6), part of :mod:`fcp.algorithms.slew`: the first
slew time of the grid ``t_S,min + k dt_S`` whose wheel speeds, predicted by conservation of
angular momentum, stay within ``H_Wmax / I_W`` at every sample, screened by blocks of candidates.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fcp.algorithms._slew_law import _trig_extrema, euler_angle_profile, on_time
from fcp.algorithms.errors import AlgorithmInputError


#: Longest slew time searched when the initial wheel momentum alone, seen from the turning S/C,
#: exceeds the wheel speed limit somewhere along the slew (the seed's loop would never end if no
#: slew time worked).  Otherwise the search ends by itself: see :func:`slew_profile`.
MAX_SLEW_TIME_S = 3 * 3600.0
# Samples per candidate of the first screening of a block of candidate slew times, and the most
# (candidates x samples x 3) wheel speeds evaluated at once by the t_S search (memory bound).
_COARSE_SAMPLES = 48
_MAX_ELEMENTS = 3_000_000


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
