"""The algorithms and simulators procedures may call, with typed, unit-carrying signatures.

An explicit mapping (no plugin scanning, no import-time magic): adding an algorithm to fcp means
writing a plain function in algorithms/ and one :class:`Algorithm` entry here, naming the function
as ``"module:function"`` of fcp.algorithms and its inputs that have defaults (``optional``). The
module is imported when the function is first called, so that ``fcp validate`` and ``fcp
algorithms``, which only read the ports, never load the numerical modules (start-up time, issue 7;
tests/language/test_registry.py checks the declarations against the functions).  The entry says,
for every input and output, its shape (``None`` for a free dimension), its unit and what it is;
the validator checks every binding of a procedure against it, and ``fcp algorithms`` prints it.
"""
from __future__ import annotations

import dataclasses
import importlib
import inspect
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from fcp.language.expressions import shape_text
from fcp.language.units import Unit


@dataclass(frozen=True)
class Port:
    """One input or output of an algorithm."""

    unit: str
    shape: tuple
    description: str
    kind: str = "number"  # number | bool | string | time (OBT date, passed in s) | utc (passed ISO) | any
    also_shapes: tuple = ()  # other shapes the function accepts (e.g. a scalar or the seed's 3x3 matrix)

    def shape_for(self, found: tuple | None) -> tuple:
        """The accepted shape ``found`` matches (free dimensions: None), else the main one."""
        for shape in (self.shape, *self.also_shapes):
            if found is None or (len(found) == len(shape) and all(e is None or f is None or e == f for f, e in zip(found, shape))):
                return shape
        return self.shape

    def accepts_shape(self, found: tuple) -> bool:
        return any(len(found) == len(shape) and all(e is None or e == f for f, e in zip(found, shape))
                   for shape in (self.shape, *self.also_shapes))

    @property
    def unit_obj(self) -> Unit:
        return Unit.parse(self.unit)

    def shape_text(self) -> str:
        if self.kind != "number":
            return self.kind
        return "|".join(shape_text(shape) for shape in (self.shape, *self.also_shapes))


@dataclass(frozen=True)
class Algorithm:
    name: str
    target: str | Callable  # "module:function" in fcp.algorithms (or the function itself, e.g. in tests)
    summary: str
    reference: str
    inputs: dict[str, Port]
    outputs: dict[str, Port]
    result_fields: dict[str, str] = field(default_factory=dict)  # output name -> result attribute
    extract: dict[str, Callable[[Any], Any]] = field(default_factory=dict)  # output name -> selector
    channels: dict[str, Port] = field(default_factory=dict)  # simulators: the TM channels they make
    optional: tuple[str, ...] = ()  # inputs the function gives a default

    @property
    def function(self) -> Callable:
        if callable(self.target):
            return self.target
        module, _, name = self.target.partition(":")
        return getattr(importlib.import_module(f"fcp.algorithms.{module}"), name)

    def required_inputs(self) -> list[str]:
        return [name for name in self.inputs if name not in self.optional]

    def call(self, arguments: dict[str, Any]) -> dict[str, Any]:
        """Run the function and map its result onto the declared outputs."""
        result = self.function(**arguments)
        if len(self.outputs) == 1 and not self.result_fields:
            (name,) = self.outputs
            return {name: _native(result)}
        def pick(name):
            if name in self.extract:
                return self.extract[name](result)
            key = self.result_fields.get(name, name)
            return result[key] if isinstance(result, dict) else getattr(result, key)

        return {name: _native(pick(name)) for name in self.outputs}

    @property
    def doc(self) -> str:
        return inspect.getdoc(self.function) or ""


def _native(value):
    if isinstance(value, tuple) and all(isinstance(v, (int, float, np.floating)) for v in value):
        return np.array(value, dtype=float)
    if isinstance(value, np.floating):
        return float(value)
    if dataclasses.is_dataclass(value):
        return value
    return value


_RATE = Port("rad/s", (None,), "S/C angular rate about the excited axis, uniformly sampled from t_start")
_F_TM = Port("Hz", (), "TM sampling frequency (8 Hz in seed 000 §14.3.1)")

ALGORITHMS: dict[str, Algorithm] = {a.name: a for a in [
    Algorithm(
        "flexible_modes.modal_participation_at_com", "flexible_modes:modal_participation_at_com",
        "Modal participation factors of the Y+ SA at the S/C centre of mass, S/C frame (Table 14.2-2)",
        "seed 000 §14.2.1",
        inputs={
            "participation_sa": Port("1", (4, 6), "L_A/SA, SA frame, wrt the attachment point (Table 14.2-1)"),
            "attachment_point": Port("m", (3,), "SA attachment point A, mechanical frame"),
            "com": Port("m", (3,), "S/C centre of mass G, mechanical frame"),
            "sa_to_sc": Port("1", (3, 3), "M_SA->SC (default: Y+ wing, canonical position)"),
        },
        outputs={"l_g_sc": Port("1", (4, 6), "L_G/SC: rows 1st OOP, 2nd OOP, 1st IP, 1st torsion; columns M X,Y,Z then I X,Y,Z")},
        optional=('sa_to_sc',),
    ),
    Algorithm(
        "flexible_modes.predicted_characteristics", "flexible_modes:predicted_characteristics",
        "Predicted free-free frequencies, their min/max ranges and damping ratios (Tables 14.2-3 to 14.2-8)",
        "seed 000 §14.2",
        inputs={
            "participation_at_com": Port("1", (4, 6), "L_G/SC (Table 14.2-2)"),
            "inertia_mean": Port("kg.m^2", (3,), "inertia without SA, mean"),
            "inertia_min": Port("kg.m^2", (3,), "inertia without SA, minimum"),
            "inertia_max": Port("kg.m^2", (3,), "inertia without SA, maximum"),
            "f_cantilever": Port("Hz", (4,), "nominal cantilever frequencies"),
            "f_cantilever_min": Port("Hz", (4,), "minimum cantilever frequencies (Table 14.2-4)"),
            "f_cantilever_max": Port("Hz", (4,), "maximum cantilever frequencies (Table 14.2-4)"),
            "xi_cantilever": Port("1", (), "cantilever damping ratio"),
            "wing_difference": Port("1", (4,), "max cantilever frequency difference between wings (Table 14.2-7)"),
        },
        outputs={
            "ratio_nominal": Port("1", (4,), "lambda with the mean inertias"),
            "ratio_min": Port("1", (4,), "lambda min (max inertias, Table 14.2-5)"),
            "ratio_max": Port("1", (4,), "lambda max (min inertias, Table 14.2-5)"),
            "f_nominal": Port("Hz", (4,), "nominal free-free frequencies (Table 14.2-3)"),
            "f_min": Port("Hz", (4,), "minimum free-free frequencies (Table 14.2-6)"),
            "f_max": Port("Hz", (4,), "maximum free-free frequencies (Table 14.2-6)"),
            "f_min_wings": Port("Hz", (4,), "minimum with different wing frequencies (Table 14.2-7)"),
            "f_max_wings": Port("Hz", (4,), "maximum with different wing frequencies (Table 14.2-7)"),
            "damping_nominal": Port("1", (4,), "free-free damping ratios (Table 14.2-8)"),
        },
    ),
    Algorithm(
        "flexible_modes.wheel_momentum_variation", "flexible_modes:wheel_momentum_variation",
        "Wheel momentum variation in the RW frame for a momentum variation in the S/C frame",
        "seed 000 §14.3.1",
        inputs={
            "delta_h_sc": Port("N.m.s", (3,), "momentum variation in the S/C frame"),
            "sc_to_rw": Port("1", (3, 3), "M_SC->RW, S/C frame to wheel frame (RWA A, B, C)"),
        },
        outputs={"delta_h_rw": Port("N.m.s", (3,), "momentum variation per wheel (RWA A, B, C)")},
    ),
    Algorithm(
        "flexible_modes.damping_time_window", "flexible_modes:damping_time_window",
        "Time for the amplitude to halve, dT = ln 2 / (2 pi xi f)", "seed 000 §14.4.1",
        inputs={"xi_th": Port("1", (), "expected damping ratio"), "f_est": Port("Hz", (), "estimated frequency")},
        outputs={"delta_t": Port("s", (), "time domain of the damping estimation")},
    ),
    Algorithm(
        "flexible_modes.free_free_frequencies", "flexible_modes:free_free_frequencies",
        "Free-free frequencies (and damping ratios) of the SA flexible modes from the rate TM",
        "seed 000 §14.3.4 (method seed); damped-sinusoid fit (default)",
        inputs={
            "rate": _RATE,
            "f_tm": _F_TM,
            "t_calib": Port("s", (), "calibration duration T_calib (frequency resolution 1/T_calib)"),
            "second_mode": Port("1", (), "also estimate the 2nd out-of-plane mode", kind="bool"),
            "method": Port("1", (), "'pencil' (default) or 'seed'", kind="string"),
        },
        outputs={
            "frequencies": Port("Hz", (None,), "estimated free-free frequencies (1st [, 2nd])"),
            "damping_ratios": Port("1", (None,), "damping ratios the fit gives with them", kind="any"),
            "freq": Port("Hz", (None,), "frequency axis of the spectrum"),
            "spectrum": Port("rad/s", (None,), "spectrum of the rate, for the plot"),
        },
        optional=('second_mode', 'method'),
    ),
    Algorithm(
        "flexible_modes.damping_ratio", "flexible_modes:damping_ratio",
        "Free-free damping ratio of the 1st mode of the family from the rate TM",
        "seed 000 §14.4.4 (method seed); damped-sinusoid fit (default)",
        inputs={
            "rate": _RATE,
            "f_tm": _F_TM,
            "f_est": Port("Hz", (), "estimated free-free frequency"),
            "xi_th": Port("1", (), "expected (theoretical) damping ratio"),
            "method": Port("1", (), "'pencil' (default) or 'seed'", kind="string"),
        },
        outputs={"xi": Port("1", (), "estimated damping ratio")},
        optional=('method',),
    ),
]}

_ATTITUDE = Port("1", (4,), "attitude quaternion of the S/C body frame wrt J2000, scalar first")

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "pointing.solar_array_angle", "pointing:solar_array_angle",
        "SA rotation angle facing the Sun at an attitude, and the remaining solar aspect angle",
        "seed 000 §4.2.2.5 (FCP-AC0410); SADM frame representative",
        inputs={"q_attitude": _ATTITUDE, "sun_direction": Port("1", (3,), "S/C-to-Sun direction, J2000")},
        outputs={"angle": Port("rad", (), "SA rotation about +Y (0: SA normal along +X)"),
                 "solar_aspect_angle": Port("rad", (), "Sun angle out of the SA rotation plane")},
    ),
    Algorithm(
        "pointing.antenna_angles", "pointing:antenna_angles",
        "HGA azimuth and elevation pointing at the Earth at an attitude",
        "seed 000 §4.2.2.5 (FCP-AC0450), §8.2.1; APME frame representative",
        inputs={"q_attitude": _ATTITUDE, "earth_direction": Port("1", (3,), "S/C-to-Earth direction, J2000")},
        outputs={"azimuth": Port("rad", (), "about +Z from +X towards +Y"),
                 "elevation": Port("rad", (), "from the XY plane towards +Z")},
    ),
    Algorithm(
        "pointing.zone_margin", "pointing:zone_margin",
        "Margin of an angle to prohibited zones (modulo 2 pi)", "seed 000 §4.2.2.5",
        inputs={"angle": Port("rad", (), "mechanism angle"),
                "zones": Port("rad", (None, 2), "prohibited zones [low, high]")},
        outputs={"inside": Port("1", (), "inside a prohibited zone", kind="bool"),
                 "margin": Port("rad", (), "distance to the nearest zone edge, negative inside")},
    ),
]})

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

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "quaternion.angle_between", "quaternion:angle_between",
        "Rotation angle between two attitudes", "ARCHITECTURE §4 conventions",
        inputs={"p": Port("1", (4,), "attitude, scalar first"), "q": Port("1", (4,), "attitude, scalar first")},
        outputs={"angle": Port("rad", (), "angle of the rotation from p to q, in [0, pi]")},
    ),
    Algorithm(
        "slew.slew_profile", "slew:slew_profile",
        "Single-axis slew profile (GSP or FPAP) within the wheel momentum and torque limits",
        "seed 000 §4", inputs=_SLEW_INPUTS, outputs=_SLEW_OUTPUTS, extract=_SLEW_EXTRACT,
        optional=('t_ramp', 'dt_s', 'dt', 'sun_direction'),
    ),
    Algorithm(
        "slew.slew_sequence", "slew:slew_sequence",
        "Single-axis slews in sequence (e.g. about X, Y then Z for the inertia calibration)",
        "seed 000 §4, §13.2",
        inputs={**{k: v for k, v in _SLEW_INPUTS.items() if k != "q_final"},
                "axes": Port("1", (None, 3), "rotation axis of each slew, S/C frame"),
                "angles": Port("rad", (None,), "rotation angle of each slew")},
        outputs={k: v for k, v in _SLEW_OUTPUTS.items() if k not in ("t_on", "euler_axis", "euler_angle", "alpha")},
        extract=_SLEW_EXTRACT,
        optional=('t_ramp', 'dt_s', 'dt', 'sun_direction'),
    ),
    Algorithm(
        "guidance.guidance_segments", "guidance_segments:guidance_segments",
        "Guidance segments of an attitude profile: the fields of TC(172,100)", "seed 000 §5",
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
        optional=('thd_angle', 'thd_rate', 'acc_limit', 'max_order', 'nb_max', 'rates'),
    ),
]})

_ARC_OUTPUTS = {
    "offsets": Port("s", (None,), "time from the arc start"),
    "values": Port("km", (None, 6), "Earth->S/C then Sun->S/C positions, J2000"),
    "earth_distance_km": Port("km", (), "smallest Earth-S/C distance over the arc"),
    "sun_distance_km": Port("km", (), "smallest Sun-S/C distance over the arc"),
}
_ARC_GRID = {
    "start_utc": Port("s", (), "arc start (UTC)", kind="utc"),
    "duration_s": Port("s", (), "arc duration"),
    "step_s": Port("s", (), "sampling step of the arc"),
}

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "ephemerides.keplerian_arc", "ephemerides:keplerian_arc",
        "Earth->S/C and Sun->S/C positions for a heliocentric Keplerian orbit (Sun, Earth: DE421)",
        "seed 000 §5.2.2.1",
        inputs={"a_km": Port("km", (), "semi-major axis"), "e": Port("1", (), "eccentricity (< 1)"),
                "i_rad": Port("rad", (), "inclination on the J2000 ecliptic"),
                "raan_rad": Port("rad", (), "longitude of the ascending node"),
                "argp_rad": Port("rad", (), "argument of perihelion"),
                "mean_anomaly_rad": Port("rad", (), "mean anomaly at the epoch"),
                "epoch_utc": Port("s", (), "epoch of the elements (UTC)", kind="utc"), **_ARC_GRID},
        outputs=_ARC_OUTPUTS,
    ),
    Algorithm(
        "ephemerides.trajectory_arc", "ephemerides:trajectory_arc",
        "Earth->S/C and Sun->S/C positions for a S/C trajectory file (heliocentric J2000 CSV, or CCSDS OEM)",
        "seed 000 §5.2.2.1",
        inputs={"path": Port("1", (), "trajectory file: CSV (utc or tdb_s, x_km, y_km, z_km) on the grid, or CCSDS OEM (KVN/XML), interpolated", kind="string"), **_ARC_GRID},
        outputs=_ARC_OUTPUTS,
    ),
    Algorithm(
        "guidance.ephemeris_segments", "guidance_segments:ephemeris_segments",
        "Ephemerides segments of an arc: the fields of TC(172,97)", "seed 000 §5",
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
        optional=('thd_earth', 'thd_sun', 'max_order', 'nb_max'),
    ),
]})

def _channel(unit: str, description: str, kind: str = "number") -> Port:
    return Port(unit, (None,), description, kind)


_OBT = {"obt": _channel("s", "on-board time of each sample")}
_GYRO = {f"rate_{axis}": _channel("rad/s", f"gyro rate about S/C {axis.upper()}") for axis in "xyz"}
_WHEEL_MOMENTA = {f"h_rw_{w}": _channel("N.m.s", f"angular momentum of RWA {w.upper()}") for w in "abc"}
_CALIBRATION_CHANNELS = {**_OBT, **_GYRO, **_WHEEL_MOMENTA,
                         "aocms_phase": _channel("1", "AOCMS phase: GSEP, WOLP", "string"),
                         "rcs_orb": _channel("1", "RCS ORB status: ON, OFF", "string")}

SIMULATORS: dict[str, Algorithm] = {a.name: a for a in [
    Algorithm(
        "gyro_simulator.pre_pass_tm", "gyro_simulator:simulate_pre_pass_tm",
        "TM before the pass: steady wheel momenta, NM/GSEP, gyro noise", "seed 000 §14.5.1",
        inputs={"h_rw_init": Port("N.m.s", (3,), "wheel angular momenta (RWA A, B, C)"),
                "seed": Port("1", (), "random seed of the gyro noise")},
        outputs={"tm": Port("1", (), "channels", kind="any")}, channels=_CALIBRATION_CHANNELS,
        optional=('seed',),
    ),
    Algorithm(
        "gyro_simulator.pointing_tm", "gyro_simulator:simulate_pointing_tm",
        "TM of an inertial pointing: commanded attitude, wheel speeds, gyro noise", "seed 000 §4.2.2.2",
        inputs={"q_attitude": Port("1", (4,), "commanded attitude, scalar first"),
                "wheel_speeds": Port("rad/s", (3,), "wheel speeds, wheel frame"),
                "t_end": Port("s", (), "OBT of the last sample", kind="time"),
                "seed": Port("1", (), "random seed of the gyro noise")},
        outputs={"tm": Port("1", (), "channels", kind="any")},
        channels={**_OBT, **{f"q{i}": _channel("1", f"commanded attitude q{i} (scalar first)") for i in range(4)},
                  **{f"w_{w}": _channel("rad/s", f"speed of RWA {w.upper()}, wheel frame") for w in "abc"},
                  **_GYRO, "aocms_phase": _channel("1", "AOCMS phase: WDP", "string")},
        optional=('t_end', 'seed'),
    ),
    Algorithm(
        "gyro_simulator.calibration_pass_tm", "gyro_simulator:simulate_calibration_tm",
        "TM of the calibration pass: WOL, wheel momenta to H_ref, flexible modes in the gyro rate",
        "seed 000 §14.3.1, §14.5",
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
        outputs={"tm": Port("1", (), "channels", kind="any")}, channels=_CALIBRATION_CHANNELS,
        optional=('rcs_orb_on', 'seed', 'modes', 'gyro_read_out_noise', 'gyro_arw', 'gyro_lsb'),
    ),
]}

# The TM channels each simulator returns (besides the time column "obt"), so that fcp validate can
# check the simulation's mnemonic -> channel map before any dry run: derived from the channels the
# simulators declare (tests run every simulator and compare what it makes with its declaration).
SIMULATOR_CHANNELS: dict[str, tuple[str, ...]] = {
    name: tuple(c for c in simulator.channels if c != "obt") for name, simulator in SIMULATORS.items()}

# --- Sensitivity campaigns (issue 11): the reference bounds a campaign compares spreads with ------
ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "cramer_rao.damped_sinusoid_crlb", "cramer_rao:damped_sinusoid_crlb",
        "Cramér–Rao lower bound of frequency and damping of a damped sinusoid in white Gaussian noise",
        "Kay (1993) §3.7; model of seed 000 §14.3-14.4",
        inputs={"frequency": Port("Hz", (), "natural frequency fn"),
                "damping": Port("1", (), "damping ratio xi"),
                "amplitude": Port("1", (), "amplitude at the first sample (unit of the signal)"),
                "noise_std": Port("1", (), "standard deviation of the white noise (unit of the signal)"),
                "n_samples": Port("1", (), "number of samples"),
                "f_s": Port("Hz", (), "sampling frequency"),
                "phase": Port("rad", (), "phase at the first sample"),
                "offset": Port("1", (), "a constant offset is estimated too", kind="bool")},
        outputs={"sigma_frequency": Port("Hz", (), "bound on the standard deviation of fn"),
                 "sigma_damping": Port("1", (), "bound on the standard deviation of xi")},
        optional=("phase", "offset"),
    ),
]})

# --- Galileo FOC LEOP and recovery (seed 004), issue 13 ---------------------------------------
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

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "orbit_calculator.fd_orbit", "orbit_calculator:fd_orbit",
        "FD reference orbit from osculating elements (numerical propagation with J2)",
        "seed 004 §4 (the FD orbit file the command is made from and checked against)",
        inputs={"a_km": Port("km", (), "semi-major axis"), "e": Port("1", (), "eccentricity (< 1)"),
                "i_rad": Port("rad", (), "inclination, ECI J2000"), "raan_rad": Port("rad", (), "right ascension of the ascending node"),
                "argp_rad": Port("rad", (), "argument of perigee"), "mean_anomaly_rad": Port("rad", (), "mean anomaly at the epoch"),
                "duration_s": Port("s", (), "orbit duration"), "step_s": Port("s", (), "sampling step")},
        outputs={"times": Port("s", (None,), "time from the epoch"), "positions": Port("km", (None, 3), "ECI J2000"),
                 "velocities": Port("km/s", (None, 3), "ECI J2000")},
    ),
    Algorithm(
        "orbit_calculator.command", "orbit_calculator:command_from_fd_orbit",
        "On-board orbit calculator command: osculating elements at t0 and decay rates t0 -> t1 (S/C, Sun, Moon)",
        "seed 004 §4",
        inputs={**_FD_ORBIT_INPUTS, "epoch_utc": Port("s", (), "t0, the FD orbit's first sample (UTC)", kind="utc"),
                "interval_s": Port("s", (), "t1 - t0 (7 days)")},
        outputs=_COMMAND_OUTPUTS, extract=_COMMAND_EXTRACT, optional=("interval_s",),
    ),
    Algorithm(
        "orbit_calculator.check", "orbit_calculator:check_fd_orbit_command",
        "Command check: on-board emulation (Eq. 7) vs the FD orbit, RTN errors, Sun and Moon depointing",
        "seed 004 §4-5",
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
    ),
    Algorithm(
        "orbit_calculator.jump", "orbit_calculator:command_jump",
        "Jump of the on-board S/C position at the uplink from the previous command to the new one",
        "seed 004 §4",
        inputs={"command": Port("1", (), "the new command", kind="any"),
                "previous_command": Port("1", (2, 6), "previous command: elements [a km, e, i, raan, argp, M rad], rates per s"),
                "epoch_utc": Port("s", (), "t0 of the new command (UTC)", kind="utc"),
                "previous_epoch_utc": Port("s", (), "t0 of the previous command (UTC)", kind="utc"),
                "uplink_utc": Port("s", (), "execution time (UTC)", kind="utc")},
        outputs={"jump": Port("km", (), "distance between the two on-board positions at the uplink")},
    ),
    Algorithm(
        "orbit_calculator.anomaly_error", "orbit_calculator:anomaly_error_over_orbit",
        "Exact minus on-board (Eq. 7) true anomaly over one revolution, and the along-track arc",
        "seed 004 §4 (Eq. 7, Fig. 10-11)",
        inputs={"a_km": Port("km", (), "semi-major axis"), "e": Port("1", (), "eccentricity (< 1)"),
                "samples": Port("1", (), "mean anomalies over the revolution")},
        outputs={"true_anomaly": Port("rad", (None,), "exact true anomaly"),
                 "difference": Port("rad", (None,), "exact minus Eq. 7"),
                 "along_track_km": Port("km", (None,), "r times the difference"),
                 "max_difference": Port("rad", (), "largest |difference|"),
                 "max_along_track_km": Port("km", (), "largest |arc|"),
                 "true_anomaly_at_max": Port("rad", (2,), "true anomaly of the largest difference, each half orbit")},
        optional=("samples",),
    ),
]})

_THRUSTER_MODEL = {
    "mass_flow_ref_kg_s": Port("kg/s", (), "thruster model mass flow at the reference pressure (one thruster)"),
    "pressure_ref_bar": Port("bar", (), "reference pressure of the thruster model"),
}
ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "propulsion.pvt_propellant_mass", "propulsion:pvt_propellant_mass",
        "Hydrazine mass in the tank by the PVT method", "seed 004 §6, Eq. 8",
        inputs={"pressure_bar": Port("bar", (), "tank pressure (absolute)"), "temperature_k": Port("K", (), "tank temperature"),
                "helium_mass_kg": Port("kg", (), "pressurant mass"),
                "gas_volume_m3": Port("m^3", (), "gas generated by the diaphragm (0 early in the mission)"),
                "tank_expansion_per_bar": Port("1/bar", (), "relative tank volume growth per bar")},
        outputs={"mass": Port("kg", (), "propellant mass")},
        optional=("gas_volume_m3", "tank_expansion_per_bar"),
    ),
    Algorithm(
        "propulsion.manoeuvre_duration", "propulsion:manoeuvre_duration",
        "Commanded duration for a dV with the calibration factor and the off-modulation-corrected mass flow",
        "seed 004 §7 (Eq. 10, 13)",
        inputs={"dv_target": Port("m/s", (), "dV to achieve"), "sc_mass_kg": Port("kg", (), "S/C mass before the burn"),
                "pressure_bar": Port("bar", (), "tank pressure before the burn"),
                "thrust_ref_n": Port("N", (), "thruster model thrust at the reference pressure (one thruster)"),
                **_THRUSTER_MODEL,
                "calibration": Port("1", (), "calibration factor eta applied to the thruster model"),
                "c_off": Port("1", (), "off-modulation factor C_off for the mass flow")},
        outputs={"duration": Port("s", (), "commanded duration"), "thrusters": Port("1", (), "thrusters used (1 or 4)"),
                 "propellant": Port("kg", (), "predicted consumption"), "thrust": Port("N", (), "calibrated thrust, all thrusters"),
                 "mass_flow": Port("kg/s", (), "corrected mass flow, all thrusters")},
    ),
    Algorithm(
        "propulsion.calibration_factor", "propulsion:calibration_factor",
        "Calibration factor for the next manoeuvre: eta_i = (dV measured / dV expected) eta_(i-1)",
        "seed 004 §7.1, Eq. 9-10",
        inputs={"dv_measured": Port("m/s", (), "dV from the orbit determination"),
                "dv_expected": Port("m/s", (), "dV the manoeuvre was prepared for"),
                "previous": Port("1", (), "calibration factor used to prepare it")},
        outputs={"eta": Port("1", (), "calibration factor for the next manoeuvre")},
    ),
    Algorithm(
        "propulsion.off_modulation", "propulsion:off_modulation",
        "Off-modulation per thruster (Eq. 11) and factor C_off (Eq. 12)", "seed 004 §7.2-7.3",
        inputs={"times_on": Port("s", (None,), "on-time of each thruster in the manoeuvre"),
                "duration": Port("s", (), "commanded manoeuvre duration")},
        outputs={"percent": Port("1", (None,), "off-modulation per thruster, %"),
                 "mean_percent": Port("1", (), "mean off-modulation, %"),
                 "factor": Port("1", (), "C_off")},
    ),
    Algorithm(
        "propulsion.propellant_history", "propulsion:propellant_history",
        "Book-keeping (on-time counters x model mass flow) against PVT over the manoeuvre TM",
        "seed 004 §6 (Fig. 16-17)",
        inputs={"pressures_bar": Port("bar", (None,), "tank pressure, regularly sampled"),
                "temperatures_k": Port("K", (None,), "tank temperature"),
                "on_time_counters_s": Port("s", (None, None), "accumulated on-time per thruster"),
                "mass_before_kg": Port("kg", (), "book-keeping propellant mass before the manoeuvre"),
                "helium_mass_kg": Port("kg", (), "pressurant mass of the PVT"), **_THRUSTER_MODEL,
                "tank_expansion_per_bar": Port("1/bar", (), "relative tank volume growth per bar"),
                "sample_period_s": Port("s", (), "TM sampling period")},
        outputs={"times": Port("s", (None,), "time from the first sample"),
                 "book_keeping": Port("kg", (None,), "book-keeping mass"), "pvt": Port("kg", (None,), "PVT mass"),
                 "bk_consumed": Port("kg", (), "consumption by book-keeping"),
                 "pvt_consumed": Port("kg", (), "consumption by PVT"),
                 "discrepancy": Port("1", (), "(PVT - BK) / BK consumption")},
        optional=("tank_expansion_per_bar", "sample_period_s"),
    ),
]})

SIMULATORS["leop_simulator.manoeuvre_tm"] = Algorithm(
    "leop_simulator.manoeuvre_tm", "leop_simulator:simulate_manoeuvre_tm",
    "TM of a four-thruster manoeuvre in blow-down: tank pressure/temperature, on-time counters, OCM status",
    "seed 004 §6-7",
    inputs={"duration": Port("s", (), "burn duration"), "propellant_mass_kg": Port("kg", (), "true propellant mass before"),
            "helium_mass_kg": Port("kg", (), "true pressurant mass"),
            "off_modulation": Port("1", (4,), "true off-modulation fraction per thruster"),
            "t_start": Port("s", (), "OBT of the burn start", kind="time"),
            "seed": Port("1", (), "random seed of the pressure noise")},
    outputs={"tm": Port("1", (), "channels", kind="any")},
    channels={**_OBT, "tank_pressure": _channel("bar", "tank pressure"), "tank_temperature": _channel("K", "tank temperature"),
              **{f"thr_on_{i}": _channel("s", f"accumulated on-time of thruster {i}") for i in range(1, 5)},
              "ocm_status": _channel("1", "OCM status: IDLE, FIRING", "string")},
    optional=("t_start", "seed"),
)
SIMULATORS["leop_simulator.tank_tm"] = dataclasses.replace(
    SIMULATORS["leop_simulator.manoeuvre_tm"], name="leop_simulator.tank_tm", target="leop_simulator:simulate_tank_tm",
    summary="TM of the propulsion system at rest (before a manoeuvre): tank pressure/temperature, counters",
    inputs={k: v for k, v in SIMULATORS["leop_simulator.manoeuvre_tm"].inputs.items() if k not in ("duration", "off_modulation")},
    optional=("t_start", "seed"))
for _name in ("leop_simulator.manoeuvre_tm", "leop_simulator.tank_tm"):
    SIMULATOR_CHANNELS[_name] = tuple(c for c in SIMULATORS[_name].channels if c != "obt")

_INERTIAS = {
    "inertia_stowed": Port("kg.m^2", (3, 3), "inertia, solar arrays stowed"),
    "inertia_one_wing": Port("kg.m^2", (3, 3), "inertia, one wing deployed"),
    "inertia_deployed": Port("kg.m^2", (3, 3), "inertia, both wings deployed"),
}
ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "deployment.predicted_rate", "deployment:predicted_rate_after_deployment",
        "Rate after a change of inertia with L conserved (Eq. 5 about a main axis)", "seed 004 §2.1, Eq. 5",
        inputs={"rate_before": Port("rad/s", (3,), "body rate before"),
                "inertia_before": Port("kg.m^2", (3, 3), "inertia before"), "inertia_after": Port("kg.m^2", (3, 3), "inertia after")},
        outputs={"rate_after": Port("rad/s", (3,), "predicted body rate after")},
    ),
    Algorithm(
        "deployment.status", "deployment:deployment_status",
        "Deployment status over time from L = I w for the stowed, one-wing and deployed inertias",
        "seed 004 §2 (Eq. 1, 6)",
        inputs={"rates": Port("rad/s", (None, 3), "gyro rates, from before the deployment"), **_INERTIAS,
                "reference_samples": Port("1", (), "samples at the start with the arrays stowed"),
                "tolerance": Port("1", (), "relative tolerance of the matching estimator (nutation, noise)"),
                "window": Port("1", (), "running-median length, samples"),
                "sample_period_s": Port("s", (), "TM sampling period (output times)")},
        outputs={"estimators": Port("N.m.s", (None, 3), "|L_est| stowed, one wing, deployed (running medians)"),
                 "reference": Port("N.m.s", (), "L before the deployment"),
                 "relative_errors": Port("1", (None, 3), "relative error of each estimator"),
                 "status": Port("1", (None,), "0 stowed, 1 one wing, 2 both, 3 inconsistent"),
                 "final_status": Port("1", (), "status at the end of the window (code)"),
                 "final_status_name": Port("1", (), "stowed, one_wing, both or inconsistent", kind="string"),
                 "max_rate_reference": Port("rad/s", (), "largest |w| before the deployment"),
                 "times": Port("s", (None,), "time from the first sample")},
        optional=("tolerance", "window", "sample_period_s"),
    ),
    Algorithm(
        "deployment.recovery_slews", "deployment:recovery_slews",
        "X-axis slews lighting the stowed wing, in steps of at most max_step", "seed 004 §2.3",
        inputs={"sun_body": Port("1", (3,), "S/C-to-Sun direction, body frame"),
                "stowed_side": Port("1", (), "+1: +Y wing stowed, -1: -Y wing"),
                "elevation": Port("rad", (), "Sun elevation wanted on the stowed wing's face"),
                "max_step": Port("rad", (), "largest slew")},
        outputs={"total_angle": Port("rad", (), "rotation about +X"), "angles": Port("rad", (None,), "the slews"),
                 "sun_after": Port("1", (3,), "Sun direction in the body frame after the slews")},
    ),
]})
SIMULATORS["leop_simulator.deployment_tm"] = Algorithm(
    "leop_simulator.deployment_tm", "leop_simulator:simulate_deployment_tm",
    "Gyro TM through a solar array deployment (torque-free, inertia ramps), one wing possibly stowed",
    "seed 004 §2",
    inputs={"rate_initial": Port("rad/s", (3,), "body rate at the start"), **_INERTIAS,
            "t_first": Port("s", (), "start of the first wing's deployment, from the TM start"),
            "t_second": Port("s", (), "start of the second wing's (negative: it stays stowed)"),
            "t_start": Port("s", (), "OBT of the first sample", kind="time"),
            "seed": Port("1", (), "random seed of the gyro noise")},
    outputs={"tm": Port("1", (), "channels", kind="any")},
    channels={**_OBT, **_GYRO}, optional=("t_first", "t_second", "t_start", "seed"),
)
SIMULATOR_CHANNELS["leop_simulator.deployment_tm"] = tuple(_GYRO)

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "deployment.sam_monitoring", "deployment:sam_monitoring",
        "SAM quantities over a TM window: rate magnitude, Sun deviation from -Z (instantaneous, 1000 s mean), Z rate deviation",
        "seed 004 §2.1, §3",
        inputs={"rates": Port("rad/s", (None, 3), "gyro rates"), "sun_body": Port("1", (None, 3), "Sun direction, body frame (CSS/GYR)"),
                "target_z_rate": Port("rad/s", (), "SAM spin rate target about Z"),
                "sample_period_s": Port("s", (), "TM sampling period"), "average_s": Port("s", (), "Sun deviation averaging time")},
        outputs={"max_rate": Port("rad/s", (), "largest |w|"), "mean_sun_deviation": Port("rad", (), "largest running mean of the Sun deviation"),
                 "max_sun_deviation": Port("rad", (), "largest Sun deviation"),
                 "z_rate_deviation": Port("1", (), "largest |w_z / target - 1|")},
        optional=("sample_period_s", "average_s"),
    ),
    Algorithm(
        "propulsion.actuation_book_keeping", "propulsion:actuation_book_keeping",
        "Book-keeping per autonomous actuation from the on-time counters", "seed 004 §3 (Fig. 6-7)",
        inputs={"on_time_counters_s": Port("s", (None, None), "accumulated on-time per thruster"),
                "pressures_bar": Port("bar", (None,), "tank pressure"),
                "mass_before_kg": Port("kg", (), "propellant mass at the window start"), **_THRUSTER_MODEL,
                "sample_period_s": Port("s", (), "TM sampling period")},
        outputs={"times": Port("s", (None,), "end of each actuation, from the window start"),
                 "consumed": Port("kg", (None,), "propellant per actuation"),
                 "masses": Port("kg", (None,), "propellant after each actuation"),
                 "total_consumed": Port("kg", (), "propellant over the window")},
        optional=("sample_period_s",),
    ),
    Algorithm(
        "deployment.consumption_trend", "deployment:consumption_trend",
        "Linear propellant consumption trend over book-keeping points (g/day)", "seed 004 §3",
        inputs={"times_s": Port("s", (None,), "dates of the book-keeping points"),
                "masses_kg": Port("kg", (None,), "propellant masses")},
        outputs={"rate_g_per_day": Port("g/day", (), "fitted consumption rate"),
                 "consumed_kg": Port("kg", (), "first minus last mass"),
                 "mean_rate_g_per_day": Port("g/day", (), "consumed / elapsed days"),
                 "residual_kg": Port("kg", (), "RMS about the line")},
    ),
]})
SIMULATORS["leop_simulator.sam_tm"] = Algorithm(
    "leop_simulator.sam_tm", "leop_simulator:simulate_sam_tm",
    "TM of SAM Sun maintenance with autonomous Sun acquisitions (dead-band 5/25 deg, thruster pair pulses)",
    "seed 004 §3",
    inputs={"days": Port("day", (), "window length"), "t_start": Port("s", (), "OBT of the first sample", kind="time"),
            "seed": Port("1", (), "random seed")},
    outputs={"tm": Port("1", (), "channels", kind="any")},
    channels={**_OBT, **_GYRO, **{f"sun_{a}": _channel("1", f"Sun direction {a.upper()}, body frame") for a in "xyz"},
              **{f"thr_on_{i}": _channel("s", f"accumulated on-time of thruster {i}") for i in range(1, 5)},
              "tank_pressure": _channel("bar", "tank pressure"), "tank_temperature": _channel("K", "tank temperature")},
    optional=("days", "t_start", "seed"),
)
SIMULATOR_CHANNELS["leop_simulator.sam_tm"] = tuple(c for c in SIMULATORS["leop_simulator.sam_tm"].channels if c != "obt")


# ---- issue 9: attitude guidance laws, asteroid fly-by, NSH (seed 000 §2, §3, §6, §7, §8) ----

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
_COMBINATIONS = (("Earth", "ecliptic"), ("Earth", "SSCE"), ("Sun", "ecliptic"), ("Sun", "SSCE"))

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "guidance.reference_attitude", "guidance:reference_attitude",
        "Attitude the autonomous guidance holds for a choice of guiding options (on-board formula)",
        "seed 000 §3.3.3.1",
        inputs={**_OPTION_PORTS, **_GEOMETRY, "date": Port("s", (), "date of the geometry (UTC), for messages", kind="utc")},
        outputs={"q_att": Port("1", (4,), "Q_att, S/C frame wrt J2000, scalar first")},
        optional=("date",),
    ),
    Algorithm(
        "guidance.guiding_option_restrictions", "guidance:guiding_option_restrictions",
        "Allowed / forbidden guiding-option combinations at a date, with reasons and margins",
        "seed 000 §3.2",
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
        optional=("pointed_axis", "y_axis_north", "min_ssce_angle", "min_ssce_earth_distance_km",
                  "max_sun_out_of_xz", "sun_surveillance_limit", "date"),
    ),
    Algorithm(
        "guidance.shm_min_earth_distance", "guidance:shm_min_earth_distance",
        "Minimum S/C-Earth distance for Earth pointing in SHM over an arc (Sun within 5 deg of XZ)",
        "seed 000 §2.2",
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
        optional=("pointed_axis", "y_axis_north", "max_sun_out_of_xz", "default_au", "times"),
    ),
    Algorithm(
        "guidance.max_inertia_axis", "guidance:max_inertia_axis",
        "Principal axis of maximum inertia of an inertia matrix, S/C frame", "seed 000 §8.2.2",
        inputs={"inertia": Port("kg.m^2", (3, 3), "S/C inertia matrix (ground estimate)")},
        outputs={"axis": Port("1", (3,), "unit axis of maximum inertia, towards +X")},
    ),
    Algorithm(
        "guidance.spm_entry_attitude", "guidance:spm_entry_attitude",
        "Attitude at SpM entry: max-inertia axis on the spin direction, Earth in the S/C XZ plane",
        "seed 000 §8.2.3",
        inputs={"max_inertia_axis": Port("1", (3,), "ground-estimated axis of maximum inertia, S/C frame"),
                "spin_direction": Port("1", (3,), "commanded spin direction, J2000"),
                "sc_to_earth": Port("1", (3,), "S/C->Earth unit direction, J2000"),
                "date": Port("s", (), "date of the geometry (UTC), for messages", kind="utc")},
        outputs={"q_att": Port("1", (4,), "attitude to command at SpM entry, wrt J2000, scalar first")},
        optional=("date",),
    ),
]})

_AFM_INPUTS = {
    "q_sc_rast": Port("1", (4,), "Q_SC/Rast (flyby.rast_quaternion)"),
    "q_ri_j2000": Port("1", (4,), "Q_Ri/J2000 (flyby.flyby_plane_quaternion)"),
    "d_min": Port("m", (), "|D_min|, closest-approach distance"),
    "v_rel": Port("m/s", (), "|V_rel|, S/C - asteroid relative speed"),
}

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "flyby.rast_quaternion", "flyby:rast_quaternion",
        "Q_SC/Rast: the asteroid-pointing frame (payload bore-sight Z_ast) wrt the S/C frame",
        "seed 000 §6.2.4 (axes as columns: the seed's rows are a slip, see fcp.algorithms.flyby)",
        inputs={"z_ast": Port("1", (3,), "payload bore-sight to point at the asteroid, S/C frame")},
        outputs={"q_sc_rast": Port("1", (4,), "Q_SC/Rast, scalar first")},
    ),
    Algorithm(
        "flyby.flyby_plane_quaternion", "flyby:flyby_plane_quaternion",
        "Q_Ri/J2000: the fly-by plane frame (X along V_rel, Y = eps LOS x V_rel)", "seed 000 §6.3.4",
        inputs={"v_rel": Port("m/s", (3,), "S/C velocity minus the asteroid's, J2000"),
                "los": Port("1", (3,), "S/C -> asteroid line of sight, J2000 (navigation camera)"),
                "eps_geom": Port("1", (), "fly-by geometry, +1 or -1"),
                "date": Port("s", (), "date of the LOS measurement (UTC), for messages", kind="utc")},
        outputs={"q_ri_j2000": Port("1", (4,), "Q_Ri/J2000, scalar first")},
        optional=("date",),
    ),
    Algorithm(
        "flyby.afm_entry_quaternion", "flyby:afm_entry",
        "Q_AFM_init: attitude the AFM guidance commands at entry, wrt J2000", "seed 000 §6.4.4",
        inputs={**_AFM_INPUTS, "t_entry": Port("s", (), "AFM entry (OBT)", kind="time"),
                "t_ca": Port("s", (), "closest approach (OBT)", kind="time"),
                "eps_geom": Port("1", (), "fly-by geometry, +1 or -1")},
        outputs={"q_afm_init": Port("1", (4,), "Q_AFM_init, S/C wrt J2000, scalar first"),
                 "alpha_0": Port("rad", (), "in-plane tracking angle at entry"),
                 "t_ca": Port("s", (), "closest approach (OBT s, for the AFM parameters TC)")},
        result_fields={"q_afm_init": "q", "alpha_0": "alpha", "t_ca": "t_ca"},
    ),
    Algorithm(
        "flyby.afm_exit_quaternion", "flyby:afm_exit",
        "Q_AFM_exit: attitude at AFM exit wrt J2000 (NM/WDP entry), with the on-board inclination error",
        "seed 000 §6.5.4",
        inputs={**_AFM_INPUTS, "t_exit": Port("s", (), "AFM exit (OBT)", kind="time"),
                "t_ca": Port("s", (), "closest approach (OBT)", kind="time"),
                "eps_geom": Port("1", (), "fly-by geometry, +1 or -1"),
                "inclination": Port("rad", (), "on-board estimated fly-by plane inclination error (|i| <= 4 deg)")},
        outputs={"q_afm_exit": Port("1", (4,), "Q_AFM_exit, S/C wrt J2000, scalar first"),
                 "alpha_n": Port("rad", (), "in-plane tracking angle at exit")},
        result_fields={"q_afm_exit": "q", "alpha_n": "alpha"},
        optional=("inclination",),
    ),
]})

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "nsh.dead_band_admissibility", "nsh:dead_band_admissibility",
        "NSH Earth-pointing dead-band: admissible (< sqrt(2) theta_G4), recommended (<= +-5 deg), SA step",
        "seed 000 §7.2.1, §7.2.2",
        inputs={"dead_band_width": Port("rad", (), "full width of the dead-band (+-5 deg: 10 deg)"),
                "g4_max": Port("rad", (), "G4 surveillance limit (15 deg)"),
                "recommended_width": Port("rad", (), "recommended full width (10 deg)")},
        outputs={"max_excursion": Port("rad", (), "sqrt(2) width / 2"),
                 "limit_width": Port("rad", (), "sqrt(2) theta_G4max"),
                 "admissible": Port("1", (), "width below the limit", kind="bool"),
                 "recommended": Port("1", (), "width within +-5 deg", kind="bool"),
                 "margin": Port("rad", (), "theta_G4max - max_excursion"),
                 "step": Port("rad", (), "SSCE variation between re-orientations")},
        optional=("g4_max", "recommended_width"),
    ),
    Algorithm(
        "nsh.ssce_angles", "nsh:ssce_angles",
        "Sun - S/C - Earth angle at each date", "seed 000 §7.2.2",
        inputs={"earth_to_sc": Port("km", (None, 3), "Earth->S/C positions"),
                "sun_to_sc": Port("km", (None, 3), "Sun->S/C positions")},
        outputs={"ssce": Port("rad", (None,), "Sun - S/C - Earth angle")},
    ),
    Algorithm(
        "nsh.sa_reorientation_plan", "nsh:sa_reorientation_plan",
        "Dates of the SA re-orientations in NSH (X Earth pointed) and the SA angle each time",
        "seed 000 §7.2.2",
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
        optional=("g4_max", "y_axis_north", "initial_sa_angle", "start_utc", "strategy"),
    ),
]})

# --- thrusters, ΔV manoeuvres, accelerometer size effects (seed 000 chapters 9, 10, 11) -----------
_USED_THR = Port("1", (), "nom/red_used_thr: 12 characters A, B or 0 (one a pod, seed 000 §9.2.2)", kind="string")
_CONFIG = Port("1", (6, 12), "A_config: force (N) then torque about the CoM (N.m) of each pod (§9.2.4.1)")
_THRUSTER_DB = {
    "thrust": Port("N", (24,), "nominal thrust, A branch then B"),
    "thrust_pos": Port("m", (24, 3), "thruster positions, S/C geometrical frame"),
    "thrust_dir": Port("1", (24, 3), "thrust direction cosines, S/C geometrical frame"),
}


def _rcs(config: str, key: str, row=None):
    def pick(result):
        value = getattr(result, config)[key]
        return value if row is None else value[row]
    return pick


_RCS_OUTPUTS = {}
_RCS_EXTRACT = {}
for _c in ("nom", "red"):
    for _key, _port in {
        "numb_thr": Port("1", (), "number of tilted thrusters"),
        "thr_frc_conf_mat": Port("N", (3, 12), "force participation matrix"),
        "thr_trq_conf_mat": Port("N.m", (3, 12), "torque participation matrix"),
        "optim_1st_vect": Port("1", (8,), "steepest descent vector, tilted thrusters (empty pods last)"),
        "act_table": Port("1", (8, 6), "actuation table -X -Y -Z +X +Y +Z (empty pods last)"),
        "burn_act_table_xy": Port("1", (4, 4), "burn off-modulation table -X +X -Y +Y"),
        "burn_act_table_z": Port("1", (8, 2), "burn Z table -Z +Z (empty pods last)"),
        "optim_2nd_mat": Port("1", (3, 4), "steepest descent matrix, -Z thrusters"),
        "max_neg_trq": Port("N.m", (2, 3), "max negative torques (tilted; burn)"),
        "max_pos_trq": Port("N.m", (2, 3), "max positive torques (tilted; burn)"),
        "min_neg_imp": Port("N.m.s", (2, 3), "min negative torque impulses (cold; hot)"),
        "min_pos_imp": Port("N.m.s", (2, 3), "min positive torque impulses (cold; hot)"),
    }.items():
        _RCS_OUTPUTS[f"{_c}_{_key}"] = _port
        _RCS_EXTRACT[f"{_c}_{_key}"] = _rcs(_c, _key)
    _RCS_OUTPUTS[f"{_c}_torque_only_count"] = Port("1", (), "actuation table columns from the torque-only LP")
    _RCS_EXTRACT[f"{_c}_torque_only_count"] = (lambda c: lambda r: len(getattr(r, c)["act_table_torque_only"]))(_c)
_RCS_OUTPUTS.update({
    "bfp_deadband_factor": Port("1", (), "Ocm_mgr.BFP_deadband_factor(3)"),
    "warning_count": Port("1", (), "number of configuration warnings (shared thruster or TDC)"),
    "warnings": Port("1", (), "configuration warnings", kind="any"),
})
_RCS_EXTRACT.update({"bfp_deadband_factor": lambda r: r.bfp_deadband_factor,
                     "warning_count": lambda r: len(r.warnings),
                     "warnings": lambda r: "; ".join(r.warnings) if r.warnings else "none"})

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "thrusters.configuration", "thrusters:configuration_for",
        "Thruster configuration matrix A_config of nom/red_used_thr about the CoM", "seed 000 §9.2.4.1",
        inputs={"used_thr": _USED_THR, **_THRUSTER_DB, "com": Port("m", (3,), "centre of mass, S/C frame"),
                "blow_down_factor": Port("1", (), "blow-down factor (1 = 10 N)")},
        outputs={"matrix": _CONFIG}, optional=("blow_down_factor",),
    ),
    Algorithm(
        "thrusters.rcs_orb_parameters", "thrusters:rcs_orb_parameters",
        "RCS_ORB parameters of the nominal and redundant configurations (§9.2.3 outputs)",
        "seed 000 §9.2.4",
        inputs={"nom_used_thr": _USED_THR, "red_used_thr": _USED_THR, **_THRUSTER_DB,
                "com": Port("m", (3,), "centre of mass, S/C frame"),
                "min_on_time": Port("s", (), "thruster minimum on-time"),
                "efficiency_cold": Port("s", (2,), "alpha, beta of the cold efficiency model"),
                "efficiency_hot": Port("s", (2,), "alpha, beta of the hot efficiency model"),
                "tdc": Port("1", (12,), "TDC module of each pod")},
        outputs=_RCS_OUTPUTS, extract=_RCS_EXTRACT, optional=("tdc",),
    ),
    Algorithm(
        "thrusters.burn_disturbing_torque", "thrusters:burn_disturbing_torque",
        "Disturbing torque of the four -Z thrusters in a burn, times the blow-down factor", "seed 000 §10.2",
        inputs={"config": _CONFIG, "blow_down_factor": Port("1", (), "blow-down factor (1 = 10 N)")},
        outputs={"torque": Port("N.m", (3,), "disturb_trq, S/C axes (uplinked with the same sign)")},
        optional=("blow_down_factor",),
    ),
    Algorithm(
        "thrusters.min_on_ratio", "thrusters:min_on_ratio",
        "Minimum commandable on-time ratio (inverted cold efficiency model)", "seed 000 §10.3.4",
        inputs={"min_on_time": Port("s", (), "thruster minimum on-time"),
                "alpha": Port("s", (), "alpha_cold"), "beta": Port("s", (), "beta_cold"),
                "min_frc_ratio": Port("1", (), "force ratio (1 NM-WDP/SKM-EAH, 0.05 OCM)"),
                "ctrl_period": Port("s", (), "RCS_ORB.ctrl_period")},
        outputs={"ratio": Port("1", (), "min_on_ratio")},
    ),
    Algorithm(
        "thrusters.efficiency_map", "thrusters:efficiency_analysis",
        "Thrust efficiency map over azimuth/elevation and its refined local optimum directions",
        "seed 000 §10.3.4",
        inputs={"config": _CONFIG, "use_z_thrusters": Port("1", (), "are_Z_thrusters_used", kind="bool"),
                "min_on_ratio": Port("1", (), "minimum commandable on-time ratio"),
                "step": Port("rad", (), "grid step (1 deg in the seed; a divisor of 180 deg)"),
                "max_optima": Port("1", (), "most optimum directions reported")},
        outputs={"efficiency": Port("N", (None, None), "efficiency 1/sum(x), [azimuth, elevation]"),
                 "azimuth": Port("rad", (None,), "azimuths of the map"),
                 "elevation": Port("rad", (None,), "elevations of the map"),
                 "optimum_azimuth": Port("rad", (None,), "azimuth of each optimum direction"),
                 "optimum_elevation": Port("rad", (None,), "elevation of each optimum direction"),
                 "optimum_efficiency": Port("N", (None,), "efficiency of each optimum direction"),
                 "optimum_direction": Port("1", (None, 3), "optimum directions, S/C axes"),
                 "count": Port("1", (), "number of optimum directions")},
        optional=("use_z_thrusters", "min_on_ratio", "step", "max_optima"),
    ),
    Algorithm(
        "thrusters.thrust_ratio_vector", "thrusters:vectored_thrust_ratios",
        "Thrust ratio vector frc_thr_ratio for a thrust direction (zero torque, max ratio 1)",
        "seed 000 §10.4.4",
        inputs={"config": _CONFIG, "direction": Port("1", (3,), "thrust direction, S/C axes"),
                "use_z_thrusters": Port("1", (), "are_Z_thrusters_used", kind="bool"),
                "min_on_ratio": Port("1", (), "minimum commandable on-time ratio")},
        outputs={"ratios": Port("1", (12,), "frc_thr_ratio (max 1)"),
                 "achievable": Port("1", (), "no ratio in (0, min_on_ratio)", kind="bool"),
                 "forced_count": Port("1", (), "ratios forced by the seed's rule"),
                 "residual_torque": Port("N.m", (3,), "torque of the ratio vector"),
                 "force": Port("N", (3,), "force of the ratio vector"),
                 "efficiency": Port("N", (), "force per unit summed ratio")},
        extract={"forced_count": lambda r: len(r.forced)},
        optional=("use_z_thrusters", "min_on_ratio"),
    ),
    Algorithm(
        "accelerometers.size_effect_matrices", "accelerometers:size_effect_matrices",
        "Accelerometer size-effect matrices AAC, RSC, RPC of one IMP", "seed 000 §11.2.4",
        inputs={"acc_positions_sc": Port("m", (3, 3), "accelerometer X, Y, Z positions (rows), S/C frame"),
                "com_sc": Port("m", (3,), "centre of mass, S/C frame"),
                "sc_to_imp": Port("1", (3, 3), "T_SC/IMP")},
        outputs={"aac": Port("m", (3, 3), "ang_acc_coef_mat"), "rsc": Port("m", (3, 3), "rate_square_coef_mat"),
                 "rpc": Port("m", (3, 3), "rate_product_coef_mat")},
        extract={"aac": lambda r: r[0], "rsc": lambda r: r[1], "rpc": lambda r: r[2]},
    ),
]})

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "thrusters.torque_capability", "thrusters:torque_capability",
        "Torques (axis and sign) the tilted thrusters of a configuration cannot give", "seed 000 §9.2.1, §9.2.4.3",
        inputs={"used_thr": _USED_THR, **_THRUSTER_DB, "com": Port("m", (3,), "centre of mass, S/C frame")},
        outputs={"missing": Port("1", (), "missing torques, e.g. '-Z, +Z', or 'none'", kind="any"),
                 "missing_count": Port("1", (), "number of missing torques (of 6)"),
                 "used_thr_code": Port("1", (12,), "used_thr coded 0 empty, 1 A, 2 B"),
                 "numb_thr": Port("1", (), "number of tilted thrusters")},
    ),
]})

SIMULATORS.update({a.name: a for a in [
    Algorithm(
        "thrusters.rcs_orb_tm", "thrusters:simulate_rcs_orb_tm",
        "TM of RCS_ORB.ctrl_period (constant) for dry runs", "seed 000 §10.3.2",
        inputs={"ctrl_period": Port("s", (), "thruster actuation period")},
        outputs={"tm": Port("1", (), "channels", kind="any")},
        channels={**_OBT, "ctrl_period": _channel("s", "RCS_ORB.ctrl_period")},
    ),
]})
SIMULATOR_CHANNELS.update({"thrusters.rcs_orb_tm": ("ctrl_period",)})

# --- star tracker blinding contingencies: Mars Express HGA slews, SAS, Rosetta ESM (seed 003), issue 12 ---
_SIGNAL = Port("1", (None,), "ground station signal strength (AGC), dB as a number, time-correlated with the attitude TM")
_Q_SERIES = Port("1", (None, 4), "estimated attitude TM (wrt J2000, scalar first)")
_DIR = "direction (normalised here)"
ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "contingency.residual_gyro_bias", "contingency:residual_gyro_bias",
        "Average residual gyro bias: drift angle times drift axis over the elapsed time (Eq. 1)", "seed 003 §2, Eq. 1",
        inputs={"drift_angle": Port("rad", (), "drift of the estimated wrt the true attitude"),
                "drift_axis": Port("1", (3,), "drift axis, S/C frame"),
                "elapsed": Port("s", (), "time since the bias estimation was frozen")},
        outputs={"bias": Port("rad/s", (3,), "residual bias b_true - b_frozen, S/C frame")},
    ),
    Algorithm(
        "contingency.direction_from_angles", "contingency:direction_from_angles",
        "Unit direction from its x/z and y/z projection angles (tan formula)", "seed 003 §3.2",
        inputs={"x": Port("rad", (), "angle of the x/z projection from z"), "y": Port("rad", (), "angle of the y/z projection from z")},
        outputs={"direction": Port("1", (3,), "unit direction")},
    ),
    Algorithm(
        "contingency.direction_uncertainty", "contingency:direction_uncertainty",
        "Direction uncertainty from the orbit uncertainty: 1/r (Eq. 2)", "seed 003 §2.2, Eq. 2",
        inputs={"position_sigma": Port("km", (), "orbit determination uncertainty"),
                "distance": Port("km", (), "distance to the body")},
        outputs={"sigma": Port("rad", (), "direction uncertainty")},
    ),
    Algorithm(
        "contingency.hga_slew_profile", "contingency:hga_slew_profile",
        "Attitude profile of one HGA slew: amplitude sin(2 pi t / T) about a transversal axis", "seed 003 §3.1, Fig. 2",
        inputs={"q_nominal": Port("1", (4,), "nominal attitude (HGA on the Earth), wrt J2000"),
                "axis": Port("1", (3,), "slew axis, S/C frame"), "amplitude": Port("rad", (), "slew amplitude (1 deg)"),
                "duration": Port("s", (), "slew duration"), "dt": Port("s", (), "profile step")},
        outputs={"times": Port("s", (None,), "time from the slew start"),
                 "quaternions": Port("1", (None, 4), "attitude profile"),
                 "rates": Port("rad/s", (None, 3), "body rates"), "angles": Port("rad", (None,), "slew angle"),
                 "max_rate": Port("rad/s", (), "largest rate")},
    ),
    Algorithm(
        "contingency.earth_direction_from_slews", "contingency:earth_direction_from_slews",
        "x_det, y_det: Earth direction relative to the true HGA boresight from the signal during the X and Y slews "
        "(mirror-symmetry fit)", "seed 003 §3.2, §3.3",
        inputs={"q_x_slew": _Q_SERIES, "signal_x": _SIGNAL, "q_y_slew": _Q_SERIES, "signal_y": _SIGNAL,
                "boresight": Port("1", (3,), "calibrated HGA boresight, HGA = S/C frame"),
                "q_reference": Port("1", (4,), "nominal attitude the slews are made about", also_shapes=((None, 4),)),
                "min_counterparts": Port("1", (), "fewest usable samples per slew")},
        outputs={"x_det": Port("rad", (), "Earth minus boresight, x/z plane (from the Y slew)"),
                 "y_det": Port("rad", (), "Earth minus boresight, y/z plane (from the X slew)"),
                 "sigma_x": Port("rad", (), "1 sigma of x_det"), "sigma_y": Port("rad", (), "1 sigma of y_det"),
                 "used_x": Port("1", (), "samples with a mirror counterpart (Y slew)"),
                 "used_y": Port("1", (), "samples with a mirror counterpart (X slew)"),
                 "earth_direction": Port("1", (3,), "Earth in the HGA frame (rotation about Z not yet known)"),
                 "depointing": Port("rad", (), "nominal boresight (+Z) to the Earth")},
        optional=("min_counterparts",),
    ),
    Algorithm(
        "contingency.boresight_calibration", "contingency:boresight_calibration",
        "HGA electrical boresight from a raster or spiral scan (rotationally symmetric pattern, least squares)",
        "seed 003 §3.1, §5.2",
        inputs={"earth_directions": Port("1", (None, 3), "Earth direction in the HGA frame per sample"),
                "signal": _SIGNAL, "pattern": Port("1", (), "'gaussian' or 'airy'", kind="string"),
                "depth_db": Port("1", (), "samples within this many dB of the strongest are fitted")},
        outputs={"boresight": Port("1", (3,), "boresight, HGA frame"),
                 "separation": Port("rad", (), "from the nominal boresight"),
                 "sigma_x": Port("rad", (), "1 sigma, x angle"), "sigma_y": Port("rad", (), "1 sigma, y angle"),
                 "half_power_angle": Port("rad", (), "fitted 3 dB half cone"), "rms_db": Port("1", (), "residual rms (dB)")},
        optional=("pattern", "depth_db"),
    ),
    Algorithm(
        "contingency.sas_sun_angle", "contingency:sas_sun_angle",
        "SAS Sun angle from two opposite cell currents: exact Lambert inversion atan(V_n tan alpha), or linear",
        "seed 003 §4.1, Eq. 3-4",
        inputs={"v1": Port("A", (), "current of the cell facing +x (or +y)"),
                "v2": Port("A", (), "current of the opposite cell"),
                "pyramid_angle": Port("rad", (), "pyramid angle alpha (22 deg)"),
                "method": Port("1", (), "'exact' or 'linear'", kind="string")},
        outputs={"theta": Port("rad", (), "Sun angle in the SAS x/z (y/z) plane from z, |theta| <= alpha")},
        optional=("pyramid_angle", "method"),
    ),
    Algorithm(
        "contingency.sas_calibration", "contingency:sas_calibration",
        "Venus Express SAS calibration: theta = c0 + c1 V_n fitted per solar aspect angle", "seed 003 §5.3",
        inputs={"aspect_angles": Port("rad", (None,), "solar aspect angle of the S/C x axis per sample"),
                "v_n": Port("1", (None,), "normalised current difference per sample"),
                "theta": Port("rad", (None,), "true angle per sample (STR attitude)")},
        outputs={"table": Port("rad", (None, 3), "aspect angle, c0, c1 per calibrated aspect angle")},
    ),
    Algorithm(
        "contingency.sas_calibrated_angle", "contingency:sas_calibrated_angle",
        "SAS angle from the per-aspect calibration, coefficients interpolated in the aspect angle", "seed 003 §5.3",
        inputs={"v1": Port("A", (), "current of the cell facing +y"), "v2": Port("A", (), "current of the opposite cell"),
                "aspect_angle": Port("rad", (), "current solar aspect angle"),
                "table": Port("rad", (None, 3), "contingency.sas_calibration table")},
        outputs={"theta": Port("rad", (), "calibrated Sun angle")},
    ),
    Algorithm(
        "contingency.self_consistent_attitude", "contingency:self_consistent_attitude",
        "True attitude, drift and residual bias from x_det, y_det and the SAS theta_y (rotation about the Earth "
        "solved jointly with the Earth direction)", "seed 003 §4.3",
        inputs={"x_det": Port("rad", (), "from the slews"), "y_det": Port("rad", (), "from the slews"),
                "boresight": Port("1", (3,), "calibrated HGA boresight, S/C frame"),
                "q_estimated": Port("1", (4,), "estimated attitude at the SAS reading"),
                "earth_direction": Port("1", (3,), "S/C-to-Earth " + _DIR + ", J2000"),
                "sun_direction": Port("1", (3,), "S/C-to-Sun " + _DIR + ", J2000"),
                "theta_y": Port("rad", (), "measured SAS angle, y/z plane"),
                "sas_to_sc": Port("1", (3, 3), "SAS axes (columns) in the S/C frame"),
                "elapsed": Port("s", (), "time since the gyro bias was frozen"),
                "min_separation": Port("rad", (), "smallest Sun-Earth separation accepted"),
                "q_reference": Port("1", (4,), "attitude the slew excursions were measured from (default q_estimated)")},
        outputs={"q_true": Port("1", (4,), "true attitude wrt J2000"),
                 "earth_direction": Port("1", (3,), "Earth in the true S/C frame"),
                 "z_rotation": Port("rad", (), "drift about the HGA boresight (Z)"),
                 "rotation_about_earth": Port("rad", (), "rotation about the Earth direction"),
                 "drift_angle": Port("rad", (), "estimated wrt true attitude"),
                 "drift_axis": Port("1", (3,), "its axis"),
                 "residual_bias": Port("rad/s", (3,), "Eq. 1, S/C frame"),
                 "separation": Port("rad", (), "Sun-Earth angle from the S/C"),
                 "amplification": Port("1", (), "1/sin(separation): theta_y error to rotation error")},
        optional=("min_separation", "q_reference"),
    ),
    Algorithm(
        "contingency.bias_update", "contingency:bias_update",
        "Gyro bias TCs per gyro axis: drift back over T, then cancel the residual bias", "seed 003 §3.5",
        inputs={"frozen_bias": Port("rad/s", (3,), "on-board bias frozen at the STR loss, S/C frame"),
                "residual_bias": Port("rad/s", (3,), "Eq. 1, S/C frame"),
                "elapsed": Port("s", (), "time since the bias was frozen"),
                "drift_back_duration": Port("s", (), "time given to drift back"),
                "gyro_axes": Port("1", (3, 3), "gyro input axes (rows), S/C frame")},
        outputs={"drift_back_bias": Port("rad/s", (3,), "bias per gyro axis while drifting back"),
                 "final_bias": Port("rad/s", (3,), "bias per gyro axis afterwards")},
        optional=("gyro_axes",),
    ),
    Algorithm(
        "contingency.esm_gyro_bias", "contingency:esm_gyro_bias_uniform",
        "Rosetta ESM: signal-peak times and period, gyro bias about the Sun line, on-board Earth phase after the update",
        "seed 003 §6",
        inputs={"t_start": Port("s", (), "OBT of the first sample of the window", kind="time"),
                "sample_period": Port("s", (), "TM sampling period"),
                "signal": Port("1", (None,), "MGA signal strength at the ground station (dB)"),
                "phase": Port("rad", (None,), "on-board guidance phase angle TM"),
                "commanded_period": Port("s", (), "commanded rotation period (2 h)"),
                "t_update": Port("s", (), "OBT of the gyro bias update", kind="time"),
                "depth_db": Port("1", (), "dB below each peak used for its timing")},
        outputs={"period": Port("s", (), "measured signal-peak period"),
                 "period_sigma": Port("s", (), "1 sigma"),
                 "bias": Port("rad/s", (), "residual bias about the Sun line (add to the on-board bias)"),
                 "bias_sigma": Port("rad/s", (), "1 sigma"),
                 "earth_phase": Port("rad", (), "on-board phase of the Earth after the update"),
                 "last_peak": Port("s", (), "OBT of the last peak", kind="time"),
                 "peak_count": Port("1", (), "peaks timed")},
        extract={"peak_count": lambda r: int(r.peak_times.size)},
        optional=("depth_db",),
    ),
]})

SIMULATORS.update({a.name: a for a in [
    Algorithm(
        "blinding_simulator.slews_tm", "blinding_simulator:simulate_blinding_tm",
        "TM of the HGA slews about X then Y and the SAS: estimated attitude with control noise, ground station "
        "signal of the true (drifted) boresight, SAS currents", "seed 003 §3, §4",
        inputs={"q_nominal": Port("1", (4,), "nominal attitude"),
                "earth_direction": Port("1", (3,), "S/C-to-Earth, J2000"),
                "sun_direction": Port("1", (3,), "S/C-to-Sun, J2000"),
                "boresight": Port("1", (3,), "true HGA boresight, S/C frame"),
                "drift": Port("rad", (3,), "true drift (estimated wrt true frame), rotation vector"),
                "sas_to_sc": Port("1", (3, 3), "SAS axes in the S/C frame"),
                "half_power_angle": Port("rad", (), "3 dB half cone"),
                "amplitude": Port("rad", (), "slew amplitude"), "slew_duration": Port("s", (), "duration of one slew"),
                "dt": Port("s", (), "sampling period"), "gap": Port("s", (), "hold between the slews"),
                "hold": Port("s", (), "hold after the slews"),
                "t_start": Port("s", (), "OBT of the X slew start", kind="time"),
                "noise_db": Port("1", (), "signal noise (dB)"),
                "seed": Port("1", (), "random seed")},
        outputs={"tm": Port("1", (), "channels", kind="any")},
        channels={**_OBT, **{f"q{i}": _channel("1", f"estimated attitude q{i}") for i in range(4)},
                  "agc": _channel("1", "ground station signal strength (dB)"),
                  "sas_xp": _channel("A", "SAS cell +x current"), "sas_xm": _channel("A", "SAS cell -x current"),
                  "sas_yp": _channel("A", "SAS cell +y current"), "sas_ym": _channel("A", "SAS cell -y current")},
        optional=("half_power_angle", "amplitude", "slew_duration", "dt", "gap", "hold", "t_start", "noise_db", "seed"),
    ),
    Algorithm(
        "blinding_simulator.esm_tm", "blinding_simulator:simulate_esm_tm",
        "TM of Rosetta's Earth Strobing Mode: MGA signal at the ground station and on-board phase", "seed 003 §6",
        inputs={"commanded_period": Port("s", (), "commanded rotation period"),
                "residual_bias": Port("rad/s", (), "true b_true - b_onboard about the Sun line"),
                "strobing_angle": Port("rad", (), "Earth strobing angle (Sun-Earth separation)"),
                "half_power_angle": Port("rad", (), "MGA 3 dB half cone"),
                "duration": Port("s", (), "record length"), "dt": Port("s", (), "sampling period"),
                "t_start": Port("s", (), "OBT of the first sample", kind="time"),
                "first_peak": Port("s", (), "time of the first Earth passage from t_start"),
                "phase_error": Port("rad", (), "on-board phase at the first passage"),
                "seed": Port("1", (), "random seed")},
        outputs={"tm": Port("1", (), "channels", kind="any")},
        channels={**_OBT, "mga_agc": _channel("1", "MGA signal strength at the ground station (dB)"),
                  "phase": _channel("rad", "on-board guidance phase angle")},
        optional=("commanded_period", "residual_bias", "strobing_angle", "half_power_angle", "duration", "dt",
                  "t_start", "first_peak", "phase_error", "seed"),
    ),
]})
for _name in ("blinding_simulator.slews_tm", "blinding_simulator.esm_tm"):
    SIMULATOR_CHANNELS[_name] = tuple(c for c in SIMULATORS[_name].channels if c != "obt")
# --- spacecraft inertia calibration (seed 000 §13), issue 11 --------------------------------------
ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "inertia.estimate_inertia", "inertia:estimate_inertia",
        "S/C inertia matrix from the calibration slew TM: 6-parameter least squares on the momentum (E1-E3)",
        "seed 000 §13.3",
        inputs={"q_est": Port("1", (None, 4), "estimated attitude, S/C wrt inertial, scalar first (sample 0 at rest)"),
                "rate": Port("rad/s", (None, 3), "measured body rates, S/C axes"),
                "h_rw": Port("N.m.s", (None, 3), "wheel angular momentum, S/C axes"),
                "f_tm": Port("Hz", (), "sampling rate of the series (for the times output)")},
        outputs={"inertia": Port("kg.m^2", (3, 3), "estimated inertia matrix (estim_inertia_matrix)"),
                 "j": Port("kg.m^2", (6,), "[J11, J22, J33, J12, J13, J23]"),
                 "sigma": Port("kg.m^2", (6,), "formal 1-sigma of j from the residuals"),
                 "sigma_matrix": Port("kg.m^2", (3, 3), "formal 1-sigma laid out as J"),
                 "diagonal_sigma_percent": Port("%", (3,), "formal 1-sigma of J11, J22, J33 relative to them"),
                 "cross_sigma": Port("kg.m^2", (3,), "formal 1-sigma of J12, J13, J23"),
                 "residuals": Port("N.m.s", (None, 3), "Omega j - h per sample"),
                 "residual_rms": Port("N.m.s", (3,), "rms residual per axis"),
                 "times": Port("s", (None,), "sample times from the reference"),
                 "condition_number": Port("1", (), "condition number of Omega"),
                 "reference_rate": Port("rad/s", (3,), "rate at the reference sample (assumed 0)"),
                 "excitation": Port("1", (3,), "energy z-score of each axis' rate over the noise"),
                 "samples": Port("1", (), "number of samples N")},
        optional=("f_tm",),
    ),
    Algorithm(
        "inertia.inertia_errors", "inertia:inertia_errors",
        "Percent error per diagonal term, absolute error per cross term, of an inertia vs a reference",
        "seed 000 §13.4.2",
        inputs={"inertia": Port("kg.m^2", (3, 3), "inertia matrix"),
                "reference": Port("kg.m^2", (3, 3), "reference inertia matrix")},
        outputs={"diagonal_percent": Port("%", (3,), "J11, J22, J33 relative differences (signed)"),
                 "cross": Port("kg.m^2", (3,), "J12, J13, J23 differences (signed)"),
                 "max_diagonal_percent": Port("%", (), "largest |diagonal_percent|"),
                 "max_cross": Port("kg.m^2", (), "largest |cross|")},
    ),
]})

_SLEW_TM_CHANNELS = {
    **_OBT, **{f"q{i}": _channel("1", f"commanded attitude q{i} (scalar first)") for i in range(4)},
    **{f"w_{w}": _channel("rad/s", f"measured speed of RWA {w.upper()}, wheel frame") for w in "abc"},
    **_GYRO, **{f"q_est{i}": _channel("1", f"gyro-stellar estimated attitude q{i}") for i in range(4)},
    **{f"h_sc_{a}": _channel("N.m.s", f"on-board wheel momentum estimate, S/C {a.upper()}") for a in "xyz"},
    "aocms_phase": _channel("1", "AOCMS phase: WDP, GSP", "string")}
_SLEW_TM_SETTINGS = {
    "true_inertia": Port("kg.m^2", (3, 3), "true S/C inertia at the slew start"),
    "onboard_inertia": Port("kg.m^2", (3, 3), "inertia of the controller's feed-forward"),
    "inertia_change": Port("kg.m^2", (3, 3), "true inertia change over the TM span (solar arrays)"),
    "sade": Port("1", (), "SADE speed limitation: off, limited (level 4), unlimited", kind="string"),
    "gyro_factor": Port("1", (), "noise amplification factor of the gyro configuration (on sigma)"),
    "gyro_read_out_noise": Port("rad", (), "gyro read-out noise on the accumulated angle, 1 sigma"),
    "gyro_arw": Port("deg/h^0.5", (), "gyro angular random walk"),
    "gyro_lsb": Port("rad", (), "gyro angle quantisation step"),
    "tacho_noise": Port("rad/s", (), "wheel tachometer noise, 1 sigma"),
    "attitude_noise": Port("rad", (), "attitude estimation noise per axis, 1 sigma"),
    "t_before": Port("s", (), "inertial pointing at rest before the slew"),
    "t_after": Port("s", (), "attitude hold after the slew"),
    "seed": Port("1", (), "random seed of every noise")}
SIMULATORS.update({a.name: a for a in [
    Algorithm(
        "inertia_simulator.pre_slew_tm", "inertia_simulator:simulate_pre_slew_tm",
        "TM of the inertial pointing before the inertia calibration slew (NM/WDP)", "seed 000 §13.4.1",
        inputs={"q_attitude": Port("1", (4,), "attitude, scalar first"),
                "wheel_speeds": Port("rad/s", (3,), "wheel speeds, wheel frame"),
                "sc_to_rw": Port("1", (3, 3), "S/C to wheel frame matrix"),
                "wheel_inertia": Port("kg.m^2", (), "inertia of each wheel"),
                "t_end": Port("s", (), "OBT of the last sample", kind="time"),
                "seed": Port("1", (), "random seed of the gyro noise")},
        outputs={"tm": Port("1", (), "channels", kind="any")}, channels=_SLEW_TM_CHANNELS,
        optional=("t_end", "seed"),
    ),
    Algorithm(
        "inertia_simulator.calibration_slew_tm", "inertia_simulator:simulate_calibration_slew_tm",
        "TM of the inertia calibration slew: rigid body, wheels and arrays following the profile, gyro, "
        "tachometer and attitude estimation noise", "seed 000 §13.2, §13.4",
        inputs={"times": Port("s", (None,), "profile times from the slew start"),
                "quaternions": Port("1", (None, 4), "attitude profile, scalar first"),
                "rates": Port("rad/s", (None, 3), "profile body rates"),
                "t_start": Port("s", (), "OBT of the GSP entry (slew start)", kind="time"),
                "wheel_speeds": Port("rad/s", (3,), "wheel speeds before the slew, wheel frame"),
                "sc_to_rw": Port("1", (3, 3), "S/C to wheel frame matrix"),
                "wheel_inertia": Port("kg.m^2", (), "inertia of each wheel"),
                **_SLEW_TM_SETTINGS},
        outputs={"tm": Port("1", (), "channels", kind="any")}, channels=_SLEW_TM_CHANNELS,
        optional=tuple(_SLEW_TM_SETTINGS),
    ),
]})
SIMULATOR_CHANNELS.update({name: tuple(c for c in _SLEW_TM_CHANNELS if c != "obt")
                           for name in ("inertia_simulator.pre_slew_tm", "inertia_simulator.calibration_slew_tm")})

# --- STR / CAM misalignments in-flight calibration (seed 000 §12, FCP-AC0220), issue 11 ---------
_Q = Port("1", (4,), "quaternion, scalar first")
_Q_CMD = Port("1", (None, 4), "commanded S/C attitude wrt J2000 per hold (ref_cmd_qua), scalar first")
_PAIR_OUTPUTS = {
    "delta": Port("rad", (3,), "Delta delta = delta_a - delta_b, S/C axes"),
    "sigma": Port("rad", (3,), "formal 1-sigma of delta"),
    "q_new": Port("1", (4,), "corrected quaternion of sensor a (sensor frame wrt S/C)"),
    "max_abs_delta": Port("rad", (), "largest component of delta"),
    "rms_residual": Port("1", (), "RMS of the least-squares residuals (tangent CCD units)"),
    "n_rows": Port("1", (), "rows of the stacked least squares"),
    "condition": Port("1", (), "condition number of the stacked observation matrix"),
    "convergence": Port("rad", (None, 3), "estimate with the first n attitudes"),
    "convergence_attitudes": Port("1", (None,), "n of each convergence row"),
}
ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "star_calibration.attitude_plan", "star_calibration:attitude_plan",
        "Inertial attitudes of the STR/CAM calibration (CAM bore-sights over the sky) and their hold dates",
        "seed 000 §12.2.1",
        inputs={"n_attitudes": Port("1", (), "number of inertial attitudes (100 in the seed)"),
                "q_cam": Port("1", (4,), "cam_to_sat_qua of CAM A"),
                "t_start": Port("s", (), "OBT of the first hold start", kind="time"),
                "hold_duration": Port("s", (), "inertial hold (100 s)"),
                "transition_duration": Port("s", (), "slew between two holds")},
        outputs={"q_cmd": _Q_CMD, "hold_start": Port("s", (None,), "OBT of each hold start"),
                 "window_duration": Port("s", (), "first hold start to last hold end")},
        optional=("hold_duration", "transition_duration"),
    ),
    Algorithm(
        "star_calibration.cam_star_windows", "star_calibration:cam_star_windows",
        "CAM pre-processing: stars of the 4.9 deg field (Hipparcos 2), the five farthest, predicted CCD coordinates",
        "seed 000 §12.2.4.1",
        inputs={"q_cmd": _Q_CMD, "q_cam": Port("1", (4,), "cam_to_sat_qua of the CAM"),
                "fov": Port("rad", (), "field used for the selection (4.9 deg)"),
                "mag_max": Port("1", (), "faintest magnitude (11, the CAM sensitivity)"),
                "epoch_jyear": Port("1", (), "epoch of the star positions (Julian year)"),
                "sensor": Port("1", (), "name of the CAM in messages, e.g. 'CAM A'", kind="string")},
        outputs={"x": Port("1", (None, 5), "predicted Xp per attitude and window"),
                 "y": Port("1", (None, 5), "predicted Yp per attitude and window"),
                 "mag": Port("1", (None, 5), "star magnitudes"),
                 "n_stars": Port("1", (None,), "stars per attitude"),
                 "star_ids": Port("1", (None, 5), "HIP numbers (0: empty window)"),
                 "u": Port("1", (None, 5, 3), "star directions, J2000"),
                 "valid": Port("1", (None, 5), "1 where the window holds a star"),
                 "declination": Port("rad", (None,), "CAM bore-sight declination")},
        extract={"valid": lambda r: r.valid.astype(float), "n_stars": lambda r: r.n_stars.astype(float)},
        optional=("fov", "mag_max", "epoch_jyear", "sensor"),
    ),
    Algorithm(
        "star_calibration.calibrate_pair", "star_calibration:calibrate_pair",
        "Misalignment of a STR (or CAM B) wrt CAM A from the packet TM: innovations, H, §12.4, least squares, Q_new",
        "seed 000 §12.2.4.2, §12.2.4.3, §12.4",
        inputs={"q_cmd": _Q_CMD, "hold_start": Port("s", (None,), "OBT of each hold start"),
                "window_start": Port("s", (), "OBT of the first sample of the TM windows", kind="time"),
                "q_a": Port("1", (4,), "str_to_sat_qua (or cam_to_sat_qua_B) to calibrate"),
                "packet_a": Port("1", (None, None), "sensor a packet TM: STR 9 x (ux, uy, uz, x, y) or CAM 5 x (x, y)"),
                "rate_a": Port("Hz", (), "sensor a packet rate"),
                "samples_a": Port("1", (), "sensor a samples per hold (100 STR, 10 CAM)"),
                "q_b": Port("1", (4,), "cam_to_sat_qua_A (the reference)"),
                "packet_b": Port("1", (None, 10), "CAM A packet TM: 5 x (x, y)"),
                "rate_b": Port("Hz", (), "CAM A packet rate"),
                "samples_b": Port("1", (), "CAM A samples per hold"),
                "u_b": Port("1", (None, 5, 3), "CAM A star windows: directions, J2000"),
                "valid_b": Port("1", (None, 5), "CAM A star windows: 1 where a star"),
                "kind_a": Port("1", (), "'str' or 'cam'", kind="string"),
                "u_a": Port("1", (None, 5, 3), "CAM B star windows (kind_a 'cam')"),
                "valid_a": Port("1", (None, 5), "CAM B windows: 1 where a star (kind_a 'cam')"),
                "pair": Port("1", (), "name of the pair in messages, e.g. 'STR A/CAM A'", kind="string"),
                "method": Port("1", (), "'attitude' (default: attitude deviation eliminated per attitude) or "
                                       "'pairs' (the seed's per star pair)", kind="string")},
        outputs=_PAIR_OUTPUTS,
        optional=("kind_a", "u_a", "valid_a", "pair", "method"),
    ),
    Algorithm(
        "star_calibration.correct_alignment", "star_calibration:correct_alignment",
        "Q_new = Q_old . [sqrt(1 - |dd|^2/4), dd/2] in fcp's convention", "seed 000 §12.2.4.3",
        inputs={"q_old": _Q, "delta": Port("rad", (3,), "relative misalignment, S/C axes")},
        outputs={"q_new": _Q},
    ),
]})


def _star_tm_channels() -> dict[str, Port]:
    """The packet channels of star_simulator.calibration_tm (kept equal to its
    calibration_channels() by tests/procedures/test_star_calibration_procedure.py, without importing it here)."""
    out = {}
    for sensor in ("str_a", "str_b"):
        for j in range(1, 10):
            for name in ("ux", "uy", "uz", "x", "y"):
                out[f"{sensor}_s{j}_{name}"] = _channel("1", f"{sensor.upper()} star {j} {name}")
    for sensor in ("cam_a", "cam_b"):
        for j in range(1, 6):
            for name in ("x", "y"):
                out[f"{sensor}_w{j}_{name}"] = _channel("1", f"{sensor.upper()} window {j} {name}")
    return out


SIMULATORS.update({a.name: a for a in [
    Algorithm(
        "star_simulator.calibration_tm", "star_simulator:simulate_calibration_tm",
        "STR A/B (1 Hz) and CAM A/B (0.1 Hz) packet TM of the holds: true misalignments, 17 arcsec noise, "
        "+-17 arcsec per-star bias", "seed 000 §12.3.1",
        inputs={"q_cmd": _Q_CMD, "hold_start": Port("s", (None,), "OBT of each hold start"),
                "t_start": Port("s", (), "OBT of the first sample", kind="time"),
                "window_duration": Port("s", (), "TM span"),
                "q_str_a": _Q, "q_str_b": _Q, "q_cam_a": _Q, "q_cam_b": _Q,
                "cam_u_a": Port("1", (None, 5, 3), "CAM A windows directions"),
                "cam_valid_a": Port("1", (None, 5), "CAM A windows used"),
                "cam_u_b": Port("1", (None, 5, 3), "CAM B windows directions"),
                "cam_valid_b": Port("1", (None, 5), "CAM B windows used"),
                "epoch_jyear": Port("1", (), "epoch of the star positions"),
                "delta_str_a": Port("rad", (3,), "true STR A misalignment"),
                "delta_str_b": Port("rad", (3,), "true STR B misalignment"),
                "delta_cam_b": Port("rad", (3,), "true CAM B misalignment"),
                "noise": Port("rad", (), "measurement noise, 1 sigma"),
                "bias": Port("rad", (), "per-star bias bound"),
                "seed": Port("1", (), "random seed")},
        outputs={"tm": Port("1", (), "channels", kind="any")},
        channels={**_OBT, **_star_tm_channels()},
        optional=("epoch_jyear", "delta_str_a", "delta_str_b", "delta_cam_b", "noise", "bias", "seed"),
    ),
]})
SIMULATOR_CHANNELS["star_simulator.calibration_tm"] = tuple(
    c for c in SIMULATORS["star_simulator.calibration_tm"].channels if c != "obt")
