"""Accelerometer size-effect compensation (RO-MMT-TN-2180 chapter 11).

An accelerometer at r from the centre of mass, sensitive axis a, measures
``a . (gamma + dw/dt x r + w x (w x r))`` (§11.2.1; the seed prints ``w x r + dw/dt x (w x r)``,
which is not the acceleration of a point of a rigid body: the rigid-body terms are used). The IMP
software subtracts from each velocity increment, in IMP axes (§11.2.1),

    dV = [AAC] (w - w_prior) + dT [RSC] (wx^2, wy^2, wz^2) + dT [RPC] (wy wz, wx wz, wx wy)

Derivation for row i (axis a_i, position r_i): a.(dw x r) = dw . (r x a), so AAC_i = (r_i x a_i);
a.(w x (w x r)) = w^T S w with S = (r a^T + a r^T)/2 - (r.a) I, so RSC_i = diag(S) and RPC_i the
cross coefficients 2 S. Seed slips corrected here (and tested by the rotating-S/C round trip):
* RSC: the seed prints +POS (e.g. row 1 [0, x1, x1]); the centripetal term is -r (w^2 - (w.a)^2),
  i.e. [0, -x1, -x1]: with the seed's AAC sign (+ dw x r) the correction would otherwise add the
  centripetal acceleration instead of removing it.
* RPC: the seed's matrix (row 1 [0, z1, y1], zero diagonal like AAC and RSC) multiplies the rate
  products ordered (wy wz, wx wz, wx wy); the equation prints (wx wz, wx wy, wy wz), for which
  the matrix would be wrong. The matrix and the ordering (wy wz, wx wz, wx wy) are kept.
Units: positions m, AAC m (times rad/s gives m/s), RSC and RPC m (times (rad/s)^2 s gives m/s).
"""
from __future__ import annotations

from functools import partial

import numpy as np

from .errors import AlgorithmInputError
from .inputs import finite
from .ports import Port, declare


# the wording accelerometers gives the shared finite check (tests/algorithms/test_accelerometers.py)
_NOT_A_MATRIX = "{name}: expected finite numbers of shape {expected}, got shape {shape}"
_matrix = partial(finite, not_numbers="{name}: expected numbers of shape {expected}, got {value!r}",
                  wrong_shape=_NOT_A_MATRIX, not_finite=_NOT_A_MATRIX)


def size_effect_matrices_general(positions_imp, axes_imp):
    """(AAC, RSC, RPC) of §11.2.1 for accelerometers with any sensitive axes.

    ``positions_imp`` (3, 3): row i the position of accelerometer i wrt the CoM, IMP axes, m;
    ``axes_imp`` (3, 3): row i its unit sensitive axis in IMP axes. RPC columns: rate products
    (wy wz, wx wz, wx wy) (see the module docstring).
    """
    r = _matrix("positions_imp", positions_imp, (3, 3))
    a = _matrix("axes_imp", axes_imp, (3, 3))
    norms = np.linalg.norm(a, axis=1)
    if np.any(np.abs(norms - 1.0) > 1e-6):
        raise AlgorithmInputError(f"axes_imp: expected unit sensitive axes, got norms {np.round(norms, 6).tolist()}")
    aac = np.cross(r, a)
    rsc = r * a - np.sum(r * a, axis=1, keepdims=True)
    rpc = np.stack([r[:, 1] * a[:, 2] + r[:, 2] * a[:, 1],
                    r[:, 0] * a[:, 2] + r[:, 2] * a[:, 0],
                    r[:, 0] * a[:, 1] + r[:, 1] * a[:, 0]], axis=1)
    return aac, rsc, rpc


@declare(
    summary="Accelerometer size-effect matrices AAC, RSC, RPC of one IMP",
    reference="seed 000 §11.2.4",
    inputs={"acc_positions_sc": Port("m", (3, 3), "accelerometer X, Y, Z positions (rows), S/C frame"),
            "com_sc": Port("m", (3,), "centre of mass, S/C frame"),
            "sc_to_imp": Port("1", (3, 3), "T_SC/IMP")},
    outputs={"aac": Port("m", (3, 3), "ang_acc_coef_mat"), "rsc": Port("m", (3, 3), "rate_square_coef_mat"),
             "rpc": Port("m", (3, 3), "rate_product_coef_mat")},
    extract={"aac": lambda r: r[0], "rsc": lambda r: r[1], "rpc": lambda r: r[2]},
)
def size_effect_matrices(acc_positions_sc, com_sc, sc_to_imp):
    """(AAC, RSC, RPC) of one IMP, RO-MMT-TN-2180 §11.2.4 (accelerometers along the IMP axes).

    ``acc_positions_sc`` (3, 3): row i the position of accelerometer i (X, Y, Z) in S/C axes, m;
    ``com_sc`` (3,) the CoM in S/C axes, m; ``sc_to_imp`` the seed's T_SC/IMP (3 x 3, orthonormal;
    positions in IMP axes are T^t (pos - com)). Returns the three 3 x 3 matrices (m), with the
    seed's zero-diagonal layout; RSC with the centripetal sign (see the module docstring).
    """
    p = _matrix("acc_positions_sc", acc_positions_sc, (3, 3))
    com = _matrix("com_sc", com_sc, (3,))
    t = _matrix("sc_to_imp", sc_to_imp, (3, 3))
    err = np.max(np.abs(t @ t.T - np.eye(3)))
    if err > 1e-6 or np.linalg.det(t) < 0:
        raise AlgorithmInputError(
            f"sc_to_imp: expected a rotation matrix (orthonormal, det +1), got |T T^t - I| = {err:.2g}, "
            f"det {np.linalg.det(t):.6g} (check the signs of its elements)")
    rel = (t.T @ (p - com).T).T          # row i: accelerometer i wrt the CoM, IMP axes
    x, y, z = rel[:, 0], rel[:, 1], rel[:, 2]
    aac = np.array([[0.0, z[0], -y[0]], [-z[1], 0.0, x[1]], [y[2], -x[2], 0.0]])
    rsc = -np.array([[0.0, x[0], x[0]], [y[1], 0.0, y[1]], [z[2], z[2], 0.0]])
    rpc = np.array([[0.0, z[0], y[0]], [z[1], 0.0, x[1]], [y[2], x[2], 0.0]])
    return aac, rsc, rpc


def size_effect_correction(aac, rsc, rpc, omega, omega_prior, dt):
    """Velocity increment to subtract from the IMP's (IMP axes, m/s), §11.2.1 equation."""
    w = np.asarray(omega, dtype=float)
    dw = w - np.asarray(omega_prior, dtype=float)
    products = np.array([w[1] * w[2], w[0] * w[2], w[0] * w[1]])
    return np.asarray(aac) @ dw + dt * (np.asarray(rsc) @ (w * w)) + dt * (np.asarray(rpc) @ products)
