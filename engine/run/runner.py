"""Execution of a validated procedure: parameters, TM, steps in order, checks, TC stack, report.

The runner produces data only (:class:`RunResult`); engine/run/artefacts.py writes the run folder and
engine/run/archive.py records it.  Failure semantics (ARCHITECTURE.md §5): a failed ``hold`` check
that is not waived stops the run and leaves ``stack`` None; bad input raises InvalidInput before
anything is written.
"""
from __future__ import annotations

import inspect
import math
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
from fcp.algorithms.errors import AlgorithmInputError

from fcp.run import canonical
from fcp.run import waivers
from fcp.errors import EXIT_HOLD, EXIT_OK, InvalidInput, ParameterError, Problem, TelemetryError
from fcp.language.expressions import Compiled, EvaluationError, Namespace
from fcp.language.params import resolve_parameters
from fcp.language.procedure import Procedure, Step
from fcp.language.registry import ALGORITHMS, SIMULATORS
from fcp.run.quantise import uplinked
from fcp.run.tc_encoding import EncodingError, encode
from fcp.tm.telemetry import EventNotFound, Telemetry, write_tm_csv
from fcp.tm.tm_file import TmFile
from fcp.tm.csv_reader import read_tm_csv
from fcp.language.timebase import OBT, UTC, TimeBaseError, TimePoint, format_utc
from fcp.language.yaml_source import load_yaml

SCHEMA_VERSION = 1
_OPS = {
    "lt": (lambda v, l: v < l, "<"), "le": (lambda v, l: v <= l, "<="),
    "gt": (lambda v, l: v > l, ">"), "ge": (lambda v, l: v >= l, ">="),
    "eq": (lambda v, l: v == l, "=="), "ne": (lambda v, l: v != l, "!="),
}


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


@dataclass
class RunResult:
    procedure: Procedure
    report: dict
    stack: dict | None
    plots: list[dict]
    simulated_tm: dict[str, Path]
    exit_code: int
    stopped_by: dict | None = None
    workdir: Path | None = None

    def cleanup(self) -> None:
        if self.workdir is not None:
            shutil.rmtree(self.workdir, ignore_errors=True)


class Stop(Exception):
    """A failed hold check (not waived): the run stops; ``record`` is the check."""

    def __init__(self, record: dict):
        self.record = record


_Stop = Stop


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
        self.checks: list[dict] = []
        self.stack: list[dict] = []
        self.tm_by_phase: dict[str, Telemetry] = {}
        self.tm_files: dict[str, TmFile] = {}
        self.tm_provenance: dict[str, dict] = {}
        self.simulated: dict[str, Path] = {}
        self.current_phase: str | None = None
        self.current_step: Step | None = None
        self.sc_namespace = self._sc_namespace()
        self.preset_params: dict[str, Any] = {}  # parameters given by a calling procedure
        # releases of TC steps known from outside the TM (fcp execute: the operator's release);
        # otherwise a release is read from the TC history of the recorded TM (release_of)
        self.releases: dict[str, TimePoint] = {}
        self.outer_ids: list[str] = []  # TC identifiers a calling procedure stacked before this one
        self.released_in_simulation = 0  # stack entries whose release a simulated TM already shows

    # -- context ------------------------------------------------------------------------------------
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
            "tm": Namespace("tm", resolver=lambda name: self.tm_value(name, phase)),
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
    def telemetry(self, phase: str) -> Telemetry:
        if phase in self.tm_by_phase:
            return self.tm_by_phase[phase]
        raise TelemetryError(Problem(self.p.display, None, None,
            f"phase '{phase}' reads TM but no TM file was given for it: use --tm FILE (or --tm {phase}=FILE)"))

    def tm_value(self, name: str, phase: str) -> Any:
        need = self.p.telemetry[name]
        tm = self.telemetry(phase)
        spec = need.spec
        if need.switch is not None:
            key = self.evaluate(need.switch, f"tm.{name} switch")
            mnemonics = (need.cases[key],)
        else:
            mnemonics = need.mnemonics
        try:
            if "event" in spec:
                event = spec["event"]
                op = next(k for k in ("eq", "ne", "lt", "le", "gt", "ge") if k in event)
                test_fn, symbol = _OPS[op]
                limit = event[op]
                after = self.evaluate(need.expressions["after"], f"tm.{name} after") if "after" in need.expressions else None
                sample = tm.event(event["mnemonic"], lambda v: test_fn(v, limit),
                                  f"tm.{name} ({event['mnemonic']} {symbol} {limit})", after)
                self.tm_provenance[name] = {"phase": phase, "kind": "event", **sample.provenance()}
                return sample.time
            if "window" in spec:
                start = self.evaluate(need.expressions["start"], f"tm.{name} window start")
                duration = float(self.evaluate(need.expressions["duration"], f"tm.{name} window duration"))
                if "rate" in need.expressions:
                    rate = float(self.evaluate(need.expressions["rate"], f"tm.{name} rate"))
                else:
                    rate = float(self.p.mission.tm[mnemonics[0]].rate_hz)
                if not isinstance(start, TimePoint):
                    raise InvalidInput(Problem(self.p.display, None, None, f"tm.{name}: the window start is not a date ({start!r})"))
                window = tm.window(mnemonics[0], start, duration, rate)
                self.tm_provenance[name] = {"phase": phase, "kind": "window", **window.provenance()}
                if len(mnemonics) > 1:  # a packet's fields, sampled together: (samples, mnemonics)
                    windows = [window] + [tm.window(m, start, duration, rate) for m in mnemonics[1:]]
                    odd = [(m, len(w.values)) for m, w in zip(mnemonics[1:], windows[1:]) if len(w.values) != len(window.values)]
                    if odd:
                        listed = ", ".join(f"{m} has {k}" for m, k in odd[:3]) + (f" (and {len(odd) - 3} more)" if len(odd) > 3 else "")
                        raise InvalidInput(Problem(self.p.display, None, None,
                            f"tm.{name}: the window's mnemonics must be sampled together: {mnemonics[0]} has "
                            f"{len(window.values)} samples in the window, {listed}: export them sampled together"))
                    for m, w in zip(mnemonics[1:], windows[1:]):
                        if not np.array_equal(w.times, window.times):  # same count, other dates: not one packet
                            k = int(np.flatnonzero(w.times != window.times)[0])
                            raise InvalidInput(Problem(self.p.display, None, None,
                                f"tm.{name}: {m} is not sampled with {mnemonics[0]} (sample {k}: "
                                f"{TimePoint(float(w.times[k]), w.base)} vs "
                                f"{TimePoint(float(window.times[k]), window.base)}): export them sampled together"))
                    return np.column_stack([np.asarray(w.values, dtype=float) for w in windows])
                return np.array(window.values, dtype=float)
            snap = spec["snapshot"]
            note = None
            if isinstance(snap, str):
                mode, at = snap, None
            elif "before_event" in snap:
                try:
                    mode, at = "before", self.tm_value(snap["before_event"], phase)
                    note = f"last sample before tm.{snap['before_event']}"
                except EventNotFound:
                    mode, at = "latest", None
                    note = f"tm.{snap['before_event']} is not in the TM yet: latest sample"
            else:
                mode, at = "at", self.evaluate(need.expressions["at"], f"tm.{name} snapshot date")
            samples = [tm.snapshot(m, mode, at) for m in mnemonics]
        except TimeBaseError as exc:
            raise TelemetryError(Problem(self.p.display, None, None, f"tm.{name}: {exc}")) from None
        self.tm_provenance[name] = {"phase": phase, "kind": "snapshot", "samples": [s.provenance() for s in samples]}
        if note:
            self.tm_provenance[name]["note"] = note
        values = [s.value for s in samples]
        if need.stype.kind == "number":
            values = [float(v) for v in values]
            return values[0] if len(values) == 1 else np.array(values)
        return values[0] if len(values) == 1 else values

    def load_tm(self, phases: list[str]) -> None:
        from fcp.tm.packets import read_tm_file  # a CSV or a CCSDS packet file (engine/tm/packets.py)

        cache: dict[Path, TmFile] = {}

        def read(path: Path) -> TmFile:
            if path not in cache:
                cache[path] = read_tm_file(path, self.p.mission, str(path), max_bytes=self.o.max_tm_bytes)
                self.tm_files[str(path)] = cache[path]
            return cache[path]

        for phase in phases:
            files = self.o.tm.get(phase) or self.o.tm.get(None)
            if files:
                self.tm_by_phase[phase] = Telemetry([read(Path(f)) for f in files])

    def simulate_tm(self, phase: str) -> None:
        """Dry run: the phase's TM from the procedure's simulator (written as CSV, read back)."""
        sim = self.p.simulation or {}
        if phase not in sim:
            return
        simulator = SIMULATORS[sim[phase]["simulator"]]
        arguments = {k: self.evaluate(v, f"simulation {phase} input '{k}'") for k, v in self.p.simulation_bindings.get(phase, {}).items()}
        arguments = self._coerce(simulator, arguments, self.p.display, f"simulator {simulator.name}")
        try:
            channels = simulator.call(arguments)["tm"]
        except AlgorithmInputError as exc:
            raise InvalidInput(Problem(self.p.display, None, None, f"simulation of phase '{phase}': {exc}")) from None
        mapping = sim["tm"]
        missing = [c for c in mapping.values() if c not in channels]
        if missing:
            raise InvalidInput(Problem(self.p.display, None, None,
                f"simulation of phase '{phase}': the simulator has no channel {', '.join(missing)} (channels: {', '.join(channels)})"))
        path = self.workdir / f"tm_simulated_{phase}.csv"
        columns = {m: channels[c] for m, c in mapping.items()}
        columns.update(self.simulated_tc_history(np.asarray(channels["obt"], dtype=float)))
        write_tm_csv(path, OBT, channels["obt"], columns)
        tm_file = read_tm_csv(path, self.p.mission.tm, f"tm_simulated_{phase}.csv")
        self.tm_files[tm_file.path] = tm_file
        self.simulated[phase] = path
        self.tm_by_phase[phase] = Telemetry([tm_file])

    def simulated_tc_history(self, obt: np.ndarray) -> dict[str, np.ndarray]:
        """Dry run: the ground's TC history (and the on-board acceptance reports) for the TCs
        stacked by the earlier phases, as a pass would record them: released one per second from
        the first sample of the phase's simulated TM, in stack order, each accepted 0.25 s later."""
        history = self.p.mission.tc_history
        pending = self.stack[self.released_in_simulation:]
        if history is None or not pending or obt.size == 0:
            return {}
        released = np.full(obt.size, "", dtype=object)
        accepted = np.full(obt.size, "", dtype=object)
        for k, entry in enumerate(pending):
            row = int(np.searchsorted(obt, obt[0] + k - 1e-9))
            ack = int(np.searchsorted(obt, obt[0] + k + 0.25 - 1e-9))
            if ack >= obt.size:
                break
            released[row], accepted[ack] = entry["id"], entry["id"]
        self.released_in_simulation = len(self.stack)
        out = {history: released}
        if self.p.mission.tc_accepted is not None:
            out[self.p.mission.tc_accepted] = accepted
        return out

    # -- plan -----------------------------------------------------------------------------------------
    def plan(self) -> tuple[list[str], set[str]]:
        """Phases to run and the ids of the steps of earlier phases recomputed for them."""
        phases = self.p.phases
        selected = self.o.phases or phases
        for phase in selected:
            if phase not in phases:
                raise InvalidInput(Problem("--phase", None, None, f"procedure {self.p.id} has no phase '{phase}' (phases: {', '.join(phases)})"))
        selected = [p for p in phases if p in selected]
        first = phases.index(selected[0])
        by_id = {s.id: s for s in self.p.steps}
        needed: set[str] = set()

        def step_refs(refs: set[str]) -> set[str]:
            out = set()
            for ref in refs:
                parts = ref.split(".")
                if parts[0] == "steps":
                    out.add(parts[1])
                elif parts[0] == "tm" and parts[1] in self.p.telemetry:
                    out |= step_refs(self.p.telemetry[parts[1]].refs)
            return out

        frontier = set()
        for step in self.p.steps:
            if step.phase in selected:
                frontier |= step_refs(step.refs)
        if self.o.dry_run and not self.o.tm:
            for phase in selected:
                frontier |= step_refs(self.p.simulation_refs.get(phase, set()))
            for phase in phases[:first]:
                frontier |= step_refs(self.p.simulation_refs.get(phase, set()))
        while frontier:
            sid = frontier.pop()
            step = by_id.get(sid)
            if step is None or step.phase in selected or sid in needed:
                continue
            if step.kind not in ("compute", "define"):
                raise InvalidInput(Problem("--phase", None, None,
                    f"phase {selected[0]} uses the result of {step.kind} step '{sid}' of phase {step.phase}: run from phase {step.phase}"))
            needed.add(sid)
            frontier |= step_refs(step.refs)
        return selected, needed

    # -- steps ----------------------------------------------------------------------------------------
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
        selected, recomputed = self.plan()
        waivers.refuse_inapplicable(p, self.o.waivers)  # before any TM is read: a waiver applies or is refused
        self.refuse_unknown_tm_phases()
        if not (self.o.dry_run and not self.o.tm):
            self.load_tm(p.phases)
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
                    elif index and p.phases[index - 1] in self.tm_by_phase:
                        self.tm_by_phase[phase] = self.tm_by_phase[p.phases[index - 1]]
                for step in p.steps:
                    if step.phase != phase:
                        continue
                    if phase in selected:
                        self.run_step(step, recomputed=False)
                    elif step.id in recomputed:
                        self.run_step(step, recomputed=True)
        except _Stop as stop:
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
                getattr(self, "do_" + step.kind)(step, record)
            finally:
                numerical = sorted({str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)})
                if numerical:
                    record["numerical_warnings"] = numerical
                for w in caught:  # anything else keeps its normal route
                    if not issubclass(w.category, RuntimeWarning):
                        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)

    def _inputs(self, step: Step, names) -> dict[str, Any]:
        out = {}
        for name in names:
            if name in step.compiled:
                out[name] = self.evaluate(step.compiled[name], f"step '{step.id}' input '{name}'")
        return out

    def _coerce(self, algorithm, arguments: dict, location: str, what: str) -> dict:
        """Arguments as the algorithm takes them: OBT dates as seconds (base checked), shapes checked."""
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

    def do_compute(self, step: Step, record: dict) -> None:
        algorithm = ALGORITHMS[step.spec["compute"]]
        arguments = self._inputs(step, algorithm.inputs)
        arguments = self._coerce(algorithm, arguments, step.location, f"step '{step.id}'")
        call_arguments = dict(arguments)
        if "progress" in inspect.signature(algorithm.function).parameters and sys.stderr.isatty():
            call_arguments["progress"] = _progress_bar(step.id)
        try:
            outputs = algorithm.call(call_arguments)
        except AlgorithmInputError as exc:
            raise InvalidInput(Problem(step.location, None, None, f"step '{step.id}' ({algorithm.name}): {exc}")) from None
        self.step_outputs[step.id] = outputs
        record.update(status="done", algorithm=algorithm.name,
                      inputs={k: {"binding": _source(step.compiled[k]), "value": _reportable(v), "unit": algorithm.inputs[k].unit} for k, v in arguments.items()},
                      outputs={k: {"value": _reportable(v), "unit": algorithm.outputs[k].unit} for k, v in outputs.items()})

    def do_define(self, step: Step, record: dict) -> None:
        # one by one: a define can use the defines above it in the same step
        outputs: dict = {}
        self.step_outputs[step.id] = outputs
        for name, expr in step.compiled.items():
            if name != "when":
                outputs[name] = self.evaluate(expr, f"step '{step.id}' define '{name}'")
        units = {name: str(st.unit) if st.unit is not None else None for name, st in step.outputs.items()}
        record.update(status="done", outputs={k: {"value": _reportable(v), "binding": _source(step.compiled[k]), "unit": units.get(k)} for k, v in outputs.items()})

    def do_check(self, step: Step, record: dict) -> None:
        spec = step.spec["check"]
        op = next(k for k in ("lt", "le", "gt", "ge", "eq", "ne", "between") if k in spec)
        value = self.evaluate(step.compiled["value"], f"check '{step.id}' value")
        limits = [self.evaluate(step.compiled[f"limit{i}"], f"check '{step.id}' limit") for i in range(2 if op == "between" else 1)]
        unit = spec.get("unit") or (str(step.outputs["value"].unit) if step.outputs["value"].unit is not None and not step.outputs["value"].literal else None)
        problem = nonfinite_problem(value, "value") or next(
            (p for p in (nonfinite_problem(limit, "limit") for limit in limits) if p), None)
        if problem:  # NaN compares false to everything, so `ne` would pass it: never judge one
            passed, worst, margin = False, value, None
        else:
            passed, worst, margin = _compare(value, op, limits)
        check = {"id": step.id, "phase": step.phase, "title": step.title, "severity": step.spec.get("severity", "hold"),
                 "expression": spec["value"], "value": value, "worst": worst, "comparison": op,
                 "limit": limits if op == "between" else limits[0], "unit": unit, "margin": margin,
                 "passed": passed, "why": step.spec.get("why"), "location": step.location}
        if problem:
            check["problem"] = problem
        self._judge(step, check, record)
        self.step_outputs[step.id] = {"passed": passed, "value": value}

    def _judge(self, step: Step, check: dict, record: dict) -> None:
        check["status"] = "passed" if check["passed"] else "failed"
        # a NaN or inf is no value at all: no reason makes it one, so it cannot be waived; only check
        # and verify steps are waivable, a TC range check (kind tc) never is (engine/run/waivers.py)
        if not check["passed"] and check["id"] in self.o.waivers and check.get("problem"):
            check["waiver_refused"] = f"{check['problem']}: a non-finite value cannot be waived"
        elif not check["passed"] and step.kind in waivers.WAIVABLE_KINDS and check["id"] in self.o.waivers:
            check["status"] = "waived"
            check["waiver"] = {"reason": self.o.waivers[check["id"]], "operator": self.o.operator}
        self.checks.append(check)
        record.update(status=check["status"], check=check)
        if check["status"] == "failed" and check["severity"] == "hold":
            raise _Stop(check)

    def do_tc(self, step: Step, record: dict) -> None:
        command = self.p.mission.commands[step.spec["tc"]]
        parameters = []
        for p in command.parameters:
            value = self.evaluate(step.compiled[p.name], f"TC {command.name} parameter '{p.name}'")
            if p.shape:
                parameters.append(self._array_parameter(step, record, command, p, value))
                continue
            if isinstance(value, np.ndarray) and value.shape == ():
                value = float(value)
            if p.type in ("float", "integer"):
                value = float(value)
                if not math.isfinite(value):  # a failed hold check of its own, never encoded
                    self._judge(step, _nonfinite_tc_check(step, command, p, value, nonfinite_problem(value, "value")), record)
                low = p.minimum if p.minimum is not None else -math.inf
                high = p.maximum if p.maximum is not None else math.inf
                if not low <= value <= high:
                    check = {"id": f"{step.id}.{p.name}.range", "phase": step.phase,
                             "title": f"TC {command.name} parameter {p.name} within its range", "severity": "hold",
                             "expression": _source(step.compiled[p.name]), "value": value, "worst": value,
                             "comparison": "between", "limit": [p.minimum, p.maximum], "unit": str(p.unit),
                             "margin": min(value - low, high - value), "passed": False,
                             "why": p.range_source or "range of the TC database", "location": step.location}
                    self._judge(step, check, record)
            if p.type == "integer" and float(value).is_integer():
                value = int(value)  # shown and archived as an integer
            try:
                encoded = encode(int(value) if p.type == "integer" else value, p.encoding, p.values)
            except (EncodingError, AlgorithmInputError) as exc:
                raise InvalidInput(Problem(step.location, None, None, f"TC {command.name} parameter '{p.name}': {exc}")) from None
            parameters.append({"name": p.name, "value": value, "unit": str(p.unit), "description": p.description,
                               "binding": _source(step.compiled[p.name]), **{k: v for k, v in encoded.items() if k != "value"},
                               "value_sent": encoded["value"]})
        release = None
        if "release" in step.compiled:
            release = self.evaluate(step.compiled["release"], f"TC {command.name} release")
        entry = {"order": len(self.stack) + 1, "step": step.id, "phase": step.phase, "command": command.name,
                 "id": command.id, "description": command.description,
                 "service": {"type": command.service[0], "subtype": command.service[1]} if command.service else None,
                 "apid": command.apid,
                 "release": release, "parameters": [uplinked(p) for p in parameters], "go_no_go": step.spec.get("go_no_go")}
        if command.critical:  # only on critical commands, so that the stacks of the others keep their hash
            entry["critical"] = {"reason": command.critical_reason}
        self.stack.append(entry)
        self.step_outputs[step.id] = {}
        record.update(status="stacked", tc=entry)
        if step.verifiers:  # the report and checklists show them; fcp execute judges them
            record["verifiers"] = [v.to_json() for v in step.verifiers.values()]

    def _array_parameter(self, step: Step, record: dict, command, p, value) -> dict:
        """An array TC parameter: shape checked, every element range-checked and encoded."""
        array = np.asarray(value, dtype=float)
        where = f"TC {command.name} parameter '{p.name}'"
        if array.ndim != len(p.shape) or any(e is not None and e != f for f, e in zip(array.shape, p.shape)):
            raise InvalidInput(Problem(step.location, None, None, f"{where}: expected shape {p.shape}, got {array.shape}"))
        if not np.all(np.isfinite(array)):  # a failed hold check of its own, never encoded
            self._judge(step, _nonfinite_tc_check(step, command, p, array, nonfinite_problem(array, "value")), record)
        low = p.minimum if p.minimum is not None else -math.inf
        high = p.maximum if p.maximum is not None else math.inf
        if array.size and (array.min() < low or array.max() > high):
            margins = np.minimum(array - low, high - array)
            k = int(np.argmin(margins))
            check = {"id": f"{step.id}.{p.name}.range", "phase": step.phase,
                     "title": f"TC {command.name} parameter {p.name} within its range", "severity": "hold",
                     "expression": _source(step.compiled[p.name]), "value": array, "worst": float(array.flat[k]),
                     "comparison": "between", "limit": [p.minimum, p.maximum], "unit": str(p.unit),
                     "margin": float(margins.flat[k]), "passed": False,
                     "why": p.range_source or "range of the TC database", "location": step.location}
            self._judge(step, check, record)
        flat = array.ravel()
        try:
            if p.encoding == "mil1750a32":
                from fcp.algorithms.mil1750a import encode1750_array, fvalue1750

                _, _, words = encode1750_array(flat)
                raw = [int(w) for w in words]
                hexes = [f"0x{w:08X}" for w in raw]
                sent = np.asarray(fvalue1750(flat), dtype=float).tolist()
            else:
                items = [encode(int(v) if p.type in ("integer", "boolean") else v, p.encoding, p.values) for v in flat]
                raw = [e["raw"] for e in items]
                hexes = [e["hex"] for e in items]
                sent = [e["value"] for e in items]
        except (EncodingError, AlgorithmInputError) as exc:
            raise InvalidInput(Problem(step.location, None, None, f"{where}: {exc}")) from None
        shape = array.shape
        reshape = (lambda xs: np.asarray(xs, dtype=object).reshape(shape).tolist()) if len(shape) > 1 else (lambda xs: list(xs))
        if p.type == "integer" and np.all(array == np.round(array)):
            array = array.astype(np.int64)  # shown and archived as integers
        return {"name": p.name, "value": array, "unit": str(p.unit), "description": p.description,
                "binding": _source(step.compiled[p.name]), "encoding": p.encoding, "shape": list(shape),
                "raw": reshape(raw), "hex": reshape(hexes), "value_sent": reshape(sent)}

    def do_procedure(self, step: Step, record: dict) -> None:
        """Run the sub-procedure with its bound parameters on this phase's TM; its TCs join this
        stack, its checks these checks (ids prefixed with the call step's id)."""
        child = self.p.calls[step.id]
        values = {}
        for name in child.parameters:
            if name in step.compiled:
                values[name] = self.evaluate(step.compiled[name], f"step '{step.id}' parameter '{name}'")
        options = RunOptions(params={}, phases=None, waivers={k.split(".", 1)[1]: v for k, v in self.o.waivers.items()
                                                               if k.startswith(step.id + ".")},
                             dry_run=self.o.dry_run, operator=self.o.operator)
        sub = Runner(child, options)
        shutil.rmtree(sub.workdir, ignore_errors=True)  # the caller's folder serves: no empty fcp-run-* left
        sub.workdir = self.workdir
        sub.preset_params = values
        sub.outer_ids = self.outer_ids + [e["id"] for e in self.stack]  # its releases follow ours in the TC history
        phase_tm = self.tm_by_phase.get(self.current_phase)
        if phase_tm is not None:
            sub.tm_by_phase = {phase: phase_tm for phase in child.phases}
        stopped = None
        try:
            sub.params = sub.resolve_preset()
            for phase in child.phases:
                sub.current_phase = phase
                for inner in child.steps:
                    if inner.phase == phase:
                        sub.run_step(inner, recomputed=False)
        except _Stop as stop:
            stopped = stop.record
        for entry in sub.stack:
            self.stack.append({**entry, "order": len(self.stack) + 1, "step": f"{step.id}.{entry['step']}",
                               "via": child.id})
        for check in sub.checks:
            merged = {**check, "id": f"{step.id}.{check['id']}", "via": child.id}
            self.checks.append(merged)
        for name, info in sub.tm_provenance.items():
            self.tm_provenance[f"{step.id}.{name}"] = info
        outputs = {name: sub.evaluate(expr, f"{child.id} output '{name}'") for name, expr in child.outputs.items()} if stopped is None else {}
        self.step_outputs[step.id] = outputs
        record.update(status="stopped" if stopped else "done", procedure=child.id, version=child.version,
                      parameters={k: {"value": v, "binding": _source(step.compiled[k])} for k, v in values.items()},
                      outputs={k: {"value": v, "unit": str(child.output_types[k].unit) if child.output_types[k].unit else None}
                               for k, v in outputs.items()},
                      substeps=sub.step_records)
        if stopped is not None:
            raise _Stop({**stopped, "id": f"{step.id}.{stopped['id']}"})

    def resolve_preset(self) -> dict[str, tuple[Any, str]]:
        """Parameters given by a calling procedure (already typed values), then defaults."""
        from fcp.language.params import ParameterValueError, coerce_parameter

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

    def do_manual(self, step: Step, record: dict) -> None:
        self.step_outputs[step.id] = {}
        record.update(status="manual", action=step.spec["manual"], expect=step.spec.get("expect"))

    def do_wait(self, step: Step, record: dict) -> None:
        self.step_outputs[step.id] = {}
        wait_s = float(self.evaluate(step.compiled["wait"], f"wait '{step.id}'"))
        if not (math.isfinite(wait_s) and wait_s >= 0):
            raise InvalidInput(Problem(step.location, None, None, f"wait step '{step.id}': the duration is {wait_s:g} s: expected a finite duration >= 0 s"))
        record.update(status="manual", wait_s=wait_s)

    def do_verify(self, step: Step, record: dict) -> None:
        spec = step.spec["verify"]
        op = next(k for k in ("eq", "ne", "lt", "le", "gt", "ge") if k in spec)
        test_fn, symbol = _OPS[op]
        limit = spec[op]
        within = float(self.evaluate(step.compiled["within"], f"verify '{step.id}' within")) if "within" in step.compiled else None
        after = self.evaluate(step.compiled["after"], f"verify '{step.id}' after") if "after" in step.compiled else None
        condition = f"{spec['tm']} {symbol} {limit}"
        check = {"id": step.id, "phase": step.phase, "title": step.title, "severity": step.spec.get("severity", "hold"),
                 "expression": condition, "comparison": "within", "unit": "s", "limit": within, "why": step.spec.get("why"),
                 "location": step.location}
        tm = self.telemetry(self.current_phase)  # a clear message when the phase has no TM
        # 'within' counts from 'after' or from the release of the TC the step follows (never from
        # the first sample of a TM file); the condition is looked for from that moment on
        reference = after if after is not None else self.release_of(step.follows_tc, step) if within is not None else None
        if reference is not None:
            check["reference"] = reference
            if after is None:
                check["counted_from"] = f"release of step {step.follows_tc}"
        try:
            sample = tm.event(spec["tm"], lambda v: test_fn(v, limit), f"verify '{step.id}': {condition}",
                              after if after is not None else reference)
        except TelemetryError as exc:
            if "never seen" not in str(exc):
                raise
            check.update(value=None, worst=None, margin=None, passed=False, seen=None)
            self._judge(step, check, record)
            self.step_outputs[step.id] = {"passed": False, "time": None}
            return
        elapsed = sample.time - reference if reference is not None else None
        passed = within is None or elapsed <= within
        check.update(value=elapsed, worst=elapsed, margin=None if within is None else within - elapsed,
                     passed=passed, seen=sample.provenance())
        self._judge(step, check, record)
        self.step_outputs[step.id] = {"passed": passed, "time": sample.time}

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
        from fcp.tm.tc_history import releases_in_tm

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
        out = []
        self.current_step = None
        for plot in self.p.plots:
            exprs = self.p.plot_exprs[plot["id"]]
            needed = {ref.split(".")[1] for ref in self.p.plot_refs[plot["id"]] if ref.startswith("steps.")}
            if not all(s in self.step_outputs and self.step_outputs[s] for s in needed):
                continue
            data = {k: np.asarray(self.evaluate(v, f"plot '{plot['id']}' {k}"), dtype=float) for k, v in exprs.items()}
            out.append({"id": plot["id"], "title": plot["title"], "x": data["x"], "y": data["y"],
                        "markers": data.get("markers"), "xlabel": plot["x"].get("label", ""),
                        "ylabel": plot["y"].get("label", ""), "labels": plot["y"].get("labels"), "xlim": plot.get("xlim"),
                        "z": data.get("z"), "zlabel": (plot.get("z") or {}).get("label", ""),
                        "points": (data["points_x"], data["points_y"]) if "points_x" in data else None})
        return out

    def result(self, selected: list[str], stopped: dict | None, plots: list[dict]) -> RunResult:
        p = self.p
        header = {"id": p.id, "title": p.title if hasattr(p, "title") else p.raw["title"], "version": p.version,
                  "mission": p.mission.name, "spacecraft": p.mission.spacecraft, "sha256": p.sha256,
                  "file": Path(p.display).name}
        stack = None
        if stopped is None:
            body = {"procedure": header, "dry_run": self.o.dry_run, "phases": selected,
                    "parameters": {k: v for k, (v, _) in self.params.items()}, "commands": self.stack}
            try:
                body = canonical.plain(body)
                digest = canonical.sha256(body)
            except canonical.NotCanonical as exc:  # checks catch TC values; this is the last guard
                raise InvalidInput(Problem(p.display, None, None, f"cannot write the TC stack: {exc}")) from None
            stack = {"schema": "fcp/tc_stack", "schema_version": SCHEMA_VERSION, **body, "sha256": digest}
        used_sc = sorted({".".join(ref.split(".")[1:]) for s in p.steps for ref in s.refs if ref.startswith("sc.")}
                         | {".".join(ref.split(".")[1:]) for n in p.telemetry.values() for ref in n.refs if ref.startswith("sc.")})
        sc_entries = {}
        for dotted in used_sc:
            for path, entry in p.mission.sc_entries.items():
                joined = ".".join(path)
                if joined == dotted or joined.startswith(dotted + "."):
                    sc_entries[joined] = {"value": entry.value, "unit": str(entry.unit), "source": entry.source,
                                          "representative": entry.representative, "location": entry.location}
        status = "stopped" if stopped else "completed"
        exit_code = EXIT_HOLD if stopped else EXIT_OK
        warnings = [c for c in self.checks if c["status"] == "failed" and c["severity"] == "warn"]
        report = {
            "schema": "fcp/report", "schema_version": SCHEMA_VERSION,
            "procedure": header, "dry_run": self.o.dry_run, "phases": selected, "status": status, "exit_code": exit_code,
            "stopped_by": None if not stopped else {"check": stopped["id"], "value": stopped["worst"], "limit": stopped["limit"],
                                                    "unit": stopped["unit"], "margin": stopped["margin"]},
            "operator": self.o.operator,
            "parameters": {k: {"value": v, "source": src, "unit": str(p.parameters[k].unit)} for k, (v, src) in self.params.items()},
            "telemetry": {"files": [f.provenance() for f in self.tm_files.values()], "items": self.tm_provenance,
                          "simulated": sorted(self.simulated)},
            "spacecraft": sc_entries,
            "steps": self.step_records,
            "checks": self.checks,
            "waivers": waivers.waiver_records(self.o.waivers, self.o.operator, self.checks, self.step_records),
            "warnings": [c["id"] for c in warnings],
            "time_scale_warnings": [],  # filled by run(), once every date has been read
            "tc_stack_sha256": stack["sha256"] if stack else None,
            "plots": [f"plots/{pl['id']}.png" for pl in plots],
            "approval": self.o.approval if self.o.approval is not None else _not_checked(p),
        }
        report = canonical.plain(report, nonfinite="text")  # a NaN check value is shown as "NaN"
        return RunResult(p, report, stack, plots, dict(self.simulated), exit_code, stopped, self.workdir)


def _not_checked(procedure: Procedure) -> dict:
    from fcp.run.approvals import not_checked

    return not_checked(procedure)


REPORT_ARRAY_LIMIT = 20_000  # elements; larger arrays are summarised in the report


def _reportable(value):
    """A value as the report keeps it: arrays up to REPORT_ARRAY_LIMIT elements in full, larger
    ones (a year of ephemerides) as shape, range and SHA-256 of their bytes, so the report stays
    readable and still identifies the data exactly."""
    if isinstance(value, np.ndarray) and value.size > REPORT_ARRAY_LIMIT and value.dtype.kind in "fiu":
        data = np.ascontiguousarray(value, dtype=np.float64)
        import hashlib

        return {"summary": "array too large to list", "shape": list(value.shape), "min": float(data.min()),
                "max": float(data.max()), "sha256_float64": hashlib.sha256(data.tobytes()).hexdigest()}
    return value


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


def _source(value: Any) -> Any:
    return value.source if isinstance(value, Compiled) else canonical.plain(value, nonfinite="text")


def nonfinite_problem(value, what: str) -> str | None:
    """``"value is NaN"``, ``"value is +inf"``, ``"value has NaN at [2]"`` when a number or numeric
    array holds a NaN or infinity; None otherwise (also for strings, dates, booleans)."""
    if isinstance(value, (str, bool, TimePoint)) or value is None:
        return None
    try:
        array = np.asarray(value)
    except (ValueError, TypeError):
        return None
    if array.dtype.kind not in "fc":
        return None
    bad = ~np.isfinite(array)
    if not bad.any():
        return None
    first = np.unravel_index(int(np.argmax(bad)), array.shape) if array.ndim else ()
    word = canonical.nonfinite_word(float(np.real(array[first] if array.ndim else array)))
    if array.ndim == 0 or array.size == 1:
        return f"{what} is {word}"
    return f"{what} has {word} at [{', '.join(str(int(i)) for i in first)}] ({int(bad.sum())} of {array.size} elements not finite)"


def _nonfinite_tc_check(step: Step, command, p, value, problem: str) -> dict:
    """The failed check of a TC parameter whose value is NaN or inf (not encodable, not waivable)."""
    return {"id": f"{step.id}.{p.name}.range", "phase": step.phase,
            "title": f"TC {command.name} parameter {p.name} within its range", "severity": "hold",
            "expression": _source(step.compiled[p.name]), "value": value, "worst": value,
            "comparison": "between", "limit": [p.minimum, p.maximum], "unit": str(p.unit),
            "margin": None, "passed": False, "problem": problem,
            "why": p.range_source or "range of the TC database", "location": step.location}


def _compare(value, op: str, limits: list) -> tuple[bool, Any, float | None]:
    """(passed, worst element, margin) of ``value op limit``; margin > 0 means inside."""
    if op in ("eq", "ne"):
        fn = _OPS[op][0]
        passed = bool(np.all(fn(np.asarray(value), limits[0]))) if not isinstance(value, str) else bool(fn(value, limits[0]))
        return passed, value, None
    array = np.asarray(value, dtype=float)
    if op == "between":
        low, high = float(limits[0]), float(limits[1])
        margins = np.minimum(array - low, high - array)
        k = int(np.argmin(margins)) if margins.size > 1 else 0
        worst = float(array.flat[k])
        return bool(np.all((array >= low) & (array <= high))), worst, float(margins.flat[k])
    limit = float(limits[0])
    if op in ("lt", "le"):
        worst = float(np.max(array))
        margin = limit - worst
    else:
        worst = float(np.min(array))
        margin = worst - limit
    passed = bool(_OPS[op][0](worst, limit))
    return passed, worst, margin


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
