"""What each CLI verb does, testable without click (each returns an exit code)."""
from __future__ import annotations

import os
import sys
import textwrap
from pathlib import Path

import click

from fcp.errors import EXIT_HOLD, EXIT_INVALID_INPUT, InvalidInput, Problem
from fcp.language.procedure_files import find_procedures, resolve_procedure

def validate_paths(paths, fmt: str = "text") -> int:
    """Validate procedure files; ``fmt`` is text (people) or a machine format of reporting_formats."""
    from fcp.run import reporting_formats
    from fcp.language.procedure import load_procedure

    files = find_procedures(paths)
    if not files:
        raise InvalidInput(Problem(" ".join(map(str, paths)) or "procedures/", None, None, "no procedure file found"))
    results = []
    for path in files:
        try:
            procedure = load_procedure(path)
        except InvalidInput as exc:
            results.append(reporting_formats.FileResult(str(path), exc.problems, hint=exc.hint))
            if fmt == "text":
                click.echo(str(exc), err=True)
            continue
        results.append(reporting_formats.FileResult(str(path), [], procedure.id, procedure.version, len(procedure.steps)))
        if fmt == "text":
            click.echo(f"{path}: ok ({procedure.id} issue {procedure.version}, {len(procedure.steps)} steps)")
    failed = sum(not r.valid for r in results)
    if fmt == "text":
        click.echo(reporting_formats.summary_line(results), err=bool(failed))
    else:
        from fcp import __version__

        click.echo(reporting_formats.render(results, fmt, __version__))
    return EXIT_INVALID_INPUT if failed else 0


def tm_by_phase(tm) -> dict:
    """--tm [PHASE=]FILE pairs as phase (None: every phase) -> files, in the order given."""
    files: dict = {}
    for phase, file in tm:
        files.setdefault(phase, []).append(file)
    return files


def run_procedure(procedure: str, dry_run: bool, params, params_file, tm, phases, out, waive, reasons, operator, archive,
                  max_tm_size: int | None = None, allow_unapproved: bool = False) -> int:
    from fcp.run import artefacts
    from fcp.run import interrupts
    from fcp.run import run_commit
    from fcp.run.archive import RunArchive
    from fcp.language.params import parse_cli_params
    from fcp.language.procedure import load_procedure
    from fcp.run.runner import RunOptions, execute
    from fcp.run.waivers import check_command_line

    from fcp.language.timebase import utc_now

    check_command_line(params, waive, reasons)
    started = utc_now()
    path = resolve_procedure(procedure)
    proc = load_procedure(path)
    tm_files = tm_by_phase(tm)
    if not dry_run and not tm_files and any(proc.telemetry.values()):
        raise InvalidInput(Problem("--tm", None, None, f"{proc.id} reads TM: give the recorded TM with --tm FILE (or use fcp dry-run for simulated TM)"))
    cli_params = parse_cli_params(params)
    store = RunArchive(archive)
    run_commit.sweep_temp()  # temporary folders of killed runs
    approval = None  # a dry run needs no approval (the report says "not checked")
    if not dry_run:
        from fcp.run.approvals import require_approval

        store.check_writable()
        run_commit.resolve_unfinished(store)  # rows and folders of killed runs
        approval = require_approval(proc, store, allow_unapproved)  # before anything runs
    options = RunOptions(params=cli_params, params_file=params_file, tm=tm_files,
                         phases=list(phases) or None, waivers=dict(zip(waive, reasons)), dry_run=dry_run, operator=operator,
                         max_tm_bytes=max_tm_size, approval=approval)
    with interrupts.handled():  # SIGINT/SIGTERM: clean up, exit 130/143
        result = execute(proc, options)
        try:
            ended = utc_now()
            # archived as the folder is committed, before anything is printed: a closed terminal
            # must not lose the record, a failed record must not leave a stack
            folder, run_id = artefacts.write_run_folder(
                result, out or artefacts.default_output_dir(result, Path("fcp-runs")),
                archive=None if dry_run else store, started_utc=started, ended_utc=ended)
            run_commit.pause("returned")  # test hook: committed, the temporary folder not yet removed
        finally:
            result.cleanup()
        # the run is complete and archived: a signal from here on must not make it exit != 0
        with interrupts.deferred():
            try:
                _print_run(result, folder, dry_run, run_id, store.path if run_id is not None else None)
            except BrokenPipeError:  # the reader of our output went away (| head): the result stands
                devnull = os.open(os.devnull, os.O_WRONLY)
                os.dup2(devnull, sys.stdout.fileno())
            late = interrupts.pending()
            if late is not None:
                import signal

                click.echo(f"fcp: {signal.Signals(late).name} came after the run was committed: the run is complete"
                           + (" and archived" if run_id is not None else ""), err=True)
    run_commit.pause("done")  # test hook: a signal from here to the exit must not change the exit code
    return EXIT_HOLD if result.stopped_by else 0


def _print_run(result, folder: Path, dry_run: bool, run_id, archive_path) -> None:
    from fcp.language.checks import CheckResult

    proc = result.procedure
    label = "DRY RUN " if dry_run else ""
    report = result.report
    click.echo(f"{label}{proc.id} issue {proc.version}: {report['status']} "
               f"({', '.join(report['phases'])}; {len(report['steps'])} steps, "
               f"{len(result.stack['commands']) if result.stack else 0} TCs, {len(report['warnings']) + len(report.get('time_scale_warnings', []))} warnings)")
    if not dry_run:
        from fcp.run.approvals import describe

        state = report["approval"]["state"]
        click.echo(f"  {'approved   ' if state == 'approved' else ''}{describe(report['approval'])}")
    for check in map(CheckResult.from_json, report["checks"]):
        if check.status == "failed" and check.severity == "warn":
            click.echo(f"  WARNING {check.id}: {check.title}: {check.text()}")
        if check.status == "waived":
            click.echo(f"  WAIVED  {check.id}: {check.text()} (reason: {check.waiver['reason']})")
    for notice in report.get("time_scale_warnings", []):
        click.echo(f"  WARNING time scales: {notice}")
    for waiver in report["waivers"]:
        if waiver.get("status") == "unused":
            click.echo(f"  UNUSED WAIVER {waiver['check']}: {waiver['note']}; the waiver is recorded as unused "
                       f"(reason: {waiver['reason']})")
    if result.stack is not None:
        click.echo(f"  TC stack   {folder / 'tc_stack.txt'} (sha256 {result.stack['sha256'][:16]}...)")
        click.echo(f"             {folder / 'tc_stack.json'}")
        for tc in (c for c in result.stack["commands"] if c.get("critical")):
            click.echo(f"  CRITICAL   TC {tc['order']} {tc['id']} {tc['command']} (step {tc['step']}): "
                       f"{tc['critical']['reason']}")
    click.echo(f"  checklist  {folder / 'checklist.md'}")
    click.echo(f"             {folder / 'checklist.html'}")
    click.echo(f"  report     {folder / 'report.json'}")
    if run_id is not None:
        click.echo(f"  archived   run {run_id} in {archive_path}")
    if result.stopped_by:
        c = result.stopped_by
        click.echo(f"STOPPED by hold check '{c.id}' ({c.title}): {c.text()}. "
                   f"No TC stack was written ({c.location}).", err=True)


def show_algorithms(name: str | None) -> int:
    from fcp.language.registry import ALGORITHMS, SIMULATORS

    if name is None:
        width = max(len(n) for n in (*ALGORITHMS, *SIMULATORS))
        for algorithm in ALGORITHMS.values():
            click.echo(f"{algorithm.name:<{width}}  {algorithm.summary}  [{algorithm.reference}]")
        click.echo("\nSimulators (simulation: in a procedure; the TM of a dry run), with their channels:")
        for simulator in SIMULATORS.values():
            click.echo(f"{simulator.name:<{width}}  {simulator.summary}  [{simulator.reference}]")
            click.echo(f"{'':<{width}}    channels: {', '.join(simulator.channels)}")
        click.echo("\nfcp algorithms NAME shows the inputs, outputs (channels) and documentation of one.")
        return 0
    entries = {**ALGORITHMS, **SIMULATORS}
    if name not in entries:
        import difflib

        close = difflib.get_close_matches(name, list(entries), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise InvalidInput(Problem(name, None, None, f"no algorithm or simulator '{name}'{hint}; fcp algorithms lists them"))
    algorithm = entries[name]
    required = set(algorithm.required_inputs())
    click.echo(f"{algorithm.name}\n  {algorithm.summary}\n  reference: {algorithm.reference}\n\nInputs:")
    for key, port in algorithm.inputs.items():
        flag = "" if key in required else " (optional)"
        click.echo(f"  {key:<22} {port.shape_text():<10} {port.unit:<8} {port.description}{flag}")
    if algorithm.channels:
        click.echo("Channels (map mnemonics to them under simulation: ... tm:):")
        for key, port in algorithm.channels.items():
            click.echo(f"  {key:<22} {port.shape_text():<10} {port.unit:<8} {port.description}")
    else:
        click.echo("Outputs (steps.<id>.<name>):")
        for key, port in algorithm.outputs.items():
            click.echo(f"  {key:<22} {port.shape_text():<10} {port.unit:<8} {port.description}")
    click.echo("\n" + textwrap.indent(algorithm.doc, "  "))
    return 0


def show_parameters(procedure: str) -> int:
    """``fcp params``: every parameter of a procedure, as an operator gives it with --param."""
    from fcp.language.display import format_value
    from fcp.language.procedure import load_procedure

    proc = load_procedure(resolve_procedure(procedure))
    if not proc.parameters:
        click.echo(f"{proc.id} issue {proc.version} has no parameters")
        return 0
    click.echo(f"{proc.id} issue {proc.version}: parameters (--param NAME=VALUE)")
    for param in proc.parameters.values():
        spec = param.spec
        kind = param.type
        if kind == "matrix" and spec.get("shape"):
            kind += "[" + "x".join("n" if d is None else str(d) for d in spec["shape"]) + "]"
        unit = spec.get("unit", "")
        if "default" in spec:
            default = f"default {format_value(spec['default'])}"
        elif "default_expr" in spec:
            default = f"default = {spec['default_expr']}"
        else:
            default = "required"
        facts = [kind + (f" in {unit}" if unit and unit != "1" else ""), default]
        bounds = [f">= {format_value(spec['minimum'])}" if "minimum" in spec else "",
                  f"<= {format_value(spec['maximum'])}" if "maximum" in spec else ""]
        if any(bounds):
            facts.append(" and ".join(b for b in bounds if b))
        if spec.get("values"):
            facts.append("one of " + ", ".join(map(str, spec["values"])))
        click.echo(f"  {param.name}: {'; '.join(facts)}")
        click.echo(textwrap.indent(textwrap.fill(" ".join(param.description.split()), 92), "      "))
    return 0


def show_history(procedure: str | None, limit: int, archive) -> int:
    from fcp.run import run_commit
    from fcp.run.archive import RunArchive

    store = RunArchive(archive, explicit=archive is not None)
    if store.path.exists():
        run_commit.resolve_unfinished(store)  # killed runs: their rows go or are finished first
    rows = store.listing(procedure, limit)
    if not rows:
        click.echo(f"no runs in {store.path}" + (f" for {procedure}" if procedure else ""))
        return 0
    lines = [f"{'run':>5}  {'started (UTC)':<20}  {'procedure':<14} {'issue':<6} {'status':<10} {'exit':>4}  {'operator':<12} "
             f"{'stack':<16}  approval"]
    lines.extend(f"{r.run_id:>5}  {r.started_utc:<20}  {r.procedure_id:<14} {r.procedure_version:<6} {r.status:<10} "
                 f"{r.exit_code:>4}  {(r.operator or '-'):<12} {(r.stack_sha256 or '-')[:16]:<16}  {_approval_column(r)}"
                 for r in rows)
    click.echo("\n".join(lines))
    return 0


def _approval_column(row) -> str:
    """The approval of a run in a few characters: ``#3 J. Doe``, ``UNAPPROVED``, ``-`` (archived
    before fcp recorded approvals)."""
    if row.approval_state == "approved":
        return f"#{row.approval_id} {row.approved_by}"
    if row.approval_state == "unapproved":
        return "UNAPPROVED (--allow-unapproved)"
    return "-"


def show_run(run_id: int, archive) -> int:
    from fcp.run import run_commit
    from fcp.run.archive import RunArchive
    from fcp.language.checks import CheckResult
    from fcp.language.display import format_value

    store = RunArchive(archive, explicit=archive is not None)
    if store.path.exists():
        run_commit.resolve_unfinished(store)
    r = store.get(run_id)
    click.echo(f"run {r.run_id}: {r.procedure_id} issue {r.procedure_version} ({r.procedure_file}, sha256 {r.procedure_sha256[:16]}...)")
    click.echo(f"  status     {r.status} (exit {r.exit_code})")
    click.echo(f"  operator   {r.operator or '-'}")
    click.echo(f"  started    {r.started_utc}   ended {r.ended_utc}")
    click.echo(f"  phases     {', '.join(r.phases)}")
    click.echo(f"  folder     {r.output_dir}")
    click.echo(f"  TC stack   {r.stack_sha256 or 'none'}")
    _show_approval(r, store)
    click.echo("  parameters " + ", ".join(f"{k}={format_value(v)}" for k, v in r.parameters.items()))
    for f in r.tm_files:
        click.echo(f"  TM file    {f['path']} (sha256 {f['sha256'][:16]}..., {f['rows']} rows)")
    for c in map(CheckResult.from_json, r.checks):
        click.echo(f"  check      {c.id:<28} {c.status:<7} {format_value(c.worst)} {c.comparison} {format_value(c.limit)}")
    for w in r.waivers:
        unused = f" [unused: {w['note']}]" if w.get("status") == "unused" else ""
        click.echo(f"  waiver     {w['check']}: {w['reason']} ({w.get('operator') or '-'}){unused}")
    return 0


def _show_approval(r, store) -> None:
    """The approval lines of ``fcp show``: who approved, when, the hashes; or 'unapproved'."""
    from fcp.run.approvals import describe

    if r.approval is None:
        click.echo("  approval   not recorded (archived before fcp recorded approvals)")
        return
    click.echo(f"  approval   {describe(r.approval)}")
    if r.approval["state"] == "approved":
        later = store.approval(r.approval["approval_id"])
        if later is not None and later.revoked:
            click.echo(f"             revoked since, by {later.revoked_by} at {later.revoked_utc}: {later.revoke_reason}")
    for f in r.approval["files"]:
        click.echo(f"             {f['role']:<13} {f['file']:<18} sha256 {f['sha256']}")


# -- fcp execute ----------------------------------------------------------------------------------
def execute_procedure(procedure: str, tm_live, answers, resume, params, params_file, tm, phases, out, waive, reasons,
                      operator, archive, max_tm_size: int | None = None, allow_unapproved: bool = False) -> int:
    from fcp.operations.execution import ExecuteOptions, execute_command
    from fcp.language.params import parse_cli_params
    from fcp.run.runner import RunOptions
    from fcp.run.waivers import check_command_line

    check_command_line(params, waive, reasons)
    options = RunOptions(params=parse_cli_params(params), params_file=params_file, tm=tm_by_phase(tm),
                         phases=list(phases) or None, waivers=dict(zip(waive, reasons)), dry_run=False,
                         operator=operator, max_tm_bytes=max_tm_size)
    return execute_command(ExecuteOptions(options, procedure, tm_live, answers, resume, out, archive, allow_unapproved))


def show_asrun(run_id: int, archive) -> int:
    """``fcp show RUN --asrun``: the as-run log, one line per event."""
    from fcp.run.archive import RunArchive
    from fcp.operations.journal import describe_event

    store = RunArchive(archive, explicit=archive is not None)
    row = store.get(run_id)
    events = store.asrun(run_id)
    if not events:
        click.echo(f"run {run_id} ({row.procedure_id}) was not executed with fcp execute: it has no as-run log")
        return 0
    click.echo(f"run {run_id}: {row.procedure_id} issue {row.procedure_version} — as run ({row.status}, {row.state})")
    for e in events:
        obt = f"{e['obt']:10.3f}" if e["obt"] is not None else " " * 10
        click.echo(f"{e['seq']:>4} {e['utc']} {obt}  {e['kind']:<15} {(e['step'] or '-'):<32} {(e['operator'] or '-'):<12} {describe_event(e)}")
    return 0
