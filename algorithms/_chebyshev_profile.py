"""The sampled profile a Chebyshev fit works on (RO-MMT-TN-2180 §5.2.4), part of
:mod:`fcp.algorithms.chebyshev` (conventions and seed slips there; import from there): the records
of the fit (Constraints, Span, Segment) and their default thresholds, the validated profile with
the quaternion products its guidance errors use, and the Chebyshev bases of every segment length
(§5.2.4.7).
"""
from __future__ import annotations

import math
import numbers
from collections import OrderedDict
from collections.abc import Iterator
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError


#: Number of components per kind of profile.
KINDS = {"ephemeris": 6, "guidance": 4}
#: Flight software limit of the polynomial degree (§5.2.2, "max_order ≤ 7").
MAX_ORDER_LIMIT = 7
#: 0.01 deg (seed: "0.01° ≅ 0.00017 rad", §5.2.2.1, printed under nb_max -- see fcp.algorithms.chebyshev), rad.
THD_EARTH_DEFAULT = math.radians(0.01)
#: 0.01 deg, rad (same source as THD_EARTH_DEFAULT).
THD_SUN_DEFAULT = math.radians(0.01)
#: 0.01 deg ≅ 0.00017 rad, nominal pointing threshold (§5.2.2.2), rad.
THD_ANGLE_DEFAULT = math.radians(0.01)
#: 0.0001 deg/s ≅ 1.7e-6 rad/s, nominal rate threshold (§5.2.2.2), rad/s.
THD_RATE_DEFAULT = math.radians(1e-4)
#: 3e-5 rad/s^2, typical feed-forward acceleration limit (§5.2.2.2: 0.05 N.m, lowest inertia).
ACC_LIMIT_DEFAULT = 3e-5
#: Largest accepted ||q| - 1| of a guidance quaternion sample (as algorithms.quaternion).
UNIT_TOLERANCE = 1e-6
#: Keys of Segment.max_errors per kind, and the threshold each is tested against.
ERROR_KEYS = {
    "ephemeris": {"earth_direction_rad": "thd_earth", "sun_direction_rad": "thd_sun"},
    "guidance": {"pointing_rad": "thd_angle", "rate_rad_s": "thd_rate"},
}

_UNITS = {"thd_earth": "rad", "thd_sun": "rad", "thd_angle": "rad", "thd_rate": "rad/s",
          "acc_limit": "rad/s^2"}
# Cache of Chebyshev bases: byte budget of the kept rows, largest kept basis, most lengths.
_BASES_CACHE_BYTES = 64 * 2**20
_KEEP_BYTES = 2 * 2**20
_BASES_CACHE_ENTRIES = 4096
# Sample steps per chunk of the full error computation (64 KiB temporaries).
_CHUNK_STEPS = 8192
# Quaternion products over at most this many quaternions use one einsum.
_EINSUM_MAX_SAMPLES = 512


# ---------------------------------------------------------------- records

@dataclass(frozen=True)
class Constraints:
    """The seed's ``constraints`` (§5.2.4.1 note): every user threshold, SI units.

    Attributes
    ----------
    thd_earth, thd_sun : float, rad
        Maximum Earth->S/C and Sun->S/C direction errors (ephemeris).
    thd_angle : float, rad
        Maximum pointing error (guidance).
    thd_rate : float, rad/s
        Maximum angular rate error (guidance).
    acc_limit : float, rad/s^2
        Acceleration above which a segment gets the feed-forward torque flag (guidance).
    """

    thd_earth: float = THD_EARTH_DEFAULT
    thd_sun: float = THD_SUN_DEFAULT
    thd_angle: float = THD_ANGLE_DEFAULT
    thd_rate: float = THD_RATE_DEFAULT
    acc_limit: float = ACC_LIMIT_DEFAULT

    def __post_init__(self) -> None:
        for name in ("thd_earth", "thd_sun", "thd_angle", "thd_rate", "acc_limit"):
            value = getattr(self, name)
            if (isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real)
                    or not math.isfinite(value) or value <= 0):
                raise AlgorithmInputError(
                    f"{name}: expected a positive finite number ({_UNITS[name]}), got {value!r}")
            object.__setattr__(self, name, float(value))

    def thresholds(self, kind: str) -> dict[str, float]:
        """Threshold of each error key of ``kind``: ``{"earth_direction_rad": thd_earth, ...}``."""
        return {key: getattr(self, name) for key, name in ERROR_KEYS[kind].items()}


class Span(NamedTuple):
    """Samples ``first..last`` (both included) of a profile: the seed's segment time domain."""

    first: int
    last: int

    @property
    def n_intervals(self) -> int:
        """``n`` of the seed: ``t_f - t_i = n dt``; the span has ``n + 1`` samples."""
        return self.last - self.first


@dataclass(frozen=True, eq=False)
class Segment:
    """One Chebyshev segment, ready for TC(172,97) or TC(172,100).

    Attributes
    ----------
    start, end : float, s
        Segment start/end times, on the sample grid (``segment_start_time``/``segment_end_time``).
    degree : int
        Polynomial degree, the same for every component (``deg_earth = deg_sun`` or ``deg_poly``).
    coefficients : ndarray, shape (components, degree + 1), read-only
        Chebyshev coefficients of ``T_0..T_degree`` per component (6 ephemeris components in km,
        or 4 quaternion components, scalar first), 1750A-representable:
        ``fvalue1750(coefficients) == coefficients``.
    max_errors : dict[str, float]
        Maxima over the segment samples of the tested errors (keys of :data:`ERROR_KEYS`), from
        the truncated coefficients; each is below its threshold.
    accel_flag : bool or None
        ``is_acceleration_computed`` of §5.2.4.8 (guidance); None for ephemerides.
    acc_max : float or None, rad/s^2
        Maximum angular acceleration of the profile over the segment (guidance); None otherwise.

    Compare segments field by field (``coefficients`` is an array, so ``==`` is not defined).
    """

    start: float
    end: float
    degree: int
    coefficients: np.ndarray
    max_errors: dict
    accel_flag: bool | None = None
    acc_max: float | None = None


@dataclass(frozen=True)
class _TestResult:
    """Outcome of one segment_test: the flag, the truncated coefficients and the error maxima
    (complete when passed; when a probe already failed, the maxima over the probed samples)."""

    passed: bool
    coefficients: np.ndarray
    errors: dict


# ---------------------------------------------------------------- quaternion rows

def _conj_mul_vec(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scalar (..., m) and vector (..., 3, m) parts of ``conj(p) ⊗ q`` (Hamilton, scalar first)
    for component rows ``p, q`` of shape (..., 4, m):
    ``conj(p) ⊗ q = [p0 q0 + pv.qv, p0 qv - q0 pv - pv × qv]``."""
    p0, p1, p2, p3 = p[..., 0, :], p[..., 1, :], p[..., 2, :], p[..., 3, :]
    q0, q1, q2, q3 = q[..., 0, :], q[..., 1, :], q[..., 2, :], q[..., 3, :]
    scalar = p0 * q0 + p1 * q1 + p2 * q2 + p3 * q3
    vec = np.empty(np.broadcast_shapes(p0.shape, q0.shape)[:-1] + (3, p0.shape[-1]))
    vec[..., 0, :] = p0 * q1 - q0 * p1 - (p2 * q3 - p3 * q2)
    vec[..., 1, :] = p0 * q2 - q0 * p2 - (p3 * q1 - p1 * q3)
    vec[..., 2, :] = p0 * q3 - q0 * p3 - (p1 * q2 - p2 * q1)
    return scalar, vec


def _norm2(x: np.ndarray) -> np.ndarray:
    """Squared norms over the component axis: (..., k, m) -> (..., m)."""
    return np.einsum("...ij,...ij->...j", x, x)


def _conj_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``conj(p) ⊗ q`` (..., 4, m) for rows p, q (..., 4, m): one einsum for short rows, the
    explicit products (fewer operations) for long ones."""
    if max(p.size, q.size) <= 4 * _EINSUM_MAX_SAMPLES:
        return np.einsum("ijk,...jn,...kn->...in", _CONJ_PRODUCT, p, q)
    scalar, vec = _conj_mul_vec(p, q)
    return np.concatenate([scalar[..., None, :], vec], axis=-2)


def _step_rates(q: np.ndarray, dt: float) -> np.ndarray:
    """``(2/dt) vec(q_k^-1 q_k+1)`` for rows q (..., 4, m) -> (..., 3, m - 1), q of any norm
    (``q^-1 = conj(q) / |q|^2``)."""
    vec = _conj_mul(q[..., :-1], q[..., 1:])[..., 1:, :]
    return vec * ((2.0 / dt) / _norm2(q[..., :-1]))[..., None, :]


def _conj_product_tensor() -> np.ndarray:
    """G with ``(conj(p) ⊗ q)_i = sum_jk G_ijk p_j q_k``."""
    tensor = np.zeros((4, 4, 4))
    for j in range(4):
        for k in range(4):
            p, q = np.zeros((4, 1)), np.zeros((4, 1))
            p[j], q[k] = 1.0, 1.0
            scalar, vec = _conj_mul_vec(p, q)
            tensor[0, j, k], tensor[1:, j, k] = scalar[0], vec[:, 0]
    return tensor


_CONJ_PRODUCT = _conj_product_tensor()


# ---------------------------------------------------------------- the profile

class Profile:
    """A validated sampled profile ``seg_ini`` and the terms every test of it reuses.

    Parameters
    ----------
    times : array_like, shape (N,), s
        Strictly increasing, uniform step ``dt``.
    values : array_like, shape (N, 6) or (N, 4)
        See the conventions of :mod:`fcp.algorithms.chebyshev`.
    kind : {"ephemeris", "guidance"}
    min_samples : int
        Fewest samples accepted (``max_order + 1`` for a fit).

    Attributes
    ----------
    times : ndarray (N,), s;  dt : float, s;  kind : str
    values_t : ndarray (components, N), the components as contiguous rows
    """

    def __init__(self, times, values, kind: str, min_samples: int = 2):
        if kind not in KINDS:
            raise AlgorithmInputError(
                f"kind: expected 'ephemeris' or 'guidance', got {kind!r}")
        self.kind = kind
        self.times = _checked_times(times, min_samples)
        self.dt = float(self.times[-1] - self.times[0]) / (self.times.size - 1)
        self.values_t = _checked_values(values, kind, self.times.size)
        if kind == "ephemeris":
            # Unit true directions, Earth->S/C rows 0-2 and Sun->S/C rows 3-5.
            unit = np.empty_like(self.values_t)
            for rows in (slice(0, 3), slice(3, 6)):
                unit[rows] = self.values_t[rows] / np.sqrt(
                    np.einsum("ij,ij->j", self.values_t[rows], self.values_t[rows]))
            self.unit_t = unit
        else:
            self.rates_t = _step_rates(self.values_t, self.dt)  # (3, N-1), at step midpoints
            # |(omega_k+1 - omega_k) / dt|: the (2/dt^2)(...) of §5.2.4.8 for k = 0..N-3
            acc = np.diff(self.rates_t, axis=1) / self.dt
            self.acc_norm = np.sqrt(np.einsum("ij,ij->j", acc, acc))
        self._bases = _Bases()

    @property
    def n_components(self) -> int:
        return self.values_t.shape[0]

    @property
    def span(self) -> Span:
        """The whole profile."""
        return Span(0, self.times.size - 1)

    def describe(self, span: Span) -> str:
        """``[t_first, t_last] s (k samples)`` for messages."""
        return (f"[{_fmt_time(self.times[span.first])}, {_fmt_time(self.times[span.last])}] s "
                f"({span.n_intervals + 1} samples)")


def _fmt_time(t: float) -> str:
    return f"{t:.3f}".rstrip("0").rstrip(".")


def _checked_times(times, min_samples: int) -> np.ndarray:
    try:
        t = np.asarray(times, dtype=float)
    except (TypeError, ValueError):
        raise AlgorithmInputError(
            f"times: expected an array of times in s, got {type(times).__name__}") from None
    if t.ndim != 1:
        raise AlgorithmInputError(f"times: expected shape (N,) in s, got shape {t.shape}")
    if t.size < min_samples:
        raise AlgorithmInputError(
            f"times: expected at least {min_samples} samples, got {t.size} (a degree "
            f"{min_samples - 1} fit needs {min_samples}: provide a longer profile or lower "
            "max_order)")
    bad = ~np.isfinite(t)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise AlgorithmInputError(
            f"times: expected finite times, got {t[i]} at index {i} ({int(bad.sum())} non-finite)")
    step = np.diff(t)
    back = np.flatnonzero(step <= 0)
    if back.size:
        i = int(back[0]) + 1
        raise AlgorithmInputError(
            f"times: expected strictly increasing times, got times[{i}] = {_fmt_time(t[i])} s "
            f"after times[{i - 1}] = {_fmt_time(t[i - 1])} s (sort the profile and remove "
            "duplicated samples)")
    dt = (t[-1] - t[0]) / (t.size - 1)
    tolerance = 1e-6 * dt + 8 * np.finfo(float).eps * float(np.abs(t).max())
    irregular = np.flatnonzero(np.abs(step - dt) > tolerance)
    if irregular.size:
        i = int(irregular[0])
        raise AlgorithmInputError(
            f"times: expected a uniform step dt (seed 000 §5.2.2: a profile by steps of dt), got "
            f"times[{i + 1}] - times[{i}] = {step[i]:.9g} s for a mean step of {dt:.9g} s "
            f"({irregular.size} irregular steps; resample the profile on a uniform grid)")
    return t


def _checked_values(values, kind: str, n: int) -> np.ndarray:
    what = ("Earth->S/C then Sun->S/C positions, km" if kind == "ephemeris"
            else "attitude quaternions, scalar first")
    try:
        v = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise AlgorithmInputError(
            f"values: expected an array of numbers ({what}), got {type(values).__name__}") from None
    expected = (n, KINDS[kind])
    if v.shape != expected:
        raise AlgorithmInputError(
            f"values: expected shape {expected} for kind {kind!r} ({what}; one row per time), "
            f"got {v.shape}")
    bad = ~np.isfinite(v)
    if bad.any():
        i, j = (int(x) for x in np.argwhere(bad)[0])
        raise AlgorithmInputError(
            f"values: expected finite numbers, got {v[i, j]} at row {i}, column {j} "
            f"({int(bad.any(axis=1).sum())} rows affected; fill the gaps in the profile)")
    rows = np.ascontiguousarray(v.T)
    if kind == "ephemeris":
        for name, part in (("Earth->S/C", rows[0:3]), ("Sun->S/C", rows[3:6])):
            zero = np.flatnonzero(np.einsum("ij,ij->j", part, part) == 0.0)
            if zero.size:
                raise AlgorithmInputError(
                    f"values: the {name} position is the zero vector at row {int(zero[0])}: its "
                    "direction is undefined (check the ephemerides source)")
    else:
        norm = np.sqrt(np.einsum("ij,ij->j", rows, rows))
        off = np.flatnonzero(np.abs(norm - 1.0) > UNIT_TOLERANCE)
        if off.size:
            i = int(off[0])
            raise AlgorithmInputError(
                f"values: expected unit quaternions (|q| = 1 within {UNIT_TOLERANCE:g}), got "
                f"|q| = {norm[i]:.9g} at row {i} ({off.size} rows; normalise them: "
                "q / numpy.linalg.norm(q, axis=1, keepdims=True))")
        flips = np.flatnonzero(np.einsum("ij,ij->j", rows[:, :-1], rows[:, 1:]) < 0.0)
        if flips.size:
            i = int(flips[0]) + 1
            raise AlgorithmInputError(
                f"values: quaternion sign jump between rows {i - 1} and {i} "
                f"(q_{i - 1} . q_{i} < 0): q and -q are the same attitude but a polynomial "
                f"cannot follow the jump; negate the rows from {i} on so that consecutive "
                "quaternions have a positive dot product")
    return rows


def _basis_rows(n_intervals: int, k: np.ndarray) -> np.ndarray:
    """``T_0..T_7`` (MAX_ORDER_LIMIT + 1, len(k)) at the samples ``k`` of a segment of
    ``n_intervals`` steps: mapped time ``tau_k = (2 k - n) / n`` (§5.2.4.7 step 2) and the seed's
    recurrence ``T_r+1 = 2 tau T_r - T_r-1`` (step 1)."""
    rows = np.empty((MAX_ORDER_LIMIT + 1, k.size))
    tau = rows[1]
    np.multiply(k, 2.0, out=tau)
    tau -= n_intervals
    tau /= n_intervals
    rows[0] = 1.0
    for r in range(1, MAX_ORDER_LIMIT):
        np.multiply(tau, rows[r], out=rows[r + 1])
        rows[r + 1] *= 2.0
        rows[r + 1] -= rows[r - 1]
    return rows


class _Basis:
    """The Chebyshev interpolation matrix H of one segment length (§5.2.4.7 step 3), as rows
    ``H^T`` (MAX_ORDER_LIMIT + 1, n + 1), and ``(H_d^T H_d)^-1`` for every degree d.

    Short segments keep their rows (the dichotomy and segment_order fit many segments of one
    length); long ones (a year of minutes is 525,601 samples, 34 MB of rows) are rebuilt chunk by
    chunk where they are used, which costs less than allocating them.  The inverses come from the
    Cholesky factor L of ``H^T H`` (the leading block of L factors the leading block of
    ``H^T H``): the normal matrix is formed once per length, not per fit, and ``cond(H) < 4`` for
    degree 7 on any uniform grid, so ``cond(H^T H) < 16`` costs about one digit of float64, far
    below the 1750A truncation (relative 2^-23) applied to every coefficient.
    """

    def __init__(self, n_intervals: int, keep: bool):
        self.n_intervals = n_intervals
        self.kept = _basis_rows(n_intervals, np.arange(n_intervals + 1.0)) if keep else None
        gram = np.zeros((MAX_ORDER_LIMIT + 1, MAX_ORDER_LIMIT + 1))
        for _, _, rows in self.chunks(0, n_intervals + 1):
            gram += rows @ rows.T
        # A fit of degree d needs d + 1 samples: only the degrees up to n are factored.
        top = min(MAX_ORDER_LIMIT, n_intervals)
        chol = np.linalg.cholesky(gram[:top + 1, :top + 1])
        self.gram_inv = []
        for d in range(top + 1):
            l_inv = np.linalg.inv(chol[:d + 1, :d + 1])
            self.gram_inv.append(l_inv.T @ l_inv)

    @property
    def nbytes(self) -> int:
        return 0 if self.kept is None else self.kept.nbytes

    def at(self, k: np.ndarray) -> np.ndarray:
        """Rows at the span-relative sample indices ``k`` (int array)."""
        return self.kept[:, k] if self.kept is not None else _basis_rows(
            self.n_intervals, k.astype(float))

    def chunks(self, lo: int, hi: int, overlap: int = 0) -> Iterator[tuple[int, int, np.ndarray]]:
        """``(start, stop, rows)`` for samples ``start..stop-1`` covering ``lo..hi-1`` in chunks of
        _CHUNK_STEPS samples, each extended by ``overlap`` samples into the next (for steps)."""
        for start in range(lo, max(hi - overlap, lo + 1), _CHUNK_STEPS):
            stop = min(start + _CHUNK_STEPS + overlap, hi)
            rows = self.kept[:, start:stop] if self.kept is not None else _basis_rows(
                self.n_intervals, np.arange(start, stop, dtype=float))
            yield start, stop, rows


class _Bases:
    """LRU cache of :class:`_Basis` per segment length, kept rows within a byte budget."""

    def __init__(self, budget_bytes: int = _BASES_CACHE_BYTES):
        self._cache: OrderedDict[int, _Basis] = OrderedDict()
        self._bytes = 0
        self._budget = budget_bytes

    def get(self, n_intervals: int) -> _Basis:
        hit = self._cache.get(n_intervals)
        if hit is not None:
            self._cache.move_to_end(n_intervals)
            return hit
        keep = (n_intervals + 1) * (MAX_ORDER_LIMIT + 1) * 8 <= _KEEP_BYTES
        basis = _Basis(n_intervals, keep)
        self._cache[n_intervals] = basis
        self._bytes += basis.nbytes
        while len(self._cache) > 1 and (self._bytes > self._budget
                                        or len(self._cache) > _BASES_CACHE_ENTRIES):
            _, old = self._cache.popitem(last=False)
            self._bytes -= old.nbytes
        return basis
