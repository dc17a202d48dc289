"""The errors of Chebyshev segments against their profile (RO-MMT-TN-2180 §5.2.4.3), part of
:mod:`fcp.algorithms.chebyshev`: the tests of many spans and degrees at once (probes, chunks and
batches, as its "Speed" section says), and the evaluation of a segment (:func:`evaluate_segment`,
:func:`segment_errors`).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.polynomial import chebyshev as npcheb

from fcp.algorithms._chebyshev_profile import (Constraints, Profile, Segment, Span, _Basis, _TestResult, _conj_mul,
                                               _fmt_time, _norm2, _step_rates)
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.mil1750a import fvalue1750


# Samples evaluated by the probe before a full error computation (besides the two ends).
_PROBE_SAMPLES = 30
# Spans up to this length are tested many at a time (one array per batch); longer ones one at a
# time, by chunks, after a probe.
_BATCH_MAX_STEPS = 2048
# Largest array of fitted values in one batch (float64 elements, 512 KiB: stays in cache).
_BATCH_MAX_VALUES = 2**16
# Magnitudes between these bounds take the fast path of _truncate1750 (1750A: 2^-129..2^127).
_FAST_1750_MIN = 2.0**-120
_FAST_1750_MAX = 2.0**120


# ---------------------------------------------------------------- errors

class _Truth(NamedTuple):
    """The true profile terms at the samples of S runs of m samples, shaped to broadcast against
    fits (S, D, C, m): ``unit`` (S, 1, 6, m) for ephemerides (unit directions); ``quat``
    (S, 1, 4, m) and ``rates`` (S, 1, 3, m - 1) for guidance."""

    unit: np.ndarray | None
    quat: np.ndarray | None
    rates: np.ndarray | None


def _truth_run(profile: Profile, first: int, stop: int) -> _Truth:
    """Truth at the consecutive samples ``first..stop-1`` (S = 1)."""
    if profile.kind == "ephemeris":
        return _Truth(profile.unit_t[None, None, :, first:stop], None, None)
    return _Truth(None, profile.values_t[None, None, :, first:stop],
                  profile.rates_t[None, None, :, first:stop - 1])


def _truth_runs(profile: Profile, index: np.ndarray) -> _Truth:
    """Truth at the sample indices ``index`` (S, m), each row a run of consecutive samples."""
    if profile.kind == "ephemeris":
        return _Truth(np.moveaxis(profile.unit_t[:, index], 0, 1)[:, None], None, None)
    return _Truth(None, np.moveaxis(profile.values_t[:, index], 0, 1)[:, None],
                  np.moveaxis(profile.rates_t[:, index[:, :-1]], 0, 1)[:, None])


def _direction_angle(unit: np.ndarray, fitted: np.ndarray) -> np.ndarray:
    """Angles (rad) between unit rows (..., 3, m) and fitted rows (..., 3, m):
    ``atan2(|u × x|, u . x)``."""
    ux, uy, uz = unit[..., 0, :], unit[..., 1, :], unit[..., 2, :]
    ex, ey, ez = fitted[..., 0, :], fitted[..., 1, :], fitted[..., 2, :]
    cx = uy * ez - uz * ey
    cy = uz * ex - ux * ez
    cz = ux * ey - uy * ex
    return np.arctan2(np.sqrt(cx * cx + cy * cy + cz * cz), ux * ex + uy * ey + uz * ez)


def _pointing_angle(truth: np.ndarray, fitted: np.ndarray) -> np.ndarray:
    """Rotation angles (rad) of ``Q^-1 ⊗ fitted`` for unit truth rows Q (..., 4, m) and fits
    (..., 4, m) of any norm: ``2 atan2(|vec dQ|, |dQ_0|)``."""
    delta = _conj_mul(truth, fitted)
    return 2.0 * np.arctan2(np.sqrt(_norm2(delta[..., 1:, :])), np.abs(delta[..., 0, :]))


def _errors(profile: Profile, truth: _Truth, fitted: np.ndarray) -> dict[str, np.ndarray]:
    """Error maxima of fits (S, D, C, m) over runs of m consecutive samples (the rate error over
    their m - 1 steps): error key -> (S, D) array."""
    if profile.kind == "ephemeris":
        return {"earth_direction_rad": _direction_angle(truth.unit[..., 0:3, :],
                                                        fitted[..., 0:3, :]).max(axis=-1),
                "sun_direction_rad": _direction_angle(truth.unit[..., 3:6, :],
                                                      fitted[..., 3:6, :]).max(axis=-1)}
    pointing = _pointing_angle(truth.quat, fitted).max(axis=-1)
    if fitted.shape[-1] < 2:
        return {"pointing_rad": pointing, "rate_rad_s": np.zeros_like(pointing)}
    delta = truth.rates - _step_rates(fitted, profile.dt)
    return {"pointing_rad": pointing, "rate_rad_s": np.sqrt(_norm2(delta).max(axis=-1))}


def _passes(errors: dict[str, float], thresholds: dict[str, float]) -> bool:
    # §5.2.4.3 step 3: the test fails when an error maximum reaches its threshold.
    return all(errors[key] < thresholds[key] for key in thresholds)


def _probe_pairs(n_intervals: int) -> np.ndarray:
    """Span-relative step starts probed first: both ends (where least-squares errors peak) and a
    few evenly spaced ones."""
    inner = np.linspace(0, n_intervals - 1, _PROBE_SAMPLES + 2).round().astype(np.intp)
    return np.unique(np.concatenate([[0, 1, n_intervals - 2, n_intervals - 1], inner]).clip(
        0, n_intervals - 1))


def _probe_errors(profile: Profile, span: Span, coeff: np.ndarray,
                  basis: _Basis) -> dict[str, float]:
    """Error maxima at a few samples of a long span: the steps ``k -> k + 1`` from
    :func:`_probe_pairs` (both samples for the angles, the step for the rate)."""
    pairs = _probe_pairs(span.n_intervals)
    m = pairs.size
    both = np.concatenate([pairs, pairs + 1])
    fitted = (coeff @ basis.at(both)[:coeff.shape[1]])[None, None]  # (1, 1, C, 2m)
    samples = both + span.first
    if profile.kind == "ephemeris":
        truth = _Truth(profile.unit_t[None, None, :, samples], None, None)
        errors = _errors(profile, truth, fitted)
        return {key: float(value[0, 0]) for key, value in errors.items()}
    pointing = _pointing_angle(profile.values_t[None, None, :, samples], fitted)
    start, end = fitted[..., :m], fitted[..., m:]
    vec = _conj_mul(start, end)[..., 1:, :] * ((2.0 / profile.dt) / _norm2(start))[..., None, :]
    delta = profile.rates_t[:, pairs + span.first] - vec
    return {"pointing_rad": float(pointing.max()),
            "rate_rad_s": float(np.sqrt(_norm2(delta).max()))}


def _truncate1750(x: np.ndarray) -> np.ndarray:
    """:func:`fvalue1750` of an array, with a fast path for the usual coefficients.

    fvalue1750 is ``floor(m 2^23) 2^(E - 23)`` for ``x = m 2^E`` (algorithms.mil1750a); that is
    computed directly when every element is finite and its exponent far from the 1750A limits
    (no overflow or underflow rule applies), else fvalue1750 itself decides (and raises).
    """
    magnitude = np.abs(x)
    # NaN fails both comparisons, so it goes to fvalue1750 too.
    if np.all((magnitude < _FAST_1750_MAX) & ((magnitude > _FAST_1750_MIN) | (magnitude == 0.0))):
        mantissa, exponent = np.frexp(x)
        return np.ldexp(np.floor(np.ldexp(mantissa, 23)), exponent - 23)
    return fvalue1750(x)


def _stack(coeffs: list[np.ndarray]) -> np.ndarray:
    """Coefficients (..., C, d_j + 1) of several degrees as one array (..., D, C, max d + 1),
    zero-padded (a degree-d fit is a degree-max fit with zero high coefficients)."""
    width = max(c.shape[-1] for c in coeffs)
    stacked = np.zeros(coeffs[0].shape[:-1] + (width,))[..., None, :, :].repeat(len(coeffs), -3)
    for j, c in enumerate(coeffs):
        stacked[..., j, :, :c.shape[-1]] = c
    return stacked


def _long_tests(profile: Profile, span: Span, degrees: list[int],
                constraints: Constraints) -> list[_TestResult]:
    """segment_test of one long span at several degrees: fit, then errors chunk by chunk
    (consecutive chunks share one sample so that every step is in one chunk).  With one degree,
    a probe first, and the scan stops at the first failing chunk (the maxima are then partial)."""
    basis = profile._bases.get(span.n_intervals)
    top = max(degrees)
    rhs = np.zeros((profile.n_components, top + 1))  # (H^T M)^T; degree d uses its first d + 1
    for start, stop, rows in basis.chunks(0, span.n_intervals + 1):
        rhs += profile.values_t[:, span.first + start:span.first + stop] @ rows[:top + 1].T
    # §5.2.4.7 step 4: coeff = fvalue1750((H^T H)^-1 H^T M), through the cached factor.
    coeffs = [_truncate1750(rhs[:, :d + 1] @ basis.gram_inv[d]) for d in degrees]
    thresholds = constraints.thresholds(profile.kind)
    if len(degrees) == 1:
        probe = _probe_errors(profile, span, coeffs[0], basis)
        if not _passes(probe, thresholds):
            return [_TestResult(False, coeffs[0], probe)]
    stacked = _stack(coeffs)[None]  # (1, D, C, width)
    width = stacked.shape[-1]
    maxima = {key: np.zeros(len(degrees)) for key in thresholds}
    for start, stop, rows in basis.chunks(0, span.n_intervals + 1, overlap=1):
        truth = _truth_run(profile, span.first + start, span.first + stop)
        for key, values in _errors(profile, truth, stacked @ rows[:width]).items():
            np.maximum(maxima[key], values[0], out=maxima[key])
        if len(degrees) == 1 and not _passes({k: v[0] for k, v in maxima.items()}, thresholds):
            break
    results = []
    for j, coeff in enumerate(coeffs):
        errors = {key: float(values[j]) for key, values in maxima.items()}
        results.append(_TestResult(_passes(errors, thresholds), coeff, errors))
    return results


def _batch_tests(profile: Profile, spans: list[Span], degrees: list[int],
                 constraints: Constraints) -> list[list[_TestResult]]:
    """segment_test of short spans of one length at several degrees, all in a few array
    operations: results[i][j] for spans[i] at degrees[j]."""
    n = spans[0].n_intervals
    basis = profile._bases.get(n)
    top = max(degrees)
    rows = basis.kept if basis.kept is not None else basis.at(np.arange(n + 1))
    index = np.array([s.first for s in spans])[:, None] + np.arange(n + 1)  # (S, m)
    # (H^T M)^T per span, (S, C, top + 1); §5.2.4.7 step 4 as in _long_tests.
    rhs = np.moveaxis(profile.values_t[:, index] @ rows[:top + 1].T, 0, 1)
    coeffs = [_truncate1750(rhs[..., :d + 1] @ basis.gram_inv[d]) for d in degrees]
    stacked = _stack(coeffs)  # (S, D, C, width)
    errors = _errors(profile, _truth_runs(profile, index), stacked @ rows[:stacked.shape[-1]])
    thresholds = constraints.thresholds(profile.kind)
    results = []
    for i in range(len(spans)):
        row = []
        for j, coeff in enumerate(coeffs):
            found = {key: float(values[i, j]) for key, values in errors.items()}
            row.append(_TestResult(_passes(found, thresholds), coeff[i], found))
        results.append(row)
    return results


def _tests(profile: Profile, spans: list[Span], degrees: list[int],
           constraints: Constraints) -> list[list[_TestResult]]:
    """segment_test of every span at every degree: results[i][j] for spans[i] at degrees[j].
    Short spans of one length go through :func:`_batch_tests` together (in batches of bounded
    size), long ones through :func:`_long_tests`."""
    results: list = [None] * len(spans)
    by_length: dict[int, list[int]] = {}
    for i, span in enumerate(spans):
        by_length.setdefault(span.n_intervals, []).append(i)
    for n, members in by_length.items():
        if n > _BATCH_MAX_STEPS:
            for i in members:
                results[i] = _long_tests(profile, spans[i], degrees, constraints)
            continue
        per_batch = max(1, _BATCH_MAX_VALUES // ((n + 1) * len(degrees) * profile.n_components))
        for lo in range(0, len(members), per_batch):
            chunk = members[lo:lo + per_batch]
            for i, row in zip(chunk, _batch_tests(profile, [spans[i] for i in chunk], degrees,
                                                  constraints)):
                results[i] = row
    return results


# ---------------------------------------------------------------- evaluation

def _check_segment(segment) -> None:
    if not isinstance(segment, Segment):
        raise AlgorithmInputError(
            f"segment: expected a Segment (from fit_segments), got {type(segment).__name__}")


def evaluate_segment(segment: Segment, t) -> np.ndarray:
    """Components of a segment at times ``t``: ``chebval(tau, coefficients[i])`` per component.

    Parameters
    ----------
    segment : Segment
    t : float or array_like, shape (M,), s
        Within ``[segment.start, segment.end]``.

    Returns
    -------
    ndarray, shape (components,) or (M, components)
        The expansion (km for ephemerides; a quaternion, not normalised, for guidance).
    """
    _check_segment(segment)
    tt = np.asarray(t, dtype=float)
    if tt.ndim > 1:
        raise AlgorithmInputError(f"t: expected a time or shape (M,) in s, got shape {tt.shape}")
    length = segment.end - segment.start
    slack = 1e-9 * length
    outside = ~((tt >= segment.start - slack) & (tt <= segment.end + slack))
    if np.any(outside):
        bad = float(np.atleast_1d(tt)[np.atleast_1d(outside)][0])
        raise AlgorithmInputError(
            f"t: expected times within the segment [{_fmt_time(segment.start)}, "
            f"{_fmt_time(segment.end)}] s, got {bad!r} s (evaluate the segment that covers it)")
    tau = (2.0 * (tt - segment.start) - length) / length
    return np.moveaxis(npcheb.chebval(tau, segment.coefficients.T), 0, -1)


def segment_errors(segment: Segment, times, values, kind: str) -> dict[str, float]:
    """Error maxima of a segment against profile samples, as :func:`segment_test` computes them.

    Parameters
    ----------
    segment : Segment
    times : array_like, shape (M,), s
        Uniform, within the segment (typically its samples), ``M >= 2``.
    values : array_like, shape (M, 6) or (M, 4)
        The true profile at ``times``.
    kind : {"ephemeris", "guidance"}

    Returns
    -------
    dict
        The keys of ``ERROR_KEYS[kind]``; the segment is within the thresholds iff each value is
        below its threshold.
    """
    _check_segment(segment)
    profile = Profile(times, values, kind)
    if segment.coefficients.shape[0] != profile.n_components:
        raise AlgorithmInputError(
            f"segment: expected a {kind} segment ({profile.n_components} components), got "
            f"{segment.coefficients.shape[0]} components")
    fitted = evaluate_segment(segment, profile.times).T[None, None]
    errors = _errors(profile, _truth_run(profile, 0, profile.times.size), fitted)
    return {key: float(value[0, 0]) for key, value in errors.items()}
