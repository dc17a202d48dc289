"""The misalignment estimate of a sensor pair (RO-MMT-TN-2180 §12.2.4.2, §12.2.4.3, §12.4), part of
:mod:`fcp.algorithms.star_calibration` (conventions and seed slips there; import from there):
innovations, the observation matrix, the STR star selection, the observations of one sensor over
the holds, the linear dependence of §12.4 and the least-squares estimate of the pair.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fcp.algorithms._star_geometry import (CAM_MAX_STARS, MIN_STARS, _attitudes, _unit, cam_boresight_j2000,
                                           predicted_coordinates, sensor_axes)
from fcp.algorithms.errors import AlgorithmInputError


# |det| of the four 3x3 minors below which [H_a; H_b] is taken as rank 2 (relative to the rows)
_RANK_TOL = 1e-9


def innovations(xm, ym, xp, yp) -> np.ndarray:
    """Innovations ``[Xm - R Xp, Ym - R Yp]``, ``R = sqrt((1 + Xm^2 + Ym^2) / (1 + Xp^2 + Yp^2))`` (§12.2.4.2).

    Broadcasts; result shape (..., 2).
    """
    xm, ym, xp, yp = (np.asarray(a, dtype=float) for a in (xm, ym, xp, yp))
    r = np.sqrt((1.0 + xm ** 2 + ym ** 2) / (1.0 + xp ** 2 + yp ** 2))
    return np.stack([xm - r * xp, ym - r * yp], axis=-1)


def mean_innovations(xm, ym, xp, yp) -> np.ndarray:
    """Mean innovations over the samples of one hold (§12.2.4.2.1): 10 CAM or 100 STR samples.

    ``xm, ym`` shape (n_samples, ...); ``xp, yp`` shape (...) (constant over an inertial hold).
    Result shape (..., 2).
    """
    xm = np.asarray(xm, dtype=float)
    if xm.ndim < 1 or xm.shape[0] < 1:
        raise AlgorithmInputError(f"xm: expected the samples along the first axis, got shape {xm.shape}")
    return innovations(xm, ym, xp, yp).mean(axis=0)


def observation_matrix(q_sensor, xp, yp) -> np.ndarray:
    """Observation matrix of each star, ``H = [v^T - Yp w^T; -u^T + Xp w^T]``, shape (..., 2, 3).

    Corrected from RO-MMT-TN-2180 §12.2.4.2, which prints ``+Yp w^T`` and ``-Xp w^T`` (see the module
    docstring): ``dZ = H (dtheta + delta)`` to first order in the rotation, exactly in Xp, Yp.
    ``u, v, w`` in S/C axes (:func:`sensor_axes`).
    """
    u, v, w = sensor_axes(q_sensor)
    xp = np.asarray(xp, dtype=float)[..., None]
    yp = np.asarray(yp, dtype=float)[..., None]
    return np.stack([v - yp * w, -u + xp * w], axis=-2)


def _seed_observation_matrix(q_sensor, xp, yp) -> np.ndarray:
    """The seed's printed H (for the test that shows its slip): ``[v^T + Yp w^T; -u^T - Xp w^T]``."""
    u, v, w = sensor_axes(q_sensor)
    xp = np.asarray(xp, dtype=float)[..., None]
    yp = np.asarray(yp, dtype=float)[..., None]
    return np.stack([v + yp * w, -u - xp * w], axis=-2)


def select_str_stars(xp, yp, valid=None, n_stars: int = CAM_MAX_STARS) -> np.ndarray:
    """Indices of the ``n_stars`` STR stars maximising ``Xp^2 + Yp^2`` per attitude (§12.2.4.2.1).

    ``xp, yp`` shape (N, 9); ``valid`` (N, 9) marks the tracked stars.  Result shape (N, n_stars),
    farthest first; an attitude with fewer valid stars repeats no star: its last indices point at
    invalid slots (check ``valid`` through them).
    """
    r2 = np.asarray(xp, dtype=float) ** 2 + np.asarray(yp, dtype=float) ** 2
    if valid is not None:
        r2 = np.where(np.asarray(valid, dtype=bool), r2, -1.0)
    return np.argsort(-r2, axis=-1, kind="stable")[..., :n_stars]


@dataclass(frozen=True)
class SensorObservations:
    """Mean innovations and observation matrices of one sensor over the attitudes (§12.2.4.2.1)."""

    z: np.ndarray
    """Mean innovation per attitude and star, shape (N, 5, 2)"""
    h: np.ndarray
    """Observation matrix per attitude and star, shape (N, 5, 2, 3)"""
    valid: np.ndarray
    """Star slot used, shape (N, 5)"""
    xp: np.ndarray
    """Predicted Xp of the kept stars, shape (N, 5)"""
    yp: np.ndarray
    """Predicted Yp of the kept stars, shape (N, 5)"""


def sensor_observations(q_cmd, q_sensor, u_j2000, xm, ym, valid=None, n_stars: int = CAM_MAX_STARS,
                        sensor: str = "sensor", min_stars: int = MIN_STARS) -> SensorObservations:
    """Per attitude: predicted coordinates, the ``n_stars`` farthest stars, mean innovations, H.

    Parameters
    ----------
    q_cmd : array_like, shape (N, 4)
    q_sensor : array_like, shape (4,)
    u_j2000 : array_like, shape (N, k, 3)
        Star directions in J2000: from the STR packet (k up to 9) or the CAM windows (k = 5).
    xm, ym : array_like, shape (N, n_samples, k)
        Measured CCD coordinates (100 STR samples at 1 Hz, 10 CAM samples at 0.1 Hz per hold).
    valid : array_like of bool, shape (N, k), optional
        Tracked slots; default: the slots whose direction is a unit vector (an empty STR slot is 0).
    sensor : str
        Name used in messages ("STR A", "CAM B").
    """
    q = _attitudes(q_cmd)
    qs = _unit(q_sensor, f"{sensor} quaternion")
    u = np.asarray(u_j2000, dtype=float)
    xm = np.asarray(xm, dtype=float)
    ym = np.asarray(ym, dtype=float)
    n = q.shape[0]
    if u.ndim != 3 or u.shape[0] != n or u.shape[2] != 3:
        raise AlgorithmInputError(f"{sensor} star directions: expected shape ({n}, k, 3) for {n} attitudes, got {u.shape}")
    k = u.shape[1]
    if xm.shape != ym.shape or xm.ndim != 3 or xm.shape[0] != n or xm.shape[2] != k:
        raise AlgorithmInputError(f"{sensor} measured coordinates: expected xm and ym of shape ({n}, n_samples, {k}), "
                                  f"got {xm.shape} and {ym.shape}")
    for name, a in (("star directions", u), ("xm", xm), ("ym", ym)):
        if not np.all(np.isfinite(a)):
            raise AlgorithmInputError(f"{sensor} {name}: found NaN or infinity (check the TM)")
    norm = np.linalg.norm(u, axis=-1)
    valid = (np.abs(norm - 1.0) < 1e-3) if valid is None else np.asarray(valid, dtype=bool)
    counts = valid.sum(axis=1)
    if np.any(counts < min_stars):
        i = int(np.flatnonzero(counts < min_stars)[0])
        raise AlgorithmInputError(f"attitude {i + 1} of {n}: {sensor} tracked {int(counts[i])} star(s), at least "
                                  f"{min_stars} needed: repeat this attitude or drop it from the evaluation")
    u_pred = np.where(valid[..., None], u, cam_boresight_j2000(q, qs)[:, None, :])
    xp, yp = predicted_coordinates(q, qs, u_pred)
    keep = select_str_stars(xp, yp, valid, n_stars)
    take = lambda a: np.take_along_axis(a, keep, axis=-1)  # noqa: E731
    xp_k, yp_k, valid_k = take(xp), take(yp), take(valid)
    idx = np.broadcast_to(keep[:, None, :], (n, xm.shape[1], keep.shape[1]))
    xm_k, ym_k = np.take_along_axis(xm, idx, axis=-1), np.take_along_axis(ym, idx, axis=-1)
    z = innovations(xm_k, ym_k, xp_k[:, None, :], yp_k[:, None, :]).mean(axis=1)
    h = observation_matrix(qs, xp_k, yp_k)
    z = np.where(valid_k[..., None], z, 0.0)
    return SensorObservations(z, h, valid_k, np.where(valid_k, xp_k, 0.0), np.where(valid_k, yp_k, 0.0))


def linear_dependence(h_a, h_b) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients ``(a_a, a_b)``, each shape (2,), with ``a_a @ h_a + a_b @ h_b = 0`` (RO-MMT-TN-2180 §12.4).

    For the rows ``L1, L2`` of ``h_a`` and ``L3, L4`` of ``h_b`` (each 1 x 3):
    ``a_a = [+det(L2 L3 L4), -det(L1 L3 L4)]``, ``a_b = [+det(L1 L2 L4), -det(L1 L2 L3)]`` (the
    cofactor expansion of a 4 x 4 determinant with a repeated row, hence zero).  When the four
    determinants vanish (``h_b = T h_a``, e.g. two CAMs with identical nominal orientations), the
    seed's coefficients are returned: ``a_b = [-1, -1]``, ``a_a = [1, 1] T`` (``[1, 1]`` for
    ``h_b = h_a``, §12.2.4.2.2).

    Parameters
    ----------
    h_a, h_b : array_like, shape (2, 3)

    Raises
    ------
    AlgorithmInputError
        Wrong shapes, NaN, or observation matrices of rank < 2 (no star direction behind them).
    """
    a = np.asarray(h_a, dtype=float)
    b = np.asarray(h_b, dtype=float)
    for name, m in (("h_a", a), ("h_b", b)):
        if m.shape != (2, 3):
            raise AlgorithmInputError(f"{name}: expected a 2 x 3 observation matrix, got shape {m.shape}")
        if not np.all(np.isfinite(m)):
            raise AlgorithmInputError(f"{name}: found NaN or infinity in the observation matrix")
        s = np.linalg.svd(m, compute_uv=False)
        if s[1] <= 1e-9 * max(s[0], 1e-300):
            raise AlgorithmInputError(f"{name}: singular observation matrix (rank {int(s[0] > 1e-300)}, singular values "
                                      f"{s.round(12).tolist()}): its two rows must be independent, as "
                                      "[v - Yp w; -u + Xp w] always are; check the sensor quaternion and the star")
    rows = np.vstack([a, b])
    dets = np.array([(-1) ** i * np.linalg.det(np.delete(rows, i, axis=0).T) for i in range(4)])
    scale = np.prod(np.sort(np.linalg.norm(rows, axis=1))[-3:])
    if np.max(np.abs(dets)) > _RANK_TOL * scale:
        return dets[:2], dets[2:]
    # rank 2: h_b = T h_a, null space {(-a_b T, a_b)}; the seed's choice a_b = [-1, -1]
    t = b @ np.linalg.pinv(a)
    return np.array([1.0, 1.0]) @ t, np.array([-1.0, -1.0])


def _pair_rows(z_a, h_a, z_b, h_b) -> tuple[np.ndarray, np.ndarray]:
    """The scalar observation(s) of one star pair: 1 row, or 2 when [h_a; h_b] has rank 2."""
    rows = np.vstack([h_a, h_b])
    dets = np.array([(-1) ** i * np.linalg.det(np.delete(rows, i, axis=0).T) for i in range(4)])
    scale = np.prod(np.sort(np.linalg.norm(rows, axis=1))[-3:])
    if np.max(np.abs(dets)) > _RANK_TOL * scale:
        a_a, a_b = dets[:2], dets[2:]
        return np.array([a_a @ z_a + a_b @ z_b]), (a_a @ h_a)[None, :]
    # h_b = T h_a (two CAMs of identical nominal orientation: T = I): the whole 2-D null space,
    # a_a = -T, a_b = I row by row: z_b - T z_a = -h_b (delta_a - delta_b), two rows
    t = h_b @ np.linalg.pinv(h_a)
    return z_b - t @ z_a, -h_b


@dataclass(frozen=True)
class MisalignmentEstimate:
    """Least-squares estimate of the relative misalignment of a sensor pair (§12.2.4.2.2)."""

    delta: np.ndarray
    """Delta delta = delta_a - delta_b (rad, S/C axes), shape (3,)"""
    sigma: np.ndarray
    """Formal 1-sigma of each component from the residual scatter (rad), shape (3,)"""
    residuals: np.ndarray
    """Z - H Delta delta per row, shape (M,)"""
    condition: float
    """Condition number of the stacked H"""
    n_rows: int
    """Rows of the stacked least squares (500 for 100 attitudes x 5 pairs)"""
    convergence: np.ndarray
    """Estimate with the first n attitudes, for n in ``convergence_attitudes`` (rad), shape (K, 3)"""
    convergence_attitudes: np.ndarray
    """Number of attitudes of each convergence row, shape (K,)"""


def estimate_misalignment(obs_a: SensorObservations, obs_b: SensorObservations, pair: str = "a/b",
                          max_condition: float = 1e6, method: str = "pairs") -> MisalignmentEstimate:
    """Stacked least squares ``Delta delta = (H^T H)^-1 H^T Z`` over every attitude.

    ``method="pairs"`` (RO-MMT-TN-2180 §12.2.4.2.2): star pairs are formed in order (k-th kept star of
    ``a`` with the k-th of ``b``, the grouping having no influence); per pair ``Z_i = a_a . dZ_a +
    a_b . dZ_b`` and ``H_i = a_a . H_a`` with :func:`linear_dependence` (two rows when the pair is
    rank 2): one scalar per pair, 500 rows for 100 attitudes x 5 pairs.

    ``method="attitude"`` (fcp): the attitude deviation, common to the ten stars of an attitude,
    is eliminated once per attitude instead of once per pair: ``[dZ_a; dZ_b] = G theta' +
    [H_a; 0] Delta delta`` with ``G = [H_a; H_b]`` and ``theta' = dtheta + delta_b``, projected on
    the orthonormal complement of ``G`` (17 rows per attitude of 5 + 5 stars).  The seed's pair
    combinations are particular vectors of that complement, so this uses all the information they
    use and more: the roll about the CAM bore-sight, which only the CAM's off-axis stars see, gets
    about half the seed's formal sigma (tests/algorithms/test_star_calibration.py).

    Raises
    ------
    AlgorithmInputError
        Different numbers of attitudes, or a stacked matrix whose condition number exceeds
        ``max_condition`` (the message names the least observed S/C direction).
    """
    if obs_a.z.shape[0] != obs_b.z.shape[0]:
        raise AlgorithmInputError(f"{pair}: the two sensors have {obs_a.z.shape[0]} and {obs_b.z.shape[0]} attitudes; "
                                  "give both the same inertial attitudes")
    if method not in ("pairs", "attitude"):
        raise AlgorithmInputError(f"method: expected 'pairs' (seed 000 §12.2.4.2.2) or 'attitude', got {method!r}")
    n = obs_a.z.shape[0]
    zs, hs, owner = [], [], []
    for i in range(n):
        if method == "attitude":
            va, vb = obs_a.valid[i], obs_b.valid[i]
            h_a, h_b = obs_a.h[i][va].reshape(-1, 3), obs_b.h[i][vb].reshape(-1, 3)
            g = np.vstack([h_a, h_b])
            basis, r = np.linalg.qr(g, mode="complete")
            if abs(r[2, 2]) <= 1e-9 * abs(r[0, 0]):
                raise AlgorithmInputError(f"{pair}: attitude {i + 1} of {n}: the observation matrices of its stars have "
                                          "rank < 3 (all stars on one line through the bore-sight?): drop this attitude")
            complement = basis[:, 3:]
            z = complement.T @ np.concatenate([obs_a.z[i][va].reshape(-1), obs_b.z[i][vb].reshape(-1)])
            zs.append(z)
            hs.append(complement.T @ np.vstack([h_a, np.zeros_like(h_b)]))
            owner.extend([i] * z.size)
            continue
        for k in range(min(obs_a.z.shape[1], obs_b.z.shape[1])):
            if not (obs_a.valid[i, k] and obs_b.valid[i, k]):
                continue
            z, h = _pair_rows(obs_a.z[i, k], obs_a.h[i, k], obs_b.z[i, k], obs_b.h[i, k])
            zs.append(z)
            hs.append(h)
            owner.extend([i] * z.size)
    if not zs:
        raise AlgorithmInputError(f"{pair}: no star pair at any attitude")
    z = np.concatenate(zs)
    h = np.vstack(hs)
    owner = np.array(owner)
    if h.shape[0] < 3:
        raise AlgorithmInputError(f"{pair}: {h.shape[0]} observation row(s) for 3 unknowns: use more attitudes")
    _, s, vt = np.linalg.svd(h, full_matrices=False)
    condition = float(s[0] / s[-1]) if s[-1] > 0 else np.inf
    if not condition <= max_condition:
        weak = vt[-1] * np.sign(vt[-1][np.argmax(np.abs(vt[-1]))])
        raise AlgorithmInputError(
            f"{pair}: the stacked observation matrix ({h.shape[0]} rows) is singular (condition number "
            f"{condition:.3g} > {max_condition:g}); the rotation about S/C direction "
            f"{(np.round(weak, 3) + 0.0).tolist()} is not observed: use more attitudes spread over the sky")
    delta, *_ = np.linalg.lstsq(h, z, rcond=None)
    residuals = z - h @ delta
    dof = max(h.shape[0] - 3, 1)
    cov = np.linalg.inv(h.T @ h) * float(residuals @ residuals) / dof
    # convergence: cumulative normal equations after each attitude
    hth = np.zeros((n, 3, 3))
    htz = np.zeros((n, 3))
    np.add.at(hth, owner, np.einsum("ri,rj->rij", h, h))
    np.add.at(htz, owner, h * z[:, None])
    hth, htz = np.cumsum(hth, axis=0), np.cumsum(htz, axis=0)
    ok = [i for i in range(n) if np.linalg.cond(hth[i]) <= max_condition ** 2]
    conv = np.array([np.linalg.solve(hth[i], htz[i]) for i in ok]).reshape(-1, 3)
    return MisalignmentEstimate(delta, np.sqrt(np.diag(cov)), residuals, condition, int(h.shape[0]), conv,
                                np.array(ok, dtype=int) + 1)
