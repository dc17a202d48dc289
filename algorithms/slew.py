"""Large angle attitude slew profiles under reaction-wheel constraints (RO-MMT-TN-2180 chapter 4).

A single-axis slew turns the spacecraft from ``Q_i`` to ``Q_f`` about the constant Euler axis
``E`` by ``phi_f`` (§4.2.1).  The Euler acceleration ``phi''`` is bang-coast-bang in NM/GSP
(``t_R = 0``) and has linear torque ramps of duration ``t_R`` in NM/FPAP; its peak ``alpha``
comes from the wheel torque limit (§4.2.4.4), the on-time ``t_on`` from the slew time ``t_S``
(§4.2.4.6), and ``t_S`` is the first value of the grid ``t_S,min + k dt_S`` for which the wheel
speeds, predicted by conservation of angular momentum, stay within ``H_Wmax / I_W`` at every
sample.  The result also carries the system-level constraints of §4.2.2.5 (SADE, APME, SAS) as
structured value / limit / margin records.

Conventions: quaternions as :mod:`algorithms.quaternion` (scalar first, ``to_matrix(q)`` has the
body axes expressed in the inertial frame as columns, Hamilton product); ``E`` and the body rate
are expressed in the spacecraft frame (the same in the initial and in every current attitude,
since ``E`` is the rotation axis); wheel speeds in the wheel frame (rad/s); SI units throughout,
the §4.2.2.5 limits in deg/s, deg/s/min and deg converted once below.

Corrections to the seed's piecewise profile (each proved by a continuity test in
tests/algorithms/test_slew.py) are marked ``SEED SLIP`` where they are made.

This module is the subject's entry point (the results, :func:`slew_profile`, :func:`slew_sequence`
and the §4.2.2.5 constraints); its parts, importable from here: :mod:`fcp.algorithms._slew_law`
(the input checks and the pieces of §4.2.4: Euler axis and angle, acceleration, slew time,
on-time, the piecewise profile, the seed's wheel speeds) and :mod:`fcp.algorithms._slew_search`
(the search of the slew time within the wheel speed limit).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from fcp.algorithms._slew_law import (_fixed_array, _inertia, _number, _sample_times, _sc_to_wheel, _trig_extrema,
                                      _unit_q, _unit_vector, _wheel_inertia, euler_angle_profile, max_acceleration,
                                      minimum_slew_time, on_time, slew_axis_angle, wheel_rates_seed)
from fcp.algorithms._slew_search import MAX_SLEW_TIME_S, _WheelSpeeds, _first_feasible, _frozen, _search_grid
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import from_axis_angle, qconj, qmul, rotate
from fcp.algorithms.quaternion import UNIT_TOLERANCE, axis_angle, to_matrix  # noqa: F401 (importable from here as before)

__all__ = [
    "SADE_Y_RATE_LIMIT", "APME_RATE_LIMIT", "APME_ACCELERATION_LIMIT", "SAS_ASPECT_ANGLE_LIMIT",
    "MAX_SLEW_TIME_S", "ConstraintResult", "SlewProfile", "slew_axis_angle", "max_acceleration",
    "minimum_slew_time", "on_time", "euler_angle_profile", "wheel_rates_seed", "slew_profile",
    "SlewSequence", "slew_sequence",
]

_DEG = math.pi / 180.0
#: §4.2.2.5: SADE speed level 6 in GSP, i.e. 0.5 deg/s about the S/C Y axis (rad/s).
SADE_Y_RATE_LIMIT = 0.5 * _DEG
#: §4.2.2.5: APME maximum speed with HGA Earth tracking kept, 0.5 deg/s about every axis (rad/s).
APME_RATE_LIMIT = 0.5 * _DEG
#: §4.2.2.5: APME, 0.1 deg/s/min angular acceleration (rad/s^2).
APME_ACCELERATION_LIMIT = 0.1 * _DEG / 60.0
#: §4.2.2.5: solar aspect angle seen by the arrays-mounted SAS, 10 deg (rad).
SAS_ASPECT_ANGLE_LIMIT = 10.0 * _DEG


@dataclass(frozen=True)
class ConstraintResult:
    """One §4.2.2.5 system-level constraint, evaluated over the whole slew.

    Attributes
    ----------
    name : str
        ``sade_y_rate``, ``apme_rate``, ``apme_acceleration`` or ``sas_aspect_angle``.
    value : float
        Worst value over the slew (``unit``).
    limit : float
        Upper limit (``unit``).
    unit : str
        ``rad/s``, ``rad/s^2`` or ``rad`` (SI; convert to degrees at the edges).
    margin : float
        ``limit - value``: negative when violated.
    passed : bool
        ``value <= limit``.
    description : str
        What is checked and why, with the seed reference.
    """

    name: str
    value: float
    limit: float
    unit: str
    margin: float
    passed: bool
    description: str


@dataclass(frozen=True)
class _ProfileTables:
    """The tables every attitude profile has (see :class:`SlewProfile` for their meaning)."""

    times: np.ndarray = field(compare=False, repr=False)
    quaternions: np.ndarray = field(compare=False, repr=False)
    rates: np.ndarray = field(compare=False, repr=False)
    accelerations: np.ndarray = field(compare=False, repr=False)
    angles: np.ndarray = field(compare=False, repr=False)
    wheel_rates: np.ndarray = field(compare=False, repr=False)


@dataclass(frozen=True)
class SlewProfile(_ProfileTables):
    """A slew profile: the §4.2.3 tables plus everything needed to check and plot it.

    Attributes
    ----------
    times : ndarray, shape (n,)
        Time from the slew start (s): ``0, dt, 2 dt, ...`` and ``t_slew`` as the last sample.
    quaternions : ndarray, shape (n, 4)
        Absolute attitude ``qmul(q_initial, from_axis_angle(E, phi(t)))`` (the seed's
        ``Q_abs(t) = Q_i . Q(t)``, TabQ); the last one equals ``q_final`` up to sign.
    rates : ndarray, shape (n, 3)
        S/C body rate ``phi'(t) E`` in the S/C frame (rad/s).
    accelerations : ndarray, shape (n,)
        Euler acceleration ``phi''(t)`` (rad/s^2).
    angles : ndarray, shape (n,)
        Euler angle ``phi(t)`` (rad), from 0 to ``euler_angle``.
    wheel_rates : ndarray, shape (n, 3)
        Predicted wheel speeds in the wheel frame (rad/s), §4.2.4.6.
    t_on, t_slew, t_ramp : float
        On-time, slew time ``t_S``, ramp time ``t_R`` (s).
    euler_axis : ndarray, shape (3,)
        Unit Euler axis ``E`` in the S/C frame.
    euler_angle : float
        ``phi_f`` (rad), in ``(0, pi]`` after the §4.2.4.2 flip.
    alpha : float
        Peak Euler acceleration (rad/s^2), §4.2.4.4.
    wheel_rate_limit : float
        ``Omega_Wmax = H_Wmax / I_W`` (rad/s), §4.2.4.3.
    kind : str
        ``"GSP"`` (``t_ramp == 0``, bang-coast-bang) or ``"FPAP"`` (linear torque ramps).
    constraints : tuple of ConstraintResult
        §4.2.2.5: ``sade_y_rate``, ``apme_rate``, ``apme_acceleration`` and, when a Sun
        direction was given, ``sas_aspect_angle``.
    """

    t_on: float
    t_slew: float
    t_ramp: float
    euler_axis: np.ndarray = field(compare=False)
    euler_angle: float
    alpha: float
    wheel_rate_limit: float
    kind: str
    constraints: tuple[ConstraintResult, ...] = ()

    def constraint(self, name: str) -> ConstraintResult:
        """The constraint called ``name``."""
        for result in self.constraints:
            if result.name == name:
                return result
        known = ", ".join(c.name for c in self.constraints)
        raise KeyError(f"no constraint {name!r} in this slew profile (known: {known})")


# ---------------------------------------------------------------- the whole processing

def _max_abs(attribute: str, axis: int | None = None) -> Callable[[Any], float]:
    def select(result) -> float:
        values = np.abs(getattr(result, attribute))
        return float(np.max(values if axis is None else values[:, axis]))

    return select


def _constraint(name: str) -> Callable[[Any], float]:
    return lambda result: result.constraint(name).value


_SLEW_INPUTS = {
    "q_initial": Port("1", (4,), "attitude at the slew start, wrt J2000, scalar first"),
    "q_final": Port("1", (4,), "attitude at the slew end"),
    "sc_inertia": Port("kg.m^2", (3, 3), "S/C inertia I_SC"),
    "wheel_inertia": Port("kg.m^2", (), "reaction wheel inertia I_W: a number, or the seed's diag(I_W, I_W, I_W)",
                          also_shapes=((3, 3),)),
    "sc_to_wheel": Port("1", (3, 3), "B, S/C frame to wheel frame"),
    "h_w_max": Port("N.m.s", (), "largest wheel angular momentum allowed (with margin)"),
    "omega_w0": Port("rad/s", (3,), "wheel speeds at the slew start, wheel frame (TM)"),
    "t_w_max": Port("N.m", (), "largest wheel torque allowed (with margin)"),
    "t_ramp": Port("s", (), "torque ramp time t_R (0: GSP bang-coast-bang; 15 s typical in FPAP)"),
    "dt_s": Port("s", (), "slew time search step"),
    "dt": Port("s", (), "profile time step"),
    "sun_direction": Port("1", (3,), "S/C-to-Sun direction, J2000, for the SA solar aspect angle"),
}
_SLEW_OUTPUTS = {
    "times": Port("s", (None,), "time from the slew start"),
    "quaternions": Port("1", (None, 4), "attitude profile (TabQ)"),
    "angles": Port("rad", (None,), "Euler angle phi(t)"),
    "rates": Port("rad/s", (None, 3), "S/C body rates"),
    "wheel_rates": Port("rad/s", (None, 3), "predicted wheel speeds, wheel frame"),
    "t_slew": Port("s", (), "slew time t_S (smallest on the dt_S grid meeting the wheel bound)"),
    "t_on": Port("s", (), "on-time t_on"),
    "euler_axis": Port("1", (3,), "Euler axis E, S/C frame"),
    "euler_angle": Port("rad", (), "Euler angle phi_f"),
    "alpha": Port("rad/s^2", (), "largest Euler acceleration"),
    "wheel_rate_limit": Port("rad/s", (), "Omega_Wmax = H_Wmax / I_W"),
    "max_wheel_rate": Port("rad/s", (), "largest |wheel speed| along the profile"),
    "max_rate_x": Port("rad/s", (), "largest |rate| about S/C X"),
    "max_rate_y": Port("rad/s", (), "largest |rate| about S/C Y (SADE level 6: 0.5 deg/s)"),
    "max_rate_z": Port("rad/s", (), "largest |rate| about S/C Z"),
    "max_rate": Port("rad/s", (), "largest rate about any S/C axis (APME: 0.5 deg/s)"),
    "max_acceleration": Port("rad/s^2", (), "largest angular acceleration (APME: 0.1 deg/s/min)"),
    "solar_aspect_angle": Port("rad", (), "largest SA solar aspect angle along the profile (10 deg)"),
}
_SLEW_EXTRACT = {
    "max_wheel_rate": _max_abs("wheel_rates"),
    "max_rate_x": _max_abs("rates", 0), "max_rate_y": _max_abs("rates", 1), "max_rate_z": _max_abs("rates", 2),
    "max_rate": _constraint("apme_rate"), "max_acceleration": _constraint("apme_acceleration"),
    "solar_aspect_angle": _constraint("sas_aspect_angle"),
}


@declare(
    summary="Single-axis slew profile (GSP or FPAP) within the wheel momentum and torque limits",
    reference="seed 000 §4",
    inputs=_SLEW_INPUTS,
    outputs=_SLEW_OUTPUTS,
    extract=_SLEW_EXTRACT,
)
def slew_profile(q_initial, q_final, sc_inertia, wheel_inertia, sc_to_wheel, h_w_max, omega_w0,
                 t_w_max, t_ramp=0.0, dt_s=1.0, dt=1.0, sun_direction=None) -> SlewProfile:
    """Ground-commanded single-axis slew from ``q_initial`` to ``q_final`` (RO-MMT-TN-2180 §4.2.4).

    Processing, as the seed: Euler axis and angle of ``qmul(qconj(q_initial), q_final)`` with the
    ``phi_f > pi`` flip; ``Omega_Wmax = H_Wmax / I_W``; ``alpha = T_Wmax / max|B I_SC E|``;
    ``t_S`` starts at its minimum ``t_R + sqrt(t_R^2 + 4 phi_f / alpha)`` and grows by ``dt_s``
    until every wheel speed, at every sample ``0, dt, 2 dt, ..., t_S``, satisfies
    ``|Omega_w,i(t)| <= Omega_Wmax``; ``t_on`` follows from ``t_S``.  The result is the smallest
    ``t_S`` of the grid ``t_S,min + k dt_s`` meeting the bound (``t_S - dt_s`` violates it).

    Wheel speeds (§4.2.4.6): ``Omega_w(t) = B C(Q(t)) B^-1 Omega_w0 - I_W^-1 B I_SC phi'(t) E``,
    where ``Q(t) = from_axis_angle(E, phi(t))`` is the current S/C attitude with respect to the
    initial one and ``C(Q) = to_matrix(Q).T`` (the seed's printed matrix) takes initial-frame
    components to current-frame components: the inertially fixed momentum, initially
    ``B^-1 I_W Omega_w0``, seen from the turning S/C.  ``omega_w0`` is in the wheel frame.  In the
    search, ``B C(Q) B^-1 Omega_w0`` is evaluated as ``a + b cos(phi) + c sin(phi)`` (Rodrigues'
    formula for ``C``; the same numbers, see tests), vectorised over all samples of a block of
    candidate ``t_S``.

    Samples are ``0, dt, 2 dt, ...`` below ``t_S`` and ``t_S`` itself: the seed's loop
    ``While t <= t_S`` stops at the last multiple of ``dt``, but the guidance polynomials need the
    final attitude, and the wheel bound is checked on the same samples.  The S/C starts at rest
    (``phi'(0) = 0``, as the seed assumes for the initial momentum).

    The seed's scan of ``t_S`` is kept (first grid point that passes), computed in blocks of
    candidates screened on a subset of their samples first (``_first_feasible``); unlike the
    seed's loop it always ends: in FPAP because ``t_on`` decreases with ``t_S`` and must stay
    ``>= 2 t_R``; otherwise, when the initial momentum alone keeps every wheel below the limit
    all along the slew, just past the ``t_S`` from which the rate term surely fits the remaining
    margin; and if it does not, at ``MAX_SLEW_TIME_S``, with an error.  A wheel beyond the limit
    at the start or at the end (S/C at rest) is an error at once.

    Parameters
    ----------
    q_initial, q_final : array_like, shape (4,)
        Initial and desired attitude of the S/C frame w.r.t. the inertial frame (scalar first).
    sc_inertia : array_like, shape (3, 3)
        S/C inertia in the S/C frame (kg.m^2); the seed's is diagonal, a full symmetric matrix is
        accepted (the equations are linear in it).
    wheel_inertia : float or array_like, shape (3, 3)
        ``I_W1 = I_W2 = I_W3`` (kg.m^2), as a number or as the seed's diagonal matrix
        ``diag(I_W, I_W, I_W)``; unequal or off-diagonal terms are refused.
    sc_to_wheel : array_like, shape (3, 3)
        ``B``, S/C frame to wheel frame, for the three wheels used during the slew.
    h_w_max : float
        Maximum allowable wheel angular momentum (N.m.s), typically 30 (§4.2.2.5).
    omega_w0 : array_like, shape (3,)
        Initial wheel speeds in the wheel frame (rad/s), from TM.
    t_w_max : float
        Maximum allowable wheel torque (N.m), typically 0.1 (§4.2.2.5).
    t_ramp : float
        Ramp time ``t_R`` (s): 0 in GSP, typically 15 in FPAP.
    dt_s : float
        Slew-time increment of the search (s).
    dt : float
        Sampling step of the output tables (s), ``dt <= dt_s``.
    sun_direction : array_like, shape (3,), optional
        Unit S/C-to-Sun direction in the inertial frame; adds the SAS solar aspect constraint.

    Returns
    -------
    SlewProfile

    Raises
    ------
    AlgorithmInputError
        Bad input; ``t_on < 2 t_R`` (the ramps do not fit); no slew time keeps the wheels within
        ``Omega_Wmax``.
    """
    qi = _unit_q(q_initial, "q_initial")
    qf = _unit_q(q_final, "q_final")
    inertia = _inertia(sc_inertia)
    i_w = _wheel_inertia(wheel_inertia)
    b = _sc_to_wheel(sc_to_wheel)
    h_max = _number(h_w_max, "h_w_max", "N.m.s", positive=True)
    omega0 = _fixed_array(omega_w0, "omega_w0", (3,), "a wheel-frame speed vector (rad/s)")
    torque = _number(t_w_max, "t_w_max", "N.m", positive=True)
    t_r = _number(t_ramp, "t_ramp", "s", non_negative=True)
    step_s = _number(dt_s, "dt_s", "s", positive=True)
    step = _number(dt, "dt", "s", positive=True)
    if step > step_s:
        raise AlgorithmInputError(f"dt: expected dt <= dt_s (seed 000 §4.2.2.4), got dt = {step:g} s > "
                                  f"dt_s = {step_s:g} s (lower dt or raise dt_s)")
    sun = None if sun_direction is None else _unit_vector(sun_direction, "sun_direction",
                                                          "an inertial S/C-to-Sun unit vector")

    axis, phi_f = slew_axis_angle(qi, qf)
    if phi_f < 1e-9:
        raise AlgorithmInputError(f"q_final: expected an attitude different from q_initial, got an Euler "
                                  f"angle of {phi_f:.3g} rad between them (nothing to slew)")
    omega_max = h_max / i_w
    alpha = max_acceleration(inertia, b, torque, axis)

    wheel = _WheelSpeeds.of(axis, inertia, i_w, b, omega0)
    wheel.check_ends(phi_f, omega_max)

    t_s0 = minimum_slew_time(t_r, phi_f, alpha)
    t_on0 = on_time(t_s0, t_r, phi_f, alpha)
    if t_on0 < 2.0 * t_r:
        raise AlgorithmInputError(
            f"t_ramp too long for this slew: the on-time t_on = {t_on0:.6g} s of the shortest slew "
            f"(t_S = {t_s0:.6g} s, phi_f = {phi_f / _DEG:.6g} deg, alpha = {alpha:.6g} rad/s^2) is "
            f"below 2 t_ramp = {2 * t_r:.6g} s (seed 000 §4.2.4.6): lower t_ramp to at most "
            f"{math.sqrt(phi_f / (2 * alpha)):.6g} s or lower t_w_max to at most "
            f"{torque * phi_f / (2 * t_r * t_r * alpha):.6g} N.m")

    candidates, t_ons, sure = _search_grid(t_s0, step_s, t_r, phi_f, alpha, wheel, omega_max)
    index = _first_feasible(candidates, t_ons, t_r, alpha, phi_f, step, omega_max, wheel)
    if index is None:
        last = candidates[-1] if len(candidates) else t_s0
        if t_r > 0.0 and (sure is None or sure > last):
            raise AlgorithmInputError(
                f"t_ramp too long for this slew: keeping the wheels within Omega_Wmax = {omega_max:.6g} "
                f"rad/s needs a slew longer than {last:.6g} s, where the on-time would fall below "
                f"2 t_ramp = {2 * t_r:.6g} s (seed 000 §4.2.4.6): lower t_ramp or t_w_max, off-load "
                f"the wheels (omega_w0) or raise h_w_max")
        worst, worst_phi = wheel.worst_at_rest(phi_f)
        i = int(np.argmax(worst))
        raise AlgorithmInputError(
            f"omega_w0: no slew time up to {last:.6g} s keeps every wheel within Omega_Wmax = "
            f"{omega_max:.6g} rad/s: the initial wheel momentum seen from the turning S/C alone "
            f"reaches {worst[i]:.6g} rad/s on wheel {i + 1} at phi = {worst_phi[i] / _DEG:.4g} deg: "
            f"off-load the wheels before the slew or raise h_w_max")
    t_slew, t_on = float(candidates[index]), float(t_ons[index])

    times = _sample_times(t_slew, step)
    acc, rate, angle = euler_angle_profile(times, t_slew, t_on, t_r, alpha, phi_f)
    relative = from_axis_angle(axis, angle)
    quaternions = qmul(qi, relative)
    rates = rate[:, None] * axis
    wheels = wheel_rates_seed(relative, rate, inertia, i_w, b, omega0, axis)
    constraints = _constraints(axis, phi_f, alpha, t_on, t_r, qi, sun)
    return SlewProfile(
        times=_frozen(times), quaternions=_frozen(quaternions), rates=_frozen(rates),
        accelerations=_frozen(acc), angles=_frozen(angle), wheel_rates=_frozen(wheels),
        t_on=t_on, t_slew=t_slew, t_ramp=t_r, euler_axis=_frozen(axis), euler_angle=phi_f,
        alpha=alpha, wheel_rate_limit=omega_max, kind="GSP" if t_r == 0.0 else "FPAP",
        constraints=constraints)


def _constraints(axis, phi_f, alpha, t_on, t_r, qi, sun) -> tuple[ConstraintResult, ...]:
    """§4.2.2.5 constraints, as continuous-time maxima of the profile (not only at the samples).

    The body rate is ``phi' E`` with ``max phi' = alpha (t_on - t_R)`` (the coast rate) and the
    angular acceleration ``phi'' E`` with ``max |phi''| = alpha``.
    """
    rate_max = alpha * (t_on - t_r)
    results = [
        _result("sade_y_rate", rate_max * abs(axis[1]), SADE_Y_RATE_LIMIT, "rad/s",
                "max |rate about S/C Y| <= 0.5 deg/s: SADE speed level 6 with the SADMs in autonomous "
                "tracking (seed 000 §4.2.2.5)"),
        _result("apme_rate", rate_max * float(np.abs(axis).max()), APME_RATE_LIMIT, "rad/s",
                "max |rate about every S/C axis| <= 0.5 deg/s: APME maximum speed with HGA Earth "
                "tracking kept (seed 000 §4.2.2.5)"),
        _result("apme_acceleration", alpha, APME_ACCELERATION_LIMIT, "rad/s^2",
                "max |angular acceleration| <= 0.1 deg/s/min: APME with HGA Earth tracking kept; "
                "magnitude of the acceleration vector, which bounds its component about any axis "
                "(seed 000 §4.2.2.5)"),
    ]
    if sun is not None:
        # cos(aspect) = s . X(t) with X(t) = R(E, phi) x in the initial S/C frame (Rodrigues):
        # p + r cos(phi) + u sin(phi); its minimum over [0, phi_f] is the largest aspect angle.
        s0 = rotate(qconj(qi), sun)
        p = axis[0] * float(axis @ s0)
        cos_min = _trig_extrema(p, s0[0] - p, float(s0 @ np.cross(axis, [1.0, 0.0, 0.0])), phi_f)[0]
        aspect_max = math.acos(min(1.0, max(-1.0, float(cos_min))))
        results.append(_result(
            "sas_aspect_angle", aspect_max, SAS_ASPECT_ANGLE_LIMIT, "rad",
            "max angle between the S/C X axis and the Sun direction <= 10 deg: arrays-mounted SAS "
            "linear range, else disable surveillance G4 and use G5 (seed 000 §4.2.2.5)"))
    return tuple(results)


def _result(name, value, limit, unit, description) -> ConstraintResult:
    value = float(value)
    return ConstraintResult(name=name, value=value, limit=limit, unit=unit, margin=limit - value,
                            passed=value <= limit, description=description)


@dataclass(frozen=True)
class SlewSequence(_ProfileTables):
    """Single-axis slews one after the other, as one profile on one time grid (RO-MMT-TN-2180 §13.2.2:
    "sequencing for instance 3 single-axis rotations" for the inertia calibration).

    Each slew starts from the attitude and the wheel speeds the previous one ends with, and
    occupies a whole number of ``dt`` steps (after its ``t_slew`` the attitude holds until the
    next grid point), so that the concatenated profile keeps the uniform grid the guidance
    segments need.  ``angles`` is the Euler angle of the running slew; the constraints are the
    worst over all slews.
    """

    t_slew: float
    wheel_rate_limit: float
    profiles: tuple[SlewProfile, ...] = field(compare=False, repr=False)
    constraints: tuple[ConstraintResult, ...] = ()

    constraint = SlewProfile.constraint


@declare(
    summary="Single-axis slews in sequence (e.g. about X, Y then Z for the inertia calibration)",
    reference="seed 000 §4, §13.2",
    inputs={**{k: v for k, v in _SLEW_INPUTS.items() if k != "q_final"},
            "axes": Port("1", (None, 3), "rotation axis of each slew, S/C frame"),
            "angles": Port("rad", (None,), "rotation angle of each slew")},
    outputs={k: v for k, v in _SLEW_OUTPUTS.items() if k not in ("t_on", "euler_axis", "euler_angle", "alpha")},
    extract=_SLEW_EXTRACT,
)
def slew_sequence(q_initial, axes, angles, sc_inertia, wheel_inertia, sc_to_wheel, h_w_max, omega_w0,
                  t_w_max, t_ramp=0.0, dt_s=1.0, dt=1.0, sun_direction=None) -> SlewSequence:
    """Slews about ``axes[k]`` (S/C frame) by ``angles[k]`` (rad) in sequence (see SlewSequence).

    Parameters are those of :func:`slew_profile`, with ``axes`` shape (k, 3) and ``angles`` shape
    (k,) instead of ``q_final``.
    """
    axes = np.asarray(axes, dtype=float)
    angles = np.asarray(angles, dtype=float)
    if axes.ndim != 2 or axes.shape[1] != 3 or angles.shape != (axes.shape[0],) or axes.shape[0] == 0:
        raise AlgorithmInputError(
            f"axes, angles: expected shapes (k, 3) and (k,) with k >= 1, got {axes.shape} and {angles.shape}")
    q = _unit_q(q_initial, "q_initial")
    wheels = np.asarray(omega_w0, dtype=float)
    parts: list[dict[str, np.ndarray]] = []
    profiles = []
    offset = 0.0
    for k, (axis, angle) in enumerate(zip(axes, angles)):
        q_final = qmul(q, from_axis_angle(axis, angle))
        try:
            profile = slew_profile(q, q_final, sc_inertia, wheel_inertia, sc_to_wheel, h_w_max, wheels, t_w_max,
                                   t_ramp=t_ramp, dt_s=dt_s, dt=dt, sun_direction=sun_direction)
        except AlgorithmInputError as exc:
            raise AlgorithmInputError(f"slew {k + 1} of the sequence (axis {axis.tolist()}, {math.degrees(angle):g} deg): {exc}") from None
        profiles.append(profile)
        n = profile.times.size
        times = profile.times.copy()
        if n >= 2 and times[-1] - times[-2] < dt * (1 - 1e-9):
            times[-1] = times[-2] + dt  # hold q_final until the grid point
        start = 0 if k == 0 else 1  # the first sample repeats the previous slew's last one
        parts.append({"times": offset + times[start:], "quaternions": profile.quaternions[start:],
                      "rates": profile.rates[start:], "accelerations": profile.accelerations[start:],
                      "angles": profile.angles[start:], "wheel_rates": profile.wheel_rates[start:]})
        offset += times[-1]
        q = profile.quaternions[-1]
        wheels = profile.wheel_rates[-1]
    joined = {key: _frozen(np.concatenate([p[key] for p in parts])) for key in parts[0]}
    worst = []
    for first in profiles[0].constraints:
        values = [p.constraint(first.name).value for p in profiles]
        value = max(values)
        worst.append(ConstraintResult(first.name, value, first.limit, first.unit, first.limit - value,
                                      value <= first.limit, first.description + " (worst slew of the sequence)"))
    return SlewSequence(t_slew=float(offset), wheel_rate_limit=profiles[0].wheel_rate_limit,
                        profiles=tuple(profiles), constraints=tuple(worst), **joined)
