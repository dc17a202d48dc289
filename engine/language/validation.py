"""The validator's state and its typing of one expression, binding or port at a time: the scope
expressions are typed in (parameters, sc, tm, step outputs produced so far) and the problems it
reports at file:line:col.

The sections of a procedure are validated on top of it (fcp.language.declarations: parameters and
telemetry; fcp.language.procedure: steps, plots, outputs, simulation), and so is every step kind
(fcp.language.steps: a kind validates its step against this class, the ValidationContext of the
kinds).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from fcp.errors import Problem
from fcp.language.expressions import ANY, BOOL, STRING, Compiled, ExpressionProblem, Scope, SType, analyse, number
from fcp.language.mission import Mission
from fcp.language.procedure_model import ParamSpec, Procedure, TmNeed
from fcp.language.registry import Port
from fcp.language.typing_rules import conversion_hint, literal_stype, quoted, shape_compatible, shape_phrase, suggest
from fcp.language.units import Unit, UnitSyntaxError
from fcp.language.yaml_source import SourceMap


class Validator(Scope):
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
        self.defining: tuple[str, list[str]] | None = None  # (step id, its define names) while a define step is typed

    # -- Scope interface ------------------------------------------------------------------------------
    def param(self, name: str) -> SType:
        if name not in self.params:
            declared = self.data.get("parameters") or {}
            if name in declared:
                raise ExpressionProblem(f"parameter '{name}' is used before it is declared (defaults may only use earlier parameters)")
            raise ExpressionProblem(f"unknown parameter 'params.{name}'{suggest(name, declared)}: declare it under parameters:")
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
        raise ExpressionProblem(f"unknown spacecraft entry 'sc.{'.'.join(path)}'{suggest(path[-1], siblings)}: "
                                f"{where} has {', '.join(sorted(set(siblings))) or 'no entries'} ({self.mission.files['sc']})")

    def tm(self, name: str) -> SType:
        if self.binding_simulator:
            raise ExpressionProblem(f"tm.{name} cannot feed a simulator: the simulator makes the TM of the dry run "
                                    "(bind a parameter, a step output of an earlier phase or a literal)")
        if name not in self.tm_needs:
            declared = self.data.get("telemetry") or {}
            raise ExpressionProblem(f"unknown telemetry item 'tm.{name}'{suggest(name, declared)}: declare it under telemetry:")
        need = self.tm_needs[name]
        for step_id in need.step_refs:
            if step_id not in self.produced:
                raise ExpressionProblem(f"tm.{name} needs steps.{step_id}, which is not produced yet at this step")
        return need.stype

    def step_output(self, step: str, output: str) -> SType:
        if step not in self.produced:
            if step in self.step_index:
                number_, location = self.step_index[step]
                if number_ >= self.current_number:
                    raise ExpressionProblem(f"steps.{step}.{output} is used before step '{step}' produces it (step '{step}' is at {location}): move the step earlier")
            known = list(self.produced)
            raise ExpressionProblem(f"unknown step 'steps.{step}'{suggest(step, known)}")
        outputs = self.produced[step]
        defining = self.defining
        if defining and defining[0] == step and output not in outputs and output in defining[1]:
            raise ExpressionProblem(f"steps.{step}.{output} is defined at or below this define of step '{step}': "
                                    "a define can use the defines above it in the same step")
        if step in self.unknown_outputs:
            return ANY
        if output not in outputs:
            raise ExpressionProblem(f"step '{step}' has no output '{output}'{suggest(output, outputs)}; its outputs are {', '.join(outputs) or 'none'}")
        return outputs[output]

    def define_reference(self, name: str) -> str | None:
        defining = self.defining
        if defining and name in self.produced.get(defining[0], {}):
            return f"steps.{defining[0]}.{name}"
        return None

    # -- problems -------------------------------------------------------------------------------------
    def problem(self, path: tuple, message: str) -> None:
        self.problems.append(self.smap.problem(path, message))

    def key_problem(self, path: tuple, key: str, message: str) -> None:
        self.problems.append(self.smap.key_problem(path, key, message))

    def location(self, path: tuple) -> str:
        line, _ = self.smap.locate(path)
        return f"{self.display}:{line}"

    # -- typing ---------------------------------------------------------------------------------------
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
                                                f"array of numbers (every row of the same length), found {quoted(value['value'])}")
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
            self.problem(path, f"{what}: expected {shape_phrase(port_shape)}, found {shape_phrase(found.shape)}")

    def bind_ports(self, compiled: dict[str, Any], bindings: dict, ports: dict[str, Port], required, path: tuple,
                   what: str) -> None:
        """The inputs of an algorithm or simulator bound with: ``compiled`` gets each binding."""
        for key, value in bindings.items():
            if key not in ports:
                self.key_problem(path + ("with",), key, f"{what}: unknown input '{key}'{suggest(key, ports)}; inputs are {', '.join(ports)}")
                continue
            result = self.binding(value, path + ("with", key), f"{what} input '{key}'")
            if result:
                compiled[key] = result[0]
                port = ports[key]
                self.check_against_port(result[1], port.unit_obj, port.shape_for(result[1].shape), port.kind, path + ("with", key), f"{what} input '{key}'")
        for key in required:
            if key not in bindings:
                self.problem(path, f"{what}: missing input '{key}' ({ports[key].description}, {ports[key].shape_text()} in {ports[key].unit})")

    def event_condition(self, cond: dict, path: tuple, what: str) -> None:
        """A TM condition (a telemetry event, a verify step): one comparison, of the mnemonic's type."""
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
