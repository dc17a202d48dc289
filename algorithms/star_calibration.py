"""STR / CAM misalignments in-flight calibration (seed 000 §12, procedure FCP-AC0220).

Conventions (ARCHITECTURE §4), stated once here:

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
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import _unit_quaternion, canonical, mat2qua, qmul, to_matrix
from fcp.algorithms.star_catalogue import StarCatalogue, declination_band

__all__ = ["CAM_FOV_DEG", "CAM_MAX_STARS", "attitude_sequence", "AttitudePlan", "attitude_plan", "sensor_axes",
           "cam_boresight_j2000", "boresight_declination", "cam_star_windows", "PairCalibration", "calibrate_pair",
           "predicted_coordinates", "select_cam_stars", "CamStarWindows", "cam_preprocessing",
           "innovations", "mean_innovations", "observation_matrix", "select_str_stars",
           "SensorObservations", "sensor_observations", "linear_dependence", "MisalignmentEstimate",
           "estimate_misalignment", "correct_alignment"]

#: CAM FOV used for the selection: 5 x 5 deg reduced to 4.9 deg for margins (seed 000 §12.2.2)
CAM_FOV_DEG = 4.9
#: Stars the CAM tracks at once (seed 000 §12.2.4.1.3) — also the stars kept per STR (§12.2.4.2.1)
CAM_MAX_STARS = 5
#: Fewest stars per attitude and sensor fcp accepts (issue 11: fewer is an error naming the attitude)
MIN_STARS = 3
# |det| of the four 3x3 minors below which [H_a; H_b] is taken as rank 2 (relative to the rows)
_RANK_TOL = 1e-9


def _unit(q, name: str) -> np.ndarray:
    return _unit_quaternion(q, name)


def _attitudes(q_cmd) -> np.ndarray:
    q = _unit(q_cmd, "q_cmd")
    if q.ndim != 2:
        raise AlgorithmInputError(f"q_cmd: expected the commanded attitudes as an N x 4 array (one row "
                                  f"per inertial attitude, scalar first), got shape {q.shape}")
    return q


def sensor_axes(q_sensor) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sensor axes ``u, v, w`` (w the bore-sight) in S/C axes: the columns of ``to_matrix(q_sensor)``.

    Seed 000 §12.2.4.2 ``[0 u] = conj(Q) (x) [0 1 0 0] (x) Q`` with the seed's ``Q = qconj(q_sensor)``.
    """
    m = to_matrix(_unit(q_sensor, "q_sensor"))
    return m[..., :, 0], m[..., :, 1], m[..., :, 2]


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


def cam_boresight_j2000(q_cmd, q_cam) -> np.ndarray:
    """CAM bore-sight (CAM Z axis) in J2000, seed 000 §12.2.4.1.1: ``rotate(q_cmd, rotate(q_cam, e_z))``.

    ``q_cmd`` shape (..., 4), ``q_cam`` shape (4,); result shape (..., 3), unit vectors.
    """
    m = to_matrix(_unit(q_cmd, "q_cmd")) @ to_matrix(_unit(q_cam, "q_cam"))
    return m[..., :, 2]


def boresight_declination(z) -> np.ndarray:
    """Declination (rad) of a J2000 direction: ``sin(dec) = Z3``, ``cos(dec) = sqrt(Z1^2 + Z2^2)`` (§12.2.4.1.2)."""
    z = np.asarray(z, dtype=float)
    return np.arctan2(z[..., 2], np.hypot(z[..., 0], z[..., 1]))


def predicted_coordinates(q_cmd, q_sensor, u_j2000) -> tuple[np.ndarray, np.ndarray]:
    """Predicted CCD coordinates ``(Xp, Yp)`` of stars of J2000 direction ``u_j2000`` (§12.2.4.1.4).

    ``d = to_matrix(q_sensor).T @ to_matrix(q_cmd).T @ u`` (the seed's
    ``Q_X/SC (x) conj(Q_cmd) (x) [0 u] (x) Q_cmd (x) conj(Q_X/SC)`` with its ``Q_X/SC = qconj(q_sensor)``),
    ``Xp = d_x / d_z``, ``Yp = d_y / d_z``.

    Parameters
    ----------
    q_cmd : array_like, shape (N, 4) or (4,)
    q_sensor : array_like, shape (4,)
    u_j2000 : array_like, shape (N, k, 3) (or (k, 3) with one attitude)

    Raises
    ------
    AlgorithmInputError
        A star at or behind the sensor's focal plane (``d_z <= 0``): not in its field.
    """
    m = to_matrix(_unit(q_cmd, "q_cmd")) @ to_matrix(_unit(q_sensor, "q_sensor"))
    u = np.asarray(u_j2000, dtype=float)
    d = np.einsum("...ji,...kj->...ki", m, u)  # M^T u for every star
    dz = d[..., 2]
    if np.any(dz <= 1e-3):
        where = tuple(int(i) for i in np.argwhere(dz <= 1e-3)[0])
        raise AlgorithmInputError(f"star {where}: direction {d[where].round(4).tolist()} in the sensor frame "
                                  "is not in front of the sensor (d_z <= 0.001): not a star of its field")
    return d[..., 0] / dz, d[..., 1] / dz


def select_cam_stars(boresight, catalogue: StarCatalogue, fov_deg: float = CAM_FOV_DEG,
                     n_stars: int = CAM_MAX_STARS, form: str = "direction_cosines",
                     mag_max: float = 11.0) -> np.ndarray:
    """Catalogue rows of the stars the CAM tracks for one bore-sight (seed 000 §12.2.4.1.3).

    Declination pre-selection (:func:`star_catalogue.declination_band`, ``form`` "ra_dec" or
    "direction_cosines"), FOV test ``Z . u > cos(FOV/2)``, then, if more than ``n_stars``, the
    ``n_stars`` farthest from the bore-sight (smallest ``Z . u``) among the stars in the FOV.
    Returns the rows, farthest first, shape (k,), k <= n_stars.
    """
    z = np.asarray(boresight, dtype=float)
    half = np.radians(fov_deg) / 2.0
    band = declination_band(catalogue, float(boresight_declination(z)), half, form)
    if form == "ra_dec":
        # the seed's "more computations": direction cosines from alpha and delta for the band only
        ra, dec = catalogue.ra[band], catalogue.dec[band]
        u = np.stack([np.cos(dec) * np.cos(ra), np.cos(dec) * np.sin(ra), np.sin(dec)], axis=1)
    else:
        u = catalogue.u[band]
    cos_angle = u @ z
    inside = np.flatnonzero((cos_angle > np.cos(half)) & (catalogue.mag[band] <= mag_max))
    order = inside[np.argsort(cos_angle[inside], kind="stable")][:n_stars]
    return band.start + order


@dataclass(frozen=True)
class CamStarWindows:
    """The CAM star windows of every inertial attitude: what is uplinked (MTL) and reused on ground.

    Attitudes with fewer than ``CAM_MAX_STARS`` stars have their last slots padded (``valid`` False,
    zeros elsewhere).
    """

    boresight: np.ndarray
    """CAM bore-sight in J2000 per attitude, shape (N, 3)"""
    declination: np.ndarray
    """Bore-sight declination (rad), shape (N,)"""
    star_ids: np.ndarray
    """Catalogue identifiers (HIP), 0 for an empty slot, shape (N, 5)"""
    u: np.ndarray
    """Star directions in J2000, shape (N, 5, 3)"""
    mag: np.ndarray
    """Star magnitudes commanded to the CAM, shape (N, 5)"""
    x: np.ndarray
    """Predicted CCD coordinate Xp (tangent of the angle on the CAM X axis), shape (N, 5)"""
    y: np.ndarray
    """Predicted CCD coordinate Yp, shape (N, 5)"""
    valid: np.ndarray
    """Slot holds a star, shape (N, 5)"""
    n_stars: np.ndarray
    """Stars per attitude, shape (N,)"""


def cam_preprocessing(q_cmd, q_cam, catalogue: StarCatalogue | None = None, fov_deg: float = CAM_FOV_DEG,
                      n_stars: int = CAM_MAX_STARS, min_stars: int = MIN_STARS,
                      form: str = "direction_cosines", sensor: str = "CAM", mag_max: float = 11.0) -> CamStarWindows:
    """CAM data pre-processing for every inertial attitude (seed 000 §12.2.4.1).

    Parameters
    ----------
    q_cmd : array_like, shape (N, 4)
        Commanded S/C attitudes wrt J2000 (``ref_cmd_qua``), scalar first.
    q_cam : array_like, shape (4,)
        ``cam_to_sat_qua`` of the CAM (CAM frame wrt S/C frame).
    catalogue : StarCatalogue, optional
        Default: Hipparcos 2 to magnitude 11 at J2000 (:func:`star_catalogue.hipparcos`).
    fov_deg : float
        Field used for the selection (deg), 4.9 by default.
    min_stars : int
        An attitude with fewer stars in the field is an error naming it.

    Returns
    -------
    CamStarWindows
    """
    q = _attitudes(q_cmd)
    qc = _unit(q_cam, "q_cam")
    if catalogue is None:
        from fcp.algorithms.star_catalogue import hipparcos
        catalogue = hipparcos()
    if not (0.0 < fov_deg < 90.0):
        raise AlgorithmInputError(f"fov_deg: expected a field between 0 and 90 deg, got {fov_deg!r}")
    z = cam_boresight_j2000(q, qc)
    n = q.shape[0]
    ids = np.zeros((n, n_stars), dtype=int)
    u = np.zeros((n, n_stars, 3))
    mag = np.zeros((n, n_stars))
    valid = np.zeros((n, n_stars), dtype=bool)
    for i in range(n):
        rows = select_cam_stars(z[i], catalogue, fov_deg, n_stars, form, mag_max)
        if rows.size < min_stars:
            dec, ra = np.degrees(boresight_declination(z[i])), np.degrees(np.arctan2(z[i, 1], z[i, 0])) % 360
            raise AlgorithmInputError(
                f"attitude {i + 1} of {n}: {rows.size} star(s) of magnitude <= {mag_max:g} in the {fov_deg:g} deg {sensor} field "
                f"(bore-sight RA {ra:.2f} deg, Dec {dec:.2f} deg), at least {min_stars} needed: move this "
                f"attitude to a denser star field (or raise the catalogue magnitude limit)")
        k = rows.size
        ids[i, :k], u[i, :k], mag[i, :k], valid[i, :k] = catalogue.ids[rows], catalogue.u[rows], catalogue.mag[rows], True
    # padded slots get the bore-sight itself so that the prediction stays defined (then zeroed)
    u_pred = np.where(valid[..., None], u, z[:, None, :])
    xp, yp = predicted_coordinates(q, qc, u_pred)
    return CamStarWindows(z, boresight_declination(z), ids, u, mag, np.where(valid, xp, 0.0),
                          np.where(valid, yp, 0.0), valid, valid.sum(axis=1))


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

    Corrected from seed 000 §12.2.4.2, which prints ``+Yp w^T`` and ``-Xp w^T`` (see the module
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
    """Coefficients ``(a_a, a_b)``, each shape (2,), with ``a_a @ h_a + a_b @ h_b = 0`` (seed 000 §12.4).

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

    ``method="pairs"`` (seed 000 §12.2.4.2.2): star pairs are formed in order (k-th kept star of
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
