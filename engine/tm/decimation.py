"""Decimation of long series for display: the min/max envelope per pixel column.

A PNG 800 pixels wide cannot show more than 800 columns; drawing a year at 60 s (525,600 samples)
per line costs matplotlib seconds for nothing.  Each line is cut into ``buckets`` intervals of x
(one per pixel column or finer) and only the samples that shape the picture are kept: in every
interval its first and last sample (so that lines join as before) and its minimum and maximum.
The plot therefore still shows every extreme exactly, at its own x: the global minimum and
maximum are kept, and every sample of an interval lies between the interval's kept minimum and
maximum.  Nothing is interpolated: the kept points are samples of the series.
"""
from __future__ import annotations

import numpy as np

#: Intervals per line: at least the pixel width of the plots (8 in at 100 dpi).
DEFAULT_BUCKETS = 1000


def envelope_indices(x: np.ndarray, y: np.ndarray, buckets: int = DEFAULT_BUCKETS) -> np.ndarray:
    """Indices (sorted) of the samples of ``y(x)`` to draw: first, last, min and max per interval.

    Parameters
    ----------
    x : ndarray, shape (n,)
        Abscissae, non-decreasing (a series in time or frequency); otherwise the intervals are
        runs of consecutive samples of equal count.
    y : ndarray, shape (n,)
        Ordinates; NaN samples are never chosen as min or max (they are gaps in the line).
    buckets : int
        Number of intervals; a series of at most ``4 * buckets`` samples is returned whole.

    Returns
    -------
    ndarray of int, shape (m,), m <= 4 * buckets
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = y.size
    if n <= 4 * buckets:
        return np.arange(n)
    if np.isfinite(x[0]) and np.isfinite(x[-1]) and x[-1] > x[0] and np.all(np.diff(x) >= 0):  # NaN fails >=
        edges = np.linspace(x[0], x[-1], buckets + 1)
        starts = np.searchsorted(x, edges[:-1], side="left")
    else:
        starts = np.linspace(0, n, buckets + 1).astype(np.int64)[:-1]
    starts = np.unique(starts)  # empty intervals dropped
    stops = np.append(starts[1:], n)
    # NaN never wins a min or a max: +inf / -inf in its place (an all-NaN interval keeps its ends)
    nan = np.isnan(y)
    low, high = (np.where(nan, np.inf, y), np.where(nan, -np.inf, y)) if nan.any() else (y, y)
    bucket = np.repeat(np.arange(starts.size), stops - starts)
    mins = np.minimum.reduceat(low, starts)
    maxs = np.maximum.reduceat(high, starts)
    # first sample of each interval equal to its min (max): the index of the extreme
    at_min = np.flatnonzero(low == mins[bucket])
    at_max = np.flatnonzero(high == maxs[bucket])
    first_min = at_min[np.unique(bucket[at_min], return_index=True)[1]]
    first_max = at_max[np.unique(bucket[at_max], return_index=True)[1]]
    return np.unique(np.concatenate([starts, stops - 1, first_min, first_max]))


def decimate_line(x, y, buckets: int = DEFAULT_BUCKETS, xlim=None) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)`` restricted to :func:`envelope_indices` (the series itself when it is short).

    With ``xlim`` (the visible x range) and a non-decreasing x, the intervals cover the visible
    range only; the sample just outside each end is kept so that the line reaches the frame.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if y.size <= 4 * buckets:
        return x, y
    if xlim is not None and np.all(np.diff(x) >= 0):
        first = max(int(np.searchsorted(x, float(xlim[0]), side="left")) - 1, 0)
        last = min(int(np.searchsorted(x, float(xlim[1]), side="right")) + 1, x.size)
        x, y = x[first:last], y[first:last]
    keep = envelope_indices(x, y, buckets)
    return x[keep], y[keep]
