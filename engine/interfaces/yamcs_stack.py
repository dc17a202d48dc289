"""A TC stack as a Yamcs command stack file (``*.ycs``, the JSON "steps" format of Yamcs web).

The format is Yamcs' own (yamcs/yamcs, yamcs-web StackFormatter.toJSON writes it, the web
app's parseYCS and the server's org.yamcs.activities.Stack.fromJson read it; the second version,
told from the first by ``steps`` instead of ``commands``, has no version member):
``{"$schema", "steps": [...], "advancement": {"acknowledgment", "wait"}}`` where a step is

- ``{"type": "command", "name", "namespace", "arguments": [{"name", "value"}], "comment"}``;
- ``{"type": "text", "text"}`` (Markdown);
- ``{"type": "verify", "condition": [{"parameter", "operator", "value"}], "delay", "timeout",
  "comment"}``, operators ``eq neq lt lte gt gte``, delay and timeout in milliseconds.

What fcp writes, in checklist order:

- a first text step naming the procedure, the stack SHA-256 and the procedure SHA-256 (and the
  DRY RUN banner); every command's comment repeats the stack hash and its place in the stack;
- per TC of the stack: its Go/No-Go and its critical marking as text steps, the command (the TC
  identifier in the alias name space ``id`` of fcp export-mdb's XTCE, the engineering values by
  parameter name: Yamcs encodes them from its mission database; the ``<name>_count`` arguments
  export-mdb adds before free-length arrays are given their lengths), then one verify step per TC verifier (window counted from the
  release: delay = start, timeout = stop - start);
- a manual step: a text step with the action and the expected TM;
- a verify step of the procedure: a verify step (timeout = its ``within``), counted, as the stack
  runs in order, from the end of the step before it;
- a wait step: a text step saying the wait (a Yamcs stack has no wait step).

The stack advances on ``Acknowledge_Released``: fcp's verifier windows count from the release.
Names: commands by TC identifier (alias name space ``id``), TM parameters by mnemonic qualified
by ``/<mission>`` (the space system fcp export-mdb writes).
"""
from __future__ import annotations

import json
import re

from fcp.errors import InvalidInput, Problem

YCS_SCHEMA = "https://yamcs.org/schema/stack.schema.json"
#: The alias name space of the TC identifiers in the XTCE of fcp export-mdb (engine/interfaces/xtce_export.py):
#: a stack names each command by its identifier there, as operators know it.
ID_ALIASES = "id"
OPERATORS = {"eq": "eq", "ne": "neq", "lt": "lt", "le": "lte", "gt": "gt", "ge": "gte"}
SYMBOLS = {"==": "eq", "!=": "ne", "<": "lt", "<=": "le", ">": "gt", ">=": "ge"}
CONDITION = re.compile(r"^(\S+) (==|!=|<=|>=|<|>) (.+)$")
ADVANCEMENT = {"acknowledgment": "Acknowledge_Released", "wait": 0}


def _ms(seconds: float) -> int:
    return int(round(float(seconds) * 1000))


def tm_value(source, mnemonic: str, text):
    """A verify value typed as the TM database types the mnemonic."""
    definition = source.mission.tm.get(mnemonic)
    if definition is not None and definition.type in ("enum", "string"):
        return str(text)
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return text
    try:
        number = float(text)
    except ValueError:
        return str(text)
    return int(number) if number.is_integer() else number


def qualified(source, name: str) -> str:
    return f"/{source.mission.name}/{name}"


def yamcs_stack(source) -> str:
    """The Yamcs stack file (JSON text) of a committed stack (engine/stack_export.RunStack)."""
    stack, sha = source.stack, source.sha256
    proc = stack["procedure"]
    banner = "**DRY RUN - NOT FOR UPLINK**\n\n" if stack["dry_run"] else ""
    steps = [{"type": "text", "text": (
        f"{banner}# {proc['id']} issue {proc['version']}: {proc['title']}\n\n"
        f"fcp TC stack SHA-256 `{sha}` (RFC 8785 hash of tc_stack.json), {len(stack['commands'])} TCs\n\n"
        f"Procedure {proc['file']} SHA-256 `{proc['sha256']}`; mission {proc['mission']} ({proc['spacecraft']}); "
        f"phases {', '.join(stack['phases'])}")}]
    by_order = {c["order"]: c for c in stack["commands"]}
    exported = []
    for record in source.steps():
        kind = record.get("kind")
        if kind == "tc" and record.get("status") == "stacked":
            tc = by_order[record["tc"]["order"]]
            exported.append(tc["order"])
            steps.extend(_command_steps(source, tc, record))
        elif kind == "manual" and "action" in record:
            text = f"**Manual** ({record['id']}): {record['action']}"
            if record.get("expect"):
                text += f"\n\nExpected: {record['expect']}"
            steps.append({"type": "text", "text": text})
        elif kind == "wait" and "wait_s" in record:
            steps.append({"type": "text", "text": f"**Wait** {record['wait_s']:g} s ({record['id']})"})
        elif kind == "verify" and record.get("check"):
            steps.append(_verify_step(source, record))
    if sorted(exported) != sorted(by_order):
        raise InvalidInput(Problem(str(source.folder / "report.json"), None, None,
                                   f"the report's TC steps ({sorted(exported)}) are not the stack's TCs ({sorted(by_order)})"))
    return json.dumps({"$schema": YCS_SCHEMA, "steps": steps, "advancement": dict(ADVANCEMENT)}, indent=2,
                      ensure_ascii=False) + "\n"


def _command_steps(source, tc: dict, record: dict) -> list[dict]:
    out = []
    if tc.get("go_no_go"):
        out.append({"type": "text", "text": f"**GO / NO-GO** before {tc['id']} {tc['command']}: {tc['go_no_go']}"})
    if tc.get("critical"):
        out.append({"type": "text", "text": f"**CRITICAL COMMAND** {tc['id']} {tc['command']}: {tc['critical']['reason']}"})
    command = {"type": "command", "name": tc["id"], "namespace": ID_ALIASES,
               "comment": f"fcp stack {source.sha256[:16]}... TC {tc['order']}/{len(source.stack['commands'])}: "
                          f"{tc['command']} - {tc['description']} (step {tc['step']})"}
    if tc["parameters"]:
        from fcp.interfaces.xtce_export import added_count_arguments

        counts = added_count_arguments(source.mission.commands[tc["command"]].parameters)
        command["arguments"] = []
        for p in tc["parameters"]:
            if p["name"] in counts:  # the length XTCE needs before a free-length array
                command["arguments"].append({"name": counts[p["name"]], "value": len(p["value"])})
            command["arguments"].append({"name": p["name"], "value": p["value"]})
    out.append(command)
    for v in record.get("verifiers", []):
        start, stop = v["window_s"]
        out.append({"type": "verify",
                    "condition": [{"parameter": qualified(source, v["tm"]), "operator": OPERATORS[v["op"]],
                                   "value": tm_value(source, v["tm"], v["value"])}],
                    "delay": _ms(start), "timeout": _ms(stop - start),
                    "comment": f"verifier {v['stage']} of {tc['id']}: {v['condition']} {v['window']}; on fail {v['on_fail']}"})
    return out


def verify_condition(record: dict) -> tuple[str, str, str]:
    """``(mnemonic, operator, value text)`` of a verify step's condition ``MNEMONIC OP VALUE``;
    the operator as the TC database names it (eq ne lt le gt ge).  Shared by the Yamcs and SPELL
    exports."""
    check = record["check"]
    match = CONDITION.match(check["expression"])
    if match is None:
        raise InvalidInput(Problem(check.get("location", record["id"]), None, None,
                                   f"verify step '{record['id']}': condition '{check['expression']}' is not 'MNEMONIC OP VALUE'"))
    mnemonic, symbol, text = match.groups()
    return mnemonic, SYMBOLS[symbol], text


def _verify_step(source, record: dict) -> dict:
    check = record["check"]
    mnemonic, op, text = verify_condition(record)
    step = {"type": "verify", "condition": [{"parameter": qualified(source, mnemonic),
                                             "operator": OPERATORS[op],
                                             "value": tm_value(source, mnemonic, text)}]}
    if check.get("limit") is not None:
        step["timeout"] = _ms(check["limit"])
    counted = f" counted from the {check['counted_from']}" if check.get("counted_from") else ""
    step["comment"] = f"{record['id']}: {record['title']} ({check['expression']} within {check.get('limit')} s{counted})"
    return step
