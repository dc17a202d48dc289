"""Solar-array flexible modes: prediction and in-flight calibration (RO-MMT-TN-2180 chapter 14).

Prediction (§14.2): the free-free frequency and damping ratio of a mode are the cantilever ones
times ``lambda = sqrt(1 + 2 (eps sqrt(I_SA))^2 / I_SC_without_SA)``, with the modal participation
moved to the spacecraft frame and centre of mass.  Calibration (§14.3, §14.4): a wheel off-loading
creating a pure torque excites the modes; the rate TM recorded over ``t_calib`` gives their
frequencies and damping ratios.

Two estimators are offered for the calibration, selected by ``method``:

``"seed"``
    §14.3.4 / §14.4.4 exactly: peak of ``abs(real(DFT))`` and peak-amplitude decay.  The DFT of a
    decaying sine is mostly imaginary at its peak, so the real-part peak lies a bin or two aside,
    and the grid of ``1/t_calib`` = 0.01 Hz is itself 5 % of 0.19 Hz: likely why the seed
    reports 0.17 Hz for a 0.19 Hz mode (Table 14.5-1).
``"pencil"`` (default)
    The rate is modelled as a sum of damped sinusoids.  A Hankel-SVD matrix pencil (Hua & Sarkar
    1990) gives the poles (model order: singular values above three times their median, plus
    four, so noise poles absorb the coloured gyro noise); the significant modes are then refined
    together by nonlinear least squares (variable projection: frequencies and damping ratios
    nonlinear, amplitudes and a rate offset linear, solved by a bounded Levenberg-Marquardt,
    ``_bounded_least_squares``; this estimator's internals are :mod:`fcp.algorithms._flexible_pencil`),
    which is the maximum-likelihood fit under white noise.  Frequency and damping come from one
    fit, are off-grid, and use the whole window.

Conventions: rates in rad/s sampled uniformly at ``f_tm`` (Hz) from the window start; frequencies
are natural frequencies ``fn`` (Hz) with poles ``s = -xi 2 pi fn +/- i 2 pi fn sqrt(1 - xi^2)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fcp.algorithms._flexible_pencil import DampedMode, _pencil_modes, _refine
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import finite, positive_number
from fcp.algorithms.ports import Port, declare

__all__ = [
    "MODE_AXES",
    "PredictedCharacteristics",
    "predicted_characteristics",
    "CANONICAL_Y_PLUS_SA_TO_SC", "DampedMode", "FrequencyEstimate", "free_free_ratio",
    "modal_participation_at_com", "wheel_momentum_variation", "damping_time_window",
    "fit_damped_modes", "free_free_frequencies", "damping_ratio",
]

METHODS = ("pencil", "seed")
MIN_SAMPLES = 16
#: M_SA->SC of §14.2.1 for the Y+ wing in canonical position (X_SC = Z_SA, Y_SC = Y_SA, Z_SC = -X_SA).
CANONICAL_Y_PLUS_SA_TO_SC = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
_MAX_REFINED_MODES = 4
# A fitted mode counts (is refined, may be reported) if its RMS over the window is at least 5 % of
# the dominant one (noise poles of the IMP rate TM with ref. [13] noise are about 1e-6 rad/s rms).
_SIGNIFICANT_RMS_FRACTION = 0.05


@dataclass(frozen=True)
class FrequencyEstimate:
    """Free-free frequencies estimated from a rate window.

    Attributes
    ----------
    frequencies : tuple of float
        (f1,) or, with ``second_mode``, (f1, f2): 1st and 2nd out-of-plane (Hz).
    damping_ratios : tuple of float or None
        Damping ratios of the same modes (no unit); None for the seed method.
    freq : ndarray, shape (m,)
        Non-negative frequencies (Hz) of ``spectrum``, for the plot of §14.3.4 step 8.
    spectrum : ndarray, shape (m,)
        seed: the seed's ``DFT_W_sc`` after step 5 (|Re DFT|, rad/s); pencil: |DFT| of the rate
        minus its mean, zero-padded 8 times (rad/s, unnormalised sum as in the seed's DFT).
    method : str
        "pencil" or "seed".
    modes : tuple of DampedMode
        pencil: every fitted mode above 2/t_calib, most dominant first; seed: empty.
    """

    frequencies: tuple[float, ...]
    damping_ratios: tuple[float, ...] | None
    freq: np.ndarray = field(compare=False, repr=False)
    spectrum: np.ndarray = field(compare=False, repr=False)
    method: str
    modes: tuple[DampedMode, ...] = ()


# ---------------------------------------------------------------- prediction (§14.2, §14.3.1)

def free_free_ratio(participation, inertia_without_sa):
    """Free-free / cantilever ratio ``lambda = sqrt(1 + 2 p^2 / I)`` of §14.2.1 (both wings).

    Parameters
    ----------
    participation : float or array_like
        SA inertia modal participation ``eps sqrt(I_SA)`` wrt the S/C centre of mass, S/C frame
        (sqrt(kg).m).
    inertia_without_sa : float or array_like
        Inertia of the spacecraft without the solar arrays about the same axis (kg.m^2), > 0.

    Returns
    -------
    float or ndarray
        lambda (no unit), broadcast elementwise.
    """
    p = np.asarray(participation, dtype=float)
    inertia = np.asarray(inertia_without_sa, dtype=float)
    if not np.all(np.isfinite(p)):
        raise AlgorithmInputError(f"participation: expected finite values, got {_show(p)}")
    if not np.all(np.isfinite(inertia) & (inertia > 0)):
        raise AlgorithmInputError(
            f"inertia_without_sa: expected positive finite inertias in kg.m^2, got {_show(inertia)}")
    lam = np.sqrt(1.0 + 2.0 * p**2 / inertia)
    return float(lam) if lam.ndim == 0 else lam


@declare(
    summary="Modal participation factors of the Y+ SA at the S/C centre of mass, S/C frame (Table 14.2-2)",
    reference="seed 000 §14.2.1",
    inputs={
        "participation_sa": Port("1", (4, 6), "L_A/SA, SA frame, wrt the attachment point (Table 14.2-1)"),
        "attachment_point": Port("m", (3,), "SA attachment point A, mechanical frame"),
        "com": Port("m", (3,), "S/C centre of mass G, mechanical frame"),
        "sa_to_sc": Port("1", (3, 3), "M_SA->SC (default: Y+ wing, canonical position)"),
    },
    outputs={"l_g_sc": Port("1", (4, 6), "L_G/SC: rows 1st OOP, 2nd OOP, 1st IP, 1st torsion; columns M X,Y,Z then I X,Y,Z")},
)
def modal_participation_at_com(participation_sa, attachment_point, com, sa_to_sc=None):
    """Modal participation factors in the S/C frame wrt the S/C centre of mass (§14.2.1).

    ``L_A/SC = L_A/SA . blockdiag(M, M)`` then ``L_G/SC = L_A/SC . Delta(AG)``, as printed.
    The printed product right-multiplies the rows by M, so SA components map by M^T and X_SC
    takes -Z_SA, whereas the text says X_SC = Z_SA (a row of participations transforms as
    ``L_SA . M^T``).  Kept as printed: Table 14.2-2 follows it (its torsion 5.2191 would be 5.2170
    the other way) and the nominal lambdas agree either way to 1e-5.

    Parameters
    ----------
    participation_sa : array_like, shape (n, 6)
        ``L_A/SA``: per mode, translations then rotations (Table 14.2-1), SA frame, wrt the
        attachment point A.
    attachment_point, com : array_like, shape (3,)
        A and the centre of mass G in the S/C mechanical frame (m).
    sa_to_sc : array_like, shape (3, 3), optional
        M_SA->SC; default :data:`CANONICAL_Y_PLUS_SA_TO_SC`.

    Returns
    -------
    ndarray, shape (n, 6)
        ``L_G/SC`` (Table 14.2-2).
    """
    lsa = np.asarray(participation_sa, dtype=float)
    if lsa.ndim != 2 or lsa.shape[1] != 6 or not np.all(np.isfinite(lsa)):
        raise AlgorithmInputError(
            f"participation_sa: expected a finite (n, 6) matrix (one row per mode), "
            f"got shape {lsa.shape}")
    a, g = (_vector3(n, v, "m") for n, v in (("attachment_point", attachment_point), ("com", com)))
    m = CANONICAL_Y_PLUS_SA_TO_SC if sa_to_sc is None else np.asarray(sa_to_sc, dtype=float)
    if m.shape != (3, 3) or not np.allclose(m @ m.T, np.eye(3), atol=1e-9):
        raise AlgorithmInputError(
            f"sa_to_sc: expected a 3x3 orthonormal matrix, got {np.array2string(m)}")
    x, y, z = g - a
    delta = np.eye(6)
    delta[0, 4], delta[0, 5] = -z, y
    delta[1, 3], delta[1, 5] = z, -x
    delta[2, 3], delta[2, 4] = -y, x
    m_6x6 = np.zeros((6, 6))  # diag(M, M): the same rotation of the linear and angular parts
    m_6x6[:3, :3] = m_6x6[3:, 3:] = m
    return lsa @ m_6x6 @ delta


@declare(
    summary="Wheel momentum variation in the RW frame for a momentum variation in the S/C frame",
    reference="seed 000 §14.3.1",
    inputs={
        "delta_h_sc": Port("N.m.s", (3,), "momentum variation in the S/C frame"),
        "sc_to_rw": Port("1", (3, 3), "M_SC->RW, S/C frame to wheel frame (RWA A, B, C)"),
    },
    outputs={"delta_h_rw": Port("N.m.s", (3,), "momentum variation per wheel (RWA A, B, C)")},
)
def wheel_momentum_variation(delta_h_sc, sc_to_rw):
    """Wheel angular momentum variation ``dH_RW = M_SC->RW . dH_SC`` (§14.3.1).

    Parameters
    ----------
    delta_h_sc : array_like, shape (3,)
        Variation in the S/C frame (N.m.s).
    sc_to_rw : array_like, shape (n_wheels, 3)
        M_SC->RW (rows: wheel axes in the S/C frame).

    Returns
    -------
    ndarray, shape (n_wheels,)
        Variation per wheel (N.m.s).
    """
    dh = _vector3("delta_h_sc", delta_h_sc, "N.m.s")
    m = np.asarray(sc_to_rw, dtype=float)
    if m.ndim != 2 or m.shape[1] != 3 or not np.all(np.isfinite(m)):
        raise AlgorithmInputError(
            f"sc_to_rw: expected a finite (n_wheels, 3) matrix, got shape {m.shape}")
    return m @ dh


#: Spacecraft axis (0 X, 1 Y, 2 Z) of the torque exciting each mode of Table 14.2-1 (§14.2.1):
#: out-of-plane modes about Z, in-plane about X, torsion about Y.
MODE_AXES = (2, 2, 0, 1)


@dataclass(frozen=True)
class PredictedCharacteristics:
    """Predicted free-free characteristics of the four SA modes (rows as Table 14.2-1)."""

    ratio_nominal: np.ndarray  # lambda with the mean inertias (§14.2.1)
    ratio_min: np.ndarray  # with the maximum inertias (Table 14.2-5)
    ratio_max: np.ndarray  # with the minimum inertias (Table 14.2-5)
    f_nominal: np.ndarray  # Hz, Table 14.2-3
    f_min: np.ndarray  # Hz, Table 14.2-6
    f_max: np.ndarray  # Hz, Table 14.2-6
    f_min_wings: np.ndarray  # Hz, Table 14.2-7
    f_max_wings: np.ndarray  # Hz, Table 14.2-7
    damping_nominal: np.ndarray  # Table 14.2-8


@declare(
    summary="Predicted free-free frequencies, their min/max ranges and damping ratios (Tables 14.2-3 to 14.2-8)",
    reference="seed 000 §14.2",
    inputs={
        "participation_at_com": Port("1", (4, 6), "L_G/SC (Table 14.2-2)"),
        "inertia_mean": Port("kg.m^2", (3,), "inertia without SA, mean"),
        "inertia_min": Port("kg.m^2", (3,), "inertia without SA, minimum"),
        "inertia_max": Port("kg.m^2", (3,), "inertia without SA, maximum"),
        "f_cantilever": Port("Hz", (4,), "nominal cantilever frequencies"),
        "f_cantilever_min": Port("Hz", (4,), "minimum cantilever frequencies (Table 14.2-4)"),
        "f_cantilever_max": Port("Hz", (4,), "maximum cantilever frequencies (Table 14.2-4)"),
        "xi_cantilever": Port("1", (), "cantilever damping ratio"),
        "wing_difference": Port("1", (4,), "max cantilever frequency difference between wings (Table 14.2-7)"),
    },
    outputs={
        "ratio_nominal": Port("1", (4,), "lambda with the mean inertias"),
        "ratio_min": Port("1", (4,), "lambda min (max inertias, Table 14.2-5)"),
        "ratio_max": Port("1", (4,), "lambda max (min inertias, Table 14.2-5)"),
        "f_nominal": Port("Hz", (4,), "nominal free-free frequencies (Table 14.2-3)"),
        "f_min": Port("Hz", (4,), "minimum free-free frequencies (Table 14.2-6)"),
        "f_max": Port("Hz", (4,), "maximum free-free frequencies (Table 14.2-6)"),
        "f_min_wings": Port("Hz", (4,), "minimum with different wing frequencies (Table 14.2-7)"),
        "f_max_wings": Port("Hz", (4,), "maximum with different wing frequencies (Table 14.2-7)"),
        "damping_nominal": Port("1", (4,), "free-free damping ratios (Table 14.2-8)"),
    },
)
def predicted_characteristics(participation_at_com, inertia_mean, inertia_min, inertia_max,
                              f_cantilever, f_cantilever_min, f_cantilever_max, xi_cantilever,
                              wing_difference, mode_axes=MODE_AXES) -> PredictedCharacteristics:
    """Tables 14.2-3 to 14.2-8 from the participation factors and the spacecraft data (§14.2).

    Parameters
    ----------
    participation_at_com : array_like, shape (4, 6)
        L_G/SC (Table 14.2-2); column ``3 + axis`` is the inertia participation about ``axis``.
    inertia_mean, inertia_min, inertia_max : array_like, shape (3,)
        Inertias of the S/C without SA about X, Y, Z (kg.m^2).
    f_cantilever, f_cantilever_min, f_cantilever_max : array_like, shape (4,)
        Cantilever frequencies (Hz): nominal (Table 14.2-1), min and max (Table 14.2-4).
    xi_cantilever : float
        Cantilever damping ratio (2.5e-3, §14.2.4).
    wing_difference : array_like, shape (4,)
        Largest relative cantilever frequency difference alpha between the wings (Table 14.2-7).
    mode_axes : sequence of int, length 4
        Axis exciting each mode (default :data:`MODE_AXES`).

    Notes
    -----
    The largest lambda comes with the smallest inertia: ``f_min = lambda(I_max) * f_c_min`` and
    ``f_max = lambda(I_min) * f_c_max`` (§14.2.2).  With different wing frequencies the modes
    oscillate at ``lambda * sqrt(f_c1 f_c2)``, i.e. ``f_nom * sqrt(1 -+ alpha)`` (§14.2.3).
    The damping ratio scales with the same lambda as the frequency (§14.2.4).
    """
    table = np.asarray(participation_at_com, dtype=float)
    axes = np.asarray(mode_axes, dtype=int)
    if table.ndim != 2 or table.shape[1] != 6 or table.shape[0] != axes.size:
        raise AlgorithmInputError(
            f"participation_at_com: expected shape ({axes.size}, 6), got {table.shape}")
    p = table[np.arange(axes.size), 3 + axes]
    inertia = {name: _vector3(name, value, "kg.m^2")[axes]
               for name, value in (("inertia_mean", inertia_mean), ("inertia_min", inertia_min),
                                   ("inertia_max", inertia_max))}
    f_c, f_c_min, f_c_max, alpha = (np.broadcast_to(np.asarray(v, dtype=float), axes.shape)
                                    for v in (f_cantilever, f_cantilever_min, f_cantilever_max,
                                              wing_difference))
    ratio = free_free_ratio(p, inertia["inertia_mean"])
    ratio_min = free_free_ratio(p, inertia["inertia_max"])
    ratio_max = free_free_ratio(p, inertia["inertia_min"])
    f_nominal = ratio * f_c
    return PredictedCharacteristics(
        ratio_nominal=_readonly(ratio), ratio_min=_readonly(ratio_min), ratio_max=_readonly(ratio_max),
        f_nominal=_readonly(f_nominal), f_min=_readonly(ratio_min * f_c_min),
        f_max=_readonly(ratio_max * f_c_max),
        f_min_wings=_readonly(np.sqrt(1.0 - alpha) * f_nominal),
        f_max_wings=_readonly(np.sqrt(1.0 + alpha) * f_nominal),
        damping_nominal=_readonly(ratio * float(xi_cantilever)))


@declare(
    summary="Time for the amplitude to halve, dT = ln 2 / (2 pi xi f)",
    reference="seed 000 §14.4.1",
    inputs={"xi_th": Port("1", (), "expected damping ratio"), "f_est": Port("Hz", (), "estimated frequency")},
    outputs={"delta_t": Port("s", (), "time domain of the damping estimation")},
)
def damping_time_window(xi_th, f_est):
    """Time for the amplitude to halve, ``dT = ln 2 / (2 pi xi f)`` (s) (§14.4.1).

    Parameters
    ----------
    xi_th : float or array_like
        Expected damping ratio (no unit), > 0.
    f_est : float or array_like
        Estimated frequency (Hz), > 0.
    """
    xi, f = np.asarray(xi_th, dtype=float), np.asarray(f_est, dtype=float)
    for name, v, unit in (("xi_th", xi, ""), ("f_est", f, " Hz")):
        if not np.all(np.isfinite(v) & (v > 0)):
            raise AlgorithmInputError(
                f"{name}: expected positive finite values{unit}, got {_show(v)}")
    dt = math.log(2.0) / (2.0 * math.pi * xi * f)
    return float(dt) if dt.ndim == 0 else dt


# ------------------------------------------------------------------ calibration (§14.3, §14.4)

def fit_damped_modes(rate, f_tm: float) -> tuple[DampedMode, ...]:
    """Fit a sum of damped sinusoids to a rate window (the default estimator, module docstring).

    Parameters
    ----------
    rate : array_like, shape (n,), n >= 16
        Rate (rad/s) sampled at ``f_tm`` (Hz).

    Returns
    -------
    tuple of DampedMode
        Oscillating modes (0 < fn < f_tm/2), most dominant (largest RMS) first.
    """
    y = _check_rate(rate)
    f_tm = _check_positive("f_tm", f_tm, "Hz", "the IMP rate TM is stored at 8 Hz")
    if np.ptp(y) == 0.0:
        raise AlgorithmInputError(
            f"rate: expected an oscillation, got a constant rate of {y[0]:g} rad/s over all "
            f"{y.size} samples (check the axis and that the window follows the excitation)")
    scale = float(np.std(y))
    modes = _pencil_modes(y / scale, f_tm)
    significant = _significant(modes)[:_MAX_REFINED_MODES]
    refined = _refine(y / scale, f_tm, significant)
    rest = [m for m in modes if m not in significant]
    out = [DampedMode(m.frequency_hz, m.damping_ratio, m.amplitude_rad_s * scale, m.phase_rad,
                      m.rms_rad_s * scale) for m in refined + rest]
    return tuple(sorted(out, key=lambda m: -m.rms_rad_s))


_RATE = Port("rad/s", (None,), "S/C angular rate about the excited axis, uniformly sampled from t_start")
_F_TM = Port("Hz", (), "TM sampling frequency (8 Hz in seed 000 §14.3.1)")


@declare(
    summary="Free-free frequencies (and damping ratios) of the SA flexible modes from the rate TM",
    reference="seed 000 §14.3.4 (method seed); damped-sinusoid fit (default)",
    inputs={
        "rate": _RATE,
        "f_tm": _F_TM,
        "t_calib": Port("s", (), "calibration duration T_calib (frequency resolution 1/T_calib)"),
        "second_mode": Port("1", (), "also estimate the 2nd out-of-plane mode", kind="bool"),
        "method": Port("1", (), "'pencil' (default) or 'seed'", kind="string"),
    },
    outputs={
        "frequencies": Port("Hz", (None,), "estimated free-free frequencies (1st [, 2nd])"),
        "damping_ratios": Port("1", (None,), "damping ratios the fit gives with them", kind="any"),
        "freq": Port("Hz", (None,), "frequency axis of the spectrum"),
        "spectrum": Port("rad/s", (None,), "spectrum of the rate, for the plot"),
    },
)
def free_free_frequencies(rate, f_tm: float, t_calib: float, second_mode: bool = False,
                          method: str = "pencil", second_mode_min_ratio: float | None = None,
                          ) -> FrequencyEstimate:
    """Free-free frequency (or the two out-of-plane ones) from the rate TM (§14.3.4).

    Parameters
    ----------
    rate : array_like, shape (n,), n >= 16
        Rate about the excited axis (rad/s) at ``f_tm`` from t_start to t_start + t_calib.
    f_tm : float
        TM sampling frequency (Hz).
    t_calib : float
        Calibration duration (s); frequencies ``<= 2 / t_calib`` are not characterised.
    second_mode : bool
        Also estimate the 2nd out-of-plane mode: the dominant one above
        ``second_mode_min_ratio * f1``.  The ratio defaults to 2 for "seed" (§14.3.4 step 7) and
        1.5 for "pencil", since Table 14.2-6 allows f2/f1 down to 0.43 / 0.22 = 1.95.
    method : {"pencil", "seed"}
        Estimator (module docstring).  pencil: f1 is the dominant mode above 2/t_calib.

    Returns
    -------
    FrequencyEstimate
    """
    y = _check_rate(rate)
    f_tm = _check_positive("f_tm", f_tm, "Hz", "the IMP rate TM is stored at 8 Hz")
    t_calib = _check_positive("t_calib", t_calib, "s", "the seed uses 100 s")
    method = _check_method(method)
    f_low, nyquist = 2.0 / t_calib, f_tm / 2.0
    if f_low >= nyquist:
        raise AlgorithmInputError(
            f"t_calib: expected 2/t_calib below the Nyquist frequency {nyquist:g} Hz, got "
            f"{t_calib:g} s (2/t_calib = {f_low:g} Hz)")
    ratio = (2.0 if method == "seed" else 1.5) if second_mode_min_ratio is None \
        else float(second_mode_min_ratio)
    if method == "seed":
        return _seed_frequencies(y, f_tm, f_low, second_mode, ratio)

    # |f| <= 2/t_calib is excluded as in the seed, with the seed's rounding tolerance.
    cands = [m for m in fit_damped_modes(y, f_tm) if f_low * (1 + 1e-9) < m.frequency_hz < nyquist]
    if not cands:
        raise AlgorithmInputError(
            f"rate: expected an oscillation above 2/t_calib = {f_low:g} Hz, found none (check "
            "that the window follows the excitation)")
    chosen = [cands[0]]
    if second_mode:
        higher = [m for m in _significant(cands) if m.frequency_hz > ratio * chosen[0].frequency_hz]
        if not higher:
            raise AlgorithmInputError(
                f"rate: expected a 2nd mode above {ratio:g} x f1 = "
                f"{ratio * chosen[0].frequency_hz:.4g} Hz with an RMS of at least "
                f"{_SIGNIFICANT_RMS_FRACTION:.0%} of the 1st, found none (fitted: "
                f"{_describe(cands)})")
        chosen.append(higher[0])
    n_fft = 8 * y.size
    spectrum = np.abs(np.fft.rfft(y - y.mean(), n=n_fft))
    return FrequencyEstimate(
        frequencies=tuple(m.frequency_hz for m in chosen),
        damping_ratios=tuple(m.damping_ratio for m in chosen),
        freq=_readonly(np.fft.rfftfreq(n_fft, d=1.0 / f_tm)), spectrum=_readonly(spectrum),
        method=method, modes=tuple(cands))


@declare(
    summary="Free-free damping ratio of the 1st mode of the family from the rate TM",
    reference="seed 000 §14.4.4 (method seed); damped-sinusoid fit (default)",
    inputs={
        "rate": _RATE,
        "f_tm": _F_TM,
        "f_est": Port("Hz", (), "estimated free-free frequency"),
        "xi_th": Port("1", (), "expected (theoretical) damping ratio"),
        "method": Port("1", (), "'pencil' (default) or 'seed'", kind="string"),
    },
    outputs={"xi": Port("1", (), "estimated damping ratio")},
)
def damping_ratio(rate, f_tm: float, f_est: float, xi_th: float, method: str = "pencil",
                  f_tolerance: float = 0.2) -> float:
    """Free-free damping ratio of the mode at ``f_est`` from the rate TM (§14.4.4).

    Parameters
    ----------
    rate : array_like, shape (n,), n >= 16
        Rate about the excited axis (rad/s) at ``f_tm`` (Hz), first sample at t_start.
    f_est : float
        Estimated free-free frequency (Hz), in (0, f_tm/2).
    xi_th : float
        Expected damping ratio (Table 14.2-8), in (0, 1).  seed: sets the window
        ``dT = ln 2 / (2 pi xi_th f_est)``, which must fit in the record; pencil: unused but
        checked (the fit uses the whole record).
    method : {"pencil", "seed"}
        pencil: damping ratio of the dominant fitted mode within ``f_tolerance * f_est`` of
        ``f_est`` (the 20 % default admits the seed's 10.5 % frequency error).  seed: A0 and An
        are the means of the maxima of |rate| over the first and the last three periods of dT,
        ``n = round(dT / T) - 3`` and ``xi = ln(A0 / An) / (2 pi n)``.

    Returns
    -------
    float
        Damping ratio (no unit).
    """
    y = _check_rate(rate)
    f_tm = _check_positive("f_tm", f_tm, "Hz", "the IMP rate TM is stored at 8 Hz")
    f_est = _check_positive("f_est", f_est, "Hz", "pass the output of free_free_frequencies")
    if f_est >= f_tm / 2.0:
        raise AlgorithmInputError(
            f"f_est: expected a frequency below the Nyquist frequency {f_tm / 2:g} Hz, got "
            f"{f_est:g} Hz")
    xi_th = float(xi_th)
    if not (math.isfinite(xi_th) and 0 < xi_th < 1):
        raise AlgorithmInputError(
            f"xi_th: expected a damping ratio in (0, 1), got {xi_th!r} (see Table 14.2-8)")
    method = _check_method(method)
    if method == "seed":
        return _seed_damping(y, f_tm, f_est, xi_th)
    modes = fit_damped_modes(y, f_tm)
    band = [m for m in _significant(modes) if abs(m.frequency_hz - f_est) <= f_tolerance * f_est]
    if not band:
        raise AlgorithmInputError(
            f"f_est: expected a fitted mode within {f_tolerance:.0%} of {f_est:g} Hz with an RMS "
            f"of at least {_SIGNIFICANT_RMS_FRACTION:.0%} of the dominant one, found none "
            f"(fitted: {_describe(modes)}; check f_est against free_free_frequencies)")
    return band[0].damping_ratio


# --------------------------------------------------------------------------------- internals

def _significant(modes):
    """Modes whose RMS is at least _SIGNIFICANT_RMS_FRACTION of the first (dominant) one."""
    return [m for m in modes if m.rms_rad_s >= _SIGNIFICANT_RMS_FRACTION * modes[0].rms_rad_s]


def _describe(modes):
    return ", ".join(f"{m.frequency_hz:.4g} Hz ({m.rms_rad_s:.2g} rad/s rms)"
                     for m in _significant(modes)) or "none"


def _seed_frequencies(y, f_tm, f_low, second_mode, ratio):
    w = y[: y.size - y.size % 2]  # step 2: drop the last point if N is odd
    dft = np.abs(np.real(np.fft.fft(w)))  # step 3
    freq = np.fft.fftfreq(w.size, d=1.0 / f_tm)  # step 4: same order as the seed's vector
    dft[np.abs(freq) <= f_low * (1 + 1e-9)] = 0.0  # step 5 (tolerance: 2/T lies on a bin)
    f1 = abs(freq[int(np.argmax(dft))])  # step 6
    freqs = [float(f1)]
    if second_mode:  # step 7
        k2 = int(np.argmax(np.where(np.abs(freq) > ratio * f1, dft, -np.inf)))
        freqs.append(float(abs(freq[k2])))
    half = freq >= 0  # abs(real(DFT)) of a real signal is even: plot the non-negative half
    return FrequencyEstimate(tuple(freqs), None, _readonly(freq[half]), _readonly(dft[half]),
                             "seed")


def _seed_damping(y, f_tm, f_est, xi_th):
    window = damping_time_window(xi_th, f_est)
    last = int(math.floor(window * f_tm + 1e-9))
    if last > y.size - 1:
        raise AlgorithmInputError(
            f"rate: the seed method needs dT = ln 2/(2 pi xi_th f_est) = {window:.1f} s of data, "
            f"got {(y.size - 1) / f_tm:.1f} s (record a longer window or use method='pencil')")
    period = 1.0 / f_est
    n = int(math.floor(window / period + 0.5)) - 3
    if n < 1:
        raise AlgorithmInputError(
            f"f_est: the seed method needs dT = {window:.1f} s to span at least 4 periods, got "
            f"{window / period:.2f} periods of {period:.3g} s (use method='pencil')")
    w = np.abs(y[: last + 1])
    t = np.arange(last + 1) / f_tm
    eps = 1e-9 * period  # sample times on a period boundary belong to both periods, as printed

    def peak(t0, t1):
        return float(np.max(w[(t >= t0 - eps) & (t <= t1 + eps)]))

    a0 = np.mean([peak((k - 1) * period, k * period) for k in (1, 2, 3)])
    an = np.mean([peak(window - (4 - k) * period, window - (3 - k) * period) for k in (1, 2, 3)])
    if not (a0 > 0 and an > 0):
        raise AlgorithmInputError("rate: expected a non-zero oscillation, got |rate| = 0 over "
                                  "the first or last three periods")
    return float(math.log(a0 / an) / (2.0 * math.pi * n))


def _check_rate(rate) -> np.ndarray:
    y = np.asarray(rate, dtype=float)
    if y.ndim != 1 or y.size < MIN_SAMPLES:
        raise AlgorithmInputError(
            f"rate: expected a 1-D array of at least {MIN_SAMPLES} samples, got shape {y.shape} "
            "(record a longer window)")
    bad = np.flatnonzero(~np.isfinite(y))
    if bad.size:
        raise AlgorithmInputError(
            f"rate: expected finite values, got {y[bad[0]]} at sample {bad[0]} of {y.size} "
            "(the TM must be valid without lack of measurements over the window, §14.3.4)")
    return y


def _check_positive(name, value, unit, hint) -> float:
    return positive_number(name, value, message="{name}: expected a positive finite value in {unit}, got {value!r} ({hint})",
                           message_for_non_numbers=True, unit=unit, hint=hint)


def _check_method(method) -> str:
    if method not in METHODS:
        raise AlgorithmInputError(
            f"method: expected one of {', '.join(repr(m) for m in METHODS)}, got {method!r}")
    return method


def _vector3(name, value, unit) -> np.ndarray:
    wrong = "{name}: expected 3 finite coordinates in {unit}, got shape {shape}"
    return finite(name, value, (3,), wrong_shape=wrong, not_finite=wrong, unit=unit)


def _show(v: np.ndarray) -> str:
    return np.array2string(v, separator=", ") if v.ndim else repr(float(v))


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a
