"""verify steps: a TM condition expected during execution, within a window counted from a date
(after:) or from the release of the TC the step follows; a check like a check step's."""
from __future__ import annotations

from typing import Callable

from fcp.errors import TelemetryError
from fcp.language.checks import CONDITIONS, OPS, CheckResult
from fcp.language.display import format_value
from fcp.language.expressions import BOOL, SType
from fcp.language.procedure_model import Step
from fcp.language.steps.base import (ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext,
                                     static_duration)
from fcp.language.timebase import TimePoint
from fcp.language.typing_rules import suggest
from fcp.language.units import SECOND

_SYMBOLS = {"eq": "=", "ne": "!=", "lt": "<", "le": "<=", "gt": ">", "ge": ">="}  # as the checklist writes them


class VerifyKind(StepKind):
    name = "verify"
    waivable = True
    check_event = "verify"

    def validate(self, step: Step, v: ValidationContext) -> None:
        spec, path = step.spec["verify"], step.path + ("verify",)
        what = f"verify '{step.id}'"
        mnemonic = spec["tm"]
        if mnemonic not in v.mission.tm:
            v.problem(path + ("tm",), f"{what}: unknown mnemonic '{mnemonic}'{suggest(mnemonic, v.mission.tm)} (not in {v.mission.files['tm']})")
        else:
            v.event_condition(spec, path, what)
        if "within" in spec and "after" not in spec and step.follows_tc is None:
            v.key_problem(path, "within", f"{what}: 'within' counts from the release of the TC the step follows, "
                          "and no TC comes before this step: give after: (the date it counts from)")
        if "within" in spec:
            result = v.binding(spec["within"], path + ("within",), f"{what} within")
            if result:
                step.compiled["within"] = result[0]
                v.check_against_port(result[1], SECOND, (), "number", path + ("within",), f"{what} within")
        if "after" in spec:
            result = v.expression(spec["after"], path + ("after",), f"{what} after")
            if result:
                step.compiled["after"] = result[0]
                if result[1].kind not in ("time", "any"):
                    v.problem(path + ("after",), f"{what} after: expected a date, found {result[1].describe()}")
        step.outputs = {"time": SType("time", SECOND, ()), "passed": BOOL}

    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        spec = step.spec["verify"]
        op = next(k for k in CONDITIONS if k in spec)
        test_fn, symbol = OPS[op]
        limit = spec[op]
        within = float(ctx.evaluate(step.compiled["within"], f"verify '{step.id}' within")) if "within" in step.compiled else None
        after = ctx.evaluate(step.compiled["after"], f"verify '{step.id}' after") if "after" in step.compiled else None
        condition = f"{spec['tm']} {symbol} {limit}"
        tm = ctx.telemetry(ctx.current_phase)  # a clear message when the phase has no TM
        # 'within' counts from 'after' or from the release of the TC the step follows (never from
        # the first sample of a TM file); the condition is looked for from that moment on
        reference = after if after is not None else ctx.release_of(step.follows_tc, step) if within is not None else None
        counted_from = f"release of step {step.follows_tc}" if reference is not None and after is None else None

        def judged(passed: bool, elapsed=None, seen: dict | None = None) -> CheckResult:
            return CheckResult(id=step.id, phase=step.phase, title=step.title, severity=step.spec.get("severity", "hold"),
                               expression=condition, comparison="within", limit=within, unit="s",
                               why=step.spec.get("why"), location=step.location, reference=reference,
                               counted_from=counted_from, value=elapsed, worst=elapsed,
                               margin=None if within is None or elapsed is None else within - elapsed,
                               passed=passed, seen=seen)

        try:
            sample = tm.event(spec["tm"], lambda v: test_fn(v, limit), f"verify '{step.id}': {condition}",
                              after if after is not None else reference)
        except TelemetryError as exc:
            if "never seen" not in str(exc):
                raise
            ctx.judge(step, judged(False), record)
            ctx.step_outputs[step.id] = {"passed": False, "time": None}
            return
        elapsed = sample.time - reference if reference is not None else None
        passed = within is None or elapsed <= within
        ctx.judge(step, judged(passed, elapsed, sample.provenance()), record)
        ctx.step_outputs[step.id] = {"passed": passed, "time": sample.time}

    def still_pending(self, check: CheckResult | None, tm_head: Callable[[], TimePoint | None]) -> bool:
        """Its condition was not seen, and the live TM has not reached the end of its window."""
        if not check or check.passed or check.value is not None or check.limit is None:
            return False
        reference = check.reference
        head = tm_head()
        return isinstance(reference, TimePoint) and (head is None or head.seconds < reference.seconds + float(check.limit))

    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        if ctx.skipped(step, record):
            return
        check: CheckResult = record["check"]
        ctx.advance((check.seen or {}).get("time", {}).get("seconds"))
        ctx.event("verify", step, check.asrun_data())
        ctx.line(f"   verify {check.expression} within {format_value(check.limit)} s "
                 f"({check.counted_from or 'after its date'}): {check.status.upper()}"
                 + (f" after {check.value:g} s" if isinstance(check.value, float) else ""),
                 "green" if check.status == "passed" else "yellow")
        if check.status == "waived":
            ctx.event("waiver", step, {"check": step.id, "reason": check.waiver["reason"]})

    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        v = step.spec["verify"]
        op = next(k for k in CONDITIONS if k in v)
        expect = f"{v['tm']} {_SYMBOLS[op]} {v[op]}"
        check = CheckResult.from_json(record["check"]) if "check" in record else None
        # the window is kept on the checklist of a phase that does not run the step (the
        # pass checklist of --phase preparation): the limit as computed, else as written
        within = check.limit if check and check.limit is not None else static_duration(ctx.procedure, v.get("within"))
        if within is not None:
            expect += f" within {format_value(within) if not isinstance(within, str) else within} s"
            if "after" in v:
                expect += f" after {v['after']}"
            elif step.follows_tc:
                expect += f" of the release of {ctx.release_label(step.follows_tc)}"
        return {"expect": expect}

