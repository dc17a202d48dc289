"""Exact fast efficiency map (RO-MMT-TN-2180 §10.3.4) vs a loop of LPs: time ratios, same optimal costs.

Run: ``.venv/bin/python bench/bench_efficiency_map.py``.  For the representative Rosetta geometry
(procedures/rosetta/spacecraft.yaml) with 8 and 12 thrusters it times the full 1-deg map (64,800
LPs) with ``efficiency_map`` (best of 3), and the two baselines on a SAMPLE of directions,
EXTRAPOLATED to the 64,800 of the map: a loop of ``scipy.optimize.linprog(method="highs")`` and a
loop of fresh cvxpy problems solved with HiGHS. On every sampled direction it asserts that the
fast map's efficiency equals linprog's 1/cost to 1e-9 relative (0 where infeasible). Prints the
ratios and the issue's targets (>= 200x for 12 thrusters, >= 2000x for 8, vs the linprog loop).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fcp.algorithms import _thrusters_efficiency, _thrusters_lp  # noqa: E402
from fcp.algorithms import thrusters as thr  # noqa: E402

SAMPLE = 600          # directions timed for each baseline (then extrapolated)
TARGETS = {8: 2000.0, 12: 200.0}


def _config():
    data = yaml.safe_load((ROOT / "procedures" / "rosetta" / "spacecraft.yaml").read_text())["data"]
    t = data["thrusters"]
    thrust, pos, dirs = thr.select_thrusters("A" * 12, t["thrust"]["value"], t["thrust_pos"]["value"],
                                             t["thrust_dir"]["value"])
    return thr.configuration_matrix(thrust, pos, dirs, data["mass_properties"]["com_bol"]["value"])


def _linprog_loop(a, forces):
    from scipy.optimize import linprog
    out = np.zeros(forces.shape[1])
    for k in range(forces.shape[1]):
        res = linprog(np.ones(a.shape[1]), A_eq=a, b_eq=np.concatenate([forces[:, k], np.zeros(3)]),
                      bounds=(0, None), method="highs")
        out[k] = 1.0 / res.fun if res.status == 0 else 0.0
    return out


def _cvxpy_loop(a, forces):
    import cvxpy as cp
    out = np.zeros(forces.shape[1])
    with _thrusters_lp._quiet_stdout():
        for k in range(forces.shape[1]):
            x = cp.Variable(a.shape[1])
            p = cp.Problem(cp.Minimize(cp.sum(x)),
                           [a @ x == np.concatenate([forces[:, k], np.zeros(3)]), x >= 0])
            p.solve(solver="HIGHS")
            out[k] = 1.0 / p.value if p.status == "optimal" else 0.0
    return out


def main() -> int:
    full = _config()
    az, el = thr.grid_angles(1.0)
    n_map = az.size * el.size
    rng = np.random.default_rng(0)
    ok = True
    for n in (8, 12):
        a = full[:, :n]
        best = np.inf
        for _ in range(3):
            start = time.perf_counter()
            eff = thr.efficiency_map(a)
            best = min(best, time.perf_counter() - start)
        idx = rng.choice(n_map, SAMPLE, replace=False)
        i, j = np.unravel_index(idx, eff.shape)
        forces = _thrusters_efficiency._unit_directions(az[i], el[j])
        start = time.perf_counter()
        ref = _linprog_loop(a, forces)
        t_linprog = (time.perf_counter() - start) / SAMPLE * n_map
        start = time.perf_counter()
        _cvxpy_loop(a, forces[:, : SAMPLE // 4])
        t_cvxpy = (time.perf_counter() - start) / (SAMPLE // 4) * n_map
        rel = np.max(np.abs(eff[i, j] - ref) / np.maximum(ref, 1e-300))
        assert np.all((ref == 0) == (eff[i, j] == 0)) and rel < 1e-9, rel
        ratio = t_linprog / best
        ok &= ratio >= TARGETS[n]
        print(f"{n:2d} thrusters: fast map {best * 1e3:8.1f} ms ({best / n_map * 1e6:.2f} us/LP); "
              f"linprog loop {t_linprog:6.1f} s, cvxpy loop {t_cvxpy:6.1f} s (extrapolated from "
              f"{SAMPLE} and {SAMPLE // 4} directions); ratio vs linprog {ratio:8.0f}x "
              f"(target >= {TARGETS[n]:.0f}x), vs cvxpy {t_cvxpy / best:8.0f}x; max rel. diff {rel:.1e}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
