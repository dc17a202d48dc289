"""check steps: a value compared with its limits (lt, le, gt, ge, eq, ne or between, in the
value's unit); a failed hold check stops the run, a failed warn check is flagged."""
from __future__ import annotations

from fcp.language.checks import COMPARISONS, CheckResult, compare, nonfinite_problem
from fcp.language.display import format_value
from fcp.language.expressions import ANY, BOOL
from fcp.language.procedure_model import Step
from fcp.language.steps.base import ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext
from fcp.language.typing_rules import conversion_hint
from fcp.language.units import Unit, UnitSyntaxError


class CheckKind(StepKind):
    name = "check"
    waivable = True

    def validate(self, step: Step, v: ValidationContext) -> None:
        spec, path = step.spec["check"], step.path + ("check",)
        what = f"check '{step.id}'"
        value = v.expression(spec["value"], path + ("value",), f"{what} value")
        ops = [k for k in COMPARISONS if k in spec]
        if len(ops) != 1:
            v.problem(path, f"{what}: give exactly one comparison (lt, le, gt, ge, eq, ne or between), found {', '.join(ops) or 'none'}")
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
                v.problem(path + ("unit",), f"{what}: {exc}")
        for i, limit in enumerate(limits):
            lpath = path + ((op, i) if op == "between" else (op,))
            if isinstance(limit, (int, float)) and not isinstance(limit, bool) and unit is not None:
                limit = {"value": limit, "unit": str(unit)}
            result = v.binding(limit, lpath, f"{what} limit")
            if result is None:
                continue
            step.compiled[f"limit{i}"] = result[0]
            if value and value[1].kind == "number" and result[1].kind == "number":
                vu, lu = value[1].unit, result[1].unit
                if result[1].literal and vu is not None and not vu.is_dimensionless and not value[1].literal:
                    v.problem(lpath, f"{what}: the limit is a bare number but the value is in {vu}: write {{value: ..., unit: {vu}}} or add unit: {vu} to the check")
                elif vu is not None and lu is not None and not result[1].literal and not value[1].literal and not vu.same_as(lu):
                    v.problem(lpath, f"{what}: the value is in {vu} but the limit in {lu}{conversion_hint(lu, vu, 'the limit')}")
            elif value and op in ("eq", "ne") and value[1].kind == "string" and value[1].values and result[1].kind == "string":
                if result[1].values and len(result[1].values) == 1 and result[1].values[0] not in value[1].values:
                    v.problem(lpath, f"{what}: the value is never '{result[1].values[0]}': expected one of {', '.join(value[1].values)}")
        if value and unit is not None and value[1].unit is not None and not value[1].literal and not value[1].unit.same_as(unit):
            v.problem(path + ("unit",), f"{what}: unit {unit} given, but the value is in {value[1].unit}{conversion_hint(value[1].unit, unit)}")
        step.outputs = {"passed": BOOL, "value": value[1] if value else ANY}

    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        spec = step.spec["check"]
        op = next(k for k in COMPARISONS if k in spec)
        value = ctx.evaluate(step.compiled["value"], f"check '{step.id}' value")
        limits = [ctx.evaluate(step.compiled[f"limit{i}"], f"check '{step.id}' limit") for i in range(2 if op == "between" else 1)]
        typed = step.outputs["value"]
        unit = spec.get("unit") or (str(typed.unit) if typed.unit is not None and not typed.literal else None)
        problem = nonfinite_problem(value, "value") or next(
            (p for p in (nonfinite_problem(limit, "limit") for limit in limits) if p), None)
        if problem:  # NaN compares false to everything, so `ne` would pass it: never judge one
            passed, worst, margin = False, value, None
        else:
            passed, worst, margin = compare(value, op, limits)
        check = CheckResult(id=step.id, phase=step.phase, title=step.title, severity=step.spec.get("severity", "hold"),
                            expression=spec["value"], comparison=op, limit=limits if op == "between" else limits[0],
                            unit=unit, why=step.spec.get("why"), location=step.location,
                            value=value, worst=worst, margin=margin, passed=passed, problem=problem)
        ctx.judge(step, check, record)
        ctx.step_outputs[step.id] = {"passed": passed, "value": value}

    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        if ctx.skipped(step, record):
            return
        check: CheckResult = record["check"]
        ctx.event("check", step, check.asrun_data())
        ctx.line(f"   check ({check.severity}) {check.expression} = {format_value(check.worst)}, limit "
                 f"{check.comparison} {format_value(check.limit)}: {check.status.upper()}",
                 "green" if check.status == "passed" else "yellow")
        if check.status == "waived":
            ctx.event("waiver", step, {"check": step.id, "reason": check.waiver["reason"]})
        if check.status == "failed":  # a warn check: the operator acknowledges it or stops
            answer = ctx.ask(step, "warning acknowledged", ("go", "no-go", "abort", "hold", "comment"))
            ctx.end_on(step, answer)

    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        return {}  # its check line, as every step's that made a check, comes from its record
