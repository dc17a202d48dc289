"""TC verifiers (Yamcs/PLUTO style): per-stage TM conditions judged in windows counted from the
release of the TC.

tc.yaml gives a command ``verifiers: {stage: {tm, eq|ne|lt|le|gt|ge, window: {start, stop},
on_fail}}``; a procedure's tc step may add or override a stage (``null`` removes one).  A window
bound is a number of seconds, ``{value, unit}`` in a time unit, or ``sc.<path>`` naming a
spacecraft database entry in a time unit (so that ZAC20188's window is the WOL entry timeout of
spacecraft.yaml, not a copy of it).

The release is the operator's act (fcp never uplinks): in recorded TM it is the TC history sample
of the TC's identifier (the tm.yaml mnemonic with ``tc_history: true``); with live TM the TM time
at the operator's answer.  Windows are judged on TM time (the OBT of the samples), never on the
wall clock.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from fcp.language.units import SECOND, Unit, UnitSyntaxError

STAGES = ("acceptance", "start", "progress", "execution", "completion")
COMPARISONS = {
    "eq": (lambda v, l: v == l, "="), "ne": (lambda v, l: v != l, "!="),
    "lt": (lambda v, l: v < l, "<"), "le": (lambda v, l: v <= l, "<="),
    "gt": (lambda v, l: v > l, ">"), "ge": (lambda v, l: v >= l, ">="),
}


class OnFail(str, Enum):
    """What ``fcp execute`` does when a verifier's window closes without its condition."""

    ABORT = "abort"
    ASK = "ask"
    CONTINUE = "continue"
    RETRY = "retry"


class Outcome(str, Enum):
    PASSED = "passed"
    TIMEOUT = "timeout"  # the TM covers the window and the condition never held in it
    UNVERIFIED = "unverified"  # recorded TM ends before the window closes: it cannot tell
    PENDING = "pending"  # live TM has not reached the end of the window yet


@dataclass(frozen=True)
class Verifier:
    stage: str
    """acceptance, start, progress, execution or completion"""
    mnemonic: str
    """TM mnemonic of the condition"""
    op: str
    """eq ne lt le gt ge"""
    value: object
    """the value compared with"""
    start_s: float
    """window start, s after the release"""
    stop_s: float
    """window stop, s after the release"""
    on_fail: OnFail
    retries: int = 0
    """with on_fail retry: how many times the operator may release the TC again"""
    representative: bool = False
    source: str | None = None
    window_text: str = ""
    """the window as written (sources of the bounds), for the checklist"""

    @property
    def condition(self) -> str:
        return f"{self.mnemonic} {COMPARISONS[self.op][1]} {self.value}"

    def describe(self) -> str:
        action = f"retry {self.retries}" if self.on_fail is OnFail.RETRY else self.on_fail.value
        flag = " (representative)" if self.representative else ""
        return (f"{self.stage}: {self.condition} within [{self.start_s:g}, {self.stop_s:g}] s after the release; "
                f"on fail {action}{flag}")

    def to_json(self) -> dict:
        return {"stage": self.stage, "condition": self.condition, "tm": self.mnemonic, "op": self.op,
                "value": self.value, "window_s": [self.start_s, self.stop_s], "on_fail": self.on_fail.value,
                "retries": self.retries, "representative": self.representative, "source": self.source,
                "window": self.window_text}


# -- parsing ----------------------------------------------------------------------------------------
def parse_verifiers(spec: dict | None, mission, smap, path: tuple, what: str, problems: list,
                    base: dict[str, Verifier] | None = None) -> dict[str, Verifier]:
    """Verifiers of ``spec`` (tc.yaml ``verifiers`` or a step's override) checked against the
    mission's TM database and spacecraft entries; every problem goes to ``problems`` at its
    file:line:col.  ``base`` (tc.yaml's) is overridden stage by stage, ``null`` removing one."""
    out = dict(base or {})
    for stage, entry in (spec or {}).items():
        where = path + (stage,)
        if entry is None:
            out.pop(stage, None)
            continue
        verifier = _parse_one(stage, entry, mission, smap, where, f"{what} verifier '{stage}'", problems)
        if verifier is not None:
            out[stage] = verifier
    return {s: out[s] for s in STAGES if s in out}


def _parse_one(stage, entry, mission, smap, path, what, problems) -> Verifier | None:
    mnemonic = entry["tm"]
    ops = [k for k in COMPARISONS if k in entry]
    ok = True
    if len(ops) != 1:
        problems.append(smap.problem(path, f"{what}: give exactly one condition (eq, ne, lt, le, gt or ge), found {len(ops)}"))
        return None
    op = ops[0]
    value = entry[op]
    definition = mission.tm.get(mnemonic) if hasattr(mission, "tm") else mission["tm"].get(mnemonic)
    if definition is None:
        import difflib

        tm = mission.tm if hasattr(mission, "tm") else mission["tm"]
        close = difflib.get_close_matches(mnemonic, list(tm), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        problems.append(smap.problem(path + ("tm",), f"{what}: unknown mnemonic '{mnemonic}'{hint} (not in tm.yaml)"))
        ok = False
    elif definition.type == "enum":
        if op not in ("eq", "ne"):
            problems.append(smap.key_problem(path, op, f"{what}: {mnemonic} is an enum: compare with eq or ne"))
            ok = False
        elif str(value) not in (definition.values or ()):
            problems.append(smap.problem(path + (op,), f"{what}: {mnemonic} is never '{value}': expected one of "
                                                       f"{', '.join(definition.values or ())}"))
            ok = False
    elif definition.type in ("float", "integer") and (isinstance(value, bool) or not isinstance(value, (int, float))):
        problems.append(smap.problem(path + (op,), f"{what}: {mnemonic} is a number in {definition.unit}, found {value!r}"))
        ok = False
    window = entry["window"]
    start, start_text = _bound(window.get("start", 0), mission, smap, path + ("window", "start"), what, problems)
    stop, stop_text = _bound(window["stop"], mission, smap, path + ("window", "stop"), what, problems)
    if start is None or stop is None:
        return None
    if stop < start:
        problems.append(smap.problem(path + ("window",), f"{what}: the window stops ({stop:g} s) before it starts "
                                                         f"({start:g} s): give start <= stop, in s after the release"))
        ok = False
    on_fail = entry.get("on_fail", "abort")
    retries = 0
    if isinstance(on_fail, dict):
        retries, on_fail = int(on_fail["retry"]), "retry"
    if not ok:
        return None
    return Verifier(stage, mnemonic, op, value, start, stop, OnFail(on_fail), retries,
                    bool(entry.get("representative", False)), entry.get("source"),
                    f"[{start_text}, {stop_text}] s after the release")


def _bound(value, mission, smap, path, what, problems) -> tuple[float | None, str]:
    """Seconds of a window bound and its text (with its source for an sc reference)."""
    if isinstance(value, bool):
        problems.append(smap.problem(path, f"{what}: a window bound is a duration, found {value!r}"))
        return None, ""
    if isinstance(value, (int, float)):
        return float(value), f"{value:g}"
    if isinstance(value, dict):
        try:
            unit = Unit.parse(value["unit"])
        except UnitSyntaxError as exc:
            problems.append(smap.problem(path + ("unit",), f"{what}: {exc}"))
            return None, ""
        factor = unit.factor_to(SECOND)
        if factor is None:
            problems.append(smap.problem(path + ("unit",), f"{what}: a window bound is a duration, found unit {unit}"))
            return None, ""
        return float(value["value"]) * factor, f"{value['value']:g} {unit}"
    entries = mission.sc_entries if hasattr(mission, "sc_entries") else mission["sc_entries"]
    key = tuple(str(value).split(".")[1:])
    entry = entries.get(key)
    if entry is None:
        problems.append(smap.problem(path, f"{what}: unknown spacecraft entry '{value}' (not in spacecraft.yaml)"))
        return None, ""
    factor = entry.unit.factor_to(SECOND) if not isinstance(entry.value, (str, bool)) and entry.shape == () else None
    if factor is None:
        problems.append(smap.problem(path, f"{what}: {value} is not a duration (found {entry.unit}, shape {entry.shape})"))
        return None, ""
    seconds = float(entry.value) * factor
    if not (math.isfinite(seconds) and seconds >= 0):
        problems.append(smap.problem(path, f"{what}: {value} = {seconds:g} s: a window bound is >= 0 s"))
        return None, ""
    return seconds, f"{value} = {seconds:g}"
