"""The model of a validated procedure: its parameters, telemetry needs and steps, every
expression parsed and typed (built by fcp.language.procedure, read by the runner, the executor
and the artefacts)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fcp.language.expressions import Compiled, SType
from fcp.language.mission import Mission
from fcp.language.units import Unit
from fcp.language.yaml_source import SourceMap


@dataclass
class ParamSpec:
    name: str
    type: str
    description: str
    unit: Unit
    stype: SType
    spec: dict
    default_expr: Compiled | None = None


@dataclass
class TmNeed:
    name: str
    spec: dict
    stype: SType
    mnemonics: tuple[str, ...] | None  # fixed mnemonic(s); None when chosen by a switch
    switch: Compiled | None = None
    cases: dict[str, str] | None = None
    expressions: dict[str, Compiled] = field(default_factory=dict)
    step_refs: set[str] = field(default_factory=set)
    refs: set[str] = field(default_factory=set)


@dataclass
class Step:
    number: int
    id: str
    phase: str
    kind: str  # the name of its kind: fcp.language.steps.kind_of(step) is the kind itself
    spec: dict
    path: tuple
    title: str
    location: str
    compiled: dict[str, Any] = field(default_factory=dict)  # binding name -> Compiled | literal
    outputs: dict[str, SType] = field(default_factory=dict)
    refs: set[str] = field(default_factory=set)  # dotted references of all its expressions
    verifiers: dict = field(default_factory=dict)  # tc steps: stage -> Verifier (tc.yaml, overridden by the step)
    follows_tc: str | None = None  # verify steps: the tc (or procedure) step before it, whose release 'within' counts from


@dataclass
class Procedure:
    path: Path
    display: str
    raw: dict
    smap: SourceMap
    sha256: str
    mission: Mission
    parameters: dict[str, ParamSpec]
    telemetry: dict[str, TmNeed]
    steps: list[Step]
    phases: list[str]
    plots: list[dict]
    plot_exprs: dict[str, dict[str, Compiled]]
    simulation: dict | None
    simulation_bindings: dict[str, dict[str, Any]]
    simulation_refs: dict[str, set[str]] = field(default_factory=dict)
    plot_refs: dict[str, set[str]] = field(default_factory=dict)
    outputs: dict[str, Compiled] = field(default_factory=dict)  # exported to a calling procedure
    output_types: dict[str, SType] = field(default_factory=dict)
    calls: dict[str, "Procedure"] = field(default_factory=dict)  # step id -> sub-procedure

    @property
    def id(self) -> str:
        return self.raw["id"]

    @property
    def version(self) -> str:
        return self.raw["version"]

    def step(self, step_id: str) -> Step:
        return next(s for s in self.steps if s.id == step_id)
