"""Attitude quaternions: matrix conversion (RO-MMT-TN-2180 §3.3.3.2), product, rotation, axis/angle.

Conventions, stated once here and again in each function:

- A quaternion is a numpy array ``[q0, q1, q2, q3]``, **scalar first**; every function accepts a
  stack of shape ``(..., 4)`` and broadcasts over the leading dimensions.
- The attitude quaternion of frame B with respect to frame A is the ``q`` whose
  ``to_matrix(q)`` is the matrix whose columns are B's axes expressed in A.  That matrix takes
  components in B to components in A: ``v_A = to_matrix(q) @ v_B == rotate(q, v_B)``, and
  ``to_matrix(mat2qua(M)) == M`` (RO-MMT-TN-2180 §3.3.3.2, where M is built from the S/C axes as
  columns, §3.3.3.1 step 7).
- Hamilton product: ``to_matrix(qmul(p, q)) == to_matrix(p) @ to_matrix(q)``; composition of
  attitudes is ``q_A->C = qmul(q_A->B, q_B->C)`` (RO-MMT-TN-2180 §4.2.4.6, ``Q_abs = Q_i . Q(t)``).
- A rotation by ``angle`` (rad, right hand) about the unit ``axis`` is
  ``[cos(angle/2), axis sin(angle/2)]``; ``axis_angle`` returns the angle in ``[0, pi]``, flipping
  ``angle -> 2 pi - angle, axis -> -axis`` when it would exceed pi (RO-MMT-TN-2180 §4.2.4.2).

The seed's formulas are already written in this convention (the pivot formulas of §3.3.3.2 are
the inverse of the standard Hamilton scalar-first matrix); the one matrix printed the other way,
``C(Q)`` of §4.2.4.6, is ``to_matrix(Q).T`` and is handled in :mod:`algorithms.slew`.
"""
from __future__ import annotations

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare

__all__ = ["UNIT_TOLERANCE", "ORTHONORMAL_TOLERANCE", "mat2qua", "to_matrix", "qmul", "qconj",
           "rotate", "axis_angle", "from_axis_angle", "canonical", "angle_between"]

#: Largest accepted | |q| - 1 | for a quaternion that must represent a rotation.
UNIT_TOLERANCE = 1e-6
#: Largest accepted entry of |M M^T - I| and |det M - 1| for a rotation matrix.
ORTHONORMAL_TOLERANCE = 1e-6


# ---------------------------------------------------------------- input checks

def _array(x, name: str, trailing: tuple[int, ...], what: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise AlgorithmInputError(f"{name}: expected {what} of numbers, got {type(x).__name__} "
                                  f"({exc})") from None
    if a.ndim < len(trailing) or a.shape[a.ndim - len(trailing):] != trailing:
        shape = "(..., " + ", ".join(str(d) for d in trailing) + ")"
        raise AlgorithmInputError(f"{name}: expected {what} of shape {shape}, got shape "
                                  f"{a.shape} (pass {_hint(trailing)})")
    if not np.all(np.isfinite(a)):
        raise AlgorithmInputError(f"{name}: expected finite numbers, found NaN or infinity at "
                                  f"index {_first(~np.isfinite(a))} (check the source of {name})")
    return a


def _hint(trailing: tuple[int, ...]) -> str:
    return {(4,): "the four components, scalar first [q0, q1, q2, q3]",
            (3,): "the three components [x, y, z]",
            (3, 3): "a 3 x 3 matrix whose columns are frame B's axes expressed in frame A"}[trailing]


def _first(mask: np.ndarray) -> tuple[int, ...]:
    return tuple(int(i) for i in np.argwhere(mask)[0])


def _quaternion(q, name: str = "q") -> np.ndarray:
    return _array(q, name, (4,), "a quaternion")


def _unit_quaternion(q, name: str = "q") -> np.ndarray:
    a = _quaternion(q, name)
    error = np.abs(np.linalg.norm(a, axis=-1) - 1.0)
    if np.any(error > UNIT_TOLERANCE):
        where = _first(error > UNIT_TOLERANCE)
        norm = float(np.linalg.norm(a[where]))
        at = f" at index {where}" if where else ""
        raise AlgorithmInputError(
            f"{name}: expected a unit quaternion (|q| = 1 within {UNIT_TOLERANCE:g}), got "
            f"|q| = {norm:.9g}{at} (normalise it: q / numpy.linalg.norm(q))")
    return a


# ---------------------------------------------------------------- matrix <-> quaternion

def mat2qua(M) -> np.ndarray:
    """Quaternion of a rotation matrix, by the pivot method of RO-MMT-TN-2180 §3.3.3.2.

    Convention: ``M`` has frame B's axes, expressed in frame A, as its columns (the seed's
    "rotation matrix from frame A to frame B", §3.3.3.1 step 7 ``[X_sc Y_sc Z_sc]``); the result
    is the attitude quaternion of B with respect to A, so ``to_matrix(mat2qua(M)) == M``.

    The largest of the four pivots ``P0 = |1 + M11 + M22 + M33|``, ``P1 = |1 + M11 - M22 - M33|``,
    ``P2 = |1 - M11 + M22 - M33|``, ``P3 = |1 - M11 - M22 + M33|`` (``4 q_i^2``) selects the branch,
    the first one winning a tie as in the seed's strict ``P_i > P_i0``; that component is
    ``sqrt(P_i)/2 > 0`` and the other three come from the off-diagonal sums and differences.  The
    sign of the result therefore follows the branch (q0 may be negative in branches 1 to 3): use
    :func:`canonical` for ``q0 >= 0``.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Rotation matrices (orthonormal, determinant +1 within ``ORTHONORMAL_TOLERANCE``).

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions, scalar first.

    Raises
    ------
    AlgorithmInputError
        Wrong shape, NaN, or a matrix that is not a proper rotation.
    """
    m = _array(M, "M", (3, 3), "a rotation matrix")
    gram_error = np.abs(m @ np.swapaxes(m, -1, -2) - np.eye(3)).max(axis=(-1, -2))
    det_error = np.abs(np.linalg.det(m) - 1.0)
    bad = (gram_error > ORTHONORMAL_TOLERANCE) | (det_error > ORTHONORMAL_TOLERANCE)
    if np.any(bad):
        where = _first(bad)
        at = f" at index {where}" if where else ""
        raise AlgorithmInputError(
            f"M: expected a rotation matrix (orthonormal, det +1, within "
            f"{ORTHONORMAL_TOLERANCE:g}), got max |M M^T - I| = {float(gram_error[where]):.3g} and "
            f"det M = {float(np.linalg.det(m[where])):.9g}{at} (normalise the axes and make them "
            f"orthogonal and right-handed, e.g. Z = X x Y then Y = Z x X)")

    m11, m12, m13 = m[..., 0, 0], m[..., 0, 1], m[..., 0, 2]
    m21, m22, m23 = m[..., 1, 0], m[..., 1, 1], m[..., 1, 2]
    m31, m32, m33 = m[..., 2, 0], m[..., 2, 1], m[..., 2, 2]
    # Step 1: pivots.
    pivots = np.stack([np.abs(1 + m11 + m22 + m33), np.abs(1 + m11 - m22 - m33),
                       np.abs(1 - m11 + m22 - m33), np.abs(1 - m11 - m22 + m33)], axis=-1)
    # Step 2: argmax returns the first maximum, i.e. the seed's strict "If P_i > P_i0".
    i0 = np.argmax(pivots, axis=-1)
    # Step 3: the four branches, each evaluated where it is selected.
    q = np.empty(m.shape[:-2] + (4,))
    pivot = 0.5 * np.sqrt(np.take_along_axis(pivots, i0[..., None], axis=-1)[..., 0])
    d = 4.0 * pivot
    branches = {
        0: (pivot, (m32 - m23) / d, (m13 - m31) / d, (m21 - m12) / d),
        1: ((m32 - m23) / d, pivot, (m21 + m12) / d, (m13 + m31) / d),
        2: ((m13 - m31) / d, (m21 + m12) / d, pivot, (m32 + m23) / d),
        3: ((m21 - m12) / d, (m31 + m13) / d, (m32 + m23) / d, pivot),
    }
    for branch, components in branches.items():
        selected = i0 == branch
        q[selected] = np.stack(components, axis=-1)[selected]
    return q


def to_matrix(q) -> np.ndarray:
    """Rotation matrix of a unit quaternion: the columns are frame B's axes expressed in frame A.

    Convention: for the attitude quaternion ``q`` of B with respect to A, ``to_matrix(q)`` takes
    components in B to components in A, ``v_A = to_matrix(q) @ v_B``; it is the inverse of
    :func:`mat2qua` (``to_matrix(mat2qua(M)) == M``) and turns the Hamilton product into the
    matrix product (``to_matrix(qmul(p, q)) == to_matrix(p) @ to_matrix(q)``).  Equivalent to
    scipy's ``Rotation.from_quat(q[[1, 2, 3, 0]]).as_matrix()``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions, scalar first.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    a = _unit_quaternion(q)
    q0, q1, q2, q3 = np.moveaxis(a, -1, 0)
    rows = [[q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3]]
    return np.stack([np.stack(row, -1) for row in rows], -2)


# ---------------------------------------------------------------- algebra

def qmul(p, q) -> np.ndarray:
    """Hamilton product ``p q`` (scalar first), broadcast over leading dimensions.

    Convention: ``to_matrix(qmul(p, q)) == to_matrix(p) @ to_matrix(q)``, so attitudes compose
    left to right along the frame chain: ``q_A->C = qmul(q_A->B, q_B->C)``, e.g. the absolute
    attitude during a slew ``Q_abs(t) = qmul(Q_i, Q(t))`` (RO-MMT-TN-2180 §4.2.4.6).  Defined for any
    quaternions (not only unit ones).

    Parameters
    ----------
    p, q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (...broadcast..., 4)
    """
    a = _quaternion(p, "p")
    b = _quaternion(q, "q")
    a0, a1, a2, a3 = np.moveaxis(a, -1, 0)
    b0, b1, b2, b3 = np.moveaxis(b, -1, 0)
    return np.stack([a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
                     a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
                     a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
                     a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0], axis=-1)


def qconj(q) -> np.ndarray:
    """Conjugate ``[q0, -q1, -q2, -q3]``: the inverse rotation of a unit quaternion.

    Convention: ``qconj(q_A->B) == q_B->A`` and ``to_matrix(qconj(q)) == to_matrix(q).T``.
    """
    a = _quaternion(q)
    return a * np.array([1.0, -1.0, -1.0, -1.0])


def rotate(q, v) -> np.ndarray:
    """Components in frame A of a vector given in frame B: ``to_matrix(q) @ v``.

    Convention: with ``q`` the attitude of B with respect to A, ``rotate(q, v_B) == v_A``; seen
    actively, ``v`` is rotated by the rotation ``q`` (``q [0, v] q*``).  ``rotate(qconj(q), v_A)``
    goes back to B.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions, scalar first.
    v : array_like, shape (..., 3)
        Vectors; broadcast against ``q``'s leading dimensions.

    Returns
    -------
    ndarray, shape (...broadcast..., 3)
    """
    a = _unit_quaternion(q)
    w = _array(v, "v", (3,), "a vector")
    s, u = a[..., :1], a[..., 1:]
    # v' = v + 2 s (u x v) + 2 u x (u x v): the quaternion sandwich without the matrix.
    t = 2.0 * np.cross(u, w)
    return w + s * t + np.cross(u, t)


# ---------------------------------------------------------------- axis / angle

def axis_angle(q) -> tuple[np.ndarray, np.ndarray]:
    """Euler axis and angle of a unit quaternion, angle in ``[0, pi]`` (RO-MMT-TN-2180 §4.2.4.2).

    Convention: ``from_axis_angle(*axis_angle(q))`` equals ``q`` up to sign, the axis being
    expressed in both frames A and B (it is the one vector that ``q`` leaves unchanged).
    The angle is ``phi = 2 atan2(|q_v|, q0)`` in ``[0, 2 pi]`` (the seed's ``2 acos(q0)``, better
    conditioned near 0 and pi) and ``E = q_v / |q_v|``; if ``phi > pi`` the seed flips
    ``phi = 2 pi - phi``, ``E = -E``, the same rotation the short way round.  For the identity
    (``q_v = 0``) the axis is undefined and ``[1, 0, 0]`` is returned with angle 0.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions, scalar first.

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit Euler axis.
    angle : ndarray, shape (...)
        Euler angle (rad), in ``[0, pi]``.
    """
    a = _unit_quaternion(q)
    vector = a[..., 1:]
    sine = np.linalg.norm(vector, axis=-1)
    angle = 2.0 * np.arctan2(sine, a[..., 0])
    safe = np.where(sine > 0.0, sine, 1.0)
    axis = np.where((sine > 0.0)[..., None], vector / safe[..., None], np.array([1.0, 0.0, 0.0]))
    flip = angle > np.pi
    angle = np.where(flip, 2.0 * np.pi - angle, angle)
    axis = np.where(flip[..., None], -axis, axis)
    return axis, angle


def from_axis_angle(axis, angle) -> np.ndarray:
    """Quaternion ``[cos(angle/2), axis sin(angle/2)]`` of a right-hand rotation about ``axis``.

    Convention: ``rotate(from_axis_angle(E, phi), v)`` turns ``v`` by ``phi`` about ``E``
    (``from_axis_angle([0, 0, 1], pi/2)`` takes x to y); any ``angle`` is accepted, and
    ``axis_angle`` returns it flipped (``2 pi - angle``, ``-axis``) when above pi.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Unit Euler axes (|axis| = 1 within ``UNIT_TOLERANCE``).
    angle : array_like, shape (...)
        Euler angles (rad); broadcast against ``axis``'s leading dimensions.

    Returns
    -------
    ndarray, shape (...broadcast..., 4)
    """
    e = _array(axis, "axis", (3,), "a unit axis")
    error = np.abs(np.linalg.norm(e, axis=-1) - 1.0)
    if np.any(error > UNIT_TOLERANCE):
        where = _first(error > UNIT_TOLERANCE)
        raise AlgorithmInputError(
            f"axis: expected a unit vector (|axis| = 1 within {UNIT_TOLERANCE:g}), got |axis| = "
            f"{float(np.linalg.norm(e[where])):.9g} (normalise it: axis / numpy.linalg.norm(axis))")
    phi = np.asarray(angle, dtype=float)
    if not np.all(np.isfinite(phi)):
        raise AlgorithmInputError("angle: expected finite angles (rad), found NaN or infinity")
    shape = np.broadcast_shapes(e.shape[:-1], phi.shape)
    half = np.broadcast_to(0.5 * phi, shape)[..., None]
    return np.concatenate([np.cos(half), np.broadcast_to(e, shape + (3,)) * np.sin(half)], axis=-1)


def canonical(q) -> np.ndarray:
    """The sign of ``q`` with ``q0 >= 0`` (``q`` and ``-q`` are the same attitude).

    Convention: ``to_matrix(canonical(q)) == to_matrix(q)``; when ``q0 == 0`` the first non-zero
    vector component is made positive, so that equal attitudes give equal arrays.
    """
    a = _quaternion(q)
    nonzero = a != 0.0
    first = np.take_along_axis(a, np.argmax(nonzero, axis=-1)[..., None], axis=-1)[..., 0]
    return np.where((first < 0.0)[..., None], -a, a)


@declare(
    summary="Rotation angle between two attitudes",
    reference="the conventions of fcp.algorithms.quaternion (its module docstring)",
    inputs={"p": Port("1", (4,), "attitude, scalar first"), "q": Port("1", (4,), "attitude, scalar first")},
    outputs={"angle": Port("rad", (), "angle of the rotation from p to q, in [0, pi]")},
)
def angle_between(p, q) -> float:
    """Angle (rad, in [0, pi]) of the rotation taking attitude ``p`` to attitude ``q``.

    ``q`` and ``-q`` are the same attitude, so the sign of either does not matter:
    ``angle_between(p, q) == axis_angle(qmul(qconj(p), q))[1]``.
    """
    d = qmul(qconj(_unit_quaternion(p, "p")), _unit_quaternion(q, "q"))
    return float(2.0 * np.arctan2(np.linalg.norm(d[..., 1:]), np.abs(d[..., 0])))
