"""Solar array re-orientations in NSH with the X axis Earth pointed (RO-MMT-TN-2180 §7).

In NSH with "X axis Earth pointed" the solar arrays are not tracking: they hold an angle set by the
ground, and the Sun drifts in the S/C XZ plane with the Sun - S/C - Earth angle (SSCE).  The solar
aspect angle the SA-mounted SAS sees must stay below the linear-range surveillance limit
``theta_G4max = 15 deg``; with a dead-band of full width ``dtheta`` on each axis the attitude can
wander up to ``sqrt(2) dtheta / 2`` (half cone) from the nominal pointing.

Conventions: ``dead_band_width`` is the full width (the seed's "+-5 deg" dead-band is 10 deg: only
then does ``|sqrt(2) dtheta - 2 theta_G4|`` give its 16 deg and 27 deg); the SA angle is measured in
the S/C XZ plane from +X (the Earth) towards the Sun, the same axis as SSCE, so the SA faces the Sun
when its angle equals SSCE.  The SADM angle of fcp.algorithms.pointing (about +Y, 0 along +X) is
``+SA angle`` with Y on the North (E x S) side of the SSCE plane and ``-SA angle`` on the South side.
Angles in rad, times in s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare

__all__ = ["G4_MAX_RAD", "RECOMMENDED_DEAD_BAND_WIDTH_RAD", "reorientation_step", "DeadBand",
           "dead_band_admissibility", "ssce_angles", "ReorientationPlan", "sa_reorientation_plan"]

#: §7.2.1: linear range Sun pointing surveillance (G4) limit seen by the SA-mounted SAS.
G4_MAX_RAD = math.radians(15.0)
#: §7.2.1: recommended dead-band, "below typically +-5 deg" (full width 10 deg).
RECOMMENDED_DEAD_BAND_WIDTH_RAD = math.radians(10.0)


def _angle(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise AlgorithmInputError(f"{name}: expected an angle in rad, got {value!r}") from None
    if not math.isfinite(v) or v < 0.0:
        raise AlgorithmInputError(f"{name}: expected a finite angle >= 0 (rad), got {value!r}")
    return v


def reorientation_step(dead_band_width, g4_max=G4_MAX_RAD) -> float:
    """SSCE variation between two SA re-orientations, ``|sqrt(2) dtheta - 2 theta_G4max|`` (§7.2.2), rad.

    ``dead_band_width`` is the full width: +-5 deg (10 deg) gives 15.86 deg ("~16 deg"), +-1 deg
    (2 deg) gives 27.17 deg ("~27 deg").
    """
    w = _angle("dead_band_width", dead_band_width)
    g4 = _angle("g4_max", g4_max)
    return abs(math.sqrt(2.0) * w - 2.0 * g4)


@dataclass(frozen=True)
class DeadBand:
    """§7.2.1 admissibility of an Earth-pointing dead-band in NSH."""

    width: float  # rad, full width
    max_excursion: float  # rad, sqrt(2) width / 2 (two axes at their limits)
    limit_width: float  # rad, sqrt(2) theta_G4max: the excursion reaches G4
    admissible: bool  # width < limit_width
    recommended: bool  # width <= the recommended +-5 deg
    margin: float  # rad, theta_G4max - max_excursion (room left for the Sun drift)
    step: float  # rad, SSCE variation between re-orientations (reorientation_step)


@declare(
    summary="NSH Earth-pointing dead-band: admissible (< sqrt(2) theta_G4), recommended (<= +-5 deg), SA step",
    reference="seed 000 §7.2.1, §7.2.2",
    inputs={"dead_band_width": Port("rad", (), "full width of the dead-band (+-5 deg: 10 deg)"),
            "g4_max": Port("rad", (), "G4 surveillance limit (15 deg)"),
            "recommended_width": Port("rad", (), "recommended full width (10 deg)")},
    outputs={"max_excursion": Port("rad", (), "sqrt(2) width / 2"),
             "limit_width": Port("rad", (), "sqrt(2) theta_G4max"),
             "admissible": Port("1", (), "width below the limit", kind="bool"),
             "recommended": Port("1", (), "width within +-5 deg", kind="bool"),
             "margin": Port("rad", (), "theta_G4max - max_excursion"),
             "step": Port("rad", (), "SSCE variation between re-orientations")},
)
def dead_band_admissibility(dead_band_width, g4_max=G4_MAX_RAD,
                            recommended_width=RECOMMENDED_DEAD_BAND_WIDTH_RAD) -> DeadBand:
    """Is the dead-band admissible (``sqrt(2) dtheta / 2 < theta_G4max``, i.e. ``dtheta < sqrt(2)
    theta_G4max``, about +-10 deg) and within the recommended +-5 deg (RO-MMT-TN-2180 §7.2.1)?"""
    w = _angle("dead_band_width", dead_band_width)
    g4 = _angle("g4_max", g4_max)
    excursion = math.sqrt(2.0) * w / 2.0
    return DeadBand(w, excursion, math.sqrt(2.0) * g4, w < math.sqrt(2.0) * g4,
                    w <= float(recommended_width) + 1e-12, g4 - excursion, reorientation_step(w, g4))


@declare(
    summary="Sun - S/C - Earth angle at each date",
    reference="seed 000 §7.2.2",
    inputs={"earth_to_sc": Port("km", (None, 3), "Earth->S/C positions"),
            "sun_to_sc": Port("km", (None, 3), "Sun->S/C positions")},
    outputs={"ssce": Port("rad", (None,), "Sun - S/C - Earth angle")},
)
def ssce_angles(earth_to_sc, sun_to_sc) -> np.ndarray:
    """Sun - S/C - Earth angle (rad, [0, pi]) at each date from Earth->S/C and Sun->S/C positions
    (N, 3) (any length unit)."""
    e = np.asarray(earth_to_sc, dtype=float)
    s = np.asarray(sun_to_sc, dtype=float)
    if e.ndim != 2 or e.shape[1] != 3 or s.shape != e.shape:
        raise AlgorithmInputError(f"earth_to_sc, sun_to_sc: expected two arrays of shape (N, 3), got {e.shape} and {s.shape}")
    if not (np.all(np.isfinite(e)) and np.all(np.isfinite(s))):
        raise AlgorithmInputError("earth_to_sc, sun_to_sc: expected finite positions, found NaN or infinity")
    return np.arctan2(np.linalg.norm(np.cross(e, s), axis=1), np.einsum("ij,ij->i", e, s))


@dataclass(frozen=True)
class ReorientationPlan:
    """SA orientations over an NSH arc: the initial one (NSH entry) and each re-orientation."""

    initial_sa_angle: float  # rad, SA angle to set at NSH entry (from +X towards the Sun)
    times: np.ndarray  # (k,) s, dates of the re-orientations (the SSCE reaches the edge)
    ssce: np.ndarray  # (k,) rad, SSCE at those dates
    sa_angles: np.ndarray  # (k,) rad, target SA angle of each re-orientation
    sadm_angles: np.ndarray  # (k,) rad, the same as SADM angles (about +Y, sign of the Y side)
    initial_sadm_angle: float  # rad
    count: int
    half_window: float  # rad, |SSCE - SA angle| allowed: theta_G4max - sqrt(2) width / 2
    step: float  # rad, SA angle change at each re-orientation (reorientation_step)
    table: str  # one line per orientation: date, SSCE, SA angle (deg), for the checklist
    sa_angle_series: np.ndarray  # (N,) rad, SA angle held at each date of ``times`` (for plots)


def _lookahead(angle: np.ndarray, k: int, first: float, window: float) -> float:
    # midpoint of the longest run of samples from k (with the crossing value first) spanning <= window
    lo = hi = first
    for value in angle[k:]:
        if max(hi, value) - min(lo, value) > window:
            break
        lo, hi = min(lo, value), max(hi, value)
    return (lo + hi) / 2.0


@declare(
    summary="Dates of the SA re-orientations in NSH (X Earth pointed) and the SA angle each time",
    reference="seed 000 §7.2.2",
    inputs={"times": Port("s", (None,), "dates of the SSCE samples (s from the arc start)"),
            "ssce": Port("rad", (None,), "Sun - S/C - Earth angle"),
            "dead_band_width": Port("rad", (), "full width of the dead-band"),
            "g4_max": Port("rad", (), "G4 surveillance limit (15 deg)"),
            "y_axis_north": Port("1", (), "Y on the North (E x S) side: sign of the SADM angle", kind="bool"),
            "initial_sa_angle": Port("rad", (), "SA angle already set at the first date"),
            "start_utc": Port("s", (), "UTC of times = 0, for the table", kind="utc"),
            "strategy": Port("1", (), "'seed' (seed 000 §7.2.2 rule) or 'lookahead' (fewest re-orientations)", kind="string")},
    outputs={"initial_sa_angle": Port("rad", (), "SA angle at NSH entry (from +X towards the Sun)"),
             "initial_sadm_angle": Port("rad", (), "the same as a SADM angle"),
             "times": Port("s", (None,), "dates of the re-orientations"),
             "ssce": Port("rad", (None,), "SSCE at the re-orientations"),
             "sa_angles": Port("rad", (None,), "target SA angles"),
             "sadm_angles": Port("rad", (None,), "target SADM angles"),
             "count": Port("1", (), "number of re-orientations after NSH entry"),
             "half_window": Port("rad", (), "|SSCE - SA angle| allowed"),
             "step": Port("rad", (), "SA angle change per re-orientation"),
             "table": Port("1", (), "dates, SSCE and SA angles, one line each", kind="string"),
             "sa_angle_series": Port("rad", (None,), "SA angle held at each date of the series")},
)
def sa_reorientation_plan(times, ssce, dead_band_width, g4_max=G4_MAX_RAD, y_axis_north=True, initial_sa_angle=None,
                          start_utc=None, strategy="seed") -> ReorientationPlan:
    """Dates at which the SA must be re-oriented in NSH, and the SA angle each time (RO-MMT-TN-2180 §7.2.2).

    With ``a = theta_G4max - sqrt(2) dtheta / 2``, the SA angle ``theta`` is valid while
    ``|SSCE - theta| <= a``.  When SSCE reaches ``theta + a`` (rising) the arrays are turned to
    ``theta_f = SSCE + a`` (the seed's ``SSCE = theta_f - sqrt(2) dtheta / 2 + theta_G4max``), when it
    reaches ``theta - a`` (falling) to ``SSCE - a``: each time by ``2 a = |sqrt(2) dtheta - 2 theta_G4|``.
    At NSH entry the arrays are set, unless ``initial_sa_angle`` is given, at the far edge in the
    direction the SSCE first moves (``SSCE_0 + a`` rising, ``SSCE_0 - a`` falling), the longest
    time before the first intervention.  A date is interpolated linearly between the two samples
    around the crossing.

    Parameters
    ----------
    times : array_like, shape (N,), s
        Strictly increasing dates (e.g. seconds from the arc start).
    ssce : array_like, shape (N,), rad
        Sun - S/C - Earth angle at those dates (:func:`ssce_angles`).
    dead_band_width : float, rad
        Full width of the Earth-pointing dead-band (must be admissible).
    y_axis_north : bool
        Side of the Y axis (sign of the SADM angle).
    initial_sa_angle : float, rad, optional
        SA angle already set at the first date (then |SSCE_0 - angle| <= a is required).
    start_utc : str, optional
        UTC of ``times == 0``: the table then gives UTC dates.
    strategy : {"seed", "lookahead"}
        "seed": the rule above, which assumes the SSCE keeps drifting the same way; "lookahead"
        (fcp's addition): each orientation is the middle of the longest stretch of the series ahead
        whose SSCE range fits in the window ``2 a``, which avoids turning the arrays back and forth
        around an SSCE extremum (greedy interval covering: the fewest re-orientations).

    Raises
    ------
    AlgorithmInputError
        Dead-band not admissible, fewer than 2 samples, non-increasing times, NaN, an SSCE step
        between two samples larger than one SA step (sample the arc more finely), a given
        initial angle outside the window.
    """
    t = np.asarray(times, dtype=float)
    angle = np.asarray(ssce, dtype=float)
    if t.ndim != 1 or t.size < 2 or angle.shape != t.shape:
        raise AlgorithmInputError(f"times, ssce: expected two series of the same length N >= 2, got shapes {t.shape} and {angle.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(angle))):
        raise AlgorithmInputError("times, ssce: expected finite values, found NaN or infinity (fill the gaps of the arc)")
    bad = np.flatnonzero(np.diff(t) <= 0.0)
    if bad.size:
        raise AlgorithmInputError(f"times: expected strictly increasing dates, got {t[bad[0] + 1]:g} s after {t[bad[0]]:g} s "
                                  f"(sample {bad[0] + 1})")
    band = dead_band_admissibility(dead_band_width, g4_max)
    if not band.admissible:
        raise AlgorithmInputError(
            f"dead_band_width: expected a width below sqrt(2) x theta_G4max = {math.degrees(band.limit_width):.2f} deg "
            f"(+-{math.degrees(band.limit_width) / 2:.2f} deg), got {math.degrees(band.width):.2f} deg: the pointing "
            "excursion alone would reach the G4 surveillance (seed 000 §7.2.1; +-5 deg is recommended)")
    a = band.margin
    step = 2.0 * a
    jumps = np.abs(np.diff(angle))
    if np.any(jumps >= step):
        k = int(np.argmax(jumps >= step))
        raise AlgorithmInputError(
            f"ssce: the angle changes by {math.degrees(float(jumps[k])):.2f} deg between {t[k]:g} s and {t[k + 1]:g} s, "
            f"more than one SA step ({math.degrees(step):.2f} deg): sample the arc more finely")
    sign = 1.0 if bool(y_axis_north) else -1.0
    if strategy not in ("seed", "lookahead"):
        raise AlgorithmInputError(f"strategy: expected 'seed' or 'lookahead', got {strategy!r}")
    if initial_sa_angle is None and strategy == "lookahead":
        theta = _lookahead(angle, 0, float(angle[0]), step)
    elif initial_sa_angle is None:
        moving = np.flatnonzero(np.abs(angle - angle[0]) > 1e-12)
        rising = True if moving.size == 0 else bool(angle[moving[0]] > angle[0])
        theta = float(angle[0] + (a if rising else -a))
    else:
        theta = float(initial_sa_angle)
        if abs(float(angle[0]) - theta) > a + 1e-12:
            raise AlgorithmInputError(
                f"initial_sa_angle: {math.degrees(theta):.2f} deg leaves the Sun {math.degrees(abs(angle[0] - theta)):.2f} deg "
                f"from the SA normal at the first date, beyond the {math.degrees(a):.2f} deg the dead-band leaves "
                "(re-orient at NSH entry)")
    initial = theta
    dates, at, targets = [], [], []
    for k in range(1, t.size):
        for edge, direction in ((theta + a, 1.0), (theta - a, -1.0)):
            if (angle[k] - edge) * direction > 0.0:
                fraction = (edge - angle[k - 1]) / (angle[k] - angle[k - 1])
                dates.append(float(t[k - 1] + fraction * (t[k] - t[k - 1])))
                at.append(float(edge))
                theta = float(edge + direction * a) if strategy == "seed" else _lookahead(angle, k, float(edge), step)
                targets.append(theta)
                break
    lines = [_table_line("NSH entry", float(t[0]), float(angle[0]), initial, start_utc)]
    lines += [_table_line(f"re-orientation {n}", d, s, x, start_utc) for n, (d, s, x) in enumerate(zip(dates, at, targets), 1)]
    targets_array = np.array(targets)
    held = np.full(t.size, initial)
    for date, target in zip(dates, targets):
        held[t > date] = target
    return ReorientationPlan(initial, np.array(dates), np.array(at), targets_array, sign * targets_array, sign * initial,
                             len(dates), a, step, "\n".join(lines), held)


def _table_line(what: str, date_s: float, ssce: float, sa: float, start_utc) -> str:
    if start_utc is not None:
        from fcp.algorithms import timescales

        try:
            start = timescales.utc_seconds(timescales.parse_utc(start_utc))
        except timescales.UtcError as exc:
            raise AlgorithmInputError(f"start_utc: {exc}") from None
        when = timescales.format_utc(start + date_s)[:16] + "Z"
    else:
        when = f"{date_s:.0f} s"
    return f"{what}: {when} (day {date_s / 86400.0:.1f}), SSCE {math.degrees(ssce):.2f} deg, SA angle {math.degrees(sa):.2f} deg"
