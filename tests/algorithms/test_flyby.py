"""algorithms/flyby.py (RO-MMT-TN-2180 §6): simulated fly-by geometry -> AFM parameters -> the commanded
Z_ast points at the asteroid at AFM entry and exit."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import flyby
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import from_axis_angle, mat2qua, qconj, qmul, rotate, to_matrix

RNG = np.random.default_rng(6)
D_MIN = 3000e3  # m (Steins: 800 km, Lutetia: 3000 km)
V_REL = 15e3  # m/s
T_CA = 10_000.0


def _unit(v):
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def _encounter():
    """Relative S/C position wrt the asteroid r(t) = r_CA + V_rel (t - t_CA), r_CA perpendicular to V_rel."""
    v = _unit(RNG.normal(size=3)) * V_REL
    r_ca = np.cross(v, RNG.normal(size=3))
    r_ca = _unit(r_ca) * D_MIN
    return v, r_ca


def _los(v, r_ca, t):
    return _unit(-(r_ca + v * (t - T_CA)))


def _z_ast(tilt_deg):
    return _unit([math.radians(tilt_deg), -0.5 * math.radians(tilt_deg), 1.0])


@pytest.mark.parametrize("eps", [1, -1])
@pytest.mark.parametrize("tilt_deg", [0.0, 1.5])
def test_z_ast_on_the_line_of_sight_at_entry_and_exit(eps, tilt_deg):
    for _ in range(10):
        v, r_ca = _encounter()
        t_entry, t_exit = T_CA - RNG.uniform(600, 3600), T_CA + RNG.uniform(600, 3600)
        z_ast = _z_ast(tilt_deg)
        q_sc_rast = flyby.rast_quaternion(z_ast)
        # the plane from a LOS measured an hour before, as the navigation camera gives it
        q_ri = flyby.flyby_plane_quaternion(v, _los(v, r_ca, T_CA - 3600.0), eps)
        q_init = flyby.afm_entry_quaternion(q_sc_rast, q_ri, D_MIN, V_REL, t_entry, T_CA, eps)
        q_exit = flyby.afm_exit_quaternion(q_sc_rast, q_ri, D_MIN, V_REL, t_exit, T_CA, eps)
        assert np.allclose(rotate(q_init, z_ast), _los(v, r_ca, t_entry), atol=1e-9)
        assert np.allclose(rotate(q_exit, z_ast), _los(v, r_ca, t_exit), atol=1e-9)
        # Y_ast (close to Y_SC) is the plane normal all along: entry and exit differ by a rotation about it
        y_ast_j2000 = rotate(q_init, rotate(q_sc_rast, [0, 1, 0]))
        assert np.allclose(y_ast_j2000, rotate(q_exit, rotate(q_sc_rast, [0, 1, 0])), atol=1e-9)
        assert abs(float(np.dot(y_ast_j2000, v))) < 1e-9 * V_REL


def test_the_seeds_rows_for_m_sc_rast_would_miss_the_asteroid():
    """§6.2.4 prints M_SC/Rast with X_ast, Y_ast, Z_ast as rows: it doubles the payload misalignment."""
    v, r_ca = _encounter()
    z_ast = _z_ast(1.5)
    x = _unit(np.cross([0, 1, 0], z_ast))
    rows = mat2qua(np.vstack([x, np.cross(z_ast, x), z_ast]))
    q_ri = flyby.flyby_plane_quaternion(v, _los(v, r_ca, 0.0), 1)
    q_init = flyby.afm_entry_quaternion(rows, q_ri, D_MIN, V_REL, 5000.0, T_CA, 1)
    miss = math.acos(float(np.dot(rotate(q_init, z_ast), _los(v, r_ca, 5000.0))))
    tilt = math.acos(float(z_ast[2]))
    assert math.isclose(miss, 2 * tilt, rel_tol=1e-3)


def test_rast_frame_y_closest_to_sc_y():
    z_ast = _z_ast(2.0)
    m = to_matrix(flyby.rast_quaternion(z_ast))
    assert np.allclose(m[:, 2], z_ast) and abs(m[1, 0]) < 1e-15  # X_ast = Y_SC x Z_ast is perpendicular to Y_SC
    assert m[1, 1] == pytest.approx(math.sqrt(1 - z_ast[1] ** 2))


def test_flyby_plane_axes():
    v, r_ca = _encounter()
    los = _los(v, r_ca, 0.0)
    for eps in (1, -1):
        m = to_matrix(flyby.flyby_plane_quaternion(v, los, eps)).T  # columns: Ri axes in J2000
        assert np.allclose(m[:, 0], _unit(v))
        assert np.allclose(m[:, 1], eps * _unit(np.cross(los, v)))
        assert np.allclose(m[:, 2], np.cross(m[:, 0], m[:, 1]))


def test_tracking_angles_of_the_seed():
    d, v, dt = D_MIN, V_REL, 1800.0
    assert flyby.tracking_angle(d, v, T_CA - dt, T_CA, 1) == pytest.approx(math.atan(d / (v * dt)))
    alpha_n = flyby.tracking_angle(d, v, T_CA + dt, T_CA, -1)
    assert alpha_n == pytest.approx(-(math.pi - math.atan(d / (v * dt))))
    assert math.pi / 2 < abs(alpha_n) < math.pi


@pytest.mark.parametrize("i_deg", [-4.0, -2.0, 3.0])
def test_exit_with_inclination_turns_the_plane_about_v_rel(i_deg):
    v, r_ca = _encounter()
    q_sc_rast = flyby.rast_quaternion(_z_ast(1.0))
    q_ri = flyby.flyby_plane_quaternion(v, _los(v, r_ca, 0.0), 1)
    t_exit = T_CA + 1200.0
    nominal = flyby.afm_exit_quaternion(q_sc_rast, q_ri, D_MIN, V_REL, t_exit, T_CA, 1)
    tilted = flyby.afm_exit_quaternion(q_sc_rast, q_ri, D_MIN, V_REL, t_exit, T_CA, 1, inclination=math.radians(i_deg))
    # the difference is a rotation by -i about V_rel (in J2000): tilted = R(V_rel, -i) nominal
    difference = qmul(tilted, qconj(nominal))
    expected = from_axis_angle(_unit(v), -math.radians(i_deg))
    assert np.allclose(difference, expected, atol=1e-12) or np.allclose(difference, -expected, atol=1e-12)
    z = rotate(tilted, _z_ast(1.0))
    assert float(np.dot(z, _unit(v))) == pytest.approx(math.cos(flyby.tracking_angle(D_MIN, V_REL, t_exit, T_CA, 1)))


def test_asteroid_on_the_velocity_line_is_an_error_naming_the_date():
    with pytest.raises(AlgorithmInputError) as error:
        flyby.flyby_plane_quaternion([1, 0, 0], [-2, 0, 0], 1, date="2008-09-05T18:38:20Z")
    assert str(error.value) == (
        "los, v_rel: the asteroid is on the velocity line at 2008-09-05T18:38:20Z (angle between LOS and V_rel "
        "0.0000 deg from 0/180): no fly-by plane is defined; use a LOS measured further from the velocity direction, or "
        "check the relative velocity")


def test_bad_inputs_messages():
    q = np.array([1.0, 0, 0, 0])
    with pytest.raises(AlgorithmInputError, match=r"^t_entry: expected a date before the closest approach"):
        flyby.afm_entry_quaternion(q, q, D_MIN, V_REL, T_CA + 1, T_CA, 1)
    with pytest.raises(AlgorithmInputError, match=r"^eps_geom: expected \+1 or -1"):
        flyby.afm_entry_quaternion(q, q, D_MIN, V_REL, 0.0, T_CA, 0)
    with pytest.raises(AlgorithmInputError, match=r"^inclination: expected \|i\| <= 4 deg"):
        flyby.afm_exit_quaternion(q, q, D_MIN, V_REL, T_CA + 10, T_CA, 1, inclination=math.radians(5))
    with pytest.raises(AlgorithmInputError, match=r"^d_min: expected a positive norm"):
        flyby.afm_entry_quaternion(q, q, 0.0, V_REL, 0.0, T_CA, 1)
    with pytest.raises(AlgorithmInputError, match=r"^z_ast: expected an axis away from the S/C Y axis"):
        flyby.rast_quaternion([0, 1, 0])


def test_vectors_are_taken_for_their_norms():
    v, r_ca = _encounter()
    q_ri = flyby.flyby_plane_quaternion(v, _los(v, r_ca, 0.0), 1)
    q = np.array([1.0, 0, 0, 0])
    assert np.array_equal(flyby.afm_entry_quaternion(q, q_ri, r_ca, v, 5000.0, T_CA, 1),
                          flyby.afm_entry_quaternion(q, q_ri, float(np.linalg.norm(r_ca)), float(np.linalg.norm(v)), 5000.0, T_CA, 1))
