"""Rosetta's Earth Strobing Mode (Keil & Herfort §6), part of :mod:`fcp.algorithms.contingency` (conventions
there; import from there): the times of the signal peaks of the MGA at the ground station, their
period, and the gyro bias about the Sun line it gives.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.hga_signal import symmetry_axis
from fcp.algorithms.inputs import finite
from fcp.algorithms.ports import Port, declare


# ------------------------------------------------------------------------ §6 Rosetta Earth Strobing Mode

@dataclass(frozen=True)
class EsmBias:
    peak_times: np.ndarray  # (k,) s
    peak_sigmas: np.ndarray  # (k,) s
    period: float  # s, measured signal-peak period
    period_sigma: float  # s
    bias: float  # rad/s, residual bias about the Sun line (add to the on-board bias)
    bias_sigma: float  # rad/s
    earth_phase: float  # rad, on-board phase angle of the Earth once the bias is corrected
    last_peak: float  # s


def esm_peak_times(times, signal, commanded_period, depth_db=15.0, min_counterparts=5, min_prominence_db=10.0):
    """Times of the MGA signal peaks in ESM (§6), each the symmetry axis of its peak.

    The MGA boresight turns on a cone about the Sun line through the Earth at a constant rate, so
    the angle to the Earth, hence the signal, is symmetric in time about each passage: the peak
    time is found by :func:`symmetry_axis` on the samples within ``depth_db`` of the peak (below,
    the ground station sees noise) and half a commanded period of it.  A stretch of one commanded
    period whose strongest sample stands less than ``min_prominence_db`` above its median holds
    no peak (noise only).  Returns (times, sigmas).
    """
    t = finite("times", times, (None,))
    s = finite("signal", signal, (t.size,))
    p = float(finite("commanded_period", commanded_period, ()))
    if p <= 0:
        raise AlgorithmInputError(f"commanded_period: expected > 0, got {p} s")
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise AlgorithmInputError("times: expected increasing sample times")
    peaks, sigmas = [], []
    start = t[0]
    while start < t[-1]:
        w = (t >= start) & (t < start + p)
        if w.sum() >= 3:
            i = np.flatnonzero(w)[np.argmax(s[w])]
            near = (np.abs(t - t[i]) <= p / 2) & (s >= s[i] - depth_db)
            interior = t[i] - t[0] > p / 4 and t[-1] - t[i] > p / 4
            if interior and s[i] - np.median(s[w]) >= min_prominence_db:
                try:
                    fit = symmetry_axis(t[near], s[near], min_counterparts=min_counterparts,
                                        what=f"ESM peak near t = {t[i]:.0f} s", unit="s")
                except AlgorithmInputError:
                    fit = None
                if fit is not None and (not peaks or fit.center - peaks[-1] > p / 2):
                    peaks.append(fit.center)
                    sigmas.append(fit.sigma)
            start = t[i] + p / 2
        else:
            start += p
    return np.array(peaks), np.array(sigmas)


def esm_gyro_bias(times, signal, phase, commanded_period, t_update, depth_db=15.0) -> EsmBias:
    """Gyro bias about the Sun line from the signal-peak period in ESM (Keil & Herfort §6).

    The seed has the ground "increase the rotation period to 2 hours" from the 6 h of the ESM
    entry: it is the rate that increases (the period goes *down* to 2 h, a sharp peak every 2 h).

    The AOCMS holds the estimated rotation rate at ``2 pi / P_cmd``; the true rate is lower by
    the residual bias ``r = b_true - b_onboard``, so the peaks recur every ``P = 2 pi / (2 pi / P_cmd - r)``:
    ``r = 2 pi / P_cmd - 2 pi / P`` (``P`` from a straight line through the peak times).  The on-board
    phase at a peak is the Earth's; it gains ``r`` per second on the truth until the bias update at
    ``t_update``, after which the Earth is at ``phase(last peak) + r (t_update - last peak)`` (mod 2 pi),
    where the rotation is stopped.  ``phase`` (n,) rad is the on-board guidance phase TM.
    """
    t = finite("times", times, (None,))
    ph = finite("phase", phase, (t.size,))
    p_cmd = float(finite("commanded_period", commanded_period, ()))
    peaks, sig = esm_peak_times(t, signal, p_cmd, depth_db)
    if peaks.size < 3:
        raise AlgorithmInputError(
            f"ESM: expected at least 3 signal peaks to time the period, found {peaks.size} in {t[-1] - t[0]:.0f} s of "
            f"signal (record at least {3 * p_cmd:.0f} s at the commanded period)")
    k = np.round((peaks - peaks[0]) / p_cmd)
    A = np.column_stack([np.ones_like(k), k])
    coef, *_ = np.linalg.lstsq(A, peaks, rcond=None)
    resid = peaks - A @ coef
    cov = np.linalg.inv(A.T @ A) * max(float(resid @ resid) / max(peaks.size - 2, 1), float(np.mean(sig**2)))
    period, sp = float(coef[1]), math.sqrt(cov[1, 1])
    bias = 2 * math.pi / p_cmd - 2 * math.pi / period
    unwrapped = np.unwrap(ph)
    phase_at_peak = float(np.interp(peaks[-1], t, unwrapped))
    earth = (phase_at_peak + bias * (float(t_update) - peaks[-1])) % (2 * math.pi)
    return EsmBias(peaks, sig, period, sp, bias, 2 * math.pi * sp / period**2, earth, float(peaks[-1]))


@declare(
    summary="Rosetta ESM: signal-peak times and period, gyro bias about the Sun line, on-board Earth phase after the update",
    reference="seed 003 §6",
    inputs={"t_start": Port("s", (), "OBT of the first sample of the window", kind="time"),
            "sample_period": Port("s", (), "TM sampling period"),
            "signal": Port("1", (None,), "MGA signal strength at the ground station (dB)"),
            "phase": Port("rad", (None,), "on-board guidance phase angle TM"),
            "commanded_period": Port("s", (), "commanded rotation period (2 h)"),
            "t_update": Port("s", (), "OBT of the gyro bias update", kind="time"),
            "depth_db": Port("1", (), "dB below each peak used for its timing")},
    outputs={"period": Port("s", (), "measured signal-peak period"),
             "period_sigma": Port("s", (), "1 sigma"),
             "bias": Port("rad/s", (), "residual bias about the Sun line (add to the on-board bias)"),
             "bias_sigma": Port("rad/s", (), "1 sigma"),
             "earth_phase": Port("rad", (), "on-board phase of the Earth after the update"),
             "last_peak": Port("s", (), "OBT of the last peak", kind="time"),
             "peak_count": Port("1", (), "peaks timed")},
    extract={"peak_count": lambda r: int(r.peak_times.size)},
)
def esm_gyro_bias_uniform(t_start, sample_period, signal, phase, commanded_period, t_update,
                          depth_db=15.0) -> EsmBias:
    """:func:`esm_gyro_bias` for a TM window without gaps: sample times ``t_start + k sample_period``."""
    s = finite("signal", signal, (None,))
    dt = float(finite("sample_period", sample_period, ()))
    if dt <= 0:
        raise AlgorithmInputError(f"sample_period: expected > 0, got {dt} s")
    return esm_gyro_bias(float(t_start) + dt * np.arange(s.size), s, phase, commanded_period, t_update, depth_db)
