"""Simulator of STR and CAM star measurements for the misalignment calibration (seed 000 §12.3).

Truth -> measurements, with the geometry computed exactly (no small-angle formula of the
estimator is used here):

- the S/C holds each commanded attitude ``q_cmd[n]`` with a constant pointing error ``dtheta_n``
  (commanded minus true, S/C axes; ``pointing_error_rad`` per axis, normal): true S/C attitude
  ``q_cmd (x) from_rotvec(-dtheta_n)``;
- each sensor is misaligned by ``delta`` (rad, S/C axes): true sensor frame
  ``from_rotvec(-delta) (x) q_nominal`` (the convention of :mod:`algorithms.star_calibration`, so
  the pair estimate is ``delta_a - delta_b``);
- measured ``X = d_x/d_z``, ``Y = d_y/d_z`` of the star direction in the true sensor frame, plus a
  random bias per star and sensor, uniform within ``+-bias_rad``, constant over a hold, and white
  noise of ``noise_rad`` (1 sigma) per sample (seed 000 §12.3.1: 17 arcsec and +-17 arcsec).

The STR tracks up to 9 stars: here the brightest ones of ``str_mag_max`` or brighter in its
square field (16.4 deg, a representative A-STR-like field; the STR's own catalogue is not in the
seeds) and reports their J2000 direction cosines.  Random draws come from one
``numpy.random.SeedSequence(seed)``: same seed, same measurements.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import canonical, from_axis_angle, mat2qua, qmul, to_matrix
from fcp.algorithms.star_catalogue import StarCatalogue

__all__ = ["ARCSEC", "from_rotvec", "misaligned", "str_tracked_stars", "measure", "attitude_sequence",
           "StarMeasurements"]

ARCSEC = np.pi / (180.0 * 3600.0)
#: Representative STR field (full width, deg) and tracking limits
STR_FOV_DEG = 16.4
STR_MAG_MAX = 6.5
STR_MAX_STARS = 9


def from_rotvec(rotvec) -> np.ndarray:
    """Quaternion of the rotation vector ``rotvec`` (rad): ``from_axis_angle(rotvec/|rotvec|, |rotvec|)``."""
    r = np.asarray(rotvec, dtype=float)
    angle = np.linalg.norm(r, axis=-1)
    safe = np.where(angle[..., None] > 0, r / np.where(angle > 0, angle, 1.0)[..., None], [1.0, 0.0, 0.0])
    return from_axis_angle(safe, angle)


def misaligned(q_nominal, delta) -> np.ndarray:
    """True sensor quaternion of a sensor misaligned by ``delta`` (rad, S/C axes): ``from_rotvec(-delta) (x) q``."""
    return qmul(from_rotvec(-np.asarray(delta, dtype=float)), q_nominal)


def attitude_sequence(n_attitudes: int, q_cam, roll_step_deg: float = 137.5) -> np.ndarray:
    """``n_attitudes`` inertial attitudes whose CAM bore-sights cover the sky evenly (Fibonacci lattice).

    Representative (the seed's attitude profile is in its ref. [7]): the bore-sight of attitude k
    is the k-th point of a Fibonacci sphere, rolled by ``k * roll_step_deg`` about it, so that the
    STR sees varied star patterns too.  Returns ``q_cmd`` (S/C wrt J2000), shape (n, 4).
    """
    if int(n_attitudes) != n_attitudes or n_attitudes < 1:
        raise AlgorithmInputError(f"n_attitudes: expected a positive integer, got {n_attitudes!r}")
    n = int(n_attitudes)
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (3.0 - np.sqrt(5.0)) * k
    w = np.stack([np.sqrt(1 - z ** 2) * np.cos(phi), np.sqrt(1 - z ** 2) * np.sin(phi), z], axis=1)
    ref = np.where(np.abs(w[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    a = np.cross(ref, w)
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    b = np.cross(w, a)
    roll = np.radians(roll_step_deg) * np.arange(n)
    x = np.cos(roll)[:, None] * a + np.sin(roll)[:, None] * b
    y = np.cross(w, x)
    m_cam_j2000 = np.stack([x, y, w], axis=-1)  # CAM axes in J2000 as columns
    m_sc_j2000 = m_cam_j2000 @ to_matrix(q_cam).T[None]  # R_cmd = R_cam_j2000 R_cam^T
    return canonical(mat2qua(m_sc_j2000))


def str_tracked_stars(q_cmd, q_str, catalogue: StarCatalogue, fov_deg: float = STR_FOV_DEG,
                      mag_max: float = STR_MAG_MAX, n_max: int = STR_MAX_STARS) -> np.ndarray:
    """J2000 directions of the stars the STR tracks at each attitude, shape (N, 9, 3); empty slots 0.

    The brightest stars of magnitude <= ``mag_max`` inside the square field ``|X|, |Y| <=
    tan(fov/2)``, as in the STR Autonomous Tracking packet (up to 9 stars).
    """
    q = np.atleast_2d(np.asarray(q_cmd, dtype=float))
    m = to_matrix(q) @ to_matrix(q_str)
    bright = catalogue.mag <= mag_max
    u_all, mag = catalogue.u[bright], catalogue.mag[bright]
    limit = np.tan(np.radians(fov_deg) / 2)
    out = np.zeros((q.shape[0], n_max, 3))
    for i in range(q.shape[0]):
        d = u_all @ m[i]
        front = d[:, 2] > np.cos(np.radians(fov_deg))
        x, y = d[front, 0] / d[front, 2], d[front, 1] / d[front, 2]
        inside = np.flatnonzero(front)[(np.abs(x) <= limit) & (np.abs(y) <= limit)]
        keep = inside[np.argsort(mag[inside], kind="stable")][:n_max]
        out[i, :keep.size] = u_all[keep]
    return out


@dataclass(frozen=True)
class StarMeasurements:
    """Measured CCD coordinates of one sensor, shape (N, n_samples, k) each."""

    xm: np.ndarray
    ym: np.ndarray


def measure(q_cmd, q_sensor_true, u_j2000, n_samples: int, noise_rad: float = 17 * ARCSEC,
            bias_rad: float = 17 * ARCSEC, pointing_error=None, seed=0) -> StarMeasurements:
    """Simulated measurements ``Xm, Ym`` of stars ``u_j2000`` (N, k, 3) by a sensor of true attitude
    ``q_sensor_true`` (wrt S/C), over ``n_samples`` samples per hold.

    ``pointing_error`` (N, 3): commanded-minus-true S/C attitude per hold (rad, S/C axes), common to
    every sensor (give the same array to each).  Empty slots (zero direction) measure 0.
    """
    q = np.atleast_2d(np.asarray(q_cmd, dtype=float))
    u = np.asarray(u_j2000, dtype=float)
    n, k = u.shape[0], u.shape[1]
    dtheta = np.zeros((n, 3)) if pointing_error is None else np.asarray(pointing_error, dtype=float)
    q_true = qmul(q, from_rotvec(-dtheta))
    m = to_matrix(q_true) @ to_matrix(q_sensor_true)
    d = np.einsum("nji,nkj->nki", m, u)
    empty = np.linalg.norm(u, axis=-1) < 0.5
    dz = np.where(empty, 1.0, d[..., 2])
    if np.any(~empty & (dz <= 1e-3)):
        raise AlgorithmInputError("measure: a star is not in front of the sensor; check the star list")
    x, y = d[..., 0] / dz, d[..., 1] / dz
    rng = np.random.default_rng(seed)
    bias = rng.uniform(-bias_rad, bias_rad, size=(n, 1, k, 2))
    noise = rng.normal(0.0, noise_rad, size=(n, int(n_samples), k, 2))
    xy = np.stack([x, y], axis=-1)[:, None] + bias + noise
    xy = np.where(empty[:, None, :, None], 0.0, xy)
    return StarMeasurements(xy[..., 0], xy[..., 1])
