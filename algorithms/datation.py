"""AOCMS TM parameter fine datation (RO-MMT-TN-2180 §15, RO-MMT-TN-2180).

On board (RO-MMT-TN-2180 §15.1), the 1 Hz cycle n has eight 8 Hz cycles k = 1..8:

* TIME_DP.CURRENT_FINE_OBT (TM NAWD0500 + NAWD0501) is read from the CDMU clock on the first
  64 Hz cycle of each 1 Hz cycle: it is the true date of the cycle's first 8 Hz cycle;
* at the end of the 8th 8 Hz cycle the parameters of the packet (one value each at 1 Hz storage,
  eight at 8 Hz storage) and TIME_DP are recopied into the TM buffer;
* the packet is built after the start of cycle n+1, with the header date
  ``TIME_DP^(n+1).COARSE_OBT + timer B + jitter`` (timer B = (j-1) * 0.125 s when it is built in
  the j-th 8 Hz cycle of cycle n+1, jitter < 50 ms).

So the header date is not the acquisition date: sample k of packet n was acquired at
``TIME_DP^n + (k-1) * 0.125 s`` (:func:`acquisition_time`), up to 2.05 s before and 0.875 s after
the header date (:func:`header_difference_bounds`).

Conventions: every date is on-board time in seconds (OBT, float); ``k`` is the 8 Hz cycle number
within the 1 Hz cycle, 1..8, with k = 0 standing for the last cycle of the 1 Hz cycle before, as
the seed introduces it for the bounds.  Seed slip: §15.1 calls that cycle "the (k = 9)th cycle of
the (n-1)th 1 Hz cycle"; a 1 Hz cycle has eight, and TIME_DP^(n-1) + (9-1) * 0.125 s = TIME_DP^n
would be cycle 1 of cycle n.  k = 0 of cycle n is cycle 8 of cycle n-1:
TIME_DP^n - 0.125 s = TIME_DP^(n-1) + 0.875 s (tests/algorithms/test_datation.py).  TIME_DP's two TM parts are COARSE_OBT (NAWD0500,
4 bytes, LSB 1 s) and PRECISION (NAWD0501, 2 bytes, LSB 2^-16 s): :func:`fine_obt`.
"""
from __future__ import annotations

from functools import partial

import numpy as np

from .errors import AlgorithmInputError
from .inputs import finite

#: s: one 8 Hz cycle of the AOCMS sequencer (RO-MMT-TN-2180 §15.1)
CYCLE_S = 0.125
#: 8 Hz cycles in one 1 Hz cycle, hence samples of an 8 Hz parameter in one packet
CYCLES_PER_PACKET = 8
#: s: LSB of TIME_DP.CURRENT_FINE_OBT.PRECISION (NAWD0501, 2 bytes)
PRECISION_LSB_S = 2.0 ** -16
#: counts: the largest PRECISION (2 bytes)
PRECISION_MAX_COUNTS = 2 ** 16 - 1
#: s: the upper bound of the TM building delay (jitter, "lower than 50 ms, TBC", RO-MMT-TN-2180 §15.1)
JITTER_MAX_S = 0.05
#: s: the last value of timer B (reset at each 1 Hz cycle, +0.125 s at each 8 Hz cycle)
TIMER_B_MAX_S = (CYCLES_PER_PACKET - 1) * CYCLE_S


def _cycle(k, allow_zero: bool = True) -> np.ndarray:
    k_arr = np.asarray(k)
    low = 0 if allow_zero else 1
    if k_arr.dtype.kind not in "iu" and not (k_arr.dtype.kind == "f" and np.all(k_arr == np.round(k_arr))):
        raise AlgorithmInputError(f"k: expected an 8 Hz cycle number (integer {low}..8), found {k!r}")
    if np.any(k_arr < low) or np.any(k_arr > CYCLES_PER_PACKET):
        raise AlgorithmInputError(f"k: expected an 8 Hz cycle number {low}..8 (k = 0: the last cycle of the 1 Hz cycle "
                                  f"before), found {k!r}")
    return k_arr.astype(np.int64)


# the wording datation gives the shared finite check (its inputs are all on-board times)
_finite = partial(finite, not_finite="{name}: expected finite on-board times in seconds, found {value!r}")


def fine_obt(coarse_s, precision_counts):
    """TIME_DP.CURRENT_FINE_OBT from its two TM parts (RO-MMT-TN-2180 §15.1): COARSE_OBT + PRECISION.

    Parameters
    ----------
    coarse_s : int or array
        COARSE_OBT (NAWD0500), whole seconds (LSB 1 s, 4 bytes).
    precision_counts : int or array
        PRECISION (NAWD0501), counts of 2^-16 s, 0..65535.

    Returns
    -------
    float or ndarray : on-board time in seconds, ``coarse_s + precision_counts * 2**-16`` (exact in
    a double: 32 + 16 bits).
    """
    coarse = np.asarray(coarse_s, dtype=float)
    precision = np.asarray(precision_counts, dtype=float)
    if not (np.all(np.isfinite(coarse)) and np.all(coarse == np.round(coarse)) and np.all(coarse >= 0)):
        raise AlgorithmInputError(f"COARSE_OBT (NAWD0500): expected whole seconds >= 0 (LSB 1 s), found {coarse_s!r}")
    if not (np.all(np.isfinite(precision)) and np.all(precision == np.round(precision))
            and np.all(precision >= 0) and np.all(precision <= PRECISION_MAX_COUNTS)):
        raise AlgorithmInputError(f"PRECISION (NAWD0501): expected counts of 2^-16 s, integer 0..{PRECISION_MAX_COUNTS}, "
                                  f"found {precision_counts!r}")
    out = coarse + precision * PRECISION_LSB_S
    return float(out) if out.ndim == 0 else out


def split_fine_obt(time_dp_fine_obt):
    """(COARSE_OBT, PRECISION counts) of a fine OBT: the integer part and the decimal part in
    2^-16 s (rounded to the nearest count; a decimal part rounding to 2^16 counts carries into
    the coarse part). Inverse of :func:`fine_obt` for times on the 2^-16 s grid."""
    t = _finite("time_dp_fine_obt", time_dp_fine_obt)
    if np.any(t < 0):
        raise AlgorithmInputError(f"time_dp_fine_obt: expected an on-board time >= 0 s, found {time_dp_fine_obt!r}")
    counts = np.round(t / PRECISION_LSB_S).astype(np.int64)
    coarse, precision = np.divmod(counts, 2 ** 16)
    if coarse.ndim == 0:
        return int(coarse), int(precision)
    return coarse, precision


def acquisition_time(time_dp_fine_obt, k):
    """Real acquisition date of the sample of 8 Hz cycle ``k`` of a packet (RO-MMT-TN-2180 §15.1):
    ``TIME_DP.CURRENT_FINE_OBT + (k - 1) * 0.125 s`` (the date SEQUENCEUR_DP.CURRENT_FINE_OBT had
    then, which no operational packet carries).

    Parameters
    ----------
    time_dp_fine_obt : float or array
        TIME_DP.CURRENT_FINE_OBT of the packet (OBT, s), e.g. :func:`fine_obt` of NAWD0500/NAWD0501.
    k : int or array
        8 Hz cycle, 1..8 (0: the last cycle of the 1 Hz cycle before); broadcast with the time
        (``acquisition_time(t[:, None], np.arange(1, 9))`` dates the eight samples of each packet).
    """
    t = _finite("time_dp_fine_obt", time_dp_fine_obt)
    out = t + (_cycle(k) - 1) * CYCLE_S
    return float(out) if out.ndim == 0 else out


def sample_times(time_dp_fine_obt, samples: int = CYCLES_PER_PACKET) -> np.ndarray:
    """Acquisition dates of the ``samples`` values of each packet, shape (N, samples): sample j
    (1-based) of an 8 Hz storage packet is the value of 8 Hz cycle j, hence dated
    :func:`acquisition_time` (t, j)."""
    if samples not in (1, CYCLES_PER_PACKET):
        raise AlgorithmInputError(f"samples: a packet holds 1 (1 Hz storage) or 8 (8 Hz storage) values of a parameter, "
                                  f"found {samples}")
    t = np.atleast_1d(_finite("time_dp_fine_obt", time_dp_fine_obt))
    if samples == 1:  # the one value recopied is the last cycle's
        return acquisition_time(t[:, None], np.array([CYCLES_PER_PACKET]))
    return acquisition_time(t[:, None], np.arange(1, CYCLES_PER_PACKET + 1))


def header_time(time_dp_fine_obt_next, timer_b_s, jitter_s=0.0):
    """Date of the TM packet header (RO-MMT-TN-2180 §15.1): ``TIME_DP^(n+1).COARSE_OBT + timer B + Δt``,
    where TIME_DP^(n+1) is the TIME_DP of the 1 Hz cycle in which the packet is built (the one
    after the cycle of its values), timer B = (j-1) * 0.125 s when it is built in 8 Hz cycle j, and
    Δt the building delay (0 <= Δt < 50 ms)."""
    t = _finite("time_dp_fine_obt_next", time_dp_fine_obt_next)
    timer_b = _timer_b(timer_b_s)
    jitter = _jitter(jitter_s)
    out = np.floor(t) + timer_b + jitter
    return float(out) if out.ndim == 0 else out


def _timer_b(timer_b_s) -> np.ndarray:
    timer_b = _finite("timer_b_s", timer_b_s)
    if np.any(timer_b < 0) or np.any(timer_b > TIMER_B_MAX_S) or np.any(timer_b / CYCLE_S != np.round(timer_b / CYCLE_S)):
        raise AlgorithmInputError(f"timer_b_s: expected a multiple of 0.125 s from 0 to 0.875 s (timer B counts the 8 Hz "
                                  f"cycles of the 1 Hz cycle), found {timer_b_s!r}")
    return timer_b


def _jitter(jitter_s) -> np.ndarray:
    jitter = _finite("jitter_s", jitter_s)
    if np.any(jitter < 0) or np.any(jitter > JITTER_MAX_S):
        raise AlgorithmInputError(f"jitter_s: expected a TM building delay from 0 to {JITTER_MAX_S} s, found {jitter_s!r}")
    return jitter


def acquisition_minus_header(k, precision_next_s, timer_b_s, jitter_s=0.0):
    """Real acquisition date of sample ``k`` minus the packet header date (RO-MMT-TN-2180 §15.1):
    ``(k - 9) * 0.125 + TIME_DP^(n+1).PRECISION - timer B - Δt``.

    It follows from TIME_DP^n = TIME_DP^(n+1) - 1 s (one 1 Hz cycle) and
    TIME_DP^(n+1).COARSE_OBT = TIME_DP^(n+1) - PRECISION.

    Parameters
    ----------
    k : int, 0..8
    precision_next_s : float, s in [0, 1)
        TIME_DP^(n+1).PRECISION, the decimal part of the TIME_DP of the cycle the packet is built in.
    timer_b_s, jitter_s : float, s
        as in :func:`header_time`.
    """
    precision = _finite("precision_next_s", precision_next_s)
    if np.any(precision < 0) or np.any(precision >= 1):
        raise AlgorithmInputError(f"precision_next_s: expected the decimal part of an OBT, in [0, 1) s, found {precision_next_s!r}")
    out = (_cycle(k) - 9) * CYCLE_S + precision - _timer_b(timer_b_s) - _jitter(jitter_s)
    return float(out) if out.ndim == 0 else out


def header_difference_bounds(k=None, jitter_max_s: float = JITTER_MAX_S) -> tuple[float, float]:
    """Bounds of :func:`acquisition_minus_header` (RO-MMT-TN-2180 §15.1), in s.

    For one cycle k: from ``(k-9)*0.125 + 0 - 0.875 - jitter_max`` (PRECISION 0, timer B at its
    largest, the longest delay) = ``-2.05 + k*0.125`` with the 50 ms jitter, to
    ``(k-9)*0.125 + 1 - 0 - 0`` = ``(k-1)*0.125`` (PRECISION tending to 1 s, packet built at
    once): an upper bound approached, never reached (PRECISION < 1 s).  Over every cycle
    (``k=None``, k = 0..8): from -2.05 s (k = 0) to 0.875 s (k = 8).
    """
    jitter_max = float(jitter_max_s)
    if not (np.isfinite(jitter_max) and jitter_max >= 0):
        raise AlgorithmInputError(f"jitter_max_s: expected a delay >= 0 s, found {jitter_max_s!r}")
    if k is None:
        k_low, k_high = 0, CYCLES_PER_PACKET
    else:
        k_low = k_high = int(_cycle(k))
    low = (k_low - 9) * CYCLE_S + 0.0 - TIMER_B_MAX_S - jitter_max
    high = (k_high - 9) * CYCLE_S + 1.0 - 0.0 - 0.0
    return float(low), float(high)


def elaboration_window(time_dp_fine_obt) -> tuple[float, float]:
    """Dates between which any AOCMS parameter updated at 1 Hz or faster was elaborated
    (RO-MMT-TN-2180 §15.2): [TIME_DP - 0.125 s, TIME_DP + 0.875 s] (k = 0 to k = 8)."""
    return acquisition_time(time_dp_fine_obt, 0), acquisition_time(time_dp_fine_obt, CYCLES_PER_PACKET)


def change_cycle(samples, previous) -> int | None:
    """8 Hz cycle k (1..8) in which a 1 Hz parameter stored at 8 Hz took its new value: the first
    of the packet's eight samples that differs from the one before it (``previous``: the last
    sample of the packet before). None when the value did not change in the packet."""
    values = np.asarray(samples)
    if values.shape != (CYCLES_PER_PACKET,):
        raise AlgorithmInputError(f"samples: expected the 8 values of one packet at 8 Hz storage, shape (8,), found shape {values.shape}")
    before = np.concatenate([np.asarray([previous], dtype=values.dtype), values[:-1]])
    changed = np.flatnonzero(values != before)
    return int(changed[0]) + 1 if changed.size else None


def best_elaboration_time(time_dp_fine_obt, update_rate_hz: float, storage_rate_hz: float = 1.0,
                          samples=None, previous=None) -> float:
    """Best estimate of the date at which a parameter of a packet was elaborated (RO-MMT-TN-2180 §15.2).

    * updated on board at 8 Hz (stored at 1 or 8 Hz): ``TIME_DP + 0.875 s`` (k = 8, the value
      recopied at the end of the 1 Hz cycle);
    * updated at 1 Hz, stored at 1 Hz: ``TIME_DP + 0.375 s`` (k = 4, the middle of the window);
    * updated at 1 Hz, stored at 8 Hz: ``TIME_DP + (k-1) * 0.125 s`` with k the 8 Hz cycle where the
      value changed (``samples``: the packet's eight values, ``previous``: the last one of the
      packet before; :func:`change_cycle`).

    A parameter updated at less than 1 Hz is dated as a 1 Hz one in the first packet where it
    changed: :func:`slow_parameter_changes`.
    """
    rate = float(update_rate_hz)
    if rate not in (1.0, 8.0):
        raise AlgorithmInputError(f"update_rate_hz: 8 or 1 Hz here (a parameter updated more slowly is dated from the first "
                                  f"packet where it changed: slow_parameter_changes), found {update_rate_hz!r}")
    storage = float(storage_rate_hz)
    if storage not in (1.0, 8.0):
        raise AlgorithmInputError(f"storage_rate_hz: the AOCMS TM is stored at 1 or 8 Hz, found {storage_rate_hz!r}")
    if rate == 8.0:
        return acquisition_time(time_dp_fine_obt, CYCLES_PER_PACKET)
    if storage == 1.0:
        return acquisition_time(time_dp_fine_obt, 4)
    if samples is None or previous is None:
        raise AlgorithmInputError("samples, previous: a 1 Hz parameter stored at 8 Hz is dated by the 8 Hz cycle where it "
                                  "changed: give the packet's eight samples and the last sample of the packet before")
    k = change_cycle(samples, previous)
    if k is None:
        raise AlgorithmInputError(f"samples: the value ({previous!r}) did not change in this packet, so the packet does not "
                                  "date its elaboration: use the packet where it changed")
    return acquisition_time(time_dp_fine_obt, k)


def slow_parameter_changes(time_dp_fine_obt, values, update_rate_hz: float, storage_rate_hz: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Dates of elaboration of a parameter updated at ``update_rate_hz`` < 1 Hz (RO-MMT-TN-2180 §15.2):
    the packets are examined over more than 1/f, the first packet where the value changed is
    retained, and it is dated as a 1 Hz parameter with that packet's TIME_DP.

    Parameters
    ----------
    time_dp_fine_obt : array, shape (N,)
        TIME_DP of each packet (OBT, s), increasing.
    values : array, shape (N,) at 1 Hz storage or (N, 8) at 8 Hz storage
    update_rate_hz : float, 0 < f < 1

    Returns
    -------
    packets : ndarray of int, the indices of the packets where the value changed
    dates : ndarray, s, the best elaboration date of each change
    """
    f = float(update_rate_hz)
    if not (0 < f < 1):
        raise AlgorithmInputError(f"update_rate_hz: expected a rate below 1 Hz (faster parameters: best_elaboration_time), "
                                  f"found {update_rate_hz!r}")
    t = np.atleast_1d(_finite("time_dp_fine_obt", time_dp_fine_obt))
    v = np.asarray(values)
    storage = float(storage_rate_hz)
    expected = (t.size,) if storage == 1.0 else (t.size, CYCLES_PER_PACKET)
    if storage not in (1.0, 8.0) or v.shape != expected:
        raise AlgorithmInputError(f"values: expected shape {expected} ({storage_rate_hz:g} Hz storage, one row per packet), "
                                  f"found {v.shape}")
    span = t[-1] - t[0] if t.size else 0.0
    if span <= 1.0 / f:
        raise AlgorithmInputError(f"time_dp_fine_obt: the packets span {span:g} s, not more than one update period "
                                  f"(1/f = {1 / f:g} s): examine the TM over a longer period")
    last = v if storage == 1.0 else v[:, -1]
    packets = np.flatnonzero(last[1:] != last[:-1]) + 1  # the first packet with the new value
    if storage == 1.0:
        dates = acquisition_time(t[packets], 4) if packets.size else np.empty(0)
    else:
        dates = np.array([best_elaboration_time(t[p], 1.0, 8.0, v[p], v[p - 1, -1]) for p in packets])
    return packets, np.asarray(dates, dtype=float)
