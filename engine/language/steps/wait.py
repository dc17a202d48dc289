"""wait steps: a duration to wait (>= 0 s), which the operator confirms in fcp execute."""
from __future__ import annotations

import math
import re

import numpy as np

from fcp.errors import InvalidInput, Problem
from fcp.language.procedure_model import Step
from fcp.language.steps.base import (ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext,
                                     operator_done)
from fcp.language.units import SECOND


class WaitKind(StepKind):
    name = "wait"
    needs_id = False

    def generated_id(self, spec: dict) -> str:
        # named after its duration, never its position (inserting a step renames no other)
        value = spec["wait"]
        if isinstance(value, dict):
            value = f"{value.get('value')} {value.get('unit')}"
        words = re.findall(r"[a-z0-9]+", str(value).lower())
        return "wait_" + "_".join(words[:6]) if words else "wait"

    def validate(self, step: Step, v: ValidationContext) -> None:
        result = v.binding(step.spec["wait"], step.path + ("wait",), f"wait step '{step.id}'")
        if result:
            step.compiled["wait"] = result[0]
            v.check_against_port(result[1], SECOND, (), "number", step.path + ("wait",), f"wait step '{step.id}'")
            literal = result[0]
            if isinstance(literal, (int, float, np.ndarray)) and not isinstance(literal, bool) and np.ndim(literal) == 0 \
                    and float(literal) < 0:
                v.problem(step.path + ("wait",), f"wait step '{step.id}': a wait of {float(literal):g} s is negative: "
                                                 "give the duration to wait, >= 0 s")
        step.outputs = {}

    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        ctx.step_outputs[step.id] = {}
        wait_s = float(ctx.evaluate(step.compiled["wait"], f"wait '{step.id}'"))
        if not (math.isfinite(wait_s) and wait_s >= 0):
            raise InvalidInput(Problem(step.location, None, None, f"wait step '{step.id}': the duration is {wait_s:g} s: expected a finite duration >= 0 s"))
        record.update(status="manual", wait_s=wait_s)

    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        if ctx.skipped(step, record):
            return
        ctx.line(f"   WAIT {record.get('wait_s'):g} s")
        operator_done(step, ctx, "waited")

    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        return {}  # its title says what to wait for
