"""Vectorised slew-time search vs the per-sample loop of the seed: time ratio, same results.

Run: ``.venv/bin/python bench/bench_slew.py``.  Prints baseline_time / vectorised_time (best of
several runs each) for GSP and FPAP slews of 120 deg about an oblique axis, with the typical
H_Wmax and a lower one, after asserting that both give the same t_S, t_on and tables to 1e-9.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from fcp.algorithms.quaternion import canonical, from_axis_angle, qmul  # noqa: E402
from fcp.algorithms.slew import minimum_slew_time, slew_profile  # noqa: E402
from slew_baseline import slew_profile_loop_baseline  # noqa: E402

# Deployed S/C inertia estimated in flight, RO-MMT-TN-2180 §13.4.2 (kg.m^2).
SC_INERTIA = np.array([[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]])
SC_TO_WHEEL = np.array([[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]])   # RO-MMT-TN-2180 §14.3.1
WHEEL_INERTIA = 0.108          # kg.m^2, REPRESENTATIVE (68 N.m.s class wheel at 6000 rpm), not in the seed
H_RW_INIT = np.array([8.74, 11.02, 11.41])                               # N.m.s, RO-MMT-TN-2180 §14.5.1
H_W_MAX, T_W_MAX = 30.0, 0.1   # N.m.s, N.m: RO-MMT-TN-2180 §4.2.2.5 typical values with margins
AXIS = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)   # representative oblique Euler axis
ANGLE = np.radians(120.0)
Q_INITIAL = canonical(from_axis_angle(np.array([0.0, 0.6, 0.8]), 0.7))   # representative
Q_FINAL = qmul(Q_INITIAL, from_axis_angle(AXIS, ANGLE))


def _best_of(function, repeats):
    best, result = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


CASES = (   # name, t_R (s), H_Wmax (N.m.s): the second pair is strongly wheel-limited
    ("GSP", 0.0, H_W_MAX), ("FPAP", 15.0, H_W_MAX),
    ("GSP, H_Wmax 20", 0.0, 20.0), ("FPAP, H_Wmax 20", 15.0, 20.0),
)


def main() -> int:
    for name, t_ramp, h_w_max in CASES:
        args = (Q_INITIAL, Q_FINAL, SC_INERTIA, WHEEL_INERTIA, SC_TO_WHEEL, h_w_max,
                H_RW_INIT / WHEEL_INERTIA, T_W_MAX)
        kwargs = dict(t_ramp=t_ramp, dt_s=1.0, dt=1.0)
        t_vec, fast = _best_of(lambda: slew_profile(*args, **kwargs), 20)
        t_loop, slow = _best_of(lambda: slew_profile_loop_baseline(*args, **kwargs), 3)
        assert abs(fast.t_slew - slow.t_slew) <= 1e-9 * fast.t_slew, (fast.t_slew, slow.t_slew)
        assert abs(fast.t_on - slow.t_on) <= 1e-9 * fast.t_on, (fast.t_on, slow.t_on)
        for table in ("times", "quaternions", "angles", "rates", "accelerations"):
            np.testing.assert_allclose(getattr(fast, table), getattr(slow, table), rtol=0, atol=1e-9)
        np.testing.assert_allclose(fast.wheel_rates, slow.wheel_rates, rtol=1e-9, atol=1e-9)
        steps = round((fast.t_slew - minimum_slew_time(t_ramp, fast.euler_angle, fast.alpha)) / 1.0)
        print(f"{name}: t_S = {fast.t_slew:.3f} s ({steps} dt_S steps), t_on = {fast.t_on:.3f} s, "
              f"{len(fast.times)} samples; "
              f"baseline {t_loop * 1e3:.1f} ms, vectorised {t_vec * 1e3:.1f} ms, "
              f"ratio baseline/vectorised = {t_loop / t_vec:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
