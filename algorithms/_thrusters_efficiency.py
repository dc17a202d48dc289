"""Thrust efficiency and vectored thrust (RO-MMT-TN-2180 §10.3, §10.4), part of :mod:`fcp.algorithms.thrusters`
(conventions there; import from there): the minimum commandable on-time ratio, the efficiency map
over azimuth and elevation with its refined optimum directions, and the thrust ratio vector of a
thrust direction.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Callable

import numpy as np

from fcp.algorithms._thrusters_lp import _BasisSet, _FEAS, _SINGULAR, _array, _config, solve_lp
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare


# --- §10.3 minimum on-time ratio, efficiency map ----------------------------------------------------

def inverted_efficiency(min_on_time: float, alpha: float, beta: float) -> float:
    """t_on such that t_on (t_on + alpha) / (t_on + beta) = min_on_time (RO-MMT-TN-2180 §9.2.4.3), s."""
    for name, v in (("min_on_time", min_on_time), ("alpha", alpha), ("beta", beta)):
        if not np.isfinite(v) or v < 0:
            raise AlgorithmInputError(f"{name}: expected a finite value >= 0 s, got {v}")
    delta = min_on_time - alpha
    return float((delta + np.sqrt(delta * delta + 4.0 * beta * min_on_time)) / 2.0)


@declare(
    summary="Minimum commandable on-time ratio (inverted cold efficiency model)",
    reference="seed 000 §10.3.4",
    inputs={"min_on_time": Port("s", (), "thruster minimum on-time"),
            "alpha": Port("s", (), "alpha_cold"), "beta": Port("s", (), "beta_cold"),
            "min_frc_ratio": Port("1", (), "force ratio (1 NM-WDP/SKM-EAH, 0.05 OCM)"),
            "ctrl_period": Port("s", (), "RCS_ORB.ctrl_period")},
    outputs={"ratio": Port("1", (), "min_on_ratio")},
)
def min_on_ratio(min_on_time: float, alpha: float, beta: float, min_frc_ratio: float,
                 ctrl_period: float) -> float:
    """Minimum commandable on-time ratio (RO-MMT-TN-2180 §10.3.4 / §10.4.4), closed form.

    Solves  u (u + alpha) / (u + beta) = min_on_time  for u = min_frc_ratio * ctrl_period * ratio.
    (§10.3.4 prints the model with a minus, "u - (u + alpha)/(u + beta)"; §10.4.4 and §9.2.4.3 give
    the product, which the closed form that follows it solves: the minus is a slip.)
    """
    if not np.isfinite(min_frc_ratio) or min_frc_ratio <= 0:
        raise AlgorithmInputError(f"min_frc_ratio: expected a value > 0, got {min_frc_ratio}")
    if not np.isfinite(ctrl_period) or ctrl_period <= 0:
        raise AlgorithmInputError(f"ctrl_period: expected a value > 0 s, got {ctrl_period}")
    return inverted_efficiency(min_on_time, alpha, beta) / (min_frc_ratio * ctrl_period)


def grid_angles(step_deg: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Azimuths step..360 deg and elevations -90+step..90 deg of the map (RO-MMT-TN-2180 §10.3.4)."""
    if not np.isfinite(step_deg) or step_deg <= 0:
        raise AlgorithmInputError(f"step_deg: expected a value > 0 deg, got {step_deg}")
    n_az, n_el = 360.0 / step_deg, 180.0 / step_deg
    if abs(n_az - round(n_az)) > 1e-9 or abs(n_el - round(n_el)) > 1e-9:
        raise AlgorithmInputError(
            f"step_deg: expected a divisor of 180 deg (1, 2, 5, 10...), got {step_deg}")
    az = step_deg * np.arange(1, int(round(n_az)) + 1)
    el = -90.0 + step_deg * np.arange(1, int(round(n_el)) + 1)
    return az, el


def _unit_directions(az_deg: np.ndarray, el_deg: np.ndarray) -> np.ndarray:
    az, el = np.radians(az_deg), np.radians(el_deg)
    return np.stack([np.cos(az) * np.cos(el), np.sin(az) * np.cos(el), np.sin(el)])


def _efficiency(basis: _BasisSet, forces: np.ndarray, min_ratio: float) -> np.ndarray:
    b = np.vstack([forces, np.zeros_like(forces)])
    x, cost, feasible, _ = basis.solve(b)
    eff = np.zeros(forces.shape[1])
    good = feasible & (cost > 0)
    if min_ratio > 0:
        ratio = x / np.maximum(x.max(axis=1, keepdims=True), 1e-300)
        # seed: not achievable when a non-zero ratio is below min_on_ratio
        good &= ~np.any((ratio > 1e-12) & (ratio < min_ratio), axis=1)
    eff[good] = 1.0 / cost[good]
    return eff


def efficiency_map(config, min_on_ratio: float = 0.0, step_deg: float = 1.0,
                   progress: Callable[[float, float], object] | None = None) -> np.ndarray:
    """Thrust efficiency map of RO-MMT-TN-2180 §10.3.4: eff[I, J] = 1 / sum(x) for the LP of the force
    (cos az cos el, sin az cos el, sin el) with zero torque, 0 where it is not achievable (LP
    infeasible, or a non-zero ratio below ``min_on_ratio``).

    ``config``: the 6 x n configuration matrix (n = 8 without the -Z thrusters, 12 with them).
    Shape (360/step, 180/step): index I for azimuth (I+1)*step deg, J for elevation
    -90 + (J+1)*step deg (the seed's eff(I, J+90) at 1 deg). Unit N (force per unit of summed
    ratio). Exact: the optimum over the dual-feasible bases (:class:`_BasisSet`), equal to HiGHS's.
    ``progress(done, total)`` is called per azimuth block (a terminal progress bar).
    """
    a = _config(config)
    if not np.isfinite(min_on_ratio) or not 0 <= min_on_ratio <= 1:
        raise AlgorithmInputError(f"min_on_ratio: expected a value in [0, 1], got {min_on_ratio}")
    if progress is not None and not callable(progress):
        raise AlgorithmInputError(f"progress: expected a callable(done, total) or None, got "
                                  f"{type(progress).__name__}")
    az, el = grid_angles(step_deg)
    basis = _BasisSet(a)
    eff = np.zeros((az.size, el.size))
    block = max(1, az.size // 20)
    for lo in range(0, az.size, block):
        hi = min(az.size, lo + block)
        aa, ee = np.meshgrid(az[lo:hi], el, indexing="ij")
        eff[lo:hi] = _efficiency(basis, _unit_directions(aa.ravel(), ee.ravel()),
                                 min_on_ratio).reshape(hi - lo, el.size)
        if progress is not None:
            progress(float(hi), float(az.size))
    return eff


@dataclass(frozen=True)
class OptimumDirection:
    azimuth: float       # deg
    elevation: float     # deg
    efficiency: float    # N
    direction: np.ndarray  # unit vector, S/C axes


def optimum_directions(config, min_on_ratio: float = 0.0, step_deg: float = 1.0,
                       eff: np.ndarray | None = None, resolution_deg: float = 1e-3,
                       progress=None, merge_deg: float = 10.0) -> tuple[OptimumDirection, ...]:
    """Local optimum thrust directions of the efficiency map, refined (RO-MMT-TN-2180 §10.3.4).

    Local maxima of the map (8 neighbours, periodic in azimuth, positive efficiency; plateaus and
    the pole keep one point), each refined by successively finer local grids (11 x 11 around the
    best point (a pattern search on the sphere, :func:`_refine`) down to ``resolution_deg``;
    directions within ``merge_deg`` (or 2 steps) of a better one are merged (a min_on_ratio
    makes the map ragged, with many nearby local maxima at the edges of the unachievable zones). Sorted by decreasing efficiency, then azimuth, elevation (deterministic).
    """
    a = _config(config)
    if eff is None:
        eff = efficiency_map(a, min_on_ratio, step_deg, progress=progress)
    az, el = grid_angles(step_deg)
    eff = np.asarray(eff, dtype=float)
    if eff.shape != (az.size, el.size):
        raise AlgorithmInputError(f"eff: expected shape {(az.size, el.size)} for step_deg={step_deg}, "
                                  f"got {eff.shape}")
    padded = np.pad(eff, ((1, 1), (0, 0)), mode="wrap")
    padded = np.pad(padded, ((0, 0), (1, 1)), mode="constant", constant_values=-np.inf)
    centre = padded[1:-1, 1:-1]
    is_max = centre > 0
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                is_max &= centre >= padded[1 + di:padded.shape[0] - 1 + di, 1 + dj:padded.shape[1] - 1 + dj]
    basis = _BasisSet(a)
    vertices = _vertex_directions(a)
    found: list[OptimumDirection] = []
    for i, j in sorted(zip(*np.nonzero(is_max)), key=lambda ij: (-eff[ij], ij)):
        start = _unit_directions(np.array(az[i]), np.array(el[j]))
        merge = max(merge_deg, 2 * step_deg)
        if any(np.degrees(np.arccos(np.clip(start @ f.direction, -1, 1))) < merge for f in found):
            continue        # next to a better optimum already refined: merged without refining
        direction, best = _refine(basis, start, float(eff[i, j]), float(step_deg), resolution_deg,
                                  min_on_ratio)
        # the exact local optima are vertices of the achievable-force polytope: snap to the best
        # vertex direction near the pattern-search result when it is better
        if vertices.shape[1]:
            near = vertices[:, vertices.T @ direction > np.cos(np.radians(step_deg))]
            if near.shape[1]:
                vals = _efficiency(basis, near, min_on_ratio)
                m = int(np.argmax(vals))
                if vals[m] > best:
                    best, direction = float(vals[m]), near[:, m]
        if any(np.degrees(np.arccos(np.clip(direction @ f.direction, -1, 1))) < merge for f in found):
            continue
        elevation = float(np.degrees(np.arcsin(np.clip(direction[2], -1.0, 1.0))))
        azimuth = (float(np.degrees(np.arctan2(direction[1], direction[0]))) % 360.0
                   if np.hypot(direction[0], direction[1]) > 1e-9 else 0.0)
        found.append(OptimumDirection(azimuth, elevation, best, direction))
    return tuple(sorted(found, key=lambda f: (-round(f.efficiency, 9), f.azimuth, f.elevation)))


def _vertex_directions(a: np.ndarray) -> np.ndarray:
    """Unit force directions of the vertices of {A_F x : A_T x = 0, x >= 0, sum x = 1}.

    Along u the efficiency is the distance from the origin to the boundary of that polytope (its
    radial function), whose local maxima are at vertices: these are the exact local optima. Vertices
    are basic feasible solutions of the 4 rows [A_T; 1] (C(12, 4) = 495 candidates at most)."""
    rows = np.vstack([a[3:], np.ones(a.shape[1])])
    r = np.linalg.matrix_rank(rows)
    rhs = np.array([0.0, 0.0, 0.0, 1.0])
    out = []
    u, s, _ = np.linalg.svd(rows, full_matrices=False)
    q = u[:, :r]
    reduced, rq = q.T @ rows, q.T @ rhs
    if np.linalg.norm(rhs - q @ rq) > 1e-9:
        return np.zeros((3, 0))
    for combo in itertools.combinations(range(a.shape[1]), r):
        m = reduced[:, combo]
        sv = np.linalg.svd(m, compute_uv=False)
        if sv[-1] <= _SINGULAR * sv[0]:
            continue
        xb = np.linalg.solve(m, rq)
        if np.all(xb >= -_FEAS):
            f = a[:3, list(combo)] @ np.maximum(xb, 0.0)
            if np.linalg.norm(f) > 0:
                out.append(f / np.linalg.norm(f))
    return np.array(out).T if out else np.zeros((3, 0))


def _refine(basis, u, best, step_deg, resolution_deg, min_ratio):
    """Pattern search on the sphere around u (tangent-plane offsets, so that the poles are no
    special case): 5 x 5 offsets of +-2 h, move to the best, halve h when the centre is best."""
    h = np.radians(step_deg) / 2.0
    k = np.arange(-2, 3)
    for _ in range(400):
        if h < np.radians(resolution_deg):
            break
        e1 = np.cross(u, [1.0, 0.0, 0.0] if abs(u[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        ta, tb = np.meshgrid(np.tan(k * h), np.tan(k * h), indexing="ij")
        cand = u[:, None] + e1[:, None] * ta.ravel() + e2[:, None] * tb.ravel()
        cand /= np.linalg.norm(cand, axis=0)
        vals = _efficiency(basis, cand, min_ratio)
        m = int(np.argmax(vals))
        if vals[m] > best * (1.0 + 1e-12):
            best, u = float(vals[m]), cand[:, m]
        else:
            h /= 2.0
    return u, best


# --- §10.4 thrust ratio vector ----------------------------------------------------------------

@dataclass(frozen=True)
class ThrustRatio:
    """Result of :func:`thrust_ratio_vector`; ``np.asarray(result)`` is the ratio vector."""
    ratios: np.ndarray           # (n,), max 1, after the forcing rule
    achievable: bool             # False: a ratio was in (0, min_on_ratio) and was forced
    forced: tuple[int, ...]      # 0-based indices of the forced ratios
    force: np.ndarray            # N, force of the (forced) ratio vector
    residual_torque: np.ndarray  # N.m, torque of the (forced) ratio vector (zero if achievable)
    efficiency: float            # N, |force . direction| / sum(ratios) before forcing
    warning: str | None

    def __array__(self, dtype=None, copy=None):
        return self.ratios if dtype is None else self.ratios.astype(dtype)


def thrust_ratio_vector(config, direction, min_on_ratio: float = 0.0) -> ThrustRatio:
    """Thrust ratio vector nom/red_frc_thr_ratio of RO-MMT-TN-2180 §10.4.4.

    LP min 1.x, A x = [direction; 0], x >= 0 (cvxpy + HiGHS), normalised to max(x) = 1. When a
    non-zero ratio is below ``min_on_ratio`` the direction is not achievable: the seed's forcing
    rule sets it to 0 or to min_on_ratio, whichever is closer, and the resulting force and
    (non-zero) residual torque are reported with a warning.
    """
    a = _config(config)
    d = _array("direction", direction, (3,))
    if np.linalg.norm(d) == 0:
        raise AlgorithmInputError("direction: expected a non-zero thrust direction, got [0, 0, 0]")
    d = d / np.linalg.norm(d)
    if not np.isfinite(min_on_ratio) or not 0 <= min_on_ratio <= 1:
        raise AlgorithmInputError(f"min_on_ratio: expected a value in [0, 1], got {min_on_ratio}")
    sol = solve_lp(a, np.concatenate([d, np.zeros(3)]))
    if not sol.feasible:
        raise AlgorithmInputError(
            f"direction: a thrust along {np.round(d, 6).tolist()} with zero torque is not achievable "
            f"with this thruster configuration ({a.shape[1]} thrusters; choose another direction or "
            f"allow the -Z thrusters)")
    x = sol.x / np.max(sol.x)
    efficiency = 1.0 / sol.cost
    small = np.flatnonzero((x > 1e-12) & (x < min_on_ratio))
    warning = None
    if small.size:
        x = x.copy()
        for i in small:
            x[i] = 0.0 if x[i] < min_on_ratio / 2.0 else min_on_ratio
        warning = (f"the thrust direction {np.round(d, 6).tolist()} is not achievable: ratios of "
                   f"thrusters {[int(i) + 1 for i in small]} were below min_on_ratio={min_on_ratio:.6g} "
                   f"and were forced to 0 or min_on_ratio; the residual torque is not zero")
    x[np.abs(x) <= 1e-15] = 0.0
    return ThrustRatio(x, small.size == 0, tuple(int(i) for i in small), a[:3] @ x, a[3:] @ x,
                       efficiency, warning)
