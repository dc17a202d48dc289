"""The algorithms and simulators procedures may call, with typed, unit-carrying signatures.

An explicit mapping (no plugin scanning, no import-time magic): adding an algorithm to fcp means
writing a plain function in algorithms/ and one :class:`Algorithm` entry here.  The entry says,
for every input and output, its shape (``None`` for a free dimension), its unit and what it is;
the validator checks every binding of a procedure against it, and ``fcp algorithms`` prints it.
"""
from __future__ import annotations

import dataclasses
import inspect
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from algorithms import flexible_modes, gyro_simulator, pointing

from .units import Unit


@dataclass(frozen=True)
class Port:
    """One input or output of an algorithm."""

    unit: str
    shape: tuple
    description: str
    kind: str = "number"  # number | bool | string | any

    @property
    def unit_obj(self) -> Unit:
        return Unit.parse(self.unit)

    def shape_text(self) -> str:
        if self.kind != "number":
            return self.kind
        if self.shape == ():
            return "scalar"
        return "(" + ", ".join("n" if d is None else str(d) for d in self.shape) + ("," if len(self.shape) == 1 else "") + ")"


@dataclass(frozen=True)
class Algorithm:
    name: str
    function: Callable
    summary: str
    reference: str
    inputs: dict[str, Port]
    outputs: dict[str, Port]
    result_fields: dict[str, str] = field(default_factory=dict)  # output name -> result attribute

    def required_inputs(self) -> list[str]:
        signature = inspect.signature(self.function)
        return [name for name in self.inputs
                if name in signature.parameters and signature.parameters[name].default is inspect.Parameter.empty]

    def call(self, arguments: dict[str, Any]) -> dict[str, Any]:
        """Run the function and map its result onto the declared outputs."""
        result = self.function(**arguments)
        if len(self.outputs) == 1 and not self.result_fields:
            (name,) = self.outputs
            return {name: _native(result)}
        if isinstance(result, dict):
            return {name: _native(result[self.result_fields.get(name, name)]) for name in self.outputs}
        return {name: _native(getattr(result, self.result_fields.get(name, name))) for name in self.outputs}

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
        "flexible_modes.modal_participation_at_com", flexible_modes.modal_participation_at_com,
        "Modal participation factors of the Y+ SA at the S/C centre of mass, S/C frame (Table 14.2-2)",
        "seed 000 §14.2.1",
        inputs={
            "participation_sa": Port("1", (4, 6), "L_A/SA, SA frame, wrt the attachment point (Table 14.2-1)"),
            "attachment_point": Port("m", (3,), "SA attachment point A, mechanical frame"),
            "com": Port("m", (3,), "S/C centre of mass G, mechanical frame"),
            "sa_to_sc": Port("1", (3, 3), "M_SA->SC (default: Y+ wing, canonical position)"),
        },
        outputs={"l_g_sc": Port("1", (4, 6), "L_G/SC: rows 1st OOP, 2nd OOP, 1st IP, 1st torsion; columns M X,Y,Z then I X,Y,Z")},
    ),
    Algorithm(
        "flexible_modes.predicted_characteristics", flexible_modes.predicted_characteristics,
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
        "flexible_modes.wheel_momentum_variation", flexible_modes.wheel_momentum_variation,
        "Wheel momentum variation in the RW frame for a momentum variation in the S/C frame",
        "seed 000 §14.3.1",
        inputs={
            "delta_h_sc": Port("N.m.s", (3,), "momentum variation in the S/C frame"),
            "sc_to_rw": Port("1", (3, 3), "M_SC->RW, S/C frame to wheel frame (RWA A, B, C)"),
        },
        outputs={"delta_h_rw": Port("N.m.s", (3,), "momentum variation per wheel (RWA A, B, C)")},
    ),
    Algorithm(
        "flexible_modes.damping_time_window", flexible_modes.damping_time_window,
        "Time for the amplitude to halve, dT = ln 2 / (2 pi xi f)", "seed 000 §14.4.1",
        inputs={"xi_th": Port("1", (), "expected damping ratio"), "f_est": Port("Hz", (), "estimated frequency")},
        outputs={"delta_t": Port("s", (), "time domain of the damping estimation")},
    ),
    Algorithm(
        "flexible_modes.free_free_frequencies", flexible_modes.free_free_frequencies,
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
    ),
    Algorithm(
        "flexible_modes.damping_ratio", flexible_modes.damping_ratio,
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
    ),
]}

_ATTITUDE = Port("1", (4,), "attitude quaternion of the S/C body frame wrt J2000, scalar first")

ALGORITHMS.update({a.name: a for a in [
    Algorithm(
        "pointing.solar_array_angle", pointing.solar_array_angle,
        "SA rotation angle facing the Sun at an attitude, and the remaining solar aspect angle",
        "seed 000 §4.2.2.5 (FCP-AC0410); SADM frame representative",
        inputs={"q_attitude": _ATTITUDE, "sun_direction": Port("1", (3,), "S/C-to-Sun direction, J2000")},
        outputs={"angle": Port("rad", (), "SA rotation about +Y (0: SA normal along +X)"),
                 "solar_aspect_angle": Port("rad", (), "Sun angle out of the SA rotation plane")},
    ),
    Algorithm(
        "pointing.antenna_angles", pointing.antenna_angles,
        "HGA azimuth and elevation pointing at the Earth at an attitude",
        "seed 000 §4.2.2.5 (FCP-AC0450), §8.2.1; APME frame representative",
        inputs={"q_attitude": _ATTITUDE, "earth_direction": Port("1", (3,), "S/C-to-Earth direction, J2000")},
        outputs={"azimuth": Port("rad", (), "about +Z from +X towards +Y"),
                 "elevation": Port("rad", (), "from the XY plane towards +Z")},
    ),
    Algorithm(
        "pointing.zone_margin", pointing.zone_margin,
        "Margin of an angle to prohibited zones (modulo 2 pi)", "seed 000 §4.2.2.5",
        inputs={"angle": Port("rad", (), "mechanism angle"),
                "zones": Port("rad", (None, 2), "prohibited zones [low, high]")},
        outputs={"inside": Port("1", (), "inside a prohibited zone", kind="bool"),
                 "margin": Port("rad", (), "distance to the nearest zone edge, negative inside")},
    ),
]})

SIMULATORS: dict[str, Algorithm] = {a.name: a for a in [
    Algorithm(
        "gyro_simulator.pre_pass_tm", gyro_simulator.simulate_pre_pass_tm,
        "TM before the pass: steady wheel momenta, NM/GSEP, gyro noise", "seed 000 §14.5.1",
        inputs={"h_rw_init": Port("N.m.s", (3,), "wheel angular momenta (RWA A, B, C)"),
                "seed": Port("1", (), "random seed of the gyro noise")},
        outputs={"tm": Port("1", (), "channels", kind="any")},
    ),
    Algorithm(
        "gyro_simulator.calibration_pass_tm", gyro_simulator.simulate_calibration_tm,
        "TM of the calibration pass: WOL, wheel momenta to H_ref, flexible modes in the gyro rate",
        "seed 000 §14.3.1, §14.5",
        inputs={"mode": Port("1", (), "out_of_plane, in_plane or torsion", kind="string"),
                "h_rw_init": Port("N.m.s", (3,), "wheel angular momenta before the WOL"),
                "delta_h_rw": Port("N.m.s", (3,), "commanded momentum variation"),
                "rcs_orb_on": Port("1", (), "RCS ORB on before the WOL", kind="bool"),
                "seed": Port("1", (), "random seed of the gyro noise")},
        outputs={"tm": Port("1", (), "channels", kind="any")},
    ),
]}
