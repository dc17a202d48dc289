"""Waivers: which checks an operator may waive, and the refusal of every waiver that would not apply.

A waiver (``--waive CHECK_ID --reason TEXT``) either applies to a check of the procedure, and is
recorded with its reason, or is refused before the run starts: an unknown id (with the closest
id), the same check waived twice, or a check that cannot be waived.  A waiver of a check that
then passes (or is never reached) is recorded in the report as ``unused`` and said so on the
terminal: the operator learns that it did not matter.

What can be waived: ``check`` steps and ``verify`` steps (a TM condition), in this procedure and
in the procedures it calls (``<call step>.<check id>``): the kinds whose ``waivable`` is set
(fcp.language.steps).  What cannot: the range check of a TC parameter (``<tc step>.<parameter>.range``).
A value outside the range of the TC database is not a judgement the operator can overrule: the
on-board software refuses it or, encoded anyway, reads another value; the fix is in the inputs
that produced it.  Nor can a check whose value is NaN or inf: no reason makes it a value.
"""
from __future__ import annotations

import difflib

from fcp.errors import InvalidInput, Problem, UsageError
from fcp.language.checks import CheckResult
from fcp.language.procedure_model import Procedure
from fcp.language.steps import KINDS, kind_of

WAIVABLE_KINDS = tuple(kind.name for kind in KINDS if kind.waivable)


def waivable_checks(procedure: Procedure) -> list[str]:
    """Ids an operator can waive: check and verify steps, and those of the sub-procedures
    (``<call step>.<id>``)."""
    ids: list[str] = []
    for step in procedure.steps:
        if kind_of(step).waivable:
            ids.append(step.id)
        elif step.id in procedure.calls:
            ids.extend(f"{step.id}.{inner}" for inner in waivable_checks(procedure.calls[step.id]))
    return ids


def tc_range_checks(procedure: Procedure) -> dict[str, str]:
    """Ids of the TC parameter range checks (never waivable) -> the range, for messages."""
    out: dict[str, str] = {}
    for step in procedure.steps:
        out.update(kind_of(step).range_checks(step, procedure.mission))
        if step.id in procedure.calls:
            out.update({f"{step.id}.{k}": v for k, v in tc_range_checks(procedure.calls[step.id]).items()})
    return out


def judge(check: CheckResult, waivable: bool, waivers: dict[str, str], operator: str | None) -> None:
    """The status of a check just made: passed, failed, or waived when it failed, its kind is
    waivable and a waiver names it; a waiver of a NaN or inf is refused (said in the report)."""
    check.status = "passed" if check.passed else "failed"
    if not check.passed and check.id in waivers and check.problem:
        check.waiver_refused = f"{check.problem}: a non-finite value cannot be waived"
    elif not check.passed and waivable and check.id in waivers:
        check.status = "waived"
        check.waiver = {"reason": waivers[check.id], "operator": operator}


def refuse_duplicates(check_ids: tuple[str, ...] | list[str]) -> None:
    """The same check waived twice (with one reason or two) is refused: which reason stands
    would be a guess."""
    seen: set[str] = set()
    for check_id in check_ids:
        if check_id in seen:
            raise InvalidInput(Problem("--waive", None, None,
                f"check '{check_id}' is waived twice: give one --waive {check_id} with one --reason"))
        seen.add(check_id)


def refuse_inapplicable(procedure: Procedure, waivers: dict[str, str]) -> None:
    """Every waiver names a waivable check of ``procedure``, or the run is refused with all the
    waivers that do not."""
    waivable = waivable_checks(procedure)
    ranges = tc_range_checks(procedure)
    steps = {s.id: s for s in procedure.steps}
    problems = []
    for check_id in waivers:
        if check_id in waivable:
            continue
        if check_id in ranges:
            message = (f"'{check_id}' is the range check of a TC parameter (range {ranges[check_id]}), which cannot be "
                       "waived: a value outside the TC database range is refused or misread on board; correct the "
                       "parameters or inputs that produce it")
        elif check_id in steps:
            message = (f"'{check_id}' is a {steps[check_id].kind} step, not a check: only check and verify steps can be "
                       f"waived (checks: {', '.join(waivable) or 'none'})")
        else:
            close = difflib.get_close_matches(check_id, waivable, n=1, cutoff=0.6)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            message = f"no check '{check_id}' in {procedure.id}{hint}; checks that can be waived: {', '.join(waivable) or 'none'}"
        problems.append(Problem("--waive", None, None, message))
    if problems:
        raise InvalidInput(problems)


def waiver_records(waivers: dict[str, str], operator: str | None, checks: list[CheckResult],
                   steps: list[dict]) -> list[dict]:
    """One record per waiver given, in the order given: ``applied`` (it let a failed check pass)
    or ``unused`` with why (the check passed, its step was skipped, or it was not reached)."""
    by_id = {c.id: c for c in checks}
    skipped: set[str] = set()

    def walk(records, prefix):
        for s in records:
            if s.get("status") == "skipped":
                skipped.add(prefix + s["id"])
            walk(s.get("substeps") or [], f"{prefix}{s['id']}.")

    walk(steps, "")
    out = []
    for check_id, reason in waivers.items():
        record = {"check": check_id, "reason": reason, "operator": operator}
        check = by_id.get(check_id)
        if check is not None and check.status == "waived":
            record["status"] = "applied"
        else:
            record["status"] = "unused"
            if check is not None:
                record["note"] = "the check passed"
            elif check_id in skipped:
                record["note"] = "its step was skipped (when: false)"
            else:
                record["note"] = "the check was not reached (phase not run or run stopped before it)"
        out.append(record)
    return out


def check_command_line(params, waive, reasons) -> None:
    """The shape of a run's command line (usage errors, exit 2; the values are the procedure's,
    judged later as input): every --waive with its non-empty --reason, no check waived twice,
    every --param NAME=VALUE with a value. Shared by fcp run, dry-run, execute and replay."""
    if len(waive) != len(reasons):
        raise UsageError(f"every --waive CHECK_ID needs its --reason TEXT ({len(waive)} --waive, {len(reasons)} --reason)")
    if any(not r.strip() for r in reasons):
        raise UsageError("a waiver needs a written reason: --reason must not be empty")
    refuse_duplicates(waive)
    for pair in params:
        name, equals, value = pair.partition("=")
        if not equals or not value.strip():
            raise UsageError(f"--param {pair}: no value; give --param NAME=VALUE (e.g. --param mode=torsion)")
