"""The kinds of step, one module and one class each (compute, define, check, tc, manual, verify,
wait, procedure), and their registry: :data:`KINDS`, in the order of the schema's step oneOf and
of fcp.language.schema_check.STEP_KINDS, and :func:`kind_of`, a step's kind (tests/language/
test_step_kinds.py checks that the three name the same kinds)."""
from __future__ import annotations

from fcp.language.procedure_model import Step
from fcp.language.steps.base import StepKind
from fcp.language.steps.check import CheckKind
from fcp.language.steps.compute import ComputeKind
from fcp.language.steps.define import DefineKind
from fcp.language.steps.manual import ManualKind
from fcp.language.steps.procedure import ProcedureKind
from fcp.language.steps.tc import TcKind
from fcp.language.steps.verify import VerifyKind
from fcp.language.steps.wait import WaitKind

KINDS: tuple[StepKind, ...] = (ComputeKind(), DefineKind(), CheckKind(), TcKind(), ManualKind(), VerifyKind(),
                               WaitKind(), ProcedureKind())
KIND: dict[str, StepKind] = {kind.name: kind for kind in KINDS}


def kind_of(step: Step) -> StepKind:
    return KIND[step.kind]


def kind_in(spec: dict) -> StepKind:
    """The kind of a step written as ``spec`` (the schema has checked that it has exactly one)."""
    return next(kind for kind in KINDS if kind.name in spec)
