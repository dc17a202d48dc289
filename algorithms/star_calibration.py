"""STR / CAM misalignments in-flight calibration (RO-MMT-TN-2180 §12, procedure FCP-AC0220).

Conventions (those of :mod:`fcp.algorithms.quaternion`), stated once here:

- ``q_cmd``: commanded attitude of the S/C with respect to J2000 (scalar first, Hamilton):
  ``v_J2000 = rotate(q_cmd, v_SC)``.  ``q_sensor`` (``str_to_sat_qua``, ``cam_to_sat_qua``):
  attitude of the sensor frame with respect to the S/C frame, ``v_SC = rotate(q_sensor, v_sensor)``;
  the sensor axes ``u, v, w`` (``w`` the bore-sight) in S/C axes are the columns of
  ``to_matrix(q_sensor)``.
- The seed writes the sensor quaternions the other way round: its bore-sight is
  ``Q_cmd (x) conj(Q_CAM/SC) (x) [0 0 0 1] (x) Q_CAM/SC (x) conj(Q_cmd)`` (§12.2.4.1.1) and its
  ``u = conj(Q) (x) [0 1 0 0] (x) Q``, while ``Q_cmd`` is used as ours: the seed's ``Q_X/SC`` is
  ``qconj(q_sensor)``.  Every formula below is the seed's with that substitution.
- CCD coordinates are tangent-plane coordinates ``X = d_x / d_z``, ``Y = d_y / d_z`` of the star
  direction ``d`` in the sensor frame (§12.2.4.1.4, ``Q_star(2)/Q_star(4)``).  The measured ``Xm,
  Ym`` are the same quantities from the sensor.
- Innovation ``dZ = [Xm - R Xp, Ym - R Yp]``, ``R = sqrt((1 + Xm^2 + Ym^2) / (1 + Xp^2 + Yp^2))``
  (§12.2.4.2): it is ``(d_meas - d_pred)_xy / d_meas_z``, exactly linear in the small rotation of
  the star direction, which is why the seed's R factor is there.
- Misalignment ``delta`` (rad, S/C components, small rotation vector): the true sensor frame is
  the nominal one rotated by ``-delta`` about S/C axes, ``q_true = from_rotvec(-delta) (x)
  q_nominal``; ``dZ = H (dtheta + delta)`` with ``dtheta`` the commanded-minus-true attitude
  (the seed's sign, §12.2.4.2).  The estimate of a pair is ``Delta delta = delta_a - delta_b``
  (STR - CAM A, CAM B - CAM A) and :func:`correct_alignment` applies it to sensor ``a``.

Seed slips corrected here (each proved by the round trips of tests/algorithms/test_star_calibration.py):

- Observation matrix (§12.2.4.2): the seed prints ``H = [0; -w^T] Xp + [w^T; 0] Yp + [v^T; -u^T]``.
  Differentiating ``X = d_x/d_z`` gives ``H = [v^T - Yp w^T; -u^T + Xp w^T]``: the Xp and Yp
  terms carry the opposite sign.  With the seed's signs the rotation about each bore-sight comes
  out wrong (``test_seed_observation_matrix_fails_the_round_trip``).
- Final CAM star selection (§12.2.4.1.3): "the five stars minimizing Z.u among all pre-selected
  stars" must be among the stars *in the FOV*; the pre-selection is only a declination band.
- §12.4: the right-hand side is ``-A_CAM2 L_CAM2^T`` (the seed writes ``L_CAM1``); the four
  determinants it then gives are right.
- CAM A / CAM B with identical nominal orientations (§12.2.4.2.2): the four determinants vanish
  (``H_CAMA = H_CAMB``); the seed's coefficients ``[1 1]`` and ``[-1 -1]`` taken as one scalar
  combination leave the rotation about ``u + v`` unobservable; fcp subtracts the innovation vectors
  (``[1 0]/[-1 0]`` and ``[0 1]/[0 -1]``, of which the seed's pair is the sum), two rows per star.

This module is the subject's entry point (the attitude plan, the procedure steps of FCP-AC0220,
the alignment correction); its parts, importable from here: :mod:`fcp.algorithms._star_geometry`
(sensor axes, predicted CCD coordinates, the CAM pre-processing of §12.2.4.1) and
:mod:`fcp.algorithms._star_misalignment` (innovations, observation matrix, §12.4, the least-squares
estimate of a pair).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# The parts of the subject, their public names importable from here as before
from fcp.algorithms._star_geometry import (CAM_FOV_DEG, CAM_MAX_STARS, MIN_STARS, CamStarWindows,  # noqa: F401
                                           _attitudes, _unit, boresight_declination, cam_boresight_j2000,
                                           cam_preprocessing, predicted_coordinates, select_cam_stars, sensor_axes)
from fcp.algorithms._star_misalignment import (MisalignmentEstimate, SensorObservations, estimate_misalignment,
                                               innovations, linear_dependence, mean_innovations, observation_matrix,
                                               select_str_stars, sensor_observations)
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import canonical, mat2qua, qmul, to_matrix
from fcp.algorithms.star_catalogue import StarCatalogue, declination_band  # noqa: F401 (importable from here as before)

__all__ = ["CAM_FOV_DEG", "CAM_MAX_STARS", "attitude_sequence", "AttitudePlan", "attitude_plan", "sensor_axes",
           "cam_boresight_j2000", "boresight_declination", "cam_star_windows", "PairCalibration", "calibrate_pair",
           "predicted_coordinates", "select_cam_stars", "CamStarWindows", "cam_preprocessing",
           "innovations", "mean_innovations", "observation_matrix", "select_str_stars",
           "SensorObservations", "sensor_observations", "linear_dependence", "MisalignmentEstimate",
           "estimate_misalignment", "correct_alignment"]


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
    m_sc_j2000 = m_cam_j2000 @ to_matrix(_unit(q_cam, "q_cam")).T[None]  # R_cmd = R_cam_j2000 R_cam^T
    return canonical(mat2qua(m_sc_j2000))


@dataclass(frozen=True)
class AttitudePlan:
    """The inertial attitudes of the calibration and their hold phases."""

    q_cmd: np.ndarray
    """Commanded S/C attitude wrt J2000 of each hold (ref_cmd_qua), shape (N, 4)"""
    hold_start: np.ndarray
    """OBT of the start of each hold (s), shape (N,)"""
    window_duration: float
    """From the first hold start to the end of the last hold (s): the TM window of the evaluation"""


QUATERNION_PORT = Port("1", (4,), "quaternion, scalar first")
COMMANDED_ATTITUDES_PORT = Port("1", (None, 4), "commanded S/C attitude wrt J2000 per hold (ref_cmd_qua), scalar first")
_PAIR_OUTPUTS = {
    "delta": Port("rad", (3,), "Delta delta = delta_a - delta_b, S/C axes"),
    "sigma": Port("rad", (3,), "formal 1-sigma of delta"),
    "q_new": Port("1", (4,), "corrected quaternion of sensor a (sensor frame wrt S/C)"),
    "max_abs_delta": Port("rad", (), "largest component of delta"),
    "rms_residual": Port("1", (), "RMS of the least-squares residuals (tangent CCD units)"),
    "n_rows": Port("1", (), "rows of the stacked least squares"),
    "condition": Port("1", (), "condition number of the stacked observation matrix"),
    "convergence": Port("rad", (None, 3), "estimate with the first n attitudes"),
    "convergence_attitudes": Port("1", (None,), "n of each convergence row"),
}


@declare(
    summary="Inertial attitudes of the STR/CAM calibration (CAM bore-sights over the sky) and their hold dates",
    reference="seed 000 §12.2.1",
    inputs={"n_attitudes": Port("1", (), "number of inertial attitudes (100 in the seed)"),
            "q_cam": Port("1", (4,), "cam_to_sat_qua of CAM A"),
            "t_start": Port("s", (), "OBT of the first hold start", kind="time"),
            "hold_duration": Port("s", (), "inertial hold (100 s)"),
            "transition_duration": Port("s", (), "slew between two holds")},
    outputs={"q_cmd": COMMANDED_ATTITUDES_PORT, "hold_start": Port("s", (None,), "OBT of each hold start"),
             "window_duration": Port("s", (), "first hold start to last hold end")},
)
def attitude_plan(n_attitudes, q_cam, t_start: float, hold_duration: float = 100.0,
                  transition_duration: float = 200.0, roll_step_deg: float = 137.5) -> AttitudePlan:
    """Attitude sequence (:func:`attitude_sequence`) and hold dates: hold n starts at
    ``t_start + (n - 1) (hold_duration + transition_duration)`` (OBT, s), whole seconds, so that the
    1 Hz STR and 0.1 Hz CAM samples of a hold fall on the TM grid."""
    for name, value in (("hold_duration", hold_duration), ("transition_duration", transition_duration)):
        if not (np.isfinite(value) and value > 0 and abs(value / 10.0 - round(value / 10.0)) < 1e-9):
            raise AlgorithmInputError(f"{name}: expected a positive multiple of 10 s (the CAM TM period), got {value!r} s")
    q = attitude_sequence(n_attitudes, q_cam, roll_step_deg)
    period = float(hold_duration + transition_duration)
    starts = float(t_start) + period * np.arange(q.shape[0])
    return AttitudePlan(q, starts, float(starts[-1] - t_start + hold_duration))


@declare(
    summary="Q_new = Q_old . [sqrt(1 - |dd|^2/4), dd/2] in fcp's convention",
    reference="seed 000 §12.2.4.3",
    inputs={"q_old": QUATERNION_PORT, "delta": Port("rad", (3,), "relative misalignment, S/C axes")},
    outputs={"q_new": QUATERNION_PORT},
)
def correct_alignment(q_old, delta) -> np.ndarray:
    """Corrected sensor quaternion ``Q_new = Q_old . [sqrt(1 - |dd|^2 / 4), dd / 2]`` (§12.2.4.3).

    In fcp's convention (``q`` = sensor frame wrt S/C, scalar-first Hamilton) the seed's ``Q`` is
    ``qconj(q)`` (module docstring), so ``conj(q_new) = conj(q_old) (x) p`` gives
    ``q_new = qconj(p) (x) q_old = qmul([sqrt(1 - |dd|^2/4), -dd/2], q_old)``: the sensor frame
    rotated by ``-dd`` about S/C axes, undoing the misalignment ``dd`` of the module's convention.

    Parameters
    ----------
    q_old : array_like, shape (4,)
        Current ``str_to_sat_qua`` / ``cam_to_sat_qua`` (unit, scalar first).
    delta : array_like, shape (3,)
        Estimated relative misalignment (rad, S/C axes), ``|delta| < 2``.

    Returns
    -------
    ndarray, shape (4,)
        Unit quaternion (exactly, the correction quaternion being unit), sign as ``qmul`` gives it.
    """
    q = _unit(q_old, "q_old")
    d = np.asarray(delta, dtype=float)
    if q.shape != (4,):
        raise AlgorithmInputError(f"q_old: expected one quaternion of shape (4,), got {q.shape}")
    if d.shape != (3,) or not np.all(np.isfinite(d)):
        raise AlgorithmInputError(f"delta: expected 3 finite components (rad, S/C axes), got {d.tolist()}")
    half2 = float(d @ d) / 4.0
    if half2 >= 1.0:
        raise AlgorithmInputError(f"delta: |delta| = {np.sqrt(4 * half2):.6g} rad, the seed's small-angle correction "
                                  "needs |delta| < 2 rad (a calibration is a fraction of a degree: check the units)")
    p = np.concatenate([[np.sqrt(1.0 - half2)], -d / 2.0])
    return qmul(p, q)


# ------------------------------------------------------------------ procedure glue (FCP-AC0220)

#: STR Autonomous Tracking packet, per star slot: J2000 direction cosines then CCD coordinates
STR_PACKET_FIELDS = ("ux", "uy", "uz", "x", "y")
STR_SLOTS = 9
#: CAM Point Target Tracking packet, per window: CCD coordinates
CAM_PACKET_FIELDS = ("x", "y")


@declare(
    summary="CAM pre-processing: stars of the 4.9 deg field (Hipparcos 2), the five farthest, predicted CCD coordinates",
    reference="seed 000 §12.2.4.1",
    inputs={"q_cmd": COMMANDED_ATTITUDES_PORT, "q_cam": Port("1", (4,), "cam_to_sat_qua of the CAM"),
            "fov": Port("rad", (), "field used for the selection (4.9 deg)"),
            "mag_max": Port("1", (), "faintest magnitude (11, the CAM sensitivity)"),
            "epoch_jyear": Port("1", (), "epoch of the star positions (Julian year)"),
            "sensor": Port("1", (), "name of the CAM in messages, e.g. 'CAM A'", kind="string")},
    outputs={"x": Port("1", (None, 5), "predicted Xp per attitude and window"),
             "y": Port("1", (None, 5), "predicted Yp per attitude and window"),
             "mag": Port("1", (None, 5), "star magnitudes"),
             "n_stars": Port("1", (None,), "stars per attitude"),
             "star_ids": Port("1", (None, 5), "HIP numbers (0: empty window)"),
             "u": Port("1", (None, 5, 3), "star directions, J2000"),
             "valid": Port("1", (None, 5), "1 where the window holds a star"),
             "declination": Port("rad", (None,), "CAM bore-sight declination")},
    extract={"valid": lambda r: r.valid.astype(float), "n_stars": lambda r: r.n_stars.astype(float)},
)
def cam_star_windows(q_cmd, q_cam, fov: float = np.radians(CAM_FOV_DEG), mag_max: float = 11.0,
                     epoch_jyear: float = 2000.0, sensor: str = "CAM") -> CamStarWindows:
    """:func:`cam_preprocessing` on the Hipparcos catalogue at ``epoch_jyear``, field ``fov`` in rad."""
    from fcp.algorithms.star_catalogue import hipparcos
    return cam_preprocessing(q_cmd, q_cam, hipparcos(float(mag_max), float(epoch_jyear)), float(np.degrees(fov)),
                             sensor=sensor, mag_max=float(mag_max))


def _hold_samples(packet, name: str, hold_start, window_start: float, rate: float, n_samples: int,
                  columns: int) -> np.ndarray:
    """The samples of every hold, shape (N, n_samples, columns), from a uniform TM window."""
    p = np.asarray(packet, dtype=float)
    if p.ndim != 2 or p.shape[1] != columns:
        raise AlgorithmInputError(f"{name}: expected the packet TM as (samples, {columns}) columns, got shape {p.shape}")
    first = np.rint((np.asarray(hold_start, dtype=float) - window_start) * rate).astype(int)
    if first.min() < 0 or first.max() + n_samples > p.shape[0]:
        i = int(np.argmax((first < 0) | (first + n_samples > p.shape[0])))
        raise AlgorithmInputError(f"{name}: hold {i + 1} ({n_samples} samples from OBT {float(hold_start[i]):.0f} s) is "
                                  f"outside the TM window of {p.shape[0]} samples from OBT {window_start:.0f} s: "
                                  "record TM covering every hold")
    return p[first[:, None] + np.arange(n_samples)[None, :]]


def _observations(kind: str, name: str, q_cmd, q_sensor, packet, hold_start, window_start, rate, n_samples,
                  u=None, valid=None) -> SensorObservations:
    if kind == "str":
        samples = _hold_samples(packet, f"{name} packet", hold_start, window_start, rate, n_samples,
                                STR_SLOTS * len(STR_PACKET_FIELDS))
        samples = samples.reshape(samples.shape[0], n_samples, STR_SLOTS, len(STR_PACKET_FIELDS))
        # the direction cosines stay the same over an inertial hold (§12.2.2): the first sample's
        u_str = samples[:, 0, :, :3]
        return sensor_observations(q_cmd, q_sensor, u_str, samples[..., 3], samples[..., 4], sensor=name)
    if kind == "cam":
        samples = _hold_samples(packet, f"{name} packet", hold_start, window_start, rate, n_samples,
                                CAM_MAX_STARS * len(CAM_PACKET_FIELDS))
        samples = samples.reshape(samples.shape[0], n_samples, CAM_MAX_STARS, 2)
        return sensor_observations(q_cmd, q_sensor, u, samples[..., 0], samples[..., 1],
                                   valid=np.asarray(valid) > 0.5, sensor=name)
    raise AlgorithmInputError(f"kind of {name}: expected 'str' or 'cam', got {kind!r}")


@dataclass(frozen=True)
class PairCalibration:
    """One sensor pair of FCP-AC0220: the estimate and the corrected quaternion of sensor a."""

    delta: np.ndarray
    """Delta delta = delta_a - delta_b (rad, S/C axes), shape (3,)"""
    sigma: np.ndarray
    """Formal 1-sigma (rad), shape (3,)"""
    q_new: np.ndarray
    """Corrected quaternion of sensor a (:func:`correct_alignment`), shape (4,)"""
    max_abs_delta: float
    """Largest component of delta (rad)"""
    rms_residual: float
    """RMS of the least-squares residuals (CCD units, tangent)"""
    n_rows: int
    """Rows of the stacked least squares"""
    condition: float
    """Condition number of the stacked observation matrix"""
    convergence: np.ndarray
    """Estimate with the first n attitudes (rad), shape (K, 3)"""
    convergence_attitudes: np.ndarray
    """n of each convergence row, shape (K,)"""


@declare(
    summary="Misalignment of a STR (or CAM B) wrt CAM A from the packet TM: innovations, H, §12.4, least squares, Q_new",
    reference="seed 000 §12.2.4.2, §12.2.4.3, §12.4",
    inputs={"q_cmd": COMMANDED_ATTITUDES_PORT, "hold_start": Port("s", (None,), "OBT of each hold start"),
            "window_start": Port("s", (), "OBT of the first sample of the TM windows", kind="time"),
            "q_a": Port("1", (4,), "str_to_sat_qua (or cam_to_sat_qua_B) to calibrate"),
            "packet_a": Port("1", (None, None), "sensor a packet TM: STR 9 x (ux, uy, uz, x, y) or CAM 5 x (x, y)"),
            "rate_a": Port("Hz", (), "sensor a packet rate"),
            "samples_a": Port("1", (), "sensor a samples per hold (100 STR, 10 CAM)"),
            "q_b": Port("1", (4,), "cam_to_sat_qua_A (the reference)"),
            "packet_b": Port("1", (None, 10), "CAM A packet TM: 5 x (x, y)"),
            "rate_b": Port("Hz", (), "CAM A packet rate"),
            "samples_b": Port("1", (), "CAM A samples per hold"),
            "u_b": Port("1", (None, 5, 3), "CAM A star windows: directions, J2000"),
            "valid_b": Port("1", (None, 5), "CAM A star windows: 1 where a star"),
            "kind_a": Port("1", (), "'str' or 'cam'", kind="string"),
            "u_a": Port("1", (None, 5, 3), "CAM B star windows (kind_a 'cam')"),
            "valid_a": Port("1", (None, 5), "CAM B windows: 1 where a star (kind_a 'cam')"),
            "pair": Port("1", (), "name of the pair in messages, e.g. 'STR A/CAM A'", kind="string"),
            "method": Port("1", (), "'attitude' (default: attitude deviation eliminated per attitude) or "
                                   "'pairs' (the seed's per star pair)", kind="string")},
    outputs=_PAIR_OUTPUTS,
)
def calibrate_pair(q_cmd, hold_start, window_start: float, q_a, packet_a, rate_a: float, samples_a: int,
                   q_b, packet_b, rate_b: float, samples_b: int, u_b, valid_b, kind_a: str = "str",
                   u_a=None, valid_a=None, pair: str = "STR A/CAM A", method: str = "attitude") -> PairCalibration:
    """Misalignment of sensor a (STR, or CAM B) with respect to CAM b from the packet TM (§12.2.4.2-3).

    ``packet_a``: STR packet, 9 slots x (ux, uy, uz, x, y) per sample, or CAM packet, 5 windows x
    (x, y); ``packet_b``: CAM A packet.  ``u_b, valid_b`` (and ``u_a, valid_a`` for a CAM): the
    star windows of the preparation.  Samples of hold n: ``samples`` from ``hold_start[n]`` at
    ``rate`` (Hz) in a TM window starting at ``window_start`` (OBT, s).  ``method``: see
    :func:`estimate_misalignment` ("attitude" by default, "pairs" for the seed's exact processing).
    """
    names = pair.split("/")
    name_a, name_b = (names + ["sensor b"])[:2] if len(names) == 2 else ("sensor a", "sensor b")
    q = _attitudes(q_cmd)
    obs_a = _observations(kind_a, name_a, q, q_a, packet_a, hold_start, window_start, rate_a, int(samples_a), u_a, valid_a)
    obs_b = _observations("cam", name_b, q, q_b, packet_b, hold_start, window_start, rate_b, int(samples_b), u_b, valid_b)
    est = estimate_misalignment(obs_a, obs_b, pair, method=method)
    return PairCalibration(est.delta, est.sigma, correct_alignment(q_a, est.delta), float(np.max(np.abs(est.delta))),
                           float(np.sqrt(np.mean(est.residuals ** 2))), est.n_rows, est.condition, est.convergence,
                           est.convergence_attitudes.astype(float))
