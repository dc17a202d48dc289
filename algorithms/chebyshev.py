"""Chebyshev segments of ephemerides and ground guidance profiles (RO-MMT-TN-2180 chapter 5).

The ground uploads the on-board Earth/Sun ephemerides (TC(172,97) ``EPH_MGR``) and the NM/GSP/FPAP
ground guidance attitude profile (TC(172,100) ``GRD_GUID``) as Chebyshev polynomial segments.
:func:`fit_segments` is the main processing of §5.2.4.2: it cuts a sampled profile into
contiguous segments, each with the lowest polynomial degree (≤ ``max_order`` ≤ 7) whose
1750A-truncated coefficients reproduce every sample within the user thresholds.  Each procedure
of the seed is one function of the same name: :func:`segment_interpolation` (§5.2.4.7),
:func:`segment_test` (§5.2.4.3), :func:`segment_order` (§5.2.4.4), :func:`segment_dichotomy`
(§5.2.4.5), :func:`segment_reassembly` (§5.2.4.6) and :func:`grd_guid_flag` (§5.2.4.8);
:func:`fvalue1750` (§5.2.4.9) is re-exported from :mod:`algorithms.mil1750a`.

This module is the subject's entry point: the seed procedures and the main processing are here,
and every public name is importable from here.  Its parts: :mod:`fcp.algorithms._chebyshev_profile`
(the records Constraints, Span, Segment, the default thresholds, the validated profile and the
Chebyshev bases) and :mod:`fcp.algorithms._chebyshev_errors` (the errors of §5.2.4.3 computed for
many spans at once, :func:`evaluate_segment`, :func:`segment_errors`).

Conventions
-----------
Profiles
    ``times`` (N,) in s on a **uniform** grid of step ``dt`` (the seed's "by steps of dt"), and
    ``values`` (N, 6) for ``kind="ephemeris"``: ``[X_Ex, X_Ey, X_Ez, X_Sx, X_Sy, X_Sz]``,
    Earth->S/C then Sun->S/C position in km (the unit of the TC, RO-MMT-TN-2180 §5.2.2.1); or (N, 4) for
    ``kind="guidance"``: the reference attitude quaternion, scalar first, unit norm, without sign
    jumps (``q`` and ``-q`` are one attitude, but a polynomial cannot follow a jump between them).
Segments
    A segment spans samples ``first..last`` of the grid (both included): ``start = times[first]``,
    ``end = times[last]``; consecutive segments share their boundary sample, so
    ``segments[i].end == segments[i + 1].start``, ``segments[0].start == times[0]`` and
    ``segments[-1].end == times[-1]``.  At least ``max_order + 1`` samples per segment (the seed's
    ``INV(H^T H)`` needs them).
Chebyshev time
    ``tau = (2 (t - start) - (end - start)) / (end - start)`` in [-1, 1] (§5.2.4.7 step 2), and
    ``value_i(t) = sum_r coefficients[i, r] T_r(tau)``, i.e.
    ``numpy.polynomial.chebyshev.chebval(tau, coefficients[i])`` (:func:`evaluate_segment`).
Coefficients
    Least squares on the segment samples, then truncated to MIL-STD-1750A with
    :func:`fvalue1750` (so ``fvalue1750(c) == c``); the errors are always those of the truncated
    coefficients, as on board.
Errors (§5.2.4.3), all as maxima over the segment samples, a test failing when error >= threshold
    - ephemeris: angle between the true and fitted Earth->S/C (``earth_direction_rad``) and
      Sun->S/C (``sun_direction_rad``) directions, ``atan2(|x × x_exp|, x · x_exp)``;
    - guidance: pointing error ``pointing_rad`` = rotation angle of ``Q^-1 Q_exp``
      (``2 atan2(|vec dQ|, |dQ_0|)``, the seed's ``2 vec(dQ)`` for small errors), and rate error
      ``rate_rad_s`` = ``|(2/dt) vec(Q_k^-1 Q_k+1 - Q_exp,k^-1 Q_exp,k+1)|``, the finite-difference
      rate over each sample step (a centred estimate of the rate at the step's midpoint; the
      same difference of the truth and of the fit cancels its own bias).  It bounds the rate of
      the polynomial's derivative at the step midpoints; at a segment's first and last samples,
      outside those midpoints, the derivative's error can be larger (measured: up to 1.5 times
      the step maximum for thd_rate = 1e-7 rad/s on 19-sample segments), so keep a margin in
      thd_rate if the on-board rate is the derivative at the very ends of segments;
    - guidance acceleration (§5.2.4.8, not a test): ``acc_max`` = max over the segment of
      ``|(2/dt^2) vec(Q_k+1^-1 Q_k+2 - Q_k^-1 Q_k+1)|``, ``accel_flag = acc_max >= acc_limit``.

Corrections to the seed's pseudo-code (each marked ``Seed slip`` where it is applied)
-------------------------------------------------------------------------------------
- §5.2.2.1 (line 1117) prints "nominally 0.01° ≅ 0.00017 rad" under *nb_max*, an iteration
  count: the value belongs to the direction thresholds; we take it as the default of
  ``thd_earth`` and ``thd_sun`` (it is also the nominal ``thd_angle``, line 1127).  The seed gives
  no ``nb_max``.
- §5.2.4.3 (lines 1293-1295): ``arcsin(|x × x_exp| / (|x| |x_exp|))`` folds an error beyond 90°
  back towards 0; ``atan2(|x × x_exp|, x · x_exp)`` is the same angle below 90° and right above.
- §5.2.4.3 (lines 1319-1325): ``MAX(ABS(dtheta))`` and ``MAX(ABS(domega))`` of the 3-vectors are
  per-axis maxima, which let a diagonal error exceed the threshold by up to sqrt(3): we bound the
  norm (the angle, the rate vector).  ``domega`` is the vector part of the difference of the two
  quaternion products (their scalar parts are not a rate), and ``Q_exp^-1`` is the inverse
  ``conj(Q_exp) / |Q_exp|^2`` of the non-unit fitted quaternion, not its conjugate (which would
  add ``(|Q_exp|^2 - 1) omega`` to the rate error).
- §5.2.4.4 (lines 1361-1366): ``While segment_test(segment, d) and d > 1 Repeat d = d - 1``,
  ``degree = d + 1`` returns degree 2 when degree 1 passes (it tests d = 1 and ignores a success);
  the loop runs ``while d >= 1``, so degree 1 is reachable (degree 0, a constant, is not tried).
- §5.2.4.5 (lines 1418-1420): ``M_1 = M(1:n_1)``, ``M_2 = M(n_1:n)`` for segments
  ``[t_i, t_1]`` and ``[t_1, t_f]`` of n + 1 samples: ``M_1`` misses its last sample (at t_1) and
  ``M_2`` starts one sample early and misses the last one.  Each half holds the samples of its time
  span, the sample at t_1 in both (1-based ``M(1:n_1+1)`` and ``M(n_1+1:n+1)``).
- §5.2.4.5 (line 1430): ``If nb_iteration >= nb_max Then success = FALSE`` allows only
  nb_max - 1 iterations, whereas §5.2.4.1 (line 1195) says "up to nb_max iterations are
  performed": the dichotomy fails when the iteration count exceeds ``nb_max``.
- §5.2.4.6 (line 1536): Step 3 "If i = nb_segments" compares the reference index with the number
  of *final* segments; the isolated last segment is the case ``i = nb_segments_list`` (the loop
  ended on a failed concatenation that left ``seg_nb_segments_list`` alone).  With the printed
  test that segment is dropped and the profile end is not covered.  Lines 1504/1522 name the same
  concatenation ``prev_segment`` and ``previous_segment``.
- §5.2.4.8 (line 1616): ``MAX(...)`` of the signed components misses decelerations; we take the
  maximum norm of the acceleration vector.
- Minor, no effect on the results: H is (n + 1) x (degree + 1), samples t_0..t_n (line 1574
  prints n x (degree + 1)); the *success* output of segment_dichotomy is TRUE when the maximum
  number of iterations was *not* reached (line 1402 says the opposite); step 4 of the main
  processing stores the count of final segments in ``nb_segments_list`` (line 1239), which
  segment_reassembly returns as ``nb_segments``.

Speed
-----
On a uniform grid the basis ``H`` of a segment depends only on its number of samples: it is built
once per length, with the Cholesky factor of ``H^T H`` (``T_0..T_d`` are the first ``d + 1``
columns of the degree-7 basis and the leading block of the factor serves degree d), so a fit is
two small matrix products.  Errors are computed for all samples at once: long spans by chunks
(after a probe of a few samples, the ends of the span where least-squares errors peak, which
settles most failing tests), short spans many at a time -- the dichotomy tests a whole level of
halves together (breadth first: same segments as the seed's depth-first recursion), the
reassembly tests every pair of adjacent pieces ahead of its greedy scan, and segment_order tests
all lower degrees of all segments of one length together.  ``cond(H)`` is below 4 for degree 7 on
any uniform grid, so the normal matrix costs about one digit of float64, far below the 1750A
truncation (relative 2^-23).
"""
from __future__ import annotations

import numbers
from collections.abc import Callable, Iterable

import numpy as np

from fcp.algorithms._chebyshev_errors import _BATCH_MAX_STEPS, _tests, evaluate_segment, segment_errors
from fcp.algorithms._chebyshev_profile import (ACC_LIMIT_DEFAULT, Constraints, ERROR_KEYS, KINDS, MAX_ORDER_LIMIT,
                                               Profile, Segment, Span, THD_ANGLE_DEFAULT, THD_EARTH_DEFAULT,
                                               THD_RATE_DEFAULT, THD_SUN_DEFAULT, UNIT_TOLERANCE, _TestResult,
                                               _UNITS)
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.mil1750a import fvalue1750

__all__ = [
    "KINDS", "MAX_ORDER_LIMIT", "MIN_DEGREE", "NB_MAX_DEFAULT", "THD_EARTH_DEFAULT",
    "THD_SUN_DEFAULT", "THD_ANGLE_DEFAULT", "THD_RATE_DEFAULT", "ACC_LIMIT_DEFAULT",
    "UNIT_TOLERANCE", "ERROR_KEYS",
    "Constraints", "Profile", "Span", "Segment",
    "fit_segments", "evaluate_segment", "segment_errors",
    "segment_interpolation", "segment_test", "segment_order", "segment_dichotomy",
    "segment_reassembly", "grd_guid_flag", "fvalue1750",
]

#: Lowest degree segment_order selects (see the §5.2.4.4 correction above).
MIN_DEGREE = 1
#: Default nb_max: the seed gives none; 1000 dichotomy iterations allow up to 1001 segments.
NB_MAX_DEFAULT = 1000

_ADVICE = "split the initial profile or release the thresholds"


# The one test the seed procedures call: through this module's _tests, so that a test of the
# procedures may replace it (tests/algorithms/test_chebyshev.py).
def _segment_test(profile: Profile, span: Span, degree: int,
                  constraints: Constraints) -> _TestResult:
    return _tests(profile, [span], [degree], constraints)[0][0]


# ---------------------------------------------------------------- seed procedures

def segment_interpolation(profile: Profile, span: Span,
                          degree: int) -> tuple[np.ndarray, np.ndarray]:
    """§5.2.4.7: least-squares Chebyshev fit of the span, coefficients truncated to 1750A.

    Parameters
    ----------
    profile : Profile
    span : Span
        At least ``degree + 1`` samples.
    degree : int
        Degree of the fit.

    Returns
    -------
    coeff : ndarray, shape (components, degree + 1)
        ``fvalue1750((H^T H)^-1 H^T M)`` per component.
    m_exp : ndarray, shape (span samples, components)
        ``H coeff``: the expansion at the span samples (from the truncated coefficients).
    """
    _check_span(profile, span, degree)
    coeff = _segment_test(profile, span, degree, Constraints()).coefficients
    rows = profile._bases.get(span.n_intervals).at(np.arange(span.n_intervals + 1))
    return coeff, (coeff @ rows[:degree + 1]).T


def segment_test(profile: Profile, span: Span, degree: int, constraints: Constraints) -> bool:
    """§5.2.4.3: does a degree ``degree`` fit of the span meet every threshold at every sample?

    The fit is :func:`segment_interpolation`'s (1750A-truncated coefficients); the errors are
    those of the module docstring, and the test fails as soon as one maximum is ``>=`` its
    threshold.
    """
    _check_span(profile, span, degree)
    return _segment_test(profile, span, degree, constraints).passed


def grd_guid_flag(profile: Profile, span: Span, acc_limit: float) -> tuple[bool, float]:
    """§5.2.4.8: feed-forward torque flag of a guidance segment.

    Returns
    -------
    is_acceleration_computed : bool
        ``acc_max >= acc_limit``.
    acc_max : float, rad/s^2
        Largest ``|(2/dt^2) vec(Q_k+1^-1 Q_k+2 - Q_k^-1 Q_k+1)|`` over the span's sample triples
        (the norm: the seed's signed MAX misses decelerations, line 1616).
    """
    if profile.kind != "guidance":
        raise AlgorithmInputError(
            f"grd_guid_flag: expected a guidance profile, got kind {profile.kind!r}")
    triples = profile.acc_norm[span.first:max(span.first, span.last - 1)]
    acc_max = float(triples.max()) if triples.size else 0.0
    return bool(acc_max >= acc_limit), acc_max


def _order_all(profile: Profile, final: list[tuple[Span, _TestResult]], max_order: int,
               constraints: Constraints, report: Callable[[float], None]) -> list[Segment]:
    """§5.2.4.4 for every segment (each passed at max_order: ``final`` pairs span and test).

    Short segments are tested at all lower degrees at once (grouped by length); the scan below
    reads the results in the seed's order, so the degree is the one of the seed's loop.  Long
    ones are tested degree by degree, stopping at the first failure.
    """
    lower = list(range(max_order - 1, MIN_DEGREE - 1, -1))
    short = [i for i, (span, _) in enumerate(final) if span.n_intervals <= _BATCH_MAX_STEPS]
    batched = dict(zip(short, _tests(profile, [final[i][0] for i in short], lower, constraints)
                       if lower else [[] for _ in short]))
    segments = []
    for i, (span, tested) in enumerate(final):
        if not tested.passed:
            raise AlgorithmInputError(
                f"segment_order: the span {profile.describe(span)} does not meet the thresholds "
                f"at max_order = {max_order} ({_worst(tested.errors, constraints, profile.kind)}); "
                "segment it with fit_segments")
        best = tested
        # Seed slip (§5.2.4.4, line 1363): "While segment_test(segment, d) and d > 1" stops at
        # d = 1 with degree = d + 1 = 2 even when degree 1 passes; iterate while d >= MIN_DEGREE.
        d = max_order - 1
        while d >= MIN_DEGREE:
            result = (batched[i][max_order - 1 - d] if i in batched
                      else _segment_test(profile, span, d, constraints))
            if not result.passed:
                break
            best = result
            d -= 1
        coefficients = np.array(best.coefficients)
        coefficients.setflags(write=False)
        flag, acc_max = (grd_guid_flag(profile, span, constraints.acc_limit)
                         if profile.kind == "guidance" else (None, None))
        segments.append(Segment(
            start=float(profile.times[span.first]), end=float(profile.times[span.last]),
            degree=d + 1, coefficients=coefficients, max_errors=dict(best.errors),
            accel_flag=flag, acc_max=acc_max))
        report(float(profile.times[span.last] - profile.times[0]))
    return segments


def segment_order(profile: Profile, span: Span, max_order: int,
                  constraints: Constraints) -> Segment:
    """§5.2.4.4: the lowest degree (≥ :data:`MIN_DEGREE`) meeting the thresholds, going down from
    ``max_order`` and stopping at the first failure, with its coefficients and, for guidance, the
    :func:`grd_guid_flag`.  The span must pass :func:`segment_test` at ``max_order``."""
    _check_max_order(max_order)
    _check_span(profile, span, max_order)
    tested = _segment_test(profile, span, max_order, constraints)
    return _order_all(profile, [(span, tested)], max_order, constraints, lambda done: None)[0]


_ERROR_NAMES = {"earth_direction_rad": "Earth direction error", "sun_direction_rad":
                "Sun direction error", "pointing_rad": "pointing error", "rate_rad_s": "rate error"}


def _worst(errors: dict[str, float], constraints: Constraints, kind: str) -> str:
    """The error that exceeds its threshold the most, for messages."""
    thresholds = constraints.thresholds(kind)
    key = max(thresholds, key=lambda k: errors[k] / thresholds[k])
    name = ERROR_KEYS[kind][key]
    return (f"{_ERROR_NAMES[key]} {errors[key]:.3g} {_UNITS[name]} >= {name} = "
            f"{thresholds[key]:.3g} {_UNITS[name]}")


def _dichotomy(profile: Profile, span: Span, failed: _TestResult, nb_max: int, max_order: int,
               constraints: Constraints,
               report: Callable[[float], None]) -> list[tuple[Span, _TestResult]]:
    """§5.2.4.5 for a span that failed its test at max_order (``failed``): the pieces that pass,
    in chronological order, each with its test.

    Breadth first: each level halves every failing span of the previous one and tests all the
    halves together.  A span is split iff it fails, whatever the order of the tests, so the
    pieces are the seed's depth-first ones, and nb_iterations (one per split) reaches the same
    total; a failure names the first span (chronologically) of the level where it occurs.
    """
    leaves: list[tuple[Span, _TestResult]] = []
    level = [(span, failed)]
    nb_iterations = 0
    covered = 0.0
    while level:
        halves = []
        for parent, result in level:
            # Step 2: one iteration per split.  Seed slip (§5.2.4.5, line 1430): "If
            # nb_iteration >= nb_max" allows only nb_max - 1 iterations; §5.2.4.1 (line 1195)
            # performs "up to nb_max iterations".
            nb_iterations += 1
            if nb_iterations > nb_max:
                raise AlgorithmInputError(
                    f"dichotomy has failed: the span {profile.describe(parent)} did not converge "
                    f"within nb_max = {nb_max} dichotomy iterations "
                    f"({_worst(result.errors, constraints, profile.kind)} at degree {max_order}): "
                    f"{_ADVICE}, or increase nb_max (seed 000 §5.2.4.2)")
            # Step 1: two halves of equal size.  Seed slip (§5.2.4.5, lines 1418-1420):
            # M_1 = M(1:n_1) and M_2 = M(n_1:n) drop the sample at t_1 from seg_1 and shift seg_2
            # one sample early; each half holds the samples of its own time span, t_1 in both.
            n1 = parent.n_intervals // 2
            if n1 < max_order:
                raise AlgorithmInputError(
                    f"dichotomy has failed: the span {profile.describe(parent)} does not meet the "
                    f"thresholds ({_worst(result.errors, constraints, profile.kind)} at degree "
                    f"{max_order}) and cannot be halved into segments of at least max_order + 1 = "
                    f"{max_order + 1} samples: the profile is not smooth at this sampling there "
                    f"(a step in rate or acceleration?); {_ADVICE}, or sample the profile more "
                    "densely")
            middle = parent.first + n1
            halves += [Span(parent.first, middle), Span(middle, parent.last)]
        # Step 3: keep the halves that pass, split again those that do not.
        level = []
        for half, (result,) in zip(halves, _tests(profile, halves, [max_order], constraints)):
            if result.passed:
                leaves.append((half, result))
                covered += float(profile.times[half.last] - profile.times[half.first])
            else:
                level.append((half, result))
        report(covered)
    leaves.sort(key=lambda leaf: leaf[0].first)
    return leaves


def segment_dichotomy(profile: Profile, span: Span, nb_max: int, max_order: int,
                      constraints: Constraints) -> list[Span]:
    """§5.2.4.5: halve the span recursively until every piece passes :func:`segment_test` at
    ``max_order``.

    Returns
    -------
    list of Span
        ``segments_list``, chronological, contiguous (each shares its last sample with the next).
        A span that already passes is returned alone.

    Raises
    ------
    AlgorithmInputError
        More than ``nb_max`` iterations (the seed's ``success = FALSE``), or a failing span too
        short to be halved into two fits of ``max_order + 1`` samples; the message names the span.
    """
    _check_max_order(max_order)
    _check_nb_max(nb_max)
    _check_span(profile, span, max_order)
    first = _segment_test(profile, span, max_order, constraints)
    if first.passed:
        return [span]
    leaves = _dichotomy(profile, span, first, nb_max, max_order, constraints, lambda done: None)
    return [s for s, _ in leaves]


def _reassembly(profile: Profile, leaves: list[tuple[Span, _TestResult]], max_order: int,
                constraints: Constraints) -> list[tuple[Span, _TestResult]]:
    """§5.2.4.6 over chronological, contiguous (span, test) pairs.

    The seed's indices: ``reference`` is the concatenation of seg_i..seg_i+k-1 (its
    ``prev_segment``), the next leaf is seg_i+k.  A concatenation that passes grows
    (``k = k + 1``); one that fails emits ``reference`` and restarts from the leaf
    (``i = i + k; k = 1``).  After the last leaf, ``reference`` is emitted: it is either the
    concatenation reaching seg_nb_segments_list (the seed's ``i + k >= nb_segments_list`` branch)
    or that last segment left alone.  The concatenations of two adjacent short leaves (the tests
    of a one-leaf reference) are tested together beforehand.
    """
    for (left, _), (right, _) in zip(leaves, leaves[1:]):
        if right.first != left.last:
            raise AlgorithmInputError(
                f"segment_reassembly: expected contiguous segments, got one ending at sample "
                f"{left.last} followed by one starting at sample {right.first}")
    pairs = [Span(left.first, right.last) for (left, _), (right, _) in zip(leaves, leaves[1:])
             if right.last - left.first <= _BATCH_MAX_STEPS]
    known = {pair: row[0] for pair, row in zip(pairs, _tests(profile, pairs, [max_order],
                                                             constraints))}
    final = []
    reference = leaves[0]
    for leaf in leaves[1:]:
        current = Span(reference[0].first, leaf[0].last)
        result = known.get(current) or _segment_test(profile, current, max_order, constraints)
        if result.passed:
            reference = (current, result)
        else:
            final.append(reference)
            reference = leaf
    # Seed slip (§5.2.4.6, line 1536): Step 3 tests "i = nb_segments" (the number of final
    # segments); the isolated last segment is the case i = nb_segments_list, and with the
    # printed test it would be dropped.  Here it is the `reference = leaf` left by the loop.
    final.append(reference)
    return final


def segment_reassembly(profile: Profile, segments_list: Iterable[Span], max_order: int,
                       constraints: Constraints) -> list[Span]:
    """§5.2.4.6: concatenate successive segments as long as the concatenation passes
    :func:`segment_test` at ``max_order``.

    Parameters
    ----------
    segments_list : iterable of Span
        Chronological and contiguous (``first`` of one is ``last`` of the previous), each passing.

    Returns
    -------
    list of Span
        ``final_segments_list``, covering the same samples.
    """
    _check_max_order(max_order)
    spans = list(segments_list)
    if not spans:
        return []
    for span in spans:
        _check_span(profile, span, max_order)
    tests = _tests(profile, spans, [max_order], constraints)
    leaves = [(span, row[0]) for span, row in zip(spans, tests)]
    return [s for s, _ in _reassembly(profile, leaves, max_order, constraints)]


# ---------------------------------------------------------------- main processing

def fit_segments(times, values, kind: str, max_order: int = MAX_ORDER_LIMIT,
                 nb_max: int = NB_MAX_DEFAULT, thd_earth: float = THD_EARTH_DEFAULT,
                 thd_sun: float = THD_SUN_DEFAULT, thd_angle: float = THD_ANGLE_DEFAULT,
                 thd_rate: float = THD_RATE_DEFAULT, acc_limit: float = ACC_LIMIT_DEFAULT,
                 progress: Callable[[float, float], object] | None = None) -> tuple[Segment, ...]:
    """RO-MMT-TN-2180 §5.2.4.2 main processing: Chebyshev segments of an ephemerides or guidance profile.

    Step 2 tests the whole profile at ``max_order``; if it fails, step 3 splits it by
    :func:`segment_dichotomy` and step 4 merges the pieces back by :func:`segment_reassembly`;
    step 5 gives every segment its lowest degree by :func:`segment_order`.

    Parameters
    ----------
    times : array_like, shape (N,), s
        Uniform grid, strictly increasing, ``N >= max_order + 1``.
    values : array_like, shape (N, 6) or (N, 4)
        ``kind="ephemeris"``: Earth->S/C then Sun->S/C positions, km.
        ``kind="guidance"``: unit attitude quaternions, scalar first, without sign jumps.
    kind : {"ephemeris", "guidance"}
    max_order : int, 1..7
        Highest degree (flight software limit 7).
    nb_max : int
        Most dichotomy iterations (each one halves a failing span); default 1000 (not in the seed).
    thd_earth, thd_sun : float, rad
        Direction thresholds (ephemeris), default 0.01 deg.
    thd_angle : float, rad
        Pointing threshold (guidance), default 0.01 deg.
    thd_rate : float, rad/s
        Rate threshold (guidance), default 1e-4 deg/s.
    acc_limit : float, rad/s^2
        Feed-forward torque acceleration limit (guidance), default 3e-5.
    progress : callable(done_seconds, total_seconds), optional
        Called as the processing advances, ``done_seconds`` rising from 0 to
        ``total_seconds = times[-1] - times[0]``: the share of the profile settled, the
        dichotomy counting for 60 %, the reassembly and the degree selection for 20 % each.

    Returns
    -------
    tuple of Segment
        Chronological, contiguous, covering ``[times[0], times[-1]]``; each meets every threshold
        at every sample when evaluated from its 1750A coefficients.

    Raises
    ------
    AlgorithmInputError
        Bad input (shape, NaN, non-monotonic or non-uniform times, non-unit quaternions, too few
        samples, bad parameters), or a dichotomy that does not converge (message: the span, the
        error, and the seed's advice to split the initial profile or release the thresholds).
    """
    _check_max_order(max_order)
    _check_nb_max(nb_max)
    if progress is not None and not callable(progress):
        raise AlgorithmInputError(
            f"progress: expected a callable(done_seconds, total_seconds) or None, got "
            f"{type(progress).__name__}")
    constraints = Constraints(thd_earth=thd_earth, thd_sun=thd_sun, thd_angle=thd_angle,
                              thd_rate=thd_rate, acc_limit=acc_limit)
    profile = Profile(times, values, kind, min_samples=max_order + 1)
    total = float(profile.times[-1] - profile.times[0])

    def report(share: float, offset: float) -> Callable[[float], None]:
        """A progress callback for one phase: ``offset + share * done`` of the total."""
        def call(done_seconds: float) -> None:
            if progress is not None:
                progress(min(total, offset + share * done_seconds), total)
        return call

    report(0.0, 0.0)(0.0)
    whole = profile.span
    first = _segment_test(profile, whole, max_order, constraints)  # step 2
    if first.passed:
        final, order_report = [(whole, first)], report(1.0, 0.0)
    else:
        leaves = _dichotomy(profile, whole, first, nb_max, max_order, constraints,  # step 3
                            report(0.6, 0.0))
        final = _reassembly(profile, leaves, max_order, constraints)  # step 4
        report(0.0, 0.8 * total)(0.0)
        order_report = report(0.2, 0.8 * total)
    segments = _order_all(profile, final, max_order, constraints, order_report)  # step 5
    report(0.0, total)(0.0)
    return tuple(segments)


# ---------------------------------------------------------------- parameter checks

def _check_max_order(max_order) -> None:
    if (isinstance(max_order, (bool, np.bool_)) or not isinstance(max_order, numbers.Integral)
            or not MIN_DEGREE <= max_order <= MAX_ORDER_LIMIT):
        raise AlgorithmInputError(
            f"max_order: expected an integer in [{MIN_DEGREE}, {MAX_ORDER_LIMIT}] (flight "
            f"software limit {MAX_ORDER_LIMIT}), got {max_order!r}")


def _check_nb_max(nb_max) -> None:
    if (isinstance(nb_max, (bool, np.bool_)) or not isinstance(nb_max, numbers.Integral)
            or nb_max < 0):
        raise AlgorithmInputError(
            f"nb_max: expected a non-negative integer (most dichotomy iterations), got {nb_max!r}")


def _check_span(profile: Profile, span, degree: int) -> None:
    if not (isinstance(span, tuple) and len(span) == 2
            and all(isinstance(i, numbers.Integral) for i in span)
            and 0 <= span[0] < span[1] < profile.times.size):
        raise AlgorithmInputError(
            f"span: expected Span(first, last) with 0 <= first < last < {profile.times.size}, "
            f"got {span!r}")
    if span[1] - span[0] < degree:
        raise AlgorithmInputError(
            f"span: a degree {degree} fit needs at least {degree + 1} samples, got "
            f"{span[1] - span[0] + 1} in {profile.describe(Span(*span))}")
