"""compute steps: a registered algorithm (``fcp algorithms``) called with its inputs bound; its
outputs are ``steps.<id>.<output>``."""
from __future__ import annotations

import inspect
from typing import Any

import numpy as np

from fcp.errors import InvalidInput, Problem
from fcp.language.procedure_model import Step
from fcp.language.registry import ALGORITHMS
from fcp.language.steps.base import (ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext,
                                     computed_on_checklist, reportable, show_computed)
from fcp.language.timebase import OBT, UTC, TimePoint, format_utc
from fcp.language.typing_rules import port_stype, suggest


class ComputeKind(StepKind):
    name = "compute"
    recomputable = True

    def validate(self, step: Step, v: ValidationContext) -> None:
        spec, path = step.spec, step.path
        name = spec["compute"]
        algorithm = ALGORITHMS.get(name)
        if algorithm is None:
            v.problem(path + ("compute",), f"step '{step.id}': algorithm '{name}' is not registered{suggest(name, ALGORITHMS)}; see 'fcp algorithms'")
            v.unknown_outputs.add(step.id)
            return
        bindings = spec.get("with") or {}
        v.bind_ports(step.compiled, bindings, algorithm.inputs, algorithm.required_inputs(), path, f"step '{step.id}' ({name})")
        step.outputs = {out: port_stype(port) for out, port in algorithm.outputs.items()}

    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        # imported here: the algorithms load on first use, fcp validate loads none (tests/cli/test_startup.py)
        from fcp.algorithms.errors import AlgorithmInputError

        algorithm = ALGORITHMS[step.spec["compute"]]
        arguments = {name: ctx.evaluate(step.compiled[name], f"step '{step.id}' input '{name}'")
                     for name in algorithm.inputs if name in step.compiled}
        arguments = coerce_arguments(algorithm, arguments, step.location, f"step '{step.id}'")
        call_arguments = dict(arguments)
        if "progress" in inspect.signature(algorithm.function).parameters:
            bar = ctx.progress_bar(step.id)
            if bar is not None:
                call_arguments["progress"] = bar
        try:
            outputs = algorithm.call(call_arguments)
        except AlgorithmInputError as exc:
            raise InvalidInput(Problem(step.location, None, None, f"step '{step.id}' ({algorithm.name}): {exc}")) from None
        ctx.step_outputs[step.id] = outputs
        record.update(status="done", algorithm=algorithm.name,
                      inputs={k: {"binding": ctx.source(step.compiled[k]), "value": reportable(v), "unit": algorithm.inputs[k].unit}
                              for k, v in arguments.items()},
                      outputs={k: {"value": reportable(v), "unit": algorithm.outputs[k].unit} for k, v in outputs.items()})

    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        if not ctx.skipped(step, record):
            show_computed(step, record, ctx)

    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        return computed_on_checklist(record)


def coerce_arguments(algorithm, arguments: dict[str, Any], location: str, what: str) -> dict[str, Any]:
    """Arguments as an algorithm (or a simulator) takes them: OBT dates as seconds (base checked),
    UTC dates as text, shapes checked."""
    out = dict(arguments)
    for name, value in arguments.items():
        port = algorithm.inputs[name]
        if port.kind == "time":
            if not isinstance(value, TimePoint) or value.base != OBT:
                raise InvalidInput(Problem(location, None, None,
                    f"{what} input '{name}': expected an on-board time (OBT), got {value}"))
            out[name] = value.seconds
        elif port.kind == "utc":
            if not isinstance(value, TimePoint) or value.base != UTC:
                raise InvalidInput(Problem(location, None, None,
                    f"{what} input '{name}': expected a UTC date, got {value}"))
            out[name] = format_utc(value.seconds)
        elif port.kind == "number":
            shape = np.shape(value)
            if not port.accepts_shape(shape):
                raise InvalidInput(Problem(location, None, None,
                    f"{what} input '{name}': expected shape {port.shape_text()}, got {shape}"))
    return out
