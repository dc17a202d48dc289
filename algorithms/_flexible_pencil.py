"""The "pencil" estimator of :mod:`fcp.algorithms.flexible_modes` (whose docstring describes it; import
from there): damped sinusoids found in a rate window by a Hankel-SVD matrix pencil (Hua & Sarkar
1990), then refined together by variable-projection least squares under bounds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DampedMode:
    """One damped sinusoid fitted to a rate window: ``A exp(-xi wn t) sin(wd t + phase)``.

    Attributes
    ----------
    frequency_hz : float
        Natural frequency fn (Hz).
    damping_ratio : float
        Damping ratio xi (no unit); negative for a growing oscillation (a noise pole).
    amplitude_rad_s : float
        Amplitude A at the first sample of the window (rad/s).
    phase_rad : float
        Phase at the first sample (rad).
    rms_rad_s : float
        RMS of the mode over the window (rad/s): the measure of dominance.
    """

    frequency_hz: float
    damping_ratio: float
    amplitude_rad_s: float
    phase_rad: float
    rms_rad_s: float


def _pencil_modes(y, f_tm):
    """Matrix pencil on the SVD-filtered Hankel matrix; modes with amplitudes, by RMS."""
    n = y.size
    pencil = n // 3  # L in [N/3, N/2] is the low-variance choice (Hua & Sarkar)
    # Hankel matrix H[i, j] = y[i + j], (n - L) x (L + 1), as a copy of the sliding windows
    hankel = np.lib.stride_tricks.sliding_window_view(y, pencil + 1).copy()
    s, vh = np.linalg.svd(hankel, full_matrices=False)[1:]
    order = int(np.count_nonzero(s > 3.0 * np.median(s))) + 4
    order = min(max(order, 2), pencil // 2)
    v = vh[:order].conj().T
    z = np.linalg.eigvals(np.linalg.lstsq(v[:-1], v[1:], rcond=None)[0])
    z = z[n * np.log(np.abs(z) + 1e-300) < math.log(1e6)]  # drop poles growing > 1e6 (noise)
    powers = z[None, :] ** np.arange(n)[:, None]
    amp = np.linalg.lstsq(powers, y.astype(complex), rcond=None)[0]
    modes = []
    for zk, ck, col in zip(z, amp, powers.T):
        if zk.imag <= 1e-12:
            continue  # keep the upper half-plane member of each conjugate pair
        sk = np.log(zk) * f_tm
        wn = abs(sk)
        modes.append(DampedMode(
            frequency_hz=wn / (2.0 * math.pi), damping_ratio=-sk.real / wn,
            amplitude_rad_s=2.0 * abs(ck), phase_rad=float(np.angle(ck) + math.pi / 2.0),
            rms_rad_s=math.sqrt(2.0) * abs(ck) * float(np.sqrt(np.mean(np.abs(col) ** 2)))))
    return sorted(modes, key=lambda m: -m.rms_rad_s)


def _refinement_problem(y, f_tm, modes):
    """The bounded least squares that refines ``modes``: (residual(p), p0, lo, hi, scale), with
    p = (fn, xi, fn, xi, ...) started from the matrix pencil's modes."""
    t = np.arange(y.size) / f_tm
    p0 = np.array([[m.frequency_hz, min(max(m.damping_ratio, -0.2), 0.5)] for m in modes]).ravel()
    lo = np.tile([1e-6, -0.3], len(modes))
    hi = np.tile([f_tm / 2.0, 0.9], len(modes))
    scale = np.tile([1e-3, 1e-3], len(modes))
    return (lambda p: _projection_residual(p, t, y)), p0, lo, hi, scale


def _refine(y, f_tm, modes):
    """Variable-projection least squares of (fn, xi) of ``modes`` on y = offset + sum of modes."""
    if not modes:
        return []
    p = _bounded_least_squares(*_refinement_problem(y, f_tm, modes))
    b = _damped_basis(p, np.arange(y.size) / f_tm)
    coef = np.linalg.lstsq(b, y, rcond=None)[0]
    out = []
    for k, (fn, xi) in enumerate(p.reshape(-1, 2)):
        a_cos, a_sin = coef[1 + 2 * k], coef[2 + 2 * k]
        part = b[:, 1 + 2 * k: 3 + 2 * k] @ np.array([a_cos, a_sin])
        out.append(DampedMode(float(fn), float(xi), float(math.hypot(a_cos, a_sin)),
                              float(math.atan2(a_cos, a_sin)), float(np.sqrt(np.mean(part**2)))))
    return out


def _damped_basis(p, t):
    """Columns [1, e^(-xi wn t) cos(wd t), e^(-xi wn t) sin(wd t), ...] for p = (fn, xi, fn, xi, ...)."""
    cols = [np.ones_like(t)]
    for fn, xi in np.reshape(p, (-1, 2)):
        wn = 2.0 * math.pi * fn
        env = np.exp(-xi * wn * t)
        wd = wn * math.sqrt(max(1.0 - xi * xi, 0.0))
        cols += [env * np.cos(wd * t), env * np.sin(wd * t)]
    return np.column_stack(cols)


def _projection_residual(p, t, y):
    """Variable projection: the residual of y after the best linear fit on the basis of p."""
    b = _damped_basis(p, t)
    return b @ np.linalg.lstsq(b, y, rcond=None)[0] - y


def _bounded_least_squares(residual, p0, lo, hi, scale, max_iterations=200):
    """Minimise ``|residual(p)|^2`` for ``lo <= p <= hi`` (Levenberg-Marquardt, projected steps).

    Written here rather than calling ``scipy.optimize.least_squares`` because importing
    scipy.optimize costs a quarter of a whole FCP-AC0600 dry run (issue 7), for a problem of two to
    four parameters started next to its optimum by the matrix pencil.  tests/algorithms/test_flexible_modes.py
    checks that it reaches the optimum scipy's trust-region solver reaches.  ``scale`` is the
    typical size of each parameter (the variables are ``p / scale``); the Jacobian is a forward
    difference as scipy's default ``"2-point"``.
    """
    p = np.clip(np.asarray(p0, dtype=float), lo, hi)
    r = residual(p)
    cost = float(r @ r)
    damping = 1e-3
    h = np.sqrt(np.finfo(float).eps)
    for _ in range(max_iterations):
        steps = h * np.maximum(np.abs(p), 1.0)
        steps = np.where(p + steps > hi, -steps, steps)  # stay inside the bounds
        jac = np.column_stack([(residual(p + dp) - r) / dp[k]
                               for k, dp in enumerate(np.diag(steps))]) * scale
        jtj, jtr = jac.T @ jac, jac.T @ r
        improved = False
        while damping < 1e12:
            lhs = jtj + damping * np.diag(np.maximum(np.diag(jtj), 1e-12))
            trial = np.clip(p - np.linalg.solve(lhs, jtr) * scale, lo, hi)
            r_trial = residual(trial)
            cost_trial = float(r_trial @ r_trial)
            if cost_trial < cost:
                damping = max(damping / 3.0, 1e-12)
                improved = True
                break
            damping *= 4.0
        if not improved:
            return p  # no step lowers the cost: a (bounded) minimum
        converged = (cost - cost_trial <= 1e-15 * cost
                     or np.all(np.abs(trial - p) <= 1e-10 * (np.abs(p) + scale)))
        p, r, cost = trial, r_trial, cost_trial
        if converged:
            return p
    return p
