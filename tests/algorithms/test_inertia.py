"""Inertia calibration (RO-MMT-TN-2180 §13): the estimator, its convention, the slew simulator, the round
trip at the reference noise levels, the trends of Table 13.4-2 and the degenerate inputs."""
from __future__ import annotations

import numpy as np
import pytest

from fcp.algorithms import inertia_simulator as sim
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.gyro_simulator import REF13_GYRO, SEED_REF4_GYRO, GyroModel
from fcp.algorithms.inertia import (estimate_inertia, inertia_errors, j_to_matrix, momentum_equations,
                                    omega_matrix)
from fcp.algorithms.quaternion import from_axis_angle, qconj, to_matrix

# spacecraft.yaml: sc.rwa.sc_to_rw (RO-MMT-TN-2180 §14.3.1), sc.slew.wheel_inertia (representative)
SC_TO_RW = np.array([[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]])
WHEEL_INERTIA = 0.108
WHEEL_SPEEDS = np.array([80.9, 102.0, 105.6])  # rad/s, FCP-AC0044's dry run
H0 = np.linalg.solve(SC_TO_RW, WHEEL_INERTIA * WHEEL_SPEEDS)
TRUE = np.array(sim.REPRESENTATIVE_TRUE_INERTIA)
# RO-MMT-TN-2180 §13.4.2: the estimate of the reference run and its error |dJ| (kg.m^2)
SEED_ESTIMATE = np.array([[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]])
SEED_ERROR = np.array([[20.9, 5.2, 3.0], [5.2, 11.9, 2.6], [3.0, 2.6, 59.8]])
# on-board matrix of the dry runs: the seed's estimate (sc.slew.sc_inertia); the controller uses it
ONBOARD = SEED_ESTIMATE
# the arrays' inertia drift over the seed's run (§13.4.2: +0.06 %, +0.002 %, +0.06 % on the
# diagonal, +1.2, +4.5, +0.7 kg.m^2 on J12, J13, J23)
SEED_DRIFT = np.array([[0.0006 * 17404.4, 1.2, 4.5], [1.2, 0.00002 * 1693.3, 0.7], [4.5, 0.7, 0.0006 * 17391.9]])

PERCENT = 1.0  # %, diagonal round-trip bound of the issue
GOAL_KGM2 = 50.0  # kg.m^2, the cross-products goal of RO-MMT-TN-2180 §13.1


def _errors(estimate, truth=TRUE):
    e = inertia_errors(estimate, truth)
    return np.abs(e.diagonal_percent), np.abs(e.cross)


# ---------------------------------------------------------------- seed numbers and conventions

def test_seed_error_percentages_of_section_13_4_2():
    # the seed's |dJ| against the real inertia (estimate minus the error, signs chosen by fcp)
    errors = inertia_errors(SEED_ESTIMATE, TRUE)
    assert np.round(np.abs(errors.diagonal_percent), 1).tolist() == [0.1, 0.7, 0.3]
    assert np.round(np.abs(errors.cross), 1).tolist() == [5.2, 3.0, 2.6]  # Table 13.4-2, run 1
    np.testing.assert_allclose(np.abs(SEED_ESTIMATE - TRUE), SEED_ERROR, atol=1e-9)


def test_omega_matrix_equivalence():
    # E2: Omega_n j == J omega_n for every sample
    rng = np.random.default_rng(1)
    j = rng.normal(size=6)
    w = rng.normal(size=(5, 3))
    np.testing.assert_allclose(omega_matrix(w) @ j, (w @ j_to_matrix(j).T).reshape(-1), atol=1e-12)


def test_momentum_equations_matrix_equivalence():
    # E1 in quaternions == R_n^T R_0 H_0 - H_n with to_matrix(q) taking S/C to inertial components
    rng = np.random.default_rng(2)
    q = np.array([from_axis_angle(a / np.linalg.norm(a), t) for a, t in zip(rng.normal(size=(6, 3)), rng.uniform(0, 3, 6))])
    h = rng.normal(size=(6, 3))
    r = to_matrix(q)
    expected = np.einsum("nji,jk,k->ni", r, r[0], h[0]) - h
    np.testing.assert_allclose(momentum_equations(q, h), expected, atol=1e-12)


def test_seed_vector_quaternion_sign_cancels():
    # §13.3.1 writes the quaternion of a vector as [0, -v]: E1 written literally with it,
    # [0, -J w_n] = Q_n~ Q_0 [0, -H_0] Q_0~ Q_n - [0, -H_n], gives the same h_n as step 3's [0, h]
    from fcp.algorithms.quaternion import qmul

    rng = np.random.default_rng(3)
    q = np.array([from_axis_angle(a / np.linalg.norm(a), t) for a, t in zip(rng.normal(size=(4, 3)), rng.uniform(0, 3, 4))])
    h = rng.normal(size=(4, 3))
    minus = lambda v: np.concatenate((np.zeros(v.shape[:-1] + (1,)), -v), axis=-1)  # noqa: E731
    rhs = qmul(qmul(qmul(qmul(qconj(q), q[0]), minus(h[0])), qconj(q[0])), q) - minus(h)
    np.testing.assert_allclose(-rhs[:, 1:], momentum_equations(q, h), atol=1e-12)
    np.testing.assert_allclose(rhs[:, 0], 0.0, atol=1e-12)


@pytest.fixture(scope="module")
def reference_truth():
    profile = sim.reference_slew_profile()
    return sim.simulate_slew(profile.times, profile.quaternions, profile.rates, TRUE, H0,
                             onboard_inertia=ONBOARD, inertia_change=SEED_DRIFT)


@pytest.fixture(scope="module")
def exact_truth():
    profile = sim.reference_slew_profile()
    return sim.simulate_slew(profile.times, profile.quaternions, profile.rates, TRUE, H0,
                             onboard_inertia=ONBOARD, sade="off")


@pytest.mark.slow
def test_simulator_conserves_the_inertial_momentum(reference_truth):
    h = reference_truth.momentum_inertial
    assert np.abs(h - h[0]).max() < 1e-9 * np.linalg.norm(h[0])
    # and the slew is the seed's: peak rates 1.5e-3, 3.5e-3, 1.5e-3 rad/s followed within 2 %
    np.testing.assert_allclose(np.abs(reference_truth.rate).max(axis=0), sim.REFERENCE_RATE_MAX, rtol=0.02)


@pytest.mark.slow
def test_round_trip_noise_free_recovers_the_inertia_exactly(exact_truth):
    # true rates, attitudes and wheel momenta, arrays fixed: E1-E3 in our quaternion convention
    # give the inertia to rounding
    t = exact_truth
    estimate = estimate_inertia(t.q, t.rate, t.h_wheels)
    np.testing.assert_allclose(estimate.inertia, TRUE, rtol=0, atol=1e-6)
    assert estimate.residual_rms.max() < 1e-9


def test_conjugate_quaternion_reading_fails_the_round_trip(exact_truth):
    # the other reading of the seed's products (q inertial -> S/C as a passive rotation, i.e. our
    # conjugate) is wrong: the estimate is off by far more than the 3 % requirement
    t = exact_truth
    estimate = estimate_inertia(qconj(t.q), t.rate, t.h_wheels)
    diagonal, _ = _errors(estimate.inertia)
    assert diagonal.max() > 10.0


def test_round_trip_at_reference_noise_levels(reference_truth):
    # ref. [13] gyro, tachometers, attitude estimation, SADE limited to level 4, the arrays'
    # inertia drift of the seed: better than 1 % on the diagonal, within the 50 kg.m^2 goal
    for seed in range(3):
        tm = sim.measure_slew(reference_truth, SC_TO_RW, WHEEL_INERTIA, sim.SlewNoise(), seed=seed)
        estimate = estimate_inertia(tm["q_est"], tm["rate"], tm["h_sc"])
        diagonal, cross = _errors(estimate.inertia)
        assert diagonal.max() < PERCENT, (seed, diagonal)
        assert cross.max() < GOAL_KGM2, (seed, cross)
        # the formal sigma is of the order of the noise-driven error, not of the bias
        assert np.all(estimate.sigma > 0) and estimate.condition_number < 10


def test_ref4_gyro_noise_biases_the_least_squares_low(reference_truth):
    # errors in the regressors (the gyro rates) bias a least squares towards zero by about
    # sigma^2 / mean(omega^2): with ref. [4]'s read-out noise (5.5e-5 rad/s on the 8 Hz rate) the
    # X and Z moments come out ~0.8 % low -- why the reference noise is ref. [13]'s
    estimates = [estimate_inertia(**_inputs(sim.measure_slew(reference_truth, SC_TO_RW, WHEEL_INERTIA,
                                                              sim.SlewNoise(gyro=SEED_REF4_GYRO), seed=s)))
                 for s in range(3)]
    mean = np.mean([inertia_errors(e.inertia, TRUE).diagonal_percent for e in estimates], axis=0)
    assert mean[0] < -0.4 and mean[2] < -0.4


def _inputs(tm):
    return {"q_est": tm["q_est"], "rate": tm["rate"], "h_rw": tm["h_sc"]}


# ---------------------------------------------------------------- Table 13.4-2 trends

SEEDS = (0, 1, 2)


def _mean_errors(truth, noise=sim.SlewNoise()):
    diag, cross = [], []
    for seed in SEEDS:
        estimate = estimate_inertia(**_inputs(sim.measure_slew(truth, SC_TO_RW, WHEEL_INERTIA, noise, seed=seed)))
        d, c = _errors(estimate.inertia, truth.inertia[0])
        diag.append(d)
        cross.append(c)
    return np.mean(diag, axis=0), np.mean(cross, axis=0)


def _truth(rate_max=sim.REFERENCE_RATE_MAX, starts=sim.REFERENCE_STARTS, sade="limited"):
    profile = sim.reference_slew_profile(rate_max=rate_max, starts=starts)
    return sim.simulate_slew(profile.times, profile.quaternions, profile.rates, TRUE, H0,
                             onboard_inertia=ONBOARD, sade=sade)


@pytest.fixture(scope="module")
def run1():
    truth = _truth()
    return truth, _mean_errors(truth)


@pytest.mark.slow
def test_trend_lower_y_rate_larger_j22_error(run1):
    # run 6: Y peak rate 1.5e-3 instead of 3.5e-3 rad/s
    _, (diag_ref, _) = run1
    diag, _ = _mean_errors(_truth(rate_max=(1.5e-3, 1.5e-3, 1.5e-3)))
    assert diag[1] > diag_ref[1]


def test_trend_noisier_gyro_configuration_larger_errors(run1):
    # run 5: a gyro configuration amplifying the noise (factor 16 on the variance, 4 on sigma)
    truth, (diag_ref, cross_ref) = run1
    noisy = sim.SlewNoise(gyro_factor=4.0)
    diag, cross = _mean_errors(truth, noisy)
    assert diag.mean() > diag_ref.mean() and cross.mean() > cross_ref.mean()
    # and the worse the noise, the worse again (ref. [4] read-out noise, same configuration)
    diag4, cross4 = _mean_errors(truth, sim.SlewNoise(gyro=SEED_REF4_GYRO, gyro_factor=4.0))
    assert diag4.mean() > diag.mean() and cross4.mean() > cross.mean()


@pytest.mark.slow
def test_trend_sade_off_better_unlimited_much_worse_on_j22(run1):
    # run 3 (SADE off) improves J22, run 4 (no speed limitation: level 4/5 oscillations about Y)
    # degrades it beyond the 3 % requirement, as in the seed (4.8 %)
    _, (diag_ref, _) = run1
    diag_off, _ = _mean_errors(_truth(sade="off"))
    diag_unlimited, _ = _mean_errors(_truth(sade="unlimited"))
    assert diag_off[1] < diag_ref[1] < diag_unlimited[1]
    assert diag_unlimited[1] > 3.0


@pytest.mark.slow
def test_trend_separated_slower_slews_larger_diagonal_errors(run1):
    # run 2: X, Y, Z slews one after the other, X and Z peak rates lowered to 1e-3 rad/s: the seed's
    # J11 and J33 errors grow (0.1 -> 0.5 %, 0.3 -> 0.6 %).  At the reference noise J33's error is
    # the bias of the arrays' unmeasured momentum (SADE at level 4), which the slew rates do not
    # change: J11 shows the trend there, both with the noise amplified (where the noise dominates).
    # The seed's larger J13, J23 errors are not reproduced: ours come from that same bias and from
    # the half-period lag of the differenced gyro rate, which separating the slews does not raise.
    truth_ref, (diag_ref, _) = run1
    separated = _truth(rate_max=(1e-3, 3.5e-3, 1e-3), starts=(0.0, 400.0, 800.0))
    diag, _ = _mean_errors(separated)
    assert diag[0] > diag_ref[0]
    noisy = sim.SlewNoise(gyro_factor=4.0)
    diag_noisy_ref, _ = _mean_errors(truth_ref, noisy)
    diag_noisy, _ = _mean_errors(separated, noisy)
    assert diag_noisy[0] > diag_noisy_ref[0] and diag_noisy[2] > diag_noisy_ref[2]


@pytest.mark.slow
def test_inertia_drift_limits_the_precision():
    # §13.4.2: the arrays' motion changes the inertia during the run; the estimate sits between
    # the initial and final matrices (ten times the seed's drift, to stand out of the noise)
    profile = sim.reference_slew_profile()
    drift = 10 * SEED_DRIFT
    truth = sim.simulate_slew(profile.times, profile.quaternions, profile.rates, TRUE, H0,
                              onboard_inertia=ONBOARD, inertia_change=drift, sade="off")
    estimate = estimate_inertia(truth.q, truth.rate, truth.h_wheels)
    ratio = np.diag(estimate.inertia - TRUE) / np.diag(drift)
    assert np.all((ratio[[0, 2]] > 0.2) & (ratio[[0, 2]] < 0.8))


# ---------------------------------------------------------------- degenerate inputs

@pytest.mark.slow
def test_slew_without_y_rate_names_the_axis():
    truth = _truth(rate_max=(1.5e-3, 0.0, 1.5e-3))
    tm = sim.measure_slew(truth, SC_TO_RW, WHEEL_INERTIA, sim.SlewNoise(), seed=0)
    with pytest.raises(AlgorithmInputError) as info:
        estimate_inertia(**_inputs(tm))
    message = str(info.value)
    assert message.startswith("rate: the slew does not excite the S/C Y axis (rms rate ")
    assert "J22 cannot be estimated" in message and "0.2 deg/s about Y" in message
    assert "X axis" not in message and "Z axis" not in message


def test_exactly_still_axis_named_too():
    w = np.zeros((20, 3))
    w[:, 0] = np.linspace(0, 1e-3, 20)
    w[:, 2] = np.linspace(0, 2e-3, 20) ** 2
    q = np.tile([1.0, 0, 0, 0], (20, 1))
    with pytest.raises(AlgorithmInputError, match=r"does not excite the S/C Y axis \(rms rate 0 rad/s, noise level 0 rad/s\)"):
        estimate_inertia(q, w, np.zeros((20, 3)))


@pytest.mark.slow
def test_rotation_about_one_fixed_axis_is_not_separable():
    profile = sim.reference_slew_profile(rate_max=(1e-3, 1e-3, 1e-3), starts=(0, 0, 0))
    truth = sim.simulate_slew(profile.times, profile.quaternions, profile.rates, TRUE, H0, sade="off")
    # the body rate along one direction only (the controller's small errors aside): true rates
    # replaced by their projection on [1, 1, 1]
    e = np.ones(3) / np.sqrt(3)
    w = np.outer(truth.rate @ e, e)
    with pytest.raises(AlgorithmInputError, match=r"the rates do not separate the six inertia terms \(condition number of Omega"):
        estimate_inertia(truth.q, w, truth.h_wheels)


def test_too_few_samples():
    with pytest.raises(AlgorithmInputError) as info:
        estimate_inertia(np.tile([1.0, 0, 0, 0], (5, 1)), np.ones((5, 3)), np.ones((5, 3)))
    assert str(info.value) == ("q_est, rate, h_rw: expected at least 10 samples (the reference at rest, then "
                               "the slew), got 5: widen the TM window to the whole slew")


def test_non_unit_quaternion(exact_truth):
    q = exact_truth.q.copy()
    q[42] *= 1.01
    with pytest.raises(AlgorithmInputError) as info:
        estimate_inertia(q, exact_truth.rate, exact_truth.h_wheels)
    assert str(info.value) == ("q_est: expected unit quaternions (|q| = 1 within 1e-06), got |q| = 1.01 at "
                               "sample 42 (1 samples): check the quaternion mnemonics and their order (scalar first)")


def test_mismatched_shapes(exact_truth):
    t = exact_truth
    with pytest.raises(AlgorithmInputError) as info:
        estimate_inertia(t.q, t.rate[:-1], t.h_wheels)
    n = t.q.shape[0]
    assert str(info.value) == (f"q_est, rate and h_rw: expected the same number of samples (one row per date), "
                               f"got {n}, {n - 1} and {n}: take the three from the same TM window")
    with pytest.raises(AlgorithmInputError, match=r"^rate: expected an N x 3 array \(S/C rates in rad/s, one row per sample\), got shape \(\d+, 4\)$"):
        estimate_inertia(t.q, t.q, t.h_wheels)


def test_nan_in_the_window(exact_truth):
    h = exact_truth.h_wheels.copy()
    h[7, 1] = np.nan
    with pytest.raises(AlgorithmInputError, match=r"^h_rw: expected finite numbers, found NaN or infinity at sample 7 \(1 samples\)"):
        estimate_inertia(exact_truth.q, exact_truth.rate, h)


def test_simulator_bad_settings():
    profile = sim.reference_slew_profile()
    with pytest.raises(AlgorithmInputError, match="sade: expected one of off, limited, unlimited, got 'auto'"):
        sim.simulate_slew(profile.times, profile.quaternions, profile.rates, TRUE, H0, sade="auto")
    with pytest.raises(AlgorithmInputError, match="inertia: expected a symmetric positive definite inertia matrix"):
        sim.simulate_slew(profile.times, profile.quaternions, profile.rates, -TRUE, H0)


@pytest.mark.slow
def test_calibration_slew_tm_channels_and_gyro_model():
    profile = sim.reference_slew_profile(dt=1.0)
    tm = sim.simulate_calibration_slew_tm(profile.times, profile.quaternions, profile.rates, 1000.0, WHEEL_SPEEDS,
                                          SC_TO_RW, WHEEL_INERTIA, t_before=5.0, t_after=5.0,
                                          gyro_lsb=REF13_GYRO.lsb_rad)
    assert tm["obt"][0] == 995.0 and tm["aocms_phase"][0] == "WDP" and tm["aocms_phase"][-1] == "GSP"
    # the rate TM is quantised to lsb * f_tm
    steps = np.unique(np.round(tm["rate_x"] / (REF13_GYRO.lsb_rad * 8.0), 6))
    np.testing.assert_allclose(steps, np.round(steps))
    assert GyroModel() == REF13_GYRO
