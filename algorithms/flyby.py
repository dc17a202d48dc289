"""Asteroid fly-by mode (AFM) parameters (RO-MMT-TN-2180 §6, procedure FCP-AC0030).

Frames: S/C mechanical frame (SC), the asteroid-pointing frame Rast (Z_ast the payload bore-sight,
§6.2), the fly-by plane frame Ri (X along the relative velocity, Y the plane normal, §6.3), J2000.

Conventions (those of :mod:`fcp.algorithms.quaternion`): ``q_A->B`` is the attitude of frame B with respect to frame A, i.e.
``to_matrix(q_A->B)`` has B's axes, in A, as columns, and ``q_A->C = qmul(q_A->B, q_B->C)``.  The
seed writes ``Q_X/Y = mat2qua(M_X/Y)`` with ``M_X/Y`` mapping Y-components to X-components (the
"rotation from Y to X", e.g. ``M_Ri/J2000 = M_J2000->Ri`` has the Ri axes as rows); then
``Q_X/Y`` is our ``q_X->Y`` and its product ``Q_SC/Rast . Q_Rast/Ri . Q_Ri/J2000`` is the Hamilton
chain ``q_SC->J2000``, whose conjugate is the attitude of the S/C wrt J2000 (``Q_AFM_init``).

Seed slip corrected (§6.2.4): the seed builds ``M_SC/Rast`` with X_ast, Y_ast, Z_ast (S/C-frame
components) as *rows*; that matrix maps S/C components to Rast components, the opposite of every
other ``M_X/Y`` of the chapter, and its quaternion inverts the payload misalignment: with it the
commanded attitude points ``Z_ast`` off the asteroid by twice the misalignment.  :func:`rast_quaternion`
uses them as *columns* (``M_SC/Rast`` mapping Rast to S/C components), which puts Z_ast on the line
of sight (tests/algorithms/test_flyby.py proves it, and that the rows version does not).  For the nominal
Z_ast = Z_SC both are the identity, which is how the slip could go unnoticed.

Units: distances in m (or any length, the same for d_min and v_rel), velocities in m/s, times in s,
angles in rad.  Only ratios ``d_min / (v_rel |t - t_CA|)`` enter.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import at, direction, positive_number
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import mat2qua, qconj, qmul

__all__ = ["MAX_INCLINATION_RAD", "rast_quaternion", "flyby_plane_quaternion", "tracking_angle",
           "afm_entry_quaternion", "afm_exit_quaternion", "AfmAttitude", "afm_entry", "afm_exit"]

#: §6.5.2: the on-board estimated inclination error |i| = errY stays within 4 deg.
MAX_INCLINATION_RAD = math.radians(4.0)
_PARALLEL_SINE = 1e-6


# the wording flyby gives the shared direction check (tests/algorithms/test_flyby.py)
_NOT_A_VECTOR = "{name}: expected a finite 3-vector [x, y, z], got {shown}"
_vector = partial(direction, not_numbers="{name}: expected a 3-vector of numbers, got {value!r}",
                  wrong_shape=_NOT_A_VECTOR, not_finite=_NOT_A_VECTOR,
                  zero="{name}: expected a direction, got the zero vector{at}")


def _eps(eps_geom) -> float:
    try:
        value = float(eps_geom)
    except (TypeError, ValueError):
        value = math.nan
    if value not in (1.0, -1.0):
        raise AlgorithmInputError(f"eps_geom: expected +1 or -1 (the fly-by geometry of §6.3.1, chosen for the -X "
                                  f"face thermal constraint), got {eps_geom!r}")
    return value


def _norm(name: str, value, unit: str) -> float:
    """A positive norm, given as a number or as the vector itself."""
    a = np.asarray(value, dtype=float)
    if a.shape == (3,):  # a vector (D_min, V_rel) given for its norm
        a = np.linalg.norm(a)
    if a.shape not in ((), (1,)):
        raise AlgorithmInputError(f"{name}: expected a norm ({unit}), got an array of shape {a.shape}")
    return positive_number(name, a.reshape(()), message="{name}: expected a positive norm ({unit}), got {value!r}",
                           given=value, unit=unit)


def _quaternion(name: str, q) -> np.ndarray:
    a = np.asarray(q, dtype=float)
    if a.shape != (4,) or not np.all(np.isfinite(a)) or abs(float(np.linalg.norm(a)) - 1.0) > 1e-6:
        raise AlgorithmInputError(f"{name}: expected a unit quaternion [q0, q1, q2, q3] (scalar first), got {a.tolist()}")
    return a


@declare(
    summary="Q_SC/Rast: the asteroid-pointing frame (payload bore-sight Z_ast) wrt the S/C frame",
    reference="seed 000 §6.2.4 (axes as columns: the seed's rows are a slip, see fcp.algorithms.flyby)",
    inputs={"z_ast": Port("1", (3,), "payload bore-sight to point at the asteroid, S/C frame")},
    outputs={"q_sc_rast": Port("1", (4,), "Q_SC/Rast, scalar first")},
)
def rast_quaternion(z_ast) -> np.ndarray:
    """``Q_SC/Rast``: the asteroid-pointing frame Rast with respect to the S/C frame (RO-MMT-TN-2180 §6.2.4).

    ``X_ast = Y_SC x Z_ast / |...|``, ``Y_ast = Z_ast x X_ast`` (Y_ast as close as possible to Y_SC);
    the result is ``mat2qua([X_ast Y_ast Z_ast])`` with the axes as columns, i.e. ``q_SC->Rast``:
    ``to_matrix(q) @ [0, 0, 1] == Z_ast``.  (The seed's rows are a slip, see the module docstring.)

    Parameters
    ----------
    z_ast : array_like, shape (3,)
        Payload bore-sight to be pointed at the asteroid, S/C frame (close to +Z); normalised here.
    """
    z = _vector("z_ast", z_ast)
    x = np.cross([0.0, 1.0, 0.0], z)
    norm = float(np.linalg.norm(x))
    if norm < _PARALLEL_SINE:
        raise AlgorithmInputError(f"z_ast: expected an axis away from the S/C Y axis (close to +Z), got {z.tolist()}: "
                                  "Y_SC x Z_ast defines no X_ast")
    x = x / norm
    y = np.cross(z, x)
    return mat2qua(np.column_stack([x, y, z]))


@declare(
    summary="Q_Ri/J2000: the fly-by plane frame (X along V_rel, Y = eps LOS x V_rel)",
    reference="seed 000 §6.3.4",
    inputs={"v_rel": Port("m/s", (3,), "S/C velocity minus the asteroid's, J2000"),
            "los": Port("1", (3,), "S/C -> asteroid line of sight, J2000 (navigation camera)"),
            "eps_geom": Port("1", (), "fly-by geometry, +1 or -1"),
            "date": Port("s", (), "date of the LOS measurement (UTC), for messages", kind="utc")},
    outputs={"q_ri_j2000": Port("1", (4,), "Q_Ri/J2000, scalar first")},
)
def flyby_plane_quaternion(v_rel, los, eps_geom, date=None) -> np.ndarray:
    """``Q_Ri/J2000``: the fly-by plane frame Ri (RO-MMT-TN-2180 §6.3.4).

    ``X = V_rel / |V_rel|``, ``Y = eps_geom LOS x V_rel / |LOS x V_rel|``, ``Z = X x Y``;
    ``M_Ri/J2000`` has X, Y, Z (J2000 components) as rows and ``Q_Ri/J2000 = mat2qua(M_Ri/J2000)``,
    which is ``q_Ri->J2000`` (the attitude of J2000 wrt Ri): ``to_matrix(q).T`` has the Ri axes as
    columns.

    Parameters
    ----------
    v_rel : array_like, shape (3,)
        S/C velocity minus the asteroid's, J2000 (any unit).
    los : array_like, shape (3,)
        S/C -> asteroid line of sight, J2000 (e.g. the navigation camera's last measurement).
    eps_geom : +1 or -1
        Fly-by geometry (§6.3.1).
    date : str, optional
        Date of the measurement, named in messages.

    Raises
    ------
    AlgorithmInputError
        The asteroid on the velocity line (LOS parallel to V_rel: no fly-by plane).
    """
    eps = _eps(eps_geom)
    v = _vector("v_rel", v_rel, date)
    line = _vector("los", los, date)
    normal = np.cross(line, v)
    sine = float(np.linalg.norm(normal))
    if sine < _PARALLEL_SINE:
        raise AlgorithmInputError(
            f"los, v_rel: the asteroid is on the velocity line{at(date)} (angle between LOS and V_rel "
            f"{math.degrees(math.asin(min(1.0, sine))):.4f} deg from 0/180): no fly-by plane is defined; use a "
            "LOS measured further from the velocity direction, or check the relative velocity")
    y = eps * normal / sine
    z = np.cross(v, y)
    return mat2qua(np.vstack([v, y, z]))


def tracking_angle(d_min, v_rel, t, t_ca, eps_geom) -> float:
    """In-plane tracking angle alpha(t) of Z_ast from X_Ri (RO-MMT-TN-2180 §6.4.4, §6.5.4), rad.

    ``alpha = eps atan(d / (v |t - t_CA|))`` before the closest approach and
    ``eps (pi - atan(d / (v |t - t_CA|)))`` after it: both are ``eps atan2(d, -v (t - t_CA))``.
    """
    eps = _eps(eps_geom)
    d = _norm("d_min", d_min, "m")
    v = _norm("v_rel", v_rel, "m/s")
    return eps * math.atan2(d, -v * (float(t) - float(t_ca)))


def _tracking_matrix(alpha: float) -> np.ndarray:
    # M_Rast/Ri = M_Ri->Rast: rows X_ast, Y_ast, Z_ast in Ri; Z_ast = (cos a, 0, sin a) is the LOS.
    s, c = math.sin(alpha), math.cos(alpha)
    return np.array([[s, 0.0, -c], [0.0, 1.0, 0.0], [c, 0.0, s]])


def _afm_attitude(q_sc_rast, q_ri_j2000, m_rast_ri) -> np.ndarray:
    q_rast_ri = mat2qua(m_rast_ri)
    q_sc_j2000 = qmul(qmul(_quaternion("q_sc_rast", q_sc_rast), q_rast_ri), _quaternion("q_ri_j2000", q_ri_j2000))
    return qconj(q_sc_j2000)


def afm_entry_quaternion(q_sc_rast, q_ri_j2000, d_min, v_rel, t_entry, t_ca, eps_geom) -> np.ndarray:
    """``Q_AFM_init``: attitude of the S/C wrt J2000 the AFM guidance commands at entry (§6.4.4).

    ``alpha_0 = eps atan(|D_min| / (|V_rel| |t_entry - t_CA|))``,
    ``Q_AFM_init = conj(Q_SC/Rast . mat2qua(M_Rast/Ri(alpha_0)) . Q_Ri/J2000)`` (Hamilton products,
    see the module conventions): Z_ast points along the S/C -> asteroid line of sight at t_entry.

    Parameters
    ----------
    q_sc_rast : array_like, shape (4,)
        :func:`rast_quaternion`.
    q_ri_j2000 : array_like, shape (4,)
        :func:`flyby_plane_quaternion`.
    d_min : float
        |D_min|, closest-approach distance (m).
    v_rel : float
        |V_rel|, relative speed (m/s).
    t_entry, t_ca : float, s
        AFM entry and closest approach (t_entry < t_ca).
    eps_geom : +1 or -1

    Returns
    -------
    ndarray, shape (4,), scalar first.
    """
    if not float(t_entry) < float(t_ca):
        raise AlgorithmInputError(f"t_entry: expected a date before the closest approach t_ca = {float(t_ca):.3f} s, "
                                  f"got {float(t_entry):.3f} s (t_entry - t_CA < 0, seed 000 §6.4.2)")
    alpha = tracking_angle(d_min, v_rel, t_entry, t_ca, eps_geom)
    return _afm_attitude(q_sc_rast, q_ri_j2000, _tracking_matrix(alpha))


def afm_exit_quaternion(q_sc_rast, q_ri_j2000, d_min, v_rel, t_exit, t_ca, eps_geom, inclination=0.0) -> np.ndarray:
    """``Q_AFM_exit``: attitude of the S/C wrt J2000 at AFM exit (RO-MMT-TN-2180 §6.5.4), for NM/WDP.

    ``alpha_n = eps (pi - atan(|D_min| / (|V_rel| |t_exit - t_CA|)))`` (pi/2 < |alpha_n| < pi) and
    ``M_Rast/Ri0 = M_Rast/Ri(alpha_n) . R_x(i)`` with ``R_x(i) = [[1, 0, 0], [0, cos i, -sin i],
    [0, sin i, cos i]]`` (``M_Ri/Ri0``), the on-board estimated inclination error of the fly-by plane
    (TM AFM_GUID.pred_state_vect, |i| <= 4 deg; 0, the seed's advice, when it is not known).  Then
    ``Q_AFM_exit = conj(Q_SC/Rast . mat2qua(M_Rast/Ri0) . Q_Ri/J2000)``: the on-board guidance keeps
    its ground parameter Q_Ri/J2000 and carries the inclination in M_Rast/Ri0, so the exit attitude is
    the i = 0 one turned by ``-i`` about V_rel (J2000): Z_ast in the ground plane turned by -i about
    V_rel, Y_ast the ground normal turned likewise (with the seed's i < 0, by |i| positively).

    Parameters
    ----------
    As :func:`afm_entry_quaternion`, with ``t_exit > t_ca`` and ``inclination`` (rad).
    """
    if not float(t_exit) > float(t_ca):
        raise AlgorithmInputError(f"t_exit: expected a date after the closest approach t_ca = {float(t_ca):.3f} s, "
                                  f"got {float(t_exit):.3f} s")
    i = float(inclination)
    if not (math.isfinite(i) and abs(i) <= MAX_INCLINATION_RAD + 1e-12):
        raise AlgorithmInputError(f"inclination: expected |i| <= 4 deg (errY, seed 000 §6.5.2), got "
                                  f"{math.degrees(i) if math.isfinite(i) else i} deg (check AFM_GUID.pred_state_vect)")
    alpha = tracking_angle(d_min, v_rel, t_exit, t_ca, eps_geom)
    c, s = math.cos(i), math.sin(i)
    m_ri_ri0 = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return _afm_attitude(q_sc_rast, q_ri_j2000, _tracking_matrix(alpha) @ m_ri_ri0)


@dataclass(frozen=True)
class AfmAttitude:
    """An AFM attitude with the tracking angle and the dates it was computed for (for procedures)."""

    q: np.ndarray  # (4,) S/C wrt J2000, scalar first
    alpha: float  # rad, in-plane tracking angle of Z_ast from X_Ri
    t: float  # s, OBT of the attitude (AFM entry or exit)
    t_ca: float  # s, OBT of the closest approach, as the AFM guidance parameters carry it


_AFM_INPUTS = {
    "q_sc_rast": Port("1", (4,), "Q_SC/Rast (flyby.rast_quaternion)"),
    "q_ri_j2000": Port("1", (4,), "Q_Ri/J2000 (flyby.flyby_plane_quaternion)"),
    "d_min": Port("m", (), "|D_min|, closest-approach distance"),
    "v_rel": Port("m/s", (), "|V_rel|, S/C - asteroid relative speed"),
}


@declare(
    summary="Q_AFM_init: attitude the AFM guidance commands at entry, wrt J2000",
    reference="seed 000 §6.4.4",
    inputs={**_AFM_INPUTS, "t_entry": Port("s", (), "AFM entry (OBT)", kind="time"),
            "t_ca": Port("s", (), "closest approach (OBT)", kind="time"),
            "eps_geom": Port("1", (), "fly-by geometry, +1 or -1")},
    outputs={"q_afm_init": Port("1", (4,), "Q_AFM_init, S/C wrt J2000, scalar first"),
             "alpha_0": Port("rad", (), "in-plane tracking angle at entry"),
             "t_ca": Port("s", (), "closest approach (OBT s, for the AFM parameters TC)")},
    result_fields={"q_afm_init": "q", "alpha_0": "alpha", "t_ca": "t_ca"},
)
def afm_entry(q_sc_rast, q_ri_j2000, d_min, v_rel, t_entry, t_ca, eps_geom) -> AfmAttitude:
    """:func:`afm_entry_quaternion` with its tracking angle alpha_0 and dates (OBT, s)."""
    q = afm_entry_quaternion(q_sc_rast, q_ri_j2000, d_min, v_rel, t_entry, t_ca, eps_geom)
    return AfmAttitude(q, tracking_angle(d_min, v_rel, t_entry, t_ca, eps_geom), float(t_entry), float(t_ca))


@declare(
    summary="Q_AFM_exit: attitude at AFM exit wrt J2000 (NM/WDP entry), with the on-board inclination error",
    reference="seed 000 §6.5.4",
    inputs={**_AFM_INPUTS, "t_exit": Port("s", (), "AFM exit (OBT)", kind="time"),
            "t_ca": Port("s", (), "closest approach (OBT)", kind="time"),
            "eps_geom": Port("1", (), "fly-by geometry, +1 or -1"),
            "inclination": Port("rad", (), "on-board estimated fly-by plane inclination error (|i| <= 4 deg)")},
    outputs={"q_afm_exit": Port("1", (4,), "Q_AFM_exit, S/C wrt J2000, scalar first"),
             "alpha_n": Port("rad", (), "in-plane tracking angle at exit")},
    result_fields={"q_afm_exit": "q", "alpha_n": "alpha"},
)
def afm_exit(q_sc_rast, q_ri_j2000, d_min, v_rel, t_exit, t_ca, eps_geom, inclination=0.0) -> AfmAttitude:
    """:func:`afm_exit_quaternion` with its tracking angle alpha_n and dates (OBT, s)."""
    q = afm_exit_quaternion(q_sc_rast, q_ri_j2000, d_min, v_rel, t_exit, t_ca, eps_geom, inclination)
    return AfmAttitude(q, tracking_angle(d_min, v_rel, t_exit, t_ca, eps_geom), float(t_exit), float(t_ca))
