"""Simulator of STR and CAM star measurements for the misalignment calibration (RO-MMT-TN-2180 §12.3).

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
  noise of ``noise_rad`` (1 sigma) per sample (RO-MMT-TN-2180 §12.3.1: 17 arcsec and +-17 arcsec).

The STR tracks up to 9 stars: here the brightest ones of ``str_mag_max`` or brighter in its
square field (16.4 deg, a representative A-STR-like field; the STR's own catalogue is not in the
seeds) and reports their J2000 direction cosines.  Random draws come from one
``numpy.random.SeedSequence(seed)``: same seed, same measurements.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import OBT_CHANNEL, Port, channel, simulator
from fcp.algorithms.quaternion import from_axis_angle, qmul, to_matrix
from fcp.algorithms.star_calibration import COMMANDED_ATTITUDES_PORT, QUATERNION_PORT
from fcp.algorithms.star_catalogue import StarCatalogue

__all__ = ["ARCSEC", "from_rotvec", "misaligned", "str_tracked_stars", "measure", "StarMeasurements",
           "simulate_calibration_tm", "calibration_channels"]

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


def calibration_channels() -> dict[str, tuple[str, str]]:
    """Channel name -> (unit, description) of :func:`simulate_calibration_tm` (besides ``obt``)."""
    out = {}
    for sensor in ("str_a", "str_b"):
        for j in range(1, STR_MAX_STARS + 1):
            for field, what in (("ux", "J2000 direction cosine X"), ("uy", "J2000 direction cosine Y"),
                                ("uz", "J2000 direction cosine Z"), ("x", "measured X (tangent)"),
                                ("y", "measured Y (tangent)")):
                out[f"{sensor}_s{j}_{field}"] = ("1", f"{sensor.upper().replace('_', ' ')} star {j}: {what}")
    for sensor in ("cam_a", "cam_b"):
        for j in range(1, 6):
            for field in ("x", "y"):
                out[f"{sensor}_w{j}_{field}"] = ("1", f"{sensor.upper().replace('_', ' ')} window {j}: measured {field.upper()} (tangent)")
    return out


def _star_tm_channels() -> dict[str, Port]:
    """The packet channels of :func:`simulate_calibration_tm` as procedures see them: the names of
    :func:`calibration_channels` (tests/procedures/test_star_calibration_procedure.py), shorter descriptions."""
    out = {}
    for sensor in ("str_a", "str_b"):
        for j in range(1, 10):
            for name in ("ux", "uy", "uz", "x", "y"):
                out[f"{sensor}_s{j}_{name}"] = channel("1", f"{sensor.upper()} star {j} {name}")
    for sensor in ("cam_a", "cam_b"):
        for j in range(1, 6):
            for name in ("x", "y"):
                out[f"{sensor}_w{j}_{name}"] = channel("1", f"{sensor.upper()} window {j} {name}")
    return out


@simulator(
    summary="STR A/B (1 Hz) and CAM A/B (0.1 Hz) packet TM of the holds: true misalignments, 17 arcsec noise, "
            "+-17 arcsec per-star bias",
    reference="seed 000 §12.3.1",
    inputs={"q_cmd": COMMANDED_ATTITUDES_PORT, "hold_start": Port("s", (None,), "OBT of each hold start"),
            "t_start": Port("s", (), "OBT of the first sample", kind="time"),
            "window_duration": Port("s", (), "TM span"),
            "q_str_a": QUATERNION_PORT, "q_str_b": QUATERNION_PORT, "q_cam_a": QUATERNION_PORT, "q_cam_b": QUATERNION_PORT,
            "cam_u_a": Port("1", (None, 5, 3), "CAM A windows directions"),
            "cam_valid_a": Port("1", (None, 5), "CAM A windows used"),
            "cam_u_b": Port("1", (None, 5, 3), "CAM B windows directions"),
            "cam_valid_b": Port("1", (None, 5), "CAM B windows used"),
            "epoch_jyear": Port("1", (), "epoch of the star positions"),
            "delta_str_a": Port("rad", (3,), "true STR A misalignment"),
            "delta_str_b": Port("rad", (3,), "true STR B misalignment"),
            "delta_cam_b": Port("rad", (3,), "true CAM B misalignment"),
            "noise": Port("rad", (), "measurement noise, 1 sigma"),
            "bias": Port("rad", (), "per-star bias bound"),
            "seed": Port("1", (), "random seed")},
    channels={**OBT_CHANNEL, **_star_tm_channels()},
)
def simulate_calibration_tm(q_cmd, hold_start, t_start: float, window_duration: float, q_str_a, q_str_b, q_cam_a,
                            q_cam_b, cam_u_a, cam_valid_a, cam_u_b, cam_valid_b, catalogue_mag_max: float = 11.0,
                            epoch_jyear: float = 2000.0, delta_str_a=(0.0, -0.1 * np.pi / 180, 0.2 * np.pi / 180),
                            delta_str_b=(0.0, 0.0, 0.0), delta_cam_b=(0.0, 0.0, 0.0), noise: float = 17 * ARCSEC,
                            bias: float = 17 * ARCSEC, pointing_error: float = 20 * ARCSEC, hold_duration: float = 100.0,
                            str_rate: float = 1.0, cam_rate: float = 0.1, seed: int = 0) -> dict[str, np.ndarray]:
    """STR A/B (1 Hz) and CAM A/B (0.1 Hz) packet TM of the calibration, from ``t_start`` for
    ``window_duration`` s (both ends included).

    During the holds the sensors measure (:func:`measure`, misalignments ``delta_*`` in rad, S/C
    axes; CAM A is the reference, aligned); between them (slews) the STR slots and CAM windows
    hold 0 (nothing tracked).  CAM channels are empty between their 10 s samples.
    """
    from fcp.algorithms.star_catalogue import hipparcos
    q = np.asarray(q_cmd, dtype=float)
    n = q.shape[0]
    starts = np.asarray(hold_start, dtype=float)
    obt = float(t_start) + np.arange(int(round(window_duration * str_rate)) + 1) / str_rate
    catalogue = hipparcos(float(catalogue_mag_max), float(epoch_jyear))
    rng = np.random.default_rng(seed)
    pointing = rng.normal(0.0, pointing_error, (n, 3))
    seeds = np.random.SeedSequence(seed).spawn(4)
    tm: dict[str, np.ndarray] = {"obt": obt}
    n_str, n_cam = int(round(hold_duration * str_rate)), int(round(hold_duration * cam_rate))
    for k, (name, q_nom, delta) in enumerate((("str_a", q_str_a, delta_str_a), ("str_b", q_str_b, delta_str_b))):
        u = str_tracked_stars(q, q_nom, catalogue)
        m = measure(q, misaligned(q_nom, delta), u, n_str, noise, bias, pointing, seeds[k])
        values = np.zeros((obt.size, STR_MAX_STARS, 5))
        for i in range(n):
            rows = int(round((starts[i] - t_start) * str_rate)) + np.arange(n_str)
            values[rows, :, :3] = u[i]
            values[rows, :, 3], values[rows, :, 4] = m.xm[i], m.ym[i]
        for j in range(STR_MAX_STARS):
            for f, field in enumerate(("ux", "uy", "uz", "x", "y")):
                tm[f"{name}_s{j + 1}_{field}"] = values[:, j, f]
    cam_rows = np.flatnonzero(np.abs(np.mod((obt - t_start) * cam_rate + 0.5, 1.0) - 0.5) < 1e-9)
    for k, (name, q_nom, delta, u, valid) in enumerate((("cam_a", q_cam_a, (0.0, 0.0, 0.0), cam_u_a, cam_valid_a),
                                                       ("cam_b", q_cam_b, delta_cam_b, cam_u_b, cam_valid_b))):
        u = np.where(np.asarray(valid, dtype=float)[..., None] > 0.5, np.asarray(u, dtype=float), 0.0)
        m = measure(q, misaligned(q_nom, delta), u, n_cam, noise, bias, pointing, seeds[2 + k])
        values = np.zeros((obt.size, 5, 2))
        for i in range(n):
            rows = int(round((starts[i] - t_start) * str_rate)) + np.arange(n_cam) * int(round(str_rate / cam_rate))
            values[rows, :, 0], values[rows, :, 1] = m.xm[i], m.ym[i]
        for j in range(5):
            for f, field in enumerate(("x", "y")):
                column = np.full(obt.size, "", dtype=object)
                column[cam_rows] = [float(v) for v in values[cam_rows, j, f]]
                tm[f"{name}_w{j + 1}_{field}"] = column
    return tm
