"""Execution of a validated procedure: parameters, TM, steps in order, checks, TC stack, report.

The runner walks the phases and runs each step through its kind (fcp.language.steps), as the
kinds' GroundContext: it evaluates in the run's namespace, gives the phase's TM
(engine/run/run_tm.py), judges the checks (engine/run/waivers.py) and keeps the stack and the
records, which engine/run/run_report.py assembles into a :class:`RunResult`. The runner produces
data only; engine/run/artefacts.py writes the run folder and engine/run/archive.py records it.
A failed ``hold`` check that is not waived stops the run and leaves ``stack`` None; bad input
raises InvalidInput before anything is written.
"""
from __future__ import annotations

import os
import shutil
import sys
import tempfile
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fcp.algorithms import timescales
from fcp.errors import InvalidInput, ParameterError, Problem, TelemetryError
from fcp.language.checks import CheckResult, Stop
from fcp.language.expressions import Compiled, EvaluationError, Namespace
from fcp.language.params import ParameterValueError, coerce_parameter, resolve_parameters
from fcp.language.procedure_model import Procedure, Step
from fcp.language.registry import SIMULATORS
from fcp.language.steps import kind_of
from fcp.language.steps.compute import coerce_arguments
from fcp.language.timebase import TimePoint
from fcp.language.yaml_source import load_yaml
from fcp.run import canonical
from fcp.run import waivers
from fcp.run.run_report import RunResult, RunState, assemble, plots_data
from fcp.run.run_tm import RunTelemetry
from fcp.tm.tc_history import releases_in_tm
from fcp.tm.telemetry import Telemetry

__all__ = ["RunOptions", "RunResult", "Runner", "Stop", "execute"]


@dataclass
class RunOptions:
    params: dict[str, str] = field(default_factory=dict)
    params_file: Path | None = None
    tm: dict[str | None, list[Path]] = field(default_factory=dict)  # phase (None: every phase) -> files
    phases: list[str] | None = None
    waivers: dict[str, str] = field(default_factory=dict)  # check id -> reason
    dry_run: bool = False
    operator: str | None = None
    max_tm_bytes: int | None = None  # bound on each TM file; None: $FCP_MAX_TM_SIZE or the default
    approval: dict | None = None  # engine/run/approvals.py: the record of report.json; None: not checked (dry runs)


def _where(procedure: Procedure, step: Step | None) -> str:
    return step.location if step is not None else procedure.display


class Runner:
    def __init__(self, procedure: Procedure, options: RunOptions):
        self.p = procedure
        self.o = options
        # simulated TM; removed by cleanup(), or by the next run once this process is dead (the pid
        # in the name says whose it is: engine/run/run_commit.py)
        self.workdir = Path(tempfile.mkdtemp(prefix=f"fcp-run-{os.getpid()}-"))
        self.params: dict[str, tuple[Any, str]] = {}
        self.step_outputs: dict[str, dict[str, Any]] = {}
        self.step_records: list[dict] = []
        self.checks: list[CheckResult] = []
        self.stack: list[dict] = []
        self.tm = RunTelemetry(procedure, options.max_tm_bytes)
        self.current_phase: str | None = None
        self.current_step: Step | None = None
        self.sc_namespace = self._sc_namespace()
        self.preset_params: dict[str, Any] = {}  # parameters given by a calling procedure
        # releases of TC steps known from outside the TM (fcp execute: the operator's release);
        # otherwise a release is read from the TC history of the recorded TM (release_of)
        self.releases: dict[str, TimePoint] = {}
        self.outer_ids: list[str] = []  # TC identifiers a calling procedure stacked before this one
        self.stopped: CheckResult | None = None  # the hold check that stopped a sub-procedure's run

    # -- the namespace expressions are evaluated in -------------------------------------------------
    def _sc_namespace(self) -> Namespace:
        tree: dict = {}
        for path, entry in self.p.mission.sc_entries.items():
            node = tree
            for key in path[:-1]:
                node = node.setdefault(key, {})
            node[path[-1]] = entry.value

        def wrap(name, node):
            return Namespace(name, {k: wrap(f"{name}.{k}", v) if isinstance(v, dict) else v for k, v in node.items()})

        return wrap("sc", tree)

    def context(self) -> dict:
        phase = self.current_phase
        return {
            "params": Namespace("params", {k: v for k, (v, _) in self.params.items()}),
            "sc": self.sc_namespace,
            "tm": Namespace("tm", resolver=lambda name: self.tm.value(name, phase, self.evaluate)),
            "steps": Namespace("steps", {k: Namespace(f"steps.{k}", v) for k, v in self.step_outputs.items()}),
        }

    def evaluate(self, value: Any, what: str) -> Any:
        if isinstance(value, Compiled):
            try:
                return value.evaluate(self.context())
            except EvaluationError as exc:
                raise InvalidInput(Problem(_where(self.p, self.current_step), None, None, f"{what}: {exc}")) from None
        return value

    # -- telemetry ------------------------------------------------------------------------------------
    @property
    def tm_provenance(self) -> dict[str, dict]:
        return self.tm.provenance

    def telemetry(self, phase: str) -> Telemetry:
        return self.tm.of_phase(phase)

    def simulate_tm(self, phase: str) -> None:
        """Dry run: the phase's TM from the procedure's simulator, fed from the results so far."""
        sim = self.p.simulation or {}
        if phase not in sim:
            return
        simulator = SIMULATORS[sim[phase]["simulator"]]
        arguments = {k: self.evaluate(v, f"simulation {phase} input '{k}'") for k, v in self.p.simulation_bindings.get(phase, {}).items()}
        arguments = coerce_arguments(simulator, arguments, self.p.display, f"simulator {simulator.name}")
        self.tm.simulate(phase, simulator, arguments, self.workdir, self.stack)

    # -- the run --------------------------------------------------------------------------------------
    def run(self) -> RunResult:
        # UTC dates beyond the leap-second table's validity (TM, parameters, ephemerides) give
        # notices, collected for the report and the terminal rather than raised as Python warnings
        with timescales.collect_notices() as notices:
            result = self._run()
        result.report["time_scale_warnings"] = list(notices)
        return result

    def prepare(self) -> tuple[list[str], set[str]]:
        """Parameters, plan, waivers and recorded TM, before any step runs (fcp run and fcp
        execute both start here); returns the phases to run and the steps recomputed for them."""
        p = self.p
        self.params = resolve_parameters(
            p, self.o.params, self._params_file(), str(self.o.params_file) if self.o.params_file else None,
            self._default_expr)
        selected, recomputed = plan(p, self.o)
        waivers.refuse_inapplicable(p, self.o.waivers)  # before any TM is read: a waiver applies or is refused
        self.refuse_unknown_tm_phases()
        if not (self.o.dry_run and not self.o.tm):
            self.tm.load(p.phases, self.o.tm)
        return selected, recomputed

    def _run(self) -> RunResult:
        p = self.p
        selected, recomputed = self.prepare()
        simulate = self.o.dry_run and not self.o.tm
        stopped = None
        last = p.phases.index(selected[-1])
        try:
            for index, phase in enumerate(p.phases):
                self.current_phase = phase
                if simulate and index <= last:
                    # a phase with a simulator gets the TM it makes from the results so far; the
                    # others read the TM of the phase before them
                    if phase in (p.simulation or {}):
                        self.simulate_tm(phase)
                    elif index and p.phases[index - 1] in self.tm.by_phase:
                        self.tm.by_phase[phase] = self.tm.by_phase[p.phases[index - 1]]
                for step in p.steps:
                    if step.phase != phase:
                        continue
                    if phase in selected:
                        self.run_step(step, recomputed=False)
                    elif step.id in recomputed:
                        self.run_step(step, recomputed=True)
        except Stop as stop:
            stopped = stop.record
        plots = [] if stopped else self.plots()
        return self.result(selected, stopped, plots)

    def refuse_unknown_tm_phases(self) -> None:
        for phase in self.o.tm:
            if phase is not None and phase not in self.p.phases:
                raise InvalidInput(Problem("--tm", None, None,
                    f"no phase '{phase}' in {self.p.id} (phases: {', '.join(self.p.phases)}): "
                    f"use --tm PHASE=FILE with one of them, or --tm FILE for every phase"))

    def _params_file(self) -> dict | None:
        if self.o.params_file is None:
            return None
        data, _ = load_yaml(self.o.params_file)
        if not isinstance(data, dict):
            raise ParameterError(Problem(str(self.o.params_file), 1, 1, "a parameters file is a mapping name: value"))
        return data

    def _default_expr(self, param, values):
        self.params = values
        return self.evaluate(param.default_expr, f"default of parameter '{param.name}'")

    def run_step(self, step: Step, recomputed: bool) -> None:
        self.current_step = step
        record = {"number": step.number, "id": step.id, "phase": step.phase, "kind": step.kind,
                  "title": step.title, "location": step.location}
        if recomputed:
            record["recomputed"] = True
        self.step_records.append(record)
        if "when" in step.compiled and not self.evaluate(step.compiled["when"], f"step '{step.id}' when"):
            record["status"] = "skipped"
            self.step_outputs[step.id] = {}
            return
        # numpy's floating-point RuntimeWarnings (sqrt of a negative, 0/0) would print engine source
        # lines on the operator's terminal; they go to the step's record instead, and the NaN or inf
        # they leave is judged where it matters (checks, TC parameters)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            try:
                kind_of(step).run(step, self, record)
            finally:
                numerical = sorted({str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)})
                if numerical:
                    record["numerical_warnings"] = numerical
                for w in caught:  # anything else keeps its normal route
                    if not issubclass(w.category, RuntimeWarning):
                        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)

    # -- what the kinds ask (fcp.language.steps.base.GroundContext) -----------------------------------
    def judge(self, step: Step, check: CheckResult, record: dict) -> None:
        waivers.judge(check, kind_of(step).waivable, self.o.waivers, self.o.operator)
        self.checks.append(check)
        record.update(status=check.status, check=check)
        if check.status == "failed" and check.severity == "hold":
            raise Stop(check)

    def source(self, value: Any) -> Any:
        return value.source if isinstance(value, Compiled) else canonical.plain(value, nonfinite="text")

    def progress_bar(self, label: str):
        return _progress_bar(label) if sys.stderr.isatty() else None

    def run_subprocedure(self, step: Step, child: Procedure, values: dict[str, Any]) -> Runner:
        """``child`` run with ``values`` for its parameters on this phase's TM; its stopping check
        in ``stopped`` (the caller's procedure step merges what it did)."""
        options = RunOptions(params={}, phases=None, waivers={k.split(".", 1)[1]: v for k, v in self.o.waivers.items()
                                                               if k.startswith(step.id + ".")},
                             dry_run=self.o.dry_run, operator=self.o.operator)
        sub = Runner(child, options)
        shutil.rmtree(sub.workdir, ignore_errors=True)  # the caller's folder serves: no empty fcp-run-* left
        sub.workdir = self.workdir
        sub.preset_params = values
        sub.outer_ids = self.outer_ids + [e["id"] for e in self.stack]  # its releases follow ours in the TC history
        phase_tm = self.tm.by_phase.get(self.current_phase)
        if phase_tm is not None:
            sub.tm.by_phase = {phase: phase_tm for phase in child.phases}
        try:
            sub.params = sub.resolve_preset()
            for phase in child.phases:
                sub.current_phase = phase
                for inner in child.steps:
                    if inner.phase == phase:
                        sub.run_step(inner, recomputed=False)
        except Stop as stop:
            sub.stopped = stop.record
        return sub

    def resolve_preset(self) -> dict[str, tuple[Any, str]]:
        """Parameters given by a calling procedure (already typed values), then defaults."""
        values: dict[str, tuple[Any, str]] = {}
        for name, param in self.p.parameters.items():
            try:
                if name in self.preset_params:
                    value = self.preset_params[name]
                    if param.type in ("vector3", "quaternion", "matrix"):
                        value = np.asarray(value, dtype=float)
                    values[name] = (coerce_parameter(param, value.tolist() if isinstance(value, np.ndarray) else value), "caller")
                elif param.spec.get("default") is not None:
                    values[name] = (coerce_parameter(param, param.spec["default"]), "default")
                elif param.default_expr is not None:
                    values[name] = (self._default_expr(param, values), "default_expr")
            except ParameterValueError as exc:
                raise InvalidInput(Problem(self.p.display, None, None, f"parameter '{name}' given by the calling procedure: {exc}")) from None
        self.params = values
        return values

    def release_of(self, step_id: str | None, verify: Step) -> TimePoint:
        """TM time of the release of TC step ``step_id`` (the last TC of a procedure step): the one
        fcp execute recorded, else the TC history sample of its identifier in this phase's TM."""
        if step_id in self.releases:
            return self.releases[step_id]
        index = max((i for i, e in enumerate(self.stack) if e["step"] == step_id or e["step"].startswith(f"{step_id}.")),
                    default=None)
        where = f"verify '{verify.id}' ({verify.location})"
        if index is None:
            raise InvalidInput(Problem(verify.location, None, None,
                f"{where}: 'within' counts from the release of step {step_id}, which stacked no TC in this run"))
        entry = self.stack[index]
        history = self.p.mission.tc_history
        tm = self.telemetry(self.current_phase)
        if history is None:
            raise TelemetryError(Problem(verify.location, None, None,
                f"{where}: 'within' counts from the release of {entry['id']} ({entry['command']}), but the mission TM "
                f"database has no TC history mnemonic (tc_history: true in {self.p.mission.files.get('tm')})"))
        ids = self.outer_ids + [e["id"] for e in self.stack[:index + 1]]
        found = releases_in_tm(tm, history, ids)[-1]
        if found is None:
            names = ", ".join(f.path for f in tm.files)
            raise TelemetryError(Problem(names, None, None,
                f"{where}: 'within' counts from the release of {entry['id']} ({entry['command']}, step {entry['step']}), "
                f"but the TC history {history} of the TM shows no release of it: export the TM with the TC history "
                f"column {history}, or give the verify step after: (the date it counts from)"))
        self.releases[step_id] = found["time"]
        return found["time"]

    # -- plots and result -----------------------------------------------------------------------------
    def plots(self) -> list[dict]:
        self.current_step = None
        return plots_data(self.p, self.step_outputs, self.evaluate)

    def result(self, selected: list[str], stopped: CheckResult | None, plots: list[dict]) -> RunResult:
        state = RunState(self.o.dry_run, self.o.operator, self.o.waivers, self.o.approval, self.params, self.stack,
                         self.checks, self.step_records, self.tm, self.workdir)
        return assemble(self.p, state, selected, stopped, plots)


def plan(p: Procedure, o: RunOptions) -> tuple[list[str], set[str]]:
    """Phases to run and the ids of the steps of earlier phases recomputed for them."""
    phases = p.phases
    selected = o.phases or phases
    for phase in selected:
        if phase not in phases:
            raise InvalidInput(Problem("--phase", None, None, f"procedure {p.id} has no phase '{phase}' (phases: {', '.join(phases)})"))
    selected = [ph for ph in phases if ph in selected]
    first = phases.index(selected[0])
    by_id = {s.id: s for s in p.steps}
    needed: set[str] = set()

    def step_refs(refs: set[str]) -> set[str]:
        out = set()
        for ref in refs:
            parts = ref.split(".")
            if parts[0] == "steps":
                out.add(parts[1])
            elif parts[0] == "tm" and parts[1] in p.telemetry:
                out |= step_refs(p.telemetry[parts[1]].refs)
        return out

    frontier = set()
    for step in p.steps:
        if step.phase in selected:
            frontier |= step_refs(step.refs)
    if o.dry_run and not o.tm:
        for phase in selected:
            frontier |= step_refs(p.simulation_refs.get(phase, set()))
        for phase in phases[:first]:
            frontier |= step_refs(p.simulation_refs.get(phase, set()))
    while frontier:
        sid = frontier.pop()
        step = by_id.get(sid)
        if step is None or step.phase in selected or sid in needed:
            continue
        if not kind_of(step).recomputable:
            raise InvalidInput(Problem("--phase", None, None,
                f"phase {selected[0]} uses the result of {step.kind} step '{sid}' of phase {step.phase}: run from phase {step.phase}"))
        needed.add(sid)
        frontier |= step_refs(step.refs)
    return selected, needed


def _progress_bar(label: str):
    """A one-line progress bar on the terminal (stderr) for long computations."""
    shown = {"last": -1}

    def show(done: float, total: float) -> None:
        fraction = 0.0 if total <= 0 else min(1.0, done / total)
        if round(fraction, 3) == shown["last"]:
            return
        shown["last"] = round(fraction, 3)
        filled = int(30 * fraction)
        sys.stderr.write(f"\r  {label} [{'#' * filled}{'.' * (30 - filled)}] {100 * fraction:5.1f} %")
        if fraction >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def execute(procedure: Procedure, options: RunOptions) -> RunResult:
    """Run ``procedure``; the caller writes the result and then calls ``result.cleanup()``."""
    runner = Runner(procedure, options)
    try:
        # numpy RuntimeWarnings outside the steps (plots, simulators, defaults) stay off the
        # terminal too; those of the steps are recorded in the report by run_step
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            return runner.run()
    except BaseException:
        shutil.rmtree(runner.workdir, ignore_errors=True)
        raise
