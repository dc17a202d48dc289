"""Pointing of the solar arrays (SADM) and of the high gain antenna (APME) at a given attitude.

Used by FCP-AC0410 "SADE Rotation and Hold" and FCP-AC0450 "APME Rotation and Hold" (RO-MMT-TN-2180
§4.2.2.5): when a slew would take the SADMs or the HGA out of autonomous tracking or into a
prohibited zone, they are driven off-line to the target angles of the end-of-slew attitude.

Conventions (representative: the seeds give no mechanism frames; stated here once):

* the attitude quaternion ``q`` (scalar first) is the S/C body frame with respect to J2000, so a
  J2000 direction ``u`` has body components ``to_matrix(q).T @ u``;
* SADM: the SA rotate about the S/C +Y axis; at SA angle 0 the SA normal is +X (canonical position,
  RO-MMT-TN-2180 §14.2.1).  A rotation by ``beta`` about +Y takes the normal to
  ``(cos beta, 0, -sin beta)``, so the angle facing the Sun direction ``s`` (body frame) is
  ``beta = atan2(-s_z, s_x)``; what remains is the solar aspect angle ``asin(|s_y|)`` out of the SA
  rotation plane, the angle the SA-mounted Sun sensor sees (limit 10 deg, §4.2.2.5);
* HGA: azimuth about +Z from +X towards +Y, elevation from the XY plane towards +Z:
  ``az = atan2(d_y, d_x)``, ``el = asin(d_z)`` for the Earth direction ``d`` (body frame).  With the
  Earth in the S/C XZ plane the azimuth is 0 and only the elevation drive moves (RO-MMT-TN-2180 §8.2.1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import direction
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import to_matrix


@dataclass(frozen=True)
class SolarArrayPointing:
    angle: float  # rad, SA rotation about +Y facing the Sun, in (-pi, pi]
    solar_aspect_angle: float  # rad, Sun elevation out of the SA rotation plane


@dataclass(frozen=True)
class AntennaPointing:
    azimuth: float  # rad, in (-pi, pi]
    elevation: float  # rad, in [-pi/2, pi/2]


@dataclass(frozen=True)
class ZoneMargin:
    inside: bool  # the angle is inside a prohibited zone
    margin: float  # rad, distance to the nearest zone edge (negative inside)
    zone: tuple[float, float] | None  # the nearest zone (rad)


# the wording pointing gives the shared direction check (tests/algorithms/test_pointing.py)
_NOT_A_VECTOR = "{name}: expected a finite 3-vector (J2000), got shape {shape}"
_unit = partial(direction, wrong_shape=_NOT_A_VECTOR, not_finite=_NOT_A_VECTOR, smallest=1e-12,
                zero="{name}: the direction is the zero vector: give a direction, e.g. the S/C-to-Sun unit vector")


def body_direction(q_attitude, direction_j2000) -> np.ndarray:
    """Body-frame components of a J2000 direction at attitude ``q_attitude`` (unit vector)."""
    return to_matrix(q_attitude).T @ _unit("direction", direction_j2000)


_ATTITUDE = Port("1", (4,), "attitude quaternion of the S/C body frame wrt J2000, scalar first")


@declare(
    summary="SA rotation angle facing the Sun at an attitude, and the remaining solar aspect angle",
    reference="seed 000 §4.2.2.5 (FCP-AC0410); SADM frame representative",
    inputs={"q_attitude": _ATTITUDE, "sun_direction": Port("1", (3,), "S/C-to-Sun direction, J2000")},
    outputs={"angle": Port("rad", (), "SA rotation about +Y (0: SA normal along +X)"),
             "solar_aspect_angle": Port("rad", (), "Sun angle out of the SA rotation plane")},
)
def solar_array_angle(q_attitude, sun_direction) -> SolarArrayPointing:
    """SA rotation angle facing the Sun at attitude ``q_attitude`` (see the module conventions).

    Raises AlgorithmInputError when the Sun is along +-Y: every SA angle then sees it edge-on.
    """
    s = body_direction(q_attitude, _unit("sun_direction", sun_direction))
    in_plane = math.hypot(s[0], s[2])
    if in_plane < 1e-6:
        raise AlgorithmInputError("sun_direction: the Sun is along the SADM axis (S/C Y) at this attitude: "
                                  "no SA angle faces it; choose another attitude")
    return SolarArrayPointing(math.atan2(-s[2], s[0]), math.asin(min(1.0, abs(s[1]))))


@declare(
    summary="HGA azimuth and elevation pointing at the Earth at an attitude",
    reference="seed 000 §4.2.2.5 (FCP-AC0450), §8.2.1; APME frame representative",
    inputs={"q_attitude": _ATTITUDE, "earth_direction": Port("1", (3,), "S/C-to-Earth direction, J2000")},
    outputs={"azimuth": Port("rad", (), "about +Z from +X towards +Y"),
             "elevation": Port("rad", (), "from the XY plane towards +Z")},
)
def antenna_angles(q_attitude, earth_direction) -> AntennaPointing:
    """HGA azimuth and elevation pointing at the Earth at attitude ``q_attitude``."""
    d = body_direction(q_attitude, _unit("earth_direction", earth_direction))
    return AntennaPointing(math.atan2(d[1], d[0]), math.asin(max(-1.0, min(1.0, d[2]))))


@declare(
    summary="Margin of an angle to prohibited zones (modulo 2 pi)",
    reference="seed 000 §4.2.2.5",
    inputs={"angle": Port("rad", (), "mechanism angle"),
            "zones": Port("rad", (None, 2), "prohibited zones [low, high]")},
    outputs={"inside": Port("1", (), "inside a prohibited zone", kind="bool"),
             "margin": Port("rad", (), "distance to the nearest zone edge, negative inside")},
)
def zone_margin(angle: float, zones) -> ZoneMargin:
    """Margin of ``angle`` (rad) to prohibited zones ``[[low, high], ...]`` (rad, low < high).

    Angles are compared modulo 2 pi (a zone [170 deg, 190 deg] covers -170 deg).  The margin is the
    distance to the nearest edge: positive outside every zone, negative inside one.
    """
    zones = np.asarray(zones, dtype=float).reshape(-1, 2)
    if zones.size == 0:
        return ZoneMargin(False, math.inf, None)
    if np.any(zones[:, 1] <= zones[:, 0]):
        raise AlgorithmInputError(f"zones: each zone is [low, high] with low < high, got {zones.tolist()}")
    best: ZoneMargin | None = None
    for low, high in zones:
        centre, half = (low + high) / 2.0, (high - low) / 2.0
        offset = abs(math.remainder(angle - centre, 2.0 * math.pi))
        margin = offset - half
        candidate = ZoneMargin(bool(margin < 0.0), float(margin), (float(low), float(high)))
        if best is None or candidate.margin < best.margin:
            best = candidate
    return best
