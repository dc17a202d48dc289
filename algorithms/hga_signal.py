"""Antenna signal strength against pointing: the direction from two projected angles of Keil & Herfort
§3.2 and back, the mirror-symmetry fit of §3.3 and the boresight calibration of §3.1 / §5.2 (public
through :mod:`fcp.algorithms.contingency`, which builds on them).

Signal strengths are in dB (the ground station's AGC reading); angles in rad.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import direction, finite
from fcp.algorithms.ports import Port, declare

#: u of the uniformly illuminated circular aperture where (2 J1(u) / u)^2 = 1/2.
_AIRY_HALF_POWER_U = 1.616339948


@declare(
    summary="Unit direction from its x/z and y/z projection angles (tan formula)",
    reference="seed 003 §3.2",
    inputs={"x": Port("rad", (), "angle of the x/z projection from z"), "y": Port("rad", (), "angle of the y/z projection from z")},
    outputs={"direction": Port("1", (3,), "unit direction")},
)
def direction_from_angles(x, y) -> np.ndarray:
    """Unit direction whose x/z and y/z projections make the angles ``x`` and ``y`` with z (§3.2).

    ``[tan x, tan y, 1] / sqrt(1 + tan^2 x + tan^2 y)``; the seed writes the third component as
    ``sqrt(1 - (tan^2 x + tan^2 y) / (1 + tan^2 x + tan^2 y))``, the same number for |x|, |y| < 90 deg
    (z > 0, the hemisphere of the boresight).  Inverse: :func:`angles_from_direction`.
    """
    x = float(finite("x", x, ()))
    y = float(finite("y", y, ()))
    if abs(x) >= math.pi / 2 or abs(y) >= math.pi / 2:
        raise AlgorithmInputError(f"x, y: expected angles within +-90 deg of the boresight, got {math.degrees(x):.3f}, "
                                  f"{math.degrees(y):.3f} deg")
    tx, ty = math.tan(x), math.tan(y)
    return np.array([tx, ty, 1.0]) / math.sqrt(1.0 + tx * tx + ty * ty)


def angles_from_direction(d) -> tuple[float, float]:
    """The angles ``(x, y)`` of :func:`direction_from_angles`: ``atan2(d_x, d_z), atan2(d_y, d_z)``."""
    d = direction("d", d)
    if d[2] <= 0.0:
        raise AlgorithmInputError(f"d: expected a direction in the +Z hemisphere (the boresight side), got {d.tolist()}")
    return math.atan2(d[0], d[2]), math.atan2(d[1], d[2])


def beam_loss_db(offset, half_power_angle, pattern="gaussian"):
    """Gain loss (dB, >= 0) at ``offset`` rad from the boresight of a rotationally symmetric beam.

    ``gaussian``: ``3 (offset / half_power_angle)^2`` (a Gaussian main lobe, parabolic in dB);
    ``airy``: ``-10 log10((2 J1(u) / u)^2)`` with ``u = 1.6163 offset / half_power_angle`` (uniform
    circular aperture, side lobes and nulls).  Both lose 3 dB at the half-power (3 dB half cone)
    angle, 0.5 deg for the Mars Express X-band HGA (Keil & Herfort §2).
    """
    d = np.asarray(offset, dtype=float)
    h = float(half_power_angle)
    if not h > 0:
        raise AlgorithmInputError(f"half_power_angle: expected > 0, got {h}")
    if pattern == "gaussian":
        return 3.0 * (d / h) ** 2
    if pattern == "airy":
        from scipy.special import j1

        u = _AIRY_HALF_POWER_U * np.abs(d) / h
        safe = np.where(u > 1e-12, u, 1.0)
        g = np.where(u > 1e-12, (2.0 * j1(safe) / safe) ** 2, 1.0)
        return -10.0 * np.log10(np.maximum(g, 1e-30))
    raise AlgorithmInputError(f"pattern: expected 'gaussian' or 'airy', got {pattern!r}")


@dataclass(frozen=True)
class SymmetryFit:
    """Symmetry axis of a signal-strength curve (Keil & Herfort §3.3)."""

    center: float  # the excursion (rad, or s for ESM peaks) of the mirror axis
    sigma: float  # its 1-sigma uncertainty
    used: int  # samples with a counterpart of equal strength on the other branch
    total: int  # samples given
    iterations: int


def _inverse_branch(e: np.ndarray, s: np.ndarray, outward: np.ndarray):
    """Monotone excursion-of-signal on one branch: isotonic regression of the signal against the
    distance from the axis (no other shape assumed), returned as (levels ascending, excursions)."""
    from scipy.optimize import isotonic_regression

    order = np.argsort(outward)
    fit = isotonic_regression(s[order], increasing=False)
    levels, blocks = fit.x, fit.blocks
    lv, ex = [], []
    for k0, k1 in zip(blocks[:-1], blocks[1:]):
        lv.append(levels[k0])
        ex.append(float(np.mean(e[order][k0:k1])))
    lv, ex = np.array(lv[::-1]), np.array(ex[::-1])  # ascending signal = towards the axis
    keep = np.concatenate([[True], np.diff(lv) > 0])
    return lv[keep], ex[keep]


_JACKKNIFE_GROUPS = 20


def _fmt(x: float, unit: str) -> str:
    return f"{math.degrees(x):+.4f} deg" if unit == "rad" else f"{x:+.6g} {unit}"


def _iterate(e, s, c, min_counterparts, what, max_iterations, unit="rad"):
    span = float(np.ptp(e))
    for iteration in range(1, max_iterations + 1):
        left, right = e < c, e > c
        if left.sum() < 3 or right.sum() < 3:
            raise AlgorithmInputError(
                f"{what}: the signal strength peaks at the edge of the excursion ({_fmt(c, unit)}, range "
                f"{_fmt(e.min(), unit)} to {_fmt(e.max(), unit)}), so the other branch is missing: the slew does not "
                "cross the Earth direction; enlarge the amplitude or re-centre the slew")
        lv_r, ex_r = _inverse_branch(e[right], s[right], e[right] - c)
        lv_l, ex_l = _inverse_branch(e[left], s[left], c - e[left])
        centers, weights = [], []
        for side, (lv, ex) in ((left, (lv_r, ex_r)), (right, (lv_l, ex_l))):
            if lv.size < 2:
                continue
            si = s[side]
            ok = (si >= lv[0]) & (si <= lv[-1])
            counterpart = np.interp(si[ok], lv, ex)
            centers.append(0.5 * (e[side][ok] + counterpart))
            # inverse-variance weights: the signal noise moves a counterpart by noise / slope, so the
            # flat top of the peak weighs little; the slope of the other branch is taken over a
            # tenth of its extent (no shape assumed beyond the monotone fall-off)
            order = np.argsort(ex)
            h = max(float(np.ptp(ex)) / 10.0, 1e-300)
            slope = (np.interp(counterpart + h, ex[order], lv[order]) - np.interp(counterpart - h, ex[order], lv[order])) / (2 * h)
            weights.append(slope**2)
        ci = np.concatenate(centers) if centers else np.array([])
        wi = np.concatenate(weights) if weights else np.array([])
        if ci.size < min_counterparts:
            raise AlgorithmInputError(
                f"{what}: only {ci.size} of {e.size} samples have a counterpart of equal signal strength on the other "
                f"branch (at least {min_counterparts} needed): the branches are not mirror images of each other "
                "over a common range of strength; enlarge the slew so that both sides fall off, or check the "
                "time correlation of the signal with the attitude")
        new = float(np.average(ci, weights=wi)) if np.sum(wi) > 0 else float(np.mean(ci))
        if abs(new - c) <= 1e-12 * max(span, 1.0):
            return new, ci, iteration
        c = new
    return c, ci, iteration


def symmetry_axis(excursion, signal, min_counterparts=10, what="slew", max_iterations=50, unit="rad") -> SymmetryFit:
    """Mirror axis of the signal strength against the angular excursion (Keil & Herfort §3.3).

    No shape of the branches is assumed, only that the signal falls off monotonically on either
    side of the axis c: each branch's signal is fitted against the distance from c by isotonic
    regression, and a sample of one branch whose strength the other branch also reaches (its
    *counterpart* of equal strength) gives ``c_i = (e_i + e'_i) / 2``.  Samples beyond the other
    branch's range (the top of the peak, the far end of the longer branch) are not used.  ``c``
    is the mean of the ``c_i`` weighted by the squared slope of the other branch there (the
    inverse variance that the signal noise gives them), iterated with the branches it defines
    until it stays put; its uncertainty is a delete-a-group jackknife (the ``c_i`` share the
    interpolated branches, so their scatter alone understates it).  Forth and back paths are
    pooled (Fig. 3, 4).

    Parameters
    ----------
    excursion : array_like (n,)
        Angular excursion of the boresight (rad) from estimated attitude TM (or time, for ESM).
    signal : array_like (n,), dB
        Signal strength at the ground station at the same instants.
    min_counterparts : int
        Fewest usable samples accepted.
    what : str
        Names the data in messages ("slew about X").
    unit : str
        Unit of the excursion, for messages ("rad" is shown in deg; "s" for ESM peak times).
    """
    e = np.asarray(excursion, dtype=float)
    s = np.asarray(signal, dtype=float)
    if e.ndim != 1 or s.shape != e.shape:
        raise AlgorithmInputError(f"{what}: expected excursion and signal of the same length (n,), got {e.shape} and {s.shape}")
    if not (np.all(np.isfinite(e)) and np.all(np.isfinite(s))):
        raise AlgorithmInputError(f"{what}: expected finite excursions and signal strengths, found NaN or infinity")
    need = 2 * int(min_counterparts)
    if e.size < need:
        raise AlgorithmInputError(f"{what}: expected at least {need} samples of signal strength, got {e.size} "
                                  "(record the whole slew, forth and back)")
    c, ci, iteration = _iterate(e, s, float(e[np.argmax(s)]), int(min_counterparts), what, max_iterations, unit)
    # The c_i share the interpolated branches, so their scatter understates the error (by about
    # 1.6 in simulation); a delete-a-group jackknife over contiguous stretches of the record
    # accounts for that correlation (tests: the normalised errors of repeated round trips).
    groups = np.array_split(np.arange(e.size), _JACKKNIFE_GROUPS)
    centres = []
    for g in groups:
        keep = np.ones(e.size, bool)
        keep[g] = False
        try:
            centres.append(_iterate(e[keep], s[keep], c, int(min_counterparts), what, max_iterations, unit)[0])
        except AlgorithmInputError:
            continue
    if len(centres) >= 3:
        k = len(centres)
        sigma = float(math.sqrt((k - 1) / k * np.sum((np.array(centres) - np.mean(centres)) ** 2)))
    else:
        sigma = float(np.std(ci, ddof=1) / math.sqrt(ci.size))
    return SymmetryFit(c, sigma, int(ci.size), int(e.size), iteration)


@dataclass(frozen=True)
class BoresightCalibration:
    boresight: np.ndarray  # (3,) true electrical boresight, HGA frame
    x: float  # rad, its angle in the x/z plane
    y: float  # rad, in the y/z plane
    sigma_x: float  # rad
    sigma_y: float  # rad
    separation: float  # rad from the nominal boresight +Z
    half_power_angle: float  # rad, fitted 3 dB half cone
    peak_db: float
    rms_db: float  # residual
    used: int


SIGNAL_PORT = Port("1", (None,), "ground station signal strength (AGC), dB as a number, time-correlated with the attitude TM")


@declare(
    summary="HGA electrical boresight from a raster or spiral scan (rotationally symmetric pattern, least squares)",
    reference="seed 003 §3.1, §5.2",
    inputs={"earth_directions": Port("1", (None, 3), "Earth direction in the HGA frame per sample"),
            "signal": SIGNAL_PORT, "pattern": Port("1", (), "'gaussian' or 'airy'", kind="string"),
            "depth_db": Port("1", (), "samples within this many dB of the strongest are fitted")},
    outputs={"boresight": Port("1", (3,), "boresight, HGA frame"),
             "separation": Port("rad", (), "from the nominal boresight"),
             "sigma_x": Port("rad", (), "1 sigma, x angle"), "sigma_y": Port("rad", (), "1 sigma, y angle"),
             "half_power_angle": Port("rad", (), "fitted 3 dB half cone"), "rms_db": Port("1", (), "residual rms (dB)")},
)
def boresight_calibration(earth_directions, signal, pattern="gaussian", depth_db=12.0) -> BoresightCalibration:
    """Electrical boresight in the HGA frame from a raster or spiral scan (Keil & Herfort §3.1, §5.2).

    The signal at each hold point (raster) or sample (spiral) is fitted to a rotationally symmetric
    pattern about the unknown boresight, ``peak - beam_loss_db(angle(b, e_i), h, pattern)``, by
    scipy least squares over the boresight angles x, y, the peak and the half-power angle h.  Only
    samples within ``depth_db`` of the strongest are used (the main lobe; beyond it the ground
    station sees side lobes and noise).

    Parameters
    ----------
    earth_directions : array_like (n, 3)
        Earth direction in the HGA frame at each sample (estimated attitude with the STR, and
        the ephemerides: errors negligible, Eq. 2).
    signal : array_like (n,), dB
    pattern : "gaussian" or "airy"
    """
    from scipy.optimize import least_squares

    d = np.asarray(earth_directions, dtype=float)
    s = np.asarray(signal, dtype=float)
    if d.ndim != 2 or d.shape[1] != 3 or s.shape != (d.shape[0],):
        raise AlgorithmInputError(f"scan: expected earth_directions (n, 3) and signal (n,), got {d.shape} and {s.shape}")
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(s))):
        raise AlgorithmInputError("scan: expected finite directions and signal strengths, found NaN or infinity")
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    use = s >= s.max() - float(depth_db)
    if use.sum() < 8:
        raise AlgorithmInputError(f"scan: expected at least 8 samples within {depth_db:g} dB of the strongest, got "
                                  f"{int(use.sum())} (scan a finer grid around the nominal boresight)")
    du, su = d[use], s[use]
    x0, y0 = angles_from_direction(d[np.argmax(s)])
    off0 = np.arctan2(np.linalg.norm(np.cross(du, d[np.argmax(s)]), axis=1), du @ d[np.argmax(s)])
    spread = max(float(np.max(off0)), 1e-4)
    h0 = spread * math.sqrt(3.0 / max(float(s.max() - su.min()), 1.0))

    def residual(p):
        b = direction_from_angles(p[0], p[1])
        off = np.arctan2(np.linalg.norm(np.cross(du, b), axis=1), du @ b)
        return su - (p[2] - beam_loss_db(off, math.exp(p[3]), pattern))

    fit = least_squares(residual, [x0, y0, float(s.max()), math.log(h0)], method="lm", x_scale="jac")
    n, k = su.size, 4
    rms = float(np.sqrt(np.sum(fit.fun**2) / max(n - k, 1)))
    try:
        cov = np.linalg.inv(fit.jac.T @ fit.jac) * rms**2
    except np.linalg.LinAlgError:
        raise AlgorithmInputError("scan: the samples do not constrain the boresight (all on one line?): scan both axes")
    b = direction_from_angles(fit.x[0], fit.x[1])
    return BoresightCalibration(b, float(fit.x[0]), float(fit.x[1]), float(math.sqrt(cov[0, 0])),
                                float(math.sqrt(cov[1, 1])), float(math.atan2(math.hypot(b[0], b[1]), b[2])),
                                float(math.exp(fit.x[3])), float(fit.x[2]), rms, int(n))
