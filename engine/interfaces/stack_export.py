"""``fcp export-stack``: a committed TC stack written in the format of the system that sends it.

RUN is a run folder or the number of an archived run (``fcp history``; its folder as ``fcp show``
gives it). The stack is read from the run folder's ``tc_stack.json`` and checked: its SHA-256 (the
RFC 8785 hash, README "The stack hash") must match its content, the report's and, for an
archived run, the archive's. What the stack does not carry (the manual steps, the TM
expectations, the TC verifiers as run) comes from the run's ``report.json``; the PUS layout
(parameter shapes, repeat counters) from the mission's TC database, which must still agree with
the stack (engine/interfaces/pus_tc.py says how).

Formats, each carrying the stack SHA-256:

``json``  tc_stack.json as committed (the hash is its ``sha256`` member)
``txt``   tc_stack.txt as committed (its ``Stack SHA-256`` line)
``pus``   the PUS-C TC packets, concatenated (engine/interfaces/pus_tc.py); a binary stream has no room for a
          comment, so ``FILE.manifest.json`` beside it holds the stack SHA-256 and, per packet,
          its TC, APID, service, sequence count, offset, length and CRC, and the SHA-256 of FILE
``ycs``   a Yamcs command stack (engine/interfaces/yamcs_stack.py)
``spell`` a SPELL procedure (engine/interfaces/spell_procedure.py)

Nothing is written unless everything is: the output goes to temporary files beside ``--out``,
fsynced, then renamed into place, never replacing an existing file.
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

from fcp.errors import InvalidInput, Problem

FORMATS = ("pus", "ycs", "spell", "json", "txt")
MANIFEST_SUFFIX = ".manifest.json"


@dataclass
class RunStack:
    """A committed stack with the run it belongs to."""

    folder: Path
    stack: dict
    report: dict
    mission: object  # engine.mission.Mission
    run_id: int | None = None

    @property
    def sha256(self) -> str:
        return self.stack["sha256"]

    procedure: object = None  # engine.procedure.Procedure, when its file is the run's (same SHA-256)

    def steps(self) -> list[dict]:
        """The step records in checklist order, sub-procedure steps inline: the report's, and for
        the steps of phases the run did not reach (``fcp run --phase preparation`` computes the
        stack before the pass) what the procedure says of them — manual actions, verify conditions
        with their static windows, waits — so that the exported stack keeps the pass's steps."""
        out = []

        def walk(records):
            for r in records:
                out.append(r)
                walk(r.get("substeps", []))

        if self.procedure is None:
            walk(self.report["steps"])
            return out
        records = {r["id"]: r for r in self.report["steps"]}
        for step in self.procedure.steps:
            if step.id in records:
                walk([records[step.id]])
            else:
                synthesized = _unrun_step(self.procedure, step)
                if synthesized is not None:
                    out.append(synthesized)
        return out

    def verifier_stages(self) -> dict[int, list[str]]:
        """Stack order -> the stages of that TC's verifiers as run."""
        return {r["tc"]["order"]: [v["stage"] for v in r.get("verifiers", [])]
                for r in self.steps() if r.get("kind") == "tc" and r.get("tc") and r.get("status") == "stacked"}


def _unrun_step(procedure, step) -> dict | None:
    """The record of a manual, wait or verify step of a phase the run did not reach."""
    from fcp.language.steps.base import static_duration

    base = {"id": step.id, "kind": step.kind, "title": step.title, "number": step.number, "phase": step.phase,
            "status": "not run"}
    if step.kind == "manual":
        return {**base, "action": step.spec["manual"], "expect": step.spec.get("expect")}
    if step.kind == "wait":
        wait = static_duration(procedure, step.spec["wait"])
        return {**base, "wait_s": wait} if isinstance(wait, float) else None
    if step.kind == "verify":
        v = step.spec["verify"]
        op = next(k for k in ("eq", "ne", "lt", "le", "gt", "ge") if k in v)
        symbol = {"eq": "==", "ne": "!=", "lt": "<", "le": "<=", "gt": ">", "ge": ">="}[op]
        within = static_duration(procedure, v.get("within"))
        counted = f"date {v['after']}" if "after" in v else (f"release of step {step.follows_tc}" if step.follows_tc else None)
        check = {"expression": f"{v['tm']} {symbol} {v[op]}", "limit": within if isinstance(within, float) else None,
                 "location": step.location}
        if counted:
            check["counted_from"] = counted
        return {**base, "check": check}
    return None


def _procedure_of(report: dict, near: Path | None):
    """The procedure of the run, if its file is still the run's (same SHA-256); else None."""
    from fcp.language.procedure_files import resolve_procedure
    from fcp.language.procedure import load_procedure

    candidates = [near / report["procedure"]["file"]] if near is not None else []
    try:
        candidates.append(resolve_procedure(report["procedure"]["id"]))
    except InvalidInput:
        pass
    for path in candidates:
        if path.is_file():
            try:
                procedure = load_procedure(path)
            except InvalidInput:
                continue
            if procedure.sha256 == report["procedure"]["sha256"]:
                return procedure
    return None


def _fail(where, message: str, hint: str | None = None) -> InvalidInput:
    return InvalidInput(Problem(str(where), None, None, message), hint=hint)


def resolve_run(run: str, archive=None) -> tuple[Path, int | None, str | None]:
    """The run folder of RUN (a folder, or an archive run number; an existing folder of that name
    wins), its run number and the stack SHA-256 the archive recorded."""
    path = Path(run)
    if path.is_dir():
        return path, None, None
    if not run.isdigit():
        raise _fail(run, "no such run folder, and not a run number either: give a run folder (fcp-runs/...) or the "
                    "number of an archived run (fcp history lists them)")
    from fcp.run import run_commit
    from fcp.run.archive import RunArchive

    store = RunArchive(archive, explicit=archive is not None)
    if store.path.exists():
        run_commit.resolve_unfinished(store)
    row = store.get(int(run))  # ArchiveError: no such run, or interrupted
    what = f"run {row.run_id} ({row.procedure_id} issue {row.procedure_version}, status {row.status})"
    if row.stack_sha256 is None:
        stopped = next((c for c in row.checks if c.get("status") == "failed" and c.get("severity") == "hold"), None)
        why = f": stopped by hold check '{stopped['id']}'" if stopped else ""
        raise _fail(f"run {row.run_id}", f"{what} committed no TC stack{why}; there is nothing to export")
    if not row.output_dir or not Path(row.output_dir).is_dir():
        raise _fail(f"run {row.run_id}", f"{what}: its run folder {row.output_dir} is gone; the stack cannot be read")
    return Path(row.output_dir), row.run_id, row.stack_sha256


def load_run(run: str, archive=None) -> RunStack:
    """Read and check the committed stack of RUN (see the module docstring)."""
    from fcp.run import canonical
    from fcp.language.mission import find_mission_folder, load_mission

    folder, run_id, archived_sha = resolve_run(run, archive)
    stack_file, report_file = folder / "tc_stack.json", folder / "report.json"
    if not stack_file.is_file():
        if report_file.is_file():
            report = json.loads(report_file.read_text(encoding="utf-8"))
            stopped = report.get("stopped_by")
            why = (f" (stopped by hold check '{stopped.get('check') or stopped.get('id')}')" if stopped
                   else f" (status {report.get('status')})")
            raise _fail(folder, f"the run committed no TC stack{why}: there is nothing to export")
        raise _fail(folder, "not an fcp run folder: it has neither tc_stack.json nor report.json")
    try:
        stack = json.loads(stack_file.read_text(encoding="utf-8"))
        report = json.loads(report_file.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise _fail(folder, "the run folder has tc_stack.json but no report.json: it is not a complete run folder") from None
    except (OSError, ValueError) as exc:
        raise _fail(folder, f"cannot read the run folder's stack or report ({exc})") from None
    body = {k: v for k, v in stack.items() if k not in ("schema", "schema_version", "sha256")}
    digest = canonical.sha256(body)
    if digest != stack.get("sha256"):
        raise _fail(stack_file, f"tc_stack.json was altered: its content hashes to {digest}, its sha256 member says "
                    f"{stack.get('sha256')}; export the stack of an unaltered run folder")
    if report.get("tc_stack_sha256") != digest:
        raise _fail(report_file, f"report.json names stack {report.get('tc_stack_sha256')}, the folder holds {digest}: "
                    "the folder mixes two runs")
    if archived_sha is not None and archived_sha != digest:
        raise _fail(stack_file, f"the archive recorded stack {archived_sha} for run {run_id}, the folder holds {digest}")
    near = None
    location = next((s.get("location") for s in report.get("steps", []) if s.get("location")), None)
    if location:
        candidate = Path(location.rsplit(":", 1)[0]).parent
        near = candidate if candidate.is_dir() else None
    mission = load_mission(find_mission_folder(report["procedure"]["mission"], near))
    return RunStack(folder, stack, report, mission, run_id, _procedure_of(report, near))


def render(source: RunStack, fmt: str, seq_start: int = 0, source_id: int = 0) -> dict[str, bytes]:
    """The files of one export: suffix ('' for FILE itself) -> bytes."""
    if fmt == "json":
        return {"": (source.folder / "tc_stack.json").read_bytes()}
    if fmt == "txt":
        path = source.folder / "tc_stack.txt"
        if not path.is_file():
            raise _fail(path, "the run folder has no tc_stack.txt: export --format json instead")
        data = path.read_bytes()
        if source.sha256.encode() not in data:
            raise _fail(path, f"tc_stack.txt does not carry the stack SHA-256 {source.sha256}: it was altered")
        return {"": data}
    if fmt == "pus":
        from fcp.interfaces.pus_tc import stack_packets

        packets = stack_packets(source.stack, source.mission, source.verifier_stages(), seq_start, source_id)
        stream = b"".join(p.data for p in packets)
        offsets = []
        at = 0
        for p in packets:
            offsets.append(at)
            at += len(p.data)
        manifest = {
            "format": "fcp/pus-tc-packets", "standard": "ECSS-E-ST-70-41C (PUS-C) telecommands in CCSDS space packets",
            "stack_sha256": source.sha256, "procedure": source.stack["procedure"], "dry_run": source.stack["dry_run"],
            "packets_sha256": hashlib.sha256(stream).hexdigest(), "bytes": len(stream),
            "packets": [{"order": p.order, "tc": p.tc_id, "command": p.command, "apid": p.apid, "service": p.service,
                         "subtype": p.subtype, "seq_count": p.seq_count, "ack_flags": p.ack_flags, "source_id": p.source_id,
                         "offset": off, "length": len(p.data), "crc": f"0x{p.crc:04X}"} for p, off in zip(packets, offsets)],
        }
        return {MANIFEST_SUFFIX: (json.dumps(manifest, indent=2, sort_keys=True) + "\n").encode(), "": stream}
    if fmt == "ycs":
        from fcp.interfaces.yamcs_stack import yamcs_stack

        return {"": yamcs_stack(source).encode("utf-8")}
    if fmt == "spell":
        from fcp.interfaces.spell_procedure import spell_procedure

        return {"": spell_procedure(source).encode("utf-8")}
    raise _fail("--format", f"unknown format '{fmt}' (one of {', '.join(FORMATS)})")


def write_files(out: Path, files: dict[str, bytes]) -> list[Path]:
    """Write ``files`` (suffix -> bytes) as ``out`` + suffix, all or nothing, never replacing a file;
    the files are renamed into place in the given order (``out`` itself last)."""
    from fcp.run.run_commit import cannot_write, fsync_dir, rename_noreplace

    targets = [Path(str(out) + suffix) for suffix in files]
    for target in targets:
        if os.path.lexists(target):
            raise _fail(target, "already exists: choose another --out or remove it")
    temps: list[Path] = []
    placed: list[Path] = []
    try:
        for target, data in zip(targets, files.values()):
            temp = target.with_name(f".{target.name}.partial-{os.getpid()}")
            temps.append(temp)
            with open(temp, "wb") as stream:
                stream.write(data)
                stream.flush()
                os.fsync(stream.fileno())
        for temp, target in zip(temps, targets):
            rename_noreplace(temp, target)
            placed.append(target)
        fsync_dir(targets[0].parent)
    except FileExistsError as exc:
        _undo(temps, placed)
        raise _fail(exc.filename or out, "appeared while exporting: choose another --out or remove it") from None
    except OSError as exc:
        _undo(temps, placed)
        raise cannot_write(Path(out), exc) from None
    except BaseException:
        _undo(temps, placed)
        raise
    return targets


def _undo(temps: list[Path], placed: list[Path]) -> None:
    for path in temps + placed:
        try:
            os.unlink(path)
        except OSError:
            pass


def export_stack(run: str, fmt: str, out, archive=None, seq_start: int = 0, source_id: int = 0) -> list[Path]:
    """Export the committed stack of RUN (a run folder or an archived run number) as ``fmt``
    (pus, ycs, spell, json, txt) to ``out``; returns the files written."""
    if fmt not in FORMATS:
        raise _fail("--format", f"unknown format '{fmt}' (one of {', '.join(FORMATS)})")
    source = load_run(str(run), archive)
    return write_files(Path(out), render(source, fmt, seq_start, source_id))


def export_command(run: str, fmt: str, out: Path, archive, seq_start: int, source_id: int) -> int:
    """``fcp export-stack``: export, then say what was written."""
    import click

    source = load_run(str(run), archive)
    files = write_files(Path(out), render(source, fmt, seq_start, source_id))
    label = "DRY RUN " if source.stack.get("dry_run") else ""
    click.echo(f"{label}{source.stack['procedure']['id']}: {len(source.stack['commands'])} TCs exported as {fmt} "
               f"(stack sha256 {source.sha256})")
    for path in reversed(files):
        click.echo(f"  {path}")
    return 0
