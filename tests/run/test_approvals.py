"""Approved procedures: ``fcp approve`` records the SHA-256 of the exact content (procedure, mission
databases, every called procedure), ``fcp run`` refuses any other content unless
``--allow-unapproved``, an edit withdraws the approval and names the file, revocations are recorded
and never deleted, and the approval is carried by the report, the archive, history, show and the
checklists. Dry runs and validation need no approval."""
from __future__ import annotations

import hashlib
import json
import re
import shutil
import sqlite3

import pytest

from fcp.run.approvals import content_manifest, require_approval
from fcp.run.archive import RunArchive
from fcp.errors import InvalidInput
from fcp.language.procedure import load_procedure

from tests.conftest import REPO

PARENT = """\
id: FCP-AC9500
title: Set the RWA A and B reference momenta
version: "1.0"
mission: rosetta
purpose: Approval tests (no TM needed).
parameters:
  h: {type: number, unit: N.m.s, default: 1.5, description: reference momentum}
phases:
  preparation:
    - id: in_range
      check: {value: "abs(params.h)", le: sc.rwa.h_w_max_warning}
      severity: hold
    - tc: RWA_A.set_cmd_ang_mom
      with: {ang_mom: params.h}
    - id: wheel_b
      procedure: FCP-AC9501
      with: {h: params.h}
"""

CHILD = """\
id: FCP-AC9501
title: Set the RWA B reference momentum
version: "1.0"
mission: rosetta
purpose: Called by FCP-AC9500.
parameters:
  h: {type: number, unit: N.m.s, description: reference momentum}
phases:
  preparation:
    - id: wheel_c
      procedure: FCP-AC9502
      with: {h: params.h}
"""

GRANDCHILD = """\
id: FCP-AC9502
title: Set the RWA C reference momentum
version: "1.0"
mission: rosetta
purpose: Called by FCP-AC9501.
parameters:
  h: {type: number, unit: N.m.s, description: reference momentum}
phases:
  preparation:
    - tc: RWA_C.set_cmd_ang_mom
      with: {ang_mom: params.h}
"""

HINT = ("Hint: have this content approved (fcp approve {file} --by NAME), or run it unapproved with "
        "--allow-unapproved (recorded as unapproved in the report and the archive)\n")


@pytest.fixture
def site(tmp_path):
    """procedures/rosetta copied: the databases and three procedures calling one another."""
    mission = tmp_path / "rosetta"
    mission.mkdir()
    for name in ("spacecraft.yaml", "tc.yaml", "tm.yaml"):
        shutil.copy(REPO / "procedures" / "rosetta" / name, mission / name)
    for name, text in (("FCP-AC9500", PARENT), ("FCP-AC9501", CHILD), ("FCP-AC9502", GRANDCHILD)):
        (mission / f"{name}.yaml").write_text(text)
    return mission


def _sha(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _archive(tmp_path) -> RunArchive:
    return RunArchive(tmp_path / "archive.sqlite")  # the archive of the invoke fixture (FCP_ARCHIVE)


def _report(folder):
    return json.loads((folder / "report.json").read_text())


# -- approving ------------------------------------------------------------------------------------------
def test_approval_records_the_hash_of_every_file_of_the_content(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    result = invoke("approve", parent, "--by", "J.  Doe", "--comment", "FOP review board 12")
    assert result.exit_code == 0, result.output
    [approval] = _archive(tmp_path).approvals()
    expected = [("procedure", "FCP-AC9500.yaml"), ("database", "spacecraft.yaml"), ("database", "tc.yaml"),
                ("database", "tm.yaml"), ("sub-procedure", "FCP-AC9501.yaml"), ("sub-procedure", "FCP-AC9502.yaml")]
    assert [(f["role"], f["file"]) for f in approval.files] == expected
    assert [f["sha256"] for f in approval.files] == [_sha(site / name) for _, name in expected]
    # the content hash: SHA-256 of the RFC 8785 form of [[role, file, sha256], ...] (ASCII strings only
    # here, where RFC 8785 is compact JSON)
    listing = [[f["role"], f["file"], f["sha256"]] for f in approval.files]
    assert approval.content_sha256 == hashlib.sha256(json.dumps(listing, separators=(",", ":")).encode()).hexdigest()
    assert (approval.approval_id, approval.procedure_id, approval.procedure_version, approval.mission) == (
        1, "FCP-AC9500", "1.0", "rosetta")
    assert (approval.approved_by, approval.comment, approval.revoked) == ("J. Doe", "FOP review board 12", False)
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", approval.approved_utc)
    lines = result.output.splitlines()
    assert lines[0] == (f"approved FCP-AC9500 issue 1.0 ({parent}): approval 1 by J. Doe at {approval.approved_utc}, "
                        f"in {tmp_path / 'archive.sqlite'}")
    assert lines[1] == f"  content sha256 {approval.content_sha256}"
    assert lines[2:] == [f"  {role:<13} {name:<18} sha256 {_sha(site / name)}" for role, name in expected]


def test_a_procedure_that_does_not_validate_cannot_be_approved(invoke, site, tmp_path):
    broken = site / "FCP-AC9500.yaml"
    broken.write_text(PARENT.replace("sc.rwa.h_w_max_warning", "sc.rwa.h_w_max_warnin").replace(
        "RWA_A.set_cmd_ang_mom", "RWA_A.set_cmd_ang_mon"))
    validated = invoke("validate", broken)
    assert validated.exit_code == 1
    problems = [line for line in validated.output.splitlines() if line.startswith(str(broken) + ":")]
    assert len(problems) == 2
    result = invoke("approve", broken, "--by", "J. Doe")
    assert result.exit_code == 1
    assert result.output.splitlines() == [
        f"{broken}: not approved: the procedure does not validate (2 problems below); fix them (fcp validate {broken}), "
        "then approve it", *problems]
    assert _archive(tmp_path).approvals() == []
    # a called procedure that does not validate makes its caller invalid too
    broken.write_text(PARENT)
    (site / "FCP-AC9502.yaml").write_text(GRANDCHILD.replace("RWA_C", "RWA_Z"))
    result = invoke("approve", broken, "--by", "J. Doe")
    assert result.exit_code == 1
    assert result.output.startswith(f"{broken}: not approved: the procedure does not validate (1 problem below); "
                                    f"fix it (fcp validate {broken}), then approve it\n{broken}:")
    assert "sub-procedure FCP-AC9501 is invalid" in result.output
    assert _archive(tmp_path).approvals() == []


@pytest.mark.parametrize("args, message", [
    ((), "--by NAME is needed and must not be empty: who approves the procedure"),
    (("--by", "  "), "--by NAME is needed and must not be empty: who approves the procedure"),
    (("--by", "J. Doe", "--comment", " "), "--comment must not be empty (leave it out for no comment)"),
    (("--by", "J. Doe", "--reason", "x"), "--reason goes with --revoke (the comment of an approval is --comment TEXT)"),
    (("--by", "J. Doe", "--approval", "1"), "--approval N goes with --revoke"),
    (("--revoke", "--by", "J. Doe"), "--reason TEXT is needed and must not be empty: why the approval is revoked"),
    (("--revoke", "--reason", "x"), "--by NAME is needed and must not be empty: who revokes the approval"),
    (("--revoke", "--by", "J. Doe", "--reason", "x", "--comment", "c"),
     "--comment goes with an approval; a revocation takes --reason TEXT"),
    (("--list", "--by", "J. Doe"), "--list takes only FILE and --archive (found --by)"),
])
def test_approve_usage_errors(invoke, site, tmp_path, args, message):
    result = invoke("approve", site / "FCP-AC9500.yaml", *args)
    assert (result.exit_code, result.output) == (2, message + "\n")
    assert not (tmp_path / "archive.sqlite").exists() or _archive(tmp_path).approvals() == []


def test_approve_takes_an_id_as_fcp_run_does(invoke, tmp_path):
    result = invoke("approve", "FCP-AC0600", "--by", "J. Doe")
    assert result.exit_code == 0, result.output
    assert result.output.startswith(f"approved FCP-AC0600 issue 1.0 ({REPO / 'procedures' / 'rosetta' / 'FCP-AC0600.yaml'}): "
                                    "approval 1 by J. Doe at ")
    missing = invoke("approve", tmp_path / "nothere.yaml", "--by", "J. Doe")
    assert (missing.exit_code, missing.output) == (1, f"{tmp_path / 'nothere.yaml'}: file not found\n")


def test_approve_needs_a_file(invoke):
    result = invoke("approve", "--by", "J. Doe")
    assert (result.exit_code, result.output) == (2, "give the procedure FILE to approve (or --list)\n")
    result = invoke("approve", "--revoke", "--by", "J. Doe", "--reason", "x")
    assert (result.exit_code, result.output) == (2, "fcp approve --revoke needs the procedure FILE (or --approval N)\n")


# -- the gate of fcp run -------------------------------------------------------------------------------
def test_run_refuses_a_procedure_never_approved(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    result = invoke("run", parent, "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == (f"{parent}: not approved: FCP-AC9500 has never been approved (no approval of FCP-AC9500 "
                             f"in {tmp_path / 'archive.sqlite'})\n" + HINT.format(file=parent))
    assert not (tmp_path / "run").exists() and _archive(tmp_path).runs() == []


def test_approved_content_runs_and_every_artefact_carries_the_approval(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    assert invoke("approve", parent, "--by", "J. Doe", "--comment", "board 12").exit_code == 0
    [approval] = _archive(tmp_path).approvals()
    result = invoke("run", parent, "--operator", "ops", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    text = (f"approval 1 by J. Doe at {approval.approved_utc} (content sha256 {approval.content_sha256}); "
            "comment: board 12")
    assert f"\n  approved   {text}\n" in result.output
    report = _report(tmp_path / "run")
    files = content_manifest(load_procedure(parent))["files"]
    assert report["approval"] == {"state": "approved", "approval_id": 1, "approved_by": "J. Doe",
                                  "approved_utc": approval.approved_utc, "comment": "board 12",
                                  "content_sha256": approval.content_sha256, "files": files}
    _assert_follows_the_schema(report)
    [run] = _archive(tmp_path).runs()
    assert (run.approval_state, run.approval_id, run.approved_by, run.approval) == ("approved", 1, "J. Doe", report["approval"])
    history = invoke("history").output.splitlines()
    assert history[0].endswith("stack             approval") and history[1].endswith("  #1 J. Doe")
    shown = invoke("show", run.run_id).output
    assert f"\n  approval   {text}\n" in shown
    for f in files:
        assert f"\n             {f['role']:<13} {f['file']:<18} sha256 {f['sha256']}\n" in shown
    assert f"| Approval | {text} |" in (tmp_path / "run" / "checklist.md").read_text()
    html = (tmp_path / "run" / "checklist.html").read_text()
    assert f'<td id="approval" data-state="approved">{text}</td>' in html and "unapproved-banner" not in html


def _assert_follows_the_schema(report: dict) -> None:
    import jsonschema
    from referencing import Registry, Resource

    from fcp.resources import schema_path

    schemas = {name: json.loads(schema_path(name).read_text()) for name in ("tc_stack", "report")}
    registry = Registry().with_resources(
        [(s["$id"], Resource.from_contents(s)) for s in schemas.values()]
        + [("tc_stack.schema.json", Resource.from_contents(schemas["tc_stack"]))])
    jsonschema.Draft202012Validator(schemas["report"], registry=registry).validate(report)


@pytest.mark.slow
@pytest.mark.parametrize("edited, role", [("FCP-AC9500.yaml", "procedure"), ("spacecraft.yaml", "database"),
                                          ("tc.yaml", "database"), ("tm.yaml", "database"),
                                          ("FCP-AC9501.yaml", "sub-procedure"), ("FCP-AC9502.yaml", "sub-procedure")])
def test_any_edit_withdraws_the_approval_and_the_message_names_the_file(invoke, site, tmp_path, edited, role):
    parent = site / "FCP-AC9500.yaml"
    assert invoke("approve", parent, "--by", "J. Doe").exit_code == 0
    [approval] = _archive(tmp_path).approvals()
    before = _sha(site / edited)
    original = (site / edited).read_text()
    (site / edited).write_text(original + "# an edit that changes nothing but the bytes\n")
    result = invoke("run", parent, "--out", tmp_path / "run")
    assert result.exit_code == 1
    shown = parent if edited == parent.name else site / edited
    assert result.output == (
        f"{parent}: not approved: the content changed since approval 1 of FCP-AC9500 (by J. Doe at "
        f"{approval.approved_utc}): {shown} changed (sha256 {before[:16]}... at the approval, "
        f"{_sha(site / edited)[:16]}... now); any edit of the procedure, of a mission database or of a called "
        "procedure withdraws its approval\n" + HINT.format(file=parent))
    assert not (tmp_path / "run").exists() and _archive(tmp_path).runs() == []
    # the exact content again: approved again (same hashes), in the same process (no stale cache)
    (site / edited).write_text(original)
    assert invoke("run", parent, "--out", tmp_path / "run").exit_code == 0


def test_a_new_called_procedure_is_a_change_of_content(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    assert invoke("approve", parent, "--by", "J. Doe").exit_code == 0
    [approval] = _archive(tmp_path).approvals()
    (site / "FCP-AC9503.yaml").write_text(GRANDCHILD.replace("FCP-AC9502", "FCP-AC9503"))
    parent.write_text(PARENT + "    - id: wheel_c_again\n      procedure: FCP-AC9503\n      with: {h: params.h}\n")
    result = invoke("run", parent, "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert (f"since approval 1 of FCP-AC9500 (by J. Doe at {approval.approved_utc}): {parent} changed (sha256 "
            in result.output)
    assert (f"; {site / 'FCP-AC9503.yaml'} is new (a sub-procedure that was not part of the approved content); "
            in result.output)


def test_allow_unapproved_runs_and_is_recorded_everywhere(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    reason = (f"FCP-AC9500 has never been approved (no approval of FCP-AC9500 in {tmp_path / 'archive.sqlite'})")
    result = invoke("run", parent, "--allow-unapproved", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert f"\n  UNAPPROVED (--allow-unapproved): {reason}\n" in result.output
    report = _report(tmp_path / "run")
    manifest = content_manifest(load_procedure(parent))
    assert report["approval"] == {"state": "unapproved", "allowed_by": "--allow-unapproved", "reason": reason, **manifest}
    _assert_follows_the_schema(report)
    [run] = _archive(tmp_path).runs()
    assert (run.approval_state, run.approval_id, run.approved_by) == ("unapproved", None, None)
    assert run.approval == report["approval"]
    assert invoke("history").output.splitlines()[1].endswith("  UNAPPROVED (--allow-unapproved)")
    assert f"\n  approval   UNAPPROVED (--allow-unapproved): {reason}\n" in invoke("show", run.run_id).output
    md = (tmp_path / "run" / "checklist.md").read_text()
    assert md.startswith("> **UNAPPROVED PROCEDURE — run with --allow-unapproved (see Approval below)**\n")
    assert f"| Approval | **UNAPPROVED (--allow-unapproved): {reason}** |" in md
    html = (tmp_path / "run" / "checklist.html").read_text()
    assert ('<div class="banner" id="unapproved-banner">UNAPPROVED PROCEDURE — run with --allow-unapproved '
            "(see Approval below)</div>") in html
    assert f'<td id="approval" data-state="unapproved"><strong>UNAPPROVED (--allow-unapproved): {reason}</strong></td>' in html
    assert '@top-center { font-family: "DejaVu Sans", Arial, sans-serif; content: "UNAPPROVED PROCEDURE (--allow-unapproved)"' in html  # every printed page
    from tests.run.test_checklist_browser import _assert_parity

    assert _assert_parity(tmp_path / "run") > 10  # the HTML carries the banner and the row too
    # approved content with the flag: the flag permits, it does not demand; the run is approved
    assert invoke("approve", parent, "--by", "J. Doe").exit_code == 0
    assert invoke("run", parent, "--allow-unapproved", "--out", tmp_path / "run2").exit_code == 0
    assert _report(tmp_path / "run2")["approval"]["state"] == "approved"


def test_dry_run_and_validate_need_no_approval(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    assert invoke("validate", parent).exit_code == 0
    result = invoke("dry-run", parent, "--out", tmp_path / "dry")
    assert result.exit_code == 0, result.output
    assert "approv" not in result.output.lower()
    report = _report(tmp_path / "dry")
    assert report["approval"] == {"state": "not checked", "note": "dry run: a dry run needs no approval",
                                  **content_manifest(load_procedure(parent))}
    _assert_follows_the_schema(report)
    assert "| Approval | not checked (dry run: a dry run needs no approval) |" in (tmp_path / "dry" / "checklist.md").read_text()
    assert not (tmp_path / "archive.sqlite").exists()  # a dry run reads no archive
    assert invoke("dry-run", parent, "--allow-unapproved").exit_code == 2  # the flag is fcp run's only


# -- revocation --------------------------------------------------------------------------------------------
def test_revocation_is_recorded_never_deleted_and_refuses_the_run(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    assert invoke("approve", parent, "--by", "J. Doe").exit_code == 0
    assert invoke("run", parent, "--out", tmp_path / "run").exit_code == 0
    result = invoke("approve", parent, "--revoke", "--by", "K. Lead", "--reason", "wheel B limits under review")
    assert result.exit_code == 0, result.output
    [approval] = _archive(tmp_path).approvals()
    assert (approval.revoked_by, approval.revoke_reason) == ("K. Lead", "wheel B limits under review")
    assert result.output == (f"revoked approval 1 of FCP-AC9500 issue 1.0 (by J. Doe at {approval.approved_utc}): "
                             f"revoked by K. Lead at {approval.revoked_utc}: wheel B limits under review\n")
    refused = invoke("run", parent, "--out", tmp_path / "run2")
    assert refused.exit_code == 1
    assert refused.output == (f"{parent}: not approved: approval 1 of FCP-AC9500 as it is now (by J. Doe at "
                              f"{approval.approved_utc}) was revoked by K. Lead at {approval.revoked_utc}: wheel B "
                              "limits under review\n" + HINT.format(file=parent))
    # the run approved before says so, and that the approval was revoked since
    shown = invoke("show", "1").output
    assert (f"\n             revoked since, by K. Lead at {approval.revoked_utc}: wheel B limits under review\n"
            in shown)
    again = invoke("approve", parent, "--revoke", "--by", "K. Lead", "--reason", "twice")
    assert again.exit_code == 1
    assert again.output.startswith(f"{parent}: not revoked: no approval of FCP-AC9500 as it is now to revoke "
                                   "(approval 1 of FCP-AC9500 as it is now")
    by_number = invoke("approve", "--revoke", "--approval", "1", "--by", "K. Lead", "--reason", "twice")
    assert by_number.exit_code == 1
    assert by_number.output == (f"{tmp_path / 'archive.sqlite'}: approval 1 of FCP-AC9500 is already revoked (by K. Lead "
                                f"at {approval.revoked_utc}: wheel B limits under review)\n")
    with sqlite3.connect(tmp_path / "archive.sqlite") as connection:
        for statement, message in (("DELETE FROM approvals", "approvals are never deleted: revoke one instead"),
                                   ("UPDATE approvals SET approved_by = 'X'", "approvals are never changed: revoke one and approve again"),
                                   ("DELETE FROM approval_revocations", "revocations are never deleted")):
            with pytest.raises(sqlite3.IntegrityError, match=re.escape(message)):
                connection.execute(statement)
    # a new approval of the same content makes it runnable again; the revoked one stays revoked
    assert invoke("approve", parent, "--by", "K. Lead", "--comment", "limits confirmed").exit_code == 0
    assert invoke("run", parent, "--out", tmp_path / "run3").exit_code == 0
    assert [(a.approval_id, a.revoked) for a in _archive(tmp_path).approvals()] == [(1, True), (2, False)]


def test_revoking_an_approval_of_another_content_by_number(invoke, site, tmp_path):
    parent = site / "FCP-AC9500.yaml"
    assert invoke("approve", parent, "--by", "J. Doe").exit_code == 0
    original = parent.read_text()
    parent.write_text(original + "# edited\n")
    result = invoke("approve", parent, "--revoke", "--by", "K. Lead", "--reason", "superseded")
    assert result.exit_code == 1
    assert result.output.startswith(f"{parent}: not revoked: no approval of FCP-AC9500 as it is now to revoke (the "
                                    "content changed since approval 1 of FCP-AC9500")
    assert result.output.endswith("Hint: revoke an approval of another content with --approval N (fcp approvals "
                                  "FCP-AC9500 lists them)\n")
    wrong = invoke("approve", site / "FCP-AC9501.yaml", "--revoke", "--approval", "1", "--by", "K. Lead", "--reason", "x")
    assert wrong.exit_code == 1
    assert wrong.output == (f"{site / 'FCP-AC9501.yaml'}: not revoked: approval 1 is of FCP-AC9500 (rosetta), not of "
                            "FCP-AC9501 (rosetta)\n")
    assert invoke("approve", parent, "--revoke", "--approval", "1", "--by", "K. Lead", "--reason", "superseded").exit_code == 0
    parent.write_text(original)  # the approved content again, but its approval is revoked
    assert invoke("run", parent, "--out", tmp_path / "run").exit_code == 1
    missing = invoke("approve", "--revoke", "--approval", "7", "--by", "K. Lead", "--reason", "x")
    assert (missing.exit_code, missing.output) == (
        1, f"{tmp_path / 'archive.sqlite'}: no approval 7 to revoke (fcp approvals lists them)\n")


# -- listing -------------------------------------------------------------------------------------------------
def test_approvals_lists_who_when_and_what(invoke, site, tmp_path):
    parent, child = site / "FCP-AC9500.yaml", site / "FCP-AC9501.yaml"
    assert invoke("approvals").output == f"no approvals in {tmp_path / 'archive.sqlite'}\n"
    assert invoke("approve", parent, "--by", "J. Doe", "--comment", "board 12").exit_code == 0
    assert invoke("approve", child, "--by", "A. Author").exit_code == 0
    second = invoke("approve", parent, "--by", "K. Lead")  # a second signature of the same content
    first, _, _ = _archive(tmp_path).approvals()
    assert second.output.endswith(f"  (this content is also approved by J. Doe at {first.approved_utc}: approval 1)\n")
    assert invoke("approve", child, "--revoke", "--by", "K. Lead", "--reason", "merged into FCP-AC9500").exit_code == 0
    rows = _archive(tmp_path).approvals()
    listing = invoke("approvals")
    assert listing.exit_code == 0
    assert listing.output.splitlines() == [
        "approval  approved (UTC)        procedure      issue  by               content           state",
        f"       1  {rows[0].approved_utc}  FCP-AC9500     1.0    J. Doe           {rows[0].content_sha256[:16]}  active",
        "          comment: board 12",
        f"       2  {rows[1].approved_utc}  FCP-AC9501     1.0    A. Author        {rows[1].content_sha256[:16]}  "
        f"revoked {rows[1].revoked_utc} by K. Lead: merged into FCP-AC9500",
        f"       3  {rows[2].approved_utc}  FCP-AC9500     1.0    K. Lead          {rows[2].content_sha256[:16]}  active"]
    assert invoke("approve", "--list").output == listing.output
    one = invoke("approvals", "FCP-AC9500", "--files").output.splitlines()
    assert [line.split()[0] for line in one[1:] if line.split()[0].isdigit()] == ["1", "3"]
    assert f"          database      tc.yaml            sha256 {_sha(site / 'tc.yaml')}" in one
    now = invoke("approvals", parent).output.splitlines()
    assert now[-1] == f"{parent} as it is now: approved (approval 1, 3)"
    parent.write_text(PARENT + "# edited\n")
    now = invoke("approve", "--list", parent).output.splitlines()
    assert now[-1].startswith(f"{parent} as it is now: not approved: the content changed since approval 3 of FCP-AC9500 (by K. Lead")
    missing = invoke("approvals", "--archive", tmp_path / "none.sqlite")
    assert missing.exit_code == 1 and "no run archive there (no such file)" in missing.output


# -- the function fcp execute calls too ----------------------------------------------------------------------
def test_require_approval_is_the_gate_for_run_and_execute(invoke, site, tmp_path):
    procedure = load_procedure(site / "FCP-AC9500.yaml")
    archive = tmp_path / "archive.sqlite"
    with pytest.raises(InvalidInput) as caught:
        require_approval(procedure, archive, False)
    assert str(caught.value) == (f"{site / 'FCP-AC9500.yaml'}: not approved: FCP-AC9500 has never been approved (no "
                                 f"approval of FCP-AC9500 in {archive})\n" + HINT.format(file=site / "FCP-AC9500.yaml").rstrip("\n"))
    record = require_approval(procedure, archive, allow_unapproved=True)
    assert record["state"] == "unapproved" and record["allowed_by"] == "--allow-unapproved"
    assert invoke("approve", site / "FCP-AC9500.yaml", "--by", "J. Doe").exit_code == 0
    record = require_approval(procedure, RunArchive(archive), False)
    assert (record["state"], record["approval_id"], record["approved_by"]) == ("approved", 1, "J. Doe")
    assert record == require_approval(procedure, None, False)  # FCP_ARCHIVE (the invoke fixture's) by default


def test_the_content_is_the_same_wherever_the_files_are(invoke, site, tmp_path):
    """Hashes of file names and bytes, not paths: a copy of the approved content is approved."""
    assert invoke("approve", site / "FCP-AC9500.yaml", "--by", "J. Doe").exit_code == 0
    elsewhere = tmp_path / "checkout" / "rosetta"
    shutil.copytree(site, elsewhere)
    assert invoke("run", elsewhere / "FCP-AC9500.yaml", "--out", tmp_path / "run").exit_code == 0
    assert _report(tmp_path / "run")["approval"]["approval_id"] == 1
