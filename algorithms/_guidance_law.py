"""The guidance law of RO-MMT-TN-2180 §3.3.3.1, part of :mod:`fcp.algorithms.guidance` (conventions there;
import from there): the limits of the guiding options, the input checks, the reference attitude
the on-board guidance holds with its first-order misalignment correction, and the angles the
restrictions of §3.2 are made of (Sun out of the S/C XZ plane, Sun-S/C-Earth).
"""
from __future__ import annotations

import math
from functools import partial

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import at, direction
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import mat2qua, to_matrix


#: §3.2.1: the SSCE option is forbidden below a Sun-S/C-Earth angle of typically 2 deg.
SSCE_MIN_ANGLE_RAD = math.radians(2.0)
#: §3.2.2: and below an Earth distance of typically 40,000 km (the SSCE plane turns too fast).
SSCE_MIN_EARTH_DISTANCE_KM = 40_000.0
#: §2.2.1 / §3.2.1 (IFPA-800): Sun at most 5 deg out of the S/C XZ plane with "Earth" + "ecliptic".
SUN_OUT_OF_XZ_LIMIT_RAD = math.radians(5.0)
#: §2.2.1: 10 deg out of the XZ plane triggers the Sun aspect angle surveillance (the hard limit).
SUN_ASPECT_SURVEILLANCE_RAD = math.radians(10.0)
#: §2.2.2: default SHM minimum S/C-Earth distance for Earth pointing, stored on board at launch.
SHM_DEFAULT_MIN_EARTH_DISTANCE_AU = 0.9
#: IAU 2012 astronomical unit (km).
AU_KM = 149_597_870.7
#: A cross product of unit vectors below this (|sin| < 1e-6, 0.2 arcsec) defines no plane: the
#: guidance formulas would divide by ~0 (the on-board one fails the same way, §3.2.2).
DEGENERATE_SINE = 1e-6

_X_OPTIONS = ("Earth", "Sun")
_Y_OPTIONS = ("ecliptic", "SSCE")


# ---------------------------------------------------------------- inputs

# the wording guidance gives the shared direction check (tests/algorithms/test_guidance.py)
_vector = partial(direction, not_numbers="{name}: expected a 3-vector of numbers (J2000), got {value!r}",
                  wrong_shape="{name}: expected a 3-vector [x, y, z] (J2000), got shape {shape}",
                  not_finite="{name}: expected finite numbers, got {values}{at}",
                  zero="{name}: expected a direction, got the zero vector{at} (check the ephemerides at that date)")


def _option(name: str, value, allowed: tuple[str, ...]) -> str:
    for option in allowed:
        if isinstance(value, str) and value.lower() == option.lower():
            return option
    raise AlgorithmInputError(f"{name}: expected one of {', '.join(repr(a) for a in allowed)}, got {value!r}")


def _normalised(name: str, v: np.ndarray, what: str, date) -> np.ndarray:
    norm = float(np.linalg.norm(v))
    if norm < DEGENERATE_SINE:
        raise AlgorithmInputError(f"{name}: {what}{at(date)} (|cross product| = {norm:.3g} < "
                                  f"{DEGENERATE_SINE:g}): no plane is defined; choose the other option")
    return v / norm


_GEOMETRY = {
    "earth_to_sc": Port("km", (3,), "Earth->S/C position (or direction), J2000"),
    "sun_to_sc": Port("km", (3,), "Sun->S/C position (or direction), J2000"),
    "ecliptic_normal": Port("1", (3,), "ecliptic North, J2000"),
}
_OPTION_PORTS = {
    "pointed_axis": Port("1", (3,), "S/C axis pointed at the Earth or the Sun, S/C frame (nominally [1, 0, 0])"),
    "x_axis_option": Port("1", (), "'Earth' or 'Sun'", kind="string"),
    "y_axis_option": Port("1", (), "'ecliptic' or 'SSCE'", kind="string"),
    "y_axis_north": Port("1", (), "Y towards the North (SSCE: E x S) side", kind="bool"),
}


@declare(
    summary="Attitude the autonomous guidance holds for a choice of guiding options (on-board formula)",
    reference="seed 000 §3.3.3.1",
    inputs={**_OPTION_PORTS, **_GEOMETRY, "date": Port("s", (), "date of the geometry (UTC), for messages", kind="utc")},
    outputs={"q_att": Port("1", (4,), "Q_att, S/C frame wrt J2000, scalar first")},
)
def reference_attitude(pointed_axis, x_axis_option, y_axis_option, y_axis_north, earth_to_sc, sun_to_sc,
                       ecliptic_normal, date=None) -> np.ndarray:
    """Attitude held by the autonomous guidance for the selected guiding options (RO-MMT-TN-2180 §3.3.3.1).

    The on-board formula, step by step:

    1. ``u = -E_i`` ("Earth") or ``-S_i`` ("Sun"): the inertial direction the pointed axis must take;
    2. ``Y = (u x Z_ecl) x u`` ("ecliptic": the ecliptic normal projected perpendicular to u, so Y
       is perpendicular to the ecliptic, up to u's latitude) or ``Y = E_i x S_i`` ("SSCE");
    3. ``Y = -Y`` for the South side (``y_axis_north`` false), then normalised;
    4. ``Y = (1 - y^2/2) Y + y u``, normalised: first-order correction for the pointed axis
       ``[x, y, z]`` being off the body XZ plane by y;
    5. ``X = x u - z (u x Y) - x y Y``, normalised;
    6. ``Z = X x Y``, normalised;
    7. ``Q_att = mat2qua([X Y Z])``.

    The correction is first order: the pointed axis lands on ``u`` within ~(y^2 + z^2)/2 rad (exactly
    for [1, 0, 0] and [0, 0, 1]); that residual is the on-board guidance's own and is reproduced,
    not removed.  Like the on-board algorithm, the result is the attitude of a frame whose Y is only
    approximately orthogonal to X for a misaligned axis; it is re-orthonormalised through Z (step 6)
    and :func:`mat2qua` (which accepts orthonormality within 1e-6; the misalignment must stay small,
    a few degrees, as the seed assumes: "nominally [1 0 0]").

    Parameters
    ----------
    pointed_axis : array_like, shape (3,)
        ``[x, y, z]`` S/C-frame components of the unit axis pointed at the Earth or the Sun
        (nominally ``[1, 0, 0]``); normalised here.
    x_axis_option : {"Earth", "Sun"}
    y_axis_option : {"ecliptic", "SSCE"}
    y_axis_north : bool
        Y towards the North side of the plane (for SSCE: the ``E_i x S_i`` side).
    earth_to_sc, sun_to_sc : array_like, shape (3,)
        Earth->S/C and Sun->S/C directions (or positions), J2000.
    ecliptic_normal : array_like, shape (3,)
        Normal to the ecliptic (ecliptic North), J2000.
    date : str, optional
        The date of the geometry (UTC), named in error messages.

    Returns
    -------
    ndarray, shape (4,)
        ``Q_att``, attitude of the S/C frame wrt J2000, scalar first, as :func:`mat2qua` gives it.

    Raises
    ------
    AlgorithmInputError
        Unknown option; for "SSCE" the Earth and Sun directions parallel; for "ecliptic" the
        pointed direction parallel to the ecliptic normal; a misalignment too large for step 5.
    """
    x_option = _option("x_axis_option", x_axis_option, _X_OPTIONS)
    y_option = _option("y_axis_option", y_axis_option, _Y_OPTIONS)
    p = _vector("pointed_axis", pointed_axis)
    e = _vector("earth_to_sc", earth_to_sc, date)
    s = _vector("sun_to_sc", sun_to_sc, date)
    n = _vector("ecliptic_normal", ecliptic_normal, date)
    # Step 1
    u = -e if x_option == "Earth" else -s
    # Step 2
    if y_option == "ecliptic":
        y_sc = np.cross(np.cross(u, n), u)
        what = (f"the {x_option} direction is parallel to the ecliptic normal (pointed axis along the "
                "ecliptic pole)")
        y_sc = _normalised("ecliptic_normal", y_sc, what, date)
    else:
        y_sc = np.cross(e, s)
        y_sc = _normalised("earth_to_sc, sun_to_sc",
                           y_sc, "the Earth and Sun directions are parallel (Sun-S/C-Earth angle 0 or 180 deg)",
                           date)
    # Step 3
    if not bool(y_axis_north):
        y_sc = -y_sc
    # Steps 4 to 7
    return _first_order_frame("pointed_axis", p, u, y_sc, "seed 000 §3.3.3.1")


def _first_order_frame(name: str, p: np.ndarray, u: np.ndarray, y_sc: np.ndarray, section: str) -> np.ndarray:
    """Steps 4-7 of RO-MMT-TN-2180 §3.3.3.1 (also used by §8.2.3): the S/C frame that puts the body axis
    ``p`` (close to the S/C XZ plane) on the target direction ``u``, with the first-order correction
    of its small Y component, as the on-board guidance computes it; returned as a quaternion."""
    x, y, z = p
    # Step 4
    y_sc = (1.0 - y * y / 2.0) * y_sc + y * u
    y_sc = y_sc / np.linalg.norm(y_sc)
    # Step 5
    x_sc = x * u - z * np.cross(u, y_sc) - x * y * y_sc
    x_norm = float(np.linalg.norm(x_sc))
    if x_norm < DEGENERATE_SINE:
        raise AlgorithmInputError(
            f"{name}: expected an axis close to the S/C XZ plane (the seed's first-order correction), "
            f"got {p.tolist()}: step 5 of {section} gives no X axis")
    x_sc = x_sc / x_norm
    # Step 6
    z_sc = np.cross(x_sc, y_sc)
    z_sc = z_sc / np.linalg.norm(z_sc)
    # Step 7
    try:
        return mat2qua(np.column_stack([x_sc, y_sc, z_sc]))
    except AlgorithmInputError:
        raise AlgorithmInputError(
            f"{name}: the misalignment of {p.tolist()} off the S/C XZ plane (y = {y:.3g}) is too large "
            f"for the first-order correction of {section} (axes not orthogonal within 1e-6): the "
            "on-board formula assumes an axis within a few degrees of the XZ plane") from None


def sun_out_of_xz_angle(q_att, sun_to_sc) -> float:
    """Angle (rad, >= 0) of the S/C->Sun direction out of the S/C XZ plane at attitude ``q_att``:
    ``asin(|y_body|)`` of the S/C-to-Sun unit vector (RO-MMT-TN-2180 §2.2.1)."""
    s_body = to_matrix(q_att).T @ -_vector("sun_to_sc", sun_to_sc)
    return float(math.asin(min(1.0, abs(float(s_body[1])))))


def ssce_angle(earth_to_sc, sun_to_sc) -> float:
    """Sun - S/C - Earth angle (rad, in [0, pi]): between the S/C->Sun and S/C->Earth directions,
    i.e. between ``sun_to_sc`` and ``earth_to_sc``."""
    e = _vector("earth_to_sc", earth_to_sc)
    s = _vector("sun_to_sc", sun_to_sc)
    return float(math.atan2(np.linalg.norm(np.cross(e, s)), float(np.dot(e, s))))
