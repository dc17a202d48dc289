"""On-board time and UTC as distinct types (fcp.algorithms.quaternion (conventions)): never mixed silently.

A :class:`TimePoint` is a date in one time base, ``obt`` (on-board time, seconds) or ``utc``
(continuous UTC seconds: POSIX seconds plus the leap seconds inserted since 1972, written ISO 8601
with ``Z``; see fcp.algorithms.timescales).  Adding seconds gives a date
in the same base; subtracting two dates of the same base gives seconds; anything across bases
raises :class:`TimeBaseError`.
"""
from __future__ import annotations

from dataclasses import dataclass

from fcp.algorithms import timescales

OBT = "obt"
UTC = "utc"


class TimeBaseError(ValueError):
    """An OBT date combined with a UTC date, or an unparsable date."""


@dataclass(frozen=True)
class TimePoint:
    seconds: float
    base: str

    def __add__(self, delta: float) -> "TimePoint":
        if isinstance(delta, TimePoint):
            raise TimeBaseError(f"cannot add two dates ({self} + {delta}); add a duration in seconds")
        return TimePoint(self.seconds + float(delta), self.base)

    __radd__ = __add__

    def __sub__(self, other):
        if isinstance(other, TimePoint):
            if other.base != self.base:
                raise TimeBaseError(f"cannot subtract a {other.base.upper()} date from a {self.base.upper()} date")
            return self.seconds - other.seconds
        return TimePoint(self.seconds - float(other), self.base)

    def _same_base(self, other: "TimePoint") -> "TimePoint":
        if not isinstance(other, TimePoint):
            raise TimeBaseError(f"cannot compare the date {self} with {other!r}")
        if other.base != self.base:
            raise TimeBaseError(f"cannot compare an {self.base.upper()} date with a {other.base.upper()} date")
        return other

    def __lt__(self, other):
        return self.seconds < self._same_base(other).seconds

    def __le__(self, other):
        return self.seconds <= self._same_base(other).seconds

    def __gt__(self, other):
        return self.seconds > self._same_base(other).seconds

    def __ge__(self, other):
        return self.seconds >= self._same_base(other).seconds

    def __str__(self) -> str:
        if self.base == UTC:
            return format_utc(self.seconds)
        return f"OBT {self.seconds:.3f} s"

    def to_json(self) -> dict:
        out = {"base": self.base, "seconds": round(self.seconds, 6)}
        if self.base == UTC:
            out["utc"] = format_utc(self.seconds)
        return out


def parse_utc(text: str) -> float:
    """Continuous UTC seconds (POSIX seconds plus the leap seconds since 1972, so that differences
    are elapsed seconds across a leap second) of an ISO 8601 UTC date written with ``Z`` (or
    +00:00); ``23:59:60`` on a leap-second day.  The one parser of the program:
    fcp.algorithms.timescales (a date beyond the leap-second table's validity gives a notice)."""
    try:
        return timescales.utc_seconds(timescales.parse_utc(text))
    except timescales.UtcError as exc:
        raise TimeBaseError(str(exc)) from None


def format_utc(seconds: float) -> str:
    """ISO 8601 (milliseconds, Z) of continuous UTC seconds; ``23:59:60.xxx`` in a leap second."""
    return timescales.format_utc(seconds)


def utc_now(timespec: str = "seconds") -> str:
    """The current UTC time, ISO 8601 with Z (``timespec`` as datetime.isoformat: seconds for run
    records and approvals, milliseconds for the answers of an execution)."""
    from datetime import datetime, timezone

    return datetime.now(timezone.utc).isoformat(timespec=timespec).replace("+00:00", "Z")
