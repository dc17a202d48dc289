"""Galileo FOC solar array deployment monitoring (Lopez Merida et al. §2) and SAM monitoring (§3)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import deployment as dp
from fcp.algorithms import leop_simulator as sim
from fcp.algorithms.errors import AlgorithmInputError

DEG = math.pi / 180.0
# representative inertias (kg.m^2): the arrays along +-Y add to Ixx and Izz
STOWED = np.array([[430.0, 2.0, -3.0], [2.0, 380.0, 1.5], [-3.0, 1.5, 320.0]])
ONE = np.array([[640.0, 6.0, -3.0], [6.0, 385.0, 1.5], [-3.0, 1.5, 530.0]])
BOTH = np.array([[850.0, 2.0, -3.0], [2.0, 390.0, 1.5], [-3.0, 1.5, 740.0]])
RATE0 = np.array([2.5, -2.0, 1.8]) * DEG  # below the 6 deg/s deployment threshold


def test_eq6_order_of_the_estimators():
    est = dp.angular_momentum_estimators(np.random.default_rng(1).normal(0, 0.05, (50, 3)), STOWED, ONE, BOTH)
    assert np.all(est[:, 0] < est[:, 1]) and np.all(est[:, 1] < est[:, 2])


def test_eq5_about_a_main_axis():
    i_bef, i_aft = np.diag([430.0, 380.0, 320.0]), np.diag([850.0, 390.0, 740.0])
    w = np.array([0.0, 0.0, 3.0 * DEG])
    after = dp.predicted_rate_after_deployment(w, i_bef, i_aft)
    np.testing.assert_allclose(after, [0.0, 0.0, 320.0 * 3.0 * DEG / 740.0], atol=1e-15)


@pytest.mark.slow
def test_simulator_conserves_momentum_and_follows_eq5():
    tm = sim.simulate_deployment_tm(RATE0, STOWED, ONE, BOTH, t_first=100.0, t_second=100.0, noise=0.0, duration=400.0)
    rates = np.column_stack([tm["rate_x"], tm["rate_y"], tm["rate_z"]])
    h_before = np.linalg.norm(STOWED @ rates[0])
    h_after = np.linalg.norm(BOTH @ rates[-1])
    assert h_after == pytest.approx(h_before, rel=1e-7)
    # |w| after matches the matrix form of Eq. 5 up to the body rotation (magnitude of L conserved)
    predicted = dp.predicted_rate_after_deployment(RATE0, STOWED, BOTH)
    assert np.linalg.norm(BOTH @ predicted) == pytest.approx(h_before, rel=1e-12)


@pytest.mark.slow
def test_one_wing_stowed_signature_recovered_from_simulated_tm():
    """Lopez Merida et al. §2.2: with one wing stowed, L_est,1-deploy after the deployment matches
    L_est,stowed before it, and L_est,deploy does not."""
    tm = sim.simulate_deployment_tm(RATE0, STOWED, ONE, BOTH, t_first=200.0, t_second=-1.0, seed=3)
    rates = np.column_stack([tm["rate_x"], tm["rate_y"], tm["rate_z"]])
    result = dp.deployment_status(rates, STOWED, ONE, BOTH, reference_samples=300)
    assert result.final_status_name == "one_wing"
    assert np.all(result.status[:300] == 0)
    after = result.estimators[-100:]
    assert np.all(np.abs(after[:, 1] / result.reference - 1) < 0.02)
    assert np.all(after[:, 2] / result.reference - 1 > 0.05)


@pytest.mark.slow
def test_both_wings_deployed_recovered_from_simulated_tm():
    tm = sim.simulate_deployment_tm(RATE0, STOWED, ONE, BOTH, t_first=200.0, t_second=230.0, seed=4)
    rates = np.column_stack([tm["rate_x"], tm["rate_y"], tm["rate_z"]])
    result = dp.deployment_status(rates, STOWED, ONE, BOTH, reference_samples=300)
    assert result.final_status_name == "both"


@pytest.mark.slow
def test_thruster_torque_gives_inconsistent():
    tm = sim.simulate_deployment_tm(RATE0, STOWED, ONE, BOTH, t_first=200.0, t_second=230.0, seed=4)
    rates = np.column_stack([tm["rate_x"], tm["rate_y"], tm["rate_z"]])
    rates[-200:] *= 0.3  # rate damping by thrusters: L no longer conserved
    assert dp.deployment_status(rates, STOWED, ONE, BOTH, reference_samples=300).final_status_name == "inconsistent"


def test_rate_window_too_short_is_refused():
    with pytest.raises(AlgorithmInputError) as exc:
        dp.deployment_status(np.zeros((5, 3)) + 0.01, STOWED, ONE, BOTH, reference_samples=10)
    assert str(exc.value) == ("rates: expected at least 11 samples for the estimator, got 5 "
                              "(record a longer rate window)")


def test_recovery_slews_reproduce_seed_004():
    """Lopez Merida et al. §2.3: three 10 deg slews for S/C 262 (stowed -Y), 10, 10, 5 deg for 261 (+Y)."""
    sun = np.array([0.0, 0.0, -1.0])  # SAM: -Z to the Sun
    s262 = dp.recovery_slews(sun, -1, 30 * DEG, 10 * DEG)
    np.testing.assert_allclose(np.degrees(np.abs(s262.angles)), [10, 10, 10])
    assert -s262.sun_after[1] == pytest.approx(math.sin(30 * DEG))  # Sun on the -Y face
    s261 = dp.recovery_slews(sun, +1, 25 * DEG, 10 * DEG)
    np.testing.assert_allclose(np.degrees(np.abs(s261.angles)), [10, 10, 5])
    assert s261.sun_after[1] == pytest.approx(math.sin(25 * DEG))


def test_sam_monitoring_thresholds():
    n = 3000
    t = np.arange(n)
    spin = -0.4 * DEG
    dev = (5 + 3 * np.sin(t / 300.0)) * DEG  # Sun deviation from -Z oscillating 2..8 deg
    sun = np.column_stack([np.sin(dev) * np.cos(t / 50), np.sin(dev) * np.sin(t / 50), -np.cos(dev)])
    rates = np.column_stack([np.zeros(n), np.zeros(n), spin * (1 + 0.1 * np.sin(t / 100.0))])
    result = dp.sam_monitoring(rates, sun, spin)
    assert result.max_sun_deviation == pytest.approx(8 * DEG, abs=0.01 * DEG)
    assert result.mean_sun_deviation < 25 * DEG
    assert result.z_rate_deviation == pytest.approx(0.1, abs=1e-3)
    assert result.max_rate == pytest.approx(0.44 * DEG, abs=0.001 * DEG)


def test_consumption_trend_reproduces_seed_004_averages():
    """Lopez Merida et al. §3: 367 g in ~67 days (5.5 g/day) for 261, 656 g in ~144 days (4.6 g/day) for 262."""
    for grams, days, rate in ((367.0, 67.0, 5.5), (656.0, 144.0, 4.6)):
        t = np.linspace(0.0, days * 86400.0, 40)
        m = 30.0 - grams / 1000.0 * t / t[-1] + np.random.default_rng(2).normal(0, 0.002, 40)
        trend = dp.consumption_trend(t, m)
        assert trend.rate_g_per_day == pytest.approx(rate, abs=0.15)
        assert trend.mean_rate_g_per_day == pytest.approx(rate, abs=0.15)
