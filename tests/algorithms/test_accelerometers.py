"""Accelerometer size effects (RO-MMT-TN-2180 chapter 11): the seed's positions and T_SC/IMP, the
general form for any sensitive axes, and a rotating-S/C round trip through the §11.2.1 measurement
equation: truth -> accelerometer velocity increments -> correction -> linear acceleration."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from fcp.algorithms.accelerometers import (size_effect_correction, size_effect_matrices,
                                           size_effect_matrices_general)
from fcp.algorithms.errors import AlgorithmInputError

from tests.conftest import REPO

SC = yaml.safe_load((REPO / "procedures" / "rosetta" / "spacecraft.yaml").read_text())["data"]
ACC = SC["accelerometers"]
COM = np.array(SC["mass_properties"]["com_bol"]["value"])
IMPS = ("imp_a", "imp_b", "imp_c")
DT = ACC["sampling_period"]["value"]


def measured_dv(positions_imp, axes_imp, gamma, omega0, omega_dot, t0, dt):
    """Exact integral over [t0, t0 + dt] of a_i . (gamma + wdot x r_i + w x (w x r_i)) with
    w(t) = omega0 + omega_dot t (Simpson's rule is exact: the integrand is quadratic in t)."""
    def acc(t):
        w = omega0 + omega_dot * t
        total = gamma + np.cross(omega_dot, positions_imp) + np.cross(w, np.cross(w, positions_imp))
        return np.sum(axes_imp * total, axis=1)
    return dt / 6.0 * (acc(t0) + 4.0 * acc(t0 + dt / 2.0) + acc(t0 + dt))


def test_the_seed_positions_table_and_rotations_are_in_the_database():
    pos = np.array(ACC["positions"]["imp_a"]["value"])
    assert pos[0, 0] == pytest.approx(-542.42e-3) and pos[2, 2] == pytest.approx(398.31e-3)
    for imp in IMPS:
        t = np.array(ACC["sc_to_imp"][imp]["value"])
        np.testing.assert_allclose(t @ t.T, np.eye(3), atol=1e-7)
        assert np.linalg.det(t) == pytest.approx(1.0, abs=1e-7)


def test_t_sc_imp_a_as_printed_is_refused_with_a_clear_message():
    r3, r2 = np.sqrt(3.0), np.sqrt(2.0)
    printed = [[r3 / (2 * r2), 0.5, r3 / (2 * r2)], [-1 / r2, 0, 1 / r2], [1 / (2 * r2), r3 / 2, 1 / (2 * r2)]]
    with pytest.raises(AlgorithmInputError, match=r"sc_to_imp: expected a rotation matrix"):
        size_effect_matrices(ACC["positions"]["imp_a"]["value"], COM, printed)


@pytest.mark.parametrize("imp", IMPS)
def test_the_simplified_matrices_equal_the_general_form_with_the_imp_axes(imp):
    pos = np.array(ACC["positions"][imp]["value"])
    t = np.array(ACC["sc_to_imp"][imp]["value"])
    aac, rsc, rpc = size_effect_matrices(pos, COM, t)
    general = size_effect_matrices_general((t.T @ (pos - COM).T).T, np.eye(3))
    for m, g in zip((aac, rsc, rpc), general):
        np.testing.assert_allclose(m, g, atol=1e-15)
        assert np.all(np.diag(m) == 0)


@pytest.mark.parametrize("imp", IMPS)
def test_rotating_spacecraft_round_trip_recovers_the_linear_acceleration_at_constant_rate(imp):
    pos = np.array(ACC["positions"][imp]["value"])
    t = np.array(ACC["sc_to_imp"][imp]["value"])
    aac, rsc, rpc = size_effect_matrices(pos, COM, t)
    rel_imp = (t.T @ (pos - COM).T).T
    omega_sc = np.radians([0.5, -0.3, 0.8])         # deg/s -> rad/s, S/C axes
    gamma_sc = np.array([2e-3, -1e-3, 8e-3])        # m/s^2, e.g. a burn along +Z
    w, g = t.T @ omega_sc, t.T @ gamma_sc
    total = np.zeros(3)
    for k in range(40):
        dv = measured_dv(rel_imp, np.eye(3), g, w, np.zeros(3), k * DT, DT)
        raw = dv.copy()
        dv -= size_effect_correction(aac, rsc, rpc, w, w, DT)
        total += dv
    np.testing.assert_allclose(total, g * 40 * DT, rtol=1e-12, atol=1e-15)
    assert np.max(np.abs(raw - g * DT)) > 1e-3 * np.max(np.abs(g * DT))   # the effect is there


def test_round_trip_with_angular_acceleration_within_the_on_board_discretisation_bound():
    pos = np.array(ACC["positions"]["imp_c"]["value"])
    t = np.array(ACC["sc_to_imp"]["imp_c"]["value"])
    aac, rsc, rpc = size_effect_matrices(pos, COM, t)
    rel_imp = (t.T @ (pos - COM).T).T
    w0, wdot, g = np.radians([0.2, 0.4, -0.3]), np.radians([0.05, -0.02, 0.03]), np.array([0.0, 0.0, 5e-3])
    prior = w0.copy()
    err_corr, err_raw = [], []
    for k in range(1, 80):
        w = w0 + wdot * k * DT
        dv = measured_dv(rel_imp, np.eye(3), g, w0, wdot, (k - 1) * DT, DT)
        corr = dv - size_effect_correction(aac, rsc, rpc, w, prior, DT)
        prior = w
        err_corr.append(np.max(np.abs(corr - g * DT)))
        err_raw.append(np.max(np.abs(dv - g * DT)))
    # the AAC term is exact; the rate terms use the end-of-step rate: error <= dT^2 |wdot| |w| |r|
    bound = DT ** 2 * np.linalg.norm(wdot) * np.linalg.norm(w0 + wdot * 80 * DT) * np.max(np.linalg.norm(rel_imp, axis=1)) * 3
    assert max(err_corr) <= bound
    assert max(err_corr) < 1e-3 * max(err_raw)


def test_general_form_round_trip_with_non_aligned_axes():
    rng = np.random.default_rng(3)
    axes = rng.normal(size=(3, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    r = rng.normal(scale=0.8, size=(3, 3))
    aac, rsc, rpc = size_effect_matrices_general(r, axes)
    w, g = np.radians([1.0, -2.0, 0.5]), np.array([1e-3, 2e-3, -3e-3])
    dv = measured_dv(r, axes, g, w, np.zeros(3), 0.0, DT)
    np.testing.assert_allclose(dv - size_effect_correction(aac, rsc, rpc, w, w, DT), axes @ g * DT,
                               rtol=1e-12, atol=1e-18)


def test_bad_shapes_have_one_clear_message():
    with pytest.raises(AlgorithmInputError, match=r"acc_positions_sc: expected finite numbers of shape \(3, 3\)"):
        size_effect_matrices([[0, 0, 0]], COM, np.eye(3))
