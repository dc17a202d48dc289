"""Ground guidance and ephemerides uploads: from profiles to the fields of TC(172,100) and
TC(172,97) (RO-MMT-TN-2180 §5.2.3), and the attitude a set of guidance segments commands.

The segmentation itself is algorithms/chebyshev.py; this module shifts profiles to on-board time,
turns segments into the per-segment tables the TCs carry (coefficients zero-padded to
``max_order + 1``), and evaluates the commanded attitude for continuity checks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fcp.algorithms import chebyshev
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import Port, declare
from fcp.algorithms.quaternion import angle_between, qconj, qmul

#: Coefficients per component in the TCs: degree <= 7, the flight software limit (§5.2.2).
N_COEFFICIENTS = chebyshev.MAX_ORDER_LIMIT + 1


@dataclass(frozen=True)
class GuidanceSegments:
    """TC(172,100) GRD_GUID.set_segments_initialisation fields, one row per segment."""

    count: int
    tc_date: np.ndarray  # (n,) OBT s
    start: np.ndarray  # (n,) OBT s
    end: np.ndarray  # (n,) OBT s
    degree: np.ndarray  # (n,)
    coeff_q0: np.ndarray  # (n, 8) scalar part
    coeff_q1: np.ndarray  # (n, 8)
    coeff_q2: np.ndarray  # (n, 8)
    coeff_q3: np.ndarray  # (n, 8)
    accel_flag: np.ndarray  # (n,) 1 where the feed-forward torque is computed on board
    max_pointing_error: float  # rad, over every sample, from the 1750A coefficients
    max_rate_error: float  # rad/s
    start_error: float  # rad, commanded attitude at the first sample vs the profile's
    end_error: float  # rad, commanded attitude at the last sample vs the profile's
    # rad/s: the rate the polynomials' derivative commands at the samples against the profile's
    # rates (NaN when no rates are given); the seed's test (max_rate_error) uses sample-step rates
    max_derivative_rate_error: float = math.nan
    segments: tuple = ()


@dataclass(frozen=True)
class EphemerisSegments:
    """TC(172,97) EPH_MGR.set_segments_initialisation fields, one row per segment."""

    count: int
    tc_date: np.ndarray
    start: np.ndarray
    end: np.ndarray
    degree: np.ndarray  # deg_earth = deg_sun
    coeff_earth_x: np.ndarray  # (n, 8) km
    coeff_earth_y: np.ndarray
    coeff_earth_z: np.ndarray
    coeff_sun_x: np.ndarray
    coeff_sun_y: np.ndarray
    coeff_sun_z: np.ndarray
    max_earth_error: float  # rad
    max_sun_error: float  # rad
    segments: tuple = ()


def _padded(segments, component: int) -> np.ndarray:
    table = np.zeros((len(segments), N_COEFFICIENTS))
    for i, segment in enumerate(segments):
        table[i, : segment.degree + 1] = segment.coefficients[component]
    table.setflags(write=False)
    return table


def _column(values, dtype=float) -> np.ndarray:
    array = np.array(values, dtype=dtype)
    array.setflags(write=False)
    return array


def continuous_quaternions(quaternions) -> np.ndarray:
    """Flip the sign of samples so that consecutive quaternions stay in one hemisphere (q and -q
    are the same attitude; a sign jump would wreck the polynomial fit)."""
    q = np.array(quaternions, dtype=float)
    if q.ndim != 2 or q.shape[1] != 4:
        raise AlgorithmInputError(f"quaternions: expected shape (n, 4), got {q.shape}")
    signs = np.sign(np.einsum("ij,ij->i", q[1:], q[:-1]))
    signs[signs == 0] = 1.0
    q[1:] *= np.cumprod(signs)[:, None]
    return q


def _by_segment(segments, t):
    """``(segment, mask)`` for each segment covering some of the OBTs ``t`` (a time on a boundary
    belongs to the later segment, the last end to the last one)."""
    starts = np.array([s.start for s in segments])
    index = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(segments) - 1)
    for k in np.unique(index):
        yield segments[k], index == k


def commanded_attitude(segments, t) -> np.ndarray:
    """Unit quaternions the guidance segments command at OBT ``t`` (shape (n, 4))."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    out = np.empty((t.size, 4))
    for segment, mask in _by_segment(segments, t):
        out[mask] = chebyshev.evaluate_segment(segment, t[mask])
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def commanded_rate(segments, t) -> np.ndarray:
    """Body rates (rad/s, shape (n, 3)) the segments command at OBT ``t``: ``2 vec(q* dq/dt)``
    with ``q`` the normalised polynomial attitude (Hamilton product, body frame)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    out = np.empty((t.size, 3))
    for seg, mask in _by_segment(segments, t):
        length = seg.end - seg.start
        tau = (2.0 * (t[mask] - seg.start) - length) / length
        q = np.stack([np.polynomial.chebyshev.chebval(tau, c) for c in seg.coefficients], -1)
        dq = np.stack([np.polynomial.chebyshev.chebval(tau, np.polynomial.chebyshev.chebder(c)) * 2.0 / length
                       for c in seg.coefficients], -1)
        norm = np.linalg.norm(q, axis=1, keepdims=True)
        unit, unit_dot = q / norm, dq / norm - q * np.sum(q * dq, axis=1, keepdims=True) / norm**3
        out[mask] = 2.0 * qmul(qconj(unit), unit_dot)[:, 1:]
    return out


@declare(
    summary="Guidance segments of an attitude profile: the fields of TC(172,100)",
    reference="seed 000 §5",
    inputs={
        "times": Port("s", (None,), "profile times from its start"),
        "quaternions": Port("1", (None, 4), "attitude profile, scalar first"),
        "t_start": Port("s", (), "OBT of the first sample", kind="time"),
        "tc_date": Port("s", (), "OBT at which the TC is sent", kind="time"),
        "thd_angle": Port("rad", (), "pointing error threshold (0.01 deg nominal)"),
        "thd_rate": Port("rad/s", (), "rate error threshold (1e-4 deg/s nominal)"),
        "acc_limit": Port("rad/s^2", (), "feed-forward torque acceleration limit"),
        "max_order": Port("1", (), "highest degree (<= 7)"),
        "nb_max": Port("1", (), "most dichotomy iterations"),
        "rates": Port("rad/s", (None, 3), "profile body rates, to report the derivative rate error"),
    },
    outputs={
        "count": Port("1", (), "nb_segments"),
        "tc_date": Port("s", (None,), "tc_date per segment (OBT)"),
        "start": Port("s", (None,), "segment_start_time (OBT)"),
        "end": Port("s", (None,), "segment_end_time (OBT)"),
        "degree": Port("1", (None,), "deg_poly"),
        "max_derivative_rate_error": Port("rad/s", (), "rate from the polynomials' derivative vs the profile (information)"),
        "coeff_q0": Port("1", (None, 8), "coeff_scal, 1750A-representable, zero-padded"),
        "coeff_q1": Port("1", (None, 8), "coeff_vect_X"),
        "coeff_q2": Port("1", (None, 8), "coeff_vect_Y"),
        "coeff_q3": Port("1", (None, 8), "coeff_vect_Z"),
        "accel_flag": Port("1", (None,), "is_acceleration_computed (1/0)"),
        "max_pointing_error": Port("rad", (), "largest pointing error of the segments"),
        "max_rate_error": Port("rad/s", (), "largest rate error of the segments"),
        "start_error": Port("rad", (), "commanded vs profile attitude at the first sample"),
        "end_error": Port("rad", (), "commanded vs profile attitude at the last sample"),
    },
)
def guidance_segments(times, quaternions, t_start, tc_date, thd_angle=chebyshev.THD_ANGLE_DEFAULT,
                      thd_rate=chebyshev.THD_RATE_DEFAULT, acc_limit=chebyshev.ACC_LIMIT_DEFAULT,
                      max_order=chebyshev.MAX_ORDER_LIMIT, nb_max=chebyshev.NB_MAX_DEFAULT,
                      progress=None, rates=None) -> GuidanceSegments:
    """Guidance segments of an attitude profile starting at OBT ``t_start`` (RO-MMT-TN-2180 §5).

    Parameters
    ----------
    times : array_like, shape (n,), s
        Profile times from its start (a slew profile's ``times``).
    quaternions : array_like, shape (n, 4)
        Attitude wrt J2000, scalar first (signs made continuous here).
    t_start : float, OBT s
        On-board time of the first sample (GSP entry / slew start).
    tc_date : float, OBT s
        Sending date of the TC, repeated for every segment.
    thd_angle, thd_rate, acc_limit : float, rad, rad/s, rad/s^2
        §5.2.2.2 thresholds (0.01 deg, 1e-4 deg/s, 3e-5 rad/s^2 nominally; 0.1 deg for the inertia
        calibration slew, §13.2.1).
    progress : callable(done_s, total_s), optional
        Called as the segmentation advances (a terminal progress bar).
    rates : array_like, shape (n, 3), rad/s, optional
        The profile's body rates: reported against the rates the polynomials' derivative commands
        at every sample (``max_derivative_rate_error``).  Information, not a seed test: the seed
        tests rates over sample steps, and a bang-coast-bang profile's acceleration jumps make the
        derivative rate differ more near them.
    """
    times = np.array(times, dtype=float)
    q = continuous_quaternions(quaternions)
    if times.size >= 3:
        dt = times[1] - times[0]
        if 0 < times[-1] - times[-2] < dt * (1 - 1e-9):
            # a slew ends at t_S, between two grid points: the attitude then holds q_final, so the
            # profile's last sample moves to the next grid point with the same attitude (the
            # segments need the uniform grid of §5.2.2)
            times[-1] = times[-2] + dt
    obt = float(t_start) + times
    segments = chebyshev.fit_segments(obt, q, "guidance", max_order=max_order, nb_max=nb_max,
                                      thd_angle=thd_angle, thd_rate=thd_rate, acc_limit=acc_limit,
                                      progress=progress)
    ends = commanded_attitude(segments, [obt[0], obt[-1]])
    n = len(segments)
    derivative_error = math.nan
    if rates is not None:
        rates = np.asarray(rates, dtype=float)
        if rates.shape != (obt.size, 3):
            raise AlgorithmInputError(f"rates: expected shape ({obt.size}, 3) like the profile, got {rates.shape}")
        derivative_error = float(np.max(np.linalg.norm(commanded_rate(segments, obt) - rates, axis=1)))
    return GuidanceSegments(
        count=n, tc_date=_column([float(tc_date)] * n), start=_column([s.start for s in segments]),
        end=_column([s.end for s in segments]), degree=_column([s.degree for s in segments]),
        coeff_q0=_padded(segments, 0), coeff_q1=_padded(segments, 1), coeff_q2=_padded(segments, 2),
        coeff_q3=_padded(segments, 3), accel_flag=_column([1.0 if s.accel_flag else 0.0 for s in segments]),
        max_pointing_error=max(s.max_errors["pointing_rad"] for s in segments),
        max_rate_error=max(s.max_errors["rate_rad_s"] for s in segments),
        start_error=angle_between(ends[0], q[0]), end_error=angle_between(ends[1], q[-1]),
        max_derivative_rate_error=derivative_error, segments=tuple(segments))


@declare(
    summary="Ephemerides segments of an arc: the fields of TC(172,97)",
    reference="seed 000 §5",
    inputs={"times": Port("s", (None,), "time of each sample from the arc start"),
            "values": Port("km", (None, 6), "Earth->S/C then Sun->S/C positions"),
            "t_start": Port("s", (), "OBT of the arc start", kind="time"),
            "tc_date": Port("s", (), "OBT at which the TC is sent", kind="time"),
            "thd_earth": Port("rad", (), "Earth->S/C direction threshold"),
            "thd_sun": Port("rad", (), "Sun->S/C direction threshold"),
            "max_order": Port("1", (), "highest degree (<= 7)"),
            "nb_max": Port("1", (), "most dichotomy iterations")},
    outputs={
        "count": Port("1", (), "nb_segments"),
        "tc_date": Port("s", (None,), "tc_date per segment (OBT)"),
        "start": Port("s", (None,), "segment_start_time (OBT)"),
        "end": Port("s", (None,), "segment_end_time (OBT)"),
        "degree": Port("1", (None,), "deg_earth = deg_sun"),
        **{f"coeff_{body}_{axis}": Port("km", (None, 8), f"{body}->S/C {axis.upper()} coefficients, 1750A")
           for body in ("earth", "sun") for axis in "xyz"},
        "max_earth_error": Port("rad", (), "largest Earth->S/C direction error"),
        "max_sun_error": Port("rad", (), "largest Sun->S/C direction error"),
    },
)
def ephemeris_segments(times, values, t_start, tc_date, thd_earth=chebyshev.THD_EARTH_DEFAULT,
                       thd_sun=chebyshev.THD_SUN_DEFAULT, max_order=chebyshev.MAX_ORDER_LIMIT,
                       nb_max=chebyshev.NB_MAX_DEFAULT, progress=None) -> EphemerisSegments:
    """Ephemerides segments of an arc (RO-MMT-TN-2180 §5): ``values`` (n, 6) are the Earth->S/C then
    Sun->S/C positions (km) at ``times`` (s from the arc start, which is OBT ``t_start``)."""
    obt = float(t_start) + np.asarray(times, dtype=float)
    segments = chebyshev.fit_segments(obt, values, "ephemeris",
                                      max_order=max_order, nb_max=nb_max, thd_earth=thd_earth, thd_sun=thd_sun,
                                      progress=progress)
    n = len(segments)
    return EphemerisSegments(
        count=n, tc_date=_column([float(tc_date)] * n), start=_column([s.start for s in segments]),
        end=_column([s.end for s in segments]), degree=_column([s.degree for s in segments]),
        coeff_earth_x=_padded(segments, 0), coeff_earth_y=_padded(segments, 1), coeff_earth_z=_padded(segments, 2),
        coeff_sun_x=_padded(segments, 3), coeff_sun_y=_padded(segments, 4), coeff_sun_z=_padded(segments, 5),
        max_earth_error=max(s.max_errors["earth_direction_rad"] for s in segments),
        max_sun_error=max(s.max_errors["sun_direction_rad"] for s in segments),
        segments=tuple(segments))
