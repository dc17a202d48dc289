"""Slew profiles of RO-MMT-TN-2180 chapter 4: the corrected piecewise profiles (continuity, boundary
values, bounds), the t_S search (wheel bound at every sample, minimal on the dt_S grid), the
attitude and wheel-speed conventions (momentum conservation round trip), the §4.2.2.5
constraints on cases computed by hand, seeded random slews, and bad-input messages."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import slew
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import axis_angle, canonical, from_axis_angle, qconj, qmul, rotate, to_matrix
from fcp.algorithms.slew import (APME_ACCELERATION_LIMIT, euler_angle_profile, minimum_slew_time, on_time,
                             slew_axis_angle, slew_profile, wheel_rates_seed)

# Units and tolerances in physical units.
S = 1.0
RAD = 1.0
DEG = math.pi / 180.0
ATTITUDE_TOL = 1e-9 * RAD

# Rosetta data.  Deployed S/C inertia estimated in flight, RO-MMT-TN-2180 §13.4.2 (kg.m^2):
SC_INERTIA = np.array([[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]])
SC_TO_WHEEL = np.array([[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]])   # RO-MMT-TN-2180 §14.3.1 (B)
WHEEL_INERTIA = 0.108    # kg.m^2 REPRESENTATIVE (68 N.m.s class wheel at 6000 rpm): not in the seed
H_RW_INIT = np.array([8.74, 11.02, 11.41])                               # N.m.s, RO-MMT-TN-2180 §14.5.1
OMEGA_W0 = H_RW_INIT / WHEEL_INERTIA                                     # rad/s, wheel frame
H_W_MAX = 30.0           # N.m.s, RO-MMT-TN-2180 §4.2.2.5 (typical, with margin)
T_W_MAX = 0.1            # N.m,   RO-MMT-TN-2180 §4.2.2.5 (typical, with margin)
T_RAMP = {"GSP": 0.0, "FPAP": 15.0}                                      # s, RO-MMT-TN-2180 §4.2.2.2
HAND_INERTIA = np.diag([1000.0, 2000.0, 3000.0])                         # kg.m^2, hand cases
OBLIQUE = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)                    # representative axis
Q_INITIAL = canonical(from_axis_angle(np.array([0.0, 0.6, 0.8]), 0.7))   # representative


def rosetta_slew(angle_rad, axis=OBLIQUE, kind="GSP", **kwargs):
    """Slew of angle_rad about axis (S/C frame) from Q_INITIAL with the Rosetta data; kwargs override."""
    q_final = qmul(Q_INITIAL, from_axis_angle(axis, angle_rad))
    args = dict(q_initial=Q_INITIAL, q_final=q_final, sc_inertia=SC_INERTIA, wheel_inertia=WHEEL_INERTIA,
                sc_to_wheel=SC_TO_WHEEL, h_w_max=H_W_MAX, omega_w0=OMEGA_W0, t_w_max=T_W_MAX,
                t_ramp=T_RAMP[kind])
    args.update(kwargs)
    return slew_profile(**args), q_final


def attitude_error(p, q):
    """Angle (rad) of the rotation between two attitudes, sign-free."""
    return 2.0 * np.arcsin(np.minimum(1.0, np.linalg.norm(qmul(qconj(q), p)[..., 1:], axis=-1)))


# ---------------------------------------------------------------- the piecewise profiles

PROFILE_CASES = {
    # name: (t_R, phi_f, alpha, t_S as a multiple of the minimum, or None for t_on = 2 t_R exactly)
    "GSP, coast": (0.0, 2.0, 8e-6, 1.6),
    "GSP, no coast": (0.0, 2.0, 8e-6, 1.0),
    "FPAP, coast": (15.0, 2.0, 8e-6, 1.6),
    "FPAP, no coast": (15.0, 2.0, 8e-6, 1.0),
    "FPAP, no constant-acceleration phase": (15.0, 2.0, 8e-6, None),
}


def profile_case(name):
    t_r, phi_f, alpha, factor = PROFILE_CASES[name]
    if factor is None:
        t_s = 2 * t_r + phi_f / (alpha * t_r)        # where t_on = 2 t_R
    else:
        t_s = factor * minimum_slew_time(t_r, phi_f, alpha)
    t_on = on_time(t_s, t_r, phi_f, alpha)
    return t_r, phi_f, alpha, t_s, t_on


def junctions(t_r, t_s, t_on):
    if t_r == 0.0:
        return [t_on, t_s - t_on]
    return [t_r, t_on - t_r, t_on, t_s - t_on, t_s - t_on + t_r, t_s - t_r]


@pytest.mark.parametrize("name", PROFILE_CASES)
def test_profile_boundary_values(name):
    t_r, phi_f, alpha, t_s, t_on = profile_case(name)
    acc, rate, angle = euler_angle_profile(np.array([0.0, t_s]), t_s, t_on, t_r, alpha, phi_f)
    assert angle[0] == 0.0 and rate[0] == 0.0
    assert angle[1] == pytest.approx(phi_f, abs=1e-15)
    assert rate[1] == pytest.approx(0.0, abs=1e-18)
    assert acc[0] == (alpha if t_r == 0.0 else 0.0)
    assert acc[1] == pytest.approx(-alpha if t_r == 0.0 else 0.0, abs=1e-18)


@pytest.mark.parametrize("name", PROFILE_CASES)
def test_profile_is_continuous_at_every_junction(name):
    # phi and phi' are continuous everywhere; phi'' too in FPAP (linear torque ramps).  A left
    # and right sample eps apart differ by at most eps times the next derivative's bound.
    t_r, phi_f, alpha, t_s, t_on = profile_case(name)
    eps = 1e-6 * S
    points = np.array(junctions(t_r, t_s, t_on))
    left = euler_angle_profile(points - eps, t_s, t_on, t_r, alpha, phi_f)
    right = euler_angle_profile(points + eps, t_s, t_on, t_r, alpha, phi_f)
    rate_max = alpha * (t_on - t_r)
    np.testing.assert_allclose(left[2], right[2], rtol=0, atol=2.02 * eps * rate_max + 1e-14)
    np.testing.assert_allclose(left[1], right[1], rtol=0, atol=2.02 * eps * alpha + 1e-16)
    if t_r > 0.0:
        np.testing.assert_allclose(left[0], right[0], rtol=0, atol=2.02 * eps * alpha / t_r + 1e-18)


@pytest.mark.parametrize("name", PROFILE_CASES)
def test_profile_rate_and_acceleration_are_the_derivatives(name):
    t_r, phi_f, alpha, t_s, t_on = profile_case(name)
    h = 0.01 * S
    t = np.linspace(h, t_s - h, 20001)
    _, rate, angle = euler_angle_profile(t, t_s, t_on, t_r, alpha, phi_f)
    _, rate_p, angle_p = euler_angle_profile(t + h, t_s, t_on, t_r, alpha, phi_f)
    _, rate_m, angle_m = euler_angle_profile(t - h, t_s, t_on, t_r, alpha, phi_f)
    acc = euler_angle_profile(t, t_s, t_on, t_r, alpha, phi_f)[0]
    # Central differences are off by h^2/6 |phi'''| on the cubic pieces (FPAP: alpha / t_R) and by
    # up to alpha h / 2 next to a GSP acceleration jump (phi'' jumps, phi' has a kink); those of
    # phi' by up to alpha next to a GSP jump and (alpha / t_R) h / 2 next to an FPAP kink of phi''.
    angle_tol = 1.01 * (alpha * h / 2 if t_r == 0.0 else h * h / 6 * alpha / t_r)
    np.testing.assert_allclose((angle_p - angle_m) / (2 * h), rate, rtol=0, atol=angle_tol + 1e-15)
    rate_tol = 1.01 * (alpha if t_r == 0.0 else alpha / t_r * h / 2)
    np.testing.assert_allclose((rate_p - rate_m) / (2 * h), acc, rtol=0, atol=rate_tol)


@pytest.mark.parametrize("name", PROFILE_CASES)
def test_profile_bounds_and_symmetry(name):
    t_r, phi_f, alpha, t_s, t_on = profile_case(name)
    t = np.linspace(0.0, t_s, 50001)
    acc, rate, angle = euler_angle_profile(t, t_s, t_on, t_r, alpha, phi_f)
    assert np.all(np.abs(acc) <= alpha * (1 + 1e-12))
    assert np.all(rate >= -1e-18) and rate.max() <= alpha * (t_on - t_r) * (1 + 1e-12)
    assert np.all(np.diff(angle) >= -1e-15)
    assert np.all((angle >= -1e-15) & (angle <= phi_f + 1e-15))
    # phi(t_S - t) = phi_f - phi(t): the profile is antisymmetric about mid-slew.
    mirrored = euler_angle_profile(t_s - t, t_s, t_on, t_r, alpha, phi_f)[2]
    np.testing.assert_allclose(mirrored, phi_f - angle, rtol=0, atol=1e-12)


def test_seed_printed_gsp_deceleration_rate_is_a_slip():
    # Seed line 942 prints phi'(t) = -alpha t in the deceleration phase: it jumps at t_S - t_on
    # and does not end at 0; the corrected alpha (t_S - t) is continuous and ends at 0.
    t_r, phi_f, alpha, t_s, t_on = profile_case("GSP, coast")
    coast_rate = alpha * t_on
    printed_after_junction = -alpha * (t_s - t_on)
    assert abs(printed_after_junction - coast_rate) > 1.0 * coast_rate
    assert -alpha * t_s != 0.0
    rate = euler_angle_profile(np.array([t_s - t_on, t_s]), t_s, t_on, t_r, alpha, phi_f)[1]
    np.testing.assert_allclose(rate, [coast_rate, 0.0], rtol=1e-12, atol=1e-18)


def test_seed_printed_fpap_coast_angle_is_a_slip():
    # Seed line 980 prints phi(t) = alpha (t_on - t_R)(t - t_R/2) + phi_f/2 in the coast: at t_on it
    # does not meet the acceleration phase; the corrected (t - t_S/2) does, and gives phi_f/2 at t_S/2.
    t_r, phi_f, alpha, t_s, t_on = profile_case("FPAP, coast")
    printed = alpha * (t_on - t_r) * (t_on - t_r / 2) + phi_f / 2
    end_of_acceleration = euler_angle_profile(t_on - 1e-9, t_s, t_on, t_r, alpha, phi_f)[2]
    assert abs(printed - end_of_acceleration) > 0.5 * phi_f
    mid = euler_angle_profile(np.array([t_on, t_s / 2]), t_s, t_on, t_r, alpha, phi_f)[2]
    np.testing.assert_allclose(mid, [end_of_acceleration, phi_f / 2], rtol=0, atol=1e-11)


def test_on_time_is_the_root_printed_in_the_seed():
    t_r, phi_f, alpha = 15.0, 2.0, 8e-6
    t_s = np.linspace(minimum_slew_time(t_r, phi_f, alpha), 4000.0, 50)
    printed = 0.5 * (t_s + t_r - np.sqrt((t_r + t_s) ** 2 - 4 * (t_r * t_s + phi_f / alpha)))
    np.testing.assert_allclose(on_time(t_s, t_r, phi_f, alpha), printed, rtol=1e-9)
    t_on = on_time(t_s, t_r, phi_f, alpha)
    np.testing.assert_allclose(alpha * (t_on - t_r) * (t_s - t_on), phi_f, rtol=1e-12)
    assert on_time(t_s[0], t_r, phi_f, alpha) == pytest.approx(t_s[0] / 2, rel=1e-12)   # no coast


# ---------------------------------------------------------------- the slew time search

@pytest.mark.parametrize("kind", ["GSP", "FPAP"])
def test_wheel_bound_respected_at_every_sample(kind):
    profile, _ = rosetta_slew(120 * DEG, kind=kind)
    assert profile.kind == kind
    assert np.abs(profile.wheel_rates).max() <= profile.wheel_rate_limit
    assert profile.wheel_rate_limit == pytest.approx(H_W_MAX / WHEEL_INERTIA)


@pytest.mark.parametrize("kind", ["GSP", "FPAP"])
@pytest.mark.parametrize("dt_s", [1.0, 7.0])
def test_slew_time_is_minimal_on_the_dt_s_grid(kind, dt_s):
    profile, _ = rosetta_slew(120 * DEG, kind=kind, dt_s=dt_s)
    t_min = minimum_slew_time(profile.t_ramp, profile.euler_angle, profile.alpha)
    steps = (profile.t_slew - t_min) / dt_s
    assert steps >= 1 and steps == pytest.approx(round(steps), abs=1e-9)   # on the grid, bound active
    # The grid point before violates the wheel bound at some sample.
    t_before = profile.t_slew - dt_s
    t_on = on_time(t_before, profile.t_ramp, profile.euler_angle, profile.alpha)
    times = np.append(np.arange(0.0, t_before, 1.0), t_before)
    _, rate, angle = euler_angle_profile(times, t_before, t_on, profile.t_ramp, profile.alpha,
                                         profile.euler_angle)
    wheels = wheel_rates_seed(from_axis_angle(profile.euler_axis, angle), rate, SC_INERTIA,
                              WHEEL_INERTIA, SC_TO_WHEEL, OMEGA_W0, profile.euler_axis)
    assert np.abs(wheels).max() > profile.wheel_rate_limit


def test_slew_time_by_hand_when_the_wheel_bound_is_active():
    # B = I, wheels at rest, 20 deg about Z, I_zz = 3000, I_W = 0.1: alpha = 0.1/3000 rad/s^2 and
    # the Z wheel reaches 3000 phi'max / 0.1 in the coast, so H_Wmax = 0.6 N.m.s (6 rad/s) needs
    # phi'max = alpha t_on <= 2e-4 rad/s, i.e. t_on <= 6 s and t_S >= 6 + phi_f / (alpha 6).
    phi_f, alpha = 20 * DEG, 0.1 / 3000
    t_needed = 6.0 + phi_f / (alpha * 6.0)
    t_min = 2 * math.sqrt(phi_f / alpha)
    for dt_s in (1.0, 10.0):
        profile = slew_profile([1.0, 0, 0, 0], from_axis_angle([0, 0, 1.0], phi_f),
                               HAND_INERTIA, 0.1, np.eye(3), 0.6, [0, 0, 0], 0.1,
                               dt_s=dt_s)
        expected = t_min + math.ceil((t_needed - t_min) / dt_s) * dt_s
        assert profile.t_slew == pytest.approx(expected, rel=1e-12)
        assert profile.alpha == pytest.approx(alpha, rel=1e-15)


def test_slew_time_is_the_minimum_when_the_wheels_have_room():
    profile, _ = rosetta_slew(10 * DEG, omega_w0=np.zeros(3), h_w_max=37.8)
    assert profile.t_slew == pytest.approx(minimum_slew_time(0.0, 10 * DEG, profile.alpha), rel=1e-15)
    assert profile.t_on == pytest.approx(profile.t_slew / 2, rel=1e-12)


@pytest.mark.slow
def test_search_matches_a_plain_scan_of_the_grid():
    # The block/screening search returns the first grid point that a plain scan, one candidate at
    # a time with the seed's printed C(Q) matrix, finds.
    profile, q_final = rosetta_slew(75 * DEG, axis=np.array([0.0, 0.6, -0.8]), kind="FPAP", dt_s=2.0)
    t_r, phi_f, alpha = profile.t_ramp, profile.euler_angle, profile.alpha
    t_s = minimum_slew_time(t_r, phi_f, alpha)
    while True:
        t_on = on_time(t_s, t_r, phi_f, alpha)
        times = np.append(np.arange(0.0, t_s, 1.0), t_s)
        _, rate, angle = euler_angle_profile(times, t_s, t_on, t_r, alpha, phi_f)
        wheels = seed_wheel_rates(from_axis_angle(profile.euler_axis, angle), rate, profile.euler_axis)
        if np.abs(wheels).max() <= profile.wheel_rate_limit:
            break
        t_s += 2.0
    assert profile.t_slew == pytest.approx(t_s, rel=1e-12)


def seed_wheel_rates(relative, rate, axis):
    """§4.2.4.6 literally: C(Q) typed from the seed (line 1020), Q = (q1, q2, q3, q4) scalar first."""
    q1, q2, q3, q4 = relative.T
    c = np.array([
        [q1**2 + q2**2 - q3**2 - q4**2, 2 * (q2 * q3 + q1 * q4), 2 * (q2 * q4 - q1 * q3)],
        [2 * (q2 * q3 - q1 * q4), q1**2 + q3**2 - q2**2 - q4**2, 2 * (q3 * q4 + q1 * q2)],
        [2 * (q2 * q4 + q1 * q3), 2 * (q3 * q4 - q1 * q2), q1**2 + q4**2 - q2**2 - q3**2]]).transpose(2, 0, 1)
    b_inv = np.linalg.inv(SC_TO_WHEEL)
    first = np.einsum("ij,njk,kl,l->ni", SC_TO_WHEEL, c, b_inv, OMEGA_W0)
    return first - rate[:, None] * (SC_TO_WHEEL @ SC_INERTIA @ axis / WHEEL_INERTIA)


# ---------------------------------------------------------------- attitude and frames

@pytest.mark.parametrize("kind", ["GSP", "FPAP"])
def test_final_attitude_is_q_final(kind):
    profile, q_final = rosetta_slew(120 * DEG, kind=kind)
    assert attitude_error(profile.quaternions[-1], q_final) < ATTITUDE_TOL
    np.testing.assert_array_equal(profile.quaternions[0], Q_INITIAL)
    np.testing.assert_allclose(np.linalg.norm(profile.quaternions, axis=-1), 1.0, atol=1e-15)


def test_profile_tables_are_consistent():
    profile, _ = rosetta_slew(120 * DEG, kind="FPAP", dt=0.5, dt_s=2.0)
    t = profile.times
    assert t[0] == 0.0 and t[-1] == profile.t_slew
    np.testing.assert_allclose(np.diff(t)[:-1], 0.5, rtol=0, atol=1e-12)
    assert 0.0 < t[-1] - t[-2] <= 0.5
    acc, rate, angle = euler_angle_profile(t, profile.t_slew, profile.t_on, profile.t_ramp,
                                           profile.alpha, profile.euler_angle)
    np.testing.assert_array_equal(profile.angles, angle)
    np.testing.assert_array_equal(profile.accelerations, acc)
    np.testing.assert_allclose(profile.rates, rate[:, None] * profile.euler_axis, rtol=0, atol=0)
    # Q(t) relative to Q_i is a rotation by phi(t) about E (the seed's composition Q_i . Q(t)).
    axis, phi = axis_angle(qmul(qconj(Q_INITIAL), profile.quaternions[1:]))
    np.testing.assert_allclose(phi, angle[1:], atol=1e-9)
    np.testing.assert_allclose(axis, np.broadcast_to(profile.euler_axis, axis.shape), atol=1e-6)
    assert not profile.times.flags.writeable


def test_rates_are_the_attitude_derivative_in_the_body_frame():
    # omega_body = 2 q* dq/dt (vector part), finite differences of the quaternion table.
    # Central differences over h = 0.1 s are off by h^2/6 |phi'''| = h^2/6 alpha/t_R at most.
    h = 0.1
    profile, _ = rosetta_slew(60 * DEG, kind="FPAP", dt=h, dt_s=1.0)
    q, t = profile.quaternions, profile.times
    dq = (q[2:-1] - q[:-3]) / (t[2:-1] - t[:-3])[:, None]
    omega = 2 * qmul(qconj(q[1:-2]), dq)[:, 1:]
    tol = 1.1 * h * h / 6 * profile.alpha / profile.t_ramp + 1e-12 * np.abs(profile.rates).max()
    np.testing.assert_allclose(omega, profile.rates[1:-2], rtol=0, atol=tol)


def test_euler_angle_above_pi_is_flipped():
    # Q_f 300 deg about E from Q_i: the slew goes 60 deg about -E (seed lines 824-826).
    axis = np.array([0.0, 0.6, 0.8])
    profile, q_final = rosetta_slew(300 * DEG, axis=axis)
    assert profile.euler_angle == pytest.approx(60 * DEG, abs=1e-12)
    np.testing.assert_allclose(profile.euler_axis, -axis, atol=1e-12)
    assert attitude_error(profile.quaternions[-1], q_final) < ATTITUDE_TOL
    np.testing.assert_allclose(profile.quaternions[-1], -q_final, atol=1e-12)   # same attitude, sign flipped
    assert np.all(np.diff(profile.angles) >= 0.0) and profile.angles[-1] == pytest.approx(60 * DEG)


def test_slew_axis_angle_composes_as_the_seed():
    q_final = qmul(Q_INITIAL, from_axis_angle(OBLIQUE, 1.3))
    axis, angle = slew_axis_angle(Q_INITIAL, q_final)
    np.testing.assert_allclose(axis, OBLIQUE, atol=1e-12)
    assert angle == pytest.approx(1.3, abs=1e-12)


def test_seed_c_matrix_is_the_transposed_attitude_matrix():
    # C(Q) of line 1020 takes initial-frame components to current-frame ones: to_matrix(Q).T.
    q = from_axis_angle(OBLIQUE, np.linspace(0, math.pi, 7))
    q1, q2, q3, q4 = q.T
    seed_c = np.array([
        [q1**2 + q2**2 - q3**2 - q4**2, 2 * (q2 * q3 + q1 * q4), 2 * (q2 * q4 - q1 * q3)],
        [2 * (q2 * q3 - q1 * q4), q1**2 + q3**2 - q2**2 - q4**2, 2 * (q3 * q4 + q1 * q2)],
        [2 * (q2 * q4 + q1 * q3), 2 * (q3 * q4 - q1 * q2), q1**2 + q4**2 - q2**2 - q3**2]]).transpose(2, 0, 1)
    np.testing.assert_allclose(seed_c, np.swapaxes(to_matrix(q), -1, -2), atol=1e-15)


@pytest.mark.parametrize("kind", ["GSP", "FPAP"])
def test_wheel_speeds_conserve_the_inertial_angular_momentum(kind):
    # Round trip of the frame reading: the total momentum I_SC omega + B^-1 I_W Omega_w, taken from
    # the body frame to the inertial frame with each sample's attitude, is the initial one.
    profile, _ = rosetta_slew(120 * DEG, kind=kind)
    h_body = (profile.rates @ SC_INERTIA.T
              + WHEEL_INERTIA * np.linalg.solve(SC_TO_WHEEL, profile.wheel_rates.T).T)
    h_inertial = rotate(profile.quaternions, h_body)
    h_0 = rotate(Q_INITIAL, WHEEL_INERTIA * np.linalg.solve(SC_TO_WHEEL, OMEGA_W0))
    np.testing.assert_allclose(h_inertial, np.broadcast_to(h_0, h_inertial.shape), rtol=0, atol=1e-9)
    np.testing.assert_allclose(profile.wheel_rates[0], OMEGA_W0, rtol=0, atol=1e-10)


def test_search_wheel_model_matches_the_seed_formula():
    axis = np.array([0.48, -0.6, 0.64])
    wheel = slew._WheelSpeeds.of(axis, SC_INERTIA, WHEEL_INERTIA, SC_TO_WHEEL, OMEGA_W0)
    angle = np.linspace(0, math.pi, 101)
    rate = np.linspace(0, 2e-3, 101)
    np.testing.assert_allclose(wheel.speeds(angle, rate),
                               wheel_rates_seed(from_axis_angle(axis, angle), rate, SC_INERTIA,
                                                WHEEL_INERTIA, SC_TO_WHEEL, OMEGA_W0, axis), atol=1e-10)


# ---------------------------------------------------------------- §4.2.2.5 constraints, by hand

def test_constraints_by_hand_slew_about_z():
    # 20 deg about Z from the inertial frame, B = I, I_zz = 3000, T_Wmax = 0.1, wheels at rest and
    # far from their limit: alpha = 0.1/3000, t_S = 2 sqrt(phi/alpha), phi'max = alpha t_on = sqrt(phi alpha).
    # Sun 5 deg from X towards Y: X turns from 0 to 20 deg, so the aspect angle reaches 15 deg.
    phi_f, alpha = 20 * DEG, 0.1 / 3000
    sun = [math.cos(5 * DEG), math.sin(5 * DEG), 0.0]
    profile = slew_profile([1.0, 0, 0, 0], from_axis_angle([0, 0, 1.0], phi_f), HAND_INERTIA,
                           0.1, np.eye(3), 30.0, [0, 0, 0], 0.1, sun_direction=sun)
    assert profile.t_slew == pytest.approx(2 * math.sqrt(phi_f / alpha), rel=1e-12)
    rate_max = math.sqrt(phi_f * alpha)                        # 3.41108e-3 rad/s = 0.195441 deg/s
    expected = {
        "sade_y_rate": (0.0, 0.5 * DEG, True),
        "apme_rate": (rate_max, 0.5 * DEG, True),
        "apme_acceleration": (alpha, 0.1 * DEG / 60, False),   # 0.11459 deg/s/min > 0.1
        "sas_aspect_angle": (15 * DEG, 10 * DEG, False),
    }
    assert [c.name for c in profile.constraints] == list(expected)
    for name, (value, limit, passed) in expected.items():
        c = profile.constraint(name)
        assert c.value == pytest.approx(value, rel=1e-9, abs=1e-15), name
        assert c.limit == pytest.approx(limit, rel=1e-15)
        assert c.margin == pytest.approx(limit - value, rel=1e-9, abs=1e-15)
        assert c.passed is passed
    assert profile.constraint("apme_rate").unit == "rad/s"
    assert profile.constraint("apme_acceleration").unit == "rad/s^2"
    assert profile.constraint("sas_aspect_angle").unit == "rad"
    assert rate_max / DEG == pytest.approx(0.195441, rel=1e-6)
    assert APME_ACCELERATION_LIMIT == pytest.approx(2.908882e-5, rel=1e-6)


def test_constraints_by_hand_slew_about_y():
    # 90 deg about Y with I_yy = 2000: alpha = 5e-5 rad/s^2, phi'max = sqrt(pi/2 * 5e-5) =
    # 8.8623e-3 rad/s = 0.50777 deg/s: just above the SADE level 6 limit.  No Sun direction, no
    # SAS constraint.
    phi_f, alpha = 90 * DEG, 0.1 / 2000
    profile = slew_profile([1.0, 0, 0, 0], from_axis_angle([0, 1.0, 0], phi_f), HAND_INERTIA,
                           0.1, np.eye(3), 30.0, [0, 0, 0], 0.1)
    sade = profile.constraint("sade_y_rate")
    assert sade.value == pytest.approx(math.sqrt(phi_f * alpha), rel=1e-9)
    assert sade.value / DEG == pytest.approx(0.50777, rel=1e-4)
    assert not sade.passed and sade.margin == pytest.approx(0.5 * DEG - sade.value, rel=1e-12)
    assert profile.constraint("apme_rate").value == sade.value
    assert [c.name for c in profile.constraints] == ["sade_y_rate", "apme_rate", "apme_acceleration"]
    with pytest.raises(KeyError):
        profile.constraint("sas_aspect_angle")


def test_fpap_rate_constraint_is_the_coast_rate():
    profile, _ = rosetta_slew(120 * DEG, kind="FPAP")
    coast = profile.alpha * (profile.t_on - profile.t_ramp)
    assert profile.constraint("apme_rate").value == pytest.approx(coast * np.abs(profile.euler_axis).max())
    assert np.abs(profile.rates).max() <= profile.constraint("apme_rate").value * (1 + 1e-12)


# ---------------------------------------------------------------- seeded random slews

def random_cases(count, seed=20260101):
    rng = np.random.default_rng(seed)
    for i in range(count):
        q_i = rng.normal(size=4)
        q_i /= np.linalg.norm(q_i)
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(10 * DEG, 2 * math.pi - 10 * DEG)
        h_rw = rng.uniform(-12.0, 12.0, size=3)                # N.m.s, wheel frame
        sun = rng.normal(size=3)
        sun /= np.linalg.norm(sun)
        inertia = SC_INERTIA * rng.uniform(0.85, 1.15)         # +/- 15 % (seed §13.1 accuracy)
        dt_s = float(rng.choice([1.0, 2.0, 5.0]))
        yield dict(q_initial=q_i, q_final=qmul(q_i, from_axis_angle(axis, angle)), sc_inertia=inertia,
                   omega_w0=h_rw / WHEEL_INERTIA, t_ramp=T_RAMP["FPAP" if i % 2 else "GSP"],
                   dt_s=dt_s, dt=dt_s / float(rng.choice([1.0, 2.0])), sun_direction=sun)


@pytest.mark.parametrize("case", list(random_cases(24)), ids=lambda c: f"tR{c['t_ramp']:g}-dts{c['dt_s']:g}")
def test_random_slews(case):
    profile = slew_profile(case["q_initial"], case["q_final"], case["sc_inertia"], WHEEL_INERTIA,
                           SC_TO_WHEEL, H_W_MAX, case["omega_w0"], T_W_MAX, t_ramp=case["t_ramp"],
                           dt_s=case["dt_s"], dt=case["dt"], sun_direction=case["sun_direction"])
    assert attitude_error(profile.quaternions[-1], case["q_final"]) < ATTITUDE_TOL
    assert np.abs(profile.wheel_rates).max() <= profile.wheel_rate_limit
    assert 0.0 < profile.euler_angle <= math.pi
    assert profile.angles[0] == 0.0 and profile.angles[-1] == pytest.approx(profile.euler_angle, abs=1e-14)
    assert np.all(np.abs(profile.accelerations) <= profile.alpha * (1 + 1e-12))
    assert profile.t_on >= 2 * profile.t_ramp
    t_min = minimum_slew_time(profile.t_ramp, profile.euler_angle, profile.alpha)
    steps = (profile.t_slew - t_min) / case["dt_s"]
    assert steps == pytest.approx(round(steps), abs=1e-8)
    if steps >= 0.5:                                            # the wheel bound set t_S: one step less fails
        t_before = profile.t_slew - case["dt_s"]
        t_on = on_time(t_before, profile.t_ramp, profile.euler_angle, profile.alpha)
        if t_on >= 2 * profile.t_ramp:
            times = np.append(np.arange(0.0, t_before, case["dt"]), t_before)
            _, rate, angle = euler_angle_profile(times, t_before, t_on, profile.t_ramp, profile.alpha,
                                                 profile.euler_angle)
            wheels = wheel_rates_seed(from_axis_angle(profile.euler_axis, angle), rate, case["sc_inertia"],
                                      WHEEL_INERTIA, SC_TO_WHEEL, case["omega_w0"], profile.euler_axis)
            assert np.abs(wheels).max() > profile.wheel_rate_limit
    # Continuous-time constraint values bound the sampled ones (and are reached within sampling).
    sun_body = rotate(qconj(profile.quaternions), case["sun_direction"])
    aspect = np.arccos(np.clip(sun_body[:, 0], -1.0, 1.0))
    sas = profile.constraint("sas_aspect_angle")
    assert aspect.max() <= sas.value + 1e-12
    assert aspect.max() >= sas.value - np.abs(profile.rates).max() * case["dt"] * 1.01 - 1e-12
    assert np.abs(profile.rates).max() <= profile.constraint("apme_rate").value * (1 + 1e-12)
    assert np.abs(profile.rates[:, 1]).max() <= profile.constraint("sade_y_rate").value * (1 + 1e-12) + 1e-18


# ---------------------------------------------------------------- errors

def test_ramp_too_long_for_a_short_slew():
    # 0.1 deg about Z: alpha = 0.1 / max|B I_SC z| = 6.98881e-6 rad/s^2, t_S,min = 49.98 s and
    # t_on = t_S/2 = 24.99 s < 2 t_R = 30 s.  t_R <= sqrt(phi/(2 alpha)) or a lower T_Wmax fits.
    with pytest.raises(AlgorithmInputError) as err:
        rosetta_slew(0.1 * DEG, axis=np.array([0, 0, 1.0]), kind="FPAP")
    assert str(err.value) == (
        "t_ramp too long for this slew: the on-time t_on = 24.9923 s of the shortest slew "
        "(t_S = 49.9847 s, phi_f = 0.1 deg, alpha = 6.98881e-06 rad/s^2) is below 2 t_ramp = 30 s "
        "(seed 000 §4.2.4.6): lower t_ramp to at most 11.1743 s or lower t_w_max to at most 0.055496 N.m")
    # Both suggested fixes work.
    rosetta_slew(0.1 * DEG, axis=np.array([0, 0, 1.0]), kind="FPAP", t_ramp=11.17)
    rosetta_slew(0.1 * DEG, axis=np.array([0, 0, 1.0]), kind="FPAP", t_w_max=0.0554)


def test_ramp_too_long_once_the_wheel_bound_stretches_the_slew():
    # With 13 N.m.s allowed the wheel bound needs t_S beyond 2 t_R + phi_f/(alpha t_R) = 362.1 s,
    # where t_on would fall below 2 t_R.
    with pytest.raises(AlgorithmInputError) as err:
        rosetta_slew(2 * DEG, axis=np.array([0, 0, 1.0]), kind="FPAP", h_w_max=13.0)
    assert str(err.value) == (
        "t_ramp too long for this slew: keeping the wheels within Omega_Wmax = 120.37 rad/s needs a "
        "slew longer than 362.139 s, where the on-time would fall below 2 t_ramp = 30 s (seed 000 "
        "§4.2.4.6): lower t_ramp or t_w_max, off-load the wheels (omega_w0) or raise h_w_max")


def test_wheels_beyond_the_limit_at_the_start():
    with pytest.raises(AlgorithmInputError) as err:
        rosetta_slew(60 * DEG, omega_w0=3 * OMEGA_W0)
    assert str(err.value) == (
        "omega_w0: the wheel speeds at the slew start (omega_w0) exceed Omega_Wmax = h_w_max / "
        "wheel_inertia = 277.778 rad/s whatever the slew time (wheel 3: 316.944 rad/s, the S/C being "
        "at rest there): off-load the wheels before the slew or raise h_w_max")


def test_no_slew_time_keeps_the_wheels_within_the_limit():
    # B = I, wheels at (240, 240, 0) rad/s, 90 deg about Z: at 45 deg the S/C sees them as
    # (339.4, 0, 0) rad/s > 300 whatever the rate (the rate term only acts on the Z wheel).
    with pytest.raises(AlgorithmInputError) as err:
        slew_profile([1.0, 0, 0, 0], from_axis_angle([0, 0, 1.0], math.pi / 2), HAND_INERTIA,
                     0.1, np.eye(3), 30.0, [240.0, 240.0, 0.0], 0.1, dt_s=10.0)
    assert str(err.value) == (
        "omega_w0: no slew time up to 10794.2 s keeps every wheel within Omega_Wmax = 300 rad/s: the "
        "initial wheel momentum seen from the turning S/C alone reaches 339.411 rad/s on wheel 1 at "
        "phi = 45 deg: off-load the wheels before the slew or raise h_w_max")


@pytest.mark.parametrize("kwargs, message", [
    (dict(q_final=[1.0, 0, 0, 0.1]),
     "q_final: expected a unit quaternion (|q| = 1 within 1e-06), got |q| = 1.00498756 (normalise it: "
     "q / numpy.linalg.norm(q))"),
    (dict(q_final=[1.0, 0, 0]),
     "q_final: expected a quaternion [q0, q1, q2, q3] (scalar first) of shape (4,), got shape (3,)"),
    (dict(q_final=[-1.0, 0, 0, 0]),
     "q_final: expected an attitude different from q_initial, got an Euler angle of 0 rad between "
     "them (nothing to slew)"),
    (dict(dt=2.0, dt_s=1.0),
     "dt: expected dt <= dt_s (seed 000 §4.2.2.4), got dt = 2 s > dt_s = 1 s (lower dt or raise dt_s)"),
    (dict(sc_to_wheel=[[1, 0, 0], [0, 1, 0], [0, 0, 0]]),
     "sc_to_wheel: expected an invertible S/C-to-wheel matrix B (the three wheels used during the "
     "slew must span the three axes), got a singular one (condition number inf)"),
    (dict(sc_inertia=[[1000, 10, 0], [0, 2000, 0], [0, 0, 3000]]),
     "sc_inertia: expected a symmetric inertia matrix (kg.m^2), got I - I^T up to 10 (use the same "
     "products of inertia above and below the diagonal)"),
    (dict(wheel_inertia=0.0), "wheel_inertia: expected a positive number (kg.m^2), got 0"),
    (dict(t_ramp=-1.0), "t_ramp: expected a number >= 0 (s), got -1"),
    (dict(omega_w0=[1.0, np.nan, 0.0]), "omega_w0: expected finite numbers, found NaN or infinity"),
    (dict(sun_direction=[1.0, 1.0, 0.0]),
     "sun_direction: expected a unit vector (|v| = 1 within 1e-06), got |v| = 1.41421356 (normalise "
     "it: v / numpy.linalg.norm(v))"),
])
def test_bad_input_messages(kwargs, message):
    args = dict(q_initial=[1.0, 0, 0, 0], q_final=from_axis_angle([0, 0, 1.0], 0.5), sc_inertia=SC_INERTIA,
                wheel_inertia=WHEEL_INERTIA, sc_to_wheel=SC_TO_WHEEL, h_w_max=H_W_MAX, omega_w0=OMEGA_W0,
                t_w_max=T_W_MAX)
    args.update(kwargs)
    with pytest.raises(AlgorithmInputError) as err:
        slew_profile(**args)
    assert str(err.value) == message


def test_slew_sequence_chains_single_axis_slews_on_one_grid():
    from fcp.algorithms.quaternion import angle_between, from_axis_angle, qmul
    from fcp.algorithms.slew import slew_sequence

    inertia = [[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]]  # RO-MMT-TN-2180 §13.4.2
    b = [[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]]  # RO-MMT-TN-2180 §14.3.1
    angles = np.radians([30.0, 20.0, 30.0])
    seq = slew_sequence([1, 0, 0, 0], np.eye(3), angles, inertia, 0.108, b, 30.0, [80.9, 102.0, 105.6], 0.1,
                        sun_direction=[1, 0, 0])
    assert np.all(np.diff(seq.times) == 1.0)  # one uniform grid, each slew held to the next grid point
    expected = [1.0, 0.0, 0.0, 0.0]
    for axis, angle in zip(np.eye(3), angles):
        expected = qmul(expected, from_axis_angle(axis, angle))
    assert angle_between(seq.quaternions[-1], expected) < 1e-9
    # each slew starts from the wheel speeds and attitude the previous one ends with
    for first, second in zip(seq.profiles, seq.profiles[1:]):
        assert np.allclose(second.wheel_rates[0], first.wheel_rates[-1], atol=1e-9)
        assert angle_between(second.quaternions[0], first.quaternions[-1]) < 1e-12
    # the reported constraints are the worst of the slews
    for c in seq.constraints:
        assert c.value == max(p.constraint(c.name).value for p in seq.profiles)
    assert seq.t_slew == sum(math.ceil(p.t_slew) for p in seq.profiles)
