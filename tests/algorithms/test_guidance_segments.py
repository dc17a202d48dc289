"""algorithms/guidance_segments.py: TC tables from segments, commanded attitude and rate."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import guidance_segments as guidance
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.mil1750a import fvalue1750
from fcp.algorithms.quaternion import from_axis_angle, qmul

AXIS = np.array([0.2, -0.5, 0.84]) / np.linalg.norm([0.2, -0.5, 0.84])
RATE = math.radians(0.05)  # rad/s


def _constant_rate_profile(seconds=600, q0=(1.0, 0.0, 0.0, 0.0)):
    t = np.arange(seconds + 1.0)
    q = qmul(np.asarray(q0), from_axis_angle(np.tile(AXIS, (t.size, 1)), RATE * t))
    return t, q, np.tile(RATE * AXIS, (t.size, 1))


def test_tables_are_padded_1750a_and_contiguous():
    t, q, rates = _constant_rate_profile()
    g = guidance.guidance_segments(t, q, 5000.0, 4000.0, rates=rates)
    assert g.count == len(g.segments) and g.start[0] == 5000.0 and g.end[-1] == 5600.0
    assert np.array_equal(g.end[:-1], g.start[1:])
    assert np.all(g.tc_date == 4000.0)
    for table in (g.coeff_q0, g.coeff_q1, g.coeff_q2, g.coeff_q3):
        assert table.shape == (g.count, 8)
        assert np.array_equal(fvalue1750(table), table)
        for row, degree in zip(table, g.degree):
            assert np.all(row[int(degree) + 1:] == 0.0)
    assert g.max_pointing_error <= math.radians(0.01) and g.end_error <= math.radians(0.01)


def test_commanded_rate_of_a_constant_rate_rotation():
    t, q, rates = _constant_rate_profile()
    g = guidance.guidance_segments(t, q, 0.0, 0.0, rates=rates)
    assert g.max_derivative_rate_error < math.radians(1e-4) / 10
    assert np.allclose(guidance.commanded_rate(g.segments, [10.0, 300.5]), RATE * AXIS, atol=1e-8)


def test_sign_flips_are_removed_before_the_fit():
    t, q, _ = _constant_rate_profile()
    flipped = q.copy()
    flipped[3::7] *= -1.0  # the first sample keeps its sign: the others follow it
    assert np.allclose(guidance.continuous_quaternions(flipped), q)
    g = guidance.guidance_segments(t, flipped, 0.0, 0.0)
    assert g.max_pointing_error <= math.radians(0.01)


def test_a_slew_ending_between_grid_points_holds_its_final_attitude():
    t, q, _ = _constant_rate_profile(100)
    t = t.astype(float)
    t[-1] = 99.4  # t_S between grid points, as a slew profile ends
    g = guidance.guidance_segments(t, q, 0.0, 0.0)
    assert g.end[-1] == 100.0 and g.end_error <= math.radians(0.01)


def test_rates_of_the_wrong_shape():
    t, q, _ = _constant_rate_profile(60)
    with pytest.raises(AlgorithmInputError) as info:
        guidance.guidance_segments(t, q, 0.0, 0.0, rates=np.zeros((3, 3)))
    assert str(info.value) == "rates: expected shape (61, 3) like the profile, got (3, 3)"
