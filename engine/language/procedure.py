"""Loading and static validation of a procedure: everything ``fcp validate`` reports.

:func:`load_procedure` returns a :class:`Procedure` whose every expression has been parsed and
typed (units, shapes) against the parameters, the mission databases, the telemetry needs and the
algorithm registry, or raises :class:`InvalidInput` with *all* the problems of the file, each at
``file:line:col``.  Nothing runs here.  The steps are validated by their kinds
(fcp.language.steps), the declarations by fcp.language.declarations.
"""
from __future__ import annotations

import hashlib
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

from fcp.errors import InvalidInput
from fcp.language.declarations import declare_parameters, declare_telemetry, type_telemetry_expressions
from fcp.language.expressions import Compiled, SType
from fcp.language.mission import find_mission_folder, load_mission
from fcp.language.procedure_model import ParamSpec, Procedure, Step, TmNeed
from fcp.language.registry import SIMULATOR_CHANNELS, SIMULATORS
from fcp.language.schema_check import only_unknown_keys, schema_problems
from fcp.language.steps import KIND, kind_in
from fcp.language.typing_rules import suggest
from fcp.language.validation import Validator
from fcp.language.yaml_source import load_yaml

__all__ = ["ParamSpec", "Procedure", "Step", "TmNeed", "generated_step_id", "load_procedure"]


# ------------------------------------------------------------------------------------------------
def load_procedure(path: str | Path, _calling: tuple[Path, ...] = ()) -> Procedure:
    """Load, schema-check and statically validate one procedure file (and the sub-procedures it
    calls, each reported in its own file)."""
    path = Path(path)
    display = str(path)
    data, smap = load_yaml(path, display)
    problems = schema_problems(data, smap, "procedure")
    if problems and not only_unknown_keys(data, "procedure"):
        raise InvalidInput(problems)
    # Unknown keys (typos of optional keys) leave the structure the validator reads intact: the
    # static checks run too, so that the author sees every problem of the file at once.
    try:
        mission = load_mission(find_mission_folder(data["mission"], path.resolve().parent))
    except InvalidInput as exc:
        raise InvalidInput(problems + [smap.problem(("mission",), f"mission '{data['mission']}': {p}") for p in exc.problems]) from None
    validator = _ProcedureValidator(path, display, data, smap, mission, _calling + (path.resolve(),))
    procedure = validator.run()
    if validator.problems or problems:
        raise InvalidInput(sorted(set(validator.problems) | set(problems), key=lambda p: (p.line or 0, p.col or 0, p.message)))
    return procedure


def generated_step_id(kind: str, spec: dict) -> str:
    """The id of a step written without ``id:``, from what the step is, never from its position,
    so that inserting a step leaves the ids of the others (and the waivers naming them) unchanged:
    a TC step is named after its TC (``RWA_A.set_cmd_ang_mom``; its range checks are
    ``RWA_A.set_cmd_ang_mom.<parameter>.range``), a manual step after the first words of its
    action, a wait step after its duration.  Two steps of one procedure that would get the same id
    need an explicit ``id:`` (the validator says so)."""
    return KIND[kind].generated_id(spec)


def _explicit_example(step_id: str) -> str:
    return "_".join(re.findall(r"[a-z0-9]+", step_id.lower()))[:40] + "_2"


class _ProcedureValidator(Validator):
    """The sections of a procedure in the order their types depend on each other."""

    def load_procedure(self, target: Path) -> Procedure:
        return load_procedure(target, self.calling)

    def run(self) -> Procedure:
        self.header()
        declare_parameters(self)
        declare_telemetry(self)
        steps = self.steps()
        type_telemetry_expressions(self)
        plots, plot_exprs = self.plots()
        outputs, output_types = self.exported_outputs()
        sim_bindings = self.simulation()  # last: it narrows self.produced phase by phase
        raw_bytes = self.path.read_bytes()
        return Procedure(self.path, self.display, self.data, self.smap, hashlib.sha256(raw_bytes).hexdigest(),
                         self.mission, self.params, self.tm_needs, steps, list(self.data["phases"]),
                         plots, plot_exprs, self.data.get("simulation"), sim_bindings, self.simulation_refs, self.plot_refs,
                         outputs, output_types, self.calls)

    def header(self) -> None:
        """The file is named after the id: sub-procedures and `fcp run ID` find a procedure by it."""
        declared = self.data.get("id")
        if isinstance(declared, str) and declared != self.path.stem:
            self.problem(("id",), f"id '{declared}' differs from the file name '{self.path.name}': rename the file "
                                  f"{declared}{self.path.suffix} or set id: {self.path.stem} (procedures are found by id)")

    def contingency_ids(self) -> list[str]:
        return [c["id"] for c in (self.data.get("contingencies") or []) if isinstance(c, dict) and "id" in c]

    # -- steps ------------------------------------------------------------------------------------------
    def step_ids(self) -> dict[tuple, str]:
        """First pass: each step's id (written or generated) and position, to tell "used before
        produced" from "unknown"; path -> id, duplicates reported and left out."""
        number_ = 0
        ids: dict[tuple, str] = {}
        where_id: dict[str, str] = {}  # id -> file:line:col of its step
        for phase, items in self.data["phases"].items():
            for index, spec in enumerate(items):
                number_ += 1
                path = ("phases", phase, index)
                kind = kind_in(spec)
                step_id = spec.get("id")
                if step_id is None:
                    if kind.needs_id:
                        self.key_problem(path, kind.name, f"a {kind.name} step needs an id (its outputs and results are named by it)")
                    step_id = kind.generated_id(spec)
                here = self.smap.key_problem(path, "id", "") if "id" in spec else self.smap.problem(path, "")
                if step_id in where_id:
                    if "id" in spec:
                        message = f"duplicate step id '{step_id}': also the id of the step at {where_id[step_id]}; step ids must be unique"
                    else:
                        message = (f"duplicate step id '{step_id}' (the id a {kind.name} step without id: gets): also the id of the "
                                   f"step at {where_id[step_id]}; give this step an explicit id: (e.g. id: {_explicit_example(step_id)})")
                    self.problems.append(replace(here, message=message))
                    continue
                where_id[step_id] = str(here).removesuffix(': ')
                ids[path] = step_id
                self.step_index[step_id] = (number_, self.location(path))
        return ids

    def steps(self) -> list[Step]:
        steps: list[Step] = []
        ids = self.step_ids()
        number_ = 0
        last_tc: str | None = None  # the tc step a verify follows: its 'within' counts from that release
        for phase, items in self.data["phases"].items():
            for index, spec in enumerate(items):
                number_ += 1
                self.current_number = number_
                path = ("phases", phase, index)
                kind = kind_in(spec)
                if path not in ids:
                    continue
                step_id = ids[path]
                title = spec.get("title") or kind.default_title(spec, step_id)
                step = Step(number_, step_id, phase, kind.name, spec, path, title, self.location(path))
                self.current_refs = set()
                if "contingency" in spec and spec["contingency"] not in self.contingency_ids():
                    crps = self.contingency_ids()
                    self.problem(path + ("contingency",), f"step '{step_id}': contingency '{spec['contingency']}' is not declared"
                                 f"{suggest(str(spec['contingency']), crps)}; declared: {', '.join(crps) or 'none'} "
                                 "(declare it under contingencies: with id, title and when, its trigger)")
                if "when" in spec:
                    result = self.expression(spec["when"], path + ("when",), f"step '{step_id}' when")
                    if result:
                        step.compiled["when"] = result[0]
                        if result[1].kind not in ("bool", "any"):
                            self.problem(path + ("when",), f"step '{step_id}' when: expected a condition, found {result[1].describe()}")
                step.follows_tc = last_tc
                if "verifiers" in spec and not kind.has_verifiers:
                    self.key_problem(path, "verifiers", f"step '{step_id}': verifiers belong to a tc step (they are "
                                                        f"judged from the release of its TC); a {kind.name} step has none")
                kind.validate(step, self)
                if kind.releases_tcs:
                    last_tc = step_id
                step.refs = set(self.current_refs)
                self.produced[step_id] = step.outputs
                steps.append(step)
        return steps

    # -- what the steps feed ------------------------------------------------------------------------------
    def exported_outputs(self) -> tuple[dict[str, Compiled], dict[str, SType]]:
        compiled: dict[str, Compiled] = {}
        types: dict[str, SType] = {}
        self.current_number = 10**9
        for name, source in (self.data.get("outputs") or {}).items():
            result = self.expression(source, ("outputs", name), f"output '{name}'")
            if result:
                compiled[name], types[name] = result
        return compiled, types

    def plots(self):
        plots = self.data.get("plots") or []
        exprs: dict[str, dict[str, Compiled]] = {}
        self.current_number = 10**9
        for i, plot in enumerate(plots):
            path = ("plots", i)
            exprs[plot["id"]] = {}
            self.current_refs = set()
            for key in ("x", "y"):
                result = self.expression(plot[key]["value"], path + (key, "value"), f"plot '{plot['id']}' {key}")
                if result:
                    exprs[plot["id"]][key] = result[0]
                    ranks = (1,) if key == "x" else (1, 2)
                    if result[1].kind not in ("number", "any") or (result[1].shape is not None and len(result[1].shape) not in ranks):
                        expected = "a 1-D array" if key == "x" else "a 1-D or 2-D array (one line per column)"
                        self.problem(path + (key, "value"), f"plot '{plot['id']}' {key}: expected {expected}, found {result[1].describe()}")
            if "markers" in plot:
                result = self.expression(plot["markers"], path + ("markers",), f"plot '{plot['id']}' markers")
                if result:
                    exprs[plot["id"]]["markers"] = result[0]
            if "z" in plot:
                result = self.expression(plot["z"]["value"], path + ("z", "value"), f"plot '{plot['id']}' z")
                if result:
                    exprs[plot["id"]]["z"] = result[0]
                    if result[1].kind not in ("number", "any") or (result[1].shape is not None and len(result[1].shape) != 2):
                        self.problem(path + ("z", "value"), f"plot '{plot['id']}' z: expected a 2-D array (len(x), len(y)), found {result[1].describe()}")
            for key in ("x", "y") if "points" in plot else ():
                result = self.expression(plot["points"][key], path + ("points", key), f"plot '{plot['id']}' points {key}")
                if result:
                    exprs[plot["id"]][f"points_{key}"] = result[0]
            self.plot_refs[plot["id"]] = set(self.current_refs)
        return plots, exprs

    def simulation(self) -> dict[str, dict[str, Any]]:
        sim = self.data.get("simulation")
        bindings: dict[str, dict[str, Any]] = {}
        if not sim:
            return bindings
        for mnemonic in sim["tm"]:
            if mnemonic not in self.mission.tm:
                self.key_problem(("simulation", "tm"), mnemonic, f"simulation: unknown mnemonic '{mnemonic}'{suggest(mnemonic, self.mission.tm)}")
        all_produced = dict(self.produced)
        phase_first_step = {}
        for phase, number_ in reversed(list(self._step_numbers())):
            phase_first_step[phase] = number_
        for phase, spec in sim.items():
            if phase == "tm":
                continue
            path = ("simulation", phase)
            if phase not in self.data["phases"]:
                self.key_problem(("simulation",), phase, f"simulation: no phase '{phase}' in this procedure (phases: {', '.join(self.data['phases'])})")
                continue
            simulator = SIMULATORS.get(spec["simulator"])
            if simulator is None:
                self.problem(path + ("simulator",), f"simulation: simulator '{spec['simulator']}' is not registered{suggest(spec['simulator'], SIMULATORS)}")
                continue
            # the simulator of a phase sees the outputs of the steps of the earlier phases only
            self.produced = {k: v for k, v in all_produced.items() if self.step_index.get(k, (0,))[0] < phase_first_step.get(phase, 10**9)}
            channels = SIMULATOR_CHANNELS.get(spec["simulator"])
            if channels is not None:
                for mnemonic, channel in sim["tm"].items():
                    if channel not in channels:
                        self.problem(("simulation", "tm", mnemonic),
                                     f"simulation: {mnemonic} is mapped to '{channel}', but the simulator of phase '{phase}' "
                                     f"({spec['simulator']}) has no such channel{suggest(str(channel), channels)}; "
                                     f"its channels are {', '.join(channels)}")
            compiled: dict[str, Any] = {}
            self.current_refs = set()
            self.binding_simulator = True
            try:
                self.bind_ports(compiled, spec.get("with") or {}, simulator.inputs, simulator.required_inputs(), path, f"simulator {spec['simulator']}")
            finally:
                self.binding_simulator = False
            bindings[phase] = compiled
            self.simulation_refs[phase] = set(self.current_refs)
        return bindings

    def _step_numbers(self):
        """(phase, number) of every step, in order."""
        number_ = 0
        for phase, items in self.data["phases"].items():
            for _ in items:
                number_ += 1
                yield phase, number_
