"""Benchmark: Chebyshev segmentation (RO-MMT-TN-2180 §5) against the as-written baseline, same run.

    .venv/bin/python bench/bench_chebyshev.py                   # one year at 60 s, both
    .venv/bin/python bench/bench_chebyshev.py --baseline-days 30   # baseline on 30 days only

Ephemerides: one year sampled every 60 s (525,600 x 6), synthetic, from two heliocentric
Keplerian ellipses (the S/C on a 1.2 au, e = 0.2 orbit passing 1.5e6 km from the Earth at day
180; the Earth on its 1 au, e = 0.0167 orbit): Earth->S/C = S/C - Earth, Sun->S/C = S/C, km.
Default thresholds (0.01 deg).  Guidance: a day of slews at 1 s (86,400 x 4), rotations about
changing axes with cycloidal rate ramps, default thresholds.

For each profile, ``algorithms.chebyshev.fit_segments`` and ``bench/chebyshev_baseline.py`` run on
the same arc; the script prints both times and their ratio (baseline / fast), and asserts that
the segments are identical: same boundaries, degrees and flags, and coefficients equal up to
float64 rounding of the least-squares solve (see ``compare``).  With
``--baseline-days`` the ratio is measured on that shorter arc and the fast implementation then
runs alone on the full year.  A progress bar is drawn on stderr when it is a terminal.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fcp.algorithms import chebyshev  # noqa: E402
from bench import chebyshev_baseline  # noqa: E402
from tests.synthetic_orbits import DAY_S, relative_positions  # noqa: E402

TARGET_RATIO = 20.0


# ---------------------------------------------------------------- synthetic profiles

def ephemerides_profile(days: float, dt_s: float = 60.0, t_ca_s: float = 180 * DAY_S):
    """(times, values (N, 6) km): Earth->S/C then Sun->S/C."""
    t = np.arange(int(round(days * DAY_S / dt_s))) * dt_s
    return t, relative_positions(t, t_ca_s)


def _qmul(p, q):
    p0, pv, q0, qv = p[..., :1], p[..., 1:], q[..., :1], q[..., 1:]
    return np.concatenate([p0 * q0 - np.sum(pv * qv, -1, keepdims=True),
                           p0 * qv + q0 * pv + np.cross(pv, qv)], -1)


def guidance_profile(hours: float, dt_s: float = 1.0, slew_s: float = 900.0, ramp_s: float = 120.0,
                     rate_rad_s: float = 2e-3, seed: int = 5):
    """(times, quaternions (N, 4)): back-to-back slews about random axes, each with cycloidal
    rate ramps (rate and acceleration continuous)."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(hours * 3600 / dt_s)) + 1) * dt_s
    q = np.empty((t.size, 4))
    attitude = np.array([1.0, 0.0, 0.0, 0.0])
    for start in np.arange(0.0, t[-1] + slew_s, slew_s):
        inside = (t >= start) & (t <= start + slew_s)
        s = t[inside] - start
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        up, down = s < ramp_s, s > slew_s - ramp_s
        angle = rate_rad_s * (ramp_s / 2 + (s - ramp_s))
        x = 2 * np.pi * s[up] / ramp_s
        angle[up] = rate_rad_s * (
            s[up] ** 2 / (2 * ramp_s) + ramp_s / (4 * np.pi**2) * (np.cos(x) - 1))
        r = slew_s - s[down]
        x = 2 * np.pi * r / ramp_s
        angle[down] = rate_rad_s * (slew_s - ramp_s) - rate_rad_s * (
            r**2 / (2 * ramp_s) + ramp_s / (4 * np.pi**2) * (np.cos(x) - 1))
        step = np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], 1)
        q[inside] = _qmul(np.broadcast_to(attitude, step.shape), step)
        total = rate_rad_s * (slew_s - ramp_s)
        attitude = _qmul(attitude, np.concatenate([[np.cos(total / 2)], np.sin(total / 2) * axis]))
    return t, q / np.linalg.norm(q, axis=1, keepdims=True)


# ---------------------------------------------------------------- running and comparing

class ProgressBar:
    """``callable(done_seconds, total_seconds)`` drawing ``label [#####.....]  45%`` on stderr."""

    def __init__(self, label: str):
        self.label = label
        self.enabled = sys.stderr.isatty()
        self.last = -1

    def __call__(self, done: float, total: float) -> None:
        if not self.enabled:
            return
        percent = int(100 * done / total) if total > 0 else 100
        if percent == self.last:
            return
        self.last = percent
        bar = "#" * (percent // 4) + "." * (25 - percent // 4)
        sys.stderr.write(f"\r  {self.label:<34} [{bar}] {percent:3d}%")
        if percent >= 100:
            sys.stderr.write("\r" + " " * 72 + "\r")
        sys.stderr.flush()


def timed(label: str, function, *args, **kwargs):
    bar = ProgressBar(label)
    start = time.perf_counter()
    result = function(*args, progress=bar, **kwargs)
    elapsed = time.perf_counter() - start
    bar(1.0, 1.0)
    return result, elapsed


def ulps_1750(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a - b| in units of the 1750A mantissa step (2^(E - 23) for |x| = m 2^E, m in [0.5, 1))
    of the larger of the two."""
    _, exponent = np.frexp(np.maximum(np.abs(a), np.abs(b)))
    return np.abs(a - b) / np.ldexp(1.0, exponent - 23)


def compare(fast, baseline) -> str:
    """Assert identical segments; returns a summary.

    Boundaries, degrees and flags must be equal.  Coefficients are equal except for float64
    rounding: the two implementations solve the same least squares with different operations
    (cached Cholesky factor and chunked sums against INV(H^T H) H^T), which differ by ~1e-16 of
    the component's largest coefficient; where the exact value lies that close to a 1750A
    truncation step the floor of fvalue1750 lands on either side, and a small coefficient's step
    is itself far below 1e-16 of the largest one.  Asserted: each coefficient differs by at most
    one 1750A step or 1e-14 of its component's largest coefficient.
    """
    assert len(fast) == len(baseline), f"{len(fast)} fast segments, {len(baseline)} baseline"
    differ = total = 0
    worst = 0.0
    for i, (f, b) in enumerate(zip(fast, baseline)):
        assert (f.start, f.end, f.degree) == (b["start"], b["end"], b["degree"]), \
            f"segment {i}: fast {(f.start, f.end, f.degree)}, " \
            f"baseline {(b['start'], b['end'], b['degree'])}"
        assert f.accel_flag == b["accel_flag"], f"segment {i}: accel_flag differs"
        c_fast, c_base = f.coefficients, b["coefficients"]
        scale = np.abs(c_base).max(axis=1, keepdims=True)
        relative = np.abs(c_fast - c_base) / scale
        ok = (ulps_1750(c_fast, c_base) <= 1.0) | (relative <= 1e-14)
        assert ok.all(), f"segment {i}: coefficients differ by {relative.max():.2e} of their scale"
        differ += int(np.count_nonzero(c_fast != c_base))
        total += c_fast.size
        worst = max(worst, float(relative.max()))
    degrees = [s.degree for s in fast]
    summary = (f"{len(fast)} segments, degrees {min(degrees)}..{max(degrees)}: identical "
               "boundaries, degrees and flags; ")
    if differ == 0:
        return summary + f"all {total} coefficients bit-identical"
    return summary + (f"{total - differ} of {total} coefficients bit-identical, the others within "
                      f"{worst:.1e} of their component's largest (float64 rounding)")


def run_pair(name: str, times, values, kind: str) -> float:
    size = f"{times.size:,} x {values.shape[1]}"
    fast, t_fast = timed(f"{name} fast", chebyshev.fit_segments, times, values, kind)
    base, t_base = timed(f"{name} baseline", chebyshev_baseline.fit_segments, times, values, kind)
    print(f"{name} ({size}): baseline {t_base:.2f} s, fast {t_fast:.3f} s, "
          f"ratio {t_base / t_fast:.1f}x")
    print(f"  {compare(fast, base)}")
    return t_base / t_fast


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--days", type=float, default=365.0, help="ephemerides arc (days)")
    parser.add_argument("--baseline-days", type=float, default=None,
                        help="run the baseline on this shorter arc (default: the whole arc)")
    parser.add_argument("--guidance-hours", type=float, default=24.0,
                        help="guidance profile length (hours, 0 to skip)")
    args = parser.parse_args(argv)

    times, values = ephemerides_profile(args.days)
    ratios = []
    if args.baseline_days is None:
        ratios.append(run_pair(f"ephemerides {args.days:g} days at 60 s", times, values,
                               "ephemeris"))
    else:
        short = int(round(args.baseline_days * DAY_S / 60.0))
        ratios.append(run_pair(f"ephemerides {args.baseline_days:g} days at 60 s", times[:short],
                               values[:short], "ephemeris"))
        segments, elapsed = timed("ephemerides fast, whole arc", chebyshev.fit_segments, times,
                                  values, "ephemeris")
        print(f"ephemerides {args.days:g} days at 60 s ({times.size:,} x 6): fast alone "
              f"{elapsed:.3f} s, {len(segments)} segments")
    if args.guidance_hours > 0:
        t_g, q_g = guidance_profile(args.guidance_hours)
        ratios.append(run_pair(f"guidance {args.guidance_hours:g} h at 1 s", t_g, q_g, "guidance"))
    verdict = "met" if min(ratios) >= TARGET_RATIO else "NOT met"
    print(f"target >= {TARGET_RATIO:g}x: {verdict} (lowest ratio {min(ratios):.1f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
