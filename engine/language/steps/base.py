"""What every kind of step is: :class:`StepKind`, the base of the one class per kind, and the
contexts a kind works against.

A kind's module holds everything about that kind: the fragment of schemas/procedure.schema.json
its steps are checked against, its static validation, its run on the ground, its execution with
an operator and what it adds to the checklist. The validation, the ground run and the execution
work against contexts passed in (the protocols below) by the validator (fcp.language.validation),
the runner (fcp.run.runner) and the executor (fcp.operations.execution): they sit above the
language, and a kind imports none of them, nor the TM (fcp.tm).
"""
from __future__ import annotations

import hashlib
from abc import ABC, abstractmethod
from pathlib import Path
from typing import Any, Callable, Iterable, Protocol

import numpy as np

from fcp.errors import Problem
from fcp.language.checks import CheckResult
from fcp.language.display import format_value
from fcp.language.expressions import Compiled, SType
from fcp.language.mission import Mission
from fcp.language.procedure_model import Procedure, Step
from fcp.language.registry import Port
from fcp.language.timebase import TimePoint
from fcp.language.units import Unit
from fcp.language.yaml_source import SourceMap


# -- the contexts -------------------------------------------------------------------------------------
class ValidationContext(Protocol):
    """What a kind's static validation may ask of the validator: the mission, the outputs produced
    so far, and the typing of expressions, bindings and ports, each problem at file:line:col."""

    mission: Mission
    smap: SourceMap
    problems: list[Problem]
    produced: dict[str, dict[str, SType]]  # step id -> its outputs, for the steps typed so far
    unknown_outputs: set[str]  # steps whose outputs cannot be known (a problem already reported)
    calls: dict[str, Procedure]  # procedure steps: step id -> the sub-procedure
    defining: tuple[str, list[str]] | None  # set by a define step while its defines are typed
    calling: tuple[Path, ...]  # the procedures being validated, the outermost first, this one last

    def problem(self, path: tuple, message: str) -> None: ...

    def key_problem(self, path: tuple, key: str, message: str) -> None: ...

    def expression(self, source: str, path: tuple, what: str) -> tuple[Compiled, SType] | None: ...

    def binding(self, value: Any, path: tuple, what: str) -> tuple[Any, SType] | None: ...

    def check_against_port(self, found: SType, port_unit: Unit, port_shape: tuple, kind: str, path: tuple,
                           what: str) -> None: ...

    def bind_ports(self, compiled: dict[str, Any], bindings: dict, ports: dict[str, Port], required, path: tuple,
                   what: str) -> None: ...

    def event_condition(self, cond: dict, path: tuple, what: str) -> None: ...

    def load_procedure(self, target: Path) -> Procedure:
        """A sub-procedure, loaded and validated (InvalidInput with its problems)."""


class PhaseTm(Protocol):
    """The TM of the current phase (fcp.tm.telemetry.Telemetry), as a kind reads it."""

    def event(self, mnemonic: str, test: Callable[[Any], bool], label: str, after: TimePoint | None) -> Any:
        """The first sample of ``mnemonic`` meeting ``test`` (after ``after``): its ``time`` and
        ``provenance()``; TelemetryError '... never seen ...' when there is none."""


class SubRun(Protocol):
    """A sub-procedure run for a procedure step: what it stacked, checked, read and recorded."""

    stack: list[dict]
    checks: list[CheckResult]
    tm_provenance: dict[str, dict]
    step_records: list[dict]
    stopped: CheckResult | None  # the hold check that stopped it

    def evaluate(self, value: Any, what: str) -> Any: ...


class GroundContext(Protocol):
    """What a kind's ground run may ask of the runner: evaluate in the run's namespace, the TM of
    the phase, judge and record a check, stack a TC, run a sub-procedure."""

    p: Procedure
    current_phase: str | None
    step_outputs: dict[str, dict[str, Any]]  # step id -> its outputs (steps.<id>.<name>)
    stack: list[dict]  # the TC stack so far, in order
    checks: list[CheckResult]
    tm_provenance: dict[str, dict]  # where each tm.* value came from

    def evaluate(self, value: Any, what: str) -> Any:
        """``value`` (Compiled or literal) in the run's namespace; InvalidInput at the step."""

    def judge(self, step: Step, check: CheckResult, record: dict) -> None:
        """Waivers applied, the check recorded in the report and the step's record; raises Stop
        when a hold check failed."""

    def telemetry(self, phase: str) -> PhaseTm: ...

    def release_of(self, step_id: str | None, verify: Step) -> TimePoint:
        """The TM time of the release of TC step ``step_id``."""

    def source(self, value: Any) -> Any:
        """A binding as the report and the stack show it: an expression's text, or the literal."""

    def progress_bar(self, label: str) -> Callable[[float, float], None] | None:
        """A progress display for a long computation (None: nobody watches)."""

    def run_subprocedure(self, step: Step, child: Procedure, values: dict[str, Any]) -> SubRun: ...


class OperatorContext(Protocol):
    """What a kind's execution may ask of the executor: run the step on the ground (on the TM
    there now), record an as-run event, talk to the operator, release TCs."""

    p: Procedure
    stack: list[dict]

    def ground(self, step: Step) -> dict:
        """The step run on the ground (TM awaited when live): its record; a failed hold check
        ends the execution there."""

    def skipped(self, step: Step, record: dict, say: bool = True) -> bool:
        """True (and recorded) when the step's when: condition was false."""

    def event(self, kind: str, step: Step, data: dict) -> dict:
        """An as-run event of ``step`` (or the recorded one, when a resumed execution replays)."""

    def line(self, text: str = "", *styles: str) -> None: ...

    def ask(self, step: Step, prompt: str, choices: tuple[str, ...] = ..., need_by: bool = False,
            confirm_id: str | None = None) -> dict: ...

    def end_on(self, step: Step, answer: dict) -> None:
        """no-go and abort end the execution."""

    def deviation(self, step: Step, reason: str) -> None: ...

    def go_no_go(self, step: Step) -> bool: ...

    def advance(self, seconds: float | None) -> None:
        """The TM time the execution has reached."""

    def show_tc(self, entry: dict, verifiers: Iterable) -> None: ...

    def release(self, step: Step, entry: dict, verifiers: list, attempt: int = 0) -> None: ...


class ChecklistContext(Protocol):
    """What a kind's checklist contribution may ask: the procedure, and how a step is named as the
    release a verify step counts from."""

    procedure: Procedure

    def release_label(self, step_id: str) -> str: ...


# -- the kind -----------------------------------------------------------------------------------------
class StepKind(ABC):
    """One kind of step. Subclasses set ``name`` (the step's key in YAML) and implement the hooks."""

    name: str
    needs_id = True  # its outputs and results are named by its id (steps.<id>.<name>)
    waivable = False  # a failed check of its own can be waived (fcp.run.waivers)
    recomputable = False  # a later phase run alone (--phase) may recompute it
    releases_tcs = False  # a verify step after it counts 'within' from its (last) TC's release
    has_verifiers = False  # verifiers: (tc.yaml's, overridden by the step) belong to it
    check_event = "check"  # the as-run event of its failed hold check

    @property
    def schema(self) -> str:
        """JSON pointer of the schema fragment its key is checked against (schemas/procedure.schema.json;
        the step's oneOf has a branch requiring the key)."""
        return f"#/$defs/step/properties/{self.name}"

    def generated_id(self, spec: dict) -> str:
        """The id of a step written without ``id:`` (reported as missing where needs_id)."""
        return self.name

    def default_title(self, spec: dict, step_id: str) -> str:
        value = spec.get(self.name)
        return f"{self.name} {value if isinstance(value, str) else step_id}"

    def release_label(self, step: Step, mission: Mission) -> str:
        """How a verify step after it names the release it counts from."""
        return f"step {step.id}"

    def range_checks(self, step: Step, mission: Mission) -> dict[str, str]:
        """Ids of the checks it makes that can never be waived -> why (the range), for messages."""
        return {}

    def still_pending(self, check: CheckResult | None, tm_head: Callable[[], TimePoint | None]) -> bool:
        """On live TM: the check may still pass when more TM comes (fcp execute waits for it)."""
        return False

    @abstractmethod
    def validate(self, step: Step, v: ValidationContext) -> None:
        """Type the step's expressions and bindings (step.compiled) and its outputs (step.outputs),
        reporting every problem to ``v``."""

    @abstractmethod
    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        """Run the step on the ground: its outputs (ctx.step_outputs), its checks, TCs and record."""

    @abstractmethod
    def execute(self, step: Step, ctx: OperatorContext) -> None:
        """Execute the step with the operator (fcp execute), once it has been shown."""

    @abstractmethod
    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        """What the step's checklist item shows beyond what every item has, from its report
        record (``{"status": "not run"}`` when the step did not run)."""


# -- shared by several kinds --------------------------------------------------------------------------
REPORT_ARRAY_LIMIT = 20_000  # elements; larger arrays are summarised in the report


def reportable(value):
    """A value as the report keeps it: arrays up to REPORT_ARRAY_LIMIT elements in full, larger
    ones (a year of ephemerides) as shape, range and SHA-256 of their bytes, so the report stays
    readable and still identifies the data exactly."""
    if isinstance(value, np.ndarray) and value.size > REPORT_ARRAY_LIMIT and value.dtype.kind in "fiu":
        data = np.ascontiguousarray(value, dtype=np.float64)
        return {"summary": "array too large to list", "shape": list(value.shape), "min": float(data.min()),
                "max": float(data.max()), "sha256_float64": hashlib.sha256(data.tobytes()).hexdigest()}
    return value


def show_computed(step: Step, record: dict, ctx: OperatorContext) -> None:
    """A compute or define step's inputs and outputs on the terminal and in the as-run log."""
    outputs = {k: format_value(v["value"]) for k, v in record.get("outputs", {}).items()}
    for name, value in record.get("inputs", {}).items():
        ctx.line(f"   input  {name} = {format_value(value['value'])} {value.get('unit') or ''}  <- {value.get('binding')}", "dim")
    for name, value in record.get("outputs", {}).items():
        ctx.line(f"   output {step.id}.{name} = {format_value(value['value'])} {value.get('unit') or ''}"
                 + (f"  <- {value['binding']}" if value.get("binding") else ""))
    ctx.event("computed", step, {"outputs": outputs})


def computed_on_checklist(record: dict) -> dict:
    """A compute or define step's inputs and outputs on the checklist, once it has run."""
    if "outputs" not in record:
        return {}
    return {"outputs": record["outputs"], "inputs": record.get("inputs", {})}


def operator_done(step: Step, ctx: OperatorContext, prompt: str) -> None:
    """A step the operator carries out (manual action, wait): Go/No-Go, then done, or skipped (a
    deviation)."""
    ctx.go_no_go(step)
    answer = ctx.ask(step, prompt)
    ctx.end_on(step, answer)
    if answer["answer"] == "skip":
        ctx.deviation(step, f"step {step.id} skipped: {answer.get('reason')}")


def static_duration(p: Procedure, value):
    """A duration as written, without running (a verify step's 'within' on the checklist of a phase
    that did not run it, a wait the stack export shows): a number of seconds, {value, unit}, or an
    sc entry's value in s; otherwise the text written."""
    if value is None:
        return None
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, dict):
        return f"{format_value(value.get('value'))} {value.get('unit')}".removesuffix(" s")
    entry = p.mission.sc_entries.get(tuple(str(value).split(".")[1:])) if str(value).startswith("sc.") else None
    if entry is not None and str(entry.unit) == "s":
        return float(entry.value)
    return str(value)
