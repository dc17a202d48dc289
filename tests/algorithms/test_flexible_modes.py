"""Solar-array flexible modes (RO-MMT-TN-2180 chapter 14): the printed tables, §14.3.1 and §14.5.2
numbers, round trips on the IMP gyro simulator, the seed estimator's bias, and bad inputs."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.flexible_modes import (
    CANONICAL_Y_PLUS_SA_TO_SC, FrequencyEstimate, damping_ratio, damping_time_window,
    fit_damped_modes, free_free_frequencies, free_free_ratio, modal_participation_at_com,
    wheel_momentum_variation)
from fcp.algorithms.gyro_simulator import (
    DEFAULT_CALIBRATION_MODES, REF13_GYRO, SEED_REF4_GYRO, FlexibleMode, GyroModel,
    simulate_calibration_tm, simulate_flexible_rate, true_flexible_rate)

# Tolerances in physical units.
HZ = 1.0
SECOND = 1.0
NMS = 1.0
FREQUENCY_TARGET = 0.01   # relative: 1 % on a free-free frequency
DAMPING_TARGET = 0.10     # relative: 10 % on a damping ratio

F_TM = 8.0 * HZ
T_CALIB = 100.0 * SECOND
MODES = ("out_of_plane", "in_plane", "torsion")

# Table 14.2-1: L_A/SA, rows 1st out-of-plane, 2nd out-of-plane, 1st in-plane, 1st torsion.
L_A_SA = np.array([
    [0, -0.002, 7.311, 80.055, -0.045, 0.004],
    [-0.174, 0.006, -3.934, -11.068, -0.044, 1.777],
    [7.942, -0.001, -0.086, -0.239, 0.022, -81.144],
    [0.09, 0, 0.022, 0.042, 5.218, -0.882]])
F_CANTILEVER_NOM = np.array([0.064, 0.42, 0.296, 0.55]) * HZ
A_POINT = np.array([0.0, 1.0645, 1.32113])   # m
G_POINT = np.array([0.028, 0.009, 1.2545])   # m
# The participation used by each lambda (bold in Table 14.2-2): (row, column, inertia axis).
LAMBDA_ENTRY = ((0, 5, 2), (1, 5, 2), (2, 3, 0), (3, 4, 1))
I_MEAN = np.array([2863.5, 2917.7, 1906.6])      # kg.m^2
I_MIN = np.array([2317.04, 2365.1, 1701.3])
I_MAX = np.array([3409.97, 3470.38, 2111.98])
SC_TO_RW = np.array([[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]])
H_RW_INIT = np.array([8.74, 11.02, 11.41])       # N.m.s, §14.5.1
DELTA_H_SC = {"out_of_plane": (0, 0, 1), "in_plane": (1, 0, 0), "torsion": (0, 2, 0)}
AXIS = {"out_of_plane": "rate_z", "in_plane": "rate_x", "torsion": "rate_y"}
MARGIN_S = {"out_of_plane": 10.0, "in_plane": 10.0, "torsion": 40.0}   # Δt of §14.3.1


def _lambdas(l_g, inertia):
    return np.array([free_free_ratio(l_g[r, c], inertia[ax]) for r, c, ax in LAMBDA_ENTRY])


def _round_half_up(x, decimals):
    return math.floor(x * 10**decimals + 0.5) / 10**decimals


# ---------------------------------------------------------------- §14.2 prediction tables

def test_l_a_sc_matches_printed_product():
    printed = np.array([  # seed line 3787
        [-7.311, -0.002, 0, -0.004, -0.045, 80.055],
        [3.934, 0.006, -0.174, -1.777, -0.044, -11.068],
        [0.086, -0.001, 7.942, 81.144, 0.022, -0.239],
        [-0.022, 0, 0.09, 0.882, 5.218, 0.042]])
    l_a_sc = modal_participation_at_com(L_A_SA, A_POINT, A_POINT)  # G = A: Delta is identity
    np.testing.assert_allclose(l_a_sc, printed, atol=1e-12)


def test_table_14_2_2_from_table_14_2_1():
    printed = [  # Table 14.2-2 as printed, strings to know each entry's rounding
        ["-7.311", "-0.002", "0", "-0.0039", "-0.5321", "87.7718"],
        ["3.934", "0.006", "-0.174", "-1.9611", "0.3013", "-15.2205"],
        ["0.086", "-0.001", "7.942", "89.5268", "0.2501", "-0.3297"],
        ["-0.022", "0", "0.09", "0.977", "5.2191", "0.0652"]]
    l_g = modal_participation_at_com(L_A_SA, A_POINT, G_POINT, CANONICAL_Y_PLUS_SA_TO_SC)
    for r, row in enumerate(printed):
        for c, text in enumerate(row):
            if (r, c) == (1, 4):
                continue
            decimals = max(len(text.partition(".")[2]), 3)  # inputs carry 3 decimals
            assert l_g[r, c] == pytest.approx(float(text), abs=0.5 * 10**-decimals), (r, c)
    # Seed slip (line 3813): the 2nd out-of-plane Y rotation is -0.044 - 3.934 Z + (-0.174) X
    # = -0.044 + 0.2620 - 0.0049 = 0.2133; the seed prints 0.3013 = +0.044 + 0.2620 - 0.0049, the
    # L_A/SC entry -0.044 taken with the wrong sign.  The value is not used further.
    assert l_g[1, 4] == pytest.approx(0.2133, abs=5e-5)
    assert abs(l_g[1, 4] - 0.3013) > 0.08


def test_nominal_lambdas_from_computed_and_printed_participations():
    l_g = modal_participation_at_com(L_A_SA, A_POINT, G_POINT)
    expected = [3.0135, 1.1149, 2.5687, 1.0093]
    np.testing.assert_allclose(_lambdas(l_g, I_MEAN), expected, atol=5e-5)
    printed_bold = np.array([87.7718, -15.2205, 89.5268, 5.2191])
    np.testing.assert_allclose(free_free_ratio(printed_bold, I_MEAN[[2, 2, 0, 1]]), expected,
                               atol=5e-5)


def test_table_14_2_3_nominal_free_free_frequencies():
    lam = _lambdas(modal_participation_at_com(L_A_SA, A_POINT, G_POINT), I_MEAN)
    f_nom = F_CANTILEVER_NOM * lam
    assert [_round_half_up(f, 2) for f in f_nom[:3]] == [0.19, 0.47, 0.76]
    assert _round_half_up(f_nom[3], 3) == 0.555


def test_table_14_2_5_lambda_min_max():
    l_g = modal_participation_at_com(L_A_SA, A_POINT, G_POINT)
    lam_min, lam_max = _lambdas(l_g, I_MAX), _lambdas(l_g, I_MIN)  # the larger inertia, the lower
    np.testing.assert_allclose(lam_min, [2.8802, 1.1043, 2.3877, 1.0078], atol=5e-5)
    np.testing.assert_allclose(lam_max[:3], [3.1712, 1.1280, 2.8140], atol=5e-5)
    # Seed slip (line 3875, rounding only): torsion max is 1.011451, printed 1.0114 (truncated).
    assert lam_max[3] == pytest.approx(1.011451, abs=1e-6)
    assert lam_max[3] == pytest.approx(1.0114, abs=1e-4)


def test_table_14_2_4_cantilever_dispersions():
    dispersion = np.array([0.075, 0.075, 0.15, 0.075])  # §14.2.2: ±15 % in-plane, ±7.5 % others
    printed_min, printed_max = ["0.059", "0.39", "0.25", "0.51"], ["0.069", "0.45", "0.34", "0.59"]
    for f_nom, d, lo, hi in zip(F_CANTILEVER_NOM, dispersion, printed_min, printed_max):
        assert _round_half_up(f_nom * (1 - d), len(lo) - 2) == float(lo)
        assert _round_half_up(f_nom * (1 + d), len(hi) - 2) == float(hi)


def test_table_14_2_6_free_free_min_max():
    l_g = modal_participation_at_com(L_A_SA, A_POINT, G_POINT)
    fc_min = np.array([0.059, 0.39, 0.25, 0.51])   # Table 14.2-4
    fc_max = np.array([0.069, 0.45, 0.34, 0.59])
    f_min = fc_min * _lambdas(l_g, I_MAX)
    f_max = fc_max * _lambdas(l_g, I_MIN)
    assert [_round_half_up(f, 2) for f in f_min] == [0.17, 0.43, 0.60, 0.51]
    assert [_round_half_up(f, 2) for f in f_max] == [0.22, 0.51, 0.96, 0.60]


def test_table_14_2_7_follows_its_alpha_column_not_the_text():
    f_nom = np.array([0.19, 0.47, 0.76, 0.555])    # Table 14.2-3 as printed
    printed_min, printed_max = [0.18, 0.46, 0.74, 0.54], [0.20, 0.48, 0.78, 0.57]
    table_alpha = np.array([0.075, 0.05, 0.05, 0.05])   # the table's column
    assert [_round_half_up(f, 2) for f in f_nom * np.sqrt(1 - table_alpha)] == printed_min
    assert [_round_half_up(f, 2) for f in f_nom * np.sqrt(1 + table_alpha)] == printed_max
    # The text (line 3893) gives 7.5 % to the 1st in-plane and 5 % to the others: it would print
    # 0.19/0.19 for the 1st out-of-plane and 0.73/0.79 for the in-plane, so the printed numbers
    # follow the table's column (seed inconsistency between text and table).
    text_alpha = np.array([0.05, 0.05, 0.075, 0.05])
    assert [_round_half_up(f, 2) for f in f_nom * np.sqrt(1 - text_alpha)] != printed_min
    assert [_round_half_up(f, 2) for f in f_nom * np.sqrt(1 + text_alpha)] != printed_max


def test_table_14_2_8_damping_ratios():
    lam = _lambdas(modal_participation_at_com(L_A_SA, A_POINT, G_POINT), I_MEAN)
    xi = lam * 2.5e-3
    np.testing.assert_allclose(xi, [7.5e-3, 2.8e-3, 6.4e-3, 2.5e-3], atol=0.05e-3)


def test_free_free_ratio_elementwise():
    out = free_free_ratio([[87.7718], [5.2191]], [1906.6, 2917.7])
    assert out.shape == (2, 2)
    assert out[0, 0] == pytest.approx(3.0135, abs=5e-5)
    assert out[1, 1] == pytest.approx(1.0093, abs=5e-5)


# ------------------------------------------------------------------ §14.3.1 and §14.5 numbers

@pytest.mark.parametrize("mode, delta_h_rw, h_rw_ref", [
    ("out_of_plane", (0.82, 0, -0.82), (9.56, 11.02, 10.59)),   # §14.5.1.2
    ("in_plane", (0, 0.82, 0.82), (8.74, 11.84, 12.23)),        # §14.5.1.3
    ("torsion", (2, -2, 0), (10.74, 9.02, 11.41)),              # §14.5.1.4
])
def test_wheel_momentum_variation_section_14_3_1(mode, delta_h_rw, h_rw_ref):
    dh = wheel_momentum_variation(DELTA_H_SC[mode], SC_TO_RW)
    np.testing.assert_allclose(dh, delta_h_rw, atol=1e-12 * NMS)
    assert np.max(np.abs(dh)) <= 2.0 * NMS   # one off-loading cycle, one thruster actuation
    np.testing.assert_allclose(H_RW_INIT + dh, h_rw_ref, atol=1e-9 * NMS)


@pytest.mark.parametrize("xi_th, f_est, window", [
    (7.5e-3, 0.17, 86.5), (6.4e-3, 0.8, 21.5), (2.5e-3, 0.56, 78.8)])
def test_damping_time_window_section_14_5_2(xi_th, f_est, window):
    assert damping_time_window(xi_th, f_est) == pytest.approx(window, abs=0.05 * SECOND)


def test_damping_time_window_elementwise():
    np.testing.assert_allclose(damping_time_window([7.5e-3, 6.4e-3], [0.17, 0.8]),
                               [86.52, 21.55], atol=0.01 * SECOND)


# ---------------------------------------------------------------- round trips on the simulator

def _window(mode, modes, seed):
    """Rate window of §14.3.2: 801 samples at 8 Hz from t_WOL + Δt (seed's conditions)."""
    dh_rw = wheel_momentum_variation(DELTA_H_SC[mode], SC_TO_RW)
    tm = simulate_calibration_tm(mode, H_RW_INIT, dh_rw, modes=modes, seed=seed)
    start = int(np.searchsorted(tm["obt"], 1200.0 + MARGIN_S[mode] - 1e-6))
    window = tm[AXIS[mode]][start:start + int(T_CALIB * F_TM) + 1]
    assert window.size == 801
    return window


def _check(est_f, est_xi, mode: FlexibleMode):
    assert est_f == pytest.approx(mode.frequency_hz, rel=FREQUENCY_TARGET)
    assert est_xi == pytest.approx(mode.damping_ratio, rel=DAMPING_TARGET)


SEEDS = (0, 1, 2)


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("f2", [0.43, 0.47, 0.51])
@pytest.mark.parametrize("f1", [0.17, 0.185, 0.20, 0.22, 0.23])  # 0.23: beyond 0.22, as asked
def test_out_of_plane_round_trip_two_modes(f1, f2, seed):
    modes = (FlexibleMode(f1, 7.5e-3, 2.0e-4), FlexibleMode(f2, 2.8e-3, 5.0e-5, 1.0))
    rate = _window("out_of_plane", modes, seed)
    est = free_free_frequencies(rate, F_TM, T_CALIB, second_mode=True)
    assert est.method == "pencil" and len(est.frequencies) == 2
    for f, xi, mode in zip(est.frequencies, est.damping_ratios, modes):
        _check(f, xi, mode)
    assert damping_ratio(rate, F_TM, est.frequencies[0], 7.5e-3) == est.damping_ratios[0]
    assert damping_ratio(rate, F_TM, est.frequencies[1], 2.8e-3) == est.damping_ratios[1]


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("f", [0.60, 0.68, 0.76, 0.86, 0.96])
def test_in_plane_round_trip(f, seed):
    mode = FlexibleMode(f, 6.4e-3, DEFAULT_CALIBRATION_MODES["in_plane"][0].amplitude_rad_s)
    rate = _window("in_plane", (mode,), seed)
    est = free_free_frequencies(rate, F_TM, T_CALIB)
    _check(est.frequencies[0], damping_ratio(rate, F_TM, est.frequencies[0], 6.4e-3), mode)


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("f", [0.51, 0.535, 0.555, 0.58, 0.60])
def test_torsion_round_trip(f, seed):
    mode = FlexibleMode(f, 2.5e-3, DEFAULT_CALIBRATION_MODES["torsion"][0].amplitude_rad_s)
    rate = _window("torsion", (mode,), seed)
    est = free_free_frequencies(rate, F_TM, T_CALIB)
    _check(est.frequencies[0], est.damping_ratios[0], mode)


@pytest.mark.slow
@pytest.mark.parametrize("mode", MODES)
def test_default_calibration_tm_round_trip(mode):
    modes = DEFAULT_CALIBRATION_MODES[mode]
    est = free_free_frequencies(_window(mode, None, seed=7), F_TM, T_CALIB,
                                second_mode=len(modes) == 2)
    for f, xi, truth in zip(est.frequencies, est.damping_ratios, modes, strict=True):
        _check(f, xi, truth)


@pytest.mark.slow
def test_seed_method_bias_off_bin():
    # 0.195 Hz lies half-way between DFT bins (1/T_calib = 0.01 Hz): the seed cannot be better
    # than 0.005 Hz = 2.6 %, the damped-sinusoid fit is off-grid.
    truth = FlexibleMode(0.195, 7.5e-3, 2.0e-4)
    rate = _window("out_of_plane", (truth, FlexibleMode(0.47, 2.8e-3, 5e-5, 1.0)), seed=3)
    seed_err = abs(free_free_frequencies(rate, F_TM, T_CALIB, method="seed").frequencies[0]
                   / truth.frequency_hz - 1)
    default_err = abs(free_free_frequencies(rate, F_TM, T_CALIB).frequencies[0]
                      / truth.frequency_hz - 1)
    assert seed_err >= 0.025
    assert default_err < FREQUENCY_TARGET
    assert default_err < seed_err / 100


@pytest.mark.slow
def test_seed_method_bias_on_bin_sine():
    # 0.19 Hz is on a bin, but the rate recorded from the excitation is a decaying sine whose DFT
    # is imaginary at its peak: abs(real(DFT)) peaks elsewhere (cf. the 0.17 Hz of Table 14.5-1).
    t = np.arange(801) / F_TM
    truth = FlexibleMode(0.19, 7.5e-3, 2.0e-4)
    rate = simulate_flexible_rate(t, [truth], seed=0)
    seed_f = free_free_frequencies(rate, F_TM, T_CALIB, method="seed").frequencies[0]
    default_f = free_free_frequencies(rate, F_TM, T_CALIB).frequencies[0]
    assert abs(seed_f / truth.frequency_hz - 1) > FREQUENCY_TARGET
    assert default_f == pytest.approx(truth.frequency_hz, rel=1e-3)


@pytest.mark.slow
def test_seed_damping_bias_on_nominal_out_of_plane():
    # The seed finds 6.3e-3 for 7.5e-3 (§14.5.2.2); on the simulator it is biased low as well.
    truth = DEFAULT_CALIBRATION_MODES["out_of_plane"][0]
    seed_err, default_err = [], []
    for seed in range(4):
        rate = _window("out_of_plane", None, seed)
        f_seed = free_free_frequencies(rate, F_TM, T_CALIB, method="seed").frequencies[0]
        seed_err.append(damping_ratio(rate, F_TM, f_seed, 7.5e-3, method="seed")
                        / truth.damping_ratio - 1)
        default_err.append(damping_ratio(rate, F_TM, f_seed, 7.5e-3) / truth.damping_ratio - 1)
    assert max(np.abs(default_err)) < DAMPING_TARGET
    assert np.mean(np.abs(seed_err)) > 3 * np.mean(np.abs(default_err))


@pytest.mark.slow
def test_damped_sinusoid_fit_noise_free_is_exact():
    t = np.arange(801) / F_TM
    modes = [FlexibleMode(0.2, 7.5e-3, 2e-4, 0.3), FlexibleMode(0.47, 2.8e-3, 5e-5, 1.0)]
    fitted = fit_damped_modes(true_flexible_rate(t, modes), F_TM)
    for got, truth in zip(fitted[:2], modes):
        assert got.frequency_hz == pytest.approx(truth.frequency_hz, rel=1e-9)
        assert got.damping_ratio == pytest.approx(truth.damping_ratio, rel=1e-7)
        assert got.amplitude_rad_s == pytest.approx(truth.amplitude_rad_s, rel=1e-7)


@pytest.mark.slow
@settings(max_examples=25, deadline=None, derandomize=True)
@given(f=st.floats(0.05, 1.5), xi=st.floats(1e-3, 3e-2), phase=st.floats(0.0, 2 * math.pi))
def test_damped_sinusoid_fit_recovers_any_single_mode(f, xi, phase):
    t = np.arange(801) / F_TM
    got = fit_damped_modes(true_flexible_rate(t, [(f, xi, 1e-4, phase)]), F_TM)[0]
    assert got.frequency_hz == pytest.approx(f, rel=1e-7)
    assert got.damping_ratio == pytest.approx(xi, rel=1e-5)


# ------------------------------------------------------------------- the seed method, exactly

@pytest.mark.slow
def test_seed_frequencies_truncation_zeroing_and_second_mode_rule():
    t = np.arange(801) / F_TM   # N = T_calib f_tm + 1 = 801, odd: the last point is dropped
    rate = (10 * np.cos(2 * np.pi * 0.02 * t) + 4 * np.cos(2 * np.pi * 0.2 * t)
            + 2 * np.cos(2 * np.pi * 0.35 * t) + 1 * np.cos(2 * np.pi * 0.5 * t))
    est = free_free_frequencies(rate, F_TM, T_CALIB, second_mode=True, method="seed")
    assert est.freq[1] == pytest.approx(F_TM / 800)   # N = 800
    assert est.spectrum[np.abs(est.freq) <= 0.02 + 1e-12].max() == 0.0   # step 5
    # 0.02 Hz is ignored (<= 2/T_calib); the 2nd mode must be above 2 f1 = 0.4 Hz (step 7).
    assert est.frequencies == pytest.approx((0.2, 0.5), abs=1e-12)
    assert est.damping_ratios is None
    pencil = free_free_frequencies(rate, F_TM, T_CALIB, second_mode=True)
    assert pencil.frequencies == pytest.approx((0.2, 0.35), rel=1e-9)   # ratio 1.5 by default
    assert free_free_frequencies(rate, F_TM, T_CALIB, second_mode=True,
                                 second_mode_min_ratio=2.0).frequencies[1] == pytest.approx(0.5)


def test_seed_damping_by_hand():
    # f_tm = 1 Hz, f_est = 0.25 Hz (T = 4 s), xi_th such that dT = 24 s: n = 6 - 3 = 3.
    xi_th = math.log(2) / (2 * math.pi * 0.25 * 24)
    rate = np.full(25, 0.1)
    rate[[2, 6, 10]] = [3.0, -2.5, 3.5]       # first three periods: A0 = 3
    rate[[14, 18, 22]] = [-1.0, 1.5, -2.0]    # last three periods: An = 1.5
    got = damping_ratio(rate, 1.0, 0.25, xi_th, method="seed")
    assert got == pytest.approx(math.log(2.0) / (2 * math.pi * 3), rel=1e-12)


def test_seed_damping_noise_free_close_to_truth():
    t = np.arange(801) / F_TM
    rate = true_flexible_rate(t, [(0.19, 7.5e-3, 2e-4, 0.4)])
    assert damping_ratio(rate, F_TM, 0.19, 7.5e-3, method="seed") == pytest.approx(7.5e-3, rel=0.03)


def test_default_spectrum_peaks_at_the_mode():
    t = np.arange(801) / F_TM
    est = free_free_frequencies(simulate_flexible_rate(t, [(0.76, 6.4e-3, 1e-4)]), F_TM, T_CALIB)
    assert isinstance(est, FrequencyEstimate) and est.freq.shape == est.spectrum.shape
    assert est.freq[np.argmax(est.spectrum)] == pytest.approx(0.76, abs=0.01 / 8 * HZ)
    with pytest.raises(ValueError):
        est.spectrum[0] = 1.0   # read-only result


# -------------------------------------------------------------------------------- bad inputs

GOOD = simulate_flexible_rate(np.arange(801) / F_TM, [(0.19, 7.5e-3, 2e-4)])


@pytest.mark.parametrize("call, message", [
    (lambda: free_free_frequencies(np.zeros(3), F_TM, T_CALIB),
     "rate: expected a 1-D array of at least 16 samples, got shape (3,) (record a longer window)"),
    (lambda: free_free_frequencies(np.zeros((2, 400)), F_TM, T_CALIB),
     "rate: expected a 1-D array of at least 16 samples, got shape (2, 400) (record a longer "
     "window)"),
    (lambda: free_free_frequencies(np.where(np.arange(801) == 5, np.nan, GOOD), F_TM, T_CALIB),
     "rate: expected finite values, got nan at sample 5 of 801 (the TM must be valid without "
     "lack of measurements over the window, §14.3.4)"),
    (lambda: free_free_frequencies(GOOD, 0.0, T_CALIB),
     "f_tm: expected a positive finite value in Hz, got 0.0 (the IMP rate TM is stored at 8 Hz)"),
    (lambda: damping_ratio(GOOD, -8.0, 0.19, 7.5e-3),
     "f_tm: expected a positive finite value in Hz, got -8.0 (the IMP rate TM is stored at 8 Hz)"),
    (lambda: free_free_frequencies(GOOD, F_TM, float("nan")),
     "t_calib: expected a positive finite value in s, got nan (the seed uses 100 s)"),
    (lambda: free_free_frequencies(GOOD, F_TM, 0.25),
     "t_calib: expected 2/t_calib below the Nyquist frequency 4 Hz, got 0.25 s "
     "(2/t_calib = 8 Hz)"),
    (lambda: free_free_frequencies(GOOD, F_TM, T_CALIB, method="fft"),
     "method: expected one of 'pencil', 'seed', got 'fft'"),
    (lambda: free_free_frequencies(np.full(801, 2e-6), F_TM, T_CALIB),
     "rate: expected an oscillation, got a constant rate of 2e-06 rad/s over all 801 samples "
     "(check the axis and that the window follows the excitation)"),
    (lambda: damping_ratio(GOOD, F_TM, 4.0, 7.5e-3),
     "f_est: expected a frequency below the Nyquist frequency 4 Hz, got 4 Hz"),
    (lambda: damping_ratio(GOOD, F_TM, 0.19, 0.0),
     "xi_th: expected a damping ratio in (0, 1), got 0.0 (see Table 14.2-8)"),
    (lambda: damping_ratio(GOOD, F_TM, 0.17, 1e-3, method="seed"),
     "rate: the seed method needs dT = ln 2/(2 pi xi_th f_est) = 648.9 s of data, got 100.0 s "
     "(record a longer window or use method='pencil')"),
    (lambda: wheel_momentum_variation((0, 0), SC_TO_RW),
     "delta_h_sc: expected 3 finite coordinates in N.m.s, got shape (2,)"),
    (lambda: free_free_ratio(87.7718, -1906.6),
     "inertia_without_sa: expected positive finite inertias in kg.m^2, got -1906.6"),
    (lambda: modal_participation_at_com(L_A_SA[:, :3], A_POINT, G_POINT),
     "participation_sa: expected a finite (n, 6) matrix (one row per mode), got shape (4, 3)"),
    (lambda: damping_time_window(0.0, 0.17),
     "xi_th: expected positive finite values, got 0.0"),
])
def test_bad_input_messages(call, message):
    with pytest.raises(AlgorithmInputError) as err:
        call()
    assert str(err.value) == message


def test_damping_ratio_far_from_any_mode_names_the_fitted_modes():
    with pytest.raises(AlgorithmInputError) as err:
        damping_ratio(GOOD, F_TM, 2.5, 7.5e-3)
    assert str(err.value).startswith(
        "f_est: expected a fitted mode within 20% of 2.5 Hz with an RMS of at least 5% of the "
        "dominant one, found none (fitted: 0.19 Hz (")


def test_second_mode_missing_is_reported():
    with pytest.raises(AlgorithmInputError) as err:
        free_free_frequencies(GOOD, F_TM, T_CALIB, second_mode=True)
    assert str(err.value).startswith("rate: expected a 2nd mode above 1.5 x f1 = 0.285 Hz with "
                                     "an RMS of at least 5% of the 1st, found none (fitted: 0.19")


# -------------------------------------------------------------------------------- simulator

def test_simulator_is_deterministic_per_seed():
    a = simulate_calibration_tm("torsion", H_RW_INIT, (2, -2, 0), seed=5)
    b = simulate_calibration_tm("torsion", H_RW_INIT, (2, -2, 0), seed=5)
    c = simulate_calibration_tm("torsion", H_RW_INIT, (2, -2, 0), seed=6)
    assert a.keys() == b.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    assert not np.array_equal(a["rate_y"], c["rate_y"])


def test_simulated_rate_is_quantised_at_lsb_times_f_tm():
    rate = simulate_flexible_rate(np.arange(2000) / F_TM, [(0.555, 2.5e-3, 3e-5)], seed=1)
    steps = rate / (REF13_GYRO.lsb_rad * F_TM)   # 8e-6 rad/s
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-9)
    assert np.min(np.diff(np.unique(rate))) == pytest.approx(8e-6, rel=1e-9)


def test_simulated_noise_level_matches_gyro_model():
    # rate noise variance = f_tm^2 (2 (RON^2 + lsb^2/12) + ARW^2 dt): 5.05e-6 rad/s with ref. [13]
    for gyro in (REF13_GYRO, SEED_REF4_GYRO):
        rate = simulate_flexible_rate(np.arange(8000) / F_TM, [], gyro=gyro, seed=2)
        white = gyro.read_out_noise_rad**2 + gyro.lsb_rad**2 / 12
        expected = F_TM * math.sqrt(2 * white + gyro.arw_rad_sqrt_s**2 / F_TM)
        assert np.std(rate) == pytest.approx(expected, rel=0.1)


def test_noise_free_gyro_measures_the_mean_rate_over_each_step():
    t = 3.0 + np.arange(200) / F_TM
    modes = [(0.76, 6.4e-3, 1e-4, 0.2)]
    ideal = GyroModel(read_out_noise_rad=0.0, arw_deg_sqrt_h=0.0, lsb_rad=1e-15)
    measured = simulate_flexible_rate(t, modes, gyro=ideal, t_excitation=2.0)
    fine = np.linspace(t[0] - 1 / F_TM, t[-1], 199 * 64 + 65)
    true = true_flexible_rate(fine, modes, t_excitation=2.0)
    step_mean = np.array([np.trapezoid(true[64 * k: 64 * k + 65], fine[64 * k: 64 * k + 65])
                          for k in range(200)]) * F_TM
    np.testing.assert_allclose(measured, step_mean, atol=1e-9)   # rad/s (trapezoid error)


def test_calibration_tm_wol_sequence():
    tm = simulate_calibration_tm("out_of_plane", H_RW_INIT, (0.82, 0, -0.82))
    sizes = {v.shape for v in tm.values()}
    assert sizes == {(1361,)}   # 10 s before and 160 s after the WOL at 8 Hz
    obt, phase = tm["obt"], tm["aocms_phase"]
    assert obt[0] == pytest.approx(1190.0) and obt[-1] == pytest.approx(1360.0)
    wol = obt[phase == "WOLP"]
    assert wol.size and wol[0] == pytest.approx(1200.0)
    assert 2.0 * SECOND < wol[-1] - wol[0] < 8.0 * SECOND
    assert set(phase[obt < 1200.0]) == {"GSEP"} and set(phase[obt > wol[-1]]) == {"GSEP"}
    assert set(tm["rcs_orb"]) == {"ON"}
    h = np.column_stack([tm["h_rw_a"], tm["h_rw_b"], tm["h_rw_c"]])
    np.testing.assert_allclose(h[obt < 1200.0], np.broadcast_to(H_RW_INIT, h[obt < 1200.0].shape))
    np.testing.assert_allclose(h[obt >= 1210.0], np.broadcast_to(
        H_RW_INIT + (0.82, 0, -0.82), h[obt >= 1210.0].shape), atol=1e-3 * NMS)
    after = obt >= 1210.0
    assert np.std(tm["rate_z"][after]) > 10 * np.std(tm["rate_x"][after])
    assert np.std(tm["rate_y"][after]) < 1e-5   # rad/s: gyro noise only


def test_calibration_tm_without_rcs_orb_waits_for_the_thrusters():
    tm = simulate_calibration_tm("in_plane", H_RW_INIT, (0, 0.82, 0.82), rcs_orb_on=False)
    obt = tm["obt"]
    assert set(tm["rcs_orb"][obt < 1200.0]) == {"OFF"} and set(tm["rcs_orb"][obt >= 1200.0]) == {"ON"}
    wol = obt[tm["aocms_phase"] == "WOLP"]
    assert wol[-1] - wol[0] > 10.0 * SECOND
    assert tm["h_rw_b"][obt < 1210.0].max() == pytest.approx(H_RW_INIT[1])


@pytest.mark.parametrize("call, message", [
    (lambda: simulate_calibration_tm("bending", H_RW_INIT, (0, 0, 0)),
     "mode: expected one of 'in_plane', 'torsion', 'out_of_plane', got 'bending'"),
    (lambda: simulate_calibration_tm("torsion", H_RW_INIT[:2], (0, 0, 0)),
     "h_rw_init: expected 3 finite values in N.m.s (RWA A, B, C), got shape (2,)"),
    (lambda: simulate_flexible_rate([0.0, 0.125, 0.3], []),
     "t: expected a uniform increasing time grid, got steps from 0.125 to 0.175 s (resample "
     "the times onto the TM grid)"),
    (lambda: simulate_flexible_rate(np.arange(10) / 8, [(0.2, 1.5, 1e-4)]),
     "modes[0]: expected frequency_hz > 0, 0 <= damping_ratio < 1 and finite amplitude and "
     "phase, got FlexibleMode(frequency_hz=0.2, damping_ratio=1.5, amplitude_rad_s=0.0001, "
     "phase_rad=0.0)"),
])
def test_simulator_bad_input_messages(call, message):
    with pytest.raises(AlgorithmInputError) as err:
        call()
    assert str(err.value) == message


# ------------------------------------------------------------------------ property tests

@settings(max_examples=30, deadline=None, derandomize=True)
@given(p=st.floats(-200, 200), inertia=st.floats(100, 5000))
def test_free_free_ratio_definition(p, inertia):
    lam = free_free_ratio(p, inertia)
    assert lam >= 1.0
    assert lam**2 - 1 == pytest.approx(2 * p**2 / inertia, rel=1e-9, abs=1e-15)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(xi=st.floats(1e-4, 0.1), f=st.floats(0.02, 4.0))
def test_damping_time_window_halves_the_amplitude(xi, f):
    assert math.exp(-2 * math.pi * xi * f * damping_time_window(xi, f)) == pytest.approx(0.5)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**32 - 1))
def test_participation_transform_preserves_norms_at_the_attachment_point(seed):
    m = Rotation.random(random_state=seed).as_matrix()
    out = modal_participation_at_com(L_A_SA, A_POINT, A_POINT, sa_to_sc=m)
    np.testing.assert_allclose(np.linalg.norm(out[:, :3], axis=1),
                               np.linalg.norm(L_A_SA[:, :3], axis=1), rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(out[:, 3:], axis=1),
                               np.linalg.norm(L_A_SA[:, 3:], axis=1), rtol=1e-12)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(a=st.lists(st.floats(-2, 2), min_size=3, max_size=3),
       b=st.lists(st.floats(-2, 2), min_size=3, max_size=3))
def test_wheel_momentum_variation_is_linear(a, b):
    np.testing.assert_allclose(
        wheel_momentum_variation(np.add(a, b), SC_TO_RW),
        wheel_momentum_variation(a, SC_TO_RW) + wheel_momentum_variation(b, SC_TO_RW),
        atol=1e-12 * NMS)


# ------------------------------------------- the refinement solver against scipy's least_squares

@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("mode", MODES)
def test_bounded_least_squares_reaches_scipys_optimum(mode, seed):
    """fit_damped_modes refines with its own Levenberg-Marquardt (scipy.optimize costs a quarter of
    a dry run to import, issue 7): it must land where scipy's trust-region-reflective solver lands
    on the same variable-projection problem, from the same matrix-pencil start."""
    from scipy import optimize

    from fcp.algorithms import _flexible_pencil
    from fcp.algorithms import flexible_modes as fm

    rate = _window(mode, None, seed)
    y = rate / np.std(rate)
    start = fm._significant(fm._pencil_modes(y, F_TM))[:fm._MAX_REFINED_MODES]
    residual, p0, lo, hi, scale = _flexible_pencil._refinement_problem(y, F_TM, start)
    ours = _flexible_pencil._bounded_least_squares(residual, p0, lo, hi, scale)
    theirs = optimize.least_squares(residual, p0, bounds=(lo, hi), x_scale=scale,
                                    xtol=1e-12, ftol=1e-12, gtol=1e-12).x
    cost = lambda p: float(residual(p) @ residual(p))  # noqa: E731
    assert cost(ours) <= cost(theirs) * (1 + 1e-9)
    np.testing.assert_allclose(ours[0::2], theirs[0::2], rtol=1e-8)       # frequencies (Hz)
    np.testing.assert_allclose(ours[1::2], theirs[1::2], rtol=1e-5)  # damping ratios
    # and the refinement moved the pencil's start: the solver did work
    assert cost(ours) < cost(p0)


def test_bounded_least_squares_stops_at_a_bound():
    from fcp.algorithms import _flexible_pencil

    # minimum of (p - 2)^2 under p <= 1 is the bound itself
    p = _flexible_pencil._bounded_least_squares(lambda p: np.array([p[0] - 2.0, 0.0]), np.array([0.0]),
                                                np.array([-5.0]), np.array([1.0]), np.array([1.0]))
    assert p[0] == pytest.approx(1.0, abs=1e-12)
