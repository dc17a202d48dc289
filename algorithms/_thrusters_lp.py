"""The exact linear programs of the thruster tables, part of :mod:`fcp.algorithms.thrusters` (its
docstring says why they are exact): the check of a configuration matrix, the LP solved with cvxpy
and HiGHS then made the basic solution of the lexicographically first optimal basis
(:func:`solve_lp`), and the optimal bases reused by LP duality for many right-hand sides
(:class:`_BasisSet`).
"""
from __future__ import annotations

import contextlib
import itertools
import os
import sys
from dataclasses import dataclass
from functools import partial

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import finite


# Relative tolerances of the exact LP core: a basis is singular below _SINGULAR (smallest over
# largest singular value), a basic solution is feasible when x >= -_FEAS * scale, a dual solution
# is feasible when A^T y <= 1 + _FEAS.
_SINGULAR = 1e-10
_FEAS = 1e-9


# the wording thrusters gives the shared finite check (tests/algorithms/test_thrusters.py)
_array = partial(finite, not_numbers="{name}: expected numbers of shape {expected}, got {value!r}",
                 not_finite="{name}: expected finite values, got {values}")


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
