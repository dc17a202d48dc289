"""Loading and static validation of a procedure: everything ``fcp validate`` reports.

:func:`load_procedure` returns a :class:`Procedure` whose every expression has been parsed and
typed (units, shapes) against the parameters, the mission databases, the telemetry needs and the
algorithm registry, or raises :class:`InvalidInput` with *all* the problems of the file, each at
``file:line:col``.  Nothing runs here.
"""
from __future__ import annotations

import ast
import difflib
import hashlib
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from fcp.algorithms import timescales

from fcp.errors import InvalidInput, Problem
from fcp.language.expressions import (ANY, BOOL, STRING, Compiled, ExpressionProblem, Scope, SType, analyse, number, shape_text)
from fcp.language.mission import Mission, find_mission_folder, load_mission
from fcp.language.registry import ALGORITHMS, SIMULATOR_CHANNELS, SIMULATORS, Port
from fcp.language.schema_check import STEP_KINDS, only_unknown_keys, schema_problems
from fcp.language.units import DEG, DIMENSIONLESS, RAD, SECOND, Unit, UnitSyntaxError
from fcp.language.yaml_source import SourceMap, load_yaml

HERTZ = Unit.known("Hz")


@dataclass
class ParamSpec:
    name: str
    type: str
    description: str
    unit: Unit
    stype: SType
    spec: dict
    default_expr: Compiled | None = None


@dataclass
class TmNeed:
    name: str
    spec: dict
    stype: SType
    mnemonics: tuple[str, ...] | None  # fixed mnemonic(s); None when chosen by a switch
    switch: Compiled | None = None
    cases: dict[str, str] | None = None
    expressions: dict[str, Compiled] = field(default_factory=dict)
    step_refs: set[str] = field(default_factory=set)
    refs: set[str] = field(default_factory=set)


@dataclass
class Step:
    number: int
    id: str
    phase: str
    kind: str
    spec: dict
    path: tuple
    title: str
    location: str
    compiled: dict[str, Any] = field(default_factory=dict)  # binding name -> Compiled | literal
    outputs: dict[str, SType] = field(default_factory=dict)
    refs: set[str] = field(default_factory=set)  # dotted references of all its expressions
    verifiers: dict = field(default_factory=dict)  # tc steps: stage -> Verifier (tc.yaml, overridden by the step)
    follows_tc: str | None = None  # verify steps: the tc (or procedure) step before it, whose release 'within' counts from


@dataclass
class Procedure:
    path: Path
    display: str
    raw: dict
    smap: SourceMap
    sha256: str
    mission: Mission
    parameters: dict[str, ParamSpec]
    telemetry: dict[str, TmNeed]
    steps: list[Step]
    phases: list[str]
    plots: list[dict]
    plot_exprs: dict[str, dict[str, Compiled]]
    simulation: dict | None
    simulation_bindings: dict[str, dict[str, Any]]
    simulation_refs: dict[str, set[str]] = field(default_factory=dict)
    plot_refs: dict[str, set[str]] = field(default_factory=dict)
    outputs: dict[str, Compiled] = field(default_factory=dict)  # exported to a calling procedure
    output_types: dict[str, SType] = field(default_factory=dict)
    calls: dict[str, "Procedure"] = field(default_factory=dict)  # step id -> sub-procedure

    @property
    def id(self) -> str:
        return self.raw["id"]

    @property
    def version(self) -> str:
        return self.raw["version"]

    def step(self, step_id: str) -> Step:
        return next(s for s in self.steps if s.id == step_id)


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
    validator = _Validator(path, display, data, smap, mission, _calling + (path.resolve(),))
    procedure = validator.run()
    if validator.problems or problems:
        raise InvalidInput(sorted(set(validator.problems) | set(problems), key=lambda p: (p.line or 0, p.col or 0, p.message)))
    return procedure


NEEDS_EXPLICIT_ID = ("compute", "define", "check", "verify", "procedure")  # their outputs are steps.<id>.<name>


def generated_step_id(kind: str, spec: dict) -> str:
    """The id of a step written without ``id:``, from what the step is, never from its position,
    so that inserting a step leaves the ids of the others (and the waivers naming them) unchanged:
    a TC step is named after its TC (``RWA_A.set_cmd_ang_mom``; its range checks are
    ``RWA_A.set_cmd_ang_mom.<parameter>.range``), a manual step after the first words of its
    action, a wait step after its duration.  Two steps of one procedure that would get the same id
    need an explicit ``id:`` (the validator says so)."""
    if kind == "tc":
        return str(spec["tc"])
    if kind == "manual":
        words = re.findall(r"[a-z0-9]+", str(spec["manual"]).lower())
        return "manual_" + "_".join(words[:5]) if words else "manual"
    if kind == "wait":
        value = spec["wait"]
        if isinstance(value, dict):
            value = f"{value.get('value')} {value.get('unit')}"
        words = re.findall(r"[a-z0-9]+", str(value).lower())
        return "wait_" + "_".join(words[:6]) if words else "wait"
    return kind  # the kinds that need an explicit id (already reported)


def _explicit_example(step_id: str) -> str:
    return "_".join(re.findall(r"[a-z0-9]+", step_id.lower()))[:40] + "_2"


def _suggest(word: str, choices) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def literal_stype(value: Any, unit: Unit | None) -> SType:
    """Static type of a literal (number, bool, list) written in YAML."""
    if isinstance(value, bool):
        return BOOL
    if isinstance(value, str):
        return STRING
    try:
        shape = np.shape(np.array(value, dtype=float))
    except (ValueError, TypeError):
        return ANY
    if unit is None:
        return SType("number", DIMENSIONLESS, shape, literal=True)
    return SType("number", unit, shape)


def _quoted(value: Any, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


def shape_compatible(found: tuple | None, expected: tuple) -> bool:
    if found is None:
        return True
    if len(found) != len(expected):
        return False
    return all(e is None or f is None or e == f for f, e in zip(found, expected))


def _shape_phrase(shape) -> str:
    """'a scalar' or 'shape (3,)', to read well after 'expected' and 'found'."""
    return "a scalar" if shape == () else f"shape {shape_text(shape)}"


def conversion_hint(found: Unit, expected: Unit, noun: str = "the value") -> str:
    """How to fix ``noun`` in ``found`` where ``expected`` is needed ('' if the dimensions differ).

    deg <-> rad is converted in the expression (``rad(x)``, ``deg(x)``); any other unit of the right
    dimension (mN.m.s for N.m.s, min for s) is best stated in the expected unit.
    """
    if found.same_as(DEG) and expected.same_as(RAD):
        return f" (convert {noun} explicitly with rad(...))"
    if found.same_as(RAD) and expected.same_as(DEG):
        return f" (convert {noun} explicitly with deg(...))"
    factor = found.factor_to(expected)
    if factor is None:
        return ""
    return f" (1 {found} = {factor:g} {expected}: state {noun} in {expected})"


class _Validator(Scope):
    def __init__(self, path: Path, display: str, data: dict, smap: SourceMap, mission: Mission,
                 calling: tuple[Path, ...] = ()):
        self.calling = calling
        self.calls: dict[str, Procedure] = {}
        self.path = path
        self.display = display
        self.data = data
        self.smap = smap
        self.mission = mission
        self.problems: list[Problem] = []
        self.params: dict[str, ParamSpec] = {}
        self.tm_needs: dict[str, TmNeed] = {}
        self.step_index: dict[str, tuple[int, str]] = {}  # id -> (number, location)
        self.produced: dict[str, dict[str, SType]] = {}
        self.current_number = 0
        self.current_refs: set[str] = set()
        self.simulation_refs: dict[str, set[str]] = {}
        self.unknown_outputs: set[str] = set()  # steps whose outputs cannot be known (already reported)
        self.plot_refs: dict[str, set[str]] = {}
        self.binding_simulator = False  # tm.* is refused while a simulator's inputs are typed

    # -- Scope interface ------------------------------------------------------------------------------
    def param(self, name: str) -> SType:
        if name not in self.params:
            declared = self.data.get("parameters") or {}
            if name in declared:
                raise ExpressionProblem(f"parameter '{name}' is used before it is declared (defaults may only use earlier parameters)")
            raise ExpressionProblem(f"unknown parameter 'params.{name}'{_suggest(name, declared)}: declare it under parameters:")
        return self.params[name].stype

    def sc(self, path: tuple[str, ...]) -> SType | dict:
        entries = self.mission.sc_entries
        if path in entries:
            entry = entries[path]
            if isinstance(entry.value, str):
                return replace(STRING, values=(entry.value,))
            if isinstance(entry.value, bool):
                return BOOL
            return number(entry.unit, entry.shape)
        if path in self.mission.sc_groups:
            return {}
        parent = path[:-1]
        siblings = [p[-1] for p in list(entries) + list(self.mission.sc_groups) if p[:-1] == parent and p]
        where = "sc." + ".".join(parent) if parent else "sc"
        raise ExpressionProblem(f"unknown spacecraft entry 'sc.{'.'.join(path)}'{_suggest(path[-1], siblings)}: "
                                f"{where} has {', '.join(sorted(set(siblings))) or 'no entries'} ({self.mission.files['sc']})")

    def tm(self, name: str) -> SType:
        if self.binding_simulator:
            raise ExpressionProblem(f"tm.{name} cannot feed a simulator: the simulator makes the TM of the dry run "
                                    "(bind a parameter, a step output of an earlier phase or a literal)")
        if name not in self.tm_needs:
            declared = self.data.get("telemetry") or {}
            raise ExpressionProblem(f"unknown telemetry item 'tm.{name}'{_suggest(name, declared)}: declare it under telemetry:")
        need = self.tm_needs[name]
        for step_id in need.step_refs:
            if step_id not in self.produced:
                raise ExpressionProblem(f"tm.{name} needs steps.{step_id}, which is not produced yet at this step")
        return need.stype

    def step_output(self, step: str, output: str) -> SType:
        if step not in self.produced:
            if step in self.step_index:
                number, location = self.step_index[step]
                if number >= self.current_number:
                    raise ExpressionProblem(f"steps.{step}.{output} is used before step '{step}' produces it (step '{step}' is at {location}): move the step earlier")
            known = list(self.produced)
            raise ExpressionProblem(f"unknown step 'steps.{step}'{_suggest(step, known)}")
        outputs = self.produced[step]
        defining = getattr(self, "defining", None)
        if defining and defining[0] == step and output not in outputs and output in defining[1]:
            raise ExpressionProblem(f"steps.{step}.{output} is defined at or below this define of step '{step}': "
                                    "a define can use the defines above it in the same step")
        if step in self.unknown_outputs:
            return ANY
        if output not in outputs:
            raise ExpressionProblem(f"step '{step}' has no output '{output}'{_suggest(output, outputs)}; its outputs are {', '.join(outputs) or 'none'}")
        return outputs[output]

    # -- helpers ----------------------------------------------------------------------------------------
    def problem(self, path: tuple, message: str) -> None:
        self.problems.append(self.smap.problem(path, message))

    def key_problem(self, path: tuple, key: str, message: str) -> None:
        self.problems.append(self.smap.key_problem(path, key, message))

    def location(self, path: tuple) -> str:
        line, _ = self.smap.locate(path)
        return f"{self.display}:{line}"

    def expression(self, source: str, path: tuple, what: str) -> tuple[Compiled, SType] | None:
        try:
            analysis = analyse(source, self)
            compiled = Compiled(source, analysis.tree)  # parsed once; compiled when first evaluated
        except ExpressionProblem as exc:
            self.problem(path, f"{what}: {exc}")
            return None
        self.current_refs.update(analysis.refs)
        return compiled, analysis.stype

    def binding(self, value: Any, path: tuple, what: str) -> tuple[Any, SType] | None:
        """A binding: expression string, {value, unit} quantity, or bare literal."""
        if isinstance(value, str):
            return self.expression(value, path, what)
        if isinstance(value, dict):
            try:
                unit = Unit.parse(value["unit"])
            except UnitSyntaxError as exc:
                self.problem(path + ("unit",), f"{what}: {exc}")
                return None
            try:
                literal = np.array(value["value"], dtype=float) if isinstance(value["value"], list) else float(value["value"])
            except (ValueError, TypeError, OverflowError):
                self.problem(path + ("value",), f"{what}: the value of a quantity must be a number or a rectangular "
                                                f"array of numbers (every row of the same length), found {_quoted(value['value'])}")
                return None
            return literal, literal_stype(value["value"], unit)
        if isinstance(value, list):
            try:
                return np.array(value, dtype=float), literal_stype(value, None)
            except (ValueError, TypeError):
                self.problem(path, f"{what}: a list literal must be a rectangular array of numbers")
                return None
        return value, literal_stype(value, None)

    def check_against_port(self, found: SType, port_unit: Unit, port_shape: tuple, kind: str, path: tuple, what: str) -> None:
        if kind == "any" or found.kind == "any":
            return
        if kind == "bool":
            if found.kind != "bool":
                self.problem(path, f"{what}: expected a boolean, found {found.describe()}")
            return
        if kind == "string":
            if found.kind != "string":
                self.problem(path, f"{what}: expected a string, found {found.describe()}")
            return
        if kind == "utc":
            if found.kind != "time":
                self.problem(path, f"{what}: expected a UTC date (a utc parameter), found {found.describe()}")
            return
        if kind == "time":
            if found.kind != "time":
                self.problem(path, f"{what}: expected an on-board time (an obt parameter or a TM event), found {found.describe()}")
            return
        if found.kind != "number":
            self.problem(path, f"{what}: expected a number in {port_unit}, found {found.describe()}")
            return
        if found.literal and not port_unit.is_dimensionless:
            self.problem(path, f"{what}: a bare number for an input in {port_unit}: write {{value: ..., unit: {port_unit}}} (or q(x, '{port_unit}') in an expression) so the unit is stated")
        elif found.unit is not None and not found.literal and not found.unit.same_as(port_unit):
            self.problem(path, f"{what}: unit mismatch: expected {port_unit}, found {found.unit}{conversion_hint(found.unit, port_unit)}")
        if not shape_compatible(found.shape, port_shape):
            self.problem(path, f"{what}: expected {_shape_phrase(port_shape)}, found {_shape_phrase(found.shape)}")

    # -- sections -------------------------------------------------------------------------------------
    def run(self) -> Procedure:
        self.header()
        self.parameters()
        self.telemetry()
        steps = self.steps()
        self.telemetry_expressions()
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

    def parameters(self) -> None:
        for name, spec in (self.data.get("parameters") or {}).items():
            path = ("parameters", name)
            kind = spec["type"]
            unit = DIMENSIONLESS
            if "unit" in spec:
                try:
                    unit = Unit.parse(spec["unit"])
                except UnitSyntaxError as exc:
                    self.problem(path + ("unit",), f"parameter '{name}': {exc}")
            if kind in ("number", "integer"):
                stype = number(unit, ())
            elif kind == "vector3":
                stype = number(unit, (3,))
            elif kind == "quaternion":
                stype = number(DIMENSIONLESS, (4,))
            elif kind == "matrix":
                if "shape" not in spec:
                    self.key_problem(path, "type", f"parameter '{name}': a matrix parameter needs shape: [rows, columns]")
                stype = number(unit, tuple(spec.get("shape", (None, None))))
            elif kind == "boolean":
                stype = BOOL
            elif kind == "enum":
                if "values" not in spec:
                    self.key_problem(path, "type", f"parameter '{name}': an enum parameter needs values: [...]")
                stype = replace(STRING, values=tuple(spec.get("values", ())))
            elif kind in ("obt", "utc"):
                stype = SType("time", SECOND, ())
            else:
                stype = STRING
            param = ParamSpec(name, kind, spec["description"], unit, stype, spec)
            low, high = spec.get("minimum"), spec.get("maximum")
            if isinstance(low, (int, float)) and isinstance(high, (int, float)) and low > high:
                self.key_problem(path, "minimum", f"parameter '{name}': minimum {low:g} is greater than maximum {high:g}, "
                                                  "so no value is valid: swap them or correct one")
            if "default" in spec and "default_expr" in spec:
                self.key_problem(path, "default_expr", f"parameter '{name}': give default or default_expr, not both")
            if "default" in spec and spec["default"] is not None:
                from fcp.language.params import ParameterValueError, coerce_parameter

                try:
                    with timescales.collect_notices():  # a date beyond the leap-second table is the run's notice
                        coerce_parameter(param, spec["default"])
                except ParameterValueError as exc:
                    self.problem(path + ("default",), f"parameter '{name}': invalid default: {exc}")
            if "default_expr" in spec:
                result = self.expression(spec["default_expr"], path + ("default_expr",), f"parameter '{name}' default_expr")
                if result:
                    param.default_expr = result[0]
                    self.check_against_port(result[1], unit, stype.shape or (), "number" if stype.kind == "number" else stype.kind, path + ("default_expr",), f"parameter '{name}' default_expr")
            self.params[name] = param

    def telemetry(self) -> None:
        defs = self.mission.tm
        for name, spec in (self.data.get("telemetry") or {}).items():
            path = ("telemetry", name)
            self.current_refs = set()
            mnemonics: tuple[str, ...] | None = None
            cases = None
            switch = None
            if "mnemonic" in spec and "mnemonics" in spec:
                self.key_problem(path, "mnemonics", f"tm.{name}: give mnemonic or mnemonics, not both")
            if "mnemonics" in spec:
                mnemonics = tuple(spec["mnemonics"])
                if "snapshot" not in spec and "window" not in spec:
                    self.key_problem(path, "mnemonics", f"tm.{name}: a vector of mnemonics is read as a snapshot or a window only")
            elif isinstance(spec.get("mnemonic"), str):
                mnemonics = (spec["mnemonic"],)
            elif isinstance(spec.get("mnemonic"), dict):
                sw = spec["mnemonic"]
                result = self.expression(sw["switch"], path + ("mnemonic", "switch"), f"tm.{name} switch")
                cases = sw["cases"]
                if result:
                    switch, stype = result
                    if stype.kind != "string" or not stype.values:
                        self.problem(path + ("mnemonic", "switch"), f"tm.{name}: switch must be an enum parameter, found {stype.describe()}")
                    else:
                        missing = [v for v in stype.values if v not in cases]
                        extra = [c for c in cases if c not in stype.values]
                        if missing:
                            self.problem(path + ("mnemonic", "cases"), f"tm.{name}: no case for {', '.join(missing)} (values of {sw['switch']})")
                        for c in extra:
                            self.key_problem(path + ("mnemonic", "cases"), c, f"tm.{name}: case '{c}' is never a value of {sw['switch']} ({', '.join(stype.values)})")
            elif "event" not in spec:
                self.problem(path, f"tm.{name}: give the mnemonic (or mnemonics) to read")
            candidates = list(mnemonics or ()) + list((cases or {}).values())
            if "event" in spec:
                candidates.append(spec["event"]["mnemonic"])
            bad = False
            for m in candidates:
                if m not in defs:
                    self.problem(path, f"tm.{name}: unknown mnemonic '{m}'{_suggest(m, defs)} (not in {self.mission.files['tm']})")
                    bad = True
            stype = ANY
            if not bad and candidates:
                first = defs[candidates[0]]
                units = {defs[m].unit for m in candidates if "event" not in spec or m != spec["event"]["mnemonic"]}
                if len(units) > 1:
                    self.problem(path, f"tm.{name}: the mnemonics have different units ({', '.join(sorted(units))})")
                if "event" in spec:
                    stype = SType("time", SECOND, ())
                    self.event_condition(spec["event"], path + ("event",), f"tm.{name}")
                else:
                    if first.type in ("enum", "string"):
                        stype = replace(STRING, values=first.values)
                    elif first.type == "boolean":
                        stype = BOOL
                    else:
                        unit = Unit.parse(first.unit)
                        if "window" in spec:
                            # a window of several mnemonics (a packet's fields): one column each
                            stype = number(unit, (None, len(mnemonics)) if mnemonics and len(mnemonics) > 1 else (None,))
                        else:
                            stype = number(unit, (len(mnemonics),) if mnemonics and len(mnemonics) > 1 else ())
            need = TmNeed(name, spec, stype, mnemonics, switch, cases)
            need.step_refs = self._step_refs_of(spec)
            need.refs = set(self.current_refs)
            self.tm_needs[name] = need

    def telemetry_expressions(self) -> None:
        """Dates, durations and rates of the needs, typed once every step output is known (their
        order of use is checked where a step reads the need)."""
        defs = self.mission.tm
        for name, need in self.tm_needs.items():
            spec, path = need.spec, ("telemetry", name)
            self.current_refs = set()
            candidates = list(need.mnemonics or ()) + list((need.cases or {}).values())
            if isinstance(spec.get("snapshot"), dict) and "before_event" in spec["snapshot"]:
                event = spec["snapshot"]["before_event"]
                if event not in self.tm_needs or "event" not in self.tm_needs[event].spec:
                    events = [n for n, nd in self.tm_needs.items() if "event" in nd.spec]
                    self.problem(path + ("snapshot", "before_event"),
                                 f"tm.{name}: before_event must name an event telemetry need{_suggest(event, events)}; events: {', '.join(events) or 'none'}")
                else:
                    need.refs.add(f"tm.{event}")
            elif isinstance(spec.get("snapshot"), dict):
                result = self.expression(spec["snapshot"]["at"], path + ("snapshot", "at"), f"tm.{name} snapshot date")
                if result:
                    need.expressions["at"] = result[0]
                    if result[1].kind not in ("time", "any"):
                        self.problem(path + ("snapshot", "at"), f"tm.{name}: the snapshot date must be a date, found {result[1].describe()}")
            if "window" in spec:
                win = spec["window"]
                result = self.expression(win["start"], path + ("window", "start"), f"tm.{name} window start")
                if result:
                    need.expressions["start"] = result[0]
                    if result[1].kind not in ("time", "any"):
                        self.problem(path + ("window", "start"), f"tm.{name}: the window start must be a date (e.g. tm.<event> + duration), found {result[1].describe()}")
                result = self.binding(win["duration"], path + ("window", "duration"), f"tm.{name} window duration")
                if result:
                    need.expressions["duration"] = result[0]
                    self.check_against_port(result[1], SECOND, (), "number", path + ("window", "duration"), f"tm.{name} window duration")
                if "rate" in spec:
                    result = self.binding(spec["rate"], path + ("rate",), f"tm.{name} rate")
                    if result:
                        need.expressions["rate"] = result[0]
                        self.check_against_port(result[1], HERTZ, (), "number", path + ("rate",), f"tm.{name} rate")
                elif candidates and not all(m in defs and defs[m].rate_hz for m in candidates):
                    self.problem(path, f"tm.{name}: no rate given and the TM database has no rate_hz for the mnemonic: add rate:")
            elif "rate" in spec:
                self.key_problem(path, "rate", f"tm.{name}: rate applies to a window only")
            if "event" in spec and "after" in spec["event"]:
                result = self.expression(spec["event"]["after"], path + ("event", "after"), f"tm.{name} event search start")
                if result:
                    need.expressions["after"] = result[0]
            need.refs |= self.current_refs

    def _step_refs_of(self, spec) -> set[str]:
        """Steps a need's expressions name, parsed up front: the expressions themselves are typed
        only after the steps (telemetry_expressions), but the steps reading the need must already
        know what it waits for."""
        refs = set()
        from fcp.language.expressions import parse as parse_expr

        def walk(value):
            if isinstance(value, dict):
                for v in value.values():
                    walk(v)
            elif isinstance(value, list):
                for v in value:
                    walk(v)
            elif isinstance(value, str) and "steps." in value:
                try:
                    tree = parse_expr(value)
                except ExpressionProblem:
                    return
                for node in ast.walk(tree):
                    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "steps":
                        refs.add(node.attr)
        walk(spec)
        return refs

    def event_condition(self, cond: dict, path: tuple, what: str) -> None:
        ops = [k for k in ("eq", "ne", "lt", "le", "gt", "ge") if k in cond]
        if len(ops) != 1:
            self.problem(path, f"{what}: give exactly one condition (eq, ne, lt, le, gt or ge), found {len(ops)}")
            return
        mnemonic = cond.get("mnemonic") or cond.get("tm")
        definition = self.mission.tm.get(mnemonic)
        if definition is None:
            return
        value = cond[ops[0]]
        if definition.type == "enum":
            if ops[0] not in ("eq", "ne"):
                self.key_problem(path, ops[0], f"{what}: {mnemonic} is an enum: compare with eq or ne")
            elif str(value) not in definition.values:
                self.problem(path + (ops[0],), f"{what}: {mnemonic} is never '{value}': expected one of {', '.join(definition.values)}")
        elif definition.type in ("float", "integer") and (isinstance(value, bool) or not isinstance(value, (int, float))):
            self.problem(path + (ops[0],), f"{what}: {mnemonic} is a number in {definition.unit}, found {value!r}")

    def steps(self) -> list[Step]:
        steps: list[Step] = []
        number_ = 0
        # first pass: ids and their positions, to tell "used before produced" from "unknown"
        ids: dict[tuple, str] = {}  # path -> id (duplicates left out)
        where_id: dict[str, str] = {}  # id -> file:line:col of its step
        for phase, items in self.data["phases"].items():
            for index, spec in enumerate(items):
                number_ += 1
                path = ("phases", phase, index)
                kind = next(k for k in STEP_KINDS if k in spec)
                step_id = spec.get("id")
                if step_id is None:
                    if kind in NEEDS_EXPLICIT_ID:
                        self.key_problem(path, kind, f"a {kind} step needs an id (its outputs and results are named by it)")
                    step_id = generated_step_id(kind, spec)
                here = self.smap.key_problem(path, "id", "") if "id" in spec else self.smap.problem(path, "")
                if step_id in where_id:
                    if "id" in spec:
                        message = f"duplicate step id '{step_id}': also the id of the step at {where_id[step_id]}; step ids must be unique"
                    else:
                        message = (f"duplicate step id '{step_id}' (the id a {kind} step without id: gets): also the id of the "
                                   f"step at {where_id[step_id]}; give this step an explicit id: (e.g. id: {_explicit_example(step_id)})")
                    self.problems.append(replace(here, message=message))
                    continue
                where_id[step_id] = str(here).removesuffix(': ')
                ids[path] = step_id
                self.step_index[step_id] = (number_, self.location(path))
        number_ = 0
        last_tc: str | None = None  # the tc step a verify follows: its 'within' counts from that release
        for phase, items in self.data["phases"].items():
            for index, spec in enumerate(items):
                number_ += 1
                self.current_number = number_
                path = ("phases", phase, index)
                kind = next(k for k in STEP_KINDS if k in spec)
                if path not in ids:
                    continue
                step_id = ids[path]
                title = spec.get("title") or (spec.get("manual") if kind == "manual" else f"{kind} {spec.get(kind) if isinstance(spec.get(kind), str) else step_id}")
                step = Step(number_, step_id, phase, kind, spec, path, title, self.location(path))
                self.current_refs = set()
                if "contingency" in spec and spec["contingency"] not in self.contingency_ids():
                    crps = self.contingency_ids()
                    self.problem(path + ("contingency",), f"step '{step_id}': contingency '{spec['contingency']}' is not declared"
                                 f"{_suggest(str(spec['contingency']), crps)}; declared: {', '.join(crps) or 'none'} "
                                 "(declare it under contingencies: with id, title and when, its trigger)")
                if "when" in spec:
                    result = self.expression(spec["when"], path + ("when",), f"step '{step_id}' when")
                    if result:
                        step.compiled["when"] = result[0]
                        if result[1].kind not in ("bool", "any"):
                            self.problem(path + ("when",), f"step '{step_id}' when: expected a condition, found {result[1].describe()}")
                step.follows_tc = last_tc
                if "verifiers" in spec and kind != "tc":
                    self.key_problem(path, "verifiers", f"step '{step_id}': verifiers belong to a tc step (they are "
                                                        "judged from the release of its TC); a {kind} step has none".replace("{kind}", kind))
                getattr(self, "step_" + kind)(step)
                if kind in ("tc", "procedure"):
                    last_tc = step_id
                step.refs = set(self.current_refs)
                self.produced[step_id] = step.outputs
                steps.append(step)
        return steps

    def step_compute(self, step: Step) -> None:
        spec, path = step.spec, step.path
        name = spec["compute"]
        algorithm = ALGORITHMS.get(name)
        if algorithm is None:
            self.problem(path + ("compute",), f"step '{step.id}': algorithm '{name}' is not registered{_suggest(name, ALGORITHMS)}; see 'fcp algorithms'")
            self.unknown_outputs.add(step.id)
            return
        bindings = spec.get("with") or {}
        self.bind_ports(step, bindings, algorithm.inputs, algorithm.required_inputs(), path, f"step '{step.id}' ({name})")
        step.outputs = {out: _port_stype(port) for out, port in algorithm.outputs.items()}

    def bind_ports(self, step, bindings, ports: dict[str, Port], required, path, what) -> None:
        for key, value in bindings.items():
            if key not in ports:
                self.key_problem(path + ("with",), key, f"{what}: unknown input '{key}'{_suggest(key, ports)}; inputs are {', '.join(ports)}")
                continue
            result = self.binding(value, path + ("with", key), f"{what} input '{key}'")
            if result:
                step.compiled[key] = result[0]
                port = ports[key]
                self.check_against_port(result[1], port.unit_obj, port.shape_for(result[1].shape), port.kind, path + ("with", key), f"{what} input '{key}'")
        for key in required:
            if key not in bindings:
                self.problem(path, f"{what}: missing input '{key}' ({ports[key].description}, {ports[key].shape_text()} in {ports[key].unit})")

    def step_define(self, step: Step) -> None:
        # a define can use the defines above it in the same step (steps.<id>.<name>): the step's
        # outputs are visible while they are typed, one by one
        self.produced[step.id] = step.outputs
        self.defining = (step.id, list(step.spec["define"]))
        for name, source in step.spec["define"].items():
            result = self.expression(source, step.path + ("define", name), f"step '{step.id}' define '{name}'")
            if result:
                step.compiled[name] = result[0]
                step.outputs[name] = result[1]
            else:
                step.outputs[name] = ANY
        self.defining = None

    def define_reference(self, name: str) -> str | None:
        defining = getattr(self, "defining", None)
        if defining and name in self.produced.get(defining[0], {}):
            return f"steps.{defining[0]}.{name}"
        return None

    def step_check(self, step: Step) -> None:
        spec, path = step.spec["check"], step.path + ("check",)
        what = f"check '{step.id}'"
        value = self.expression(spec["value"], path + ("value",), f"{what} value")
        ops = [k for k in ("lt", "le", "gt", "ge", "eq", "ne", "between") if k in spec]
        if len(ops) != 1:
            self.problem(path, f"{what}: give exactly one comparison (lt, le, gt, ge, eq, ne or between), found {', '.join(ops) or 'none'}")
            return
        op = ops[0]
        if value:
            step.compiled["value"] = value[0]
        limits = spec[op] if op == "between" else [spec[op]]
        unit = None
        if "unit" in spec:
            try:
                unit = Unit.parse(spec["unit"])
            except UnitSyntaxError as exc:
                self.problem(path + ("unit",), f"{what}: {exc}")
        for i, limit in enumerate(limits):
            lpath = path + ((op, i) if op == "between" else (op,))
            if isinstance(limit, (int, float)) and not isinstance(limit, bool) and unit is not None:
                limit = {"value": limit, "unit": str(unit)}
            result = self.binding(limit, lpath, f"{what} limit")
            if result is None:
                continue
            step.compiled[f"limit{i}"] = result[0]
            if value and value[1].kind == "number" and result[1].kind == "number":
                vu, lu = value[1].unit, result[1].unit
                if result[1].literal and vu is not None and not vu.is_dimensionless and not value[1].literal:
                    self.problem(lpath, f"{what}: the limit is a bare number but the value is in {vu}: write {{value: ..., unit: {vu}}} or add unit: {vu} to the check")
                elif vu is not None and lu is not None and not result[1].literal and not value[1].literal and not vu.same_as(lu):
                    self.problem(lpath, f"{what}: the value is in {vu} but the limit in {lu}{conversion_hint(lu, vu, 'the limit')}")
            elif value and op in ("eq", "ne") and value[1].kind == "string" and value[1].values and result[1].kind == "string":
                if result[1].values and len(result[1].values) == 1 and result[1].values[0] not in value[1].values:
                    self.problem(lpath, f"{what}: the value is never '{result[1].values[0]}': expected one of {', '.join(value[1].values)}")
        if value and unit is not None and value[1].unit is not None and not value[1].literal and not value[1].unit.same_as(unit):
            self.problem(path + ("unit",), f"{what}: unit {unit} given, but the value is in {value[1].unit}{conversion_hint(value[1].unit, unit)}")
        step.outputs = {"passed": BOOL, "value": value[1] if value else ANY}

    def step_tc(self, step: Step) -> None:
        spec, path = step.spec, step.path
        name = spec["tc"]
        command = self.mission.commands.get(name)
        if command is None:
            self.problem(path + ("tc",), f"unknown TC '{name}'{_suggest(name, self.mission.commands)} (not in {self.mission.files['tc']})")
            return
        if "title" not in spec:
            step.title = f"Send {command.id} {name}: {command.description}"
        bindings = spec.get("with") or {}
        params = {p.name: p for p in command.parameters}
        for key, value in bindings.items():
            if key not in params:
                self.key_problem(path + ("with",), key, f"TC {name}: unknown parameter '{key}'{_suggest(key, params)}; parameters are {', '.join(params) or 'none'}")
                continue
            p = params[key]
            result = self.binding(value, path + ("with", key), f"TC {name} parameter '{key}'")
            if not result:
                continue
            step.compiled[key] = result[0]
            kind = {"boolean": "bool", "enum": "string"}.get(p.type, "number")
            if p.shape and kind == "bool":
                kind = "number"  # an array of flags is bound as an array of 0/1
            self.check_against_port(result[1], p.unit, p.shape, kind, path + ("with", key), f"TC {name} parameter '{key}'")
            literal = result[0]
            # a literal in another unit is reported as a unit mismatch; its number is not in p.unit
            same_unit = result[1].unit is None or result[1].literal or result[1].unit.same_as(p.unit)
            if not isinstance(literal, Compiled) and p.type in ("float", "integer") and not isinstance(literal, (np.ndarray, bool)) and same_unit:
                if (p.minimum is not None and literal < p.minimum) or (p.maximum is not None and literal > p.maximum):
                    self.problem(path + ("with", key), f"TC {name} parameter '{key}': {literal} is outside its range [{p.minimum}, {p.maximum}] {p.unit}")
                if p.type == "integer" and float(literal) != int(literal):
                    self.problem(path + ("with", key), f"TC {name} parameter '{key}': expected an integer, found {literal}")
        for p in command.parameters:
            if p.name not in bindings:
                self.problem(path, f"TC {name}: missing parameter '{p.name}' ({p.description}, {p.unit})")
        from fcp.language.verifiers import parse_verifiers

        step.verifiers = parse_verifiers(spec.get("verifiers"), self.mission, self.smap, path + ("verifiers",),
                                         f"step '{step.id}' ({name})", self.problems, base=command.verifiers)
        if "release" in spec:
            result = self.expression(spec["release"], path + ("release",), f"TC {name} release")
            if result:
                step.compiled["release"] = result[0]
                if result[1].kind not in ("time", "any"):
                    self.problem(path + ("release",), f"TC {name} release: expected a date, found {result[1].describe()}")
        step.outputs = {}

    def step_manual(self, step: Step) -> None:
        step.outputs = {}

    def step_verify(self, step: Step) -> None:
        spec, path = step.spec["verify"], step.path + ("verify",)
        what = f"verify '{step.id}'"
        mnemonic = spec["tm"]
        if mnemonic not in self.mission.tm:
            self.problem(path + ("tm",), f"{what}: unknown mnemonic '{mnemonic}'{_suggest(mnemonic, self.mission.tm)} (not in {self.mission.files['tm']})")
        else:
            self.event_condition(spec, path, what)
        if "within" in spec and "after" not in spec and step.follows_tc is None:
            self.key_problem(path, "within", f"{what}: 'within' counts from the release of the TC the step follows, "
                             "and no TC comes before this step: give after: (the date it counts from)")
        if "within" in spec:
            result = self.binding(spec["within"], path + ("within",), f"{what} within")
            if result:
                step.compiled["within"] = result[0]
                self.check_against_port(result[1], SECOND, (), "number", path + ("within",), f"{what} within")
        if "after" in spec:
            result = self.expression(spec["after"], path + ("after",), f"{what} after")
            if result:
                step.compiled["after"] = result[0]
                if result[1].kind not in ("time", "any"):
                    self.problem(path + ("after",), f"{what} after: expected a date, found {result[1].describe()}")
        step.outputs = {"time": SType("time", SECOND, ()), "passed": BOOL}

    def step_wait(self, step: Step) -> None:
        result = self.binding(step.spec["wait"], step.path + ("wait",), f"wait step '{step.id}'")
        if result:
            step.compiled["wait"] = result[0]
            self.check_against_port(result[1], SECOND, (), "number", step.path + ("wait",), f"wait step '{step.id}'")
            literal = result[0]
            if isinstance(literal, (int, float, np.ndarray)) and not isinstance(literal, bool) and np.ndim(literal) == 0 \
                    and float(literal) < 0:
                self.problem(step.path + ("wait",), f"wait step '{step.id}': a wait of {float(literal):g} s is negative: "
                                                    "give the duration to wait, >= 0 s")
        step.outputs = {}

    def step_procedure(self, step: Step) -> None:
        spec, path = step.spec, step.path
        self.unknown_outputs.add(step.id)  # until the sub-procedure is loaded and typed
        name = spec["procedure"]
        target = self.mission.folder / f"{name}.yaml"
        if not target.is_file():
            known = sorted(p.stem for p in self.mission.folder.glob("FCP-*.yaml"))
            self.problem(path + ("procedure",), f"step '{step.id}': no procedure {name} in {self.mission.folder}{_suggest(name, known)}")
            return
        if target.resolve() in self.calling:
            chain = " -> ".join(p.stem for p in self.calling + (target.resolve(),))
            self.problem(path + ("procedure",), f"step '{step.id}': {name} calls itself ({chain}): remove the cycle")
            return
        try:
            child = load_procedure(target, self.calling)
        except InvalidInput as exc:
            self.problem(path + ("procedure",), f"step '{step.id}': sub-procedure {name} is invalid (run fcp validate {target}): {exc.problems[0]}")
            return
        if child.mission.name != self.mission.name:
            self.problem(path + ("procedure",), f"step '{step.id}': {name} is a {child.mission.name} procedure, this one is {self.mission.name}")
            return
        self.calls[step.id] = child
        bindings = spec.get("with") or {}
        for key, value in bindings.items():
            if key not in child.parameters:
                self.key_problem(path + ("with",), key, f"step '{step.id}' ({name}): unknown parameter '{key}'{_suggest(key, child.parameters)}; parameters are {', '.join(child.parameters) or 'none'}")
                continue
            param = child.parameters[key]
            result = self.binding(value, path + ("with", key), f"step '{step.id}' ({name}) parameter '{key}'")
            if result:
                step.compiled[key] = result[0]
                kind = "number" if param.stype.kind == "number" else param.stype.kind
                self.check_against_port(result[1], param.unit, param.stype.shape or (), kind, path + ("with", key), f"step '{step.id}' ({name}) parameter '{key}'")
        for key, param in child.parameters.items():
            if key not in bindings and param.spec.get("default") is None and param.default_expr is None:
                self.problem(path, f"step '{step.id}' ({name}): missing parameter '{key}' ({param.description.strip()})")
        step.outputs = dict(child.output_types)
        self.unknown_outputs.discard(step.id)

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
                self.key_problem(("simulation", "tm"), mnemonic, f"simulation: unknown mnemonic '{mnemonic}'{_suggest(mnemonic, self.mission.tm)}")
        all_produced = dict(self.produced)
        phase_first_step = {}
        for step in reversed(list(self._steps_cache())):
            phase_first_step[step[0]] = step[1]
        for phase, spec in sim.items():
            if phase == "tm":
                continue
            path = ("simulation", phase)
            if phase not in self.data["phases"]:
                self.key_problem(("simulation",), phase, f"simulation: no phase '{phase}' in this procedure (phases: {', '.join(self.data['phases'])})")
                continue
            simulator = SIMULATORS.get(spec["simulator"])
            if simulator is None:
                self.problem(path + ("simulator",), f"simulation: simulator '{spec['simulator']}' is not registered{_suggest(spec['simulator'], SIMULATORS)}")
                continue
            # the simulator of a phase sees the outputs of the steps of the earlier phases only
            self.produced = {k: v for k, v in all_produced.items() if self.step_index.get(k, (0,))[0] < phase_first_step.get(phase, 10**9)}
            channels = SIMULATOR_CHANNELS.get(spec["simulator"])
            if channels is not None:
                for mnemonic, channel in sim["tm"].items():
                    if channel not in channels:
                        self.problem(("simulation", "tm", mnemonic),
                                     f"simulation: {mnemonic} is mapped to '{channel}', but the simulator of phase '{phase}' "
                                     f"({spec['simulator']}) has no such channel{_suggest(str(channel), channels)}; "
                                     f"its channels are {', '.join(channels)}")
            holder = Step(0, f"simulation.{phase}", phase, "simulation", spec, path, "", self.location(path))
            self.current_refs = set()
            self.binding_simulator = True
            try:
                self.bind_ports(holder, spec.get("with") or {}, simulator.inputs, simulator.required_inputs(), path, f"simulator {spec['simulator']}")
            finally:
                self.binding_simulator = False
            bindings[phase] = holder.compiled
            self.simulation_refs[phase] = set(self.current_refs)
        return bindings

    def _steps_cache(self):
        number_ = 0
        for phase, items in self.data["phases"].items():
            for _ in items:
                number_ += 1
                yield phase, number_


def _port_stype(port: Port) -> SType:
    if port.kind == "time":
        return SType("time", SECOND, ())
    if port.kind == "bool":
        return BOOL
    if port.kind == "string":
        return STRING
    if port.kind == "any":
        return ANY
    return number(port.unit_obj, port.shape)
