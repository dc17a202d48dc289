"""The ``fcp`` command: wiring only; the work is done in the engine modules."""
from __future__ import annotations

import functools
import os
import sys
import tempfile
import traceback
from pathlib import Path

import click

from fcp.errors import EXIT_INTERNAL, EXIT_SIGNAL_BASE, FcpError, Interrupted


def _handles_errors(command):
    """Every FcpError becomes its message and exit code; anything else is an internal error with a
    log file, never a bare traceback."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        ctx = click.get_current_context()
        try:
            code = command(*args, **kwargs)
        except FcpError as exc:
            click.echo(str(exc), err=True)
            ctx.exit(exc.exit_code)
        except Interrupted as exc:  # SIGINT/SIGTERM during a run: cleaned up on the way here
            click.echo(str(exc), err=True)
            ctx.exit(exc.exit_code)
        except KeyboardInterrupt:  # Ctrl-C outside a run (validate, history): nothing to clean up
            click.echo("fcp: interrupted by SIGINT", err=True)
            ctx.exit(EXIT_SIGNAL_BASE + 2)
        except (click.exceptions.Exit, click.ClickException, click.Abort):
            raise
        except BrokenPipeError:
            # the reader of our output went away (fcp ... | head): the work is done, stay quiet
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            ctx.exit(0)
        except Exception:  # noqa: BLE001 - the last line of defence of the CLI
            handle, log = tempfile.mkstemp(prefix="fcp-internal-error-", suffix=".log")
            with os.fdopen(handle, "w", encoding="utf-8") as stream:
                stream.write(f"fcp {' '.join(sys.argv[1:])}\n\n{traceback.format_exc()}")
            click.echo(f"internal error in fcp (a bug, not your input): the details are in {log}; "
                       "please report it with that file", err=True)
            ctx.exit(EXIT_INTERNAL)
        ctx.exit(code or 0)

    return wrapper


class _TmOption(click.ParamType):
    """``FILE`` (every phase) or ``PHASE=FILE``."""

    name = "[PHASE=]FILE"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        phase, _, path = value.rpartition("=") if "=" in value and not Path(value).exists() else (None, "", value)
        if phase is not None and not phase.isidentifier():
            self.fail(f"'{value}' is not FILE or PHASE=FILE", param, ctx)
        return (phase or None, Path(path))


class _SizeOption(click.ParamType):
    """A size in bytes: ``512M``, ``2G``, ``1073741824``."""

    name = "SIZE"

    def convert(self, value, param, ctx):
        if isinstance(value, int):
            return value
        from fcp.tm.tm_file import parse_size

        try:
            return parse_size(value, "the size")
        except ValueError as exc:
            self.fail(str(exc), param, ctx)


def _run_options(function):
    options = [
        click.option("--param", "params", multiple=True, metavar="NAME=VALUE", help="A procedure parameter (repeatable)."),
        click.option("--params", "params_file", type=click.Path(dir_okay=False, path_type=Path), help="YAML file of parameters."),
        click.option("--tm", "tm", multiple=True, type=_TmOption(), help="TM file, for every phase or PHASE=FILE (repeatable): CSV, or CCSDS space packets (.bin .dat .pkt .ccsds .raw) of procedures/<mission>/packets.yaml."),
        click.option("--phase", "phases", multiple=True, metavar="NAME", help="Run only this phase (repeatable); earlier results it needs are recomputed."),
        click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), help="Run folder to create (must not exist)."),
        click.option("--waive", "waive", multiple=True, metavar="CHECK_ID", help="Waive a named check or verify step (needs --reason; repeatable, once per check). TC parameter range checks cannot be waived; a waiver of a check that passes is recorded as unused."),
        click.option("--reason", "reasons", multiple=True, metavar="TEXT", help="Reason of the waiver (one per --waive, same order)."),
        click.option("--operator", "operator", metavar="NAME", help="Operator name, recorded in the report and the archive."),
        click.option("--max-tm-size", "max_tm_size", type=_SizeOption(), help="Largest TM file read (default $FCP_MAX_TM_SIZE or 512M)."),
        click.option("--archive", "archive", type=click.Path(dir_okay=False, path_type=Path), help="Run archive (SQLite); default $FCP_ARCHIVE, else runs.sqlite in the user data folder (~/.local/share/fcp on Linux)."),
    ]
    for option in reversed(options):
        function = option(function)
    return function


EXIT_CODES_EPILOG = """\b
Exit codes:
  0    success
  1    invalid input: what the command line names is wrong (procedure, parameter
       missing/unknown/out of range, TM, databases, a run folder or archive that
       cannot be written or read)
  2    usage: the command line is malformed (unknown option, an option without its
       value such as --param NAME with no =VALUE or --waive without --reason, a
       value of the wrong kind such as fcp show abc)
  3    stopped by a failed hold check (a NaN or infinite value is one): no TC stack
       (fcp execute: stopped by a no-go, an abort or a contingency)
  70   internal error (a bug): the message names a log file to report
  130  interrupted by SIGINT (Ctrl-C), 143 by SIGTERM: nothing left holding a stack
"""


class _Group(click.Group):
    """A group whose command list shows each command's whole summary (click cuts it at 45
    characters with "...", which hid what the commands do)."""

    def format_commands(self, ctx, formatter):
        rows = []
        for name in self.list_commands(ctx):
            command = self.get_command(ctx, name)
            if command is not None and not command.hidden:
                rows.append((name, command.get_short_help_str(limit=10_000)))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100},
             epilog=EXIT_CODES_EPILOG)
# the version is read from the metadata only when asked for (-V), not at every start
@click.version_option(None, "-V", "--version", package_name="fcp", prog_name="fcp", message="%(prog)s %(version)s")
def cli():
    """fcp: declarative AOCS flight control procedures.

    Validate procedures, run them on TM (or dry-run them on simulated TM) to get the TC stack,
    the operator checklist and the report, and browse the run archive."""


@cli.command()
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@click.option("--format", "fmt", type=click.Choice(["text", "json", "sarif", "github", "junit"]), default="text",
              show_default=True, help="text for people; json (schemas/validate_result.schema.json), sarif (2.1.0, "
              "code scanning), github (workflow annotations at file:line:col) or junit (XML, one test case per file) "
              "on standard output.")
@_handles_errors
def validate(paths, fmt):
    """Check procedures statically (default: every procedure shipped).

    PATHS are procedure files or folders (searched for *.yaml, the mission databases spacecraft.yaml,
    tc.yaml and tm.yaml excepted). Exit code 1 when any procedure is invalid."""
    from fcp.cli.commands import validate_paths

    return validate_paths(paths, fmt)


@cli.command("test")
@click.argument("cases", metavar="CASES.yaml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--golden", "golden", type=click.Path(file_okay=False, path_type=Path),
              help="Folder of the reviewed stacks <id>__<case>.tc_stack.json (default: golden/ beside CASES.yaml).")
@click.option("--update", is_flag=True, help="Rewrite the golden stacks that differ or are missing (review the diff, then commit).")
@click.option("--junit", "junit", type=click.Path(dir_okay=False, path_type=Path), help="Also write a JUnit XML report to FILE.")
@click.option("--strict", is_flag=True, help="Fail a case whose dry run has warnings (failed warn checks).")
@_handles_errors
def test_cases(cases, golden, update, junit, strict):
    """Dry-run the cases of CASES.yaml and compare each TC stack with its golden file.

    CASES.yaml maps procedure ids (or paths) to named cases of parameters
    (schemas/test_cases.schema.json). A mismatch prints the unified diff of the stacks. Exit code 1
    when any case fails."""
    from fcp.run.testing import run_test_command

    return run_test_command(cases, golden, update, junit, strict)


@cli.command()
@click.argument("procedure")
@_run_options
@click.option("--allow-unapproved", "allow_unapproved", is_flag=True,
              help="Run the procedure even if its exact content is not approved (fcp approve); recorded as "
                   "unapproved in the report, the checklists and the archive.")
@_handles_errors
def run(procedure, **options):
    """Run PROCEDURE (a YAML file or an FCP id) on recorded TM and archive the run.

    The exact content of the procedure (the file, the mission databases, the procedures it calls)
    must be approved (fcp approve), unless --allow-unapproved is given."""
    from fcp.cli.commands import run_procedure

    return run_procedure(procedure, dry_run=False, **options)


@cli.command("dry-run")
@click.argument("procedure")
@_run_options
@_handles_errors
def dry_run(procedure, **options):
    """Run PROCEDURE on the built-in simulated TM (or --tm); every artefact says DRY RUN."""
    from fcp.cli.commands import run_procedure

    return run_procedure(procedure, dry_run=True, **options)


@cli.command()
@click.argument("procedure")
@click.option("--param", "params", multiple=True, metavar="NAME=VALUE", help="A procedure parameter (repeatable).")
@click.option("--params", "params_file", type=click.Path(dir_okay=False, path_type=Path), help="YAML file of parameters.")
@click.option("--phase", "phases", multiple=True, metavar="NAME", help="Replay the TM of this phase only (repeatable; default every phase).")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path), help="TM file to write (must not exist): CSV, or CCSDS packets of the mission's layouts for a .bin (.dat .pkt .ccsds .raw) name.")
@click.option("--speed", "speed", type=float, metavar="X", help="Acceleration: X seconds of TM per second (default 1, real time).")
@click.option("--realtime", is_flag=True, help="Real time: one second of TM per second (the default).")
@click.option("--start-delay", "start_delay", type=float, default=0.0, show_default=True, metavar="S",
              help="Seconds between writing the header and the first row.")
@click.option("--waive", "waive", multiple=True, metavar="CHECK_ID", help="Waive a check of the dry run (needs --reason; repeatable).")
@click.option("--reason", "reasons", multiple=True, metavar="TEXT", help="Reason of the waiver (one per --waive, same order).")
@_handles_errors
def replay(procedure, params, params_file, phases, out, speed, realtime, start_delay, waive, reasons):
    """Write the simulated TM of PROCEDURE's dry run to FILE progressively, in real or accelerated time.

    The procedure is dry-run as fcp dry-run does; the rows of the simulated TM of the selected
    phases are then appended to --out in TM-time order, each when its time has come, whole lines
    only, so that fcp execute --tm-live FILE (or any reader following the file) can rehearse an
    execution. Ctrl-C stops it cleanly (exit 130): the file keeps the complete rows written."""
    from fcp.operations.replay import run_replay

    return run_replay(procedure, params, params_file, phases, out, speed, realtime, start_delay, waive, reasons)


@cli.command()
@click.argument("procedure")
@_run_options
@click.option("--tm-live", "tm_live", type=click.Path(dir_okay=False, path_type=Path),
              help="TM file that grows during the pass (a TM export or fcp replay; CSV or CCSDS packets): the TC verifiers and the steps wait for it.")
@click.option("--answers", "answers", type=click.Path(dir_okay=False, path_type=Path),
              help="Non-interactive: the operator's answers from a YAML list (rehearsals, CI).")
@click.option("--allow-unapproved", "allow_unapproved", is_flag=True,
              help="Execute a procedure whose exact content is not approved (recorded as such in the report and the archive).")
@click.option("--resume", "resume", type=click.IntRange(1, 2**63 - 1), metavar="RUN",
              help="Continue the execution RUN where it stopped (its recorded answers stand; what was pending is verified again).")
@_handles_errors
def execute(procedure, tm_live, answers, resume, **options):
    """Execute PROCEDURE step by step with the operator: TC releases, verifiers on TM, as-run log.

    fcp never uplinks: the operator releases each TC on the uplink system and answers go; fcp
    records the release (UTC, OBT) and judges the TC's verifiers in their windows. Answers: go,
    no-go REASON, skip REASON (a deviation), hold, abort, comment TEXT. Every event is committed to
    the archive as it happens. Exit code 3 when the execution stops (no-go, abort, contingency)."""
    from fcp.cli.commands import execute_procedure

    return execute_procedure(procedure, tm_live, answers, resume, **options)


@cli.command()
@click.argument("name", required=False)
@_handles_errors
def algorithms(name):
    """List the algorithms procedures can call and the dry-run simulators with their channels, or show one in full."""
    from fcp.cli.commands import show_algorithms

    return show_algorithms(name)


@cli.command()
@click.argument("procedure")
@_handles_errors
def params(procedure):
    """List the parameters of PROCEDURE (a YAML file or an FCP id): type, unit, default, bounds, description."""
    from fcp.cli.commands import show_parameters

    return show_parameters(procedure)


@cli.command()
@click.option("--procedure", metavar="ID", help="Only the runs of this procedure.")
@click.option("--limit", default=20, show_default=True, type=click.IntRange(1, 10000))
@click.option("--archive", type=click.Path(dir_okay=False, path_type=Path),
              help="Run archive (SQLite) to read; it must exist. Default $FCP_ARCHIVE, else the user data folder's.")
@_handles_errors
def history(procedure, limit, archive):
    """List the archived runs, newest first."""
    from fcp.cli.commands import show_history

    return show_history(procedure, limit, archive)


@cli.command()
@click.argument("run_id", type=click.IntRange(1, 2**63 - 1))  # SQLite's INTEGER: larger is a usage error
@click.option("--archive", type=click.Path(dir_okay=False, path_type=Path),
              help="Run archive (SQLite) to read; it must exist. Default $FCP_ARCHIVE, else the user data folder's.")
@click.option("--asrun", is_flag=True, help="Print the as-run log of an execution (fcp execute).")
@_handles_errors
def show(run_id, archive, asrun):
    """Show one archived run."""
    from fcp.cli.commands import show_asrun, show_run

    return show_asrun(run_id, archive) if asrun else show_run(run_id, archive)


_ARCHIVE_HELP = ("Run archive (SQLite) where approvals are recorded; default $FCP_ARCHIVE, else runs.sqlite in the "
                 "user data folder (~/.local/share/fcp on Linux).")


@cli.command()
@click.argument("file", required=False, type=click.Path(dir_okay=False, path_type=Path), metavar="[FILE]")
@click.option("--by", "by", metavar="NAME", help="Who approves (or revokes): recorded with the approval.")
@click.option("--comment", "comment", metavar="TEXT", help="A comment recorded with the approval.")
@click.option("--revoke", is_flag=True, help="Revoke the approvals of FILE as it is now (recorded, never deleted); needs --by and --reason.")
@click.option("--reason", "reason", metavar="TEXT", help="Why the approval is revoked (with --revoke).")
@click.option("--approval", "approval_id", type=click.IntRange(1, 2**63 - 1), metavar="N",
              help="With --revoke: revoke approval N (fcp approvals lists them), whatever FILE is now.")
@click.option("--list", "listing", is_flag=True, help="List the approvals (of FILE if given), as fcp approvals.")
@click.option("--archive", type=click.Path(dir_okay=False, path_type=Path), help=_ARCHIVE_HELP)
@_handles_errors
def approve(file, by, comment, revoke, reason, approval_id, listing, archive):
    """Approve (or revoke, or list) the exact content of the procedure FILE (or FCP id) for fcp run.

    The approval records in the archive the SHA-256 of the file, of the mission databases
    (spacecraft.yaml, tc.yaml, tm.yaml) and of every procedure it calls. fcp run refuses a
    procedure whose content is not approved; any edit withdraws the approval. A procedure that
    does not validate cannot be approved."""
    from fcp.run import approvals
    from fcp.errors import UsageError

    if listing:
        extra = [name for name, given in (("--by", by), ("--comment", comment), ("--revoke", revoke),
                                          ("--reason", reason), ("--approval", approval_id)) if given]
        if extra:
            raise UsageError(f"--list takes only FILE and --archive (found {', '.join(extra)})")
        return approvals.list_approvals(str(file) if file is not None else None, archive)
    if revoke:
        if comment is not None:
            raise UsageError("--comment goes with an approval; a revocation takes --reason TEXT")
        return approvals.revoke(file, approval_id, by, reason, archive)
    if reason is not None:
        raise UsageError("--reason goes with --revoke (the comment of an approval is --comment TEXT)")
    if approval_id is not None:
        raise UsageError("--approval N goes with --revoke")
    if file is None:
        raise UsageError("give the procedure FILE to approve (or --list)")
    return approvals.approve(file, by, comment, archive)


@cli.command("approvals")
@click.argument("procedure", required=False)
@click.option("--files", "files", is_flag=True, help="Also list the files of each approval with their SHA-256.")
@click.option("--archive", type=click.Path(dir_okay=False, path_type=Path),
              help="Run archive (SQLite) to read; it must exist. Default $FCP_ARCHIVE, else the user data folder's.")
@_handles_errors
def approvals_command(procedure, files, archive):
    """List the approvals of procedures, oldest first, with their revocations.

    PROCEDURE: an id, or a file, which also says whether its content as it is now is approved."""
    from fcp.run.approvals import list_approvals

    return list_approvals(procedure, archive, files)


# -- mission database from and to XTCE (issue 14): engine/interfaces/xtce_export.py, engine/interfaces/xtce_import.py --
@cli.command("export-mdb")
@click.argument("mission")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path), help="XTCE file to write (FILE.xml).")
@click.option("--side", "side", type=click.Path(dir_okay=False, path_type=Path),
              help="Side file to write (default FILE.fcp.yaml beside the XTCE): what XTCE cannot say.")
@click.option("--force", is_flag=True, help="Replace --out and the side file if they exist.")
@_handles_errors
def export_mdb_command(mission, out, side, force):
    """Write the TC and TM databases of MISSION (a name or a mission folder) as XTCE 1.2 for Yamcs.

    Commands with their arguments (types, units, ranges, MIL-STD-1750A / IEEE 754 / integer
    encodings, enumerations, arrays), PUS service and APID, criticality and verifiers; TM mnemonics
    as parameters. fcp's sources, representative flags, rates and verifier policies go to the
    side file, so that fcp import-mdb gives back identical databases."""
    from fcp.interfaces.xtce_export import export_mdb

    return export_mdb(mission, out, side, force)


@cli.command("import-mdb")
@click.argument("xtce", metavar="FILE.xml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--mission", "mission", required=True, metavar="NAME", help="Mission folder to write (procedures/NAME/).")
@click.option("--procedures", "procedures", type=click.Path(file_okay=False, path_type=Path),
              help="Folder of the missions (default: procedures/ of the current folder).")
@click.option("--side", "side", type=click.Path(dir_okay=False, path_type=Path),
              help="Side file to read (default FILE.fcp.yaml beside the XTCE, if there).")
@click.option("--force", is_flag=True, help="Replace the tc.yaml and tm.yaml the mission has already.")
@_handles_errors
def import_mdb_command(xtce, mission, procedures, side, force):
    """Build procedures/NAME/tc.yaml and tm.yaml from an XTCE file (the mission database is the source of truth).

    What fcp cannot represent (an unknown type, a dangling reference, malformed XML) is reported
    at file:line with the element path, and nothing is written."""
    from fcp.interfaces.xtce_import import import_mdb

    return import_mdb(xtce, mission, procedures, side, force)


# -- fcp export-stack (issue 14: telecommands out) ------------------------------------------------
@cli.command("export-stack")
@click.argument("run", metavar="RUN")
@click.option("--format", "fmt", required=True, type=click.Choice(["pus", "ycs", "spell", "json", "txt"]),
              help="pus: PUS-C TC packets (and FILE.manifest.json); ycs: Yamcs command stack; spell: SPELL "
                   "procedure; json/txt: the stack as committed.")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="File to write (must not exist).")
@click.option("--archive", type=click.Path(dir_okay=False, path_type=Path),
              help="Run archive (SQLite) where RUN is looked up when it is a run number; it must exist.")
@click.option("--seq-start", "seq_start", type=click.IntRange(0, 16383), default=0, show_default=True,
              help="pus: source sequence count of the first packet of each APID.")
@click.option("--source-id", "source_id", type=click.IntRange(0, 65535), default=0, show_default=True,
              help="pus: PUS source ID of the packets.")
@_handles_errors
def export_stack(run, fmt, out, archive, seq_start, source_id):
    """Export the committed TC stack of RUN (a run folder or an archived run number) for uplink.

    The stack SHA-256 is carried in every format (the PUS packets' manifest, the Yamcs stack's
    first text step and comments, the SPELL procedure's header). Nothing is written unless the
    whole export succeeds."""
    from fcp.interfaces.stack_export import export_command

    return export_command(run, fmt, out, archive, seq_start, source_id)


@cli.command("campaign")
@click.argument("spec", metavar="SPEC.yaml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path),
              help="Folder to write samples.csv, summary.csv and campaign.json into (must not exist; default "
                   "fcp-campaigns/<campaign>-<UTC>).")
@click.option("--scheduler", "scheduler", metavar="ADDRESS",
              help="An existing Dask cluster (tcp://host:8786) instead of a local one; 'synchronous' runs the samples "
                   "in this process.")
@click.option("--workers", "workers", type=click.IntRange(1, 4096), metavar="N",
              help="Worker processes of the local cluster (default: the available cores).")
@click.option("--sample", "sample", type=click.IntRange(0, 10**9), metavar="K",
              help="Rerun sample K alone, in this process, and print its record (JSON): the same numbers as in the campaign.")
@click.option("--connect-timeout", "connect_timeout", type=click.FloatRange(0.1, 3600), default=10.0, show_default=True,
              metavar="SECONDS", help="How long to try to reach the --scheduler ADDRESS before giving up.")
@_handles_errors
def campaign_command(spec, out, scheduler, workers, sample, connect_timeout):
    """Run a sensitivity campaign: a procedure's dry run over a grid or Monte Carlo sample of
    simulator settings, tabulating estimate - truth per grid cell.

    SPEC.yaml (schemas/campaign.schema.json) names the procedure, the variables, what they set
    (params.NAME, simulation.PHASE.INPUT), the seed and what to compare. The samples run on Dask:
    local worker processes by default, or --scheduler ADDRESS. Each sample's seed is derived from
    the campaign seed and recorded: --sample K reruns one alone. Exit code 1 when more samples
    failed than the spec's max_failed (the tables are written either way)."""
    from fcp.campaign.cluster import run_campaign_command

    return run_campaign_command(spec, out, scheduler, workers, sample, connect_timeout)


# Environment variables through which a user chooses the BLAS/OpenMP thread count himself.
THREAD_SETTINGS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS")


def single_threaded_blas_default(environ) -> None:
    """Make BLAS single-threaded unless the user chose a thread count.

    fcp's linear algebra is small (the SVD of a few-hundred-row Hankel matrix in the FCP-AC0600
    estimator): OpenBLAS threads only cost there (1.7x slower in median, 7x in the tail on 2 shared
    cores). OpenBLAS reads this when numpy loads, so it is set before anything imports numpy. A
    user's explicit setting (any of THREAD_SETTINGS) is left alone, and so is everything else
    (e.g. OPENBLAS_CORETYPE)."""
    if not any(name in environ for name in THREAD_SETTINGS):
        environ["OPENBLAS_NUM_THREADS"] = "1"


def main() -> None:
    single_threaded_blas_default(os.environ)
    from fcp.run import interrupts

    interrupts.hold_until_exit = True  # this process ends with the command (engine/run/interrupts.py)
    cli.main(prog_name="fcp")


if __name__ == "__main__":  # pragma: no cover
    main()
