"""The sensor geometry of the STR/CAM calibration (RO-MMT-TN-2180 §12.2.4.1), part of
:mod:`fcp.algorithms.star_calibration` (conventions and seed slips there; import from there): the
sensor axes, the CAM bore-sight and its declination, the predicted CCD coordinates of stars, and
the CAM pre-processing that picks the stars of each window from the catalogue.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import _unit_quaternion, to_matrix
from fcp.algorithms.star_catalogue import StarCatalogue, declination_band


#: CAM FOV used for the selection: 5 x 5 deg reduced to 4.9 deg for margins (RO-MMT-TN-2180 §12.2.2)
CAM_FOV_DEG = 4.9
#: Stars the CAM tracks at once (RO-MMT-TN-2180 §12.2.4.1.3) — also the stars kept per STR (§12.2.4.2.1)
CAM_MAX_STARS = 5
#: Fewest stars per attitude and sensor fcp accepts (issue 11: fewer is an error naming the attitude)
MIN_STARS = 3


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

    RO-MMT-TN-2180 §12.2.4.2 ``[0 u] = conj(Q) (x) [0 1 0 0] (x) Q`` with the seed's ``Q = qconj(q_sensor)``.
    """
    m = to_matrix(_unit(q_sensor, "q_sensor"))
    return m[..., :, 0], m[..., :, 1], m[..., :, 2]


def cam_boresight_j2000(q_cmd, q_cam) -> np.ndarray:
    """CAM bore-sight (CAM Z axis) in J2000, RO-MMT-TN-2180 §12.2.4.1.1: ``rotate(q_cmd, rotate(q_cam, e_z))``.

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
    """Catalogue rows of the stars the CAM tracks for one bore-sight (RO-MMT-TN-2180 §12.2.4.1.3).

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
    """CAM data pre-processing for every inertial attitude (RO-MMT-TN-2180 §12.2.4.1).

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
