"""Quaternion conventions (those of fcp.algorithms.quaternion, RO-MMT-TN-2180 §3.3.3.2), each against scipy's Rotation.

scipy stores quaternions scalar LAST: ``[x, y, z, w]``; ours are scalar first.  Its
``Rotation.as_matrix()`` is our ``to_matrix`` (columns = rotated frame's axes), its ``r1 * r2``
our ``qmul``, its ``apply`` our ``rotate``, and its ``as_rotvec()`` our ``axis * angle``.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import (axis_angle, canonical, from_axis_angle, mat2qua, qconj, qmul,
                                   rotate, to_matrix)

RAD = 1.0
EXACT = 1e-12          # matrices and quaternion components (dimensionless), ~ 1e-12 rad
ANGLE_TOL = 1e-9 * RAD
N_RANDOM = 10_000


def scalar_first(xyzw):
    return np.asarray(xyzw)[..., [3, 0, 1, 2]]


def scalar_last(q):
    return np.asarray(q)[..., [1, 2, 3, 0]]


def random_unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@pytest.fixture(scope="module")
def rotations():
    """10,000 uniform random rotations plus 2,000 within 1e-2 rad of 180 deg, 12 at 180 deg
    exactly about the coordinate axes and their diagonals (where three pivots tie or vanish),
    and the identity."""
    rng = np.random.default_rng(20240614)
    uniform = Rotation.random(N_RANDOM, random_state=rng)
    axes = random_unit_vectors(rng, 2000)
    near_pi = np.pi - rng.uniform(0.0, 1e-2, size=2000)
    special_axes = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1],
                             [1, 1, 1], [-1, 1, 1], [1, -1, 1], [1, 1, -1], [2, 1, 0], [0, 1, 3]], float)
    special_axes /= np.linalg.norm(special_axes, axis=-1, keepdims=True)
    rotvecs = np.concatenate([uniform.as_rotvec(), axes * near_pi[:, None], special_axes * np.pi,
                              np.zeros((1, 3))])
    return Rotation.from_rotvec(rotvecs)


def seed_pivot_branch(m):
    """i0 of RO-MMT-TN-2180 §3.3.3.2 steps 1-2, recomputed independently of the module."""
    d = np.diagonal(m, axis1=-2, axis2=-1)
    pivots = np.abs(np.stack([1 + d[:, 0] + d[:, 1] + d[:, 2], 1 + d[:, 0] - d[:, 1] - d[:, 2],
                              1 - d[:, 0] + d[:, 1] - d[:, 2], 1 - d[:, 0] - d[:, 1] + d[:, 2]], -1))
    return np.argmax(pivots, axis=-1)


def same_attitude(p, q, atol=EXACT):
    """p == q or p == -q, row by row."""
    return np.all(np.minimum(np.abs(p - q).max(-1), np.abs(p + q).max(-1)) <= atol)


# ---------------------------------------------------------------- mat2qua / to_matrix

def test_to_matrix_matches_scipy(rotations):
    q = scalar_first(rotations.as_quat())
    np.testing.assert_allclose(to_matrix(q), rotations.as_matrix(), atol=EXACT)


def test_mat2qua_inverts_to_matrix(rotations):
    m = rotations.as_matrix()
    np.testing.assert_allclose(to_matrix(mat2qua(m)), m, atol=EXACT)


def test_mat2qua_matches_scipy_up_to_sign(rotations):
    q = mat2qua(rotations.as_matrix())
    assert same_attitude(q, scalar_first(rotations.as_quat()))
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=EXACT)


def test_mat2qua_hits_every_pivot_branch(rotations):
    m = rotations.as_matrix()
    branch = seed_pivot_branch(m)
    counts = np.bincount(branch, minlength=4)
    assert np.all(counts >= 100), counts
    # The seed's branch i0 sets Q_i0 = sqrt(P_i0)/2 > 0: the sign of the output shows the branch
    # was taken, and each branch inverts to_matrix.
    q = mat2qua(m)
    assert np.all(q[np.arange(len(q)), branch] > 0.0)
    for i0 in range(4):
        np.testing.assert_allclose(to_matrix(q[branch == i0]), m[branch == i0], atol=EXACT)


def test_mat2qua_pivot_ties_go_to_the_first_branch():
    # 180 deg about (1, 1, 0)/sqrt 2: P1 = P2 = 2 are the largest; the seed's strict ">" keeps i0 = 1.
    m = Rotation.from_rotvec(np.pi * np.array([1, 1, 0]) / np.sqrt(2)).as_matrix()
    q = mat2qua(m)
    np.testing.assert_allclose(q, [0, np.sqrt(0.5), np.sqrt(0.5), 0], atol=EXACT)


def test_mat2qua_columns_are_frame_b_axes_in_frame_a():
    # Seed §3.3.3.1 step 7: M = [X_sc Y_sc Z_sc], the S/C axes in the inertial frame, gives the
    # S/C attitude: rotating the S/C unit axes by Q_att gives back those inertial directions.
    rng = np.random.default_rng(7)
    x = random_unit_vectors(rng, 1)[0]
    y = np.cross(random_unit_vectors(rng, 1)[0], x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    q = mat2qua(np.column_stack([x, y, z]))
    np.testing.assert_allclose(rotate(q, np.eye(3)), [x, y, z], atol=EXACT)


def test_mat2qua_vectorised_over_leading_dimensions(rotations):
    m = rotations[:24].as_matrix().reshape(2, 3, 4, 3, 3)
    q = mat2qua(m)
    assert q.shape == (2, 3, 4, 4)
    np.testing.assert_allclose(q.reshape(24, 4), mat2qua(rotations[:24].as_matrix()), atol=0)


# ---------------------------------------------------------------- qmul / qconj / rotate

def test_qmul_composes_matrices(rotations):
    p, q = scalar_first(rotations.as_quat()), scalar_first(rotations[::-1].as_quat())
    np.testing.assert_allclose(to_matrix(qmul(p, q)), to_matrix(p) @ to_matrix(q), atol=EXACT)


def test_qmul_matches_scipy_composition(rotations):
    r1, r2 = rotations, rotations[::-1]
    ours = qmul(scalar_first(r1.as_quat()), scalar_first(r2.as_quat()))
    assert same_attitude(ours, scalar_first((r1 * r2).as_quat()))


def test_composition_follows_the_frame_chain(rotations):
    # q_A->C = qmul(q_A->B, q_B->C): C's axes in A are (B's axes in A) @ (C's axes in B).
    m_ab, m_bc = rotations[:1000].as_matrix(), rotations[1000:2000].as_matrix()
    q_ac = qmul(mat2qua(m_ab), mat2qua(m_bc))
    np.testing.assert_allclose(to_matrix(q_ac), m_ab @ m_bc, atol=EXACT)


def test_qmul_broadcasts():
    q = from_axis_angle([0.0, 0.0, 1.0], np.linspace(0, np.pi, 5))
    assert qmul(q, q[0]).shape == (5, 4)
    assert qmul(q[:, None, :], q[None, :, :]).shape == (5, 5, 4)


def test_qconj_is_the_inverse(rotations):
    q = scalar_first(rotations.as_quat())
    identity = np.broadcast_to([1.0, 0, 0, 0], q.shape)
    np.testing.assert_allclose(qmul(q, qconj(q)), identity, atol=EXACT)
    np.testing.assert_allclose(to_matrix(qconj(q)), np.swapaxes(to_matrix(q), -1, -2), atol=EXACT)


def test_rotate_matches_matrix(rotations):
    q = scalar_first(rotations.as_quat())
    v = np.random.default_rng(3).normal(size=(len(q), 3))
    np.testing.assert_allclose(rotate(q, v), np.einsum("nij,nj->ni", to_matrix(q), v), atol=1e-11)


def test_rotate_matches_scipy_apply(rotations):
    v = np.random.default_rng(4).normal(size=(len(rotations), 3))
    np.testing.assert_allclose(rotate(scalar_first(rotations.as_quat()), v), rotations.apply(v), atol=1e-11)


def test_rotate_back_with_the_conjugate(rotations):
    q = scalar_first(rotations.as_quat())
    v = np.random.default_rng(5).normal(size=(len(q), 3))
    np.testing.assert_allclose(rotate(qconj(q), rotate(q, v)), v, atol=1e-11)


def test_rotate_broadcasts_one_vector_over_many_quaternions(rotations):
    q = scalar_first(rotations[:10].as_quat())
    np.testing.assert_allclose(rotate(q, [1.0, 0, 0]), rotations[:10].as_matrix()[:, :, 0], atol=EXACT)


# ---------------------------------------------------------------- axis / angle

def test_from_axis_angle_is_a_right_hand_rotation():
    q = from_axis_angle([0.0, 0.0, 1.0], np.pi / 2)
    np.testing.assert_allclose(rotate(q, [1.0, 0, 0]), [0, 1.0, 0], atol=EXACT)


def test_from_axis_angle_broadcasts():
    axes = random_unit_vectors(np.random.default_rng(13), 6)
    assert from_axis_angle(axes, 0.3).shape == (6, 4)
    assert from_axis_angle(axes[0], np.linspace(0, 1, 5)).shape == (5, 4)
    assert from_axis_angle(axes[:, None, :], np.linspace(0, 1, 5)).shape == (6, 5, 4)
    np.testing.assert_allclose(from_axis_angle(axes, 0.3)[2], from_axis_angle(axes[2], 0.3), atol=0)


def test_axis_angle_matches_scipy_rotvec(rotations):
    axis, angle = axis_angle(scalar_first(rotations.as_quat()))
    rotvec = rotations.as_rotvec()
    assert np.all((angle >= 0.0) & (angle <= np.pi))
    np.testing.assert_allclose(angle, np.linalg.norm(rotvec, axis=-1), atol=1e-9)
    moving = angle > 1e-6          # scipy's rotvec is 0 for the identity, our axis [1, 0, 0]
    np.testing.assert_allclose(axis[moving] * angle[moving, None], rotvec[moving], atol=1e-9)
    np.testing.assert_allclose(axis[~moving], [[1.0, 0, 0]] * int((~moving).sum()), atol=0)


def test_axis_angle_round_trip_below_pi():
    rng = np.random.default_rng(11)
    e = random_unit_vectors(rng, 5000)
    phi = rng.uniform(1e-6, np.pi, 5000)
    axis, angle = axis_angle(from_axis_angle(e, phi))
    np.testing.assert_allclose(angle, phi, atol=ANGLE_TOL)
    np.testing.assert_allclose(axis, e, atol=1e-9)


def test_axis_angle_flips_angles_above_pi():
    # Seed §4.2.4.2: phi > pi becomes 2 pi - phi about -E, the same attitude the short way.
    rng = np.random.default_rng(12)
    e = random_unit_vectors(rng, 5000)
    phi = rng.uniform(np.pi + 1e-6, 2 * np.pi - 1e-6, 5000)
    q = from_axis_angle(e, phi)
    assert np.all(q[:, 0] < 0.0)
    axis, angle = axis_angle(q)
    np.testing.assert_allclose(angle, 2 * np.pi - phi, atol=ANGLE_TOL)
    np.testing.assert_allclose(axis, -e, atol=1e-8)
    np.testing.assert_allclose(from_axis_angle(axis, angle), -q, atol=EXACT)


def test_axis_angle_of_the_identity():
    axis, angle = axis_angle([1.0, 0.0, 0.0, 0.0])
    assert angle == 0.0
    np.testing.assert_array_equal(axis, [1.0, 0.0, 0.0])
    axis, angle = axis_angle([-1.0, 0.0, 0.0, 0.0])       # 2 pi flipped to 0
    assert angle == 0.0


def test_axis_angle_at_exactly_pi():
    axis, angle = axis_angle(from_axis_angle([0.0, 0.6, 0.8], np.pi))
    assert angle == pytest.approx(np.pi, abs=ANGLE_TOL)
    np.testing.assert_allclose(axis, [0.0, 0.6, 0.8], atol=EXACT)


# ---------------------------------------------------------------- canonical

def test_canonical_makes_q0_non_negative_and_keeps_the_matrix(rotations):
    q = scalar_first(rotations.as_quat())
    both = np.concatenate([q, -q])
    c = canonical(both)
    assert np.all(c[:, 0] >= 0.0)
    np.testing.assert_allclose(to_matrix(c), to_matrix(both), atol=EXACT)
    np.testing.assert_array_equal(c[:len(q)], c[len(q):])


def test_canonical_tie_break_at_q0_zero():
    np.testing.assert_array_equal(canonical([0.0, -0.6, 0.8, 0.0]), [0.0, 0.6, -0.8, 0.0])
    np.testing.assert_array_equal(canonical([0.0, 0.0, -1.0, 0.0]), [0.0, 0.0, 1.0, 0.0])


# ---------------------------------------------------------------- bad input

def test_wrong_shape_message():
    with pytest.raises(AlgorithmInputError) as err:
        to_matrix([1.0, 0.0, 0.0])
    assert str(err.value) == ("q: expected a quaternion of shape (..., 4), got shape (3,) "
                              "(pass the four components, scalar first [q0, q1, q2, q3])")
    with pytest.raises(AlgorithmInputError) as err:
        mat2qua(np.eye(4))
    assert str(err.value) == ("M: expected a rotation matrix of shape (..., 3, 3), got shape (4, 4) "
                              "(pass a 3 x 3 matrix whose columns are frame B's axes expressed in frame A)")
    with pytest.raises(AlgorithmInputError) as err:
        rotate([1.0, 0, 0, 0], [1.0, 2.0])
    assert str(err.value) == ("v: expected a vector of shape (..., 3), got shape (2,) "
                              "(pass the three components [x, y, z])")


def test_non_unit_quaternion_message():
    with pytest.raises(AlgorithmInputError) as err:
        to_matrix([2.0, 0.0, 0.0, 0.0])
    assert str(err.value) == ("q: expected a unit quaternion (|q| = 1 within 1e-06), got |q| = 2 "
                              "(normalise it: q / numpy.linalg.norm(q))")
    with pytest.raises(AlgorithmInputError) as err:
        rotate([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.4]], [1.0, 0, 0])
    assert str(err.value) == ("q: expected a unit quaternion (|q| = 1 within 1e-06), got |q| = "
                              "0.953939201 at index (1,) (normalise it: q / numpy.linalg.norm(q))")
    with pytest.raises(AlgorithmInputError) as err:
        from_axis_angle([1.0, 1.0, 0.0], 0.1)
    assert str(err.value) == ("axis: expected a unit vector (|axis| = 1 within 1e-06), got |axis| = "
                              "1.41421356 (normalise it: axis / numpy.linalg.norm(axis))")


def test_non_orthonormal_matrix_message():
    m = np.eye(3)
    m[0, 1] = 0.1
    with pytest.raises(AlgorithmInputError) as err:
        mat2qua(m)
    assert str(err.value) == (
        "M: expected a rotation matrix (orthonormal, det +1, within 1e-06), got max |M M^T - I| = "
        "0.1 and det M = 1 (normalise the axes and make them orthogonal and right-handed, "
        "e.g. Z = X x Y then Y = Z x X)")


def test_reflection_is_not_a_rotation():
    with pytest.raises(AlgorithmInputError) as err:
        mat2qua(np.diag([1.0, 1.0, -1.0]))
    assert str(err.value) == (
        "M: expected a rotation matrix (orthonormal, det +1, within 1e-06), got max |M M^T - I| = "
        "0 and det M = -1 (normalise the axes and make them orthogonal and right-handed, "
        "e.g. Z = X x Y then Y = Z x X)")


def test_nan_message():
    with pytest.raises(AlgorithmInputError) as err:
        qmul([1.0, 0, 0, 0], [np.nan, 0, 0, 0])
    assert str(err.value) == ("q: expected finite numbers, found NaN or infinity at index (0,) "
                              "(check the source of q)")
