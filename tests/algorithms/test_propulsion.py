"""Galileo FOC propellant (Lopez Merida et al. §6-7): PVT (Eq. 8), helium-mass sensitivity, book-keeping,
calibration (Eq. 9-10), off-modulation (Eq. 11-13) and the manoeuvre duration."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize

from fcp.algorithms import propulsion as pr
from fcp.algorithms.errors import AlgorithmInputError

KG = 1.0
GRAM = 1e-3 * KG
BAR = 1.0
KELVIN = 1.0
HE_OLD, HE_NEW = 0.0898, 0.084366  # Lopez Merida et al. §6
T_TANK = 293.15 * KELVIN  # representative tank temperature


def test_hydrazine_density_matches_published_values():
    assert pr.hydrazine_density(293.15) == pytest.approx(1008.0, abs=1.5)   # 1.008 g/cm^3 at 20 degC
    assert pr.hydrazine_density(298.15) == pytest.approx(1003.6, abs=1.0)   # 1.0036 g/cm^3 at 25 degC


def test_hydrazine_vapour_pressure_matches_published_values():
    assert pr.hydrazine_vapour_pressure_bar(298.15) == pytest.approx(14.4 * 1.01325 / 760.0, rel=0.02)  # 14.4 mmHg
    assert pr.hydrazine_vapour_pressure_bar(386.65 - 20.5) < 1.0  # below 1 atm under the boiling point
    # extrapolated to the normal boiling point (386.7 K) it gives 1 atm within 1 % (out of the
    # fitted range; the function stops at 366 K, so checked through the formula)
    assert 10 ** (5.01105 - 1724.782 / (386.65 - 41.833)) == pytest.approx(1.01325, rel=0.01)


def test_eq8_by_hand():
    p, t, m_he = 15.0, 290.0, 0.085
    rho = 1011.0 - 0.782 * (t - 288.15)
    vap = 10 ** (5.01105 - 1724.782 / (t - 41.833))
    expected = rho * (0.091815 - m_he * 2077.0 * t / ((p - vap) * 1e5))
    assert pr.pvt_propellant_mass(p, t, m_he) == pytest.approx(expected, rel=1e-12)
    # the tank grows with pressure, adding propellant volume
    assert pr.pvt_propellant_mass(p, t, m_he, tank_expansion_per_bar=1e-4) > expected


def test_helium_mass_error_reproduces_seed_004_late_recovery():
    """Lopez Merida et al. §6: with 0.084366 kg the PVT gives 15.729 kg (book-keeping 15.35 kg), about 5 kg
    (30 %) more than with 0.0898 kg; the end-of-recovery tank pressure is ~7 bar (§7.2)."""
    p = optimize.brentq(lambda x: pr.pvt_propellant_mass(x, T_TANK, HE_NEW) - 15.729, 6.0, 30.0)
    assert p == pytest.approx(7.0 * BAR, abs=0.5 * BAR)
    old = pr.pvt_propellant_mass(p, T_TANK, HE_OLD)
    assert 15.729 - old == pytest.approx(5.0 * KG, abs=0.5 * KG)
    assert (15.729 - old) / 15.729 == pytest.approx(0.30, abs=0.03)
    assert abs(15.729 - 15.35) < abs(old - 15.35)


def test_helium_mass_error_grows_as_propellant_is_consumed():
    pressures = np.array([21.0, 15.0, 10.0, 7.0])  # Lopez Merida et al. §7.2: 21 bar at the start, 7 at the end
    new = pr.pvt_propellant_mass(pressures, T_TANK, HE_NEW)
    old = pr.pvt_propellant_mass(pressures, T_TANK, HE_OLD)
    assert np.all(np.diff(new) < 0)                 # less propellant at lower pressure
    assert np.all(np.diff(new - old) > 0)           # the difference grows
    sensitivity = pr.pvt_helium_mass_sensitivity(pressures, T_TANK)
    np.testing.assert_allclose(new - old, sensitivity * (HE_NEW - HE_OLD), rtol=1e-12)  # Eq. 8 is linear in m_He
    assert np.all(np.diff(np.abs(sensitivity)) > 0)


def test_book_keeping_of_simulated_actuations():
    rng = np.random.default_rng(5)
    on = rng.uniform(0.05, 0.3, (20, 2))  # autonomous SAM pulses of a thruster pair
    p = np.linspace(21.0, 20.9, 20)
    flow = 0.45e-3 * (p / 22.0) ** 0.5
    result = pr.book_keeping(60.0, on, p, 0.45e-3, 22.0)
    np.testing.assert_allclose(result.consumed, on.sum(axis=1) * flow, rtol=1e-12)
    assert result.masses[-1] == pytest.approx(60.0 - np.sum(on.sum(axis=1) * flow), rel=1e-12)


def test_calibration_factor_eq9_eq10():
    # the FOC campaign: 0.95 at first (5 % off-modulation foreseen), settling near 0.85 (§7.1)
    assert pr.calibration_factor(0.85 / 0.95 * 2.0, 2.0, 0.95) == pytest.approx(0.85, rel=1e-12)
    assert pr.calibration_factor(1.0, 1.0, 0.9) == pytest.approx(0.9)


def test_calibration_round_trip_converges_to_the_true_efficiency():
    """Simulate manoeuvres with a true efficiency 0.85: each is prepared with the current factor,
    its measured dV is what the truth gives; Eq. 9-10 find 0.85 after one manoeuvre."""
    eta, truth = 0.95, 0.85
    for target in (0.5, 2.0, 3.0):
        # duration prepared for `target` with eta: the real dV is target * truth / eta
        eta = pr.calibration_factor(target * truth / eta, target, eta)
    assert eta == pytest.approx(truth, rel=1e-12)


def test_off_modulation_eq11_eq12_eq13():
    duration = 600.0
    on = np.array([540.0, 530.0, 552.0, 538.0])
    np.testing.assert_allclose(pr.off_modulation_percent(on, duration), (1 - on / duration) * 100)
    c_off = pr.off_modulation_factor(on, duration)
    assert c_off == pytest.approx(on.sum() / (duration * 4))
    # Eq. 12 is one minus the mean of Eq. 11
    assert c_off == pytest.approx(1 - np.mean(pr.off_modulation_percent(on, duration)) / 100)
    assert pr.corrected_mass_flow(1.8e-3, c_off) == pytest.approx(c_off * 1.8e-3)


def test_manoeuvre_duration_round_trip_through_the_rocket_equation():
    plan = pr.manoeuvre_duration(1.0, 700.0, 15.0, 1.0, 0.45e-3, 22.0, calibration=0.85, c_off=0.9)
    assert plan.thrusters == 4
    dv = plan.thrust / plan.mass_flow * math.log(700.0 / (700.0 - plan.mass_flow * plan.duration))
    assert dv == pytest.approx(1.0, rel=1e-12)
    small = pr.manoeuvre_duration(5e-4, 700.0, 15.0, 1.0, 0.45e-3, 22.0, calibration=0.85, c_off=0.9)
    assert small.thrusters == 1 and small.duration <= 0.9


@pytest.mark.parametrize("call, message", [
    (lambda: pr.pvt_propellant_mass(-3.0, 293.0, 0.085),
     "pressure_bar: expected a positive absolute tank pressure in bar, got -3 (a gauge reading? a failed transducer?)"),
    (lambda: pr.pvt_propellant_mass(15.0, 20.0, 0.085),
     "temperature_k: expected liquid hydrazine temperatures in K within [274.7, 366.15], got 20 K (is the temperature in degC? add 273.15)"),
    (lambda: pr.pvt_propellant_mass(0.5, 293.0, 0.085), "pressure_bar, helium_mass_kg: the helium alone would fill the tank"),
    (lambda: pr.calibration_factor(1.0, 0.0, 0.95), "dv_expected: expected a positive dV in m/s, got 0"),
    (lambda: pr.off_modulation_percent(700.0, 600.0), "time_on: expected on-times within the manoeuvre duration 600 s, got 700 s"),
    (lambda: pr.off_modulation_factor([1.0], 0.0), "duration: expected a positive commanded manoeuvre duration in s, got 0"),
])
def test_bad_inputs_have_clear_messages(call, message):
    with pytest.raises(AlgorithmInputError) as exc:
        call()
    assert str(exc.value).startswith(message)


def test_actuation_book_keeping_splits_pulses():
    counters = np.zeros((12, 2))
    for k, pulse in ((3, 1.0), (4, 0.5), (8, 2.0)):  # one actuation over samples 3-4, another at 8
        counters[k:] += pulse
    p = np.full(12, 22.0)
    result = pr.actuation_book_keeping(counters, p, 10.0, 0.45e-3, 22.0, sample_period_s=10.0)
    np.testing.assert_allclose(result.consumed, [2 * 1.5 * 0.45e-3, 2 * 2.0 * 0.45e-3])
    np.testing.assert_allclose(result.times, [40.0, 80.0])
    assert result.masses[-1] == pytest.approx(10.0 - result.total_consumed)
