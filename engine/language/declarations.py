"""The declarations of a procedure, validated and typed: its parameters (types, units, bounds,
defaults) and its telemetry needs (mnemonics, snapshots, windows, events), which the steps then
read as params.* and tm.*."""
from __future__ import annotations

import ast
from dataclasses import replace

from fcp.algorithms import timescales
from fcp.language.expressions import ANY, BOOL, STRING, ExpressionProblem, SType, number, parse
from fcp.language.params import ParameterValueError, coerce_parameter
from fcp.language.procedure_model import ParamSpec, TmNeed
from fcp.language.typing_rules import suggest
from fcp.language.units import DIMENSIONLESS, SECOND, Unit, UnitSyntaxError
from fcp.language.validation import Validator

HERTZ = Unit.known("Hz")


def declare_parameters(v: Validator) -> None:
    for name, spec in (v.data.get("parameters") or {}).items():
        path = ("parameters", name)
        kind = spec["type"]
        unit = DIMENSIONLESS
        if "unit" in spec:
            try:
                unit = Unit.parse(spec["unit"])
            except UnitSyntaxError as exc:
                v.problem(path + ("unit",), f"parameter '{name}': {exc}")
        if kind in ("number", "integer"):
            stype = number(unit, ())
        elif kind == "vector3":
            stype = number(unit, (3,))
        elif kind == "quaternion":
            stype = number(DIMENSIONLESS, (4,))
        elif kind == "matrix":
            if "shape" not in spec:
                v.key_problem(path, "type", f"parameter '{name}': a matrix parameter needs shape: [rows, columns]")
            stype = number(unit, tuple(spec.get("shape", (None, None))))
        elif kind == "boolean":
            stype = BOOL
        elif kind == "enum":
            if "values" not in spec:
                v.key_problem(path, "type", f"parameter '{name}': an enum parameter needs values: [...]")
            stype = replace(STRING, values=tuple(spec.get("values", ())))
        elif kind in ("obt", "utc"):
            stype = SType("time", SECOND, ())
        else:
            stype = STRING
        param = ParamSpec(name, kind, spec["description"], unit, stype, spec)
        low, high = spec.get("minimum"), spec.get("maximum")
        if isinstance(low, (int, float)) and isinstance(high, (int, float)) and low > high:
            v.key_problem(path, "minimum", f"parameter '{name}': minimum {low:g} is greater than maximum {high:g}, "
                                           "so no value is valid: swap them or correct one")
        if "default" in spec and "default_expr" in spec:
            v.key_problem(path, "default_expr", f"parameter '{name}': give default or default_expr, not both")
        if "default" in spec and spec["default"] is not None:
            try:
                with timescales.collect_notices():  # a date beyond the leap-second table is the run's notice
                    coerce_parameter(param, spec["default"])
            except ParameterValueError as exc:
                v.problem(path + ("default",), f"parameter '{name}': invalid default: {exc}")
        if "default_expr" in spec:
            result = v.expression(spec["default_expr"], path + ("default_expr",), f"parameter '{name}' default_expr")
            if result:
                param.default_expr = result[0]
                v.check_against_port(result[1], unit, stype.shape or (), "number" if stype.kind == "number" else stype.kind, path + ("default_expr",), f"parameter '{name}' default_expr")
        v.params[name] = param


def declare_telemetry(v: Validator) -> None:
    defs = v.mission.tm
    for name, spec in (v.data.get("telemetry") or {}).items():
        path = ("telemetry", name)
        v.current_refs = set()
        mnemonics: tuple[str, ...] | None = None
        cases = None
        switch = None
        if "mnemonic" in spec and "mnemonics" in spec:
            v.key_problem(path, "mnemonics", f"tm.{name}: give mnemonic or mnemonics, not both")
        if "mnemonics" in spec:
            mnemonics = tuple(spec["mnemonics"])
            if "snapshot" not in spec and "window" not in spec:
                v.key_problem(path, "mnemonics", f"tm.{name}: a vector of mnemonics is read as a snapshot or a window only")
        elif isinstance(spec.get("mnemonic"), str):
            mnemonics = (spec["mnemonic"],)
        elif isinstance(spec.get("mnemonic"), dict):
            sw = spec["mnemonic"]
            result = v.expression(sw["switch"], path + ("mnemonic", "switch"), f"tm.{name} switch")
            cases = sw["cases"]
            if result:
                switch, stype = result
                if stype.kind != "string" or not stype.values:
                    v.problem(path + ("mnemonic", "switch"), f"tm.{name}: switch must be an enum parameter, found {stype.describe()}")
                else:
                    missing = [c for c in stype.values if c not in cases]
                    extra = [c for c in cases if c not in stype.values]
                    if missing:
                        v.problem(path + ("mnemonic", "cases"), f"tm.{name}: no case for {', '.join(missing)} (values of {sw['switch']})")
                    for c in extra:
                        v.key_problem(path + ("mnemonic", "cases"), c, f"tm.{name}: case '{c}' is never a value of {sw['switch']} ({', '.join(stype.values)})")
        elif "event" not in spec:
            v.problem(path, f"tm.{name}: give the mnemonic (or mnemonics) to read")
        candidates = list(mnemonics or ()) + list((cases or {}).values())
        if "event" in spec:
            candidates.append(spec["event"]["mnemonic"])
        bad = False
        for m in candidates:
            if m not in defs:
                v.problem(path, f"tm.{name}: unknown mnemonic '{m}'{suggest(m, defs)} (not in {v.mission.files['tm']})")
                bad = True
        stype = ANY
        if not bad and candidates:
            first = defs[candidates[0]]
            units = {defs[m].unit for m in candidates if "event" not in spec or m != spec["event"]["mnemonic"]}
            if len(units) > 1:
                v.problem(path, f"tm.{name}: the mnemonics have different units ({', '.join(sorted(units))})")
            if "event" in spec:
                stype = SType("time", SECOND, ())
                v.event_condition(spec["event"], path + ("event",), f"tm.{name}")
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
        need.step_refs = _step_refs_of(spec)
        need.refs = set(v.current_refs)
        v.tm_needs[name] = need


def type_telemetry_expressions(v: Validator) -> None:
    """Dates, durations and rates of the needs, typed once every step output is known (their
    order of use is checked where a step reads the need)."""
    defs = v.mission.tm
    for name, need in v.tm_needs.items():
        spec, path = need.spec, ("telemetry", name)
        v.current_refs = set()
        candidates = list(need.mnemonics or ()) + list((need.cases or {}).values())
        if isinstance(spec.get("snapshot"), dict) and "before_event" in spec["snapshot"]:
            event = spec["snapshot"]["before_event"]
            if event not in v.tm_needs or "event" not in v.tm_needs[event].spec:
                events = [n for n, nd in v.tm_needs.items() if "event" in nd.spec]
                v.problem(path + ("snapshot", "before_event"),
                          f"tm.{name}: before_event must name an event telemetry need{suggest(event, events)}; events: {', '.join(events) or 'none'}")
            else:
                need.refs.add(f"tm.{event}")
        elif isinstance(spec.get("snapshot"), dict):
            result = v.expression(spec["snapshot"]["at"], path + ("snapshot", "at"), f"tm.{name} snapshot date")
            if result:
                need.expressions["at"] = result[0]
                if result[1].kind not in ("time", "any"):
                    v.problem(path + ("snapshot", "at"), f"tm.{name}: the snapshot date must be a date, found {result[1].describe()}")
        if "window" in spec:
            win = spec["window"]
            result = v.expression(win["start"], path + ("window", "start"), f"tm.{name} window start")
            if result:
                need.expressions["start"] = result[0]
                if result[1].kind not in ("time", "any"):
                    v.problem(path + ("window", "start"), f"tm.{name}: the window start must be a date (e.g. tm.<event> + duration), found {result[1].describe()}")
            result = v.binding(win["duration"], path + ("window", "duration"), f"tm.{name} window duration")
            if result:
                need.expressions["duration"] = result[0]
                v.check_against_port(result[1], SECOND, (), "number", path + ("window", "duration"), f"tm.{name} window duration")
            if "rate" in spec:
                result = v.binding(spec["rate"], path + ("rate",), f"tm.{name} rate")
                if result:
                    need.expressions["rate"] = result[0]
                    v.check_against_port(result[1], HERTZ, (), "number", path + ("rate",), f"tm.{name} rate")
            elif candidates and not all(m in defs and defs[m].rate_hz for m in candidates):
                v.problem(path, f"tm.{name}: no rate given and the TM database has no rate_hz for the mnemonic: add rate:")
        elif "rate" in spec:
            v.key_problem(path, "rate", f"tm.{name}: rate applies to a window only")
        if "event" in spec and "after" in spec["event"]:
            result = v.expression(spec["event"]["after"], path + ("event", "after"), f"tm.{name} event search start")
            if result:
                need.expressions["after"] = result[0]
        need.refs |= v.current_refs


def _step_refs_of(spec) -> set[str]:
    """Steps a need's expressions name, parsed up front: the expressions themselves are typed
    only after the steps (type_telemetry_expressions), but the steps reading the need must already
    know what it waits for."""
    refs = set()

    def walk(value):
        if isinstance(value, dict):
            for v in value.values():
                walk(v)
        elif isinstance(value, list):
            for v in value:
                walk(v)
        elif isinstance(value, str) and "steps." in value:
            try:
                tree = parse(value)
            except ExpressionProblem:
                return
            for node in ast.walk(tree):
                if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "steps":
                    refs.add(node.attr)
    walk(spec)
    return refs
