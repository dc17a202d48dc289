"""``fcp execute``: a procedure executed step by step with the operator, against TM.

The steps are walked in checklist order, each executed by its kind (fcp.language.steps) against
the :class:`Executor`, the kinds' OperatorContext; ground processing (compute, define, check,
verify) is done by the runner of ``fcp run`` (engine/run/runner.py: the same values, the same
checks), step by step, when its TM is there. The operator answers (engine/operations/answers.py)
at each TC release, manual action, Go/No-Go point and failed warn check: go, no-go (reason), skip
(reason: a deviation), hold, abort, comment. fcp never uplinks: a *release* is the operator's act
on the uplink system; fcp records its UTC time and its TM time (OBT) and judges the TC's verifiers
(engine/operations/verifiers.py) in their windows counted from it, on TM time.

Every event is appended to the run archive as it happens, one committed transaction each
(engine/operations/journal.py, engine/run/archive.py ``asrun``), so that a kill loses nothing that
was confirmed. ``--resume RUN`` walks the procedure again from the start, replaying the recorded
events (answers are not asked again, recorded outcomes stand) and continues where the record ends:
what was pending (a release without its verifier outcome) is verified on the TM read again.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, NoReturn

from fcp.run import interrupts
from fcp.operations.answers import FileAnswers, InteractiveAnswers
from fcp.operations.console import Console, utc_now
from fcp.operations.journal import Journal, describe_event
from fcp.errors import EXIT_HOLD, EXIT_OK, InvalidInput, Problem, TelemetryError, UsageError
from fcp.tm.packets import is_packet_file
from fcp.language.checks import CheckResult, Stop
from fcp.language.display import format_value
from fcp.language.steps import kind_of
from fcp.run.run_report import RunResult
from fcp.run.runner import RunOptions, Runner
from fcp.language.timebase import TimePoint
from fcp.tm.tm_source import RecordedTm, TmSource, live_packet_source, live_source
from fcp.language.verifiers import OnFail, Outcome
from fcp.operations.verifiers import judge
from fcp.tm.tc_history import releases_in_tm, tm_head

ANSWERS = ("go", "no-go", "skip", "hold", "abort", "comment")
VERIFIER_ANSWERS = ("retry", "continue", "abort", "comment")
POLL_S = 0.25  # live TM: how often a pending window or missing input is looked at again


class Ended(Exception):
    """The execution ends before its last step (no-go, abort, contingency)."""

    def __init__(self, status: str, step: str | None, reason: str):
        self.status, self.step, self.reason = status, step, reason


@dataclass
class ExecuteOptions:
    run: RunOptions
    procedure_arg: str
    tm_live: Path | None = None
    answers: Path | None = None
    resume: int | None = None
    out: Path | None = None
    archive: Path | None = None
    allow_unapproved: bool = False


# -- the executor -----------------------------------------------------------------------------------
@dataclass
class Executor:
    runner: Runner
    journal: Journal
    answers: Any
    console: Console
    sources: dict[str, TmSource]
    live: TmSource | None
    stopped: CheckResult | None = None
    tm_time: float | None = None  # the OBT the execution has reached in TM
    position: int = 0
    total: int = 0
    skipped_tcs: set = field(default_factory=set)

    @property
    def p(self):
        return self.runner.p

    @property
    def stack(self) -> list[dict]:
        return self.runner.stack

    # -- TM ----------------------------------------------------------------------------------------
    def pass_source(self, phase: str) -> TmSource | None:
        return self.live or self.sources.get(phase)

    def refresh_tm(self, phase: str) -> None:
        source = self.sources.get(phase) or self.live  # a phase without recorded TM reads the live TM
        if source is not None:
            self.runner.tm.by_phase[phase] = source.poll()
        if self.live is not None:
            head = tm_head(self.live.poll())
            if head is not None:
                self.tm_time = head.seconds
        self.console.obt = self.tm_time

    def obt_now(self) -> float | None:
        return self.tm_time

    def advance(self, seconds: float | None) -> None:
        if seconds is not None and (self.tm_time is None or seconds > self.tm_time):
            self.tm_time = seconds
            self.console.obt = seconds

    # -- the terminal and the as-run log ----------------------------------------------------------
    def line(self, text: str = "", *styles: str) -> None:
        self.console.line(text, *styles)

    def event(self, kind: str, step, data: dict) -> dict:
        return self.journal.event(kind, step.id, data, self.obt_now())

    # -- asking ------------------------------------------------------------------------------------
    def ask(self, step, prompt: str, choices=ANSWERS, need_by: bool = False, confirm_id: str | None = None) -> dict:
        """The operator's answer (comments and holds recorded and asked again)."""
        while True:
            event = self.journal.recorded_next("answer", step.id)
            if event is not None:
                answer = event["data"]
            else:
                answer = {"prompt": prompt, **self.answers.get(step.id, prompt, choices, need_by, confirm_id)}
                self.journal.append("answer", step.id, answer, self.obt_now())
            if answer["answer"] == "comment":
                self.console.line(f"  comment recorded: {answer.get('text')}", "dim")
                continue
            if answer["answer"] == "hold":
                self.console.line(f"  ON HOLD at step {step.id}: answer again to go on", "yellow")
                continue
            return answer

    def end_on(self, step, answer: dict) -> None:
        """no-go and abort end the execution; skip is a deviation."""
        if answer["answer"] == "no-go":
            raise Ended("no-go", step.id, f"NO-GO at {step.id}: {answer.get('reason')}"
                        + (f" (flight director {answer['by']})" if answer.get("by") else ""))
        if answer["answer"] == "abort":
            raise Ended("aborted", step.id, f"aborted by the operator at {step.id}")

    def deviation(self, step, reason: str) -> None:
        self.journal.event("deviation", step.id, {"reason": reason}, self.obt_now())
        self.console.line(f"  DEVIATION recorded: {reason}", "yellow")

    def contingency(self, step, trigger: str) -> None:
        declared = {c["id"]: c for c in self.p.raw.get("contingencies", [])}
        crp = step.spec.get("contingency")
        if crp is None:
            return
        info = declared.get(crp, {})
        self.journal.event("contingency", step.id, {"id": crp, "title": info.get("title"), "when": info.get("when"),
                                                    "trigger": trigger}, self.obt_now())
        self.console.line(f"  CONTINGENCY {crp}: {info.get('title')}", "red")
        self.console.line(f"    when: {info.get('when')}", "red")
        self.console.line(f"    entered: {trigger}", "red")
        folder = self.p.mission.folder / f"{crp}.yaml"
        if folder.is_file():
            self.console.line(f"    {crp} is a procedure of the mission: fcp execute {crp}", "red")

    # -- the walk ----------------------------------------------------------------------------------
    def run(self, selected: list[str], recomputed: set[str]) -> None:
        steps = [s for s in self.p.steps if s.phase in selected]
        self.total = len(steps)
        for phase in self.p.phases:
            self.runner.current_phase = phase
            for step in self.p.steps:
                if step.phase != phase:
                    continue
                if phase in selected:
                    self.position += 1
                    self.step(step)
                elif step.id in recomputed:
                    self.refresh_tm(phase)
                    self.runner.run_step(step, recomputed=True)

    def show(self, step) -> None:
        c = self.console
        c.status = f"{self.position}/{self.total} {step.id}"
        c.line()
        c.line(f"== {self.position}/{self.total} [{step.phase}] {step.number}. {step.title}", "bold", "cyan")
        c.line(f"   step {step.id} ({step.kind})", "dim")
        self.journal.event("shown", step.id, {"number": step.number, "title": step.title, "kind": step.kind,
                                              "phase": step.phase}, self.obt_now())

    def run_with_tm(self, step) -> dict:
        """The runner's step on the TM there now; with live TM, wait for what it needs."""
        kind = kind_of(step)
        while True:
            self.refresh_tm(step.phase)
            records, checks = len(self.runner.step_records), len(self.runner.checks)
            source = self.sources.get(step.phase) or self.live
            live = source is not None and not source.final
            head = lambda: tm_head(source.poll())  # noqa: E731 - read only when the window matters
            try:
                self.runner.run_step(step, recomputed=False)
                check = self.runner.step_records[-1].get("check")
                if not (live and kind.still_pending(check, head)):
                    return self.runner.step_records[-1]
                note = f"{check.expression} not seen yet"
            except Stop as stop:
                if not (live and kind.still_pending(stop.record, head)):
                    raise
                note = f"{stop.record.expression} not seen yet"
            except TelemetryError as exc:
                if not live:
                    raise
                note = str(exc)
            # live TM: what the step needs has not come yet; undo the attempt and look again
            del self.runner.step_records[records:]
            del self.runner.checks[checks:]
            self.console.line(f"  waiting for TM: {note}", "dim")
            time.sleep(POLL_S)

    def step(self, step) -> None:
        self.show(step)
        kind_of(step).execute(step, self)

    def ground(self, step) -> dict:
        """The step run on the ground (fcp.language.steps.base.OperatorContext): its record; a
        failed hold check ends the execution."""
        try:
            return self.run_with_tm(step)
        except Stop as stop:
            self.hold_failed(step, stop.record)

    def skipped(self, step, record: dict, say: bool = True) -> bool:
        if record.get("status") != "skipped":
            return False
        self.journal.event("skipped", step.id, {}, self.obt_now())
        if say:
            self.console.line("   skipped: its when: condition is false", "dim")
        return True

    def go_no_go(self, step) -> bool:
        if not step.spec.get("go_no_go"):
            return True
        self.console.line(f"   GO / NO-GO: {step.spec['go_no_go']}", "magenta")
        answer = self.ask(step, "flight director decision", ("go", "no-go", "hold", "abort", "comment"), need_by=True)
        self.end_on(step, answer)
        return True

    def hold_failed(self, step, check: CheckResult) -> NoReturn:
        self.journal.event(kind_of(step).check_event, step.id, check.asrun_data(), self.obt_now())
        text = f"hold {step.kind} {step.id} failed: {check.text()}"
        self.console.line(f"   FAILED {text}", "red")
        self.stopped = check
        self.contingency(step, text)
        raise Ended("contingency" if step.spec.get("contingency") else "stopped", step.id, text)

    # -- TCs -------------------------------------------------------------------------------------
    def show_tc(self, entry: dict, verifiers) -> None:
        c = self.console
        c.line(f"   TC {entry['order']} {entry['id']} {entry['command']}: {entry['description']}", "bold")
        for p in entry["parameters"]:
            words = p.get("hex")
            c.line(f"     {p['name']} = {format_value(p['value'])} {p['unit']}"
                   + (f"  [{p.get('encoding')} {format_value(words)}]" if words else "") + f"  <- {p['binding']}")
        if entry.get("critical"):
            c.line(f"   CRITICAL COMMAND: {entry['critical']['reason']}", "red")
        for v in verifiers:
            c.line(f"   verifier {v.describe()}", "dim")

    def release(self, step, entry: dict, verifiers, attempt: int = 0) -> None:
        prompt = f"release {entry['id']}" + (f" (retry {attempt})" if attempt else "")
        while True:
            answer = self.ask(step, prompt, confirm_id=entry["id"] if entry.get("critical") else None)
            self.end_on(step, answer)
            if answer["answer"] == "skip":
                self.skipped_tcs.add(step.id)
                self.deviation(step, f"TC {entry['id']} not released (step {step.id} skipped): {answer.get('reason')}")
                return
            if entry.get("critical") and str(answer.get("confirm", "")).strip() != entry["id"]:
                self.journal.event("release_refused", step.id, {"id": entry["id"], "typed": str(answer.get("confirm", ""))},
                                   self.obt_now())
                self.console.line(f"   REFUSED: {entry['id']} is critical; type its identifier exactly to release it "
                                  f"(typed '{answer.get('confirm', '')}')", "red")
                continue
            break
        release = self.release_time(step, entry)
        event = self.journal.event("release", step.id, {"id": entry["id"], "command": entry["command"],
                                                        "order": entry["order"], "attempt": attempt, **release},
                                   release["release"]["seconds"])
        data = event["data"]
        when = TimePoint(float(data["release"]["seconds"]), data["release"]["base"])
        self.runner.releases[step.id] = when
        self.advance(when.seconds)
        self.console.line(f"   RELEASED {entry['id']} at {when} ({data['obt_source']})", "green")
        self.verify_tc(step, entry, verifiers, when, attempt)

    def release_time(self, step, entry: dict) -> dict:
        """The TM time of a release just confirmed by the operator: the TC history sample of the
        TC in the TM if it shows it already, else (live TM) the TM time reached at the answer."""
        source = self.pass_source(step.phase)
        history = self.p.mission.tc_history
        tm = source.poll() if source is not None else None
        if tm is not None and history is not None:
            ids = self.runner.outer_ids + [e["id"] for e in self.runner.stack[:entry["order"]]]
            found = releases_in_tm(tm, history, ids)[-1]
            if found is not None:
                return {"release": found["time"].to_json(), "obt_source": f"TC history {history}, {found['file']}:{found['line']}"}
        if source is not None and not source.final:
            head = tm_head(tm) if tm is not None else None
            if head is not None:
                return {"release": head.to_json(), "obt_source": "TM time at the answer (live TM)"}
        raise TelemetryError(Problem(source.label if source else "--tm", None, None,
            f"the release of {entry['id']} (step {step.id}) is not in the TC history {history} of the recorded TM: "
            "a rehearsal on recorded TM needs the TC history of the pass (or give the live TM with --tm-live)"))

    def verify_tc(self, step, entry: dict, verifiers, release: TimePoint, attempt: int) -> None:
        source = self.pass_source(step.phase)
        for verifier in verifiers:
            event = self.journal.recorded_next("verifier", step.id)
            if event is None:
                while True:
                    outcome = judge(verifier, source.poll(), release, source.final)
                    if outcome["outcome"] != Outcome.PENDING.value:
                        break
                    self.console.line(f"   waiting: {verifier.condition} until {outcome['window'][1]['seconds']:.3f}", "dim")
                    time.sleep(POLL_S)
                outcome = {**outcome, "on_fail": verifier.on_fail.value}
                event = self.journal.append("verifier", step.id, outcome, self.obt_now())
            result = event["data"]
            seen = result.get("seen", {}).get("seconds")
            self.advance(seen if seen is not None else result["window"][1]["seconds"])
            passed = result["outcome"] == Outcome.PASSED.value
            self.console.line(f"   verifier {describe_event(event).removeprefix('verifier ')}", "green" if passed else "red")
            if passed:
                continue
            trigger = f"{entry['id']} verifier {verifier.stage} ({verifier.condition}) {result['outcome']}"
            action = verifier.on_fail
            if action is OnFail.ASK:
                answer = self.ask(step, f"verifier {verifier.stage} failed", VERIFIER_ANSWERS)
                action = {"retry": OnFail.RETRY, "continue": OnFail.CONTINUE, "abort": OnFail.ABORT}[answer["answer"]]
                if action is OnFail.CONTINUE:
                    self.deviation(step, f"{trigger}; continued: {answer.get('reason') or 'operator decision'}")
                    continue
                if action is OnFail.RETRY:
                    return self.release(step, entry, verifiers, attempt + 1)
            if action is OnFail.CONTINUE:
                self.deviation(step, f"{trigger}; on_fail continue")
                continue
            if action is OnFail.RETRY and (verifier.on_fail is not OnFail.RETRY or attempt < verifier.retries):
                return self.release(step, entry, verifiers, attempt + 1)
            self.contingency(step, trigger)
            raise Ended("contingency" if step.spec.get("contingency") else "aborted", step.id, f"{trigger}: aborted")


# -- the command ------------------------------------------------------------------------------------
def execute_command(o: ExecuteOptions) -> int:
    """``fcp execute``: returns the exit code (0 completed, 3 stopped: no-go, abort, contingency)."""
    from fcp.run import artefacts
    from fcp.run import run_commit
    from fcp.run.archive import EXECUTING, RunArchive
    from fcp.language.procedure_files import resolve_procedure
    from fcp.language.procedure import load_procedure

    store = RunArchive(o.archive)
    console = Console()
    recorded: list[dict] = []
    if o.resume is not None:
        row = store.get(o.resume)
        if row.state != EXECUTING:
            raise InvalidInput(Problem(f"--resume {o.resume}", None, None,
                f"run {o.resume} is not an execution under way (state {row.state}, status {row.status}): nothing to resume"))
        if run_commit.process_alive(row.pid, row.host) and row.pid != os.getpid():
            raise InvalidInput(Problem(f"--resume {o.resume}", None, None,
                f"run {o.resume} is being executed by process {row.pid} on {row.host}: stop it first"))
        recorded = store.asrun(o.resume)
        start = recorded[0]["data"]
        if o.run.params or o.run.params_file or o.run.waivers or o.run.tm or o.tm_live or o.out or o.run.phases:
            raise UsageError(f"--resume {o.resume} continues with the parameters, TM, waivers and folder of run "
                             f"{o.resume}: give only --resume (and --operator, --answers, --archive)")
        o.run.params = dict(start["options"]["params"])
        o.run.params_file = Path(start["options"]["params_file"]) if start["options"]["params_file"] else None
        o.run.tm = {(None if k == "*" else k): [Path(f) for f in v] for k, v in start["options"]["tm"].items()}
        o.tm_live = Path(start["options"]["tm_live"]) if start["options"]["tm_live"] else None
        o.run.phases = start["options"]["phases"]
        o.run.waivers = dict(start["options"]["waivers"])
        o.out = Path(start["options"]["out"])
        o.run.operator = o.run.operator or start["options"]["operator"]
    path = resolve_procedure(o.procedure_arg)
    proc = load_procedure(path)
    if o.resume is not None and proc.sha256 != recorded[0]["data"]["procedure"]["sha256"]:
        raise InvalidInput(Problem(str(path), None, None,
            f"the procedure changed since run {o.resume} started (sha256 {proc.sha256[:16]}..., the run has "
            f"{recorded[0]['data']['procedure']['sha256'][:16]}...): an execution resumes on the procedure it started with"))
    if not o.run.tm and o.tm_live is None and any(proc.telemetry.values()):
        raise InvalidInput(Problem("--tm", None, None, f"{proc.id} reads TM: give the recorded TM with --tm FILE or the live TM with --tm-live FILE"))
    answers = FileAnswers(o.answers, console) if o.answers else InteractiveAnswers(console)
    if not o.run.operator:
        if o.answers:
            raise UsageError("an execution records who answered: give --operator NAME")
        o.run.operator = console.ask("operator name").strip() or None
        if not o.run.operator:
            raise UsageError("an execution records who answered: give --operator NAME")
    store.check_writable()
    from fcp.run.approvals import require_approval

    # the same gate as fcp run: only approved content is executed (engine/run/approvals.py)
    o.run.approval = require_approval(proc, store, o.allow_unapproved)
    run_commit.sweep_temp()
    runner = Runner(proc, o.run)
    try:
        with interrupts.handled():
            selected, recomputed = runner.prepare()
            sources = {phase: RecordedTm(tm, ", ".join(f.path for f in tm.files)) for phase, tm in runner.tm.by_phase.items()}
            labels = list(dict.fromkeys(s.label for s in sources.values()))
            if o.tm_live and is_packet_file(o.tm_live):  # CCSDS packets (engine/tm/packets.py)
                live = live_packet_source(o.tm_live, proc.mission, str(o.tm_live))
            else:
                live = live_source(o.tm_live, proc.mission.tm, str(o.tm_live)) if o.tm_live else None
            started = recorded[0]["utc"] if recorded else utc_now()[:19] + "Z"
            if o.resume is None:
                stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
                o.out = o.out or Path("fcp-runs") / f"{proc.id}-EXEC-{stamp}"
                run_commit.refuse_existing(o.out)
                report = runner.result(selected, None, []).report
                run_id = store.begin_execution(report, str(o.out.resolve()), started)
            else:
                run_id = o.resume
                store.set_owner(run_id)
            log = store.asrun_log(run_id)
            journal = Journal(log, recorded, console, o.run.operator)
            if o.resume is None:
                journal.append("start", None, {"procedure": {"id": proc.id, "version": proc.version, "sha256": proc.sha256,
                                                             "file": str(path)},
                                               "options": {"params": o.run.params, "params_file": str(o.run.params_file) if o.run.params_file else None,
                                                           "tm": {(k or "*"): [str(Path(f).resolve()) for f in v] for k, v in o.run.tm.items()},
                                                           "tm_live": str(o.tm_live.resolve()) if o.tm_live else None,
                                                           "phases": o.run.phases, "waivers": o.run.waivers,
                                                           "out": str(o.out.resolve()), "operator": o.run.operator},
                                               "parameters": {k: v for k, (v, _) in runner.params.items()}}, None)
            else:
                journal.append("resume", None, {"pid": os.getpid()}, None)
            console.line(f"{proc.id} issue {proc.version}: {proc.raw['title']}", "bold")
            console.line(f"  run {run_id} in {store.path}; operator {o.run.operator}; "
                         f"TM {', '.join(labels) or '-'}{'; live ' + live.label if live else ''}")
            if o.resume is not None:
                console.line(f"  resuming: {len(journal.recorded)} recorded events are replayed, then the execution goes on", "yellow")
            executor = Executor(runner, journal, answers, console, sources, live)
            status, reason, step_id = "completed", None, None
            try:
                executor.run(selected, recomputed)
            except Ended as end:
                status, reason, step_id = end.status, end.reason, end.step
            except EOFError:
                log.close()
                console.line("")
                console.line(f"input closed: the execution of run {run_id} is suspended (every answer so far is "
                             f"recorded); resume it with: fcp execute {o.procedure_arg} --resume {run_id}", "yellow")
                return 1
            journal.event("end", step_id, {"status": status, "reason": reason}, executor.obt_now())
            log.close()
            plots = runner.plots() if status == "completed" else []
            result = runner.result(selected, executor.stopped, plots)
            _finish_report(result, status, reason, run_id)
            events = store.asrun(run_id)

            def render(partial: Path) -> None:
                artefacts.render_run_folder(result, partial)
                _write_asrun(result, events, partial)

            if os.path.isdir(o.out) and o.resume is not None and run_commit.read_marker(o.out) is None \
                    and (o.out / "asrun.md").exists():
                folder = o.out  # a resumed run whose folder was written before the kill: it stands
            else:
                folder, _ = run_commit.commit_run_folder(o.out, render)
            store.finish_execution(run_id, result.report, started, utc_now())
    except interrupts.Interrupted:
        if "run_id" in locals():
            console.line("")
            console.line(f"the execution of run {run_id} is suspended (every answer so far is recorded); resume it "
                         f"with: fcp execute {o.procedure_arg} --resume {run_id}", "yellow")
        raise
    finally:
        import shutil

        shutil.rmtree(runner.workdir, ignore_errors=True)
    style = "green" if status == "completed" else "red"
    console.line("")
    console.line(f"{proc.id}: execution {status.upper()}{': ' + reason if reason else ''}", "bold", style)
    console.line(f"  as-run     {folder / 'asrun.md'}")
    console.line(f"             {folder / 'asrun.html'}")
    console.line(f"  archived   run {run_id} in {store.path} (fcp show {run_id} --asrun)")
    return EXIT_OK if status == "completed" else EXIT_HOLD


def _finish_report(result: RunResult, status: str, reason: str | None, run_id: int) -> None:
    report = result.report
    report["execution"] = {"run": run_id, "status": status, "reason": reason}
    if status != "completed":
        # an execution that did not complete leaves no TC stack, as a stopped run
        result.stack = None
        report["status"] = "stopped"  # how it stopped: report["execution"]["status"]
        report["tc_stack_sha256"] = None
        report["exit_code"] = EXIT_HOLD
        if report.get("stopped_by") is None:
            report["stopped_by"] = {"check": reason, "value": None, "limit": None, "unit": None, "margin": None}


def _write_asrun(result: RunResult, events: list[dict], folder: Path) -> None:
    """asrun.md and asrun.html: the checklist with the answers, times, values and deviations."""
    from fcp.run.artefacts import _environment, checklist_model

    model = checklist_model(result)
    by_step: dict[str, list[dict]] = {}
    for e in events:
        by_step.setdefault(e["step"] or "", []).append({**e, "text": describe_event(e)})
    model["asrun"] = {"events": [{**e, "text": describe_event(e)} for e in events], "by_step": by_step,
                      "execution": result.report["execution"],
                      "deviations": [{**e, "text": describe_event(e)} for e in events if e["kind"] == "deviation"],
                      "contingencies": [{**e, "text": describe_event(e)} for e in events if e["kind"] == "contingency"]}
    model["storage_key"] = "fcp-asrun/" + model["storage_key"]
    env = _environment()
    for name in ("asrun.md", "asrun.html"):
        text = env.get_template(f"{name}.j2").render(m=model)
        with open(folder / name, "w", encoding="utf-8") as stream:
            stream.write(text)
