"""tc steps: a command of the mission TC database, its parameters bound, range-checked and
encoded into the TC stack; released by the operator in fcp execute, which judges its verifiers."""
from __future__ import annotations

import math

import numpy as np

from fcp.errors import InvalidInput, Problem
from fcp.language.checks import CheckResult, nonfinite_problem
from fcp.language.expressions import Compiled
from fcp.language.mission import Mission
from fcp.language.procedure_model import Step
from fcp.language.steps.base import ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext
from fcp.language.typing_rules import suggest
from fcp.language.verifiers import parse_verifiers


class TcKind(StepKind):
    name = "tc"
    needs_id = False
    releases_tcs = True
    has_verifiers = True

    def generated_id(self, spec: dict) -> str:
        # named after its TC; its range checks are <TC>.<parameter>.range
        return str(spec["tc"])

    def release_label(self, step: Step, mission: Mission) -> str:
        return f"{mission.commands[step.spec['tc']].id} (step {step.id})"

    def range_checks(self, step: Step, mission: Mission) -> dict[str, str]:
        if step.spec.get("tc") not in mission.commands:
            return {}
        command = mission.commands[step.spec["tc"]]
        return {f"{step.id}.{p.name}.range": f"[{p.minimum}, {p.maximum}] {p.unit}"
                for p in command.parameters if p.minimum is not None or p.maximum is not None}

    # -- validation ---------------------------------------------------------------------------------
    def validate(self, step: Step, v: ValidationContext) -> None:
        spec, path = step.spec, step.path
        name = spec["tc"]
        command = v.mission.commands.get(name)
        if command is None:
            v.problem(path + ("tc",), f"unknown TC '{name}'{suggest(name, v.mission.commands)} (not in {v.mission.files['tc']})")
            return
        if "title" not in spec:
            step.title = f"Send {command.id} {name}: {command.description}"
        bindings = spec.get("with") or {}
        params = {p.name: p for p in command.parameters}
        for key, value in bindings.items():
            if key not in params:
                v.key_problem(path + ("with",), key, f"TC {name}: unknown parameter '{key}'{suggest(key, params)}; parameters are {', '.join(params) or 'none'}")
                continue
            p = params[key]
            result = v.binding(value, path + ("with", key), f"TC {name} parameter '{key}'")
            if not result:
                continue
            step.compiled[key] = result[0]
            kind = {"boolean": "bool", "enum": "string"}.get(p.type, "number")
            if p.shape and kind == "bool":
                kind = "number"  # an array of flags is bound as an array of 0/1
            v.check_against_port(result[1], p.unit, p.shape, kind, path + ("with", key), f"TC {name} parameter '{key}'")
            literal = result[0]
            # a literal in another unit is reported as a unit mismatch; its number is not in p.unit
            same_unit = result[1].unit is None or result[1].literal or result[1].unit.same_as(p.unit)
            if not isinstance(literal, Compiled) and p.type in ("float", "integer") and not isinstance(literal, (np.ndarray, bool)) and same_unit:
                if (p.minimum is not None and literal < p.minimum) or (p.maximum is not None and literal > p.maximum):
                    v.problem(path + ("with", key), f"TC {name} parameter '{key}': {literal} is outside its range [{p.minimum}, {p.maximum}] {p.unit}")
                if p.type == "integer" and float(literal) != int(literal):
                    v.problem(path + ("with", key), f"TC {name} parameter '{key}': expected an integer, found {literal}")
        for p in command.parameters:
            if p.name not in bindings:
                v.problem(path, f"TC {name}: missing parameter '{p.name}' ({p.description}, {p.unit})")
        step.verifiers = parse_verifiers(spec.get("verifiers"), v.mission, v.smap, path + ("verifiers",),
                                         f"step '{step.id}' ({name})", v.problems, base=command.verifiers)
        if "release" in spec:
            result = v.expression(spec["release"], path + ("release",), f"TC {name} release")
            if result:
                step.compiled["release"] = result[0]
                if result[1].kind not in ("time", "any"):
                    v.problem(path + ("release",), f"TC {name} release: expected a date, found {result[1].describe()}")
        step.outputs = {}

    # -- ground run ---------------------------------------------------------------------------------
    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        # the quantisation imports the MIL-STD-1750A encoder: imported here, where a TC is stacked,
        # so that fcp validate loads no algorithm module (tests/cli/test_startup.py)
        from fcp.language.quantise import uplinked

        command = ctx.p.mission.commands[step.spec["tc"]]
        parameters = []
        for p in command.parameters:
            value = ctx.evaluate(step.compiled[p.name], f"TC {command.name} parameter '{p.name}'")
            binding = ctx.source(step.compiled[p.name])
            if p.shape:
                value = _checked_array(step, ctx, record, command, p, value, binding)
            else:
                value = _checked_scalar(step, ctx, record, command, p, value, binding)
            parameters.append(stacked_parameter(step, command, p, value, binding))
        release = None
        if "release" in step.compiled:
            release = ctx.evaluate(step.compiled["release"], f"TC {command.name} release")
        entry = {"order": len(ctx.stack) + 1, "step": step.id, "phase": step.phase, "command": command.name,
                 "id": command.id, "description": command.description,
                 "service": {"type": command.service[0], "subtype": command.service[1]} if command.service else None,
                 "apid": command.apid,
                 "release": release, "parameters": [uplinked(p) for p in parameters], "go_no_go": step.spec.get("go_no_go")}
        if command.critical:  # only on critical commands, so that the stacks of the others keep their hash
            entry["critical"] = {"reason": command.critical_reason}
        ctx.stack.append(entry)
        ctx.step_outputs[step.id] = {}
        record.update(status="stacked", tc=entry)
        if step.verifiers:  # the report and checklists show them; fcp execute judges them
            record["verifiers"] = [v.to_json() for v in step.verifiers.values()]

    # -- execution ----------------------------------------------------------------------------------
    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        if ctx.skipped(step, record, say=False):
            return
        entry = record["tc"]
        ctx.show_tc(entry, step.verifiers.values())
        ctx.go_no_go(step)
        ctx.release(step, entry, list(step.verifiers.values()))

    # -- checklist ----------------------------------------------------------------------------------
    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        command = ctx.procedure.mission.commands[step.spec["tc"]]
        return {"tc": record.get("tc") or {"command": command.name, "id": command.id, "parameters": []},
                "critical": command.critical_reason,
                "verifiers": [v.describe() for v in step.verifiers.values()]}


def _range_check(step: Step, command, p, expression, value, worst, margin, problem: str | None = None) -> CheckResult:
    """The failed check of a TC parameter outside the range of the TC database (never waivable)."""
    return CheckResult(id=f"{step.id}.{p.name}.range", phase=step.phase,
                       title=f"TC {command.name} parameter {p.name} within its range", severity="hold",
                       expression=expression, comparison="between", limit=[p.minimum, p.maximum], unit=str(p.unit),
                       why=p.range_source or "range of the TC database", location=step.location,
                       value=value, worst=worst, margin=margin, passed=False, problem=problem)


def _checked_scalar(step: Step, ctx: GroundContext, record: dict, command, p, value, binding):
    """A scalar parameter's value, a number within its range (a failed hold check otherwise)."""
    if isinstance(value, np.ndarray) and value.shape == ():
        value = float(value)
    if p.type in ("float", "integer"):
        value = float(value)
        if not math.isfinite(value):  # a failed hold check of its own, never encoded
            ctx.judge(step, _range_check(step, command, p, binding, value, value, None, nonfinite_problem(value, "value")), record)
        low = p.minimum if p.minimum is not None else -math.inf
        high = p.maximum if p.maximum is not None else math.inf
        if not low <= value <= high:
            ctx.judge(step, _range_check(step, command, p, binding, value, value, min(value - low, high - value)), record)
    return value


def _checked_array(step: Step, ctx: GroundContext, record: dict, command, p, value, binding) -> np.ndarray:
    """An array parameter's value: shape checked, every element within the range."""
    array = np.asarray(value, dtype=float)
    if array.ndim != len(p.shape) or any(e is not None and e != f for f, e in zip(array.shape, p.shape)):
        raise InvalidInput(Problem(step.location, None, None,
                                   f"TC {command.name} parameter '{p.name}': expected shape {p.shape}, got {array.shape}"))
    if not np.all(np.isfinite(array)):  # a failed hold check of its own, never encoded
        ctx.judge(step, _range_check(step, command, p, binding, array, array, None, nonfinite_problem(array, "value")), record)
    low = p.minimum if p.minimum is not None else -math.inf
    high = p.maximum if p.maximum is not None else math.inf
    if array.size and (array.min() < low or array.max() > high):
        margins = np.minimum(array - low, high - array)
        k = int(np.argmin(margins))
        ctx.judge(step, _range_check(step, command, p, binding, array, float(array.flat[k]), float(margins.flat[k])), record)
    return array


def stacked_parameter(step: Step, command, p, value, binding) -> dict:
    """The one point where a TC parameter's engineering value (range-checked) enters the stack:
    the value shown and archived, the words sent, and the value those words carry back."""
    # imported here: fcp validate loads no algorithm (tests/cli/test_startup.py), and the encodings
    # use MIL-STD-1750A's (fcp.algorithms.mil1750a)
    from fcp.algorithms.errors import AlgorithmInputError
    from fcp.language.tc_encoding import EncodingError, encode

    where = f"TC {command.name} parameter '{p.name}'"
    if p.shape:
        return _stacked_array(step, p, value, binding, where)
    if p.type == "integer" and float(value).is_integer():
        value = int(value)  # shown and archived as an integer
    try:
        encoded = encode(int(value) if p.type == "integer" else value, p.encoding, p.values)
    except (EncodingError, AlgorithmInputError) as exc:
        raise InvalidInput(Problem(step.location, None, None, f"{where}: {exc}")) from None
    return {"name": p.name, "value": value, "unit": str(p.unit), "description": p.description,
            "binding": binding, **{k: v for k, v in encoded.items() if k != "value"},
            "value_sent": encoded["value"]}


def _stacked_array(step: Step, p, array: np.ndarray, binding, where: str) -> dict:
    from fcp.algorithms.errors import AlgorithmInputError
    from fcp.language.tc_encoding import EncodingError, encode

    flat = array.ravel()
    try:
        if p.encoding == "mil1750a32":
            from fcp.algorithms.mil1750a import encode1750_array, fvalue1750

            _, _, words = encode1750_array(flat)
            raw = [int(w) for w in words]
            hexes = [f"0x{w:08X}" for w in raw]
            sent = np.asarray(fvalue1750(flat), dtype=float).tolist()
        else:
            items = [encode(int(v) if p.type in ("integer", "boolean") else v, p.encoding, p.values) for v in flat]
            raw = [e["raw"] for e in items]
            hexes = [e["hex"] for e in items]
            sent = [e["value"] for e in items]
    except (EncodingError, AlgorithmInputError) as exc:
        raise InvalidInput(Problem(step.location, None, None, f"{where}: {exc}")) from None
    shape = array.shape
    reshape = (lambda xs: np.asarray(xs, dtype=object).reshape(shape).tolist()) if len(shape) > 1 else (lambda xs: list(xs))
    if p.type == "integer" and np.all(array == np.round(array)):
        array = array.astype(np.int64)  # shown and archived as integers
    return {"name": p.name, "value": array, "unit": str(p.unit), "description": p.description,
            "binding": binding, "encoding": p.encoding, "shape": list(shape),
            "raw": reshape(raw), "hex": reshape(hexes), "value_sent": reshape(sent)}
