"""Thrusters (RO-MMT-TN-2180 chapters 9, 10): the representative 2x12 geometry has the properties RO-MMT-TN-2180
§9.1/§9.2.1 states; the exact LP core equals HiGHS on every direction of a coarse map; actuation
tables and ratio vectors satisfy A x = b, x >= 0, max(x) = 1."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from scipy.optimize import linprog

from fcp.algorithms import _thrusters_efficiency, _thrusters_lp
from fcp.algorithms import thrusters as thr
from fcp.algorithms.errors import AlgorithmInputError

from tests.conftest import REPO

SC = yaml.safe_load((REPO / "procedures" / "rosetta" / "spacecraft.yaml").read_text())["data"]
THR = SC["thrusters"]
COM = np.array(SC["mass_properties"]["com_bol"]["value"])


def config(used="A" * 12, com=COM):
    t, p, d = thr.select_thrusters(used, THR["thrust"]["value"], THR["thrust_pos"]["value"],
                                   THR["thrust_dir"]["value"])
    return thr.configuration_matrix(t, p, d, com)


def highs(a, b):
    res = linprog(np.ones(a.shape[1]), A_eq=a, b_eq=b, bounds=(0, None), method="highs")
    return res if res.status == 0 else None


TORQUES = [s * np.eye(3)[k] for s in (-1.0, 1.0) for k in range(3)]


# --- geometry ---------------------------------------------------------------------------------

def test_the_geometry_is_marked_representative_and_has_unit_directions():
    assert THR["thrust_pos"]["representative"] and THR["thrust_dir"]["representative"]
    dirs = np.array(THR["thrust_dir"]["value"])
    np.testing.assert_allclose(np.linalg.norm(dirs, axis=1), 1.0, atol=1e-8)


@pytest.mark.parametrize("used", ["A" * 12, "B" * 12])
def test_the_eight_tilted_thrusters_give_pure_torques_about_every_axis(used):
    a = config(used)[:, :8]
    for torque in TORQUES:
        b = np.concatenate([np.zeros(3), torque])
        assert highs(a, b) is not None, torque


@pytest.mark.parametrize("quad", THR["quadruplets"]["value"])
def test_each_quadruplet_gives_three_axis_torque_and_sits_on_one_body_side(quad):
    a = config()
    cols = [q - 1 for q in quad]
    for torque in TORQUES:
        assert highs(a[3:, cols], torque) is not None, (quad, torque)
    pos = np.array(THR["thrust_pos"]["value"])[cols]
    # one body side: one coordinate has the same sign for the four thrusters
    assert any(np.all(np.sign(pos[:, k] - COM[k]) == np.sign(pos[0, k] - COM[k])) for k in range(3))


def test_pods_9_to_12_are_on_the_minus_z_face_thrusting_plus_z():
    pos, dirs = np.array(THR["thrust_pos"]["value"]), np.array(THR["thrust_dir"]["value"])
    for branch in (0, 12):
        idx = np.arange(8, 12) + branch
        np.testing.assert_array_equal(dirs[idx], [[0.0, 0.0, 1.0]] * 4)
        assert np.all(pos[idx, 2] == pos[:, 2].min())
    # 3/4/5/6 thrust towards +Z with the burn, 1/2/7/8 against it (seed §9.2.4.3)
    assert np.all(dirs[[2, 3, 4, 5], 2] > 0) and np.all(dirs[[0, 1, 6, 7], 2] < 0)


def test_tdc_table_is_the_seeds():
    assert THR["tdc"]["value"] == [1] * 4 + [2] * 4 + [3] * 4


# --- selection and configuration matrix -----------------------------------------------------------

def test_selection_takes_b_from_the_second_half_and_zero_for_an_empty_pod():
    t, p, d = thr.select_thrusters("AABA0AAAAAAA", THR["thrust"]["value"], THR["thrust_pos"]["value"],
                                   THR["thrust_dir"]["value"])
    pos = np.array(THR["thrust_pos"]["value"])
    np.testing.assert_array_equal(p[2], pos[14])
    np.testing.assert_array_equal(p[0], pos[0])
    assert t[4] == 0 and np.all(p[4] == 0) and np.all(d[4] == 0)
    assert thr.numb_thr("AABA0AAAAAAA") == 7 and thr.numb_thr(["A"] * 12) == 8


def test_configuration_matrix_columns_are_force_then_torque_about_the_com():
    rng = np.random.default_rng(1)
    pos = rng.normal(size=(5, 3))
    dirs = rng.normal(size=(5, 3))
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    thrust = rng.uniform(5, 10, 5)
    com = rng.normal(size=3)
    a = thr.configuration_matrix(thrust, pos, dirs, com)
    assert a.shape == (6, 5)
    for i in range(5):
        f = thrust[i] * dirs[i]
        np.testing.assert_allclose(a[:3, i], f)
        # torque about the CoM = torque about the origin - com x F
        np.testing.assert_allclose(a[3:, i], np.cross(pos[i], f) - np.cross(com, f), atol=1e-12)


def test_bad_inputs_have_one_clear_message():
    with pytest.raises(AlgorithmInputError, match=r"used_thr: expected 12 elements each 'A', 'B' or '0'"):
        thr.select_thrusters("AAAC", THR["thrust"]["value"], THR["thrust_pos"]["value"],
                             THR["thrust_dir"]["value"])
    with pytest.raises(AlgorithmInputError, match=r"directions: expected unit vectors.*thrusters \[1\]"):
        thr.configuration_matrix([10.0], [[0, 0, 0]], [[1.0, 1.0, 0]], [0, 0, 0])
    with pytest.raises(AlgorithmInputError, match=r"positions: expected shape \(2, 3\)"):
        thr.configuration_matrix([10.0, 10.0], [[0, 0, 0]], [[1.0, 0, 0]] * 2, [0, 0, 0])


# --- min on ratio ----------------------------------------------------------------------------------

@pytest.mark.parametrize("alpha,beta,frc,period", [(0.002, 0.010, 0.05, 1.5), (0.003, 0.008, 1.0, 1.0),
                                                   (0.0, 0.0, 1.0, 0.125)])
def test_min_on_ratio_solves_the_efficiency_model(alpha, beta, frc, period):
    m = 0.005
    r = thr.min_on_ratio(m, alpha, beta, frc, period)
    u = frc * period * r
    assert u * (u + alpha) / (u + beta) == pytest.approx(m, rel=1e-12)
    assert u > 0


def test_min_on_ratio_refuses_a_zero_period():
    with pytest.raises(AlgorithmInputError, match=r"ctrl_period: expected a value > 0 s, got 0"):
        thr.min_on_ratio(0.005, 0.002, 0.01, 1.0, 0.0)


# --- exact LP core vs HiGHS ------------------------------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("n", [8, 12])
def test_efficiency_map_equals_highs_on_every_direction_of_a_coarse_map(n):
    a = config()[:, :n]
    eff = thr.efficiency_map(a, step_deg=10.0)
    az, el = thr.grid_angles(10.0)
    assert eff.shape == (36, 18)
    for i, azimuth in enumerate(az):
        for j, elevation in enumerate(el):
            f = _thrusters_efficiency._unit_directions(np.array(azimuth), np.array(elevation))
            res = highs(a, np.concatenate([f, np.zeros(3)]))
            if res is None:
                assert eff[i, j] == 0.0
            else:
                assert eff[i, j] == pytest.approx(1.0 / res.fun, rel=1e-9), (azimuth, elevation)


@pytest.mark.slow
def test_efficiency_map_of_a_reduced_configuration_equals_highs_including_infeasible_directions():
    a = config("AA0AA0AAAAAA")[:, :8]       # pods 3 and 6 empty: zero columns
    eff = thr.efficiency_map(a, step_deg=20.0)
    az, el = thr.grid_angles(20.0)
    zeros = 0
    for i, azimuth in enumerate(az):
        for j, elevation in enumerate(el):
            f = _thrusters_efficiency._unit_directions(np.array(azimuth), np.array(elevation))
            res = highs(a, np.concatenate([f, np.zeros(3)]))
            ref = 0.0 if res is None else 1.0 / res.fun
            assert eff[i, j] == pytest.approx(ref, rel=1e-9, abs=1e-12)
            zeros += ref == 0.0
    assert zeros > 0


def test_the_min_on_ratio_rule_only_removes_directions():
    a = config()[:, :8]
    free = thr.efficiency_map(a, step_deg=10.0)
    ruled = thr.efficiency_map(a, min_on_ratio=0.3, step_deg=10.0)
    assert np.all((ruled == 0) | (ruled == free))
    assert np.count_nonzero(ruled == 0) > np.count_nonzero(free == 0)


def test_map_shape_at_one_degree_and_progress_is_called():
    calls = []
    eff = thr.efficiency_map(config()[:, :8], progress=lambda done, total: calls.append((done, total)))
    assert eff.shape == (360, 180)
    assert calls[-1] == (360.0, 360.0) and len(calls) > 1


def test_step_must_divide_180():
    with pytest.raises(AlgorithmInputError, match="step_deg: expected a divisor of 180 deg"):
        thr.efficiency_map(config()[:, :8], step_deg=7.0)


@pytest.mark.slow
def test_solve_lp_matches_highs_and_satisfies_the_constraints_exactly():
    a = config()[:, :8]
    for torque in TORQUES:
        b = np.concatenate([np.zeros(3), torque])
        sol = thr.solve_lp(a, b)
        ref = highs(a, b)
        assert sol.feasible and sol.cost == pytest.approx(ref.fun, rel=1e-9)
        assert sol.highs_cost == pytest.approx(ref.fun, rel=1e-7)
        np.testing.assert_allclose(a @ sol.x, b, atol=1e-13)
        assert np.all(sol.x >= 0)


def test_degenerate_optima_resolve_to_the_lexicographically_first_basis():
    # thrusters 1 and 2 identical: two optimal vertices, the first one is kept on every run
    a = np.array([[1.0, 1.0, -1.0], [0.0, 0.0, 0.0]])[:1]
    first = thr.solve_lp(a, [1.0])
    again = thr.solve_lp(a, [1.0])
    np.testing.assert_array_equal(first.x, [1.0, 0.0, 0.0])
    assert first.x.tobytes() == again.x.tobytes()


# --- optimum directions ----------------------------------------------------------------------------

def test_optimum_directions_are_local_maxima_at_least_as_good_as_the_map():
    a = config()[:, :8]
    eff = thr.efficiency_map(a, step_deg=5.0)
    optima = thr.optimum_directions(a, step_deg=5.0, eff=eff)
    directions = np.array([o.direction for o in optima])
    # near +-X and +-Y (the seed's example) and near +-Z for this geometry
    for axis in np.vstack([np.eye(3), -np.eye(3)]):
        assert np.max(directions @ axis) > np.cos(np.radians(3.0)), axis
    for o in optima:
        exact = 1.0 / highs(a, np.concatenate([o.direction, np.zeros(3)])).fun
        assert o.efficiency == pytest.approx(exact, rel=1e-9)
        # at least as good as the map's local maximum it was refined from (grid within 5 deg)
        az, el = np.meshgrid(*thr.grid_angles(5.0), indexing="ij")
        grid = _thrusters_efficiency._unit_directions(az, el)
        near = np.einsum("i,ijk->jk", o.direction, grid) > np.cos(np.radians(5.0))
        assert o.efficiency >= eff[near].max()
        # no better direction in a small cone around it
        rng = np.random.default_rng(0)
        around = o.direction[:, None] + 0.01 * rng.normal(size=(3, 200))
        around /= np.linalg.norm(around, axis=0)
        assert np.all(_thrusters_efficiency._efficiency(_thrusters_lp._BasisSet(a), around, 0.0) <= o.efficiency * (1 + 1e-12))


# --- thrust ratio vector ---------------------------------------------------------------------------

def test_thrust_ratio_vector_gives_the_direction_with_zero_torque():
    a = config()[:, :8]
    d = np.array([0.3, -0.5, 0.8])
    res = thr.thrust_ratio_vector(a, d)
    x = np.asarray(res)
    assert res.achievable and res.warning is None and np.max(x) == 1.0 and np.all(x >= 0)
    np.testing.assert_allclose(res.residual_torque, 0.0, atol=1e-12)
    f = a[:3] @ x
    np.testing.assert_allclose(f / np.linalg.norm(f), d / np.linalg.norm(d), atol=1e-12)
    ref = highs(a, np.concatenate([d / np.linalg.norm(d), np.zeros(3)]))
    assert res.efficiency == pytest.approx(1.0 / ref.fun, rel=1e-9)


def test_forcing_rule_sets_small_ratios_to_the_closest_of_zero_and_min_on_ratio():
    a = config()[:, :8]
    d = np.array([1.0, 0.4, 0.3])
    free = np.asarray(thr.thrust_ratio_vector(a, d))
    small = np.sort(free[(free > 0) & (free < 1)])
    assert small.size >= 2
    threshold = float(small[-1]) + 0.5 * (1.0 - float(small[-1]))   # all small ones forced
    res = thr.thrust_ratio_vector(a, d, min_on_ratio=threshold)
    assert not res.achievable and "not achievable" in res.warning
    for i in res.forced:
        expected = 0.0 if free[i] < threshold / 2 else threshold
        assert res.ratios[i] == expected
    np.testing.assert_allclose(res.residual_torque, a[3:] @ res.ratios)
    assert np.linalg.norm(res.residual_torque) > 0


def test_a_direction_the_configuration_cannot_give_is_a_clear_error():
    a = config()[:, [0, 1, 2, 3]]
    with pytest.raises(AlgorithmInputError, match="with zero torque is not achievable"):
        thr.thrust_ratio_vector(a, [0.0, 1.0, 0.0])


# --- §9.2.4.2 / §9.2.4.3 RCS_ORB parameters, §10.2 ------------------------------------------------

def rcs(nom="A" * 12, red="B" * 12, **kw):
    return thr.rcs_orb_parameters(nom, red, THR["thrust"]["value"], THR["thrust_pos"]["value"],
                                  THR["thrust_dir"]["value"], COM, THR["min_on_time"]["value"],
                                  THR["efficiency_cold"]["value"], THR["efficiency_hot"]["value"],
                                  THR["tdc"]["value"], **kw)


AXIS_TARGETS = [(-1, 0), (-1, 1), (-1, 2), (1, 0), (1, 1), (1, 2)]   # -X -Y -Z +X +Y +Z


@pytest.mark.slow
@pytest.mark.parametrize("nom", ["A" * 12, "AABAAAAAAAAA"])
def test_every_actuation_table_gives_the_demanded_pure_torque_at_highs_optimum(nom):
    p = rcs(nom).nom
    a = config(nom)[:, :8]
    for i, (sign, axis) in enumerate(AXIS_TARGETS):
        x = p["act_table_full"][:, i]
        assert np.max(x) == 1.0 and np.all(x >= 0)
        np.testing.assert_allclose(a[:3] @ x, 0.0, atol=1e-12)
        torque = a[3:] @ x
        scale = sign * torque[axis]
        assert scale > 0
        np.testing.assert_allclose(torque, scale * sign * np.eye(3)[axis], atol=1e-12)
        b = np.concatenate([np.zeros(3), sign * np.eye(3)[axis]])
        assert x.sum() / scale == pytest.approx(highs(a, b).fun, rel=1e-9)
        # max torques are the diagonal of the tables' torques
        assert (p["max_neg_trq"] if sign < 0 else p["max_pos_trq"])[0, axis] == pytest.approx(torque[axis])
    assert p["act_table_torque_only"] == ()


def test_null_space_descent_vectors_are_orthogonal_to_the_constraint_rows():
    p = rcs().nom
    a = config()
    np.testing.assert_allclose(a[:, :8] @ p["descent_vect"], 0.0, atol=1e-12)
    assert np.linalg.norm(p["descent_vect"]) > 0
    for i in range(4):
        keep = [k for k in range(4) if k != i]
        np.testing.assert_allclose(p["aburn"][:, keep] @ p["optim_2nd_mat"][:, i], 0.0, atol=1e-12)
        assert np.linalg.norm(p["optim_2nd_mat"][:, i]) > 0


def test_burn_tables_give_the_demanded_torques():
    p = rcs().nom
    a = config()
    # aburn: X/Y torques of the three other -Z thrusters
    for i in range(4):
        others = [8 + k for k in range(4) if k != i]
        np.testing.assert_allclose(p["aburn"][:, i], a[3:5, others].sum(axis=1))
    targets = np.array([[-1.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0]])
    for i in range(4):
        x = p["burn_act_table_xy"][:, i]
        assert np.max(x) == 1.0 and np.all(x >= 0)
        t = p["aburn"] @ x
        scale = t @ targets[:, i]
        np.testing.assert_allclose(t, scale * targets[:, i], atol=1e-12)
        assert x.sum() / scale == pytest.approx(highs(p["aburn"], targets[:, i]).fun, rel=1e-9)
    np.testing.assert_allclose(p["max_neg_trq"][1, :2], [(p["aburn"] @ p["burn_act_table_xy"])[0, 0],
                                                         (p["aburn"] @ p["burn_act_table_xy"])[1, 2]])
    # Z table: thrusters 3-6 only, no transverse force, -Z then +Z
    z = p["burn_act_table_z_full"]
    assert np.all(z[[0, 1, 6, 7]] == 0) and np.all(z.max(axis=0) == 1.0)
    np.testing.assert_allclose(a[:2, :8] @ z, 0.0, atol=1e-12)
    tz = a[5, :8] @ z
    assert tz[0] < 0 < tz[1] and p["max_neg_trq"][1, 2] == tz[0] and p["max_pos_trq"][1, 2] == tz[1]


def test_min_impulses_use_the_inverted_efficiency_models_and_the_deadband_factor():
    r = rcs()
    for row, (alpha, beta), t_on in ((0, THR["efficiency_cold"]["value"], r.t_on_cold),
                                     (1, THR["efficiency_hot"]["value"], r.t_on_hot)):
        assert t_on * (t_on + alpha) / (t_on + beta) == pytest.approx(THR["min_on_time"]["value"], rel=1e-12)
        np.testing.assert_allclose(r.nom["min_neg_imp"][row], r.nom["max_neg_trq"][0] * t_on)
        np.testing.assert_allclose(r.nom["min_pos_imp"][row], r.nom["max_pos_trq"][0] * t_on)
    neg, pos = r.nom["max_neg_trq"], r.nom["max_pos_trq"]
    assert r.bfp_deadband_factor == min(neg[1, 2] / neg[0, 2], pos[1, 2] / pos[0, 2])
    assert 0 < r.bfp_deadband_factor < 1


def test_empty_pods_are_moved_to_the_end():
    nom = "A0AAAAAAAAAA"
    p = rcs(nom).nom
    assert p["numb_thr"] == 7
    assert np.all(p["act_table_full"][1] == 0)
    np.testing.assert_array_equal(p["act_table"][:7], p["act_table_full"][[0, 2, 3, 4, 5, 6, 7]])
    assert np.all(p["act_table"][7] == 0) and p["optim_1st_vect"][7] == 0
    np.testing.assert_array_equal(p["optim_1st_vect"][:7], p["descent_vect"][[0, 2, 3, 4, 5, 6, 7]])


def test_a_single_quadruplet_falls_back_to_torque_only_tables():
    p = rcs("AAAA0000AAAA", burn_z_thrusters=()).nom
    assert p["act_table_torque_only"] and np.all(p["burn_act_table_z"] == 0)
    a = config("AAAA0000AAAA")[:, :8]
    for i, (sign, axis) in enumerate(AXIS_TARGETS):
        t = a[3:] @ p["act_table_full"][:, i]
        assert sign * t[axis] > 0
        np.testing.assert_allclose(np.delete(t, axis), 0.0, atol=1e-12)


def test_too_many_failed_thrusters_is_a_clear_error_naming_the_axis_and_sign():
    with pytest.raises(AlgorithmInputError, match=r"nom configuration: used_thr: the configuration A00000AAAAAA cannot "
                                                  r"give a [-+][XYZ] torque with its tilted thrusters"):
        rcs("A00000AAAAAA", burn_z_thrusters=())


def test_burn_parameters_need_the_four_minus_z_thrusters():
    with pytest.raises(AlgorithmInputError, match=r"the burn parameters need the four -Z thrusters 9-12.*\[10\]"):
        thr.burn_parameters(config("AAAAAAAAA0AA"))


def test_configuration_warnings_for_a_shared_thruster_and_tdc():
    assert rcs().warnings == ()
    w = thr.configuration_warnings("AABAAAAAAAAA", "BBBBBBBBBBBB")
    assert len(w) == 2 and "share thrusters ['3B']" in w[0] and "share TDC modules ['TDC1B']" in w[1]
    w = thr.configuration_warnings("AA0AAAAAAAAA", "BBABBBBBBBBB")
    assert len(w) == 1 and "TDC1A" in w[0]


def test_burn_disturbing_torque_is_the_minus_z_torques_times_the_blow_down_factor():
    a = config()
    pos = np.array(THR["thrust_pos"]["value"])[8:12]
    force = 10.0 * np.array(THR["thrust_dir"]["value"])[8:12]
    expected = np.cross(pos - COM, force).sum(axis=0)
    np.testing.assert_allclose(thr.burn_disturbing_torque(a), expected, atol=1e-12)
    np.testing.assert_allclose(thr.burn_disturbing_torque(a, 0.8), 0.8 * expected, atol=1e-12)
    # a CoM on the axis of symmetry of the -Z pods gives no X/Y disturbance
    centred = config(com=[0.0, 0.0, 1.2])
    np.testing.assert_allclose(thr.burn_disturbing_torque(centred), 0.0, atol=1e-12)
