"""Rosetta RCS thrusters: configuration matrices, RCS_ORB parameters and vectored-thrust ΔV
(seed 000 chapters 9 and 10).

Conventions: spacecraft geometrical (mechanical) frame, SI units (N, m, N.m, s). A configuration
matrix ``A`` is 6 x n: rows 0-2 the force of each thruster at full thrust, rows 3-5 its torque
about the centre of mass (seed 000 §9.2.4.1). A thruster *ratio* vector x (on-time ratios, x >= 0)
produces the force ``A[:3] @ x`` and the torque ``A[3:] @ x``.

The seed's "Simplex (f, A, b, LB)" is the linear program  min 1.x  s.t.  A x = b, x >= 0.  Every
table uplinked comes from :func:`solve_lp`: the LP is declared with cvxpy and solved with HiGHS
(simplex, exact to the solver's tolerances), and the solution returned is then the *basic*
solution of the lexicographically first optimal basis, computed from that basis's equations:
degenerate optima (several optimal vertices) give the same table on every run and every machine,
and ``A x = b`` holds to rounding. The efficiency map (64,800 LPs) uses the same bases with LP
duality (:class:`_BasisSet`), exact and a few microseconds per direction.
"""
from __future__ import annotations

import contextlib
import itertools
import os
import sys
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .errors import AlgorithmInputError

N_PODS = 12
N_TILTED = 8
_BRANCHES = ("A", "B", "0")
# Relative tolerances of the exact LP core: a basis is singular below _SINGULAR (smallest over
# largest singular value), a basic solution is feasible when x >= -_FEAS * scale, a dual solution
# is feasible when A^T y <= 1 + _FEAS.
_SINGULAR = 1e-10
_FEAS = 1e-9


# --- §9.2.4.1 thruster selection and configuration matrices -------------------------------------

def _used_thr(used_thr, name: str = "used_thr") -> tuple[str, ...]:
    values = tuple(str(v).strip().upper() for v in (used_thr if not isinstance(used_thr, str)
                                                    else list(used_thr)))
    if len(values) != N_PODS or any(v not in _BRANCHES for v in values):
        raise AlgorithmInputError(
            f"{name}: expected {N_PODS} elements each 'A', 'B' or '0' (one a pod, seed 000 "
            f"§9.2.2), got {list(used_thr)!r}")
    return values


def select_thrusters(used_thr, thrust, thrust_pos, thrust_dir):
    """Thrust, positions and directions of the 12 pods of one configuration (seed 000 §9.2.4.1).

    ``used_thr``: 12 values 'A', 'B' or '0' (or a 12-character string such as "AAABBB0AAAAA");
    ``thrust`` (24,) N, ``thrust_pos`` (24, 3) m, ``thrust_dir`` (24, 3): A branch first, then B.
    Returns (thrust (12,), positions (12, 3), directions (12, 3)), zero for an empty pod.
    """
    used = _used_thr(used_thr)
    thrust = _array(thrust, (2 * N_PODS,), "thrust")
    pos = _array(thrust_pos, (2 * N_PODS, 3), "thrust_pos")
    dirs = _array(thrust_dir, (2 * N_PODS, 3), "thrust_dir")
    out_t, out_p, out_d = np.zeros(N_PODS), np.zeros((N_PODS, 3)), np.zeros((N_PODS, 3))
    for i, branch in enumerate(used):
        if branch == "0":
            continue
        j = i if branch == "A" else N_PODS + i
        out_t[i], out_p[i], out_d[i] = thrust[j], pos[j], dirs[j]
    return out_t, out_p, out_d


def numb_thr(used_thr) -> int:
    """Number of tilted thrusters (pods 1-8) in a configuration, nom/red_numb_thr (§9.2.4.3)."""
    return sum(1 for v in _used_thr(used_thr)[:N_TILTED] if v != "0")


def configuration_matrix(thrust, positions, directions, com) -> np.ndarray:
    """6 x n configuration matrix A_config of seed 000 §9.2.4.1.

    ``thrust`` (n,) N; ``positions`` (n, 3) m and ``directions`` (n, 3) direction cosines of the
    force on the spacecraft, in the spacecraft geometrical frame; ``com`` (3,) m the centre of mass
    in the same frame. Column i is [d_i T_i ; (p_i - com) x (d_i T_i)]. A thruster with zero thrust
    (an empty pod) gives a zero column.
    """
    thrust = np.asarray(thrust, dtype=float)
    if thrust.ndim != 1:
        raise AlgorithmInputError(f"thrust: expected shape (n,), got {thrust.shape}")
    n = thrust.shape[0]
    positions = _array(positions, (n, 3), "positions")
    directions = _array(directions, (n, 3), "directions")
    com = _array(com, (3,), "com")
    if np.any(thrust < 0):
        raise AlgorithmInputError(f"thrust: expected values >= 0 N, got {thrust.tolist()}")
    norms = np.linalg.norm(directions, axis=1)
    used = thrust > 0
    if np.any(np.abs(norms[used] - 1.0) > 1e-6):
        bad = [int(i) + 1 for i in np.flatnonzero(used & (np.abs(norms - 1.0) > 1e-6))]
        raise AlgorithmInputError(
            f"directions: expected unit vectors (direction cosines), thrusters {bad} have norms "
            f"{[round(float(norms[i - 1]), 6) for i in bad]} (normalise them)")
    force = directions * thrust[:, None]
    torque = np.cross(positions - com, force)
    return np.vstack([force.T, torque.T])


def _array(value, shape, name):
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise AlgorithmInputError(f"{name}: expected numbers of shape {shape}, got {value!r}") from None
    if a.shape != tuple(shape):
        raise AlgorithmInputError(f"{name}: expected shape {tuple(shape)}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise AlgorithmInputError(f"{name}: expected finite values, got {a.tolist()}")
    return a


def _config(config, name="config") -> np.ndarray:
    a = np.asarray(config, dtype=float)
    if a.ndim != 2 or a.shape[0] != 6 or a.shape[1] < 1:
        raise AlgorithmInputError(
            f"{name}: expected a 6 x n configuration matrix (configuration_matrix), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise AlgorithmInputError(f"{name}: expected finite values")
    return a


# --- exact LP core --------------------------------------------------------------------------------

class _BasisSet:
    """The dual-feasible bases of  min 1.x, A x = b, x >= 0  for a small A (m x n).

    A is first reduced to its row space (Q^T A with Q an orthonormal basis of range(A), r = rank);
    b must lie in range(A). A basis is r columns with a nonsingular r x r submatrix B; it is dual
    feasible when y = B^-T 1 satisfies (Q^T A)^T y <= 1. LP duality: for every b for which the LP is
    feasible there is a basis both primal (B^-1 b >= 0) and dual feasible, and every such basis is
    optimal. Taking the first one in lexicographic order of the column indices resolves degenerate
    optima deterministically. Bases are enumerated once (C(12, 6) = 924 at most here).
    """

    def __init__(self, a: np.ndarray):
        self.a = a
        m, n = a.shape
        u, s, _ = np.linalg.svd(a, full_matrices=False)
        scale = s[0] if s.size and s[0] > 0 else 0.0
        r = int(np.sum(s > _SINGULAR * scale)) if scale > 0 else 0
        self.rank, self.q = r, u[:, :r]
        self.scale = scale
        if r == 0:
            self.combos = np.zeros((0, 0), dtype=int)
            self.inverses = np.zeros((0, 0, 0))
            return
        reduced = self.q.T @ a                                        # r x n
        combos = np.array(list(itertools.combinations(range(n), r)), dtype=int)
        mats = np.transpose(reduced[:, combos], (1, 0, 2))           # C x r x r
        sv = np.linalg.svd(mats, compute_uv=False)
        ok = sv[:, -1] > _SINGULAR * np.maximum(sv[:, 0], 1e-300)
        combos, mats = combos[ok], mats[ok]
        inverses = np.linalg.inv(mats)
        y = np.einsum("cji,j->ci", inverses, np.ones(r))              # B^-T 1
        dual_ok = np.all(y @ reduced <= 1.0 + _FEAS, axis=1)
        self.combos, self.inverses = combos[dual_ok], inverses[dual_ok]

    def solve(self, b: np.ndarray):
        """Batched solve, b (m, N): returns (x (N, n), cost (N,), feasible (N,), basis index (N,))."""
        n = self.a.shape[1]
        nb = b.shape[1]
        x = np.zeros((nb, n))
        cost = np.zeros(nb)
        feasible = np.zeros(nb, dtype=bool)
        index = np.full(nb, -1)
        if self.rank == 0 or len(self.combos) == 0:
            feasible[:] = np.all(np.abs(b) <= 1e-12, axis=0) if self.rank == 0 else False
            return x, cost, feasible, index
        bq = self.q.T @ b                                             # r x N
        in_range = np.linalg.norm(b - self.q @ bq, axis=0) <= 1e-9 * np.maximum(
            np.linalg.norm(b, axis=0), 1e-300)
        # chunked over directions to bound memory (K x r x chunk)
        chunk = max(1, 200_000 // max(1, len(self.combos) * self.rank))
        for lo in range(0, nb, chunk):
            hi = min(nb, lo + chunk)
            xb = np.einsum("kij,jn->kni", self.inverses, bq[:, lo:hi])  # K x N x r
            mag = np.max(np.abs(xb), axis=2, keepdims=True)
            ok = np.all(xb >= -_FEAS * np.maximum(mag, 1e-300), axis=2)  # K x N
            has = ok.any(axis=0)
            first = np.argmax(ok, axis=0)
            sel = xb[first, np.arange(hi - lo)]                        # N x r
            sel = np.where(has[:, None], np.maximum(sel, 0.0), 0.0)
            rows = np.arange(lo, hi)
            x[rows[:, None], self.combos[first]] = sel
            feasible[lo:hi] = has & in_range[lo:hi]
            index[lo:hi] = np.where(feasible[lo:hi], first, -1)
        x[~feasible] = 0.0
        cost = np.where(feasible, x.sum(axis=1), 0.0)
        return x, cost, feasible, index


@contextlib.contextmanager
def _quiet_stdout():
    """HiGHS prints its banner on the C stdout when cvxpy creates its first solver instance (no
    option silences it): keep it off fcp's terminal output."""
    sys.stdout.flush()
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        yield
        return
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


@dataclass(frozen=True)
class LpSolution:
    """min 1.x s.t. A x = b, x >= 0: ``x`` the deterministic optimal basic solution (None when
    infeasible), ``cost`` = sum(x), ``highs_cost`` HiGHS's optimum (through cvxpy)."""
    x: np.ndarray | None
    cost: float
    highs_cost: float | None
    feasible: bool


def solve_lp(a, b) -> LpSolution:
    """The seed's Simplex(f = 1, A, b, LB = 0): declared with cvxpy, solved with HiGHS, returned as
    the lexicographically first optimal basic solution (see the module docstring)."""
    import cvxpy as cp

    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float).reshape(-1)
    x = cp.Variable(a.shape[1])
    problem = cp.Problem(cp.Minimize(cp.sum(x)), [a @ x == b, x >= 0])
    with _quiet_stdout():
        problem.solve(solver="HIGHS")
    if problem.status not in ("optimal", "optimal_inaccurate"):
        return LpSolution(None, 0.0, None, False)
    highs_cost = float(problem.value)
    basis = _BasisSet(a)
    xs, cost, feasible, _ = basis.solve(b[:, None])
    if not feasible[0] or abs(cost[0] - highs_cost) > 1e-6 * max(abs(highs_cost), 1e-300):
        # HiGHS and the basis enumeration disagree: should not happen; keep HiGHS's solution,
        # which is the seed's algorithm, rather than inventing one.
        xh = np.maximum(np.asarray(x.value, dtype=float), 0.0)
        return LpSolution(xh, float(xh.sum()), highs_cost, True)
    return LpSolution(xs[0], float(cost[0]), highs_cost, True)


# --- §10.3 minimum on-time ratio, efficiency map ----------------------------------------------------

def inverted_efficiency(min_on_time: float, alpha: float, beta: float) -> float:
    """t_on such that t_on (t_on + alpha) / (t_on + beta) = min_on_time (seed 000 §9.2.4.3), s."""
    for name, v in (("min_on_time", min_on_time), ("alpha", alpha), ("beta", beta)):
        if not np.isfinite(v) or v < 0:
            raise AlgorithmInputError(f"{name}: expected a finite value >= 0 s, got {v}")
    delta = min_on_time - alpha
    return float((delta + np.sqrt(delta * delta + 4.0 * beta * min_on_time)) / 2.0)


def min_on_ratio(min_on_time: float, alpha: float, beta: float, min_frc_ratio: float,
                 ctrl_period: float) -> float:
    """Minimum commandable on-time ratio (seed 000 §10.3.4 / §10.4.4), closed form.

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
    """Azimuths step..360 deg and elevations -90+step..90 deg of the map (seed 000 §10.3.4)."""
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
    """Thrust efficiency map of seed 000 §10.3.4: eff[I, J] = 1 / sum(x) for the LP of the force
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
    """Local optimum thrust directions of the efficiency map, refined (seed 000 §10.3.4).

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
    """Thrust ratio vector nom/red_frc_thr_ratio of seed 000 §10.4.4.

    LP min 1.x, A x = [direction; 0], x >= 0 (cvxpy + HiGHS), normalised to max(x) = 1. When a
    non-zero ratio is below ``min_on_ratio`` the direction is not achievable: the seed's forcing
    rule sets it to 0 or to min_on_ratio, whichever is closer, and the resulting force and
    (non-zero) residual torque are reported with a warning.
    """
    a = _config(config)
    d = _array(direction, (3,), "direction")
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


# --- §9.2.4.2 burn parameters, §9.2.4.3 configuration-change parameters, §10.2 --------------------

_AXES = ("X", "Y", "Z")


def _null_projection(a: np.ndarray, ones: np.ndarray) -> np.ndarray:
    """NU NU^T 1 with NU an orthonormal basis of null(a) (Matlab's null): the steepest descent of
    sum(x) that keeps a x unchanged (orthogonal to the rows of a)."""
    _, s, vt = np.linalg.svd(a, full_matrices=True)
    tol = max(a.shape) * np.finfo(float).eps * (s[0] if s.size else 0.0)
    rank = int(np.sum(s > tol))
    nu = vt[rank:].T
    out = nu @ (nu.T @ ones)
    out[np.abs(out) < 1e-15] = 0.0
    return out


def _table_lp(a, b, what):
    sol = solve_lp(a, b)
    if not sol.feasible or sol.cost <= 0:
        return None
    x = sol.x / np.max(sol.x)
    # a basic variable of a degenerate vertex is 0, computed through B^-1 b as rounding noise
    # (up to ~6e-16 here, other values with other BLAS kernels): ratios 2^-40 of the largest are 0
    return np.where(x <= 2.0**-40, 0.0, x)


def _compress(rows: np.ndarray, used: tuple[str, ...]) -> np.ndarray:
    """Move the empty pods' rows to the end (zeros), as the on-board optimisation expects
    (seed 000 §9.2.4.3). The seed's loop writes ``act_table(j, :) = temp_table(j, :)``: copying row
    j instead of row i would drop the rows after an empty pod; row i is meant (slip corrected)."""
    out = np.zeros_like(rows)
    j = 0
    for i in range(rows.shape[0]):
        if used[i] != "0":
            out[j] = rows[i]
            j += 1
    return out


def burn_parameters(config) -> dict:
    """RCS_ORB parameters for burns (seed 000 §9.2.4.2) of one configuration (6 x 12 A_config).

    Returns aburn (2 x 4, N.m: X/Y torque of the three other -Z thrusters, the seed's
    A(4:5, 9:12) M with M = ones - I), burn_act_table_xy (4 x 4, columns -X, +X, -Y, +Y: the order
    of the seed's M and of its max-torque extraction; §9.2.3 lists -X, -Y, +X, +Y), the burn row of
    the max torques for X, Y (N.m), and optim_2nd_mat (3 x 4, null-space steepest descent of the
    reduced configurations without -Z thruster i).
    """
    a = _config(config)
    if a.shape[1] != N_PODS:
        raise AlgorithmInputError(f"config: expected the 6 x 12 matrix of a configuration, got {a.shape}")
    empty = [9 + k for k in range(4) if not np.any(a[:, 8 + k])]
    if empty:
        raise AlgorithmInputError(
            f"config: the burn parameters need the four -Z thrusters 9-12 (seed 000 §9.2.4.2), pods "
            f"{empty} are empty (assign them A or B)")
    m_off = np.ones((4, 4)) - np.eye(4)
    aburn = a[3:5, 8:12] @ m_off
    targets = np.array([[-1.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0]])
    table = np.zeros((4, 4))
    for i, name in enumerate(("-X", "+X", "-Y", "+Y")):
        x = _table_lp(aburn, targets[:, i], name)
        if x is None:
            raise AlgorithmInputError(
                f"config: the -Z thrusters cannot give a {name} torque in off-modulation (burn LP "
                f"infeasible, seed 000 §9.2.4.2): check the thruster geometry and the CoM")
        table[:, i] = x
    torques = aburn @ table
    optim = np.zeros((3, 4))
    for i in range(4):
        keep = [k for k in range(4) if k != i]
        optim[:, i] = _null_projection(aburn[:, keep], np.ones(3))
    return {"aburn": aburn, "burn_act_table_xy": table,
            "max_neg_trq_burn_xy": np.array([torques[0, 0], torques[1, 2]]),
            "max_pos_trq_burn_xy": np.array([torques[0, 1], torques[1, 3]]),
            "optim_2nd_mat": optim}


def configuration_parameters(config, used_thr, t_on_cold: float, t_on_hot: float,
                             burn_z_thrusters=(3, 4, 5, 6)) -> dict:
    """RCS_ORB parameters at a thruster configuration change (seed 000 §9.2.4.3), one configuration.

    ``config`` the 6 x 12 A_config, ``used_thr`` its nom/red_used_thr, ``t_on_cold/hot`` the
    inverted efficiency models (:func:`inverted_efficiency`), s. Returns numb_thr, thr_frc_conf_mat
    and thr_trq_conf_mat (3 x 12), optim_1st_vect (8), act_table (8 x 6, columns -X, -Y, -Z, +X,
    +Y, +Z; the full LP, or the torque-only LP when thrusters are missing: ``act_table_torque_only``
    says which), max_neg/pos_trq (2 x 3, N.m; row 2 X/Y from :func:`burn_parameters`, Z from
    burn_act_table_z), burn_act_table_z (8 x 2, -Z then +Z; zero with ``burn_z_thrusters=()``), min_neg/pos_imp (2 x 3, N.m.s; cold
    then hot), and the burn parameters. Empty pods are moved to the end of the ratio tables.
    A configuration that cannot give a torque about an axis is an error naming the axis and sign.
    """
    a = _config(config)
    used = _used_thr(used_thr)
    if a.shape[1] != N_PODS:
        raise AlgorithmInputError(f"config: expected the 6 x 12 matrix of a configuration, got {a.shape}")
    tilted = a[:, :N_TILTED]
    descent = _null_projection(tilted, np.ones(N_TILTED))
    targets = np.zeros((6, 6))
    targets[3:, :3] = -np.eye(3)
    targets[3:, 3:] = np.eye(3)
    temp = np.zeros((N_TILTED, 6))
    torque_only = []
    for i in range(6):
        name = ("-" if i < 3 else "+") + _AXES[i % 3]
        x = _table_lp(tilted, targets[:, i], name)
        if x is None:
            x = _table_lp(tilted[3:], targets[3:, i], name)
            torque_only.append(name)
        if x is None:
            raise AlgorithmInputError(
                f"used_thr: the configuration {''.join(used)} cannot give a {name} torque with its "
                f"tilted thrusters (no solution even with torque constraints only, seed 000 "
                f"§9.2.4.3): keep at least one quadruplet 1/2/3/4, 3/4/5/6, 5/6/7/8, 1/2/7/8, "
                f"1/3/6/8 or 2/4/5/7")
        temp[:, i] = x
    m = tilted[3:] @ temp
    max_neg = np.zeros((2, 3))
    max_pos = np.zeros((2, 3))
    max_neg[0] = np.diag(m[:, :3])
    max_pos[0] = np.diag(m[:, 3:])
    burn = burn_parameters(a)
    max_neg[1, :2] = burn["max_neg_trq_burn_xy"]
    max_pos[1, :2] = burn["max_pos_trq_burn_xy"]
    zs = [int(k) - 1 for k in burn_z_thrusters]
    missing = [k + 1 for k in zs if used[k] == "0"]
    if missing:
        raise AlgorithmInputError(
            f"burn_z_thrusters: the burn Z-torque table uses tilted thrusters {list(burn_z_thrusters)}, "
            f"pods {missing} are empty: the seed (§9.2.4.3) leaves this case to a system-level choice "
            f"(a subset of 3/4/5/6, or 1/2/7/8): pass burn_z_thrusters accordingly")
    temp_z = np.zeros((N_TILTED, 2))
    rows = a[[0, 1, 5]][:, zs] if zs else np.zeros((3, 0))   # X/Y forces and Z torque (the seed's comment says "X/Y torques":
    # its code A([1:2 6], 3:6) and its text, "transverse forces remain null", say forces)
    for i, sign in enumerate((-1.0, 1.0) if zs else ()):   # () : no Z table (system decision)
        x = _table_lp(rows, np.array([0.0, 0.0, sign]), "Z")
        if x is None:
            raise AlgorithmInputError(
                f"burn_z_thrusters: thrusters {list(burn_z_thrusters)} cannot give a "
                f"{'-+'[i]}Z torque with zero transverse force (seed 000 §9.2.4.3)")
        temp_z[zs, i] = x
    mz = tilted[5] @ temp_z
    max_neg[1, 2], max_pos[1, 2] = mz[0], mz[1]
    min_neg = np.vstack([max_neg[0] * t_on_cold, max_neg[0] * t_on_hot])
    min_pos = np.vstack([max_pos[0] * t_on_cold, max_pos[0] * t_on_hot])
    return {
        "numb_thr": numb_thr(used),
        "thr_frc_conf_mat": a[:3].copy(), "thr_trq_conf_mat": a[3:].copy(),
        "descent_vect": descent,
        "optim_1st_vect": _compress(descent[:, None], used[:N_TILTED])[:, 0],
        "act_table_full": temp, "act_table": _compress(temp, used[:N_TILTED]),
        "act_table_torque_only": tuple(torque_only),
        "max_neg_trq": max_neg, "max_pos_trq": max_pos,
        "burn_act_table_z_full": temp_z, "burn_act_table_z": _compress(temp_z, used[:N_TILTED]),
        "min_neg_imp": min_neg, "min_pos_imp": min_pos,
        **burn,
    }


def bfp_deadband_factor(nom_max_neg_trq, nom_max_pos_trq) -> float:
    """Ocm_mgr.BFP_deadband_factor(3) (seed 000 §9.2.4.3): Z torque in burn (row 2) over Z torque
    with the eight tilted thrusters (row 1), the smaller of the negative and positive ratios."""
    neg = np.asarray(nom_max_neg_trq, dtype=float)
    pos = np.asarray(nom_max_pos_trq, dtype=float)
    if neg[0, 2] == 0 or pos[0, 2] == 0:
        raise AlgorithmInputError("nom_max_neg/pos_trq: the tilted-thruster Z torque is zero")
    return float(min(neg[1, 2] / neg[0, 2], pos[1, 2] / pos[0, 2]))


def burn_disturbing_torque(config, blow_down_factor: float = 1.0) -> np.ndarray:
    """Disturbing torque of the four -Z thrusters fired together (seed 000 §10.2.4), N.m, S/C axes:
    A_config(4:6, :) [0 x 8, 1 x 4] times the blow-down factor, uplinked with the same sign."""
    a = _config(config)
    if a.shape[1] != N_PODS:
        raise AlgorithmInputError(f"config: expected the 6 x 12 matrix of a configuration, got {a.shape}")
    if not np.isfinite(blow_down_factor) or blow_down_factor <= 0:
        raise AlgorithmInputError(f"blow_down_factor: expected a value > 0, got {blow_down_factor}")
    return a[3:, 8:12].sum(axis=1) * float(blow_down_factor)


@dataclass(frozen=True)
class RcsOrbParameters:
    """§9.2.3 outputs for the nominal and the redundant configurations (dicts of
    :func:`configuration_parameters`), the BFP dead-band factor and the configuration warnings."""
    nom: dict
    red: dict
    bfp_deadband_factor: float
    t_on_cold: float
    t_on_hot: float
    warnings: tuple[str, ...]


def configuration_warnings(nom_used_thr, red_used_thr, tdc=None) -> tuple[str, ...]:
    """Seed 000 §9.2.1 recommendations: distinct thrusters and distinct TDC modules for the nominal
    and the redundant configurations (``tdc`` the TDC number of each pod, the seed's table)."""
    nom, red = _used_thr(nom_used_thr, "nom_used_thr"), _used_thr(red_used_thr, "red_used_thr")
    tdc = [1] * 4 + [2] * 4 + [3] * 4 if tdc is None else [int(t) for t in tdc]
    out = []
    shared = [f"{i + 1}{b}" for i, (b, c) in enumerate(zip(nom, red)) if b != "0" and b == c]
    if shared:
        out.append(f"nominal and redundant configurations share thrusters {shared}: a thruster "
                   f"failure cannot be passivated by a reconfiguration")
    modules = sorted({f"TDC{tdc[i]}{nom[i]}" for i in range(N_PODS) if nom[i] != "0"}
                     & {f"TDC{tdc[i]}{red[i]}" for i in range(N_PODS) if red[i] != "0"})
    if modules:
        out.append(f"nominal and redundant configurations share TDC modules {modules}: a TDC failure "
                   f"cannot be passivated by a reconfiguration")
    return tuple(out)


def rcs_orb_parameters(nom_used_thr, red_used_thr, thrust, thrust_pos, thrust_dir, com,
                       min_on_time: float, efficiency_cold, efficiency_hot, tdc=None,
                       burn_z_thrusters=(3, 4, 5, 6)) -> RcsOrbParameters:
    """All RCS_ORB parameters of seed 000 §9.2.3 for the nominal and redundant configurations.

    ``efficiency_cold``/``efficiency_hot``: (alpha, beta) of the on-board pulse efficiency models, s.
    """
    alpha_c, beta_c = _array(efficiency_cold, (2,), "efficiency_cold")
    alpha_h, beta_h = _array(efficiency_hot, (2,), "efficiency_hot")
    t_cold = inverted_efficiency(min_on_time, alpha_c, beta_c)
    t_hot = inverted_efficiency(min_on_time, alpha_h, beta_h)
    out = {}
    for name, used in (("nom", nom_used_thr), ("red", red_used_thr)):
        u = _used_thr(used, f"{name}_used_thr")
        a = configuration_matrix(*select_thrusters(u, thrust, thrust_pos, thrust_dir), com)
        try:
            out[name] = configuration_parameters(a, u, t_cold, t_hot, burn_z_thrusters)
        except AlgorithmInputError as error:
            raise AlgorithmInputError(f"{name} configuration: {error}") from None
    factor = bfp_deadband_factor(out["nom"]["max_neg_trq"], out["nom"]["max_pos_trq"])
    return RcsOrbParameters(out["nom"], out["red"], factor, t_cold, t_hot,
                            configuration_warnings(nom_used_thr, red_used_thr, tdc))


# --- procedure-level wrappers (the registry's steps; angles in rad) -------------------------------

def configuration_for(used_thr, thrust, thrust_pos, thrust_dir, com,
                      blow_down_factor: float = 1.0) -> np.ndarray:
    """A_config (6 x 12) of one configuration (§9.2.4.1) from nom/red_used_thr and the database,
    thrust scaled by the blow-down factor (1 = pressurised tanks, 10 N)."""
    if not np.isfinite(blow_down_factor) or blow_down_factor <= 0:
        raise AlgorithmInputError(f"blow_down_factor: expected a value > 0, got {blow_down_factor}")
    t, p, d = select_thrusters(used_thr, thrust, thrust_pos, thrust_dir)
    return configuration_matrix(t * float(blow_down_factor), p, d, com)


@dataclass(frozen=True)
class EfficiencyAnalysis:
    efficiency: np.ndarray          # (n_az, n_el), N
    azimuth: np.ndarray             # (n_az,), rad
    elevation: np.ndarray           # (n_el,), rad
    optimum_azimuth: np.ndarray     # (k,), rad
    optimum_elevation: np.ndarray   # (k,), rad
    optimum_efficiency: np.ndarray  # (k,), N
    optimum_direction: np.ndarray   # (k, 3), S/C axes
    count: int
    min_on_ratio: float


def efficiency_analysis(config, use_z_thrusters: bool = False, min_on_ratio: float = 0.0,
                        step: float = np.radians(1.0), max_optima: int = 8,
                        progress=None) -> EfficiencyAnalysis:
    """§10.3: efficiency map of a configuration (the 8 tilted thrusters, or all 12 when
    ``use_z_thrusters``) and its best ``max_optima`` local optimum directions, refined."""
    a = _config(config)
    if not use_z_thrusters:
        a = a[:, :N_TILTED]
    step_deg = float(np.degrees(step))
    if abs(step_deg - round(step_deg, 6)) < 1e-9:
        step_deg = round(step_deg, 6)
    eff = efficiency_map(a, min_on_ratio, step_deg, progress=progress)
    optima = optimum_directions(a, min_on_ratio, step_deg, eff=eff)[:int(max_optima)]
    az, el = grid_angles(step_deg)
    return EfficiencyAnalysis(
        eff, np.radians(az), np.radians(el),
        np.radians([o.azimuth for o in optima]), np.radians([o.elevation for o in optima]),
        np.array([o.efficiency for o in optima]),
        np.array([o.direction for o in optima]).reshape(-1, 3), len(optima), float(min_on_ratio))


def vectored_thrust_ratios(config, direction, use_z_thrusters: bool = False,
                           min_on_ratio: float = 0.0) -> ThrustRatio:
    """§10.4 for one configuration: the 1 x 12 frc_thr_ratio (zeros for the -Z thrusters unless
    ``use_z_thrusters``), with the achievability flag and the residual torque."""
    a = _config(config)
    n = a.shape[1] if use_z_thrusters else N_TILTED
    r = thrust_ratio_vector(a[:, :n], direction, min_on_ratio)
    full = np.zeros(a.shape[1])
    full[:n] = r.ratios
    return ThrustRatio(full, r.achievable, r.forced, r.force, r.residual_torque, r.efficiency, r.warning)


@dataclass(frozen=True)
class TorqueCapability:
    missing: str            # "none" or the torques the configuration cannot give, e.g. "-Z, +Z"
    missing_count: int
    used_thr_code: np.ndarray   # (12,) 0 empty, 1 A, 2 B (the on-board coding of nom/red_used_thr)
    numb_thr: int


def torque_capability(used_thr, thrust, thrust_pos, thrust_dir, com) -> TorqueCapability:
    """Whether the tilted thrusters of a configuration give a torque of each sign about each axis
    (torque-only LP, seed 000 §9.2.1/§9.2.4.3), naming the missing axes and signs."""
    used = _used_thr(used_thr)
    a = configuration_for(used, thrust, thrust_pos, thrust_dir, com)[3:, :N_TILTED]
    basis = _BasisSet(a)
    targets = np.hstack([-np.eye(3), np.eye(3)])
    _, _, feasible, _ = basis.solve(targets)
    names = [("-" if i < 3 else "+") + _AXES[i % 3] for i in range(6)]
    missing = [n for n, ok in zip(names, feasible) if not ok]
    code = np.array([{"0": 0, "A": 1, "B": 2}[v] for v in used], dtype=float)
    return TorqueCapability(", ".join(missing) if missing else "none", len(missing), code, numb_thr(used))


def simulate_rcs_orb_tm(ctrl_period: float, t_end: float = 1000.0, duration: float = 10.0,
                        f_tm: float = 1.0) -> dict[str, np.ndarray]:
    """Simulated TM of RCS_ORB.ctrl_period (s) for dry runs: constant over [t_end - duration, t_end]."""
    if not np.isfinite(ctrl_period) or ctrl_period <= 0:
        raise AlgorithmInputError(f"ctrl_period: expected a value > 0 s, got {ctrl_period}")
    n = int(round(duration * f_tm)) + 1
    obt = t_end - duration + np.arange(n) / f_tm
    return {"obt": obt, "ctrl_period": np.full(n, float(ctrl_period))}
