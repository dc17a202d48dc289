"""Check results: the typed record of one judged check (:class:`CheckResult`), the comparisons
that judge a value against its limits, and the line the operator reads of a check.

Three step kinds make checks (fcp.language.steps): a check step compares a value with its limits,
a verify step looks for a TM condition within a window (comparison ``within``), a tc step checks
each parameter against the range of the TC database (``<tc step>.<parameter>.range``). Each check
is one CheckResult, built by its step kind; the runner judges it (waivers and holds,
fcp.run.waivers), and the report, the checklists, ``fcp show`` and ``fcp execute`` read it: as
the runner holds it, or back from report.json and the run archive (:meth:`CheckResult.from_json`).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from fcp.language.display import format_value
from fcp.language.timebase import TimePoint

OPS = {
    "lt": (lambda v, l: v < l, "<"), "le": (lambda v, l: v <= l, "<="),
    "gt": (lambda v, l: v > l, ">"), "ge": (lambda v, l: v >= l, ">="),
    "eq": (lambda v, l: v == l, "=="), "ne": (lambda v, l: v != l, "!="),
}
COMPARISONS = ("lt", "le", "gt", "ge", "eq", "ne", "between")  # of a check step, in the order looked for
CONDITIONS = ("eq", "ne", "lt", "le", "gt", "ge")  # of a TM condition (verify steps, telemetry events)


class Stop(Exception):
    """A failed hold check (not waived): the run stops; ``record`` is the check."""

    def __init__(self, record: CheckResult):
        self.record = record


# the keys of report.json's checks, in the order the report has always written them: a value
# compared with limits, or a TM condition looked for within a window
_VALUE_KEYS = ("id", "phase", "title", "severity", "expression", "value", "worst", "comparison", "limit",
               "unit", "margin", "passed", "why", "location")
_WITHIN_KEYS = ("id", "phase", "title", "severity", "expression", "comparison", "unit", "limit", "why", "location")
_WITHIN_RESULT_KEYS = ("value", "worst", "margin", "passed", "seen")


@dataclass
class CheckResult:
    """One check of a run, as judged. ``status`` (passed, failed or waived) is set by the runner's
    judgement (fcp.run.waivers.judge); the other fields by the step kind that made the check."""

    id: str
    phase: str
    title: str
    severity: str  # hold: a failure stops the run; warn: flagged
    expression: str  # the value's expression, or the TM condition of a verify step
    comparison: str  # lt, le, gt, ge, eq, ne, between; within for a verify step
    limit: Any  # a number (or None: no window), or [low, high] for between
    unit: str | None
    why: str | None
    location: str  # file:line of the step
    value: Any = None
    worst: Any = None  # the element of value nearest to (or furthest beyond) the limit
    margin: float | None = None  # > 0 inside the limit; None where it means nothing (eq, ne, NaN)
    passed: bool = False
    problem: str | None = None  # the value or a limit is NaN or inf: no judgement, never waivable
    reference: TimePoint | None = None  # within: the date the window counts from
    counted_from: str | None = None  # within: 'release of step X' when counted from a TC's release
    seen: dict | None = None  # within: the TM sample that met the condition; None: never seen
    status: str | None = None
    waiver: dict | None = None  # {reason, operator} of the waiver that let it pass
    waiver_refused: str | None = None  # why a waiver given for it did not apply
    via: str | None = None  # a check of a sub-procedure: the id of that procedure

    @property
    def within(self) -> bool:
        """A TM condition looked for within a window (a verify step)."""
        return self.comparison == "within"

    def to_json(self) -> dict:
        """The check as report.json holds it (numbers, arrays and dates as the run has them;
        canonical.plain writes them when the report is written)."""
        if self.within:
            out = {key: getattr(self, key) for key in _WITHIN_KEYS}
            if self.reference is not None:
                out["reference"] = self.reference
            if self.counted_from is not None:
                out["counted_from"] = self.counted_from
            out.update((key, getattr(self, key)) for key in _WITHIN_RESULT_KEYS)
        else:
            out = {key: getattr(self, key) for key in _VALUE_KEYS}
            if self.problem:
                out["problem"] = self.problem
        out["status"] = self.status
        if self.waiver_refused is not None:
            out["waiver_refused"] = self.waiver_refused
        if self.waiver is not None:
            out["waiver"] = self.waiver
        if self.via is not None:
            out["via"] = self.via
        return out

    @classmethod
    def from_json(cls, data: dict) -> CheckResult:
        """A check read back from report.json or the run archive (absent keys as None: the records
        of older archives lack some)."""
        return cls(**{f.name: data.get(f.name, None if f.default is dataclasses.MISSING else f.default)
                      for f in dataclasses.fields(cls)})

    def text(self) -> str:
        """One line of value, limit and margin, as the operator reads it."""
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        if self.problem:  # NaN or inf: no worst value nor margin to show
            limit = self.limit
            shown = " and ".join(format_value(x) for x in limit) if isinstance(limit, list) else format_value(limit)
            return f"{self.expression}: {self.problem} (limit {self.comparison} {shown}{unit})"
        if self.within:
            if self.value is None:
                return f"{self.expression} never seen"
            return f"{self.expression} after {format_value(self.value)} s, limit {format_value(self.limit)} s"
        text = f"{self.expression} = {format_value(self.worst)}{unit}, limit {self.comparison} {format_value(self.limit)}{unit}"
        if self.margin is not None:
            text += f", margin {format_value(self.margin)}{unit}"
        return text

    def asrun_data(self) -> dict:
        """What the as-run log of fcp execute records of the check."""
        out = {key: getattr(self, key) for key in ("id", "expression", "status", "worst", "comparison", "limit",
                                                   "unit", "margin")}
        if self.counted_from is not None:
            out["counted_from"] = self.counted_from
        out["value"] = self.value
        if isinstance(self.reference, TimePoint):
            out["reference"] = self.reference.to_json()
        return out


def nonfinite_word(number: float) -> str:
    """``NaN``, ``+inf`` or ``-inf``: how messages name a non-finite number."""
    return "NaN" if math.isnan(number) else ("+inf" if number > 0 else "-inf")


def nonfinite_problem(value, what: str) -> str | None:
    """``"value is NaN"``, ``"value is +inf"``, ``"value has NaN at [2]"`` when a number or numeric
    array holds a NaN or infinity; None otherwise (also for strings, dates, booleans)."""
    if isinstance(value, (str, bool, TimePoint)) or value is None:
        return None
    try:
        array = np.asarray(value)
    except (ValueError, TypeError):
        return None
    if array.dtype.kind not in "fc":
        return None
    bad = ~np.isfinite(array)
    if not bad.any():
        return None
    first = np.unravel_index(int(np.argmax(bad)), array.shape) if array.ndim else ()
    word = nonfinite_word(float(np.real(array[first] if array.ndim else array)))
    if array.ndim == 0 or array.size == 1:
        return f"{what} is {word}"
    return f"{what} has {word} at [{', '.join(str(int(i)) for i in first)}] ({int(bad.sum())} of {array.size} elements not finite)"


def compare(value, op: str, limits: list) -> tuple[bool, Any, float | None]:
    """(passed, worst element, margin) of ``value op limit``; margin > 0 means inside."""
    if op in ("eq", "ne"):
        fn = OPS[op][0]
        passed = bool(np.all(fn(np.asarray(value), limits[0]))) if not isinstance(value, str) else bool(fn(value, limits[0]))
        return passed, value, None
    array = np.asarray(value, dtype=float)
    if op == "between":
        low, high = float(limits[0]), float(limits[1])
        margins = np.minimum(array - low, high - array)
        k = int(np.argmin(margins)) if margins.size > 1 else 0
        worst = float(array.flat[k])
        return bool(np.all((array >= low) & (array <= high))), worst, float(margins.flat[k])
    limit = float(limits[0])
    if op in ("lt", "le"):
        worst = float(np.max(array))
        margin = limit - worst
    else:
        worst = float(np.min(array))
        margin = worst - limit
    passed = bool(OPS[op][0](worst, limit))
    return passed, worst, margin
