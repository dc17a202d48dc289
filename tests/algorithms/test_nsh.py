"""algorithms/nsh.py (RO-MMT-TN-2180 §7): SA re-orientation step, dead-band admissibility, plan."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import nsh
from fcp.algorithms.errors import AlgorithmInputError

DEG = math.radians(1.0)


@pytest.mark.parametrize("half_width_deg, seed_deg, printed", [(5.0, 16.0, 15.86), (1.0, 27.0, 27.17)])
def test_reorientation_step_of_the_seed(half_width_deg, seed_deg, printed):
    step = math.degrees(nsh.reorientation_step(math.radians(2 * half_width_deg)))
    assert round(step, 2) == printed  # the 15.86 / 27.17 deg
    assert round(step) == seed_deg  # the seed's "~16 deg" / "~27 deg" (§7.2.2)


def test_dead_band_admissibility():
    limit = nsh.dead_band_admissibility(math.radians(10.0))
    assert limit.admissible and limit.recommended
    assert math.degrees(limit.limit_width) / 2 == pytest.approx(10.6066, abs=1e-4)  # "~ +-10 deg" (§7.2.1)
    assert math.degrees(limit.max_excursion) == pytest.approx(5 * math.sqrt(2))
    assert limit.margin == pytest.approx(nsh.G4_MAX_RAD - limit.max_excursion)
    wide = nsh.dead_band_admissibility(math.radians(16.0))
    assert wide.admissible and not wide.recommended
    assert not nsh.dead_band_admissibility(math.radians(21.3)).admissible


def _check_timeline(plan, times, ssce):
    """The SA angle the plan holds at every sample keeps the Sun within the allowed window."""
    theta = np.full(times.size, plan.initial_sa_angle)
    for date, target in zip(plan.times, plan.sa_angles):
        theta[times > date] = target
    assert np.all(np.abs(ssce - theta) <= plan.half_window + 1e-9)


def test_linear_drift_plan():
    times = np.arange(0.0, 200.0 * 86400.0, 86400.0 / 4)
    ssce = np.radians(5.0) + np.radians(0.5) * times / 86400.0  # 5 deg -> 105 deg
    width = math.radians(2.0)
    plan = nsh.sa_reorientation_plan(times, ssce, width)
    a = nsh.G4_MAX_RAD - math.sqrt(2) * width / 2
    assert plan.initial_sa_angle == pytest.approx(ssce[0] + a)
    expected = math.floor((ssce[-1] - (ssce[0] + 2 * a)) / (2 * a)) + 1
    assert plan.count == expected
    assert np.allclose(np.diff(plan.sa_angles), nsh.reorientation_step(width))
    assert np.allclose(plan.ssce, plan.sa_angles - a)  # SSCE = theta_f - sqrt(2) dtheta / 2 + theta_G4max
    # the date at which the drift reaches each edge, from the analytic drift
    assert np.allclose(plan.times, (plan.ssce - ssce[0]) / np.radians(0.5) * 86400.0, atol=1e-3)
    _check_timeline(plan, times, ssce)
    assert plan.table.splitlines()[0].startswith("NSH entry: 0 s (day 0.0), SSCE 5.00 deg, SA angle")


def test_oscillating_ssce_and_south_side():
    times = np.linspace(0.0, 400 * 86400.0, 2001)
    ssce = np.radians(60.0) + np.radians(40.0) * np.sin(2 * math.pi * times / (300 * 86400.0))
    plan = nsh.sa_reorientation_plan(times, ssce, math.radians(10.0), y_axis_north=False, start_utc="2007-01-01T00:00:00Z")
    _check_timeline(plan, times, ssce)
    assert plan.count >= 4 and np.allclose(plan.sadm_angles, -plan.sa_angles)
    assert "re-orientation 1: 2007-" in plan.table


def test_ssce_angles_from_positions():
    e = np.array([[1.0, 0, 0], [1.0, 0, 0]]) * 1e8
    s = np.array([[1.0, 1.0, 0], [-1.0, 0, 0]]) * 2e8
    assert np.allclose(np.degrees(nsh.ssce_angles(e, s)), [45.0, 180.0])


def test_bad_inputs_messages():
    times = np.arange(10.0)
    with pytest.raises(AlgorithmInputError, match=r"^dead_band_width: expected a width below sqrt\(2\) x theta_G4max = 21.21 deg"):
        nsh.sa_reorientation_plan(times, np.zeros(10), math.radians(22.0))
    with pytest.raises(AlgorithmInputError, match=r"^ssce: the angle changes by 30.00 deg between 4 s and 5 s"):
        nsh.sa_reorientation_plan(times, np.radians([0, 0, 0, 0, 0, 30, 30, 30, 30, 30]), math.radians(2.0))
    with pytest.raises(AlgorithmInputError, match=r"^initial_sa_angle: 40.00 deg leaves the Sun 40.00 deg"):
        nsh.sa_reorientation_plan(times, np.zeros(10), math.radians(2.0), initial_sa_angle=math.radians(40.0))


def test_sa_angle_series_is_the_timeline():
    times = np.arange(0.0, 100.0)
    ssce = np.radians(np.linspace(10.0, 80.0, 100))
    plan = nsh.sa_reorientation_plan(times, ssce, math.radians(2.0))
    _check_timeline(plan, times, ssce)
    assert np.all(np.abs(ssce - plan.sa_angle_series) <= plan.half_window + 1e-9)


def test_lookahead_needs_no_more_reorientations_than_the_seed_rule():
    times = np.linspace(0.0, 400 * 86400.0, 1601)
    ssce = np.radians(20.0) + np.radians(9.0) * np.sin(2 * math.pi * times / (150 * 86400.0)) + np.radians(0.05) * times / 86400.0
    width = math.radians(10.0)
    seed = nsh.sa_reorientation_plan(times, ssce, width)
    ahead = nsh.sa_reorientation_plan(times, ssce, width, strategy="lookahead")
    _check_timeline(ahead, times, ssce)
    assert ahead.count < seed.count
