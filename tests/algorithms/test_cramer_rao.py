"""The Cramér–Rao bound of a damped sinusoid (algorithms/cramer_rao.py): its undamped limit, its
Jacobian, and a Monte Carlo of an efficient estimator reaching it."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import cramer_rao
from fcp.algorithms.errors import AlgorithmInputError


def test_undamped_limit_is_kay_bound():
    # Kay eq. 3.41: var(f) >= 12 f_s^2 / ((2 pi)^2 eta N (N^2 - 1)), eta = A^2 / (2 sigma^2),
    # for A cos(2 pi f n / f_s + phi) with A, f, phi unknown (asymptotic in N)
    f_s, n, a, sigma = 8.0, 800, 2e-5, 5e-6
    eta = a**2 / (2 * sigma**2)
    kay = math.sqrt(12 * f_s**2 / ((2 * math.pi) ** 2 * eta * n * (n**2 - 1)))
    for frequency in (0.31, 0.5551, 1.7):
        bound = cramer_rao.damped_sinusoid_crlb(frequency, 0.0, a, sigma, n, f_s, phase=0.4, offset=False)
        assert bound.sigma_frequency == pytest.approx(kay, rel=0.01)
        # the amplitude bound of a sinusoid with unknown phase: sigma sqrt(2 / N) (phase at the centre),
        # larger here by the phase-frequency coupling at the first sample; never smaller
        assert bound.sigma_amplitude >= sigma * math.sqrt(2 / n) * 0.99


def test_jacobian_matches_finite_differences():
    theta = np.array([0.5551, 0.0025, 5e-5, 0.7, 1e-6])  # fn, xi, A, phi, c
    n, f_s = 200, 8.0

    def mu(th):
        t = np.arange(n) / f_s
        omega = 2 * math.pi * th[0]
        return th[2] * np.exp(-th[1] * omega * t) * np.sin(omega * math.sqrt(1 - th[1] ** 2) * t + th[3]) + th[4]

    jac = cramer_rao.damped_sinusoid_jacobian(*theta[:4], n, f_s, offset=True)
    steps = np.array([1e-7, 1e-7, 1e-10, 1e-7, 1e-10])
    for k, h in enumerate(steps):
        plus, minus = theta.copy(), theta.copy()
        plus[k] += h
        minus[k] -= h
        numeric = (mu(plus) - mu(minus)) / (2 * h)
        assert np.allclose(jac[:, k], numeric, rtol=1e-5, atol=1e-6 * np.max(np.abs(numeric)))


@pytest.mark.slow
def test_monte_carlo_of_the_least_squares_fit_reaches_the_bound():
    # the nonlinear least-squares fit is the maximum-likelihood estimator under white Gaussian
    # noise, efficient at this SNR: its spread over many noise draws is the bound, within the
    # sampling error of a standard deviation over 300 draws (1/sqrt(2 x 299) = 4.1 %; 4 sigma).
    # (The FCP-AC0600 fit itself is compared with the bound by the campaign, tests/campaign/test_campaign.py.)
    from scipy.optimize import least_squares

    f_s, n, truth = 8.0, 800, np.array([0.5551, 0.0025, 5e-5, 0.3, 0.0])  # fn, xi, A, phi, c
    sigma = 1e-5
    t = np.arange(n) / f_s

    def model(th):
        omega = 2 * math.pi * th[0]
        return th[2] * np.exp(-th[1] * omega * t) * np.sin(omega * math.sqrt(1 - th[1] ** 2) * t + th[3]) + th[4]

    clean = model(truth)
    scale = np.array([1e-3, 1e-3, 1e-5, 0.1, 1e-6])  # parameters of order 1 for the solver
    rng = np.random.default_rng(20261215)
    estimates = []
    for _ in range(300):
        y = clean + rng.normal(0, sigma, n)
        fit = least_squares(lambda p: (model(p * scale) - y) / sigma, truth / scale,
                            jac=lambda p: cramer_rao.damped_sinusoid_jacobian(*(p * scale)[:4], n, f_s) * scale / sigma,
                            method="lm")
        estimates.append(fit.x * scale)
    estimates = np.array(estimates)
    bound = cramer_rao.damped_sinusoid_crlb(*truth[:3], sigma, n, f_s, phase=truth[3])
    assert np.std(estimates[:, 0], ddof=1) / bound.sigma_frequency == pytest.approx(1.0, abs=0.17)
    assert np.std(estimates[:, 1], ddof=1) / bound.sigma_damping == pytest.approx(1.0, abs=0.17)
    # and the bound is the full covariance: the frequency-damping correlation matches too
    sample = np.corrcoef(estimates[:, 0], estimates[:, 1])[0, 1]
    cov = bound.covariance
    assert sample == pytest.approx(cov[0, 1] / math.sqrt(cov[0, 0] * cov[1, 1]), abs=0.25)


def test_more_noise_or_fewer_samples_widen_the_bound():
    base = cramer_rao.damped_sinusoid_crlb(0.55, 0.0025, 5e-5, 5e-6, 800, 8.0)
    noisier = cramer_rao.damped_sinusoid_crlb(0.55, 0.0025, 5e-5, 1e-5, 800, 8.0)
    shorter = cramer_rao.damped_sinusoid_crlb(0.55, 0.0025, 5e-5, 5e-6, 400, 8.0)
    assert noisier.sigma_frequency == pytest.approx(2 * base.sigma_frequency, rel=1e-9)
    assert shorter.sigma_frequency > 2 * base.sigma_frequency  # ~ N^-3/2


@pytest.mark.parametrize("kwargs, message", [
    ({"noise_std": 0.0}, "noise_std: expected a standard deviation > 0, got 0.0"),
    ({"frequency": 4.5}, "frequency: expected 0 < fn < f_s / 2 = 4 Hz, got 4.5 Hz"),
    ({"damping": 1.0}, "damping: expected 0 <= xi < 1, got 1.0"),
    ({"amplitude": 0.0}, "amplitude: expected a non-zero amplitude (a zero signal carries no frequency)"),
    ({"n_samples": 3}, "n_samples: expected an integer >= 5, got 3"),
])
def test_bad_input_messages(kwargs, message):
    args = {"frequency": 0.55, "damping": 0.0025, "amplitude": 5e-5, "noise_std": 5e-6, "n_samples": 800, "f_s": 8.0}
    args.update(kwargs)
    with pytest.raises(AlgorithmInputError) as info:
        cramer_rao.damped_sinusoid_crlb(**args)
    assert str(info.value) == message


def test_too_short_a_window_is_refused():
    with pytest.raises(AlgorithmInputError, match="the Fisher information is singular"):
        cramer_rao.damped_sinusoid_crlb(0.001, 0.0, 5e-5, 5e-6, 5, 8.0)


def test_the_simulators_white_noise_setting_is_the_bounds_model():
    # no read-out noise, no quantisation: the rate TM noise is the ARW's, white, of arw sqrt(f_tm)
    from fcp.algorithms.gyro_simulator import simulate_calibration_tm

    sigma = 5e-6
    tm = simulate_calibration_tm("torsion", [0, 0, 0], [0, 0, 0], duration=2000.0, seed=7, modes=[],
                                 gyro_read_out_noise=0.0, gyro_lsb=0.0,
                                 gyro_arw=math.degrees(sigma / math.sqrt(8.0)) * 60.0)  # deg/sqrt(h)
    noise = tm["rate_x"]
    assert np.std(noise) == pytest.approx(sigma, rel=0.03)  # 16,081 samples: 1/sqrt(2n) = 0.6 %
    lag1 = np.corrcoef(noise[1:], noise[:-1])[0, 1]
    assert abs(lag1) < 0.03  # white (read-out noise differenced would give -0.5)
