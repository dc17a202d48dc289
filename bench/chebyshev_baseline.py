"""Baseline for bench_chebyshev.py: RO-MMT-TN-2180 §5.2.4 transcribed as written, no optimisation.

Used ONLY as the reference of the benchmark (not imported by fcp).  Every fit builds H by the
seed's recurrence and solves ``INV(H^T H) H^T M`` explicitly (§5.2.4.7), every test loops over the
samples in Python (§5.2.4.3, "for each step of the time vector"), the dichotomy is the seed's
recursion and the reassembly the seed's index loop.  It carries the corrections of
algorithms/chebyshev.py (see its docstring) so that both give the same segments: the boundary
sample in both halves, ``nb_iterations > nb_max``, the reassembly's Step 3 on
``nb_segments_list``, segment_order down to degree 1, norms instead of per-axis maxima,
``atan2`` direction angles, the quaternion inverse, and at least ``max_order + 1`` samples per
segment.  Input validation is left to the real module.
"""
from __future__ import annotations

import math

import numpy as np

from fcp.algorithms.mil1750a import fvalue1750


class DichotomyFailed(Exception):
    """The seed's ``success = FALSE`` (or a span too short to halve)."""


def _segment(times, values, first, last):
    """The seed's segment {t_i; t_f; dt; M}: sample indices kept to slice the profile."""
    return {"first": first, "last": last, "t_i": float(times[first]), "t_f": float(times[last]),
            "times": times[first:last + 1], "M": values[first:last + 1]}


def segment_interpolation(segment, degree):
    """§5.2.4.7 as printed: H by the recurrence, coeff_i = INV(H^T H) H^T M(i), fvalue1750."""
    t_i, t_f = segment["t_i"], segment["t_f"]
    m = segment["M"]
    # Step 2: transformed time vector
    t = (2.0 * (segment["times"] - t_i) - (t_f - t_i)) / (t_f - t_i)
    # Steps 1 and 3: H (n x degree+1) from T_0 = 1, T_1 = t, T_r+1 = 2 t T_r - T_r-1
    h = np.empty((t.size, degree + 1))
    h[:, 0] = 1.0
    if degree >= 1:
        h[:, 1] = t
    for r in range(1, degree):
        h[:, r + 1] = 2.0 * t * h[:, r] - h[:, r - 1]
    # Step 4: the explicit normal-equations pseudo-inverse of this fit
    pseudo_inverse = np.linalg.inv(h.T @ h) @ h.T
    coeff = np.empty((m.shape[1], degree + 1))
    m_exp = np.empty_like(m)
    for i in range(m.shape[1]):
        coeff[i] = fvalue1750(pseudo_inverse @ m[:, i])
        m_exp[:, i] = h @ coeff[i]
    return coeff, m_exp


def _qmul_conj(p, q):
    """conj(p) * q for plain 4-lists (scalar first)."""
    p0, p1, p2, p3 = p
    q0, q1, q2, q3 = q
    p1, p2, p3 = -p1, -p2, -p3
    return (p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
            p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
            p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0)


def _angle(a, b):
    cx = a[1] * b[2] - a[2] * b[1]
    cy = a[2] * b[0] - a[0] * b[2]
    cz = a[0] * b[1] - a[1] * b[0]
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), dot)


def segment_errors(segment, degree, kind):
    """§5.2.4.3 steps 1-2 with per-sample Python loops; returns (coeff, error maxima)."""
    coeff, m_exp = segment_interpolation(segment, degree)
    rows = segment["M"].tolist()
    fits = m_exp.tolist()
    if kind == "ephemeris":
        earth = sun = 0.0
        for x, x_exp in zip(rows, fits):
            earth = max(earth, _angle(x[0:3], x_exp[0:3]))
            sun = max(sun, _angle(x[3:6], x_exp[3:6]))
        return coeff, {"earth_direction_rad": earth, "sun_direction_rad": sun}
    dt = (segment["t_f"] - segment["t_i"]) / (len(rows) - 1)
    pointing = rate = 0.0
    for k, (q, q_exp) in enumerate(zip(rows, fits)):
        d = _qmul_conj(q, q_exp)  # Q^-1 Q_exp (Q unit)
        pointing = max(pointing, 2.0 * math.atan2(math.sqrt(d[1] ** 2 + d[2] ** 2 + d[3] ** 2),
                                                  abs(d[0])))
        if k + 1 < len(rows):
            w = _qmul_conj(q, rows[k + 1])
            w_exp = _qmul_conj(q_exp, fits[k + 1])
            norm2 = sum(c * c for c in q_exp)  # Q_exp^-1 = conj(Q_exp) / |Q_exp|^2
            delta = [2.0 / dt * (w[j] - w_exp[j] / norm2) for j in (1, 2, 3)]
            rate = max(rate, math.sqrt(sum(c * c for c in delta)))
    return coeff, {"pointing_rad": pointing, "rate_rad_s": rate}


def _thresholds(kind, constraints):
    if kind == "ephemeris":
        return {"earth_direction_rad": constraints["thd_earth"],
                "sun_direction_rad": constraints["thd_sun"]}
    return {"pointing_rad": constraints["thd_angle"], "rate_rad_s": constraints["thd_rate"]}


def segment_test(segment, degree, constraints, kind):
    """§5.2.4.3 step 3."""
    _, errors = segment_errors(segment, degree, kind)
    return all(errors[k] < v for k, v in _thresholds(kind, constraints).items())


def grd_guid_flag(segment, acc_lim):
    """§5.2.4.8 with per-sample loops (norm of the acceleration vector)."""
    rows = segment["M"].tolist()
    dt = (segment["t_f"] - segment["t_i"]) / (len(rows) - 1)
    acc_max = 0.0
    for k in range(len(rows) - 2):
        a = _qmul_conj(rows[k + 1], rows[k + 2])
        b = _qmul_conj(rows[k], rows[k + 1])
        acc = [2.0 / dt ** 2 * (a[j] - b[j]) for j in (1, 2, 3)]
        acc_max = max(acc_max, math.sqrt(sum(c * c for c in acc)))
    return acc_max >= acc_lim, acc_max


def segment_order(segment, max_order, constraints, kind):
    """§5.2.4.4, the loop running down to degree 1."""
    d = max_order - 1
    while d >= 1 and segment_test(segment, d, constraints, kind):
        d = d - 1
    degree = d + 1
    coeff, errors = segment_errors(segment, degree, kind)
    flag = acc_max = None
    if kind == "guidance":
        flag, acc_max = grd_guid_flag(segment, constraints["acc_limit"])
    return {"start": segment["t_i"], "end": segment["t_f"], "degree": degree, "coefficients": coeff,
            "max_errors": errors, "accel_flag": flag, "acc_max": acc_max}


def segment_dichotomy(times, values, profile, nb_max, max_order, state, segments_list,
                      constraints, kind):
    """§5.2.4.5, recursive as printed."""
    n = profile["last"] - profile["first"]
    # Step 1
    n1 = n // 2
    t1 = profile["first"] + n1
    seg_1 = _segment(times, values, profile["first"], t1)
    seg_2 = _segment(times, values, t1, profile["last"])
    # Step 2
    state["nb_iterations"] += 1
    if state["nb_iterations"] > nb_max:
        raise DichotomyFailed(f"nb_max reached on [{profile['t_i']}, {profile['t_f']}] s")
    if n1 < max_order:
        raise DichotomyFailed(f"cannot halve [{profile['t_i']}, {profile['t_f']}] s")
    # Step 3
    for seg in (seg_1, seg_2):
        if segment_test(seg, max_order, constraints, kind):
            segments_list.append(seg)
        else:
            segment_dichotomy(times, values, seg, nb_max, max_order, state, segments_list,
                              constraints, kind)


def _concatenation(times, values, segments_list, i, j):
    """Segments i..j (1-based, as the seed) as one segment."""
    return _segment(times, values, segments_list[i - 1]["first"], segments_list[j - 1]["last"])


def segment_reassembly(times, values, segments_list, max_order, constraints, kind):
    """§5.2.4.6 index loop as printed, Step 3 on nb_segments_list."""
    nb_segments_list = len(segments_list)
    final_segments_list = []
    i, k = 1, 1
    while i < nb_segments_list:
        current_segment = _concatenation(times, values, segments_list, i, i + k)
        previous_segment = _concatenation(times, values, segments_list, i, i + k - 1)
        if segment_test(current_segment, max_order, constraints, kind):
            if i + k >= nb_segments_list:
                final_segments_list.append(current_segment)
                i = nb_segments_list + 1
            else:
                k = k + 1
        else:
            final_segments_list.append(previous_segment)
            i = i + k
            k = 1
    if i == nb_segments_list:
        final_segments_list.append(segments_list[nb_segments_list - 1])
    return final_segments_list


def fit_segments(times, values, kind, max_order=7, nb_max=1000, thd_earth=None, thd_sun=None,
                 thd_angle=None, thd_rate=None, acc_limit=None, progress=None):
    """§5.2.4.2 main processing; same defaults and segments as algorithms.chebyshev."""
    from fcp.algorithms import chebyshev as fast  # defaults only

    constraints = {
        "thd_earth": fast.THD_EARTH_DEFAULT if thd_earth is None else thd_earth,
        "thd_sun": fast.THD_SUN_DEFAULT if thd_sun is None else thd_sun,
        "thd_angle": fast.THD_ANGLE_DEFAULT if thd_angle is None else thd_angle,
        "thd_rate": fast.THD_RATE_DEFAULT if thd_rate is None else thd_rate,
        "acc_limit": fast.ACC_LIMIT_DEFAULT if acc_limit is None else acc_limit,
    }
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    seg_ini = _segment(times, values, 0, times.size - 1)
    total = float(times[-1] - times[0])
    if progress:
        progress(0.0, total)
    if segment_test(seg_ini, max_order, constraints, kind):
        final_segments_list = [seg_ini]
    else:
        segments_list = []
        segment_dichotomy(times, values, seg_ini, nb_max, max_order, {"nb_iterations": 0},
                          segments_list, constraints, kind)
        if progress:
            progress(total / 2, total)
        final_segments_list = segment_reassembly(times, values, segments_list, max_order,
                                                 constraints, kind)
    result = []
    for segment in final_segments_list:
        result.append(segment_order(segment, max_order, constraints, kind))
        if progress:
            progress(total / 2 + (segment["t_f"] - times[0]) / 2, total)
    return result
