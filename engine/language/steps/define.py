"""define steps: named outputs computed by expressions, in order; a define may use the defines
above it in the same step (``steps.<id>.<name>``)."""
from __future__ import annotations

from fcp.language.expressions import ANY
from fcp.language.procedure_model import Step
from fcp.language.steps.base import (ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext,
                                     computed_on_checklist, reportable, show_computed)


class DefineKind(StepKind):
    name = "define"
    recomputable = True

    def validate(self, step: Step, v: ValidationContext) -> None:
        # a define can use the defines above it in the same step (steps.<id>.<name>): the step's
        # outputs are visible while they are typed, one by one
        v.produced[step.id] = step.outputs
        v.defining = (step.id, list(step.spec["define"]))
        for name, source in step.spec["define"].items():
            result = v.expression(source, step.path + ("define", name), f"step '{step.id}' define '{name}'")
            if result:
                step.compiled[name] = result[0]
                step.outputs[name] = result[1]
            else:
                step.outputs[name] = ANY
        v.defining = None

    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        # one by one: a define can use the defines above it in the same step
        outputs: dict = {}
        ctx.step_outputs[step.id] = outputs
        for name, expr in step.compiled.items():
            if name != "when":
                outputs[name] = ctx.evaluate(expr, f"step '{step.id}' define '{name}'")
        units = {name: str(st.unit) if st.unit is not None else None for name, st in step.outputs.items()}
        record.update(status="done", outputs={k: {"value": reportable(v), "binding": ctx.source(step.compiled[k]), "unit": units.get(k)}
                                              for k, v in outputs.items()})

    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        if not ctx.skipped(step, record):
            show_computed(step, record, ctx)

    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        return computed_on_checklist(record)
