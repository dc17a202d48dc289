"""Simulated IMP gyro telemetry of the solar-array flexible modes calibration (RO-MMT-TN-2180 §14.5).

Used by dry runs and tests of FCP-AC0600 instead of the Rosace simulator of the seed.  The
spacecraft rate about the excited axis is a sum of damped sinusoids (one per flexible mode)
starting at the thruster actuation of the wheel off-loading (WOL); the gyro is modelled as the
IMP is: a rate-integrating gyro whose accumulated angle carries angular random walk (ARW) and
read-out noise, is quantised to its lsb, and is differenced at the TM rate to give the rate TM.
The quantisation step of the rate TM is therefore ``lsb_rad * f_tm``.

Everything is deterministic for a given ``seed`` (``numpy.random.default_rng``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import GYRO_CHANNELS, OBT_CHANNEL, Port, channel, simulator

__all__ = [
    "simulate_pointing_tm",
    "simulate_pre_pass_tm",
    "GyroModel",
    "REF13_GYRO",
    "SEED_REF4_GYRO",
    "FlexibleMode",
    "DEFAULT_CALIBRATION_MODES",
    "CALIBRATION_AXIS",
    "true_flexible_rate",
    "simulate_flexible_rate",
    "simulate_calibration_tm",
]


@dataclass(frozen=True)
class GyroModel:
    """IMP gyro noise model (RO-MMT-TN-2180 Table 14.5-3 and §14.5.1.4).

    Attributes
    ----------
    read_out_noise_rad : float
        White noise on the accumulated angle (rad, 1 sigma per sample).
    arw_deg_sqrt_h : float
        Angular random walk (deg/sqrt(h)); the angle increment over ``dt`` seconds has a standard
        deviation of ``arw_rad_sqrt_s * sqrt(dt)``.
    lsb_rad : float
        Quantisation step of the accumulated angle (rad); 0 for no quantisation (with no read-out
        noise, the rate TM then carries exactly white Gaussian noise of ``arw_rad_sqrt_s *
        sqrt(f_tm)`` rad/s: the model of the Cramér–Rao bound of algorithms/cramer_rao.py).
    """

    read_out_noise_rad: float = 0.3e-6
    arw_deg_sqrt_h: float = 0.0022
    lsb_rad: float = 1e-6

    @property
    def arw_rad_sqrt_s(self) -> float:
        """ARW in rad/sqrt(s): deg -> rad, and 1/sqrt(h) = 1/(60 sqrt(s))."""
        return math.radians(self.arw_deg_sqrt_h) / 60.0


#: Values of ref. [13] (tests on the real IMP), used by the seed's torsion simulation.
REF13_GYRO = GyroModel()
#: Values of ref. [4]; with them the seed could not see the torsion mode (§14.5.1.4).
SEED_REF4_GYRO = GyroModel(read_out_noise_rad=4.848e-6, arw_deg_sqrt_h=0.01, lsb_rad=1e-6)


@dataclass(frozen=True)
class FlexibleMode:
    """One flexible mode seen in the rate: ``A exp(-xi wn tau) sin(wd tau + phase)``, tau >= 0.

    Attributes
    ----------
    frequency_hz : float
        Natural (free-free) frequency fn (Hz); wn = 2 pi fn, wd = wn sqrt(1 - xi^2).
    damping_ratio : float
        Free-free damping ratio xi (no unit), 0 <= xi < 1.
    amplitude_rad_s : float
        Rate amplitude at the excitation (rad/s).
    phase_rad : float
        Phase at the excitation (rad); 0 makes the rate start from zero.
    """

    frequency_hz: float
    damping_ratio: float
    amplitude_rad_s: float
    phase_rad: float = 0.0


#: Axis of the rate TM carrying each calibrated mode (RO-MMT-TN-2180 §14.3.1): 0 = X, 1 = Y, 2 = Z.
CALIBRATION_AXIS = {"in_plane": 0, "torsion": 1, "out_of_plane": 2}

# Frequencies: nominal free-free values of Table 14.2-3, lambda * f_c unrounded (0.1929, 0.4683,
# 0.7603, 0.5551 Hz): off the 1/T_calib = 0.01 Hz DFT grid as a real mode is, so that a dry run
# shows the bias of the seed's DFT peak picking honestly (0.19, 0.47 and 0.76 Hz, the rounded
# values, lie on bins; the in-plane mode is still near one, 0.03 bin away). Damping: Table 14.2-8.
# Amplitudes are REPRESENTATIVE, not from the seed (its figures are not reproduced): chosen so
# that the torsion rate is a few gyro lsb steps (lsb * f_tm = 8e-6 rad/s; total rate noise about
# 5e-6 rad/s rms), "much lower than for the two other flexible modes" (§14.5.1.4), and the 2nd
# out-of-plane mode a quarter of the 1st.  At 3e-5 rad/s the torsion damping ratio, read 40 s
# after the WOL, scatters by 3.8 % (1 sigma) and misses 10 % for some seeds; 5e-5 gives 2.3 %.
DEFAULT_CALIBRATION_MODES: dict[str, tuple[FlexibleMode, ...]] = {
    "out_of_plane": (FlexibleMode(0.064 * 3.0135, 7.5e-3, 2.0e-4), FlexibleMode(0.42 * 1.1149, 2.8e-3, 5.0e-5, 1.0)),
    "in_plane": (FlexibleMode(0.296 * 2.5687, 6.4e-3, 1.5e-4),),
    "torsion": (FlexibleMode(0.55 * 1.0093, 2.5e-3, 5.0e-5),),
}

# WOL sequence timing (representative, not from the seed): the thrusters fire shortly after the
# WOL entry, 10 s later if the RCS ORB was not switched on before (§14.3.1, margin Δt); the wheels
# then reach their reference with a first-order response, and the AOCMS returns to GSEP once
# every wheel is within _WOL_EXIT_TOLERANCE_NMS of its reference.
_FIRING_DELAY_S = 1.0
_RCS_SWITCH_ON_S = 10.0
_WHEEL_TIME_CONSTANT_S = 0.7
_WOL_EXIT_TOLERANCE_NMS = 0.01


def _as_modes(modes: Iterable[FlexibleMode | Sequence[float]]) -> tuple[FlexibleMode, ...]:
    out = []
    for i, m in enumerate(modes):
        mode = m if isinstance(m, FlexibleMode) else FlexibleMode(*(float(v) for v in m))
        if not (mode.frequency_hz > 0 and 0 <= mode.damping_ratio < 1
                and math.isfinite(mode.amplitude_rad_s) and math.isfinite(mode.phase_rad)):
            raise AlgorithmInputError(
                f"modes[{i}]: expected frequency_hz > 0, 0 <= damping_ratio < 1 and finite "
                f"amplitude and phase, got {mode}")
        out.append(mode)
    return tuple(out)


def _gyro_model(read_out_noise, arw, lsb) -> GyroModel:
    """REF13_GYRO with the given values (read-out noise rad, ARW deg/sqrt(h), lsb rad) replacing its own."""
    values = {"gyro_read_out_noise": read_out_noise, "gyro_arw": arw, "gyro_lsb": lsb}
    for name, value in values.items():
        if value is not None and not (math.isfinite(float(value)) and float(value) >= 0):
            raise AlgorithmInputError(f"{name}: expected a finite value >= 0, got {value!r}")
    # "+ 0.0" turns a -0.0 (e.g. 0 * -2e-6 in a campaign's expression) into 0.0, which numpy's
    # uniform(0, lsb) would refuse
    return GyroModel(
        read_out_noise_rad=REF13_GYRO.read_out_noise_rad if read_out_noise is None else float(read_out_noise) + 0.0,
        arw_deg_sqrt_h=REF13_GYRO.arw_deg_sqrt_h if arw is None else float(arw) + 0.0,
        lsb_rad=REF13_GYRO.lsb_rad if lsb is None else float(lsb) + 0.0)


def _uniform_grid(t: np.ndarray) -> float:
    """Check that ``t`` is a uniform increasing grid; return its step (s)."""
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
        raise AlgorithmInputError(
            f"t: expected a 1-D array of at least 2 finite times in s, got shape {t.shape}")
    steps = np.diff(t)
    dt = float(np.median(steps))
    if dt <= 0 or np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise AlgorithmInputError(
            f"t: expected a uniform increasing time grid, got steps from {steps.min():g} to "
            f"{steps.max():g} s (resample the times onto the TM grid)")
    return dt


def true_flexible_rate(t, modes, t_excitation: float = 0.0) -> np.ndarray:
    """True spacecraft rate (rad/s) of the flexible modes at times ``t`` (s), zero before
    ``t_excitation`` (s).

    Parameters
    ----------
    t : array_like, shape (n,)
        Times (s).
    modes : iterable of FlexibleMode or (frequency_hz, damping_ratio, amplitude_rad_s[, phase_rad])
    t_excitation : float
        Time of the excitation (s).
    """
    return _flexible_response(np.asarray(t, dtype=float), _as_modes(modes), t_excitation, False)


def _flexible_response(t, modes, t_excitation, integrate):
    """Rate, or its exact integral from the excitation (the angle, rad), of the modes."""
    tau = t - t_excitation
    on = tau >= 0
    out = np.zeros_like(t)
    for m in modes:
        wn = 2.0 * math.pi * m.frequency_hz
        s = complex(-m.damping_ratio * wn, wn * math.sqrt(1.0 - m.damping_ratio**2))
        c = m.amplitude_rad_s * np.exp(1j * m.phase_rad)
        e = np.exp(s * tau[on])
        # rate = Im(c e^{s tau}); its integral from 0 to tau is Im(c (e^{s tau} - 1) / s).
        out[on] += np.imag(c * (e - 1.0) / s) if integrate else np.imag(c * e)
    return out


def simulate_flexible_rate(t, modes, gyro: GyroModel = REF13_GYRO,
                           seed: int | np.random.SeedSequence = 0,
                           t_excitation: float | None = None) -> np.ndarray:
    """Rate TM (rad/s) measured by the IMP gyro while the flexible modes oscillate.

    The true rate (:func:`true_flexible_rate`) is integrated exactly to an angle; ARW (a random
    walk of ``gyro.arw_rad_sqrt_s * sqrt(dt)`` per step) and read-out noise are added to the
    angle, which is quantised to ``gyro.lsb_rad`` and differenced: sample k is
    ``(theta_q[k] - theta_q[k-1]) / dt``, the mean rate over the step ending at ``t[k]``, so the
    TM takes values on multiples of ``gyro.lsb_rad / dt``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform TM times (s), e.g. 8 Hz.
    modes : iterable of FlexibleMode or (frequency_hz, damping_ratio, amplitude_rad_s[, phase_rad])
    gyro : GyroModel
        Noise model; default ref. [13] values (Table 14.5-3).
    seed : int or numpy.random.SeedSequence
        Seed of ``numpy.random.default_rng``: same seed, same TM.
    t_excitation : float, optional
        Time (s) the modes start from; default ``t[0]``.

    Returns
    -------
    ndarray, shape (n,)
        Measured rate (rad/s).
    """
    t = np.asarray(t, dtype=float)
    dt = _uniform_grid(t)
    modes = _as_modes(modes)
    t0 = float(t[0]) if t_excitation is None else float(t_excitation)
    rng = np.random.default_rng(seed)
    t_ext = np.concatenate(([t[0] - dt], t))
    angle = _flexible_response(t_ext, modes, t0, True)
    angle += rng.uniform(0.0, gyro.lsb_rad)  # the counter's arbitrary origin within one lsb
    angle += np.cumsum(rng.normal(0.0, gyro.arw_rad_sqrt_s * math.sqrt(dt), t_ext.size))
    angle += rng.normal(0.0, gyro.read_out_noise_rad, t_ext.size)
    if gyro.lsb_rad == 0:
        return np.diff(angle) / dt
    counts = np.round(angle / gyro.lsb_rad).astype(np.int64)
    return np.diff(counts) * (gyro.lsb_rad / dt)


@simulator(
    summary="TM of an inertial pointing: commanded attitude, wheel speeds, gyro noise",
    reference="seed 000 §4.2.2.2",
    inputs={"q_attitude": Port("1", (4,), "commanded attitude, scalar first"),
            "wheel_speeds": Port("rad/s", (3,), "wheel speeds, wheel frame"),
            "t_end": Port("s", (), "OBT of the last sample", kind="time"),
            "seed": Port("1", (), "random seed of the gyro noise")},
    channels={**OBT_CHANNEL, **{f"q{i}": channel("1", f"commanded attitude q{i} (scalar first)") for i in range(4)},
              **{f"w_{w}": channel("rad/s", f"speed of RWA {w.upper()}, wheel frame") for w in "abc"},
              **GYRO_CHANNELS, "aocms_phase": channel("1", "AOCMS phase: WDP", "string")},
)
def simulate_pointing_tm(q_attitude, wheel_speeds, t_end: float = 100000.0, duration: float = 60.0,
                         f_tm: float = 8.0, seed: int = 0) -> dict[str, np.ndarray]:
    """TM of an inertial pointing before a slew: commanded attitude, wheel speeds, gyro noise.

    Channels ``obt`` (s), ``q0``..``q3`` (commanded attitude, scalar first), ``w_a``, ``w_b``,
    ``w_c`` (wheel speeds, rad/s), ``rate_x``..``rate_z`` (rad/s) and ``aocms_phase`` ("WDP"),
    over ``[t_end - duration, t_end]`` (s).
    """
    q = np.asarray(q_attitude, dtype=float)
    w = np.asarray(wheel_speeds, dtype=float)
    if q.shape != (4,) or abs(np.linalg.norm(q) - 1.0) > 1e-6:
        raise AlgorithmInputError(f"q_attitude: expected a unit quaternion [q0, q1, q2, q3], got {q.tolist()}")
    if w.shape != (3,) or not np.all(np.isfinite(w)):
        raise AlgorithmInputError(f"wheel_speeds: expected 3 finite values in rad/s, got shape {w.shape}")
    n = int(round(duration * f_tm)) + 1
    obt = t_end - duration + np.arange(n) / f_tm
    tm: dict[str, np.ndarray] = {"obt": obt}
    for i in range(4):
        tm[f"q{i}"] = np.full(n, q[i])
    for i, name in enumerate(("w_a", "w_b", "w_c")):
        tm[name] = np.full(n, w[i])
    for axis, child in zip(("rate_x", "rate_y", "rate_z"), np.random.SeedSequence(seed).spawn(3)):
        tm[axis] = simulate_flexible_rate(obt, (), seed=child)
    tm["aocms_phase"] = np.full(n, "WDP")
    return tm


_WHEEL_MOMENTA = {f"h_rw_{w}": channel("N.m.s", f"angular momentum of RWA {w.upper()}") for w in "abc"}
_CALIBRATION_CHANNELS = {**OBT_CHANNEL, **GYRO_CHANNELS, **_WHEEL_MOMENTA,
                         "aocms_phase": channel("1", "AOCMS phase: GSEP, WOLP", "string"),
                         "rcs_orb": channel("1", "RCS ORB status: ON, OFF", "string")}


@simulator(
    summary="TM before the pass: steady wheel momenta, NM/GSEP, gyro noise",
    reference="seed 000 §14.5.1",
    inputs={"h_rw_init": Port("N.m.s", (3,), "wheel angular momenta (RWA A, B, C)"),
            "seed": Port("1", (), "random seed of the gyro noise")},
    channels=_CALIBRATION_CHANNELS,
)
def simulate_pre_pass_tm(h_rw_init, t_end: float = 1190.0, duration: float = 60.0,
                         f_tm: float = 8.0, seed: int = 0) -> dict[str, np.ndarray]:
    """TM before a calibration pass: NM/GSEP, steady wheel momenta, gyro noise only.

    Same channels as :func:`simulate_calibration_tm`, over ``[t_end - duration, t_end]`` (s).
    """
    h_init = np.asarray(h_rw_init, dtype=float)
    if h_init.shape != (3,) or not np.all(np.isfinite(h_init)):
        raise AlgorithmInputError(
            f"h_rw_init: expected 3 finite values in N.m.s (RWA A, B, C), got shape {h_init.shape}")
    for name, v in (("f_tm", f_tm), ("duration", duration)):
        if not (math.isfinite(v) and v > 0):
            raise AlgorithmInputError(f"{name}: expected a positive finite value, got {v!r}")
    n = int(round(duration * f_tm)) + 1
    obt = t_end - duration + np.arange(n) / f_tm
    tm: dict[str, np.ndarray] = {"obt": obt}
    for axis, child in zip(("rate_x", "rate_y", "rate_z"), np.random.SeedSequence(seed).spawn(3)):
        tm[axis] = simulate_flexible_rate(obt, (), seed=child)
    for i, name in enumerate(("h_rw_a", "h_rw_b", "h_rw_c")):
        tm[name] = np.full(n, h_init[i])
    tm["aocms_phase"] = np.full(n, "GSEP")
    tm["rcs_orb"] = np.full(n, "ON")
    return tm


@simulator(
    summary="TM of the calibration pass: WOL, wheel momenta to H_ref, flexible modes in the gyro rate",
    reference="seed 000 §14.3.1, §14.5",
    inputs={"mode": Port("1", (), "out_of_plane, in_plane or torsion", kind="string"),
            "h_rw_init": Port("N.m.s", (3,), "wheel angular momenta before the WOL"),
            "delta_h_rw": Port("N.m.s", (3,), "commanded momentum variation"),
            "rcs_orb_on": Port("1", (), "RCS ORB on before the WOL", kind="bool"),
            "seed": Port("1", (), "random seed of the gyro noise"),
            # issue 11 (campaigns): the true modes and the gyro noise, varied by fcp campaign
            "modes": Port("1", (None, 4), "true modes on the excited axis, rows [fn Hz, xi, A rad/s, phase rad] "
                          "(default: Table 14.2-3 frequencies)"),
            "gyro_read_out_noise": Port("rad", (), "gyro read-out noise on the angle (default ref. [13])"),
            "gyro_arw": Port("deg/h^0.5", (), "gyro angular random walk (default ref. [13])"),
            "gyro_lsb": Port("rad", (), "gyro angle quantisation step, 0: none (default ref. [13])")},
    channels=_CALIBRATION_CHANNELS,
)
def simulate_calibration_tm(mode: str, h_rw_init, delta_h_rw, t_wol: float = 1200.0,
                            t_before: float = 10.0, duration: float = 160.0, f_tm: float = 8.0,
                            modes=None, rcs_orb_on: bool = True,
                            seed: int = 0, gyro_read_out_noise: float | None = None,
                            gyro_arw: float | None = None,
                            gyro_lsb: float | None = None) -> dict[str, np.ndarray]:
    """TM of one FCP-AC0600 calibration run: a WOL creating a pure torque (RO-MMT-TN-2180 §14.3.1).

    Parameters
    ----------
    mode : {"out_of_plane", "in_plane", "torsion"}
        Calibrated mode; its oscillation is on rate Z, X or Y respectively.
    h_rw_init : array_like, shape (3,)
        Wheel angular momentum of RWA A, B, C before the WOL (N.m.s).
    delta_h_rw : array_like, shape (3,)
        Commanded variation (N.m.s): the wheels converge to ``h_rw_init + delta_h_rw``.
    t_wol : float
        OBT of the entry into WOLP (s).
    t_before, duration : float
        The TM spans ``[t_wol - t_before, t_wol + duration]`` (s).
    f_tm : float
        TM sampling frequency (Hz).
    modes : iterable of FlexibleMode, optional
        Modes on the excited axis; default :data:`DEFAULT_CALIBRATION_MODES` ``[mode]``.
        Amplitudes are taken as given (not scaled with ``delta_h_rw``).
    rcs_orb_on : bool
        RCS ORB switched on before the WOL; if not, it switches on at the WOL entry and the
        thrusters fire 10 s later.
    seed : int
        Seed of the gyro noise (each axis gets its own child seed).
    gyro_read_out_noise, gyro_arw, gyro_lsb : float, optional
        Gyro noise model overriding :data:`REF13_GYRO`: read-out noise (rad), angular random walk
        (deg/sqrt(h), as Table 14.5-3 and the inertia slew simulator give it) and quantisation
        step (rad, 0: none); the sensitivity campaigns vary them (campaigns/FCP-AC0600-crlb.yaml).

    Returns
    -------
    dict of str to ndarray, all shape (n,)
        ``obt`` (s), ``rate_x``, ``rate_y``, ``rate_z`` (rad/s), ``h_rw_a``, ``h_rw_b``,
        ``h_rw_c`` (N.m.s), ``aocms_phase`` ("GSEP" / "WOLP"), ``rcs_orb`` ("ON" / "OFF").
    """
    if mode not in CALIBRATION_AXIS:
        raise AlgorithmInputError(
            f"mode: expected one of {', '.join(repr(m) for m in CALIBRATION_AXIS)}, got {mode!r}")
    h_init = np.asarray(h_rw_init, dtype=float)
    delta = np.asarray(delta_h_rw, dtype=float)
    for name, v in (("h_rw_init", h_init), ("delta_h_rw", delta)):
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise AlgorithmInputError(
                f"{name}: expected 3 finite values in N.m.s (RWA A, B, C), got shape {v.shape}")
    for name, v in (("f_tm", f_tm), ("duration", duration)):
        if not (math.isfinite(v) and v > 0):
            raise AlgorithmInputError(f"{name}: expected a positive finite value, got {v!r}")
    gyro = _gyro_model(gyro_read_out_noise, gyro_arw, gyro_lsb)
    n = int(round((t_before + duration) * f_tm)) + 1
    obt = t_wol - t_before + np.arange(n) / f_tm
    t_fire = t_wol + _FIRING_DELAY_S + (0.0 if rcs_orb_on else _RCS_SWITCH_ON_S)
    modes = DEFAULT_CALIBRATION_MODES[mode] if modes is None else _as_modes(modes)

    tm: dict[str, np.ndarray] = {"obt": obt}
    axis_seeds = np.random.SeedSequence(seed).spawn(3)
    for axis, name in enumerate(("rate_x", "rate_y", "rate_z")):
        axis_modes = modes if axis == CALIBRATION_AXIS[mode] else ()
        tm[name] = simulate_flexible_rate(obt, axis_modes, gyro=gyro, seed=axis_seeds[axis],
                                          t_excitation=t_fire)

    response = np.where(obt > t_fire, 1.0 - np.exp(-(obt - t_fire) / _WHEEL_TIME_CONSTANT_S), 0.0)
    for i, name in enumerate(("h_rw_a", "h_rw_b", "h_rw_c")):
        tm[name] = h_init[i] + delta[i] * response
    biggest = float(np.max(np.abs(delta)))
    settle = (_WHEEL_TIME_CONSTANT_S * math.log(biggest / _WOL_EXIT_TOLERANCE_NMS)
              if biggest > _WOL_EXIT_TOLERANCE_NMS else 0.0)
    in_wol = (obt >= t_wol) & (obt < t_fire + settle)
    tm["aocms_phase"] = np.where(in_wol, "WOLP", "GSEP")
    tm["rcs_orb"] = np.where(rcs_orb_on | (obt >= t_wol), "ON", "OFF")
    return tm
