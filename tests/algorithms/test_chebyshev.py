"""Chebyshev segments of ephemerides and guidance profiles (RO-MMT-TN-2180 chapter 5).

Every returned segment is re-evaluated from its 1750A coefficients at every sample with formulas
independent of the module (half-angle directions, scipy's Rotation, numpy's chebder against the
analytic body rate); the seed's procedures are checked against transcriptions of its printed
loops (with and without the corrections of algorithms/chebyshev.py).
"""
from __future__ import annotations

import math
import re

import numpy as np
import pytest
from numpy.polynomial import chebyshev as npcheb
from scipy.spatial.transform import Rotation

from fcp.algorithms import _chebyshev_errors, mil1750a
from fcp.algorithms import chebyshev as ch
from fcp.algorithms.errors import AlgorithmInputError

from tests.synthetic_orbits import relative_positions

RAD = 1.0
RAD_S = 1.0
DEG = math.pi / 180.0
SECOND = 1.0
DAY = 86400.0 * SECOND


def _raises_exactly(message: str):
    return pytest.raises(AlgorithmInputError, match="^" + re.escape(message) + "$")


# ---------------------------------------------------------------- synthetic profiles

def ephemerides(days: float, dt_s: float, t_ca_s: float):
    """Earth->S/C and Sun->S/C (km) for an S/C on a 1.2 au, e = 0.2 ellipse passing 1.5e6 km from
    the Earth at t_ca_s (S/C minus the Earth's heliocentric ellipse)."""
    t = np.arange(0.0, days * DAY + dt_s / 2, dt_s)
    return t, relative_positions(t, t_ca_s)


def qmul(p, q):
    p0, pv, q0, qv = p[..., :1], p[..., 1:], q[..., :1], q[..., 1:]
    return np.concatenate([p0 * q0 - np.sum(pv * qv, -1, keepdims=True),
                           p0 * qv + q0 * pv + np.cross(pv, qv)], -1)


def about(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    angle = np.asarray(angle, dtype=float)
    return np.concatenate([np.cos(angle / 2)[..., None], np.sin(angle / 2)[..., None] * axis], -1)


def ramp_rotation(t, rate, duration, ramp):
    """Angle, rate and acceleration of a rotation of ``duration`` s: cycloidal ramp from rest to
    ``rate`` in ``ramp`` s (acceleration ``rate/ramp (1 - cos 2 pi t/ramp)``), constant rate, ramp
    down to rest.  Rate, acceleration and jerk are continuous."""
    t = np.asarray(t, dtype=float)
    angle, omega, accel = (np.empty_like(t) for _ in range(3))
    up, down = t < ramp, t > duration - ramp
    mid = ~(up | down)
    x = 2 * np.pi * t[up] / ramp
    angle[up] = rate * (t[up] ** 2 / (2 * ramp) + ramp / (4 * np.pi**2) * (np.cos(x) - 1))
    omega[up] = rate * (t[up] / ramp - np.sin(x) / (2 * np.pi))
    accel[up] = rate / ramp * (1 - np.cos(x))
    angle[mid] = rate * (ramp / 2 + t[mid] - ramp)
    omega[mid], accel[mid] = rate, 0.0
    s = duration - t[down]
    x = 2 * np.pi * s / ramp
    angle[down] = rate * (duration - ramp) - rate * (
        s**2 / (2 * ramp) + ramp / (4 * np.pi**2) * (np.cos(x) - 1))
    omega[down] = rate * (s / ramp - np.sin(x) / (2 * np.pi))
    accel[down] = -rate / ramp * (1 - np.cos(x))
    return angle, omega, accel


AXIS_A, AXIS_B = np.array([1.0, 2.0, 0.5]), np.array([-0.3, 0.4, 1.0])
Q_INITIAL = np.array([0.9, 0.1, -0.3, 0.3]) / np.linalg.norm([0.9, 0.1, -0.3, 0.3])
SLEW_RATE, SLEW_S, RAMP_S = 2e-3 * RAD_S, 600.0 * SECOND, 100.0 * SECOND


def guidance(t):
    """A rotation about AXIS_A, then one about AXIS_B, from Q_INITIAL: attitude, body rate and
    body acceleration, analytically.  For q = q_1 ⊗ [cos(θ/2), b sin(θ/2)], ``dq/dt = ½ q ⊗
    [0, θ' b]``: the body rate is θ' b and the acceleration θ'' b."""
    t = np.asarray(t, dtype=float)
    first = t <= SLEW_S
    a_unit, b_unit = AXIS_A / np.linalg.norm(AXIS_A), AXIS_B / np.linalg.norm(AXIS_B)
    th1, w1, acc1 = ramp_rotation(np.minimum(t, SLEW_S), SLEW_RATE, SLEW_S, RAMP_S)
    th2, w2, acc2 = ramp_rotation(np.clip(t - SLEW_S, 0, SLEW_S), SLEW_RATE, SLEW_S, RAMP_S)
    q_mid = qmul(Q_INITIAL, about(AXIS_A, SLEW_RATE * (SLEW_S - RAMP_S)))
    q = np.where(first[:, None], qmul(Q_INITIAL, about(AXIS_A, th1)),
                 qmul(q_mid, about(AXIS_B, th2)))
    rate = np.where(first[:, None], w1[:, None] * a_unit, w2[:, None] * b_unit)
    accel = np.where(first[:, None], acc1[:, None] * a_unit, acc2[:, None] * b_unit)
    return q, rate, accel


# ---------------------------------------------------------------- fixtures

@pytest.fixture(scope="module")
def ephem():
    """Two years sampled every 2 h around a 1.5e6 km Earth pass (8,761 samples)."""
    return ephemerides(730, 7200.0, 180 * DAY)


@pytest.fixture(scope="module")
def ephem_segments(ephem):
    return {case: ch.fit_segments(*ephem, "ephemeris", thd_earth=thd_earth, thd_sun=thd_sun)
            for case, (thd_earth, thd_sun) in EPHEM_THRESHOLDS.items()}


# rad; "merging": the reassembly joins two dichotomy pieces (9 pieces, 8 segments)
EPHEM_THRESHOLDS = {"default": (ch.THD_EARTH_DEFAULT, ch.THD_SUN_DEFAULT), "tight": (1e-6, 1e-6),
                    "merging": (3e-5, 3e-5)}
CASES = list(EPHEM_THRESHOLDS)


@pytest.fixture(scope="module")
def guid():
    t = np.arange(0.0, 2 * SLEW_S + 0.5, 1.0 * SECOND)
    q, rate, accel = guidance(t)
    return t, q, rate, accel


@pytest.fixture(scope="module")
def guid_segments(guid):
    t, q, _, _ = guid
    return ch.fit_segments(t, q, "guidance")


def in_segment(times, segment):
    return (times >= segment.start) & (times <= segment.end)


def chebyshev_time(t, segment):
    """tau of RO-MMT-TN-2180 §5.2.4.7 step 2, written from the issue's formula."""
    length = segment.end - segment.start
    return (2.0 * (t - segment.start) - length) / length


def direction_angle(a, b):
    """Angle between rows of a and b: the half-angle formula 2 atan2(|â - b̂|, |â + b̂|)."""
    a = a / np.linalg.norm(a, axis=1, keepdims=True)
    b = b / np.linalg.norm(b, axis=1, keepdims=True)
    return 2.0 * np.arctan2(np.linalg.norm(a - b, axis=1), np.linalg.norm(a + b, axis=1))


# ---------------------------------------------------------------- ephemerides

@pytest.mark.parametrize("case", CASES)
def test_ephemeris_segments_meet_thresholds_at_every_sample(ephem, ephem_segments, case):
    t, x = ephem
    thd_earth, thd_sun = EPHEM_THRESHOLDS[case]
    segments = ephem_segments[case]
    assert len(segments) > 3  # the dichotomy and the reassembly were exercised
    for segment in segments:
        inside = in_segment(t, segment)
        fitted = npcheb.chebval(chebyshev_time(t[inside], segment), segment.coefficients.T).T
        earth = direction_angle(x[inside, 0:3], fitted[:, 0:3]).max()
        sun = direction_angle(x[inside, 3:6], fitted[:, 3:6]).max()
        assert earth < thd_earth and sun < thd_sun
        assert segment.max_errors["earth_direction_rad"] == pytest.approx(earth, rel=1e-6,
                                                                          abs=1e-12)
        assert segment.max_errors["sun_direction_rad"] == pytest.approx(sun, rel=1e-6, abs=1e-12)
        assert segment.accel_flag is None and segment.acc_max is None


def test_few_days_every_minute_is_one_low_degree_segment():
    """Four days at 60 s across the Earth pass: the relative motion is nearly a straight line,
    so positions (not directions) need a low degree even though the Earth direction swings 46°."""
    t, x = ephemerides(4, 60.0, 2 * DAY)
    swing = direction_angle(x[:1, 0:3], x[-1:, 0:3])[0]
    assert swing > 40 * DEG
    (segment,) = ch.fit_segments(t, x, "ephemeris")
    assert (segment.start, segment.end) == (t[0], t[-1])
    assert 1 <= segment.degree <= 3
    fitted = ch.evaluate_segment(segment, t)
    assert direction_angle(x[:, 0:3], fitted[:, 0:3]).max() < ch.THD_EARTH_DEFAULT


def test_linear_positions_take_degree_1():
    """Seed slip §5.2.4.4 (line 1363): the printed loop 'While segment_test(d) and d > 1' returns
    degree 2 where degree 1 passes."""
    t = np.arange(0.0, 3 * DAY, 600.0)
    x = np.hstack([np.outer(t, [3.0, -1.0, 0.5]) + [4e6, 2e6, 1e5],
                   np.outer(t, [20.0, 25.0, 1.0]) + [1e8, -9e7, 1e6]])
    (segment,) = ch.fit_segments(t, x, "ephemeris")
    assert segment.degree == 1
    profile, constraints = ch.Profile(t, x, "ephemeris"), ch.Constraints()
    d = 7 - 1  # the printed loop, with segment_test as its oracle
    while ch.segment_test(profile, profile.span, d, constraints) and d > 1:
        d = d - 1
    assert d + 1 == 2


@pytest.mark.parametrize("case", CASES)
def test_segments_tile_the_profile(ephem, ephem_segments, case):
    t, _ = ephem
    segments = ephem_segments[case]
    assert segments[0].start == t[0] and segments[-1].end == t[-1]
    for before, after in zip(segments, segments[1:]):
        assert before.end == after.start
    for segment in segments:
        assert segment.start in t and segment.end in t
        assert np.count_nonzero(in_segment(t, segment)) >= 7 + 1


@pytest.mark.parametrize("case", CASES)
def test_coefficients_are_1750a_representable(ephem_segments, case):
    for segment in ephem_segments[case]:
        c = segment.coefficients
        assert c.shape == (6, segment.degree + 1)
        assert np.array_equal(mil1750a.fvalue1750(c), c)
        with pytest.raises(ValueError):
            c[0, 0] = 0.0  # read-only


@pytest.mark.parametrize("max_order", [1, 3, 5, 7])
def test_degree_never_exceeds_max_order(ephem, max_order):
    t, x = ephem
    segments = ch.fit_segments(t, x, "ephemeris", max_order=max_order)
    assert all(ch.MIN_DEGREE <= s.degree <= max_order for s in segments)
    assert all(s.coefficients.shape == (6, s.degree + 1) for s in segments)
    assert all(max(s.max_errors.values()) < ch.THD_EARTH_DEFAULT for s in segments)
    assert segments[0].start == t[0] and segments[-1].end == t[-1]


@pytest.mark.parametrize("case", CASES)
def test_degree_is_where_the_seed_scan_stops(ephem, ephem_segments, case):
    """segment_order goes down from max_order - 1 and stops at the first failure: the degree below
    the selected one fails segment_test, and every degree from the selected one up passes."""
    t, x = ephem
    thd_earth, thd_sun = EPHEM_THRESHOLDS[case]
    profile = ch.Profile(t, x, "ephemeris")
    constraints = ch.Constraints(thd_earth=thd_earth, thd_sun=thd_sun)
    for segment in ephem_segments[case]:
        span = ch.Span(int(np.searchsorted(t, segment.start)), int(np.searchsorted(t, segment.end)))
        for d in range(segment.degree, 8):
            assert ch.segment_test(profile, span, d, constraints)
        if segment.degree > ch.MIN_DEGREE:
            assert not ch.segment_test(profile, span, segment.degree - 1, constraints)


def test_segment_errors_reproduce_max_errors(ephem, ephem_segments, guid, guid_segments):
    t, x = ephem
    for segment in ephem_segments["tight"]:
        inside = in_segment(t, segment)
        errors = ch.segment_errors(segment, t[inside], x[inside], "ephemeris")
        assert errors.keys() == segment.max_errors.keys()
        for key, value in errors.items():
            assert value == pytest.approx(segment.max_errors[key], rel=1e-6, abs=1e-13)
    t, q, _, _ = guid
    for segment in guid_segments:
        inside = in_segment(t, segment)
        errors = ch.segment_errors(segment, t[inside], q[inside], "guidance")
        for key, value in errors.items():
            assert value == pytest.approx(segment.max_errors[key], rel=1e-6, abs=1e-13)


def test_evaluate_segment_is_chebval_on_the_mapped_time(ephem_segments):
    segment = ephem_segments["default"][1]
    t = np.linspace(segment.start, segment.end, 7)
    values = ch.evaluate_segment(segment, t)
    assert values.shape == (7, 6)
    tau = chebyshev_time(t, segment)
    for i in range(6):
        assert np.allclose(values[:, i], npcheb.chebval(tau, segment.coefficients[i]), rtol=1e-15)
    assert ch.evaluate_segment(segment, segment.start).shape == (6,)
    assert np.allclose(ch.evaluate_segment(segment, segment.start),
                       segment.coefficients @ (-1.0) ** np.arange(segment.degree + 1))
    with _raises_exactly(
            f"t: expected times within the segment [{segment.start:.0f}, {segment.end:.0f}] s, got "
            f"{segment.end + 60.0!r} s (evaluate the segment that covers it)"):
        ch.evaluate_segment(segment, [segment.start, segment.end + 60.0])


# ---------------------------------------------------------------- guidance

def test_guidance_pointing_error_below_threshold(guid, guid_segments):
    """Independent check with scipy's Rotation (scalar first), fitted quaternion normalised."""
    t, q, _, _ = guid
    for segment in guid_segments:
        inside = in_segment(t, segment)
        fitted = npcheb.chebval(chebyshev_time(t[inside], segment), segment.coefficients.T).T
        truth = Rotation.from_quat(q[inside], scalar_first=True)
        fit = Rotation.from_quat(fitted / np.linalg.norm(fitted, axis=1, keepdims=True),
                                 scalar_first=True)
        angle = (truth.inv() * fit).magnitude().max()
        assert angle < ch.THD_ANGLE_DEFAULT
        assert segment.max_errors["pointing_rad"] == pytest.approx(angle, rel=1e-5, abs=1e-12)


def fitted_body_rate(segment, t):
    """Rate of the fit from its derivative (chebder): ``omega = 2 vec(q^-1 dq/dt)``, with
    ``q^-1 = conj(q) / |q|^2`` (the fitted q is not unit)."""
    tau = chebyshev_time(t, segment)
    fitted = npcheb.chebval(tau, segment.coefficients.T).T
    derivative = npcheb.chebval(tau, npcheb.chebder(segment.coefficients.T)).T * (
        2.0 / (segment.end - segment.start))
    conj = fitted * [1.0, -1.0, -1.0, -1.0]
    return 2.0 * qmul(conj, derivative)[:, 1:] / np.sum(fitted**2, axis=1, keepdims=True)


def test_guidance_rate_error_from_chebder_below_threshold(guid, guid_segments):
    """The fit's derivative rate against the analytic body rate.  The seed's rate error compares
    the finite-difference rates of each sample step, i.e. rates at the step midpoints: there it
    is a bound (the midpoint derivative and the step-mean rate differ by dt^2/24 of the error's
    second derivative, below 1 % here; 2 % allowed).  At the samples themselves, the segment ends
    lie outside the midpoints and the derivative error grows there: on this profile it stays
    below thd_rate too (1.4e-6 rad/s), which is not guaranteed in general (see the module)."""
    t, _, rate, _ = guid
    for segment in guid_segments:
        inside = in_segment(t, segment)
        midpoints = t[inside][:-1] + 0.5
        _, omega_true, _ = guidance(midpoints)
        error = np.linalg.norm(fitted_body_rate(segment, midpoints) - omega_true, axis=1).max()
        assert error < 1.02 * ch.THD_RATE_DEFAULT
        assert error == pytest.approx(segment.max_errors["rate_rad_s"], rel=0.05)
        assert segment.max_errors["rate_rad_s"] < ch.THD_RATE_DEFAULT
        at_samples = np.linalg.norm(fitted_body_rate(segment, t[inside]) - rate[inside], axis=1)
        assert at_samples.max() < ch.THD_RATE_DEFAULT


def test_guidance_accel_flag_follows_the_analytic_acceleration(guid, guid_segments):
    """The seed's second difference over the samples k, k+1, k+2 of a segment is the
    acceleration at k+1: its maximum is over the interior samples."""
    t, _, _, accel = guid
    flags = set()
    for segment in guid_segments:
        inside = in_segment(t, segment)
        acc_max = np.linalg.norm(accel[inside][1:-1], axis=1).max()
        assert segment.acc_max == pytest.approx(acc_max, abs=1e-3 * ch.ACC_LIMIT_DEFAULT)
        if abs(acc_max - ch.ACC_LIMIT_DEFAULT) > 0.02 * ch.ACC_LIMIT_DEFAULT:
            assert segment.accel_flag == (acc_max >= ch.ACC_LIMIT_DEFAULT)
        flags.add(segment.accel_flag)
    assert flags == {True, False}  # ramps above 3e-5 rad/s^2, constant-rate parts at 0


def test_guidance_segments_tile_and_are_representable(guid, guid_segments):
    t = guid[0]
    assert len(guid_segments) > 3
    assert guid_segments[0].start == t[0] and guid_segments[-1].end == t[-1]
    for before, after in zip(guid_segments, guid_segments[1:]):
        assert before.end == after.start
    for segment in guid_segments:
        assert segment.coefficients.shape == (4, segment.degree + 1)
        assert np.array_equal(mil1750a.fvalue1750(segment.coefficients), segment.coefficients)
        assert 1 <= segment.degree <= 7


def test_constant_attitude_takes_degree_1():
    t = np.arange(0.0, 600.0, 2.0)
    q = np.tile(Q_INITIAL, (t.size, 1))
    (segment,) = ch.fit_segments(t, q, "guidance")
    assert segment.degree == 1
    assert segment.accel_flag is False and segment.acc_max == pytest.approx(0.0, abs=1e-12)
    assert segment.max_errors["pointing_rad"] < 1e-6 and segment.max_errors["rate_rad_s"] < 1e-9


def test_deceleration_raises_the_accel_flag():
    """Seed slip §5.2.4.8 (line 1616): MAX of the signed components misses a deceleration (all
    its components are <= 0); the norm does not."""
    t = np.arange(0.0, 101.0)
    rate = 1e-2 - 1e-4 * t  # decelerating at 1e-4 rad/s^2 about +x
    angle = 1e-2 * t - 0.5e-4 * t**2
    q = about([1.0, 0.0, 0.0], angle)
    (segment,) = ch.fit_segments(t, q, "guidance")
    assert rate.min() >= 0 and segment.acc_max == pytest.approx(1e-4, rel=1e-6)
    assert segment.accel_flag is True
    profile = ch.Profile(t, q, "guidance")
    rates = profile.rates_t  # (2/dt) vec(Q_k^-1 Q_k+1)
    printed = ((rates[:, 1:] - rates[:, :-1]) / 1.0).max()  # the seed's signed MAX
    assert printed < ch.ACC_LIMIT_DEFAULT


def test_rate_step_cannot_be_halved_below_max_order_samples():
    t = np.arange(0.0, 1201.0)
    q = about([1.0, 0.0, 0.0], np.where(t < 500, 0.0, 1e-2 * (t - 500)))
    with _raises_exactly(
            "dichotomy has failed: the span [496, 506] s (11 samples) does not meet the thresholds "
            "(rate error 0.0022 rad/s >= thd_rate = 1.75e-06 rad/s at degree 7) and cannot be "
            "halved into segments of at least max_order + 1 = 8 samples: the profile is not smooth "
            "at this sampling there (a step in rate or acceleration?); split the initial profile "
            "or release the thresholds, or sample the profile more densely"):
        ch.fit_segments(t, q, "guidance")


# ---------------------------------------------------------------- the seed's procedures

def seed_dichotomy(profile, span, constraints, max_order=7):
    """§5.2.4.5 as printed (depth first), with both halves holding their boundary sample."""
    leaves = []

    def split(segment):
        n1 = segment.n_intervals // 2
        for half in (ch.Span(segment.first, segment.first + n1),
                     ch.Span(segment.first + n1, segment.last)):
            if ch.segment_test(profile, half, max_order, constraints):
                leaves.append(half)
            else:
                split(half)

    split(span)
    return leaves


@pytest.mark.parametrize("case", CASES)
def test_dichotomy_gives_the_seed_depth_first_pieces(ephem, case):
    t, x = ephem
    thd_earth, thd_sun = EPHEM_THRESHOLDS[case]
    profile = ch.Profile(t, x, "ephemeris")
    constraints = ch.Constraints(thd_earth=thd_earth, thd_sun=thd_sun)
    leaves = ch.segment_dichotomy(profile, profile.span, 1000, 7, constraints)
    assert leaves == seed_dichotomy(profile, profile.span, constraints)
    assert leaves[0].first == 0 and leaves[-1].last == t.size - 1
    assert all(a.last == b.first for a, b in zip(leaves, leaves[1:]))  # t_1 in both halves
    final = ch.segment_reassembly(profile, leaves, 7, constraints)
    segments = ch.fit_segments(t, x, "ephemeris", thd_earth=thd_earth, thd_sun=thd_sun)
    assert [(t[s.first], t[s.last]) for s in final] == [(s.start, s.end) for s in segments]
    assert len(final) <= len(leaves)
    if case == "merging":
        assert len(final) < len(leaves)
    order = ch.segment_order(profile, final[0], 7, constraints)
    assert (order.start, order.end, order.degree) == (segments[0].start, segments[0].end,
                                                      segments[0].degree)
    # Same fit; tested alone or with other segments of its length, the float64 sums may round
    # differently, which moves a coefficient by at most one 1750A step or ~1e-16 of the largest.
    scale = np.abs(segments[0].coefficients).max(axis=1, keepdims=True)
    assert np.all(np.abs(order.coefficients - segments[0].coefficients)
                  <= 2.0**-22 * np.abs(segments[0].coefficients) + 1e-14 * scale)


def seed_reassembly(segments_list, test, printed_step3=False):
    """§5.2.4.6 as printed (1-based indices); Step 3 on nb_segments_list, or as printed on
    nb_segments."""
    nb_segments_list = len(segments_list)
    final, nb_segments = [], 0
    i, k = 1, 1

    def concat(first, last):
        return ch.Span(segments_list[first - 1].first, segments_list[last - 1].last)

    while i < nb_segments_list:
        current_segment = concat(i, i + k)
        if test(current_segment):
            if i + k >= nb_segments_list:
                final.append(current_segment)
                nb_segments += 1
                i = nb_segments_list + 1
            else:
                k = k + 1
        else:
            final.append(concat(i, i + k - 1))
            nb_segments += 1
            i = i + k
            k = 1
    if i == (nb_segments if printed_step3 else nb_segments_list):
        final.append(segments_list[nb_segments_list - 1])
    return final


def test_reassembly_is_the_seed_index_loop(monkeypatch):
    """Random chronological pieces and a test that passes spans up to a length: segment_reassembly
    equals the seed's loop with Step 3 on nb_segments_list; the printed Step 3 (i = nb_segments)
    loses the last piece when it is left alone (seed slip, line 1536)."""
    rng = np.random.default_rng(7)

    def fake_tests(profile, spans, degrees, constraints):
        return [[ch._TestResult(s.last - s.first <= limit, None, {})] * len(degrees) for s in spans]

    monkeypatch.setattr(ch, "_tests", fake_tests)
    profile = ch.Profile(np.arange(2001.0), np.tile([1.0, 0.0, 0.0, 0.0], (2001, 1)), "guidance")
    dropped = 0
    for _ in range(200):
        inner = rng.choice(np.arange(10, 1990, 10), rng.integers(1, 12))
        cuts = np.unique(np.concatenate([[0, 2000], inner]))
        pieces = [ch.Span(int(a), int(b)) for a, b in zip(cuts, cuts[1:])]
        limit = int(rng.integers(20, 1200))
        expected = seed_reassembly(pieces, lambda s: s.last - s.first <= limit)
        result = ch.segment_reassembly(profile, pieces, 7, ch.Constraints())
        assert result == expected
        assert result[0].first == 0 and result[-1].last == 2000
        assert all(a.last == b.first for a, b in zip(result, result[1:]))
        printed = seed_reassembly(pieces, lambda s: s.last - s.first <= limit, printed_step3=True)
        dropped += printed[-1].last != 2000
    assert dropped > 0


def test_nb_max_counts_the_iterations(ephem):
    """8 pieces take 7 iterations: nb_max = 7 succeeds; nb_max = 6 fails (the seed's printed
    '>= nb_max' would need nb_max = 8: seed slip, line 1430)."""
    t, x = ephem
    profile = ch.Profile(t, x, "ephemeris")
    leaves = ch.segment_dichotomy(profile, profile.span, 1000, 7, ch.Constraints())
    assert len(leaves) == 8
    assert len(ch.fit_segments(t, x, "ephemeris", nb_max=7)) == 8
    with pytest.raises(AlgorithmInputError, match=re.escape(
            "dichotomy has failed: the span [7884000, 15768000] s (1096 samples) did not converge "
            "within nb_max = 6 dichotomy iterations (Earth direction error ") + r"[0-9.e-]+" +
            re.escape(" rad >= thd_earth = 0.000175 rad at degree 7): split the initial profile "
                      "or release the thresholds, or increase nb_max (seed 000 §5.2.4.2)") + "$"):
        ch.fit_segments(t, x, "ephemeris", nb_max=6)


def test_nb_max_zero_names_the_whole_profile(ephem):
    t, x = ephem
    with _raises_exactly(
            "dichotomy has failed: the span [0, 63072000] s (8761 samples) did not converge within "
            "nb_max = 0 dichotomy iterations (Earth direction error 1.91 rad >= thd_earth = "
            "0.000175 rad at degree 7): split the initial profile or release the thresholds, or "
            "increase nb_max (seed 000 §5.2.4.2)"):
        ch.fit_segments(t, x, "ephemeris", nb_max=0)


def test_progress_rises_to_the_total(ephem):
    t, x = ephem
    calls = []
    ch.fit_segments(t, x, "ephemeris", progress=lambda done, total: calls.append((done, total)))
    total = t[-1] - t[0]
    assert calls[0] == (0.0, total) and calls[-1] == (total, total)
    done = [d for d, _ in calls]
    assert done == sorted(done) and len(calls) > 3
    assert {tot for _, tot in calls} == {total}


def test_fvalue1750_is_the_codec_function():
    assert ch.fvalue1750 is mil1750a.fvalue1750


def test_fast_truncation_equals_fvalue1750():
    rng = np.random.default_rng(3)
    values = np.concatenate([
        rng.normal(size=500) * 10.0 ** rng.uniform(-12, 9, 500),
        [0.0, 1.0, -1.0, 0.5, -0.5, 2.0**20, -(2.0**20), 2.0**-20, -(2.0**-20), 3.0, -3.0],
        np.nextafter(2.0 ** np.arange(-30, 30), 0), -np.nextafter(2.0 ** np.arange(-30, 30), 0),
    ])
    assert np.array_equal(_chebyshev_errors._truncate1750(values), mil1750a.fvalue1750(values))
    tiny = np.array([1.0, 2.0**-125, -(2.0**-129), 0.0])  # near underflow: fvalue1750 decides
    assert np.array_equal(_chebyshev_errors._truncate1750(tiny), mil1750a.fvalue1750(tiny))
    with pytest.raises(AlgorithmInputError):
        _chebyshev_errors._truncate1750(np.array([1.0, np.nan]))


# ---------------------------------------------------------------- bad input

T8 = np.arange(8.0) * 60.0
X8 = np.tile([1e7, 2e7, 3e6, 1e8, 5e7, 1e6], (8, 1))
Q8 = np.tile([1.0, 0.0, 0.0, 0.0], (8, 1))


def _with(array, index, value):
    out = np.array(array, dtype=float)
    out[index] = value
    return out


@pytest.mark.parametrize("times, values, kind, kwargs, message", [
    (T8[:5], X8[:5], "ephemeris", {},
     "times: expected at least 8 samples, got 5 (a degree 7 fit needs 8: provide a longer profile "
     "or lower max_order)"),
    (_with(T8, 3, 100.0), X8, "ephemeris", {},
     "times: expected strictly increasing times, got times[3] = 100 s after times[2] = 120 s "
     "(sort the profile and remove duplicated samples)"),
    (_with(T8, 3, 170.0), X8, "ephemeris", {},
     "times: expected a uniform step dt (seed 000 §5.2.2: a profile by steps of dt), got "
     "times[3] - times[2] = 50 s for a mean step of 60 s (2 irregular steps; resample the profile "
     "on a uniform grid)"),
    (_with(T8, 2, np.nan), X8, "ephemeris", {},
     "times: expected finite times, got nan at index 2 (1 non-finite)"),
    (T8.reshape(2, 4), X8, "ephemeris", {}, "times: expected shape (N,) in s, got shape (2, 4)"),
    (T8, X8[:, :3], "ephemeris", {},
     "values: expected shape (8, 6) for kind 'ephemeris' (Earth->S/C then Sun->S/C positions, km; "
     "one row per time), got (8, 3)"),
    (T8, X8, "guidance", {},
     "values: expected shape (8, 4) for kind 'guidance' (attitude quaternions, scalar first; one "
     "row per time), got (8, 6)"),
    (T8, _with(X8, (4, 1), np.inf), "ephemeris", {},
     "values: expected finite numbers, got inf at row 4, column 1 (1 rows affected; fill the gaps "
     "in the profile)"),
    (T8, _with(X8, (2, slice(0, 3)), 0.0), "ephemeris", {},
     "values: the Earth->S/C position is the zero vector at row 2: its direction is undefined "
     "(check the ephemerides source)"),
    (T8, _with(Q8, (3, 0), 1.01), "guidance", {},
     "values: expected unit quaternions (|q| = 1 within 1e-06), got |q| = 1.01 at row 3 (1 rows; "
     "normalise them: q / numpy.linalg.norm(q, axis=1, keepdims=True))"),
    (T8, _with(Q8, (slice(5, None), 0), -1.0), "guidance", {},
     "values: quaternion sign jump between rows 4 and 5 (q_4 . q_5 < 0): q and -q are the same "
     "attitude but a polynomial cannot follow the jump; negate the rows from 5 on so that "
     "consecutive quaternions have a positive dot product"),
    (T8, X8, "attitude", {}, "kind: expected 'ephemeris' or 'guidance', got 'attitude'"),
    (T8, X8, "ephemeris", {"max_order": 8},
     "max_order: expected an integer in [1, 7] (flight software limit 7), got 8"),
    (T8, X8, "ephemeris", {"max_order": 0},
     "max_order: expected an integer in [1, 7] (flight software limit 7), got 0"),
    (T8, X8, "ephemeris", {"max_order": 6.5},
     "max_order: expected an integer in [1, 7] (flight software limit 7), got 6.5"),
    (T8, X8, "ephemeris", {"nb_max": -1},
     "nb_max: expected a non-negative integer (most dichotomy iterations), got -1"),
    (T8, X8, "ephemeris", {"thd_earth": -1e-4},
     "thd_earth: expected a positive finite number (rad), got -0.0001"),
    (T8, X8, "ephemeris", {"thd_rate": float("nan")},
     "thd_rate: expected a positive finite number (rad/s), got nan"),
    (T8, X8, "ephemeris", {"acc_limit": "3e-5"},
     "acc_limit: expected a positive finite number (rad/s^2), got '3e-5'"),
    (T8, X8, "ephemeris", {"progress": "bar"},
     "progress: expected a callable(done_seconds, total_seconds) or None, got str"),
])
def test_bad_input_is_named(times, values, kind, kwargs, message):
    with _raises_exactly(message):
        ch.fit_segments(times, values, kind, **kwargs)


def test_too_short_for_a_lower_max_order_is_accepted():
    segments = ch.fit_segments(T8[:5], X8[:5], "ephemeris", max_order=4)
    assert len(segments) == 1 and segments[0].degree == 1  # a constant is a degree-1 fit


@pytest.mark.parametrize("seed", range(6))
def test_random_smooth_attitudes_meet_the_thresholds(seed):
    """Seeded random profiles: two rotations composed, q = exp(a θ_a(t)) ⊗ exp(b θ_b(t)), with
    random axes and random smooth angles (a few sines); every segment is checked with scipy."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 900.0, float(rng.choice([0.5, 1.0, 2.0])))
    angles = []
    for _ in range(2):
        amplitude, period = rng.uniform(0.05, 0.5, 3), rng.uniform(300, 3000, 3)
        phase = rng.uniform(0, 6, 3)
        angles.append((amplitude * np.sin(2 * np.pi * t[:, None] / period + phase)).sum(axis=1))
    # |θ_a| + |θ_b| <= 3 rad < pi: the composed rotation keeps q0 > 0, no sign jump
    q = qmul(about(rng.normal(size=3), angles[0]), about(rng.normal(size=3), angles[1]))
    assert q[:, 0].min() > 0
    segments = ch.fit_segments(t, q, "guidance")
    assert segments[0].start == t[0] and segments[-1].end == t[-1]
    assert all(a.end == b.start for a, b in zip(segments, segments[1:]))
    for segment in segments:
        inside = in_segment(t, segment)
        fitted = ch.evaluate_segment(segment, t[inside])
        angle = (Rotation.from_quat(q[inside], scalar_first=True).inv()
                 * Rotation.from_quat(fitted / np.linalg.norm(fitted, axis=1, keepdims=True),
                                      scalar_first=True)).magnitude().max()
        assert angle < ch.THD_ANGLE_DEFAULT
        assert ch.segment_errors(segment, t[inside], q[inside], "guidance")["rate_rad_s"] < \
            ch.THD_RATE_DEFAULT
        assert np.array_equal(mil1750a.fvalue1750(segment.coefficients), segment.coefficients)
