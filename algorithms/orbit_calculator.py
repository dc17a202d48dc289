"""Galileo FOC on-board orbit calculator: command generation, on-board emulation and check (Lopez Merida et al. §4-5).

The on-board orbit calculator propagates the S/C (and the Sun and the Moon) with a *linear*
Keplerian model: osculating elements at a reference time t0 (ECI J2000, the sixth element being the
mean anomaly) plus their time derivatives, computed on ground from the elements at t0 and at
t1 = t0 + 7 days (Lopez Merida et al. §4).  On board, the mean anomaly is turned into a true anomaly with the
series of Eq. 7, ``nu = M + 2 e sin M + 5/4 e^2 sin 2M``, accurate for Galileo's near-circular
operational orbit and not for the e ~ 0.23 injection orbit of FOC L3: the FD check tool, emulating
it, found a ~450 km along-track error (Lopez Merida et al. §4, Fig. 9-11).

Conventions
-----------
Frame
    ECI J2000 (EME2000); DE421's ICRF axes for the Sun and the Moon (frame bias ~1e-7 rad,
    negligible against the direction thresholds).
Units
    km, km/s (the unit of FD orbit files and of the command), angles in rad, times in s.
Elements
    ``[a_km, e, i, raan, argp, mean_anomaly]``; angles wrapped to [0, 2 pi), as the command carries
    them (the seed's [0, 360) deg).  Rates per second, ``[da/dt, de/dt, di/dt, draan/dt, dargp/dt,
    dM/dt]``.
Time
    Offsets in seconds from t0 (elapsed seconds; the UTC -> TDB conversion is done once at t0 for
    DE421, since TDB - UTC changes by less than 2 ms over the 7-day interval when no leap second
    falls in it).
RTN errors
    On-board minus FD position in the FD orbit's local frame: R along r, N along h = r x v,
    T = N x R (along-track, positive in the direction of motion).

This module is the subject's entry point (the command, its propagation and check, the procedure
steps); the orbits themselves (true anomalies, elements and states, the FD reference orbit) are
:mod:`fcp.algorithms._orbit_mechanics`, importable from here.
"""
from __future__ import annotations

import math
from typing import Any, Callable, NamedTuple

import numpy as np

# The part of the subject, its public names importable from here as before
from fcp.algorithms._orbit_mechanics import (J2_EARTH, MU_EARTH_KM3_S2, MU_MOON_KM3_S2, R_EARTH_KM,  # noqa: F401
                                             _TWO_PI, AnomalyError, FdOrbit, _eccentricity, _vectors,
                                             anomaly_error_over_orbit, elements_from_state, fd_orbit,
                                             onboard_true_anomaly, position_from_elements, true_anomaly)
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare

__all__ = [
    "MU_EARTH_KM3_S2", "true_anomaly", "onboard_true_anomaly", "anomaly_error_over_orbit",
    "elements_from_state", "position_from_elements", "fd_orbit", "OrbitCommand", "generate_command",
    "propagate_command", "CommandCheck", "check_command",
]

_DAY_S = 86400.0


# --------------------------------------------------------------------------------------------
# The command
# --------------------------------------------------------------------------------------------

class OrbitCommand(NamedTuple):
    """On-board orbit calculator parameters (Lopez Merida et al. §4).

    Attributes
    ----------
    elements, rates : ndarray, shape (6,)
        S/C elements at t0 ``[a_km, e, i, raan, argp, M]`` (angles in [0, 2 pi)) and their rates
        per second.
    sun_elements, sun_rates, moon_elements, moon_rates : ndarray, shape (6,)
        The same for the geocentric orbits of the Sun and of the Moon (DE421).
    interval_s : float
        t1 - t0 (7 days by default).
    epoch_tdb_s : float
        t0, TDB seconds since J2000.
    """

    elements: np.ndarray
    rates: np.ndarray
    sun_elements: np.ndarray
    sun_rates: np.ndarray
    moon_elements: np.ndarray
    moon_rates: np.ndarray
    interval_s: float
    epoch_tdb_s: float = 0.0


def _rates(el0: np.ndarray, el1: np.ndarray, dt: float, mu: float) -> np.ndarray:
    """Element rates from t0 to t1, the angles defined in [0, 2 pi) (Lopez Merida et al. §4).

    The node and perigee move by much less than half a turn in 7 days: their difference is taken
    in (-pi, pi].  The mean anomaly makes many revolutions (14 for a 12-h orbit): the number of
    whole turns is the one that brings the rate closest to the mean motion sqrt(mu/a^3) - a plain
    difference of wrapped angles would give a rate off by 2 pi k / 7 days.
    """
    diff = el1 - el0
    for k in (2, 3, 4):
        diff[k] = (diff[k] + math.pi) % _TWO_PI - math.pi
    mean_motion = 0.5 * (math.sqrt(mu / el0[0] ** 3) + math.sqrt(mu / el1[0] ** 3))
    turns = round((mean_motion * dt - diff[5]) / _TWO_PI)
    diff[5] += turns * _TWO_PI
    return diff / dt


def _body_states(tdb0_s: float, offsets: np.ndarray, target: int) -> tuple[np.ndarray, np.ndarray]:
    """Geocentric position (km) and velocity (km/s, central differences at +-30 s) from DE421."""
    from fcp.algorithms import ephemerides as eph

    de = eph.load_de421()

    def geo(t):
        earth = de.position_km(eph.EMB, eph.EARTH, t)
        if target == eph.MOON:
            return de.position_km(eph.EMB, eph.MOON, t) - earth
        return de.position_km(eph.SSB, eph.SUN, t) - de.position_km(eph.SSB, eph.EMB, t) - earth

    t = tdb0_s + np.asarray(offsets, dtype=float)
    h = 30.0
    return geo(t), (geo(t + h) - geo(t - h)) / (2.0 * h)


def _sun_moon(tdb0_s: float, interval_s: float):
    from fcp.algorithms import ephemerides as eph

    out = []
    for target, mu in ((eph.SUN, eph.MU_SUN_KM3_S2 + MU_EARTH_KM3_S2), (eph.MOON, MU_EARTH_KM3_S2 + MU_MOON_KM3_S2)):
        r, v = _body_states(tdb0_s, np.array([0.0, interval_s]), target)
        el = elements_from_state(r, v, mu)
        out += [el[0], _rates(el[0].copy(), el[1], interval_s, mu)]
    return out


def _fd_index(times: np.ndarray, t: float, name: str) -> int:
    k = int(np.argmin(np.abs(times - t)))
    if abs(times[k] - t) > 1e-6 * max(1.0, abs(t)):
        raise AlgorithmInputError(
            f"{name}: expected the FD orbit to have a sample at {t:.0f} s from its start, found "
            f"the nearest at {times[k]:.0f} s (give an orbit covering t0 .. t1 on a grid that contains t1)")
    return k


def _fd(times, positions, velocities):
    t = np.asarray(times, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise AlgorithmInputError(f"times: expected at least 2 samples of the FD orbit, got shape {t.shape}")
    if not np.all(np.diff(t) > 0.0):
        raise AlgorithmInputError("times: expected strictly increasing FD orbit times")
    return t, _vectors("positions", positions, t.size), _vectors("velocities", velocities, t.size)


def generate_command(times, positions, velocities, epoch_tdb_s, interval_s=7 * _DAY_S) -> OrbitCommand:
    """On-board orbit calculator command from the FD orbit (Lopez Merida et al. §4).

    Parameters
    ----------
    times : ndarray, shape (N,), s
        FD orbit times from t0 (the first sample is t0; t0 + interval_s must be a sample).
    positions, velocities : ndarray, shape (N, 3), km and km/s, ECI J2000
    epoch_tdb_s : float
        t0 as TDB seconds since J2000 (for the Sun and Moon from DE421).
    interval_s : float
        t1 - t0, default 7 days (Lopez Merida et al. §4).

    Returns
    -------
    OrbitCommand
        Osculating elements at t0 (mean anomaly as sixth element, angles in [0, 2 pi)) and the
        rates from t0 to t1, for the S/C, the Sun and the Moon.
    """
    t, r, v = _fd(times, positions, velocities)
    if not interval_s > 0.0:
        raise AlgorithmInputError(f"interval_s: expected a positive interval, got {interval_s}")
    k0 = _fd_index(t, t[0], "times")
    k1 = _fd_index(t, t[0] + interval_s, "interval_s")
    el = elements_from_state(r[[k0, k1]], v[[k0, k1]])
    rates = _rates(el[0].copy(), el[1], interval_s, MU_EARTH_KM3_S2)
    sun_el, sun_rates, moon_el, moon_rates = _sun_moon(float(epoch_tdb_s), float(interval_s))
    # The TC carries IEEE 754 single precision (representative encoding): the command is made of
    # the values the spacecraft receives, so that the check emulates exactly what flies (the
    # rounding moves the S/C by ~0.1 km over the 7 days, mostly through the rate of M, i.e. 1 %
    # of the 10 km along-track threshold).
    single = [np.asarray(x, dtype=np.float32).astype(float)
              for x in (el[0], rates, sun_el, sun_rates, moon_el, moon_rates)]
    return OrbitCommand(*single, float(interval_s), float(epoch_tdb_s))


def propagate_command(elements, rates, offsets, exact=False) -> np.ndarray:
    """On-board propagation of the commanded parameters (the FD check tool's emulation, Lopez Merida et al. §4).

    ``elements(t) = elements + rates * t``, angles wrapped to [0, 2 pi); true anomaly from Eq. 7
    (:func:`onboard_true_anomaly`), or from Kepler's equation with ``exact=True`` (what a correct
    on-board model would give).  ``offsets`` (s from t0) shape (N,); returns positions (N, 3), km.
    """
    el0 = np.asarray(elements, dtype=float)
    rt = np.asarray(rates, dtype=float)
    if el0.shape != (6,) or rt.shape != (6,):
        raise AlgorithmInputError(f"elements, rates: expected shape (6,), got {el0.shape} and {rt.shape}")
    dt = np.atleast_1d(np.asarray(offsets, dtype=float))
    el = el0[None, :] + rt[None, :] * dt[:, None]
    el[:, 2:] = np.remainder(el[:, 2:], _TWO_PI)
    _eccentricity(el[:, 1])
    nu = (true_anomaly if exact else onboard_true_anomaly)(el[:, 5], el[:, 1])
    return position_from_elements(el, nu)


class CommandCheck(NamedTuple):
    """Check of an on-board orbit calculator command against the FD orbit (Lopez Merida et al. §4).

    Attributes
    ----------
    offsets : ndarray, shape (N,), s from t0
    rtn_errors : ndarray, shape (N, 3), km
        On-board minus FD position: radial, along-track, cross-track.
    position_errors : ndarray, shape (N,), km
    along_track_at_uplink : float, km
        Along-track error at the uplink (execution) time.
    max_along_track, max_radial, max_cross_track, max_position_error : float, km
        Largest |error| over the check interval.
    jump : float, km
        Distance between the positions of this command and of the previous one at the uplink
        time (0 when no previous command is given).
    sun_depointing, moon_depointing : ndarray, shape (N,), rad
        Angle between the on-board and the DE421 Earth-Sun / Earth-Moon directions.
    max_sun_depointing, max_moon_depointing : float, rad
    """

    offsets: np.ndarray
    rtn_errors: np.ndarray
    position_errors: np.ndarray
    along_track_at_uplink: float
    max_along_track: float
    max_radial: float
    max_cross_track: float
    max_position_error: float
    jump: float
    sun_depointing: np.ndarray
    moon_depointing: np.ndarray
    max_sun_depointing: float
    max_moon_depointing: float


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1))


def check_command(command: OrbitCommand, times, positions, velocities, epoch_tdb_s, uplink_offset_s=0.0,
                  previous: OrbitCommand | None = None, previous_epoch_offset_s=0.0) -> CommandCheck:
    """Errors of the on-board propagation of ``command`` w.r.t. the FD orbit over its samples.

    Parameters
    ----------
    command : OrbitCommand
    times, positions, velocities : FD orbit (s from t0, km, km/s), the check interval
    epoch_tdb_s : float
        t0, TDB seconds since J2000 (DE421 Sun and Moon).
    uplink_offset_s : float
        Execution time of the command, s from t0 (within the FD orbit).
    previous : OrbitCommand, optional
        The command in use on board, for the jump at the uplink time.
    previous_epoch_offset_s : float
        t0 of the previous command minus t0 of this one (s, usually negative).
    """
    t, r, v = _fd(times, positions, velocities)
    if not t[0] <= uplink_offset_s <= t[-1]:
        raise AlgorithmInputError(
            f"uplink_offset_s: expected the uplink within the FD orbit [{t[0]:.0f}, {t[-1]:.0f}] s "
            f"from t0, got {uplink_offset_s:.0f} s")
    onboard = propagate_command(command.elements, command.rates, t)
    diff = onboard - r
    radial = r / np.linalg.norm(r, axis=1)[:, None]
    normal = np.cross(r, v)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    along = np.cross(normal, radial)
    rtn = np.column_stack([np.sum(diff * radial, axis=1), np.sum(diff * along, axis=1), np.sum(diff * normal, axis=1)])
    along_up = float(np.interp(uplink_offset_s, t, rtn[:, 1]))
    jump = 0.0
    if previous is not None:
        here = propagate_command(command.elements, command.rates, [uplink_offset_s])
        there = propagate_command(previous.elements, previous.rates, [uplink_offset_s - previous_epoch_offset_s])
        jump = float(np.linalg.norm(here - there))
    from fcp.algorithms import ephemerides as eph

    sun_true, _ = _body_states(float(epoch_tdb_s), t, eph.SUN)
    moon_true, _ = _body_states(float(epoch_tdb_s), t, eph.MOON)
    sun_dev = _angle(propagate_command(command.sun_elements, command.sun_rates, t), sun_true)
    moon_dev = _angle(propagate_command(command.moon_elements, command.moon_rates, t), moon_true)
    pos = np.linalg.norm(diff, axis=1)
    return CommandCheck(t, rtn, pos, along_up, float(np.max(np.abs(rtn[:, 1]))), float(np.max(np.abs(rtn[:, 0]))),
                        float(np.max(np.abs(rtn[:, 2]))), float(np.max(pos)), jump, sun_dev, moon_dev,
                        float(np.max(sun_dev)), float(np.max(moon_dev)))


# --------------------------------------------------------------------------------------------
# Procedure-facing forms (UTC dates, the previous command as the TC gave it)
# --------------------------------------------------------------------------------------------

def _tdb(utc, name: str) -> float:
    from fcp.algorithms import ephemerides as eph

    try:
        return float(eph.utc_to_tdb_seconds([utc])[0])
    except AlgorithmInputError as exc:
        raise AlgorithmInputError(f"{name}: {exc}") from None


_ELEMENT_PORTS = (("a", "km", "semi-major axis"), ("e", "1", "eccentricity"), ("i", "rad", "inclination"),
                  ("raan", "rad", "right ascension of the ascending node"), ("argp", "rad", "argument of perigee"),
                  ("mean_anomaly", "rad", "mean anomaly"))
_ORBIT_BODIES = (("sc", "elements", "rates", "S/C"), ("sun", "sun_elements", "sun_rates", "Sun (geocentric, DE421)"),
                 ("moon", "moon_elements", "moon_rates", "Moon (geocentric, DE421)"))


def _item(attribute: str, index: int) -> Callable[[Any], float]:
    return lambda result: float(getattr(result, attribute)[index])


def _rate_unit(unit: str) -> str:
    return "1/s" if unit == "1" else f"{unit}/s"


_COMMAND_OUTPUTS = {"command": Port("1", (), "the command (for the check steps)", kind="any")}
_COMMAND_OUTPUTS["t0"] = Port("s", (), "t0, TDB seconds since J2000 (the TC's time scale, representative)")
_COMMAND_EXTRACT: dict[str, Callable[[Any], Any]] = {"command": lambda result: result,
                                                     "t0": lambda result: result.epoch_tdb_s}
for _body, _els, _rts, _what in _ORBIT_BODIES:
    for _k, (_name, _unit, _desc) in enumerate(_ELEMENT_PORTS):
        _COMMAND_OUTPUTS[f"{_body}_{_name}"] = Port(_unit, (), f"{_what} {_desc} at t0, angles in [0, 2 pi)")
        _COMMAND_EXTRACT[f"{_body}_{_name}"] = _item(_els, _k)
        _COMMAND_OUTPUTS[f"{_body}_{_name}_rate"] = Port(_rate_unit(_unit), (), f"{_what} {_desc} rate, t0 to t1")
        _COMMAND_EXTRACT[f"{_body}_{_name}_rate"] = _item(_rts, _k)
_FD_ORBIT_INPUTS = {
    "times": Port("s", (None,), "FD orbit times from t0"),
    "positions": Port("km", (None, 3), "FD orbit positions, ECI J2000"),
    "velocities": Port("km/s", (None, 3), "FD orbit velocities, ECI J2000"),
}


@declare(
    summary="On-board orbit calculator command: osculating elements at t0 and decay rates t0 -> t1 (S/C, Sun, Moon)",
    reference="seed 004 §4",
    inputs={**_FD_ORBIT_INPUTS, "epoch_utc": Port("s", (), "t0, the FD orbit's first sample (UTC)", kind="utc"),
            "interval_s": Port("s", (), "t1 - t0 (7 days)")},
    outputs=_COMMAND_OUTPUTS,
    extract=_COMMAND_EXTRACT,
)
def command_from_fd_orbit(times, positions, velocities, epoch_utc, interval_s=7 * _DAY_S) -> OrbitCommand:
    """:func:`generate_command` with t0 as a UTC date (ISO 8601 with Z), the FD orbit's first sample."""
    return generate_command(times, positions, velocities, _tdb(epoch_utc, "epoch_utc"), interval_s)


@declare(
    summary="Command check: on-board emulation (Eq. 7) vs the FD orbit, RTN errors, Sun and Moon depointing",
    reference="seed 004 §4-5",
    inputs={"command": Port("1", (), "the command (orbit_calculator.command)", kind="any"), **_FD_ORBIT_INPUTS,
            "epoch_utc": Port("s", (), "t0 (UTC)", kind="utc"),
            "uplink_utc": Port("s", (), "execution time of the command (UTC)", kind="utc")},
    outputs={"offsets": Port("s", (None,), "time from t0"),
             "rtn_errors": Port("km", (None, 3), "on-board minus FD: radial, along-track, cross-track"),
             "along_track_at_uplink": Port("km", (), "along-track error at the uplink time"),
             "max_along_track": Port("km", (), "largest |along-track error| over the interval"),
             "max_radial": Port("km", (), "largest |radial error|"),
             "max_cross_track": Port("km", (), "largest |cross-track error|"),
             "max_position_error": Port("km", (), "largest position error"),
             "sun_depointing": Port("rad", (None,), "on-board vs DE421 Earth-Sun direction"),
             "moon_depointing": Port("rad", (None,), "on-board vs DE421 Earth-Moon direction"),
             "max_sun_depointing": Port("rad", (), "largest Sun depointing"),
             "max_moon_depointing": Port("rad", (), "largest Moon depointing")},
)
def check_fd_orbit_command(command: OrbitCommand, times, positions, velocities, epoch_utc, uplink_utc) -> CommandCheck:
    """:func:`check_command` with t0 and the uplink (execution) time as UTC dates."""
    t0 = _tdb(epoch_utc, "epoch_utc")
    return check_command(command, times, positions, velocities, t0, _tdb(uplink_utc, "uplink_utc") - t0)


@declare(
    summary="Jump of the on-board S/C position at the uplink from the previous command to the new one",
    reference="seed 004 §4",
    inputs={"command": Port("1", (), "the new command", kind="any"),
            "previous_command": Port("1", (2, 6), "previous command: elements [a km, e, i, raan, argp, M rad], rates per s"),
            "epoch_utc": Port("s", (), "t0 of the new command (UTC)", kind="utc"),
            "previous_epoch_utc": Port("s", (), "t0 of the previous command (UTC)", kind="utc"),
            "uplink_utc": Port("s", (), "execution time (UTC)", kind="utc")},
    outputs={"jump": Port("km", (), "distance between the two on-board positions at the uplink")},
)
def command_jump(command: OrbitCommand, previous_command, epoch_utc, previous_epoch_utc, uplink_utc) -> float:
    """Distance (km) between the on-board positions of the new and of the previous command at the uplink.

    ``previous_command`` : array_like, shape (2, 6)
        The previous command as uplinked: row 0 the elements ``[a_km, e, i, raan, argp, M]`` (rad),
        row 1 their rates (per s); ``previous_epoch_utc`` its t0.
    """
    prev = np.asarray(previous_command, dtype=float)
    if prev.shape != (2, 6) or not np.all(np.isfinite(prev)):
        raise AlgorithmInputError(
            f"previous_command: expected shape (2, 6), elements then rates, finite, got shape {prev.shape}")
    if not prev[0, 0] > 0.0:
        raise AlgorithmInputError(
            f"previous_command: expected a positive semi-major axis (km) in row 0, got {prev[0, 0]:g} "
            "(give the previous command's parameters, or do not check the jump)")
    t0 = _tdb(epoch_utc, "epoch_utc")
    up = _tdb(uplink_utc, "uplink_utc") - t0
    here = propagate_command(command.elements, command.rates, [up])
    there = propagate_command(prev[0], prev[1], [up + t0 - _tdb(previous_epoch_utc, "previous_epoch_utc")])
    return float(np.linalg.norm(here - there))
