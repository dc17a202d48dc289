"""Baseline for bench_slew.py: the RO-MMT-TN-2180 §4.2.4.6 slew-time search, one sample at a time.

A straightforward transcription of the seed's loops in plain Python (``math`` on scalars, which is
faster than numpy on 3-vectors): for each slew time ``t_S``, walk ``t = 0, dt, ...`` computing
``t_on`` with the printed formula, ``phi(t)`` with the piecewise profile (with the two seed slips
corrected as in :mod:`algorithms.slew`), ``Q(t)``, the printed matrix ``C(Q)`` and the wheel
speeds, and restart with ``t_S + dt_S`` at the first sample beyond ``Omega_Wmax``.  Not part of
the package or the test run: only the yardstick of the vectorised :func:`algorithms.slew.slew_profile`.
"""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from fcp.algorithms.slew import max_acceleration, slew_axis_angle


def _profile(t, t_s, t_on, t_r, a, phi_f):
    if t_r == 0.0:
        if t < t_on:
            return a, a * t, a * t * t / 2
        if t < t_s - t_on:
            return 0.0, a * t_on, a * t_on * (t - t_on / 2)
        return -a, a * (t_s - t), -a / 2 * (t_s - t) ** 2 + phi_f          # slip: -a t in the seed
    if t < t_r:
        return a * t / t_r, a * t * t / (2 * t_r), a * t ** 3 / (6 * t_r)
    if t < t_on - t_r:
        return a, a * (t - t_r / 2), a * ((t - t_r / 2) ** 2 / 2 + t_r ** 2 / 24)
    if t < t_on:
        u = t - t_on
        return (-a * u / t_r, -a * (u * u / (2 * t_r) - t_on + t_r),
                -a * (u ** 3 / (6 * t_r) - (t_on - t_r) * (t - t_on / 2)))
    if t < t_s - t_on:
        return 0.0, a * (t_on - t_r), a * (t_on - t_r) * (t - t_s / 2) + phi_f / 2   # slip: t - t_R/2
    if t < t_s - t_on + t_r:
        u = t - t_s + t_on
        return (-a * u / t_r, -a * (u * u / (2 * t_r) - t_on + t_r),
                -a * (u ** 3 / (6 * t_r) - (t_on - t_r) * (t - t_s / 2)) + phi_f / 2)
    if t < t_s - t_r:
        return -a, -a * (t - t_s + t_r / 2), -a / 2 * ((t - t_s + t_r / 2) ** 2 + t_r ** 2 / 12) + phi_f
    u = t - t_s
    return a * u / t_r, a * u * u / (2 * t_r), a * u ** 3 / (6 * t_r) + phi_f


def _qmul(p, q):
    return (p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
            p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
            p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
            p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0])


def slew_profile_loop_baseline(q_initial, q_final, sc_inertia, wheel_inertia, sc_to_wheel, h_w_max,
                               omega_w0, t_w_max, t_ramp=0.0, dt_s=1.0, dt=1.0, max_iterations=100_000):
    """Same inputs and search as :func:`algorithms.slew.slew_profile`, per-sample loops."""
    axis, phi_f = slew_axis_angle(q_initial, q_final)
    e1, e2, e3 = (float(x) for x in axis)
    b = np.asarray(sc_to_wheel, dtype=float)
    inertia = np.asarray(sc_inertia, dtype=float)
    omega_max = h_w_max / wheel_inertia
    alpha = max_acceleration(inertia, b, t_w_max, axis)
    h0 = [float(x) for x in np.linalg.solve(b, np.asarray(omega_w0, dtype=float))]   # B^-1 Omega_w0
    k = [float(x) for x in b @ inertia @ axis / wheel_inertia]                       # I_W^-1 B I_SC E
    bl = b.tolist()
    qi = [float(x) for x in q_initial]
    t_r = float(t_ramp)

    t_s = t_r + math.sqrt(t_r ** 2 + 4 * phi_f / alpha)
    for _ in range(max_iterations):
        times, quats, angles, rates, accs, wheels = [], [], [], [], [], []
        n = int(math.floor(t_s / dt))
        samples = [i * dt for i in range(n + 1)]
        if t_s - samples[-1] > 1e-9 * max(1.0, t_s):
            samples.append(t_s)
        else:
            samples[-1] = t_s
        violated = False
        for t in samples:
            t_on = 0.5 * (t_s + t_r - math.sqrt(max((t_r + t_s) ** 2 - 4 * (t_r * t_s + phi_f / alpha), 0.0)))
            if t_on < 2 * t_r:
                raise ValueError("impossible determination of t_on >= 2 t_R")
            acc, rate, phi = _profile(t, t_s, t_on, t_r, alpha, phi_f)
            s = math.sin(phi / 2)
            q1, q2, q3, q4 = math.cos(phi / 2), e1 * s, e2 * s, e3 * s
            c = [[q1 * q1 + q2 * q2 - q3 * q3 - q4 * q4, 2 * (q2 * q3 + q1 * q4), 2 * (q2 * q4 - q1 * q3)],
                 [2 * (q2 * q3 - q1 * q4), q1 * q1 + q3 * q3 - q2 * q2 - q4 * q4, 2 * (q3 * q4 + q1 * q2)],
                 [2 * (q2 * q4 + q1 * q3), 2 * (q3 * q4 - q1 * q2), q1 * q1 + q4 * q4 - q2 * q2 - q3 * q3]]
            ch = [c[i][0] * h0[0] + c[i][1] * h0[1] + c[i][2] * h0[2] for i in range(3)]
            omega = [bl[i][0] * ch[0] + bl[i][1] * ch[1] + bl[i][2] * ch[2] - k[i] * rate for i in range(3)]
            if max(abs(w) for w in omega) > omega_max:
                violated = True
                break
            times.append(t)
            quats.append(_qmul(qi, (q1, q2, q3, q4)))
            angles.append(phi)
            rates.append(rate)
            accs.append(acc)
            wheels.append(omega)
        if not violated:
            return SimpleNamespace(t_slew=t_s, t_on=t_on, times=np.array(times), quaternions=np.array(quats),
                                   angles=np.array(angles), accelerations=np.array(accs),
                                   rates=np.array(rates)[:, None] * axis, wheel_rates=np.array(wheels))
        t_s = t_s + dt_s
    raise ValueError(f"no slew time found in {max_iterations} iterations")
