"""Galileo FOC on-board orbit calculator (Lopez Merida et al. §4-5): Eq. 7, command generation and check."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import ephemerides as eph
from fcp.algorithms import _orbit_mechanics
from fcp.algorithms import orbit_calculator as oc
from fcp.algorithms.errors import AlgorithmInputError

KM = 1.0
METER = 1e-3 * KM
DEG = math.pi / 180.0
ARCSEC = DEG / 3600.0
DAY = 86400.0

# FOC L3 injection orbit (Lopez Merida et al. §1, §4: e ~ 0.23, 12-h period) and Galileo's nominal orbit;
# the angles are representative.
LEOP = (26191.0, 0.2328, 49.8 * DEG, 52.0 * DEG, 56.0 * DEG, 100.0 * DEG)
NOMINAL = (29599.8, 0.0002, 56.0 * DEG, 30.0 * DEG, 0.0, 100.0 * DEG)
T0_TDB = float(eph.utc_to_tdb_seconds(["2014-08-23T19:10:00Z"])[0])


def test_true_anomaly_solves_keplers_equation_to_machine_precision():
    rng = np.random.default_rng(4)
    e = rng.uniform(0.0, 0.9, 2000)
    m = rng.uniform(-math.pi, math.pi, 2000)
    nu = oc.true_anomaly(m, e)
    ecc = 2.0 * np.arctan2(np.sqrt(1 - e) * np.sin(nu / 2.0), np.sqrt(1 + e) * np.cos(nu / 2.0))
    # a few ulp of pi, the back-conversion nu -> E included
    assert np.max(np.abs(ecc - e * np.sin(ecc) - m)) < 16 * np.finfo(float).eps * math.pi
    far = rng.uniform(-20.0, 20.0, 2000)
    assert np.all(np.abs(oc.true_anomaly(far, 0.99) - far) < math.pi)  # the same revolution as M


def test_true_anomaly_periodic_and_equal_to_mean_anomaly_for_circular_orbit():
    m = np.linspace(0.0, 2 * math.pi, 7)
    np.testing.assert_allclose(oc.true_anomaly(m + 4 * math.pi, 0.3), oc.true_anomaly(m, 0.3) + 4 * math.pi, atol=1e-13)
    np.testing.assert_allclose(oc.true_anomaly(m, 0.0), m, atol=1e-15)


def test_onboard_true_anomaly_is_eq7():
    m, e = 1.1, 0.23
    assert oc.onboard_true_anomaly(m, e) == pytest.approx(m + 2 * e * math.sin(m) + 1.25 * e * e * math.sin(2 * m), abs=1e-15)


def test_eq7_error_at_e_023_reproduces_seed_004():
    """Lopez Merida et al. §4: 0.93 deg at uplink = 425.36 km at r ~ 26,200 km; max ~0.9 deg, 450 km by the
    check tool; zero at perigee and apogee, largest at nu = 111 and 249 deg."""
    result = oc.anomaly_error_over_orbit(26_200.0, 0.23)
    assert result.max_difference == pytest.approx(0.9 * DEG, abs=0.03 * DEG)
    assert 26_200.0 * result.max_difference == pytest.approx(425.0 * KM, abs=15 * KM)
    np.testing.assert_allclose(np.degrees(result.true_anomaly_at_max), [111.0, 249.0], atol=2.0)
    for m in (0.0, math.pi, 2 * math.pi):  # perigee and apogee
        assert oc.true_anomaly(m, 0.23) - oc.onboard_true_anomaly(m, 0.23) == pytest.approx(0.0, abs=1e-12)
    # the arc 0.93 deg at r = 26,200 km is the seed's 425.36 km (i.e. r = 26,205 km)
    assert 425.36 * KM / (0.93 * DEG) == pytest.approx(26_200.0, rel=1e-3)


def test_eq7_error_is_third_order_in_eccentricity():
    small = oc.anomaly_error_over_orbit(29_600.0, 0.01).max_difference
    double = oc.anomaly_error_over_orbit(29_600.0, 0.02).max_difference
    assert double / small == pytest.approx(8.0, rel=0.02)


@pytest.mark.parametrize("e", [1.0, 1.5, -0.1, float("nan")])
def test_eccentricity_outside_closed_orbits_is_refused(e):
    with pytest.raises(AlgorithmInputError, match=r"e: expected .*0 <= e < 1|e: expected a finite"):
        oc.true_anomaly(0.5, e)
    with pytest.raises(AlgorithmInputError, match="e: expected"):
        oc.onboard_true_anomaly(0.5, e)


def test_eccentricity_one_message():
    with pytest.raises(AlgorithmInputError) as exc:
        oc.onboard_true_anomaly(0.5, 1.0)
    assert str(exc.value) == ("e: expected an elliptic orbit, 0 <= e < 1, got e = 1 (the on-board orbit "
                              "calculator and Kepler's equation here are defined for closed orbits only)")


def test_elements_round_trip_through_state():
    rng = np.random.default_rng(7)
    for _ in range(50):
        el = np.array([rng.uniform(8000, 40000), rng.uniform(0.001, 0.8), rng.uniform(0.1, 3.0),
                       rng.uniform(0, 2 * math.pi), rng.uniform(0, 2 * math.pi), rng.uniform(0, 2 * math.pi)])
        r, v = _orbit_mechanics._state_from_elements(el, oc.MU_EARTH_KM3_S2)
        back = oc.elements_from_state(r, v)
        assert back[0] == pytest.approx(el[0], rel=1e-11)
        assert back[1] == pytest.approx(el[1], abs=1e-11)
        angles = np.remainder(back[2:] - el[2:] + math.pi, 2 * math.pi) - math.pi
        assert np.max(np.abs(angles)) < 1e-8
        np.testing.assert_allclose(oc.position_from_elements(el, oc.true_anomaly(el[5], el[1]))[0], r, atol=1e-8)


def test_escape_state_is_refused():
    with pytest.raises(AlgorithmInputError, match=r"closed orbit .* \(e >= 1\)"):
        oc.elements_from_state([7000.0, 0, 0], [0, 12.0, 1.0])


@pytest.fixture(scope="module")
def leop_command():
    orbit = oc.fd_orbit(*LEOP, 7 * DAY, 600.0)
    return orbit, oc.generate_command(orbit.times, orbit.positions, orbit.velocities, T0_TDB)


def test_command_angles_wrapped_and_rates_reproduce_t1(leop_command):
    orbit, command = leop_command
    assert np.all((command.elements[2:] >= 0) & (command.elements[2:] < 2 * math.pi))
    # the mean anomaly rate carries the ~14 revolutions of 7 days: close to the mean motion
    assert command.rates[5] == pytest.approx(math.sqrt(oc.MU_EARTH_KM3_S2 / LEOP[0] ** 3), rel=1e-3)
    # linear propagation with the exact anomaly meets the FD orbit at t0 and t1 (osculating)
    ends = oc.propagate_command(command.elements, command.rates, [0.0, 7 * DAY], exact=True)
    np.testing.assert_allclose(ends, orbit.positions[[0, -1]], atol=0.2 * KM)


def test_leop_orbit_command_check_reproduces_450_km(leop_command):
    """Lopez Merida et al. §4 (Fig. 9): harmonic errors of the orbital period, along-track maxima ~450 km,
    against a 10 km acceptance threshold at interval start."""
    orbit, command = leop_command
    check = oc.check_command(command, orbit.times, orbit.positions, orbit.velocities, T0_TDB)
    assert check.max_along_track == pytest.approx(450.0 * KM, abs=25 * KM)
    assert check.max_along_track > 10.0 * KM
    # the error comes from Eq. 7: with the exact anomaly the same command is within a few km
    exact = oc.propagate_command(command.elements, command.rates, orbit.times, exact=True)
    assert np.max(np.linalg.norm(exact - orbit.positions, axis=1)) < 10.0 * KM


def test_nominal_orbit_command_within_thresholds():
    """Lopez Merida et al. §4 (Fig. 8): about 5 km along-track at most for the nominal orbit."""
    orbit = oc.fd_orbit(*NOMINAL, 7 * DAY, 600.0)
    command = oc.generate_command(orbit.times, orbit.positions, orbit.velocities, T0_TDB)
    check = oc.check_command(command, orbit.times, orbit.positions, orbit.velocities, T0_TDB, uplink_offset_s=1800.0)
    assert abs(check.along_track_at_uplink) < 10.0 * KM
    assert check.max_along_track < 6.0 * KM
    assert check.max_sun_depointing < 0.01 * DEG
    assert check.max_moon_depointing < 1.0 * DEG


def test_jump_from_previous_command(leop_command):
    orbit, command = leop_command
    check = oc.check_command(command, orbit.times, orbit.positions, orbit.velocities, T0_TDB, 3600.0,
                             previous=command, previous_epoch_offset_s=0.0)
    assert check.jump == pytest.approx(0.0, abs=1 * METER)
    # a previous command made one hour earlier from the same orbit: its on-board position at the
    # uplink carries the same Eq. 7 error (same M, same e), so the jump is small
    n = math.sqrt(oc.MU_EARTH_KM3_S2 / LEOP[0] ** 3)
    earlier = oc.fd_orbit(*LEOP[:5], LEOP[5] - n * 3600.0, 7 * DAY, 600.0)
    older = oc.generate_command(earlier.times, earlier.positions, earlier.velocities, T0_TDB - 3600.0)
    check = oc.check_command(command, orbit.times, orbit.positions, orbit.velocities, T0_TDB, 3600.0,
                             previous=older, previous_epoch_offset_s=-3600.0)
    assert 0.0 < check.jump < 5.0 * KM
    # a previous command made for another orbit (the nominal injection): a jump of thousands of km
    nominal = oc.fd_orbit(*NOMINAL, 7 * DAY, 600.0)
    other = oc.generate_command(nominal.times, nominal.positions, nominal.velocities, T0_TDB)
    check = oc.check_command(command, orbit.times, orbit.positions, orbit.velocities, T0_TDB, 3600.0,
                             previous=other, previous_epoch_offset_s=0.0)
    assert check.jump > 1000.0 * KM


def test_sun_and_moon_elements_from_de421(leop_command):
    _, command = leop_command
    assert command.sun_elements[2] == pytest.approx(23.44 * DEG, abs=0.01 * DEG)  # obliquity
    assert command.sun_elements[0] == pytest.approx(1.496e8, rel=2e-3)
    assert command.moon_elements[0] == pytest.approx(384_400.0, rel=0.03)
    assert command.sun_rates[5] == pytest.approx(2 * math.pi / (365.2596 * DAY), rel=0.02)


def test_uplink_outside_the_orbit_is_refused(leop_command):
    orbit, command = leop_command
    with pytest.raises(AlgorithmInputError, match=r"uplink_offset_s: expected the uplink within the FD orbit"):
        oc.check_command(command, orbit.times, orbit.positions, orbit.velocities, T0_TDB, uplink_offset_s=-10.0)


def test_orbit_not_reaching_t1_is_refused():
    orbit = oc.fd_orbit(*NOMINAL, 2 * DAY, 600.0)
    with pytest.raises(AlgorithmInputError, match=r"interval_s: expected the FD orbit to have a sample at 604800 s"):
        oc.generate_command(orbit.times, orbit.positions, orbit.velocities, T0_TDB)
