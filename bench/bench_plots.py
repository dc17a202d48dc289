"""Plots of long series: the min/max envelope per pixel column vs plotting every sample.

Run: ``.venv/bin/python bench/bench_plots.py``.  Renders, with the run folder's own plot function
(fcp.run.artefacts._plot, Agg, PNG), a year at 60 s (525,600 samples) as one line and as the
six lines of the FCP-AC0172 distances plot, once from the envelope (what fcp does) and once from
the raw series (the baseline), best of a few runs each, after checking that the envelope keeps
the extremes of every line.  Goal: the year plots in well under a second.
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import fcp.tm.decimation as decimation  # noqa: E402
from fcp.run.artefacts import _plot  # noqa: E402

YEAR_AT_60_S = 525_600


def best_of(function, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> int:
    rng = np.random.default_rng(0)
    x = np.arange(YEAR_AT_60_S) * 60.0
    one = np.cumsum(rng.normal(size=x.size))
    six = np.column_stack([1.5e8 * np.sin(2 * np.pi * x / 3.156e7 + k) + 1e4 * rng.normal(size=x.size) for k in range(6)])
    for column in six.T:
        dx, dy = decimation.decimate_line(x, column)
        assert dy.min() == column.min() and dy.max() == column.max()
    identity = lambda x, y, buckets=None, xlim=None: (x, y)  # noqa: E731 - the baseline draws every sample
    envelope = decimation.decimate_line
    with tempfile.TemporaryDirectory(prefix="fcp-bench-plots-") as folder:
        out = Path(folder) / "plot.png"
        for name, y in (("1 line ", one), ("6 lines", six)):
            plot = {"id": "p", "title": "a year at 60 s", "x": x, "y": y, "xlabel": "s", "ylabel": "km",
                    "labels": [f"[{k}]" for k in range(6)] if y.ndim == 2 else None}
            _plot(plot, out)  # matplotlib's first figure (fonts, caches) is not what is measured
            decimation.decimate_line = envelope
            t_env = best_of(lambda: _plot(plot, out), 5)
            decimation.decimate_line = identity
            t_raw = best_of(lambda: _plot(plot, out), 2)
            decimation.decimate_line = envelope
            print(f"a year at 60 s, {name}: envelope {t_env:6.3f} s   every sample {t_raw:6.3f} s   "
                  f"ratio raw/envelope {t_raw / t_env:5.1f}  (goal: envelope well under 1 s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
