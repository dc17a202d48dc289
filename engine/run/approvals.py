"""Approved procedures: who approved which exact content of a procedure, and the gate of ``fcp run``.

An approval (``fcp approve FILE --by NAME``) records, in the run archive (engine/run/archive.py, tables
``approvals`` and ``approval_revocations``), the SHA-256 of every file whose content makes the
procedure what it is — its **content**:

* the procedure file itself (role ``procedure``);
* the three mission databases it is validated and run against, ``spacecraft.yaml``, ``tc.yaml``
  and ``tm.yaml`` (role ``database``): a changed TC range or spacecraft value changes the stack;
* every procedure it calls, at any depth (role ``sub-procedure``): their TCs join the stack.

The content hash (``content_sha256``) is the SHA-256 of the RFC 8785 (JCS) form of the list
``[[role, file name, sha256], ...]`` (the procedure first, then the databases, then the
sub-procedures sorted by file name). It holds file *names*, not paths, so that the same content
approved in a repository checkout is approved when installed elsewhere; the procedure is identified
by its mission and id.

:func:`require_approval` is the one gate: ``fcp run`` (and ``fcp execute``) call it after loading the
procedure and before running anything. The content is approved when an approval of the same mission
and procedure id has the same content hash and has not been revoked; any edit of any of these files
withdraws the approval (the hashes no longer match) and reverting the edit restores it (the content
is the same again). ``fcp dry-run`` and ``fcp validate`` need no approval.

A revocation (``fcp approve FILE --revoke --by NAME --reason TEXT``) is a row of its own; approvals
and revocations are never updated nor deleted (triggers of the archive refuse it).
"""
from __future__ import annotations

import hashlib
from pathlib import Path

import click

from typing import TYPE_CHECKING

from fcp.run.archive import ApprovalRow, RunArchive
from fcp.errors import InvalidInput, Problem, UsageError

if TYPE_CHECKING:  # fcp approvals, history and show list without loading the validator (and numpy)
    from fcp.language.procedure import Procedure

DATABASE_FILES = ("spacecraft.yaml", "tc.yaml", "tm.yaml")
ALLOWED_BY = "--allow-unapproved"
HOW_TO_APPROVE = ("have this content approved (fcp approve {file} --by NAME), or run it unapproved with "
                  "--allow-unapproved (recorded as unapproved in the report and the archive)")


def now_utc() -> str:
    from fcp.language.timebase import utc_now

    return utc_now()


# -- content ----------------------------------------------------------------------------------------
def content_manifest(procedure: Procedure) -> dict:
    """``{"content_sha256": ..., "files": [{"role", "file", "sha256", ("id", "version")}, ...]}``.

    The hashes are those of the bytes the loaded procedure was built from (``Procedure.sha256``,
    ``Mission.sha256``), so that what is checked is what runs."""
    files = [{"role": "procedure", "file": procedure.path.name, "id": procedure.id, "version": procedure.version,
              "sha256": procedure.sha256}]
    files += [{"role": "database", "file": name, "sha256": procedure.mission.sha256[name]} for name in DATABASE_FILES]
    called: dict[str, Procedure] = {}

    def walk(p: Procedure) -> None:
        for child in p.calls.values():
            if child.path.name not in called:
                called[child.path.name] = child
                walk(child)

    walk(procedure)
    files += [{"role": "sub-procedure", "file": name, "id": child.id, "version": child.version, "sha256": child.sha256}
              for name, child in sorted(called.items())]
    from fcp.run import canonical

    listing = [[f["role"], f["file"], f["sha256"]] for f in files]
    digest = hashlib.sha256(canonical.jcs(listing)).hexdigest()
    return {"content_sha256": digest, "files": files}


def _paths(procedure: Procedure) -> dict[str, str]:
    """File name -> the path to show in a message (as the user gave the procedure, else absolute)."""
    paths = {name: str(path) for name, path in ((p.name, p) for p in procedure.mission.files.values())}

    def walk(p: Procedure) -> None:
        for child in p.calls.values():
            paths.setdefault(child.path.name, child.display)
            walk(child)

    walk(procedure)
    paths[procedure.path.name] = procedure.display
    return paths


def _differences(then: list[dict], now: list[dict], paths: dict[str, str]) -> list[str]:
    """What changed from the files of an approval to the files of today's content, in words."""
    before = {(f["role"], f["file"]): f["sha256"] for f in then}
    after = {(f["role"], f["file"]): f["sha256"] for f in now}
    changes = []
    for key, digest in after.items():
        role, name = key
        shown = paths.get(name, name)
        if key not in before:
            changes.append(f"{shown} is new (a {role} that was not part of the approved content)")
        elif before[key] != digest:
            changes.append(f"{shown} changed (sha256 {before[key][:16]}... at the approval, {digest[:16]}... now)")
    for (role, name) in before:
        if (role, name) not in after:
            changes.append(f"{name} is no longer part of it (a {role} of the approved content)")
    return changes


def _approved_record(approval: ApprovalRow, manifest: dict) -> dict:
    return {"state": "approved", "approval_id": approval.approval_id, "approved_by": approval.approved_by,
            "approved_utc": approval.approved_utc, "comment": approval.comment, **manifest}


def not_checked(procedure: Procedure, note: str = "dry run: a dry run needs no approval") -> dict:
    """The approval record of a dry run (``fcp dry-run``, ``fcp test``): not asked for, the content
    hashes still given so that the report says what was dry-run."""
    return {"state": "not checked", "note": note, **content_manifest(procedure)}


def _why_not(procedure: Procedure, manifest: dict, approvals: list[ApprovalRow], store: RunArchive) -> str:
    """Why the content of ``procedure`` is not approved, naming the approval it departs from."""
    name = procedure.id
    if not approvals:
        return f"{name} has never been approved (no approval of {name} in {store.path})"
    same = [a for a in approvals if a.content_sha256 == manifest["content_sha256"]]
    if same:  # every approval of this exact content was revoked
        a = same[-1]
        return (f"approval {a.approval_id} of {name} as it is now (by {a.approved_by} at {a.approved_utc}) was revoked "
                f"by {a.revoked_by} at {a.revoked_utc}: {a.revoke_reason}")
    active = [a for a in approvals if not a.revoked]
    a = (active or approvals)[-1]
    revoked = f", revoked since by {a.revoked_by} at {a.revoked_utc}" if a.revoked else ""
    changes = _differences(a.files, manifest["files"], _paths(procedure))
    return (f"the content changed since approval {a.approval_id} of {name} (by {a.approved_by} at {a.approved_utc}"
            f"{revoked}): {'; '.join(changes)}; any edit of the procedure, of a mission database or of a called "
            "procedure withdraws its approval")


def _store(archive) -> RunArchive:
    # an archive that does not exist yet holds no approval: the refusal says so (fcp run creates it)
    return archive if isinstance(archive, RunArchive) else RunArchive(archive)


def require_approval(procedure: Procedure, archive: RunArchive | str | Path | None = None,
                     allow_unapproved: bool = False) -> dict:
    """The approval of the exact content of ``procedure``, or refuse it.

    Parameters
    ----------
    procedure : Procedure
        As loaded by ``load_procedure`` (validated): its hashes are those of what will run.
    archive : RunArchive, path or None
        Where approvals are recorded: the run archive (None: ``$FCP_ARCHIVE``, else the user data
        folder's runs.sqlite, as ``fcp run``; a path is the ``--archive`` given).
    allow_unapproved : bool
        ``--allow-unapproved``: run the procedure even if its content is not approved; the record
        says so.

    Returns
    -------
    dict
        The record that goes into report.json (``approval``), the archive row and the checklists:
        ``{"state": "approved", "approval_id", "approved_by", "approved_utc", "comment",
        "content_sha256", "files"}``, or, with ``allow_unapproved`` when not approved,
        ``{"state": "unapproved", "allowed_by": "--allow-unapproved", "reason": <why not approved>,
        "content_sha256", "files"}``. ``files`` lists role, file name and SHA-256 of the procedure,
        the three databases and every called procedure.

    Raises
    ------
    InvalidInput
        (exit 1) when the content is not approved and ``allow_unapproved`` is False: the message
        says why — never approved; which file changed since which approval, by whom and when it was
        approved; or that the approval was revoked, by whom, when and why — and how to proceed.
    """
    store = _store(archive)
    manifest = content_manifest(procedure)
    approvals = store.approvals(procedure.id, procedure.mission.name)
    active = [a for a in approvals if not a.revoked and a.content_sha256 == manifest["content_sha256"]]
    if active:
        return _approved_record(active[-1], manifest)
    reason = _why_not(procedure, manifest, approvals, store)
    if allow_unapproved:
        return {"state": "unapproved", "allowed_by": ALLOWED_BY, "reason": reason, **manifest}
    raise InvalidInput(Problem(procedure.display, None, None, f"not approved: {reason}"),
                       hint=HOW_TO_APPROVE.format(file=procedure.display))


def describe(record: dict) -> str:
    """One line for the terminal, ``fcp show`` and the checklists."""
    if record["state"] == "approved":
        comment = f"; comment: {record['comment']}" if record.get("comment") else ""
        return (f"approval {record['approval_id']} by {record['approved_by']} at {record['approved_utc']} "
                f"(content sha256 {record['content_sha256']}){comment}")
    if record["state"] == "unapproved":
        return f"UNAPPROVED ({record['allowed_by']}): {record['reason']}"
    return f"not checked ({record.get('note', '')})"


# -- the verbs ----------------------------------------------------------------------------------------
def _load(path: Path, what: str) -> Procedure:
    """The procedure FILE (or id, as fcp run takes it), validated."""
    from fcp.language.procedure_files import resolve_procedure
    from fcp.language.procedure import load_procedure

    path = resolve_procedure(str(path))
    if not path.is_file():
        return load_procedure(path)  # its own message: file not found, a directory
    try:
        return load_procedure(path)
    except InvalidInput as exc:
        count = len(exc.problems)
        header = Problem(str(path), None, None,
                         f"{what}: the procedure does not validate ({count} problem{'s' if count != 1 else ''} below); "
                         f"fix {'them' if count != 1 else 'it'} (fcp validate {path}), then approve it")
        raise InvalidInput([header, *exc.problems], hint=exc.hint) from None


def _name(text: str | None, option: str, what: str) -> str:
    if text is None or not text.strip():
        raise UsageError(f"{option} is needed and must not be empty: {what}")
    return " ".join(text.split())


def approve(path: Path, by: str | None, comment: str | None, archive) -> int:
    """``fcp approve FILE --by NAME``: record an approval of the exact content of FILE."""
    by = _name(by, "--by NAME", "who approves the procedure")
    if comment is not None and not comment.strip():
        raise UsageError("--comment must not be empty (leave it out for no comment)")
    procedure = _load(path, "not approved")
    manifest = content_manifest(procedure)
    store = RunArchive(archive)
    store.check_writable()
    earlier = [a for a in store.approvals(procedure.id, procedure.mission.name)
               if not a.revoked and a.content_sha256 == manifest["content_sha256"]]
    from fcp import __version__

    approval_id = store.add_approval(procedure.mission.name, procedure.id, procedure.version, procedure.display,
                                     manifest["content_sha256"], manifest["files"], by, now_utc(),
                                     " ".join(comment.split()) if comment else None, __version__)
    approval = store.approval(approval_id)
    click.echo(f"approved {procedure.id} issue {procedure.version} ({procedure.display}): approval {approval_id} by "
               f"{approval.approved_by} at {approval.approved_utc}, in {store.path}")
    click.echo(f"  content sha256 {manifest['content_sha256']}")
    for f in manifest["files"]:
        click.echo(f"  {f['role']:<13} {f['file']:<18} sha256 {f['sha256']}")
    for a in earlier:
        click.echo(f"  (this content is also approved by {a.approved_by} at {a.approved_utc}: approval {a.approval_id})")
    return 0


def revoke(path: Path | None, approval_id: int | None, by: str | None, reason: str | None, archive) -> int:
    """``fcp approve FILE --revoke --by NAME --reason TEXT``: revoke every approval of the content
    FILE has now (``--approval N``: that approval, whatever the file is now). Recorded, not deleted."""
    by = _name(by, "--by NAME", "who revokes the approval")
    reason = _name(reason, "--reason TEXT", "why the approval is revoked")
    store = RunArchive(archive, explicit=archive is not None)
    if approval_id is not None:
        approval = store.approval(approval_id)
        if approval is None:
            raise InvalidInput(Problem(str(store.path), None, None,
                                       f"no approval {approval_id} to revoke (fcp approvals lists them)"))
        targets = [approval]
        if path is not None:
            procedure = _load(path, "not revoked")
            if (procedure.mission.name, procedure.id) != (approval.mission, approval.procedure_id):
                raise InvalidInput(Problem(procedure.display, None, None,
                    f"not revoked: approval {approval_id} is of {approval.procedure_id} ({approval.mission}), "
                    f"not of {procedure.id} ({procedure.mission.name})"))
    else:
        if path is None:
            raise UsageError("fcp approve --revoke needs the procedure FILE (or --approval N)")
        procedure = _load(path, "not revoked")
        manifest = content_manifest(procedure)
        approvals = store.approvals(procedure.id, procedure.mission.name)
        targets = [a for a in approvals if a.content_sha256 == manifest["content_sha256"] and not a.revoked]
        if not targets:
            raise InvalidInput(Problem(procedure.display, None, None,
                f"not revoked: no approval of {procedure.id} as it is now to revoke ({_why_not(procedure, manifest, approvals, store)})"),
                hint=f"revoke an approval of another content with --approval N (fcp approvals {procedure.id} lists them)")
    for approval in targets:
        if approval.revoked:
            raise InvalidInput(Problem(str(store.path), None, None,
                f"approval {approval.approval_id} of {approval.procedure_id} is already revoked (by {approval.revoked_by} at "
                f"{approval.revoked_utc}: {approval.revoke_reason})"))
    when = now_utc()
    for approval in targets:
        store.revoke_approval(approval.approval_id, by, when, reason)
        click.echo(f"revoked approval {approval.approval_id} of {approval.procedure_id} issue {approval.procedure_version} "
                   f"(by {approval.approved_by} at {approval.approved_utc}): revoked by {by} at {when}: {reason}")
    return 0


def list_approvals(procedure: str | None, archive, files: bool = False) -> int:
    """``fcp approvals [PROCEDURE]``: the approvals, oldest first; PROCEDURE is an id or a file (a
    file also says whether its content as it is now is approved)."""
    store = RunArchive(archive, explicit=archive is not None)
    current = None
    procedure_id = procedure
    if procedure is not None and (procedure.endswith((".yaml", ".yml")) or Path(procedure).is_file()):
        current = _load(Path(procedure), "cannot tell whether it is approved")
        procedure_id = current.id
    rows = store.approvals(procedure_id, current.mission.name if current else None)
    if not rows:
        click.echo(f"no approvals in {store.path}" + (f" for {procedure_id}" if procedure_id else ""))
    else:
        click.echo(f"{'approval':>8}  {'approved (UTC)':<20}  {'procedure':<14} {'issue':<6} {'by':<16} {'content':<16}  state")
        for a in rows:
            state = f"revoked {a.revoked_utc} by {a.revoked_by}: {a.revoke_reason}" if a.revoked else "active"
            click.echo(f"{a.approval_id:>8}  {a.approved_utc:<20}  {a.procedure_id:<14} {a.procedure_version:<6} "
                       f"{a.approved_by:<16} {a.content_sha256[:16]}  {state}")
            if a.comment:
                click.echo(f"{'':>10}comment: {a.comment}")
            if files:
                for f in a.files:
                    click.echo(f"{'':>10}{f['role']:<13} {f['file']:<18} sha256 {f['sha256']}")
    if current is not None:
        manifest = content_manifest(current)
        active = [a for a in rows if not a.revoked and a.content_sha256 == manifest["content_sha256"]]
        if active:
            click.echo(f"{current.display} as it is now: approved (approval {', '.join(str(a.approval_id) for a in active)})")
        else:
            click.echo(f"{current.display} as it is now: not approved: {_why_not(current, manifest, rows, store)}")
    return 0
