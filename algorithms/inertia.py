"""Spacecraft inertia from a calibration slew: least squares on the angular momentum (RO-MMT-TN-2180 §13.3).

During the slew (NM/GSP, wheels, no external torque) the total angular momentum of the S/C and its
wheels is constant in the inertial frame.  With the first sample at rest (omega(0) ~ 0) it is the
wheels' momentum then, and every later sample gives three linear equations in the six independent
terms of the symmetric inertia matrix (E1-E3).

Conventions (those of :mod:`fcp.algorithms.quaternion`):

- ``q_est[n]`` is the attitude quaternion of the S/C frame with respect to the inertial frame,
  scalar first: ``to_matrix(q) @ v_sc == v_inertial`` and, in quaternions (Hamilton product),
  ``q [0, v_sc] q* == [0, v_inertial]``.
- rates and wheel momenta are in S/C axes, rad/s and N.m.s; the inertia in kg.m^2.
- ``J = [[j1, j4, j5], [j4, j2, j6], [j5, j6, j3]]`` (RO-MMT-TN-2180 §13.3.1).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import UNIT_TOLERANCE, qconj, qmul

__all__ = ["MIN_SAMPLES", "MAX_CONDITION", "EXCITATION_Z", "InertiaEstimate", "InertiaErrors",
           "estimate_inertia", "inertia_errors", "momentum_equations", "omega_matrix", "j_to_matrix"]

#: Fewest samples accepted: six unknowns, three equations per sample, and enough samples after the
#: reference for the noise level of each rate axis to be estimated from its differences.
MIN_SAMPLES = 10
#: Largest accepted condition number of Omega (E2): beyond it the six terms are not separable
#: (e.g. a rotation about one fixed axis, whatever its direction, only gives J e).
MAX_CONDITION = 1e8
#: An axis is excited when the energy of its rate beyond the noise, sum(w^2) - N sigma^2, exceeds
#: this many standard deviations sigma^2 sqrt(2 N) of the energy of pure noise (a z-score: about
#: N(0, 1) for an axis at rest, in the hundreds for the seed's slew even with a noisy gyro).
EXCITATION_Z = 10.0

_AXES = "XYZ"


@dataclass(frozen=True)
class InertiaEstimate:
    """Result of :func:`estimate_inertia`.

    Attributes
    ----------
    inertia : ndarray, shape (3, 3)
        Estimated symmetric inertia matrix J (kg.m^2), S/C axes (estim_inertia_matrix).
    j : ndarray, shape (6,)
        ``[J11, J22, J33, J12, J13, J23]`` (kg.m^2), the unknown vector of E2.
    residuals : ndarray, shape (N, 3)
        ``Omega_n j - h_n`` per sample (N.m.s): what the fitted rigid body does not explain.
    residual_rms : ndarray, shape (3,)
        Rms of the residuals per S/C axis (N.m.s).
    sigma : ndarray, shape (6,)
        Formal standard deviation of ``j`` (kg.m^2): ``sqrt(diag((Omega^T Omega)^-1) s^2)`` with
        ``s^2`` the residual variance (3N - 6 degrees of freedom).  It assumes independent errors
        on h; biases (unmodelled momentum, inertia drift) are not in it.
    sigma_matrix : ndarray, shape (3, 3)
        ``sigma`` laid out as J.
    diagonal_sigma_percent : ndarray, shape (3,)
        ``100 sigma_ii / J_ii`` for J11, J22, J33 (%), to compare with the +/-3 % requirement.
    cross_sigma : ndarray, shape (3,)
        ``sigma`` of J12, J13, J23 (kg.m^2), to compare with the 50 kg.m^2 goal.
    times : ndarray, shape (N,)
        Time of each sample from the reference (s), at ``f_tm``; for plots.
    condition_number : float
        2-norm condition number of Omega (3N x 6).
    h : ndarray, shape (N, 3)
        Right-hand side of E1_bis, ``J omega_n`` expected from the momentum balance (N.m.s).
    reference_rate : ndarray, shape (3,)
        Rate at the first sample (rad/s), assumed zero by E1: check it is within the gyro noise.
    excitation : ndarray, shape (3,)
        Signal energy z-score of each axis' rate (see :data:`EXCITATION_Z`; noise level estimated
        from the sample differences).
    samples : int
        N, the number of samples used.
    """

    inertia: np.ndarray
    j: np.ndarray
    residuals: np.ndarray
    residual_rms: np.ndarray
    sigma: np.ndarray
    sigma_matrix: np.ndarray
    diagonal_sigma_percent: np.ndarray
    cross_sigma: np.ndarray
    times: np.ndarray
    condition_number: float
    h: np.ndarray
    reference_rate: np.ndarray
    excitation: np.ndarray
    samples: int


def _series(x, name: str, width: int, what: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise AlgorithmInputError(f"{name}: expected an N x {width} array of numbers ({what}), got "
                                  f"{type(x).__name__} ({exc})") from None
    if a.ndim != 2 or a.shape[1] != width:
        raise AlgorithmInputError(f"{name}: expected an N x {width} array ({what}, one row per sample), "
                                  f"got shape {a.shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise AlgorithmInputError(f"{name}: expected finite numbers, found NaN or infinity at sample {row} "
                                  f"({int(bad.any(axis=1).sum())} samples): remove them from the TM window")
    return a


def j_to_matrix(j) -> np.ndarray:
    """``[[j1, j4, j5], [j4, j2, j6], [j5, j6, j3]]`` from ``j = [j1 .. j6]`` (RO-MMT-TN-2180 §13.3.4 step 6)."""
    j1, j2, j3, j4, j5, j6 = np.asarray(j, dtype=float)
    return np.array([[j1, j4, j5], [j4, j2, j6], [j5, j6, j3]])


def omega_matrix(rate) -> np.ndarray:
    """Omega (E2): the 3N x 6 matrix with ``Omega @ j == (J omega_n)`` stacked over the samples.

    Row ``3n`` is ``[wx, 0, 0, wy, wz, 0]``, row ``3n+1`` ``[0, wy, 0, wx, 0, wz]``, row ``3n+2``
    ``[0, 0, wz, 0, wx, wy]`` (RO-MMT-TN-2180 §13.3.4 step 4).
    """
    w = np.asarray(rate, dtype=float)
    n = w.shape[0]
    omega = np.zeros((n, 3, 6))
    wx, wy, wz = w[:, 0], w[:, 1], w[:, 2]
    omega[:, 0, 0], omega[:, 0, 3], omega[:, 0, 4] = wx, wy, wz
    omega[:, 1, 1], omega[:, 1, 3], omega[:, 1, 5] = wy, wx, wz
    omega[:, 2, 2], omega[:, 2, 4], omega[:, 2, 5] = wz, wx, wy
    return omega.reshape(3 * n, 6)


def momentum_equations(q_est, h_rw) -> np.ndarray:
    """``h_n`` of E1: the S/C momentum ``J omega_n`` that keeps the total momentum inertially fixed.

    ``[0, h_n] = q_n* (q_0 [0, H_0] q_0*) q_n - [0, H_n]`` (RO-MMT-TN-2180 §13.3.4 step 3), i.e. the
    wheel momentum of the reference sample taken to the inertial frame, brought back to the S/C
    axes of sample n, minus the wheel momentum of sample n; in matrices
    ``h_n = to_matrix(q_n).T @ to_matrix(q_0) @ H_0 - H_n``.

    Convention converted from the seed: the seed writes the vector quaternion of ``v`` as
    ``[0, -v]`` (§13.3.1).  That sign multiplies every term of E1 by -1 and cancels; its step 3
    itself writes ``[0, h]``.  With this module's quaternion (S/C w.r.t. inertial, scalar first,
    Hamilton) ``q [0, v_sc] q*`` is the vector in inertial axes, as the seed's
    ``Q_RI/Rref (x) v (x) Q~_RI/Rref`` is, so the seed's products are kept in their order; the
    round trip of tests/algorithms/test_inertia.py proves it (and that the conjugate reading fails).
    """
    q = np.asarray(q_est, dtype=float)
    h = np.asarray(h_rw, dtype=float)
    pure0 = np.concatenate(([0.0], h[0]))
    inertial = qmul(qmul(q[0], pure0), qconj(q[0]))  # H(0) in inertial axes, [0, H_I]
    back = qmul(qmul(qconj(q), inertial), q)         # H_I in S/C axes of each sample
    return back[:, 1:] - h


def _noise_level(w: np.ndarray) -> np.ndarray:
    """Per-axis noise (rad/s) from the sample-to-sample differences, robust to the slew itself:
    the rate of a slew changes little from one sample to the next, the noise changes fully."""
    d = np.diff(w, axis=0)
    mad = np.median(np.abs(d - np.median(d, axis=0)), axis=0)
    return 1.4826 * mad / np.sqrt(2.0)


@declare(
    summary="S/C inertia matrix from the calibration slew TM: 6-parameter least squares on the momentum (E1-E3)",
    reference="seed 000 §13.3",
    inputs={"q_est": Port("1", (None, 4), "estimated attitude, S/C wrt inertial, scalar first (sample 0 at rest)"),
            "rate": Port("rad/s", (None, 3), "measured body rates, S/C axes"),
            "h_rw": Port("N.m.s", (None, 3), "wheel angular momentum, S/C axes"),
            "f_tm": Port("Hz", (), "sampling rate of the series (for the times output)")},
    outputs={"inertia": Port("kg.m^2", (3, 3), "estimated inertia matrix (estim_inertia_matrix)"),
             "j": Port("kg.m^2", (6,), "[J11, J22, J33, J12, J13, J23]"),
             "sigma": Port("kg.m^2", (6,), "formal 1-sigma of j from the residuals"),
             "sigma_matrix": Port("kg.m^2", (3, 3), "formal 1-sigma laid out as J"),
             "diagonal_sigma_percent": Port("%", (3,), "formal 1-sigma of J11, J22, J33 relative to them"),
             "cross_sigma": Port("kg.m^2", (3,), "formal 1-sigma of J12, J13, J23"),
             "residuals": Port("N.m.s", (None, 3), "Omega j - h per sample"),
             "residual_rms": Port("N.m.s", (3,), "rms residual per axis"),
             "times": Port("s", (None,), "sample times from the reference"),
             "condition_number": Port("1", (), "condition number of Omega"),
             "reference_rate": Port("rad/s", (3,), "rate at the reference sample (assumed 0)"),
             "excitation": Port("1", (3,), "energy z-score of each axis' rate over the noise"),
             "samples": Port("1", (), "number of samples N")},
)
def estimate_inertia(q_est, rate, h_rw, f_tm: float = 8.0) -> InertiaEstimate:
    """S/C inertia matrix from the TM of a calibration slew (RO-MMT-TN-2180 §13.3, E1-E3).

    Parameters
    ----------
    q_est : array_like, shape (N, 4)
        Estimated attitude of the S/C frame w.r.t. the inertial frame, i.e. inertial -> S/C
        (gyro-stellar estimate stl_est_gys_pred_qua, the seed's Q_Ri->Rsat), scalar first, unit
        norm: ``to_matrix(q_est[n]) @ v_sc == v_inertial``.  Sample 0 is the inertial reference.
    rate : array_like, shape (N, 3)
        Measured inertial body rates in S/C axes (imp_orb_rate_meas), rad/s; ``rate[0] ~ 0``.
    h_rw : array_like, shape (N, 3)
        Wheel angular momentum in S/C axes (rwao_sc_meas_ang_mom_vect), N.m.s.
    f_tm : float
        Sampling rate of the three series (Hz); only the ``times`` output uses it.

    Returns
    -------
    InertiaEstimate
        ``inertia`` (3 x 3, kg.m^2) from ``j* = (Omega^T Omega)^-1 Omega^T h`` (E3, solved by
        ``numpy.linalg.lstsq``, the same minimiser without forming the normal equations), with the
        residuals and the condition number of Omega.

    Raises
    ------
    AlgorithmInputError
        Mismatched shapes, fewer than :data:`MIN_SAMPLES` samples, NaN, non-unit quaternions, an
        axis the slew does not excite (named), or rates that do not separate the six terms.
    Notes
    -----
    Seed slip: §13.3.4 step 1 initialises W_sc, Hwheel_sc and Qest to 0 and step 2 appends to
    them, while its comments say they end N x 3 and N x 4, and step 3 takes the reference as
    ``Q(0)``, ``h(0)`` with n running from 1 to N: the initial zeros are not data (a zero
    quaternion is no attitude).  Here sample 0 of the window is the reference, as §13.3.1 says
    ("at t = 0 s ... omega(0) ~ 0"), and it is kept in the fit (its equation is ``J omega_0 ~ 0``).
    """
    q = _series(q_est, "q_est", 4, "attitude quaternions, scalar first")
    w = _series(rate, "rate", 3, "S/C rates in rad/s")
    h = _series(h_rw, "h_rw", 3, "wheel momentum in S/C axes, N.m.s")
    if not q.shape[0] == w.shape[0] == h.shape[0]:
        raise AlgorithmInputError(
            f"q_est, rate and h_rw: expected the same number of samples (one row per date), got "
            f"{q.shape[0]}, {w.shape[0]} and {h.shape[0]}: take the three from the same TM window")
    if not (np.isfinite(f_tm) and f_tm > 0):
        raise AlgorithmInputError(f"f_tm: expected a positive sampling rate in Hz, got {f_tm!r}")
    n = q.shape[0]
    if n < MIN_SAMPLES:
        raise AlgorithmInputError(
            f"q_est, rate, h_rw: expected at least {MIN_SAMPLES} samples (the reference at rest, then "
            f"the slew), got {n}: widen the TM window to the whole slew")
    norm_error = np.abs(np.linalg.norm(q, axis=1) - 1.0)
    if np.any(norm_error > UNIT_TOLERANCE):
        k = int(np.argmax(norm_error > UNIT_TOLERANCE))
        raise AlgorithmInputError(
            f"q_est: expected unit quaternions (|q| = 1 within {UNIT_TOLERANCE:g}), got |q| = "
            f"{np.linalg.norm(q[k]):.9g} at sample {k} ({int((norm_error > UNIT_TOLERANCE).sum())} samples): "
            f"check the quaternion mnemonics and their order (scalar first)")

    noise = _noise_level(w)
    energy = np.sum(w ** 2, axis=0)
    spread = noise ** 2 * np.sqrt(2.0 * n)
    with np.errstate(divide="ignore", invalid="ignore"):
        excitation = np.where(spread > 0, (energy - n * noise ** 2) / spread,
                              np.where(energy > 0, np.inf, 0.0))
    flat = [i for i in range(3) if not excitation[i] > EXCITATION_Z]
    if flat:
        rms = np.sqrt(energy / n)
        names = " and ".join(f"{_AXES[i]} axis (rms rate {rms[i]:.3g} rad/s, noise level {noise[i]:.3g} rad/s)"
                             for i in flat)
        terms = ", ".join(f"J{i + 1}{i + 1}" for i in flat)
        raise AlgorithmInputError(
            f"rate: the slew does not excite the S/C {names}: {terms} cannot be estimated; expected "
            f"a rate well above the gyro noise about every axis (seed 000 §13.2.2: at least 0.05 deg/s "
            f"about X and Z, 0.2 deg/s about Y): slew about every axis within the TM window")

    omega = omega_matrix(w)
    rhs = momentum_equations(q, h)
    condition = float(np.linalg.cond(omega))
    if not condition <= MAX_CONDITION:
        raise AlgorithmInputError(
            f"rate: the rates do not separate the six inertia terms (condition number of Omega "
            f"{condition:.3g}, expected at most {MAX_CONDITION:g}): rotate about the three axes in turn "
            f"rather than about one fixed axis")
    j, *_ = np.linalg.lstsq(omega, rhs.reshape(-1), rcond=None)
    residuals = (omega @ j).reshape(n, 3) - rhs
    variance = float(np.sum(residuals ** 2)) / (3 * n - 6)
    sigma = np.sqrt(np.diag(np.linalg.inv(omega.T @ omega)) * variance)
    return InertiaEstimate(
        inertia=j_to_matrix(j), j=j, residuals=residuals,
        residual_rms=np.sqrt(np.mean(residuals ** 2, axis=0)), sigma=sigma, sigma_matrix=j_to_matrix(sigma),
        diagonal_sigma_percent=100.0 * sigma[:3] / np.abs(j[:3]), cross_sigma=sigma[3:],
        times=np.arange(n) / float(f_tm), condition_number=condition, h=rhs,
        reference_rate=w[0].copy(), excitation=excitation, samples=n)


@dataclass(frozen=True)
class InertiaErrors:
    """Differences of an inertia matrix from a reference, as RO-MMT-TN-2180 §13.4.2 states them.

    Attributes
    ----------
    diagonal_percent : ndarray, shape (3,)
        ``100 (J_ii - Jref_ii) / Jref_ii`` for J11, J22, J33 (%, signed).
    cross : ndarray, shape (3,)
        ``J_ij - Jref_ij`` for J12, J13, J23 (kg.m^2, signed).
    max_diagonal_percent : float
        Largest ``|diagonal_percent|`` (%).
    max_cross : float
        Largest ``|cross|`` (kg.m^2).
    """

    diagonal_percent: np.ndarray
    cross: np.ndarray
    max_diagonal_percent: float
    max_cross: float


_CROSS = ((0, 1), (0, 2), (1, 2))


@declare(
    summary="Percent error per diagonal term, absolute error per cross term, of an inertia vs a reference",
    reference="seed 000 §13.4.2",
    inputs={"inertia": Port("kg.m^2", (3, 3), "inertia matrix"),
            "reference": Port("kg.m^2", (3, 3), "reference inertia matrix")},
    outputs={"diagonal_percent": Port("%", (3,), "J11, J22, J33 relative differences (signed)"),
             "cross": Port("kg.m^2", (3,), "J12, J13, J23 differences (signed)"),
             "max_diagonal_percent": Port("%", (), "largest |diagonal_percent|"),
             "max_cross": Port("kg.m^2", (), "largest |cross|")},
)
def inertia_errors(inertia, reference) -> InertiaErrors:
    """Percent error per diagonal term and absolute error per cross term of ``inertia`` w.r.t.
    ``reference`` (RO-MMT-TN-2180 §13.4.2: "the absolute error values are assessed for the off-diagonal
    elements whereas the error percentage is computed for the diagonal ones").

    Parameters
    ----------
    inertia, reference : array_like, shape (3, 3)
        Inertia matrices (kg.m^2); the reference's diagonal must be positive.
    """
    a = np.asarray(inertia, dtype=float)
    r = np.asarray(reference, dtype=float)
    for name, m in (("inertia", a), ("reference", r)):
        if m.shape != (3, 3) or not np.all(np.isfinite(m)):
            raise AlgorithmInputError(f"{name}: expected a finite 3 x 3 inertia matrix (kg.m^2), got shape {m.shape}")
    if np.any(np.diag(r) <= 0):
        raise AlgorithmInputError(f"reference: expected positive moments of inertia on the diagonal, got {np.diag(r).tolist()}")
    diagonal = 100.0 * (np.diag(a) - np.diag(r)) / np.diag(r)
    cross = np.array([a[i, k] - r[i, k] for i, k in _CROSS])
    return InertiaErrors(diagonal, cross, float(np.max(np.abs(diagonal))), float(np.max(np.abs(cross))))
