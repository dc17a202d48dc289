"""The as-run journal of fcp execute: every event appended to the run archive as it happens, the
recorded ones replayed when an execution resumes, and the line each event reads as (fcp show
--asrun, the as-run checklist)."""
from __future__ import annotations

import json

from fcp.errors import InvalidInput, Problem
from fcp.language.timebase import TimePoint
from fcp.operations.console import Console, utc_now

META_EVENTS = ("start", "resume")  # written outside the replayed sequence


class Journal:
    def __init__(self, log, recorded: list[dict], console: Console, operator: str | None):
        self.log = log
        self.recorded = [e for e in recorded if e["kind"] not in META_EVENTS]
        self.cursor = 0
        self.console = console
        self.operator = operator

    @property
    def replaying(self) -> bool:
        return self.cursor < len(self.recorded)

    def recorded_next(self, kind: str, step: str | None) -> dict | None:
        """The recorded event expected now, if the record goes this far (the run resumed)."""
        if not self.replaying:
            return None
        event = self.recorded[self.cursor]
        if event["kind"] != kind or event["step"] != step:
            raise InvalidInput(Problem(f"run {self.log.run_id}", None, None,
                f"the as-run record does not follow the procedure at event {event['seq']}: recorded {event['kind']} "
                f"of step {event['step']}, the execution is at {kind} of step {step}; it cannot be resumed"))
        self.cursor += 1
        return event

    def append(self, kind: str, step: str | None, data: dict, obt: float | None, operator: str | None = None) -> dict:
        utc = utc_now()
        who = operator if operator is not None else self.operator
        seq = self.log.append(utc, kind, step, who, obt, data)
        return {"seq": seq, "utc": utc, "kind": kind, "step": step, "operator": who, "obt": obt, "data": data}

    def event(self, kind: str, step: str | None, data: dict, obt: float | None) -> dict:
        """Record an event (or pass over its record when replaying)."""
        return self.recorded_next(kind, step) or self.append(kind, step, data, obt)


def describe_event(e: dict) -> str:
    """One line of the as-run log (fcp show --asrun, the as-run checklist)."""
    d = e["data"]
    kind = e["kind"]
    if kind == "answer":
        text = d["answer"].upper()
        for key in ("reason", "text"):
            if d.get(key):
                text += f": {d[key]}"
        if d.get("by"):
            text += f" (flight director {d['by']})"
        return f"{d.get('prompt', '')} {text}".strip()
    if kind == "release":
        when = TimePoint(float(d["release"]["seconds"]), d["release"]["base"])
        return f"RELEASED {d['id']} {d['command']} at {when} ({d['obt_source']}){' retry ' + str(d['attempt']) if d.get('attempt') else ''}"
    if kind == "release_refused":
        return f"release of {d['id']} REFUSED: typed '{d['typed']}', the identifier is {d['id']}"
    if kind == "verifier":
        extra = f" after {d['after_release_s']:g} s" if "after_release_s" in d else ""
        return f"verifier {d['stage']} {d['condition']}: {d['outcome'].upper()}{extra}{' (' + d['note'] + ')' if d.get('note') else ''}"
    if kind == "verify":
        return f"verify {d['expression']}: {d['status'].upper()}{' after ' + format(d['value'], 'g') + ' s' if isinstance(d.get('value'), (int, float)) else ''}"
    if kind == "check":
        return f"check {d['expression']}: {d['status'].upper()} (value {d.get('worst')}, limit {d.get('comparison')} {d.get('limit')})"
    if kind == "computed":
        return "computed " + ", ".join(f"{k} = {v}" for k, v in d.get("outputs", {}).items())
    if kind == "deviation":
        return f"DEVIATION: {d['reason']}"
    if kind == "contingency":
        return f"CONTINGENCY {d['id']} {d.get('title') or ''} (when {d.get('when') or '-'}): entered — {d['trigger']}"
    if kind == "end":
        return f"END {d['status'].upper()}{': ' + d['reason'] if d.get('reason') else ''}"
    if kind == "start":
        return f"START {d['procedure']['id']} issue {d['procedure']['version']} (sha256 {d['procedure']['sha256'][:16]}...)"
    if kind == "resume":
        return f"RESUMED by {e.get('operator') or '-'} (pid {d.get('pid')})"
    if kind == "shown":
        return f"shown: {d.get('title')}"
    if kind == "waiver":
        return f"WAIVER of {d['check']}: {d['reason']}"
    if kind == "skipped":
        return "skipped (its when: condition is false)"
    return json.dumps(d, sort_keys=True)
