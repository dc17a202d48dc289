"""The algorithms and simulators procedures may call, with typed, unit-carrying signatures.

This module owns the catalogue (which functions of fcp.algorithms procedures may call, under which
name) and the engine's view of their ports.  An explicit mapping, no plugin scanning: adding an
algorithm to fcp means writing a plain function in algorithms/ with its ports declared on it
(``@declare`` of :mod:`fcp.algorithms.ports`: the shape, ``None`` for a free dimension, the unit
and the meaning of every input and output), naming it here as ``"module:function"`` of
fcp.algorithms, and regenerating the port index with ``python -m fcp.language.registry``.

The index (algorithm_index.json, next to this module) holds the ports of every declared function,
so that ``fcp validate`` and ``fcp algorithms``, which only read the ports, never load the
numerical modules (start-up time, issue 7).  It is generated from the declarations and
tests/language/test_registry.py checks that it is exactly what they give (it can never drift).
A function's module is imported when it is first called, and how its result maps onto its outputs
(``result_fields``, ``extract``) is read from the declaration on the function itself.  The
validator checks every binding of a procedure against the ports; ``fcp algorithms`` prints them.
"""
from __future__ import annotations

import dataclasses
import importlib
import inspect
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from fcp.language.expressions import shape_text
from fcp.language.units import Unit

#: The port index generated from the declarations (``python -m fcp.language.registry``).
INDEX = Path(__file__).with_name("algorithm_index.json")


@dataclass(frozen=True)
class Port:
    """One input, output or TM channel of an algorithm, as the validator reads it (the fields of
    :class:`fcp.algorithms.ports.Port`, with the unit and shape checks of the language)."""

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
    channels: dict[str, Port] = dataclasses.field(default_factory=dict)  # simulators: the TM channels they make
    optional: tuple[str, ...] = ()  # inputs the function gives a default

    @property
    def function(self) -> Callable:
        if callable(self.target):
            return self.target
        module, _, name = self.target.partition(":")
        return getattr(importlib.import_module(f"fcp.algorithms.{module}"), name)

    def _declared(self, what: str) -> dict:
        # imported with the function's module, on the first call (a function without a declaration,
        # e.g. a test's stand-in, maps its result by the output names)
        from fcp.algorithms.ports import declaration_of

        declaration = declaration_of(self.function)
        return getattr(declaration, what) if declaration is not None else {}

    @property
    def result_fields(self) -> dict[str, str]:
        """Output name -> attribute (or key) of the result, from the function's declaration."""
        return self._declared("result_fields")

    @property
    def extract(self) -> dict[str, Callable[[Any], Any]]:
        """Output name -> selector applied to the result, from the function's declaration."""
        return self._declared("extract")

    def required_inputs(self) -> list[str]:
        return [name for name in self.inputs if name not in self.optional]

    def call(self, arguments: dict[str, Any]) -> dict[str, Any]:
        """Run the function and map its result onto the declared outputs."""
        result = self.function(**arguments)
        result_fields, extract = self.result_fields, self.extract
        if len(self.outputs) == 1 and not result_fields:
            (name,) = self.outputs
            return {name: _native(result)}
        def pick(name):
            if name in extract:
                return extract[name](result)
            key = result_fields.get(name, name)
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


# The catalogue: procedure name -> "module:function" of fcp.algorithms, in the order fcp algorithms
# lists them.  The ports of each function are declared on it (@declare, @simulator).
ALGORITHM_FUNCTIONS: dict[str, str] = {
    "flexible_modes.modal_participation_at_com": "flexible_modes:modal_participation_at_com",
    "flexible_modes.predicted_characteristics":  "flexible_modes:predicted_characteristics",
    "flexible_modes.wheel_momentum_variation":   "flexible_modes:wheel_momentum_variation",
    "flexible_modes.damping_time_window":        "flexible_modes:damping_time_window",
    "flexible_modes.free_free_frequencies":      "flexible_modes:free_free_frequencies",
    "flexible_modes.damping_ratio":              "flexible_modes:damping_ratio",
    "pointing.solar_array_angle":                "pointing:solar_array_angle",
    "pointing.antenna_angles":                   "pointing:antenna_angles",
    "pointing.zone_margin":                      "pointing:zone_margin",
    "quaternion.angle_between":                  "quaternion:angle_between",
    "slew.slew_profile":                         "slew:slew_profile",
    "slew.slew_sequence":                        "slew:slew_sequence",
    "guidance.guidance_segments":                "guidance_segments:guidance_segments",
    "ephemerides.keplerian_arc":                 "ephemerides:keplerian_arc",
    "ephemerides.trajectory_arc":                "ephemerides:trajectory_arc",
    "guidance.ephemeris_segments":               "guidance_segments:ephemeris_segments",
    "cramer_rao.damped_sinusoid_crlb":           "cramer_rao:damped_sinusoid_crlb",
    "orbit_calculator.fd_orbit":                 "orbit_calculator:fd_orbit",
    "orbit_calculator.command":                  "orbit_calculator:command_from_fd_orbit",
    "orbit_calculator.check":                    "orbit_calculator:check_fd_orbit_command",
    "orbit_calculator.jump":                     "orbit_calculator:command_jump",
    "orbit_calculator.anomaly_error":            "orbit_calculator:anomaly_error_over_orbit",
    "propulsion.pvt_propellant_mass":            "propulsion:pvt_propellant_mass",
    "propulsion.manoeuvre_duration":             "propulsion:manoeuvre_duration",
    "propulsion.calibration_factor":             "propulsion:calibration_factor",
    "propulsion.off_modulation":                 "propulsion:off_modulation",
    "propulsion.propellant_history":             "propulsion:propellant_history",
    "deployment.predicted_rate":                 "deployment:predicted_rate_after_deployment",
    "deployment.status":                         "deployment:deployment_status",
    "deployment.recovery_slews":                 "deployment:recovery_slews",
    "deployment.sam_monitoring":                 "deployment:sam_monitoring",
    "propulsion.actuation_book_keeping":         "propulsion:actuation_book_keeping",
    "deployment.consumption_trend":              "deployment:consumption_trend",
    "guidance.reference_attitude":               "guidance:reference_attitude",
    "guidance.guiding_option_restrictions":      "guidance:guiding_option_restrictions",
    "guidance.shm_min_earth_distance":           "guidance:shm_min_earth_distance",
    "guidance.max_inertia_axis":                 "guidance:max_inertia_axis",
    "guidance.spm_entry_attitude":               "guidance:spm_entry_attitude",
    "flyby.rast_quaternion":                     "flyby:rast_quaternion",
    "flyby.flyby_plane_quaternion":              "flyby:flyby_plane_quaternion",
    "flyby.afm_entry_quaternion":                "flyby:afm_entry",
    "flyby.afm_exit_quaternion":                 "flyby:afm_exit",
    "nsh.dead_band_admissibility":               "nsh:dead_band_admissibility",
    "nsh.ssce_angles":                           "nsh:ssce_angles",
    "nsh.sa_reorientation_plan":                 "nsh:sa_reorientation_plan",
    "thrusters.configuration":                   "thrusters:configuration_for",
    "thrusters.rcs_orb_parameters":              "thrusters:rcs_orb_parameters",
    "thrusters.burn_disturbing_torque":          "thrusters:burn_disturbing_torque",
    "thrusters.min_on_ratio":                    "thrusters:min_on_ratio",
    "thrusters.efficiency_map":                  "thrusters:efficiency_analysis",
    "thrusters.thrust_ratio_vector":             "thrusters:vectored_thrust_ratios",
    "accelerometers.size_effect_matrices":       "accelerometers:size_effect_matrices",
    "thrusters.torque_capability":               "thrusters:torque_capability",
    "contingency.residual_gyro_bias":            "contingency:residual_gyro_bias",
    "contingency.direction_from_angles":         "contingency:direction_from_angles",
    "contingency.direction_uncertainty":         "contingency:direction_uncertainty",
    "contingency.hga_slew_profile":              "contingency:hga_slew_profile",
    "contingency.earth_direction_from_slews":    "contingency:earth_direction_from_slews",
    "contingency.boresight_calibration":         "contingency:boresight_calibration",
    "contingency.sas_sun_angle":                 "contingency:sas_sun_angle",
    "contingency.sas_calibration":               "contingency:sas_calibration",
    "contingency.sas_calibrated_angle":          "contingency:sas_calibrated_angle",
    "contingency.self_consistent_attitude":      "contingency:self_consistent_attitude",
    "contingency.bias_update":                   "contingency:bias_update",
    "contingency.esm_gyro_bias":                 "contingency:esm_gyro_bias_uniform",
    "inertia.estimate_inertia":                  "inertia:estimate_inertia",
    "inertia.inertia_errors":                    "inertia:inertia_errors",
    "star_calibration.attitude_plan":            "star_calibration:attitude_plan",
    "star_calibration.cam_star_windows":         "star_calibration:cam_star_windows",
    "star_calibration.calibrate_pair":           "star_calibration:calibrate_pair",
    "star_calibration.correct_alignment":        "star_calibration:correct_alignment",
}
SIMULATOR_FUNCTIONS: dict[str, str] = {
    "gyro_simulator.pre_pass_tm":                "gyro_simulator:simulate_pre_pass_tm",
    "gyro_simulator.pointing_tm":                "gyro_simulator:simulate_pointing_tm",
    "gyro_simulator.calibration_pass_tm":        "gyro_simulator:simulate_calibration_tm",
    "leop_simulator.manoeuvre_tm":               "leop_simulator:simulate_manoeuvre_tm",
    "leop_simulator.tank_tm":                    "leop_simulator:simulate_tank_tm",
    "leop_simulator.deployment_tm":              "leop_simulator:simulate_deployment_tm",
    "leop_simulator.sam_tm":                     "leop_simulator:simulate_sam_tm",
    "thrusters.rcs_orb_tm":                      "thrusters:simulate_rcs_orb_tm",
    "blinding_simulator.slews_tm":               "blinding_simulator:simulate_blinding_tm",
    "blinding_simulator.esm_tm":                 "blinding_simulator:simulate_esm_tm",
    "inertia_simulator.pre_slew_tm":             "inertia_simulator:simulate_pre_slew_tm",
    "inertia_simulator.calibration_slew_tm":     "inertia_simulator:simulate_calibration_slew_tm",
    "star_simulator.calibration_tm":             "star_simulator:simulate_calibration_tm",
}


# --- the port index --------------------------------------------------------------------------------

def _port_data(port) -> dict:
    data = {"unit": port.unit, "shape": list(port.shape), "description": port.description}
    if port.kind != "number":
        data["kind"] = port.kind
    if port.also_shapes:
        data["also_shapes"] = [list(shape) for shape in port.also_shapes]
    return data


def index_from_declarations() -> dict:
    """What the declarations say of every catalogued function (imports every algorithm module):
    ``{"algorithms": {target: entry}, "simulators": {target: entry}}``, entries in catalogue order."""
    from fcp.algorithms.ports import declaration_of

    def entry(target: str) -> dict:
        module, _, name = target.partition(":")
        function = getattr(importlib.import_module(f"fcp.algorithms.{module}"), name)
        declaration = declaration_of(function)
        if declaration is None:
            raise LookupError(f"fcp.algorithms.{module}.{name} is catalogued in {__name__} but has no @declare")
        data = {"summary": declaration.summary, "reference": declaration.reference,
                "inputs": {k: _port_data(p) for k, p in declaration.inputs.items()},
                "outputs": {k: _port_data(p) for k, p in declaration.outputs.items()}}
        if declaration.channels:
            data["channels"] = {k: _port_data(p) for k, p in declaration.channels.items()}
        if declaration.optional:
            data["optional"] = list(declaration.optional)
        return data

    return {"algorithms": {t: entry(t) for t in ALGORITHM_FUNCTIONS.values()},
            "simulators": {t: entry(t) for t in SIMULATOR_FUNCTIONS.values()}}


def index_text(index: dict) -> str:
    """The index as stored: one line per port, so that a change of a declaration is a one-line diff."""
    def dumps(value) -> str:
        return json.dumps(value, ensure_ascii=False)

    lines = ["{"]
    for s, (section, entries) in enumerate(index.items()):
        lines.append(f" {dumps(section)}: {{")
        for e, (target, entry) in enumerate(entries.items()):
            lines.append(f"  {dumps(target)}: {{")
            fields = list(entry.items())
            for f, (key, value) in enumerate(fields):
                comma = "," if f < len(fields) - 1 else ""
                if key in ("inputs", "outputs", "channels"):
                    lines.append(f"   {dumps(key)}: {{")
                    ports = list(value.items())
                    lines.extend(f"    {dumps(k)}: {dumps(p)}{',' if i < len(ports) - 1 else ''}"
                                 for i, (k, p) in enumerate(ports))
                    lines.append(f"   }}{comma}")
                else:
                    lines.append(f"   {dumps(key)}: {dumps(value)}{comma}")
            lines.append(f"  }}{',' if e < len(entries) - 1 else ''}")
        lines.append(f" }}{',' if s < len(index) - 1 else ''}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _port(data: dict) -> Port:
    return Port(data["unit"], tuple(data["shape"]), data["description"], data.get("kind", "number"),
                tuple(tuple(shape) for shape in data.get("also_shapes", ())))


def _entries(catalogue: dict[str, str], declared: dict) -> dict[str, Algorithm]:
    entries = {}
    for name, target in catalogue.items():
        if target not in declared:
            raise LookupError(f"{INDEX} has no ports for {target} ({name}): regenerate it with "
                              f"python -m {__name__}")
        data = declared[target]
        entries[name] = Algorithm(
            name, target, data["summary"], data["reference"],
            inputs={k: _port(p) for k, p in data["inputs"].items()},
            outputs={k: _port(p) for k, p in data["outputs"].items()},
            channels={k: _port(p) for k, p in data.get("channels", {}).items()},
            optional=tuple(data.get("optional", ())))
    return entries


def main(argv: list[str]) -> int:
    """``python -m fcp.language.registry [--check]``: write the index from the declarations (or,
    with --check, exit 1 if it differs from them)."""
    text = index_text(index_from_declarations())
    if argv[1:] == ["--check"]:
        same = INDEX.read_text(encoding="utf-8") == text
        print(f"{INDEX}: {'up to date' if same else 'differs from the declarations'}")
        return 0 if same else 1
    INDEX.write_text(text, encoding="utf-8")
    print(f"wrote {INDEX}")
    return 0


if __name__ == "__main__":  # before the index is read: the command also writes a missing or stale one
    sys.exit(main(sys.argv))

_INDEX = json.loads(INDEX.read_text(encoding="utf-8"))
ALGORITHMS: dict[str, Algorithm] = _entries(ALGORITHM_FUNCTIONS, _INDEX["algorithms"])
SIMULATORS: dict[str, Algorithm] = _entries(SIMULATOR_FUNCTIONS, _INDEX["simulators"])
del _INDEX

# The TM channels each simulator returns (besides the time column "obt"), so that fcp validate can
# check the simulation's mnemonic -> channel map before any dry run: derived from the channels the
# simulators declare (tests run every simulator and compare what it makes with its declaration).
SIMULATOR_CHANNELS: dict[str, tuple[str, ...]] = {
    name: tuple(c for c in simulator.channels if c != "obt") for name, simulator in SIMULATORS.items()}
