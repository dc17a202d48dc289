"""Attitude determination on ground during a star tracker blinding (Keil & Herfort, Keil & Herfort).

The public face of the subject: Eq. 1 (residual gyro bias), the §3.2 direction from two
projected angles, Eq. 2 (orbit to direction uncertainty), the Earth direction in the S/C frame
from HGA slews (the mirror-symmetry fit of §3.3), the HGA boresight calibration (§3.1, §5.2), the
SAS Sun angle (§4.1, §5.3), the self-consistent rotation about the Earth direction (§4.3) and
Rosetta's Earth Strobing Mode (§6).  Every name is importable from here; the parts: the §3.2
angles, the symmetry fit and the boresight calibration are :mod:`fcp.algorithms.hga_signal`'s (the
antenna's subject), the SAS is :mod:`fcp.algorithms._contingency_sas` and the ESM
:mod:`fcp.algorithms._contingency_esm`.

Conventions (stated once here, again where they matter):

- Frames: ``E`` the *estimated* S/C frame (the attitude the AOCMS reports in TM), ``T`` the true
  S/C frame.  The HGA frame is the S/C frame (nominal boresight +Z, slews about X and Y as in
  Keil & Herfort Fig. 1); the calibrated boresight ``b`` is a unit vector in it.
- ``delta`` is the rotation matrix of T wrt E (columns: T's axes in E), so that
  ``R_true = R_est @ delta``.  The *drift* of Eq. 1 is the rotation of E wrt T (``delta.T``): the
  on-board estimate runs ahead of the truth by it when the frozen bias is too small.
- Gyro bias: the on-board rate is ``measured - bias``; the residual bias ``r`` of Eq. 1 is
  ``b_true - b_frozen``, the correction to add to the on-board bias.
- Angles ``x, y`` of a direction ``d`` (§3.2): ``tan x = d_x / d_z``, ``tan y = d_y / d_z`` (the
  angles of its projections on the x/z and y/z planes from z).
- SI: rad, s, rad/s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fcp.algorithms._contingency_esm import EsmBias, esm_gyro_bias, esm_gyro_bias_uniform, esm_peak_times
from fcp.algorithms._contingency_sas import (SAS_PYRAMID_ANGLE, sas_calibrated_angle, sas_calibration,
                                             sas_normalised_difference, sas_sun_angle)
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.hga_signal import (SIGNAL_PORT, BoresightCalibration, SymmetryFit, angles_from_direction,
                                       beam_loss_db, boresight_calibration, direction_from_angles, symmetry_axis)
from fcp.algorithms.inputs import direction, finite
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import axis_angle, from_axis_angle, mat2qua, to_matrix

__all__ = ["SAS_PYRAMID_ANGLE", "residual_gyro_bias", "direction_from_angles", "angles_from_direction",
           "direction_uncertainty", "slew_excursion", "earth_direction_from_slews", "EarthDirectionFit",
           "SymmetryFit", "symmetry_axis", "BoresightCalibration", "boresight_calibration", "beam_loss_db",
           "sas_normalised_difference", "sas_sun_angle", "sas_calibration", "sas_calibrated_angle",
           "AttitudeSolution", "self_consistent_attitude", "hga_slew_profile", "SlewProfile",
           "bias_update", "BiasUpdate", "esm_peak_times", "esm_gyro_bias", "esm_gyro_bias_uniform", "EsmBias",
           "earth_direction_in_sc"]


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    return to_matrix(from_axis_angle(axis, angle))


def _minimal_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation matrix taking unit ``a`` to unit ``b``."""
    c = np.cross(a, b)
    s = np.linalg.norm(c)
    if s < 1e-15:
        return np.eye(3)
    return _rotation(c / s, math.atan2(s, float(a @ b)))


# ------------------------------------------------------------------------ Eq. 1, §3.2, Eq. 2

@declare(
    summary="Average residual gyro bias: drift angle times drift axis over the elapsed time (Eq. 1)",
    reference="seed 003 §2, Eq. 1",
    inputs={"drift_angle": Port("rad", (), "drift of the estimated wrt the true attitude"),
            "drift_axis": Port("1", (3,), "drift axis, S/C frame"),
            "elapsed": Port("s", (), "time since the bias estimation was frozen")},
    outputs={"bias": Port("rad/s", (3,), "residual bias b_true - b_frozen, S/C frame")},
)
def residual_gyro_bias(drift_angle, drift_axis, elapsed) -> np.ndarray:
    """Average residual gyro bias, Eq. 1: ``bias = drift_angle * drift_axis / elapsed``.

    Parameters
    ----------
    drift_angle : float, rad
        Angle of the drift: the rotation of the estimated S/C frame wrt the true one accumulated
        since the gyro bias estimation was frozen (§2: "determined minus nominal attitude").
    drift_axis : array_like, shape (3,)
        Its axis, S/C frame (normalised here).
    elapsed : float, s
        Time since the bias was frozen (Delta t > 0).

    Returns
    -------
    ndarray, shape (3,), rad/s
        Residual bias ``b_true - b_frozen`` (add it to the on-board bias; the on-board rate is
        measured minus bias).

    The seed prints the axis with a dot over it (e_phi dot) as if it were a rate; it is the unit
    vector of the drift axis, the rate being the division by Delta t.
    """
    angle = float(finite("drift_angle", drift_angle, ()))
    dt = float(finite("elapsed", elapsed, ()))
    if dt <= 0.0:
        raise AlgorithmInputError(f"elapsed: expected a positive time since the bias was frozen, got {dt} s")
    return angle * direction("drift_axis", drift_axis) / dt


@declare(
    summary="Direction uncertainty from the orbit uncertainty: 1/r (Eq. 2)",
    reference="seed 003 §2.2, Eq. 2",
    inputs={"position_sigma": Port("km", (), "orbit determination uncertainty"),
            "distance": Port("km", (), "distance to the body")},
    outputs={"sigma": Port("rad", (), "direction uncertainty")},
)
def direction_uncertainty(position_sigma, distance) -> float:
    """Direction uncertainty (rad) of a body seen from the S/C from its orbit uncertainty, Eq. 2.

    Planar geometry: a displacement Delta along the polar angle phi at distance r is
    ``Delta = r phi``, so ``d phi / d Delta = 1 / r`` (the seed prints ``(r d phi / d phi)^-1``,
    i.e. ``(d Delta / d phi)^-1``).  ``position_sigma`` and ``distance`` in the same unit (m or km).
    """
    sigma = float(finite("position_sigma", position_sigma, ()))
    r = float(finite("distance", distance, ()))
    if r <= 0.0 or sigma < 0.0:
        raise AlgorithmInputError(f"distance, position_sigma: expected distance > 0 and sigma >= 0, got {r}, {sigma}")
    return sigma / r


# ------------------------------------------------------------------------ §3: Earth direction from HGA slews

def slew_excursion(quaternions, q_reference) -> np.ndarray:
    """Angular excursions ``(x, y)`` of the nominal boresight (+Z) during a slew, from attitude TM.

    ``quaternions`` (n, 4) are the *estimated* attitudes in TM (wrt J2000, scalar first; not the
    commanded ones: the control error is then ruled out, §3.2), ``q_reference`` the nominal
    attitude the slew is made about, (4,) or one per sample (n, 4) when the guidance moves (the
    Ephemeris guidance turns by about 0.4 deg/day, §2.1).  The excursion is the angle pair of
    :func:`direction_from_angles` of the current +Z in the reference frame: a rotation by phi about
    X moves it to y = -phi, about Y to x = +phi (Fig. 1).  Returns (n, 2), rad.
    """
    q = finite("quaternions", quaternions, (None, 4))
    ref = finite("q_reference", q_reference)
    if ref.shape not in ((4,), q.shape):
        raise AlgorithmInputError(f"q_reference: expected shape (4,) or {q.shape}, got {ref.shape}")
    r_ref = to_matrix(ref)
    z = np.einsum("...ji,...j->...i", r_ref, to_matrix(q)[..., :, 2]) if ref.ndim == 2 else to_matrix(q)[:, :, 2] @ r_ref
    return np.column_stack([np.arctan2(z[:, 0], z[:, 2]), np.arctan2(z[:, 1], z[:, 2])])


@dataclass(frozen=True)
class EarthDirectionFit:
    """Earth direction relative to the true boresight from the two slews (§3.3)."""

    x_det: float  # rad, Earth minus boresight angle in the x/z plane (estimated-frame axes)
    y_det: float  # rad, same in the y/z plane
    sigma_x: float  # rad, 1 sigma
    sigma_y: float  # rad
    used_x: int  # samples with a counterpart on the mirror branch (y slew, giving x_det)
    used_y: int  # (x slew, giving y_det)
    earth_direction: np.ndarray  # (3,) Earth in the HGA frame, rotation about Z not yet known
    depointing: float  # rad, angle between the nominal boresight (+Z) and that Earth direction
    fit_x: SymmetryFit
    fit_y: SymmetryFit


_Q_SERIES = Port("1", (None, 4), "estimated attitude TM (wrt J2000, scalar first)")
_DIR = "direction (normalised here)"


@declare(
    summary="x_det, y_det: Earth direction relative to the true HGA boresight from the signal during the X and Y slews "
            "(mirror-symmetry fit)",
    reference="seed 003 §3.2, §3.3",
    inputs={"q_x_slew": _Q_SERIES, "signal_x": SIGNAL_PORT, "q_y_slew": _Q_SERIES, "signal_y": SIGNAL_PORT,
            "boresight": Port("1", (3,), "calibrated HGA boresight, HGA = S/C frame"),
            "q_reference": Port("1", (4,), "nominal attitude the slews are made about", also_shapes=((None, 4),)),
            "min_counterparts": Port("1", (), "fewest usable samples per slew")},
    outputs={"x_det": Port("rad", (), "Earth minus boresight, x/z plane (from the Y slew)"),
             "y_det": Port("rad", (), "Earth minus boresight, y/z plane (from the X slew)"),
             "sigma_x": Port("rad", (), "1 sigma of x_det"), "sigma_y": Port("rad", (), "1 sigma of y_det"),
             "used_x": Port("1", (), "samples with a mirror counterpart (Y slew)"),
             "used_y": Port("1", (), "samples with a mirror counterpart (X slew)"),
             "earth_direction": Port("1", (3,), "Earth in the HGA frame (rotation about Z not yet known)"),
             "depointing": Port("rad", (), "nominal boresight (+Z) to the Earth")},
)
def earth_direction_from_slews(q_x_slew, signal_x, q_y_slew, signal_y, boresight, q_reference,
                               min_counterparts=10) -> EarthDirectionFit:
    """x_det and y_det from the signal strength recorded at the ground station during the slew
    about X (giving y_det) and about Y (giving x_det), Keil & Herfort §3.

    The signal is a function of the angle between the true boresight and the Earth; during a
    rotation about X every direction's y angle moves by the same amount, so the signal against the
    y excursion is symmetric about ``y_det = y(Earth) - y(boresight)`` exactly, whatever the beam
    shape: :func:`symmetry_axis` finds that axis from the samples that have a counterpart of equal
    strength on the mirror branch.  The slew axes are the estimated frame's: a drift about the
    transversal axes enters at second order (§3.2 reason 1), one about Z rotates the x/y
    coordinates (first order), which :func:`self_consistent_attitude` solves for.

    Parameters
    ----------
    q_x_slew, q_y_slew : array_like, shape (n, 4)
        Estimated attitude TM during each slew (wrt J2000, scalar first), time-correlated with
    signal_x, signal_y : array_like, shape (n,), dB
        the ground station signal strength (AGC) at the same times (light time removed).
    boresight : array_like, shape (3,)
        Calibrated HGA boresight, HGA = S/C frame (seed: (-0.00205937, 0.000215615, 0.999998)).
    q_reference : array_like, shape (4,) or (n_x + n_y, 4)
        Nominal attitude the slews are made about (see :func:`slew_excursion`): one, or one per
        sample of the X slew then of the Y slew when the guidance moves.
    """
    b = direction("boresight", boresight)
    qx = finite("q_x_slew", q_x_slew, (None, 4))
    qy = finite("q_y_slew", q_y_slew, (None, 4))
    ref = finite("q_reference", q_reference)
    if ref.shape == (4,):
        ref_x = ref_y = ref
    elif ref.shape == (len(qx) + len(qy), 4):
        ref_x, ref_y = ref[: len(qx)], ref[len(qx):]
    else:
        raise AlgorithmInputError(f"q_reference: expected shape (4,) or ({len(qx) + len(qy)}, 4) (one per sample of the X "
                                  f"slew then of the Y slew), got {ref.shape}")
    fit_y = symmetry_axis(slew_excursion(qx, ref_x)[:, 1], signal_x, min_counterparts=min_counterparts,
                          what="slew about X (y excursion)")
    fit_x = symmetry_axis(slew_excursion(qy, ref_y)[:, 0], signal_y, min_counterparts=min_counterparts,
                          what="slew about Y (x excursion)")
    earth = earth_direction_in_sc(fit_x.center, fit_y.center, b)
    return EarthDirectionFit(
        x_det=fit_x.center, y_det=fit_y.center, sigma_x=fit_x.sigma, sigma_y=fit_y.sigma, used_x=fit_x.used,
        used_y=fit_y.used, earth_direction=earth, depointing=math.atan2(math.hypot(earth[0], earth[1]), earth[2]),
        fit_x=fit_x, fit_y=fit_y)


def earth_direction_in_sc(x_det, y_det, boresight, z_rotation=0.0) -> np.ndarray:
    """Earth direction in the true HGA frame from x_det, y_det measured along axes turned by
    ``z_rotation`` (rad) about Z from the true ones (§3.2).

    The angles add to the boresight's in the slew frame S (``S = Rz(z_rotation)`` in the true
    frame): ``e_S = direction_from_angles(x(b_S) + x_det, y(b_S) + y_det)``, ``e = Rz e_S``.  For
    90 deg this is the seed's illustration ``(-y_det, x_det, sqrt(1 - x_det^2 - y_det^2))`` (for a
    boresight on Z, to first order in the angles).  §3.3: "these values need to be added to those
    for the calibrated boresight".
    """
    b = direction("boresight", boresight)
    rz = _rotation(np.array([0.0, 0.0, 1.0]), float(z_rotation))
    bx, by = angles_from_direction(rz.T @ b)
    return rz @ direction_from_angles(bx + float(x_det), by + float(y_det))


# ------------------------------------------------------------------------ §3.1 slew design

@dataclass(frozen=True)
class SlewProfile:
    times: np.ndarray  # (n,) s from the slew start
    quaternions: np.ndarray  # (n, 4) attitude wrt J2000
    rates: np.ndarray  # (n, 3) rad/s body rates
    angles: np.ndarray  # (n,) rad rotation about the slew axis
    max_rate: float  # rad/s


@declare(
    summary="Attitude profile of one HGA slew: amplitude sin(2 pi t / T) about a transversal axis",
    reference="seed 003 §3.1, Fig. 2",
    inputs={"q_nominal": Port("1", (4,), "nominal attitude (HGA on the Earth), wrt J2000"),
            "axis": Port("1", (3,), "slew axis, S/C frame"), "amplitude": Port("rad", (), "slew amplitude (1 deg)"),
            "duration": Port("s", (), "slew duration"), "dt": Port("s", (), "profile step")},
    outputs={"times": Port("s", (None,), "time from the slew start"),
             "quaternions": Port("1", (None, 4), "attitude profile"),
             "rates": Port("rad/s", (None, 3), "body rates"), "angles": Port("rad", (None,), "slew angle"),
             "max_rate": Port("rad/s", (), "largest rate")},
)
def hga_slew_profile(q_nominal, axis, amplitude, duration, dt) -> SlewProfile:
    """Attitude profile of one HGA slew about the S/C ``axis`` (§3.1, Fig. 2).

    The rotation angle is ``amplitude * sin(2 pi t / duration)``: from the nominal attitude to
    +amplitude, back, to -amplitude and back, with a continuous rate (smooth, so that the seventh
    order Chebyshev guidance fits it).  About +X a positive angle moves the boresight towards -y,
    about +Y towards +x, the order of Fig. 2.  ``q_nominal`` wrt J2000, scalar first; ``axis``
    (3,) S/C frame; ``amplitude`` rad (1 deg in the seed), ``duration`` and ``dt`` s.
    """
    q0 = finite("q_nominal", q_nominal, (4,))
    u = direction("axis", axis)
    a = float(finite("amplitude", amplitude, ()))
    T = float(finite("duration", duration, ()))
    step = float(finite("dt", dt, ()))
    if T <= 0 or step <= 0 or T / step < 8 or T / step > 100_000:
        raise AlgorithmInputError(f"duration, dt: expected 8 to 100000 steps of dt > 0 in the slew, got {T} s and {step} s")
    times = np.linspace(0.0, T, int(round(T / step)) + 1)
    w = 2 * np.pi / T
    angles = a * np.sin(w * times)
    rel = from_axis_angle(np.broadcast_to(u, (times.size, 3)), angles)
    r0 = to_matrix(q0)
    quats = np.array([mat2qua(r0 @ m) for m in to_matrix(rel)])
    quats *= np.sign(quats @ q0)[:, None]
    rates = np.outer(a * w * np.cos(w * times), u)
    return SlewProfile(times, quats, rates, angles, float(abs(a) * w))


# ------------------------------------------------------------------------ §4.3 self-consistent attitude

@dataclass(frozen=True)
class AttitudeSolution:
    q_true: np.ndarray  # (4,) true attitude wrt J2000
    earth_direction: np.ndarray  # (3,) Earth in the true S/C frame
    z_rotation: float  # rad, rotation of the estimated wrt the true frame about Z (the slew frame)
    rotation_about_earth: float  # rad, rotation (estimated wrt true) about the Earth direction giving the measured theta_y
    drift_angle: float  # rad, rotation of the estimated wrt the true frame
    drift_axis: np.ndarray  # (3,)
    residual_bias: np.ndarray  # (3,) rad/s, Eq. 1
    separation: float  # rad, Sun-Earth angle seen from the S/C
    amplification: float  # 1 / sin(separation): theta_y error -> rotation error (§4.3)
    theta_y_predicted_nominal: float  # rad, theta_y the estimated attitude predicts


def _sas_angles(sun_sas: np.ndarray) -> tuple[float, float]:
    return math.atan2(sun_sas[0], sun_sas[2]), math.atan2(sun_sas[1], sun_sas[2])


@declare(
    summary="True attitude, drift and residual bias from x_det, y_det and the SAS theta_y (rotation about the Earth "
            "solved jointly with the Earth direction)",
    reference="seed 003 §4.3",
    inputs={"x_det": Port("rad", (), "from the slews"), "y_det": Port("rad", (), "from the slews"),
            "boresight": Port("1", (3,), "calibrated HGA boresight, S/C frame"),
            "q_estimated": Port("1", (4,), "estimated attitude at the SAS reading"),
            "earth_direction": Port("1", (3,), "S/C-to-Earth " + _DIR + ", J2000"),
            "sun_direction": Port("1", (3,), "S/C-to-Sun " + _DIR + ", J2000"),
            "theta_y": Port("rad", (), "measured SAS angle, y/z plane"),
            "sas_to_sc": Port("1", (3, 3), "SAS axes (columns) in the S/C frame"),
            "elapsed": Port("s", (), "time since the gyro bias was frozen"),
            "min_separation": Port("rad", (), "smallest Sun-Earth separation accepted"),
            "q_reference": Port("1", (4,), "attitude the slew excursions were measured from (default q_estimated)")},
    outputs={"q_true": Port("1", (4,), "true attitude wrt J2000"),
             "earth_direction": Port("1", (3,), "Earth in the true S/C frame"),
             "z_rotation": Port("rad", (), "drift about the HGA boresight (Z)"),
             "rotation_about_earth": Port("rad", (), "rotation about the Earth direction"),
             "drift_angle": Port("rad", (), "estimated wrt true attitude"),
             "drift_axis": Port("1", (3,), "its axis"),
             "residual_bias": Port("rad/s", (3,), "Eq. 1, S/C frame"),
             "separation": Port("rad", (), "Sun-Earth angle from the S/C"),
             "amplification": Port("1", (), "1/sin(separation): theta_y error to rotation error")},
)
def self_consistent_attitude(x_det, y_det, boresight, q_estimated, earth_direction, sun_direction, theta_y,
                             sas_to_sc, elapsed, min_separation=math.radians(10.0), q_reference=None) -> AttitudeSolution:
    """True attitude from x_det, y_det and the measured SAS angle theta_y (Keil & Herfort §4.3).

    x_det, y_det are measured along the estimated frame's axes, which turn with the unknown drift
    about the boresight (§3.2), so the Earth direction in the true frame and the rotation about it
    that brings theta_y to its measured value must be solved together.  The seed describes a
    fixed point (rotation axis and angle "self-consistent"); it is solved here directly: in the
    estimated frame the Earth direction ``e_E = R_est^T e`` is known and the slews give the true
    boresight there, ``b_E = direction_from_angles(x(e_E) - x_det, y(e_E) - y_det)``; the rotation
    ``delta`` (true wrt estimated) satisfies ``delta b = b_E``, i.e. ``delta = Rot(b_E, a) Rmin(b -> b_E)``,
    and theta_y fixes the one angle ``a`` (the root nearest zero; the seed calls it alpha, the
    symbol of the SAS pyramid angle of §4.1 — renamed here).  The seed's fixed point and this
    direct solution describe the same family of attitudes: the test checks that the rotation about
    the Earth equals the generating rotation about Z at the solution.  The manifold of §4.3 is the
    circle of Earth directions ``delta^T e_E`` that ``a`` generates, and the solution's rotation
    about Z (``z_rotation``) is the generating rotation that makes it self-consistent.

    Parameters
    ----------
    x_det, y_det : float, rad
        From :func:`earth_direction_from_slews`.
    boresight : array_like (3,)
        Calibrated HGA boresight, S/C frame.
    q_estimated : array_like (4,)
        Estimated attitude (TM) at the time of the SAS reading, wrt J2000, scalar first.
    earth_direction, sun_direction : array_like (3,)
        S/C-to-Earth and S/C-to-Sun directions, J2000 (their errors are negligible, Eq. 2).
    theta_y : float, rad
        Measured SAS angle in its y/z plane (:func:`sas_sun_angle`).
    sas_to_sc : array_like (3, 3)
        Columns: the SAS axes in the S/C frame.
    elapsed : float, s
        Time since the gyro bias was frozen, for Eq. 1.
    q_reference : array_like (4,), optional
        The attitude the slews' excursions were measured from (``q_reference`` of
        :func:`earth_direction_from_slews`); default ``q_estimated``.  Give it when the estimated
        attitude at the SAS reading carries a control error of its own: x_det, y_det locate the
        boresight relative to the Earth direction *in the reference attitude*.
    """
    b = direction("boresight", boresight)
    r_est = to_matrix(finite("q_estimated", q_estimated, (4,)))
    e_j = direction("earth_direction", earth_direction)
    s_j = direction("sun_direction", sun_direction)
    m = finite("sas_to_sc", sas_to_sc, (3, 3))
    if np.max(np.abs(m @ m.T - np.eye(3))) > 1e-6:
        raise AlgorithmInputError("sas_to_sc: expected a rotation matrix (orthonormal columns)")
    th = float(finite("theta_y", theta_y, ()))
    sep = math.acos(float(np.clip(e_j @ s_j, -1.0, 1.0)))
    if min(sep, math.pi - sep) < float(min_separation):
        raise AlgorithmInputError(
            f"Sun-Earth separation {math.degrees(sep):.2f} deg: a rotation about the Earth direction barely moves the Sun "
            f"(expected at least {math.degrees(min_separation):.0f} deg from 0 and 180 deg); the rotation cannot be "
            "determined from the SAS at this date")
    e_e, s_e = r_est.T @ e_j, r_est.T @ s_j
    r_ref = r_est if q_reference is None else to_matrix(finite("q_reference", q_reference, (4,)))
    ex, ey = angles_from_direction(r_ref.T @ e_j)
    b_e = direction_from_angles(ex - float(x_det), ey - float(y_det))
    base = _minimal_rotation(b, b_e)

    def delta(a: float) -> np.ndarray:
        return _rotation(b_e, a) @ base

    def theta_of(a: float) -> float:
        return _sas_angles(m.T @ (delta(a).T @ s_e))[1]

    def f(a: float) -> float:
        return math.remainder(theta_of(a) - th, 2 * math.pi)

    from scipy.optimize import brentq

    grid = np.linspace(-math.pi, math.pi, 721)
    values = np.array([f(a) for a in grid])
    roots = []
    for a0, a1, f0, f1 in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
        if f0 == 0.0:
            roots.append(a0)
        elif f0 * f1 < 0.0 and abs(f0 - f1) < 1.0:
            roots.append(brentq(f, a0, a1, xtol=1e-14, rtol=1e-14))
    if not roots:
        raise AlgorithmInputError(
            f"theta_y = {math.degrees(th):.3f} deg: no rotation about the Earth direction gives it (the attitude reaches "
            f"{math.degrees(values.min() + th):.2f} to {math.degrees(values.max() + th):.2f} deg); check the SAS and its "
            "mounting matrix")
    a = min(roots, key=abs)
    d = delta(a)
    q_true = mat2qua(r_est @ d)
    q_drift = mat2qua(d.T)  # estimated wrt true
    axis, angle = axis_angle(q_drift)
    z_rot = math.remainder(2.0 * math.atan2(q_drift[3], q_drift[0]), 2 * math.pi)
    return AttitudeSolution(
        q_true=q_true, earth_direction=d.T @ e_e, z_rotation=z_rot, rotation_about_earth=-float(a),
        drift_angle=float(angle), drift_axis=np.asarray(axis, float),
        residual_bias=residual_gyro_bias(float(angle), axis, elapsed), separation=sep,
        amplification=1.0 / math.sin(sep), theta_y_predicted_nominal=_sas_angles(m.T @ s_e)[1])


# ------------------------------------------------------------------------ §3.5 gyro bias update

@dataclass(frozen=True)
class BiasUpdate:
    drift_back_bias: np.ndarray  # (3,) rad/s per gyro axis, applied for drift_back_duration
    final_bias: np.ndarray  # (3,) rad/s per gyro axis
    drift_back_duration: float  # s


@declare(
    summary="Gyro bias TCs per gyro axis: drift back over T, then cancel the residual bias",
    reference="seed 003 §3.5",
    inputs={"frozen_bias": Port("rad/s", (3,), "on-board bias frozen at the STR loss, S/C frame"),
            "residual_bias": Port("rad/s", (3,), "Eq. 1, S/C frame"),
            "elapsed": Port("s", (), "time since the bias was frozen"),
            "drift_back_duration": Port("s", (), "time given to drift back"),
            "gyro_axes": Port("1", (3, 3), "gyro input axes (rows), S/C frame")},
    outputs={"drift_back_bias": Port("rad/s", (3,), "bias per gyro axis while drifting back"),
             "final_bias": Port("rad/s", (3,), "bias per gyro axis afterwards")},
)
def bias_update(frozen_bias, residual_bias, elapsed, drift_back_duration, gyro_axes=np.eye(3)) -> BiasUpdate:
    """Gyro bias TCs after the attitude determination (§3.5).

    The estimate is ahead of the truth by ``residual_bias * elapsed``; applying
    ``frozen + residual (1 + elapsed / T)`` for ``T = drift_back_duration`` makes the S/C drift back
    (the seed's "multiple of the negative residual bias": the estimate moves back at
    ``-residual * elapsed / T``), then ``frozen + residual`` cancels the residual bias.  The bias
    TCs are per gyro axis: ``gyro_axes`` (3, 3) has the gyro input axes (S/C frame) as rows.
    ``frozen_bias`` and ``residual_bias`` S/C frame, rad/s.
    """
    b0 = finite("frozen_bias", frozen_bias, (3,))
    r = finite("residual_bias", residual_bias, (3,))
    dt = float(finite("elapsed", elapsed, ()))
    t = float(finite("drift_back_duration", drift_back_duration, ()))
    g = finite("gyro_axes", gyro_axes, (3, 3))
    if dt <= 0 or t <= 0:
        raise AlgorithmInputError(f"elapsed, drift_back_duration: expected positive times, got {dt} s, {t} s")
    return BiasUpdate(g @ (b0 + r * (1.0 + dt / t)), g @ (b0 + r), t)
