"""manual steps: an operator action, with the TM expected after it; the ground run records it,
fcp execute asks the operator to do it."""
from __future__ import annotations

import re

from fcp.language.procedure_model import Step
from fcp.language.steps.base import (ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext,
                                     operator_done)


class ManualKind(StepKind):
    name = "manual"
    needs_id = False

    def generated_id(self, spec: dict) -> str:
        # named after the first words of its action, never its position (inserting a step renames no other)
        words = re.findall(r"[a-z0-9]+", str(spec["manual"]).lower())
        return "manual_" + "_".join(words[:5]) if words else "manual"

    def default_title(self, spec: dict, step_id: str) -> str:
        return spec.get("manual")

    def validate(self, step: Step, v: ValidationContext) -> None:
        step.outputs = {}

    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        ctx.step_outputs[step.id] = {}
        record.update(status="manual", action=step.spec["manual"], expect=step.spec.get("expect"))

    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        if ctx.skipped(step, record):
            return
        ctx.line(f"   ACTION: {step.spec['manual']}")
        if step.spec.get("expect"):
            ctx.line(f"   expected TM: {step.spec['expect']}")
        operator_done(step, ctx, "done")

    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        return {"action": step.spec["manual"], "expect": step.spec.get("expect")}
