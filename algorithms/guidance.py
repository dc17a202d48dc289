"""Autonomous attitude guidance laws the ground reproduces (RO-MMT-TN-2180 §2, §3, §8).

* :func:`reference_attitude` — the attitude the on-board guidance holds for a choice of guiding
  options (pointed body "Earth"/"Sun", Y perpendicular to the "ecliptic" or to the "SSCE" plane,
  North/South), exactly the on-board formula of §3.3.3.1 with its first-order misalignment
  correction (steps 4-5): the ground commands the quaternion the guidance itself will compute, so
  that a transition (e.g. NM/WDP or GSP -> GSEP) starts without a jump;
* :func:`guiding_option_restrictions` — which combinations §3.2 allows at a date, with the reason
  and the margin of each restriction;
* :func:`shm_min_earth_distance` — §2: the smallest S/C-Earth distance above which the SHM may
  point the Earth over an orbital arc (Sun never more than 5 deg out of the S/C XZ plane);
* :func:`spm_entry_attitude` — §8: the attitude at SpM entry (max-inertia axis on the spin
  direction, Earth in the S/C XZ plane).

Conventions (those of :mod:`fcp.algorithms.quaternion`): quaternions scalar first; ``Q_att`` is the attitude of the S/C
frame with respect to J2000, ``to_matrix(Q_att) == [X_sc Y_sc Z_sc]`` (columns: the S/C axes in
J2000), built with :func:`fcp.algorithms.quaternion.mat2qua` as the seed's step 7.  Directions are
J2000; ``earth_to_sc`` and ``sun_to_sc`` point *from* the body *to* the S/C (the seed's E_i, S_i):
the S/C-to-Earth direction is ``-earth_to_sc``.  They need not be unit vectors (positions in km are
normalised here).  Angles in rad, distances in km (the unit of the ephemerides, RO-MMT-TN-2180 §5).

The TC segment tables that used to live here are :mod:`fcp.algorithms.guidance_segments`; their
names are still importable from this module.  The guidance law itself (the limits, the input
checks, :func:`reference_attitude`, :func:`sun_out_of_xz_angle`, :func:`ssce_angle`) is
:mod:`fcp.algorithms._guidance_law`, importable from here; this module is the entry point.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from fcp.algorithms._guidance_law import (AU_KM, DEGENERATE_SINE, SHM_DEFAULT_MIN_EARTH_DISTANCE_AU,
                                          SSCE_MIN_ANGLE_RAD, SSCE_MIN_EARTH_DISTANCE_KM, SUN_ASPECT_SURVEILLANCE_RAD,
                                          SUN_OUT_OF_XZ_LIMIT_RAD, _OPTION_PORTS, _X_OPTIONS, _Y_OPTIONS,
                                          _first_order_frame, _normalised, _option, _vector, reference_attitude,
                                          ssce_angle, sun_out_of_xz_angle)
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import mat2qua, to_matrix  # noqa: F401 (importable from here as before)

__all__ = ["SSCE_MIN_ANGLE_RAD", "SSCE_MIN_EARTH_DISTANCE_KM", "SUN_OUT_OF_XZ_LIMIT_RAD",
           "SUN_ASPECT_SURVEILLANCE_RAD", "SHM_DEFAULT_MIN_EARTH_DISTANCE_AU", "AU_KM",
           "DEGENERATE_SINE", "reference_attitude", "sun_out_of_xz_angle", "ssce_angle",
           "Restriction", "GuidingOption", "GuidingOptionRestrictions", "guiding_option_restrictions",
           "ShmEarthDistance", "shm_min_earth_distance", "shm_default_threshold", "spm_entry_attitude",
           "max_inertia_axis"]


# ---------------------------------------------------------------- §3.2

# how guiding_option_restrictions' outputs are read from its result (its declaration's extract)
def _option_field(x_option: str, y_option: str, field_name: str) -> Callable[[Any], Any]:
    return lambda result: getattr(result.option(x_option, y_option), field_name)


def _restriction(name: str, field_name: str = "margin") -> Callable[[Any], Any]:
    def select(result):
        for option in result.options:
            for restriction in option.restrictions:
                if restriction.name == name:
                    return getattr(restriction, field_name)
        raise KeyError(name)

    return select


def _option_reasons(result) -> str:
    def margin(r) -> str:
        scale, unit = (57.29577951308232, "deg") if r.unit == "rad" else (1.0, r.unit)
        text = f"margin {r.margin * scale:.3f} {unit}"
        return text + (f", hard margin {r.hard_margin * scale:.3f} {unit}" if r.hard_margin is not None else "")

    return " | ".join(
        f"{o.x_axis_option}+{o.y_axis_option}: {'ALLOWED' if o.allowed else 'FORBIDDEN'} ("
        + ("; ".join(f"{r.reason}, {margin(r)}" for r in o.restrictions) or "no restriction") + ")"
        for o in result.options)


_COMBINATIONS = (("Earth", "ecliptic"), ("Earth", "SSCE"), ("Sun", "ecliptic"), ("Sun", "SSCE"))


@dataclass(frozen=True)
class Restriction:
    """One §3.2 restriction evaluated at a date.

    ``margin`` is positive when the restriction is met (``value - limit`` for a minimum,
    ``limit - value`` for a maximum), in ``unit``; ``hard_margin`` is the margin to the surveillance
    limit where the seed gives one (the out-of-XZ Sun angle: 10 deg), else None.
    """

    name: str  # 'ssce_angle' | 'earth_distance' | 'sun_out_of_xz'
    value: float
    limit: float
    unit: str  # 'rad' | 'km'
    kind: str  # 'minimum' | 'maximum'
    margin: float
    satisfied: bool
    reason: str
    hard_limit: float | None = None
    hard_margin: float | None = None


@dataclass(frozen=True)
class GuidingOption:
    """One combination of guiding options: allowed, or forbidden with its reasons."""

    x_axis_option: str
    y_axis_option: str
    allowed: bool
    restrictions: tuple[Restriction, ...]
    reason: str  # 'allowed' or the reasons of the failed restrictions, joined by '; '

    @property
    def margin(self) -> float | None:
        """The smallest margin of the angle restrictions (rad), None when none applies."""
        angles = [r.margin for r in self.restrictions if r.unit == "rad"]
        return min(angles) if angles else None


@dataclass(frozen=True)
class GuidingOptionRestrictions:
    """Every combination of §3.2 at a date, and the geometry it was judged on."""

    options: tuple[GuidingOption, ...]  # (Earth, ecliptic), (Earth, SSCE), (Sun, ecliptic), (Sun, SSCE)
    ssce_angle: float  # rad
    earth_distance_km: float
    sun_out_of_xz: float  # rad, with "Earth" + "ecliptic"
    date: str | None = None

    def option(self, x_axis_option: str, y_axis_option: str) -> GuidingOption:
        x = _option("x_axis_option", x_axis_option, _X_OPTIONS)
        y = _option("y_axis_option", y_axis_option, _Y_OPTIONS)
        return next(o for o in self.options if (o.x_axis_option, o.y_axis_option) == (x, y))

    def table(self) -> list[dict]:
        """One row per combination: options, allowed, reason, margins (deg / km), for reports."""
        rows = []
        for o in self.options:
            row = {"x_axis_option": o.x_axis_option, "y_axis_option": o.y_axis_option,
                   "allowed": o.allowed, "reason": o.reason}
            for r in o.restrictions:
                scale = math.degrees(1.0) if r.unit == "rad" else 1.0
                unit = "deg" if r.unit == "rad" else r.unit
                row[f"{r.name}_margin_{unit}"] = r.margin * scale
                if r.hard_margin is not None:
                    row[f"{r.name}_hard_margin_{unit}"] = r.hard_margin * scale
            rows.append(row)
        return rows


@declare(
    summary="Allowed / forbidden guiding-option combinations at a date, with reasons and margins",
    reference="seed 000 §3.2",
    inputs={"earth_to_sc_km": Port("km", (3,), "Earth->S/C position, J2000"),
            "sun_to_sc": Port("km", (3,), "Sun->S/C position (or direction), J2000"),
            "ecliptic_normal": Port("1", (3,), "ecliptic North, J2000"),
            "pointed_axis": _OPTION_PORTS["pointed_axis"], "y_axis_north": _OPTION_PORTS["y_axis_north"],
            "min_ssce_angle": Port("rad", (), "smallest Sun-S/C-Earth angle for SSCE (2 deg)"),
            "min_ssce_earth_distance_km": Port("km", (), "smallest Earth distance for SSCE (40,000 km)"),
            "max_sun_out_of_xz": Port("rad", (), "largest Sun angle out of the XZ plane, Earth+ecliptic (5 deg)"),
            "sun_surveillance_limit": Port("rad", (), "Sun aspect angle surveillance (10 deg)"),
            "date": Port("s", (), "date of the geometry (UTC), for messages", kind="utc")},
    outputs={
        "ssce_angle": Port("rad", (), "Sun-S/C-Earth angle"),
        "earth_distance_km": Port("km", (), "S/C-Earth distance"),
        "sun_out_of_xz": Port("rad", (), "Sun angle out of the S/C XZ plane with Earth+ecliptic"),
        **{f"{x.lower()}_{y.lower()}_allowed": Port("1", (), f"{x} pointed + {y}: allowed", kind="bool")
           for x, y in _COMBINATIONS},
        "ssce_angle_margin": Port("rad", (), "SSCE angle (from 0/180 deg) minus its minimum"),
        "earth_distance_margin": Port("km", (), "Earth distance minus the SSCE minimum"),
        "sun_out_of_xz_margin": Port("rad", (), "5 deg minus the out-of-XZ Sun angle"),
        "sun_out_of_xz_hard_margin": Port("rad", (), "10 deg (surveillance) minus the out-of-XZ Sun angle"),
        "reasons": Port("1", (), "every combination with its verdict and reason", kind="string"),
    },
    extract={
        **{f"{x.lower()}_{y.lower()}_allowed": _option_field(x, y, "allowed") for x, y in _COMBINATIONS},
        "ssce_angle_margin": _restriction("ssce_angle"), "earth_distance_margin": _restriction("earth_distance"),
        "sun_out_of_xz_margin": _restriction("sun_out_of_xz"),
        "sun_out_of_xz_hard_margin": _restriction("sun_out_of_xz", "hard_margin"),
        "reasons": _option_reasons,
    },
)
def guiding_option_restrictions(earth_to_sc_km, sun_to_sc, ecliptic_normal, pointed_axis=(1.0, 0.0, 0.0),
                                y_axis_north=True, min_ssce_angle=SSCE_MIN_ANGLE_RAD,
                                min_ssce_earth_distance_km=SSCE_MIN_EARTH_DISTANCE_KM,
                                max_sun_out_of_xz=SUN_OUT_OF_XZ_LIMIT_RAD,
                                sun_surveillance_limit=SUN_ASPECT_SURVEILLANCE_RAD,
                                date=None) -> GuidingOptionRestrictions:
    """Allowed and forbidden guiding-option combinations in NM/GSEP, GLEP and NSH (RO-MMT-TN-2180 §3.2).

    * "SSCE" (with either pointed body) is forbidden when the Sun-S/C-Earth plane is ill defined,
      Sun-S/C-Earth angle below ``min_ssce_angle`` (2 deg, §3.2.1), and when the Earth is closer
      than ``min_ssce_earth_distance_km`` (40,000 km, §3.2.2: the plane turns too fast).  The plane
      is equally undefined when the S/C is between the Sun and the Earth (angle near 180 deg), so the
      test is on ``min(angle, 180 deg - angle)``; the seed, written for a S/C outside the Earth's
      orbit, names the small angle only.
    * "Earth" + "ecliptic" is forbidden when the Sun is more than ``max_sun_out_of_xz`` (5 deg,
      IFPA-800) out of the S/C XZ plane at the :func:`reference_attitude` of that combination; the
      margin to the 10 deg Sun aspect surveillance is given as the hard margin.
    * "Sun" + "ecliptic" has no restriction (§3.2.2: the only solution near the Earth).

    Parameters
    ----------
    earth_to_sc_km : array_like, shape (3,), km
        Earth->S/C position, J2000 (its norm is the Earth distance).
    sun_to_sc : array_like, shape (3,)
        Sun->S/C direction or position, J2000.
    ecliptic_normal : array_like, shape (3,)
        Ecliptic North, J2000.
    pointed_axis, y_axis_north
        As :func:`reference_attitude` (the out-of-XZ angle does not depend on North/South).
    min_ssce_angle, max_sun_out_of_xz, sun_surveillance_limit : float, rad
    min_ssce_earth_distance_km : float, km
    date : str, optional
        Date of the geometry, named in messages and reasons.

    Returns
    -------
    GuidingOptionRestrictions
    """
    earth = np.asarray(earth_to_sc_km, dtype=float)
    e = _vector("earth_to_sc_km", earth, date)
    distance = float(np.linalg.norm(earth))
    angle = ssce_angle(e, _vector("sun_to_sc", sun_to_sc, date))
    plane_angle = min(angle, math.pi - angle)
    ssce_restrictions = (
        Restriction("ssce_angle", plane_angle, float(min_ssce_angle), "rad", "minimum",
                    plane_angle - float(min_ssce_angle), plane_angle >= float(min_ssce_angle),
                    f"Sun-S/C-Earth angle {math.degrees(angle):.3f} deg "
                    f"{'within' if plane_angle < float(min_ssce_angle) else 'beyond'} "
                    f"{math.degrees(float(min_ssce_angle)):g} deg of 0/180 deg: the SSCE plane is "
                    f"{'ill' if plane_angle < float(min_ssce_angle) else 'well'} defined (seed 000 §3.2.1)"),
        Restriction("earth_distance", distance, float(min_ssce_earth_distance_km), "km", "minimum",
                    distance - float(min_ssce_earth_distance_km), distance >= float(min_ssce_earth_distance_km),
                    f"Earth distance {distance:.0f} km "
                    f"{'below' if distance < float(min_ssce_earth_distance_km) else 'above'} "
                    f"{float(min_ssce_earth_distance_km):.0f} km"
                    f"{': the SSCE plane turns too fast to be held' if distance < float(min_ssce_earth_distance_km) else ''}"
                    " (seed 000 §3.2.2)"),
    )
    q_earth_ecliptic = reference_attitude(pointed_axis, "Earth", "ecliptic", y_axis_north, e, sun_to_sc,
                                          ecliptic_normal, date=date)
    out_of_xz = sun_out_of_xz_angle(q_earth_ecliptic, sun_to_sc)
    limit, hard = float(max_sun_out_of_xz), float(sun_surveillance_limit)
    xz = Restriction("sun_out_of_xz", out_of_xz, limit, "rad", "maximum", limit - out_of_xz, out_of_xz <= limit,
                     f"Sun {math.degrees(out_of_xz):.3f} deg out of the S/C XZ plane "
                     f"({'above' if out_of_xz > limit else 'within'} {math.degrees(limit):g} deg, IFPA-800; "
                     f"surveillance at {math.degrees(hard):g} deg, seed 000 §3.2.1)",
                     hard_limit=hard, hard_margin=hard - out_of_xz)
    options = []
    for x_option in _X_OPTIONS:
        for y_option in _Y_OPTIONS:
            applicable: tuple[Restriction, ...] = ()
            if y_option == "SSCE":
                applicable = ssce_restrictions
            elif x_option == "Earth":
                applicable = (xz,)
            failed = [r.reason for r in applicable if not r.satisfied]
            options.append(GuidingOption(x_option, y_option, not failed, applicable,
                                         "; ".join(failed) if failed else "allowed"))
    return GuidingOptionRestrictions(tuple(options), angle, distance, out_of_xz, date)


# ---------------------------------------------------------------- §2

@dataclass(frozen=True)
class ShmEarthDistance:
    """§2 over an orbital arc with "Earth" + "ecliptic" (the SHM options beyond the threshold)."""

    threshold_km: float  # smallest distance beyond which the Sun stays within the limit (0: every date)
    threshold_au: float
    distance_km: np.ndarray  # (N,) Earth-S/C distance at each date
    sun_out_of_xz: np.ndarray  # (N,) rad, Sun angle out of the S/C XZ plane
    violating: np.ndarray  # (N,) bool, out-of-XZ angle above the limit
    worst_beyond_threshold: float  # rad, largest out-of-XZ angle at dates beyond the threshold
    limiting_index: int  # index of the date setting the threshold (-1 when none)
    covered_by_default: bool  # threshold <= the on-board default (0.9 AU)
    limiting_times: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (0,) or (1,): ``times`` of the limiting date, when given


@declare(
    summary="Minimum S/C-Earth distance for Earth pointing in SHM over an arc (Sun within 5 deg of XZ)",
    reference="seed 000 §2.2",
    inputs={"earth_to_sc_km": Port("km", (None, 3), "Earth->S/C positions over the arc, J2000"),
            "sun_to_sc": Port("km", (None, 3), "Sun->S/C positions over the arc, J2000"),
            "ecliptic_normal": Port("1", (3,), "ecliptic North, J2000"),
            "pointed_axis": _OPTION_PORTS["pointed_axis"], "y_axis_north": _OPTION_PORTS["y_axis_north"],
            "max_sun_out_of_xz": Port("rad", (), "largest Sun angle out of the XZ plane (5 deg)"),
            "default_au": Port("au", (), "on-board default threshold (0.9 AU)"),
            "times": Port("s", (None,), "dates of the samples (s from the arc start), for the marker")},
    outputs={"threshold_km": Port("km", (), "smallest distance beyond which the Sun stays within the limit"),
             "threshold_au": Port("au", (), "the same in AU"),
             "distance_km": Port("km", (None,), "Earth-S/C distance at each date"),
             "sun_out_of_xz": Port("rad", (None,), "Sun angle out of the S/C XZ plane at each date"),
             "worst_beyond_threshold": Port("rad", (), "largest out-of-XZ angle beyond the threshold"),
             "covered_by_default": Port("1", (), "threshold within the on-board default", kind="bool"),
             "limiting_times": Port("s", (None,), "date setting the threshold (none when no date violates)")},
)
def shm_min_earth_distance(earth_to_sc_km, sun_to_sc, ecliptic_normal, pointed_axis=(1.0, 0.0, 0.0),
                           y_axis_north=True, max_sun_out_of_xz=SUN_OUT_OF_XZ_LIMIT_RAD,
                           default_au=SHM_DEFAULT_MIN_EARTH_DISTANCE_AU, dates=None, times=None) -> ShmEarthDistance:
    """Minimum S/C-Earth distance for Earth pointing in SHM over an arc (RO-MMT-TN-2180 §2.2).

    The SHM always uses "ecliptic" and points the Earth beyond the threshold, the Sun otherwise.
    The threshold is the smallest distance ``d`` such that at every date of the arc with an Earth
    distance above ``d`` the Sun is at most ``max_sun_out_of_xz`` (5 deg) out of the S/C XZ plane:
    the largest distance among the dates where the angle exceeds the limit (0 when none does; at
    the limiting date itself the S/C points the Sun, the threshold being "higher than", §2.2.1).
    §2.2.2 reads it as the distance at the date after which (or until which) the angle stays below
    5 deg; this definition also covers arcs where the angle crosses 5 deg several times.

    Parameters
    ----------
    earth_to_sc_km : array_like, shape (N, 3), km
        Earth->S/C positions over the arc (J2000).
    sun_to_sc : array_like, shape (N, 3)
        Sun->S/C directions or positions.
    ecliptic_normal : array_like, shape (3,) or (N, 3)
        Ecliptic North, J2000.
    default_au : float, au
        The on-board default (0.9 AU, §2.2.2) the threshold is compared with.
    dates : sequence of str, optional
        The dates of the samples (UTC), named in messages.
    times : array_like, shape (N,), s, optional
        The dates as numbers (e.g. s from the arc start): ``limiting_times`` then holds the one
        that sets the threshold (for a plot marker).

    Returns
    -------
    ShmEarthDistance
    """
    earth = np.asarray(earth_to_sc_km, dtype=float)
    sun = np.asarray(sun_to_sc, dtype=float)
    if earth.ndim != 2 or earth.shape[1] != 3 or earth.shape[0] < 2:
        raise AlgorithmInputError(f"earth_to_sc_km: expected shape (N, 3) with N >= 2 (an arc), got {earth.shape}")
    if sun.shape != earth.shape:
        raise AlgorithmInputError(f"sun_to_sc: expected shape {earth.shape} like earth_to_sc_km, got {sun.shape}")
    normal = np.broadcast_to(np.asarray(ecliptic_normal, dtype=float), earth.shape)
    n = earth.shape[0]
    names = list(dates) if dates is not None else [f"sample {k}" for k in range(n)]
    angles = np.empty(n)
    for k in range(n):
        q = reference_attitude(pointed_axis, "Earth", "ecliptic", y_axis_north, earth[k], sun[k], normal[k],
                               date=names[k])
        angles[k] = sun_out_of_xz_angle(q, sun[k])
    distance = np.linalg.norm(earth, axis=1)
    violating = angles > float(max_sun_out_of_xz)
    if np.any(violating):
        limiting = int(np.flatnonzero(violating)[np.argmax(distance[violating])])
        threshold = float(distance[limiting])
    else:
        limiting, threshold = -1, 0.0
    beyond = distance > threshold
    worst = float(np.max(angles[beyond])) if np.any(beyond) else 0.0
    marks = np.zeros(0)
    if times is not None:
        t = np.asarray(times, dtype=float)
        if t.shape != (n,):
            raise AlgorithmInputError(f"times: expected shape ({n},) like the positions, got {t.shape}")
        marks = t[[limiting]] if limiting >= 0 else np.zeros(0)
    return ShmEarthDistance(threshold, threshold / AU_KM, distance, angles, violating, worst, limiting,
                            bool(threshold / AU_KM <= float(default_au)), marks)


def shm_default_threshold(arc_thresholds_au, margin_au=0.1, resolution_au=0.1) -> float:
    """The on-board default covering every arc (RO-MMT-TN-2180 §2.2.2): the largest per-arc threshold
    plus ``margin_au``, rounded up to ``resolution_au``.  With the seed's arcs (0.29, 0.14 and
    0.8 AU) this gives its 0.9 AU.  The margin and the rounding are fcp's reading of "the upper
    value ... is set to 0.9 AU" (the seed states no rule; representative)."""
    values = np.asarray(arc_thresholds_au, dtype=float)
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)) or np.any(values < 0):
        raise AlgorithmInputError(f"arc_thresholds_au: expected one finite threshold >= 0 per arc, got {values.tolist()}")
    steps = (float(values.max()) + float(margin_au)) / float(resolution_au)
    return math.ceil(round(steps, 9)) * float(resolution_au)


# ---------------------------------------------------------------- §8

@declare(
    summary="Attitude at SpM entry: max-inertia axis on the spin direction, Earth in the S/C XZ plane",
    reference="seed 000 §8.2.3",
    inputs={"max_inertia_axis": Port("1", (3,), "ground-estimated axis of maximum inertia, S/C frame"),
            "spin_direction": Port("1", (3,), "commanded spin direction, J2000"),
            "sc_to_earth": Port("1", (3,), "S/C->Earth unit direction, J2000"),
            "date": Port("s", (), "date of the geometry (UTC), for messages", kind="utc")},
    outputs={"q_att": Port("1", (4,), "attitude to command at SpM entry, wrt J2000, scalar first")},
)
def spm_entry_attitude(max_inertia_axis, spin_direction, sc_to_earth, date=None) -> np.ndarray:
    """Attitude to command at SpM entry (RO-MMT-TN-2180 §8.2.3).

    1. ``X_p = D_i``: the ground-estimated maximum-inertia axis ``[x, y, z]`` (S/C frame) must
       point along the commanded spin direction;
    2. ``Y = E_i x D_i``, normalised: Y perpendicular to the Earth - S/C - spin direction plane, so
       that the Earth is in the S/C XZ plane (HGA on one drive, azimuth ~0);
    3. ``Y = (1 - y^2/2) Y + y X_p``, normalised (first-order misalignment correction);
    4. ``X = x X_p - z (X_p x Y) - x y Y``, normalised;
    5. ``Z = X x Y``, normalised;
    6. ``Q_att = mat2qua([X Y Z])``.

    Here ``E_i`` is the S/C->Earth direction (§8.2.2; the opposite of §3's Earth->S/C E_i).  With
    ``Y = E_i x D_i`` and ``Z = X x Y = E_i - D_i (D_i . E_i)`` (for the nominal axis) the Earth lies
    on the +Z side of the spin axis; §8.2.1 expects "the elevation angle negative", which depends on
    the HGA elevation convention the seed does not give (fcp.algorithms.pointing's is representative
    and counts elevation towards +Z), so no sign is imposed here.  The misalignment correction
    (step 3) tilts Y by the principal axis' y component, leaving the Earth off the XZ plane by up to
    that angle.

    Parameters
    ----------
    max_inertia_axis : array_like, shape (3,)
        Principal axis of maximum inertia in the S/C frame (normalised here).
    spin_direction : array_like, shape (3,)
        Commanded inertial spin direction, J2000.
    sc_to_earth : array_like, shape (3,)
        S/C->Earth direction, J2000.
    date : str, optional
        Named in error messages.

    Returns
    -------
    ndarray, shape (4,)
        Attitude of the S/C frame wrt J2000, scalar first.
    """
    p = _vector("max_inertia_axis", max_inertia_axis)
    d = _vector("spin_direction", spin_direction, date)
    earth = _vector("sc_to_earth", sc_to_earth, date)
    y_sc = _normalised("sc_to_earth, spin_direction", np.cross(earth, d),
                       "the Earth direction is parallel to the spin direction", date)
    return _first_order_frame("max_inertia_axis", p, d, y_sc, "seed 000 §8.2.3")


@declare(
    summary="Principal axis of maximum inertia of an inertia matrix, S/C frame",
    reference="seed 000 §8.2.2",
    inputs={"inertia": Port("kg.m^2", (3, 3), "S/C inertia matrix (ground estimate)")},
    outputs={"axis": Port("1", (3,), "unit axis of maximum inertia, towards +X")},
)
def max_inertia_axis(inertia) -> np.ndarray:
    """Principal axis of maximum inertia (S/C frame, unit) of a symmetric inertia matrix (kg.m^2),
    the input ``[x, y, z]`` of :func:`spm_entry_attitude` (RO-MMT-TN-2180 §8.2.2), signed towards +X (+Z if
    it is perpendicular to X).  Refused when the two largest principal inertias are equal within
    1e-9 relative: the axis is then not defined."""
    m = np.asarray(inertia, dtype=float)
    if m.shape != (3, 3) or not np.all(np.isfinite(m)):
        raise AlgorithmInputError(f"inertia: expected a finite 3 x 3 matrix (kg.m^2), got shape {m.shape}")
    if np.max(np.abs(m - m.T)) > 1e-9 * np.max(np.abs(m)):
        raise AlgorithmInputError("inertia: expected a symmetric matrix (I_xy = I_yx, ...); symmetrise the estimate")
    values, vectors = np.linalg.eigh(m)
    if values[0] <= 0.0:
        raise AlgorithmInputError(f"inertia: expected a positive definite matrix, got principal inertias {values.tolist()} kg.m^2")
    if values[2] - values[1] <= 1e-9 * values[2]:
        raise AlgorithmInputError(f"inertia: the two largest principal inertias are equal ({values[1]:.6g}, {values[2]:.6g} kg.m^2): "
                                  "the axis of maximum inertia is not defined")
    axis = vectors[:, 2]
    lead = axis[0] if abs(axis[0]) > 1e-12 else axis[2]
    return axis if lead > 0 else -axis


# ---------------------------------------------------------------- compatibility

_MOVED = ("N_COEFFICIENTS", "GuidanceSegments", "EphemerisSegments", "continuous_quaternions",
          "commanded_attitude", "commanded_rate", "guidance_segments", "ephemeris_segments")


def __getattr__(name: str):
    # The segment tables moved to guidance_segments (issue 9); imported on first use only, so that
    # this module stays light.
    if name in _MOVED:
        from fcp.algorithms import guidance_segments

        return getattr(guidance_segments, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
