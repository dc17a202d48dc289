"""Cramér–Rao lower bounds of the estimators of fcp (the reference of the sensitivity campaigns).

A campaign (``fcp campaign``, engine/campaign/design.py) compares the spread of an estimator over many
simulated runs with the smallest spread any unbiased estimator can reach on the same data: the
Cramér–Rao lower bound (CRLB), the inverse of the Fisher information.  Here: one damped sinusoid
in white Gaussian noise, the model behind the FCP-AC0600 estimators of the solar array flexible
modes (algorithms/flexible_modes.py, RO-MMT-TN-2180 §14.3-14.4).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare

__all__ = ["DampedSinusoidBound", "damped_sinusoid_crlb", "damped_sinusoid_jacobian"]


@dataclass(frozen=True)
class DampedSinusoidBound:
    """CRLB of the parameters of one damped sinusoid (square roots of the diagonal of F⁻¹).

    Attributes
    ----------
    sigma_frequency : float
        Bound on the standard deviation of the natural frequency fn (Hz).
    sigma_damping : float
        Bound on the standard deviation of the damping ratio xi (no unit).
    sigma_amplitude : float
        Bound on the amplitude at the first sample (unit of the signal).
    sigma_phase : float
        Bound on the phase at the first sample (rad).
    covariance : ndarray, shape (p, p)
        F⁻¹ in the order (fn, xi, A, phi[, offset]).
    """

    sigma_frequency: float
    sigma_damping: float
    sigma_amplitude: float
    sigma_phase: float
    covariance: np.ndarray


def damped_sinusoid_jacobian(frequency: float, damping: float, amplitude: float, phase: float,
                             n_samples: int, f_s: float, offset: bool = True) -> np.ndarray:
    """Derivatives of the noiseless samples with respect to (fn, xi, A, phi[, c]).

    The model is ``mu_n = A exp(-alpha t_n) sin(beta t_n + phi) + c`` with ``t_n = n / f_s``,
    ``alpha = xi omega``, ``beta = omega sqrt(1 - xi^2)``, ``omega = 2 pi fn``; see
    :func:`damped_sinusoid_crlb` for the derivation.

    Returns
    -------
    ndarray, shape (n_samples, 4) or (n_samples, 5)
        Column k is d mu / d theta_k (theta = fn [Hz], xi, A, phi [rad], c).
    """
    t = np.arange(int(n_samples)) / float(f_s)
    omega = 2.0 * math.pi * frequency
    root = math.sqrt(1.0 - damping**2)
    alpha, beta = damping * omega, omega * root
    envelope = np.exp(-alpha * t)
    s, c = envelope * np.sin(beta * t + phase), envelope * np.cos(beta * t + phase)
    d_alpha, d_beta = -t * amplitude * s, t * amplitude * c  # d mu / d alpha, d mu / d beta
    columns = [
        d_alpha * (2.0 * math.pi * damping) + d_beta * (2.0 * math.pi * root),  # d/d fn
        d_alpha * omega + d_beta * (-omega * damping / root),                   # d/d xi
        s,                                                                      # d/d A
        amplitude * c,                                                          # d/d phi
    ]
    if offset:
        columns.append(np.ones_like(t))                                        # d/d c
    return np.column_stack(columns)


@declare(
    summary="Cramér–Rao lower bound of frequency and damping of a damped sinusoid in white Gaussian noise",
    reference="Kay (1993) §3.7; model of seed 000 §14.3-14.4",
    inputs={"frequency": Port("Hz", (), "natural frequency fn"),
            "damping": Port("1", (), "damping ratio xi"),
            "amplitude": Port("1", (), "amplitude at the first sample (unit of the signal)"),
            "noise_std": Port("1", (), "standard deviation of the white noise (unit of the signal)"),
            "n_samples": Port("1", (), "number of samples"),
            "f_s": Port("Hz", (), "sampling frequency"),
            "phase": Port("rad", (), "phase at the first sample"),
            "offset": Port("1", (), "a constant offset is estimated too", kind="bool")},
    outputs={"sigma_frequency": Port("Hz", (), "bound on the standard deviation of fn"),
             "sigma_damping": Port("1", (), "bound on the standard deviation of xi")},
)
def damped_sinusoid_crlb(frequency: float, damping: float, amplitude: float, noise_std: float,
                         n_samples: int, f_s: float, phase: float = 0.0,
                         offset: bool = True) -> DampedSinusoidBound:
    """Cramér–Rao lower bound of (fn, xi) for one damped sinusoid in white Gaussian noise.

    Model (N samples at ``f_s``, ``t_n = n / f_s``, n = 0 … N-1)::

        y_n = mu_n(theta) + w_n,   mu_n = A exp(-alpha t_n) sin(beta t_n + phi) + c,
        alpha = xi omega,  beta = omega sqrt(1 - xi^2),  omega = 2 pi fn,
        w_n ~ N(0, sigma^2) independent,   theta = (fn, xi, A, phi[, c]).

    Derivation.  The log-likelihood is ``-sum_n (y_n - mu_n)^2 / (2 sigma^2) + const``; its
    Fisher information is ``F_ij = E[d_i ln p d_j ln p] = (1 / sigma^2) sum_n (d mu_n / d theta_i)
    (d mu_n / d theta_j)``, i.e. ``F = J^T J / sigma^2`` with J the Jacobian of the noiseless
    samples (Kay, *Fundamentals of Statistical Signal Processing I*, eq. 3.33).  With
    ``e_n = exp(-alpha t_n)``, ``s_n = e_n sin(beta t_n + phi)``, ``c_n = e_n cos(beta t_n + phi)``::

        d mu / d alpha = -t A s,      d mu / d beta = t A c,
        d mu / d fn  = 2 pi (xi d mu/d alpha + sqrt(1 - xi^2) d mu/d beta),
        d mu / d xi  = omega (d mu/d alpha - xi / sqrt(1 - xi^2) d mu/d beta),
        d mu / d A   = s,   d mu / d phi = A c,   d mu / d c = 1.

    Any unbiased estimator has ``cov(theta_hat) >= F^-1``; the bounds returned are the square
    roots of the diagonal of ``F^-1``, so that the amplitude and phase (and the offset, which the
    FCP-AC0600 fit estimates too, ``offset=True``) are nuisance parameters.  A and phi are those
    at the first sample: moving the time origin only changes them, so the bounds on fn and xi
    need the amplitude at the start of the window (``A0 exp(-xi omega t_start)``).

    Undamped limit (xi = 0, no offset, N large, fn away from 0 and f_s / 2):
    ``var(fn) >= 12 f_s^2 / ((2 pi)^2 eta N (N^2 - 1))`` with ``eta = A^2 / (2 sigma^2)``
    (Kay eq. 3.41); tests/algorithms/test_cramer_rao.py checks it.

    Parameters
    ----------
    frequency : float
        Natural frequency fn (Hz), 0 < fn < f_s / 2.
    damping : float
        Damping ratio xi, 0 <= xi < 1.
    amplitude : float
        Amplitude A at the first sample (unit of the signal, e.g. rad/s), not 0.
    noise_std : float
        Standard deviation sigma of the white noise (unit of the signal), > 0.
    n_samples : int
        Number of samples N (at least 5).
    f_s : float
        Sampling frequency (Hz).
    phase : float
        Phase phi at the first sample (rad).
    offset : bool
        Whether a constant offset c is estimated too.

    Returns
    -------
    DampedSinusoidBound
    """
    values = {"frequency": frequency, "damping": damping, "amplitude": amplitude, "noise_std": noise_std,
              "n_samples": n_samples, "f_s": f_s, "phase": phase}
    for name, value in values.items():
        if not math.isfinite(float(value)):
            raise AlgorithmInputError(f"{name}: expected a finite number, got {value!r}")
    if not f_s > 0:
        raise AlgorithmInputError(f"f_s: expected a sampling frequency > 0 Hz, got {f_s!r}")
    if not 0.0 < frequency < f_s / 2.0:
        raise AlgorithmInputError(f"frequency: expected 0 < fn < f_s / 2 = {f_s / 2:g} Hz, got {frequency!r} Hz")
    if not 0.0 <= damping < 1.0:
        raise AlgorithmInputError(f"damping: expected 0 <= xi < 1, got {damping!r}")
    if amplitude == 0:
        raise AlgorithmInputError("amplitude: expected a non-zero amplitude (a zero signal carries no frequency)")
    if not noise_std > 0:
        raise AlgorithmInputError(f"noise_std: expected a standard deviation > 0, got {noise_std!r}")
    n = int(n_samples)
    if n != n_samples or n < 5:
        raise AlgorithmInputError(f"n_samples: expected an integer >= 5, got {n_samples!r}")
    jac = damped_sinusoid_jacobian(frequency, damping, amplitude, phase, n, f_s, offset)
    fisher = jac.T @ jac / noise_std**2
    # condition before inverting: a window far shorter than a period (or a signal decayed to
    # nothing) makes (fn, xi, A, phi) indistinguishable and the bound meaningless
    scale = np.sqrt(np.diag(fisher))
    normalised = fisher / np.outer(scale, scale)
    condition = np.linalg.cond(normalised)
    if not condition < 1e12:
        raise AlgorithmInputError(
            f"the Fisher information is singular (condition number {condition:.3g}): {n} samples at {f_s:g} Hz "
            f"do not separate frequency, damping, amplitude and phase of a {frequency:g} Hz mode; use a longer window")
    covariance = np.linalg.inv(normalised) / np.outer(scale, scale)
    sigma = np.sqrt(np.diag(covariance))
    covariance.setflags(write=False)
    return DampedSinusoidBound(float(sigma[0]), float(sigma[1]), float(sigma[2]), float(sigma[3]), covariance)
