"""A TC stack as a SPELL procedure (SES' Satellite Procedure Execution Language and Library).

SPELL procedures are Python (2.5 on the SPELL server) calling SPELL's functions, the SPELL
Language Manual's Appendix A (software version 2.0.5, UGCS-USL-SPELL-SUM_08_002): ``Send``
(§4.5: ``command``, ``args`` as ``[name, value, {modifiers}]``, ``Confirm``), ``WaitFor`` (§4.6.3:
a TM condition ``[name, operator, value]``; with ``Delay`` it fails when the condition is not
met within that time), ``Prompt`` (§4.12, ``OK_CANCEL``, ``YES_NO``), ``Step`` (§4.14.1),
``Display`` (§4.9) and ``Abort`` (§4.14.3); failures are handled by the ``OnFailure`` and
``PromptUser`` modifiers (§3.3, §3.4). Nothing else is called, no module imported.

The header block is the one the SPELL server parses (SPELL_PRD SPELLprocedure.C): a line of only
``#`` opens and closes it, ``# KEY : value`` lines are properties (NAME, SPACECRAFT — checked
against the spacecraft the procedure runs for —, REVISION HISTORY ...); a value holding a second
colon is read as ``<?>``, so fcp writes none. ``STACK SHA-256`` carries the stack's identity.

What the procedure does, in checklist order: per TC of the stack its Go/No-Go (a YES_NO prompt,
NO aborts), the Send with the engineering values (``Confirm=True`` for a critical TC), then one
WaitFor per TC verifier (window start as a plain wait, then the condition within stop - start;
on fail as the verifier says: abort -> ABORT, ask -> the operator chooses, continue -> SKIP
without prompting, retry -> the operator may REPEAT); a manual step is an OK_CANCEL prompt with the
expected TM (CANCEL aborts); a verify step of the procedure a WaitFor of its condition within its
window; a wait step a WaitFor of its duration.
"""
from __future__ import annotations

import re

from fcp.errors import InvalidInput, Problem
from fcp.interfaces.yamcs_stack import tm_value, verify_condition

OPERATORS = {"eq": "eq", "ne": "neq", "lt": "lt", "le": "le", "gt": "gt", "ge": "ge"}
ON_FAIL = {"abort": "OnFailure=ABORT", "ask": "OnFailure=ABORT|SKIP|REPEAT|CANCEL",
           "continue": "OnFailure=SKIP, PromptUser=False", "retry": "OnFailure=ABORT|REPEAT"}


def _header_value(text: str) -> str:
    """A header property value: one line, no colon (SPELL would read the property as '<?>')."""
    return re.sub(r"\s+", " ", str(text)).replace(":", " -").strip()


def _literal(value) -> str:
    """A Python literal valid in Python 2.5 and 3: the repr of plain data (numbers, strings,
    booleans and nested lists of them)."""
    return repr(value)


def spell_procedure(source) -> str:
    """The SPELL procedure (Python text) of a committed stack (engine/stack_export.RunStack)."""
    stack, sha = source.stack, source.sha256
    proc = stack["procedure"]
    lines = ["# -*- coding: utf-8 -*-", "#" * 80, "#",
             f"# NAME          : {_header_value(proc['id'] + ' ' + proc['title'])}",
             f"# DESCRIPTION   : {_header_value('TC stack of ' + proc['id'] + ' issue ' + proc['version'] + ' with its verifications, exported by fcp export-stack' + (' from a DRY RUN, NOT FOR UPLINK' if stack['dry_run'] else ''))}",
             "#",
             f"# SPACECRAFT    : {_header_value(proc['spacecraft'])}",
             f"# SPECIFICATION : {_header_value(proc['id'] + ' issue ' + proc['version'] + ' (' + proc['file'] + ' sha256 ' + proc['sha256'] + ')')}",
             f"# STACK SHA-256 : {sha}",
             f"# DATABASE      : {_header_value(proc['mission'] + ' TC and TM databases of fcp')}",
             "# CATEGORY      : AOCS flight control procedures",
             "#",
             "# DEVELOPED     : fcp export-stack",
             "# VERIFIED      : -",
             "# VALIDATED     : -",
             "#",
             "# REVISION HISTORY:",
             "#",
             "# DATE          REV   AUTHOR      DESCRIPTION",
             "# ===========   ===   =========   ==============================================",
             f"# -             {_header_value(proc['version']):<5} fcp         exported from TC stack {sha[:16]}",
             "#", "#" * 80, ""]
    lines.append(f"STACK_SHA256 = {sha!r}")
    lines.append(f"Display({(proc['id'] + ' issue ' + proc['version'] + ': TC stack ').__repr__()} + STACK_SHA256)")
    if stack["dry_run"]:
        lines.append("Display('DRY RUN - NOT FOR UPLINK', Severity=WARNING)")
    by_order = {c["order"]: c for c in stack["commands"]}
    exported = []
    for record in source.steps():
        kind = record.get("kind")
        number = str(record.get("number", record["id"]))
        if kind == "tc" and record.get("status") == "stacked":
            tc = by_order[record["tc"]["order"]]
            exported.append(tc["order"])
            lines.append("")
            lines.append(f"Step({number!r}, {record['title']!r})")
            lines.extend(_tc_lines(source, tc, record))
        elif kind == "manual" and "action" in record:
            text = f"Manual ({record['id']}): {record['action']}"
            if record.get("expect"):
                text += f" Expected: {record['expect']}."
            lines += ["", f"Step({number!r}, {record['title']!r})",
                      f"if not Prompt({text!r}, Type=OK_CANCEL):",
                      f"    Abort({('manual step ' + record['id'] + ' not done').__repr__()})"]
        elif kind == "wait" and "wait_s" in record:
            lines += ["", f"Step({number!r}, {record['title']!r})", f"WaitFor({_literal(float(record['wait_s']))})"]
        elif kind == "verify" and record.get("check"):
            lines += ["", f"Step({number!r}, {record['title']!r})"]
            lines.extend(_verify_lines(source, record))
    if sorted(exported) != sorted(by_order):
        raise InvalidInput(Problem(str(source.folder / "report.json"), None, None,
                                   f"the report's TC steps ({sorted(exported)}) are not the stack's TCs ({sorted(by_order)})"))
    lines += ["", f"Display({(proc['id'] + ': every TC of stack ').__repr__()} + STACK_SHA256 + ' sent and verified')", ""]
    return "\n".join(lines)


def _tc_lines(source, tc: dict, record: dict) -> list[str]:
    out = []
    if tc.get("go_no_go"):
        out += [f"if not Prompt({('GO / NO-GO: ' + tc['go_no_go']).__repr__()}, Type=YES_NO):",
                f"    Abort({('NO-GO before ' + tc['id'] + ' ' + tc['command']).__repr__()})"]
    if tc.get("critical"):
        out.append(f"Display({('CRITICAL COMMAND ' + tc['id'] + ': ' + tc['critical']['reason']).__repr__()}, Severity=WARNING)")
    args = []
    for p in tc["parameters"]:
        unit = f", {{Units: {p['unit']!r}}}" if p.get("unit") and p["unit"] != "1" else ""
        args.append(f"[{p['name']!r}, {_literal(p['value'])}{unit}]")
    call = f"Send(command={tc['id']!r}"
    if args:
        call += ", args=[" + ", ".join(args) + "]"
    if tc.get("critical"):
        call += ", Confirm=True"
    out.append(f"# TC {tc['order']} of the stack: {tc['command']} ({tc['description']})")
    out.append(call + ")")
    for v in record.get("verifiers", []):
        start, stop = v["window_s"]
        out.append(f"# verifier {v['stage']}: {v['condition']} {v['window']}; on fail {v['on_fail']}")
        if start > 0:
            out.append(f"WaitFor({_literal(float(start))})")
        kind = "retry" if str(v["on_fail"]).startswith("retry") else v["on_fail"]
        condition = f"[{v['tm']!r}, {OPERATORS[v['op']]}, {_literal(tm_value(source, v['tm'], v['value']))}]"
        out.append(f"WaitFor({condition}, Delay={_literal(float(stop - start))}, {ON_FAIL.get(kind, ON_FAIL['abort'])})")
    return out


def _verify_lines(source, record: dict) -> list[str]:
    check = record["check"]
    mnemonic, op, text = verify_condition(record)
    condition = f"[{mnemonic!r}, {OPERATORS[op]}, {_literal(tm_value(source, mnemonic, text))}]"
    counted = f" counted from the {check['counted_from']}" if check.get("counted_from") else ""
    out = [f"# {record['id']}: {check['expression']} within {check.get('limit')} s{counted}"]
    if check.get("limit") is not None:
        out.append(f"WaitFor({condition}, Delay={_literal(float(check['limit']))}, OnFailure=ABORT|SKIP|REPEAT)")
    else:
        out.append(f"WaitFor({condition}, OnFailure=ABORT|SKIP|REPEAT)")
    return out
