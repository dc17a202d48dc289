"""Plot decimation (engine/tm/decimation.py): the min/max envelope keeps what the picture shows."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fcp.tm.decimation import decimate_line, envelope_indices

BUCKETS = 50


def _intervals(x: np.ndarray, buckets: int) -> list[np.ndarray]:
    """The samples of each interval, computed independently of the implementation: equal-width
    intervals of x, the last one closed."""
    edges = np.linspace(x[0], x[-1], buckets + 1)
    which = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, buckets - 1)
    return [np.flatnonzero(which == b) for b in range(buckets) if np.any(which == b)]


def _check_envelope(x: np.ndarray, y: np.ndarray, buckets: int) -> np.ndarray:
    keep = envelope_indices(x, y, buckets)
    assert np.all(np.diff(keep) > 0) and keep.size <= 4 * buckets
    finite = ~np.isnan(y)
    if finite.any():
        # the global extremes are drawn, at their own x
        assert np.nanmin(y[keep]) == np.nanmin(y) and np.nanmax(y[keep]) == np.nanmax(y)
    kept = set(keep.tolist())
    for members in _intervals(x, buckets):
        inside = [k for k in members.tolist() if k in kept and not np.isnan(y[k])]
        values = y[members][~np.isnan(y[members])]
        if values.size:
            # every sample of the interval lies within the envelope the interval keeps
            assert inside, "an interval with samples kept none of its extremes"
            assert values.min() >= min(y[inside]) and values.max() <= max(y[inside])
        assert members[0] in kept and members[-1] in kept  # the line joins its intervals as before
    return keep


def test_envelope_keeps_the_global_min_and_max_and_bounds_every_interval():
    rng = np.random.default_rng(7)
    x = np.arange(100_000) * 60.0  # 69 days at 60 s
    y = np.cumsum(rng.normal(size=x.size))
    y[31_337] = 1e3  # a one-sample spike must survive
    y[77_001] = -1e3
    keep = _check_envelope(x, y, BUCKETS)
    assert 31_337 in keep and 77_001 in keep


@settings(max_examples=60, deadline=None)
@given(n=st.integers(4 * BUCKETS + 1, 3000), seed=st.integers(0, 2**32 - 1), nan_fraction=st.sampled_from([0.0, 0.1, 1.0]),
       uneven=st.booleans())
def test_envelope_property_on_random_series(n, seed, nan_fraction, uneven):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.exponential(size=n)) if uneven else np.arange(n, dtype=float)
    y = rng.normal(size=n) * rng.choice([1.0, 1e6], size=n)
    y[rng.random(n) < nan_fraction] = np.nan
    _check_envelope(x, y, BUCKETS)


def test_short_series_are_drawn_whole():
    x = np.arange(4 * BUCKETS, dtype=float)
    y = np.sin(x)
    assert envelope_indices(x, y, BUCKETS).tolist() == list(range(x.size))
    dx, dy = decimate_line(x, y, BUCKETS)
    assert np.array_equal(dx, x) and np.array_equal(dy, y)


def test_non_monotonic_x_takes_runs_of_consecutive_samples():
    rng = np.random.default_rng(1)
    x = rng.normal(size=5000)
    y = rng.normal(size=5000)
    keep = envelope_indices(x, y, BUCKETS)
    assert keep.size <= 4 * BUCKETS
    assert y[keep].min() == y.min() and y[keep].max() == y.max()
    for run in np.array_split(np.arange(5000), BUCKETS):
        kept = [k for k in keep if run[0] <= k <= run[-1]]
        assert y[run].min() == min(y[kept]) and y[run].max() == max(y[kept])


def test_xlim_puts_the_intervals_on_the_visible_range():
    x = np.linspace(0.0, 4.0, 40_001)
    y = np.sin(40 * x)
    y[5_000] = 3.0  # x = 0.5, visible
    y[30_000] = -3.0  # x = 3.0, outside the visible range
    dx, dy = decimate_line(x, y, BUCKETS, xlim=(0.0, 1.5))
    assert dx[0] == 0.0 and dx[-1] >= 1.5 and dx[-2] < 1.5 + 1e-4  # one sample past the frame
    assert 3.0 in dy and -3.0 not in dy
    assert dx.size <= 4 * BUCKETS


def test_a_year_at_60_s_is_plotted_from_its_envelope(tmp_path):
    from fcp.run.artefacts import _plot

    x = np.arange(525_600) * 60.0
    y = np.column_stack([np.sin(x / 86400.0), np.cos(x / 3.15e7)])
    _plot({"id": "year", "title": "a year", "x": x, "y": y, "xlabel": "s", "ylabel": "km", "labels": ["a", "b"]},
          tmp_path / "year.png")
    assert (tmp_path / "year.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("n", [0, 1, 2])
def test_tiny_series(n):
    assert envelope_indices(np.arange(n, dtype=float), np.ones(n), BUCKETS).tolist() == list(range(n))
