"""UTC as the whole program reads it: one ISO 8601 parser, leap seconds from a maintained table.

Every UTC date of fcp — TM files, ``utc`` parameters, trajectory files, the UTC -> TDB conversion
of the ephemerides — goes through :func:`parse_utc`, so that they all agree on what a date is
(``23:59:60`` exists on a leap-second day and nowhere else) and on how many seconds lie between two
dates (2 s from ``2016-12-31T23:59:59Z`` to ``2017-01-01T00:00:00Z``).

Leap seconds
    TAI - UTC comes from ERFA's ``dat`` (pyerfa), whose table is brought up to date at first use
    with the IERS ``Leap_Second.dat`` shipped by the astropy-iers-data package (re-released as the
    IERS publishes; it states until when no further leap second can occur: "File expires on ...").
    A date after that expiry gets a *notice*: a leap second announced later would make it off by
    1 s, and nothing in the table can say so.  ERFA's own "dubious year" warning (a date more than
    5 years after its release) is caught: inside the table's validity the table is authoritative,
    beyond it the notice already says more.

Notices
    Notices are not Python warnings (a test run with ``-W error`` would turn them into failures, an
    operator's terminal would show a source line): a caller that wants them — the engine, for the
    run's report and terminal — collects them with :func:`collect_notices`; without a collector
    they are issued as :class:`LeapSecondTableWarning` for a notebook user to see.

Continuous UTC seconds
    :func:`utc_seconds` counts SI seconds: POSIX time plus the leap seconds inserted since
    1972-01-01 (TAI - UTC - 10 s), so that the difference of two dates is their true separation.
    Dates before 1972 (when UTC had fractional steps and a rate offset) are refused.

Other time systems
    Files written elsewhere (CCSDS OEM trajectories) date their records in a named time system.
    :func:`parse_calendar` reads a CCSDS ASCII time code (calendar ``2004-06-01T00:00:00.5`` or
    day of year ``2004-153T00:00:00.5``, no zone designator) and :func:`tdb_seconds` gives TDB
    seconds since J2000 for one of :data:`TIME_SYSTEMS`: ``TAI = UTC + (TAI - UTC)`` (the table
    above), ``TT = TAI + 32.184 s``, ``GPS = TAI - 19 s``, and ``TDB = TT + 0.001657 s sin g``
    (:func:`tt_to_tdb_seconds`, the periodic term of the ephemerides; the terms neglected reach 50 us).
    :func:`format_in_system` is the inverse, for messages.
"""
from __future__ import annotations

import bisect
import contextlib
import contextvars
import datetime as _dt
import functools
import re
import warnings
from collections.abc import Iterator
from dataclasses import dataclass

__all__ = [
    "UtcError", "UtcDate", "LeapSecondTable", "LeapSecondTableWarning", "parse_utc", "from_datetime",
    "leap_second_table", "tai_minus_utc_s", "utc_seconds", "format_utc", "collect_notices",
    "TIME_SYSTEMS", "parse_calendar", "tdb_seconds", "tdb_seconds_array", "tt_to_tdb_seconds", "format_in_system",
]

_DAY_S = 86400.0
_ORDINAL_1970 = _dt.date(1970, 1, 1).toordinal()
_ORDINAL_1972 = _dt.date(1972, 1, 1).toordinal()
_EXAMPLE = "2004-03-02T07:17:44.5Z"
_ISO_UTC = re.compile(
    r"^(\d{4})-(\d{2})-(\d{2})[T ](\d{2}):(\d{2})(?::(\d{2}(?:\.\d+)?))?(Z|[+-]00:?00)$")


class UtcError(ValueError):
    """A text that is not a UTC date fcp can use (the message says what is wrong)."""


class LeapSecondTableWarning(UserWarning):
    """A date beyond the validity of the leap-second table (issued only without a collector)."""


@dataclass(frozen=True)
class UtcDate:
    """A UTC date: the proleptic Gregorian ordinal of its day and the seconds into that day,
    ``0 <= seconds_of_day < 86400`` (``< 86401`` on a leap-second day, ``23:59:60``)."""

    ordinal: int
    seconds_of_day: float
    text: str = ""


@dataclass(frozen=True)
class LeapSecondTable:
    """The leap-second table in use.

    Attributes
    ----------
    starts : tuple of int
        Day ordinals from which each TAI - UTC value holds (1972-01-01 first).
    values : tuple of float
        TAI - UTC, s, from each of ``starts`` on.
    expires : datetime.date
        No leap second can occur before this date that the table does not hold.
    source : str
        Where the table came from, for messages.
    """

    starts: tuple[int, ...]
    values: tuple[float, ...]
    expires: _dt.date
    source: str


# -- notices ---------------------------------------------------------------------------------------
_collector: contextvars.ContextVar[dict[str, str] | None] = contextvars.ContextVar("fcp_time_notices", default=None)


@contextlib.contextmanager
def collect_notices() -> Iterator[list[str]]:
    """Collect the notices issued inside the block (each once) into the yielded list."""
    found: dict[str, str] = {}
    out: list[str] = []
    token = _collector.set(found)
    try:
        yield out
    finally:
        _collector.reset(token)
        out.extend(found.values())


def _notice(key: str, message: str) -> None:
    found = _collector.get()
    if found is None:
        warnings.warn(message, LeapSecondTableWarning, stacklevel=4)
    else:
        found.setdefault(key, message)


# -- the table -------------------------------------------------------------------------------------
_EXPIRES = re.compile(r"File expires on\s+(\d{1,2})\s+([A-Za-z]+)\s+(\d{4})")
_MONTHS = {m: i for i, m in enumerate(("january", "february", "march", "april", "may", "june", "july", "august",
                                        "september", "october", "november", "december"), start=1)}


def _iers_file() -> tuple[list[tuple[int, int, float]], _dt.date | None, str]:
    """Rows (year, month, TAI-UTC) and expiry of astropy-iers-data's Leap_Second.dat."""
    try:
        import astropy_iers_data
        from astropy_iers_data import _version
    except ImportError:
        return [], None, ""
    try:
        with open(astropy_iers_data.IERS_LEAP_SECOND_FILE, encoding="ascii") as handle:
            text = handle.read()
    except OSError:
        return [], None, ""
    rows = []
    for line in text.splitlines():
        fields = line.split()
        if len(fields) == 5 and not line.lstrip().startswith("#"):
            _, day, month, year, dat = fields
            rows.append((int(year), int(month), float(dat)))
    match = _EXPIRES.search(text)
    expires = None
    if match and match.group(2).lower() in _MONTHS:
        expires = _dt.date(int(match.group(3)), _MONTHS[match.group(2).lower()], int(match.group(1)))
    return rows, expires, f"IERS Leap_Second.dat of astropy-iers-data {_version.version}"


@functools.lru_cache(maxsize=1)
def leap_second_table() -> LeapSecondTable:
    """The table ERFA's ``dat`` uses, updated with the IERS file (see the module docstring)."""
    import erfa
    import numpy as np

    rows, expires, source = _iers_file()
    if rows:
        table = np.array([(y, m, v) for y, m, v in rows if y >= 1972],
                         dtype=[("year", "i4"), ("month", "i4"), ("tai_utc", "f8")])
        erfa.leap_seconds.update(table)
    builtin_expiry = erfa.leap_seconds.expires.date()
    if expires is None or expires < builtin_expiry:
        expires, source = builtin_expiry, source or f"pyerfa {erfa.__version__} built-in table"
    entries = [(int(r["year"]), int(r["month"]), float(r["tai_utc"])) for r in erfa.leap_seconds.get() if r["year"] >= 1972]
    starts = tuple(_dt.date(y, m, 1).toordinal() for y, m, _ in entries)
    return LeapSecondTable(starts, tuple(v for _, _, v in entries), expires, source)


@functools.lru_cache(maxsize=4096)
def _erfa_dat(ordinal: int) -> float:
    """ERFA's TAI - UTC at the start of the day ``ordinal`` (its 'dubious year' warning caught)."""
    import erfa

    leap_second_table()  # the updated table first
    day = _dt.date.fromordinal(ordinal)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", erfa.ErfaWarning)  # dubious year: see the module docstring
        return float(erfa.dat(day.year, day.month, day.day, 0.0))


def tai_minus_utc_s(date: UtcDate) -> float:
    """TAI - UTC (s) of the UTC day of ``date`` (so 36 s at ``2016-12-31T23:59:60Z``).

    Raises :class:`UtcError` before 1972; issues a notice for a date beyond the table's validity.
    """
    if date.ordinal < _ORDINAL_1972:
        raise UtcError(f"UTC date '{date.text or _iso(date)}' is before 1972-01-01T00:00:00Z, the start of the "
                       "leap-second table (before 1972 UTC had fractional-second steps and a rate offset)")
    table = leap_second_table()
    if date.ordinal >= table.expires.toordinal():
        value = table.values[-1]
        _notice("beyond-table",
                f"UTC dates from {table.expires.isoformat()} on (first: {date.text or _iso(date)}) lie beyond the "
                f"validity of the leap-second table ({table.source}): TAI - UTC is taken as {value:g} s, and a leap "
                "second announced since would make them 1 s off; update the table (pip install -U astropy-iers-data)")
    return _erfa_dat(date.ordinal)


def _leap_day(ordinal: int) -> bool:
    """Whether the UTC day ``ordinal`` ends with a leap second (23:59:60)."""
    if ordinal + 1 < _ORDINAL_1972:
        return False
    table = leap_second_table()
    index = bisect.bisect_left(table.starts, ordinal + 1)
    return index < len(table.starts) and table.starts[index] == ordinal + 1 and index > 0 \
        and table.values[index] - table.values[index - 1] == 1.0


# -- parsing and formatting ------------------------------------------------------------------------
def parse_utc(text: str) -> UtcDate:
    """A UTC date written ISO 8601 with ``Z`` (or ``+00:00``): ``2004-03-02T07:17:44.5Z``.

    Seconds may be omitted (``07:17Z``) or fractional; ``23:59:60`` is accepted on a leap-second
    day only.  Raises :class:`UtcError` with the reason otherwise.
    """
    if not isinstance(text, str):
        raise UtcError(f"{text!r} is not a UTC date (expected e.g. {_EXAMPLE})")
    text = text.strip()
    match = _ISO_UTC.match(text)
    if match is None:
        if not (text.endswith("Z") or text.endswith("+00:00")):
            raise UtcError(f"UTC date '{text}' must end with Z (ISO 8601, e.g. {_EXAMPLE})")
        raise UtcError(f"'{text}' is not an ISO 8601 date (expected e.g. {_EXAMPLE})")
    year, month, day, hour, minute = (int(g) for g in match.groups()[:5])
    second = float(match.group(6) or 0.0)
    try:
        ordinal = _dt.date(year, month, day).toordinal()
    except ValueError as exc:
        raise UtcError(f"'{text}' is not an ISO 8601 date: {exc} (expected e.g. {_EXAMPLE})") from None
    last_minute = hour == 23 and minute == 59
    if hour > 23 or minute > 59 or second >= 61.0 or (second >= 60.0 and not (last_minute and _leap_day(ordinal))):
        raise UtcError(f"'{text}' is not a valid UTC time of day (seconds = 60 exist only in the last minute of a "
                       "leap-second day, such as 2016-12-31T23:59:60Z)")
    return UtcDate(ordinal, hour * 3600.0 + minute * 60.0 + second, text)


def from_datetime(value: _dt.datetime) -> UtcDate:
    """The UTC date of a timezone-aware datetime (a naive one is refused: UTC is never assumed)."""
    if value.tzinfo is None or value.utcoffset() is None:
        raise UtcError(f"expected a timezone-aware UTC datetime, got the naive {value.isoformat()} (UTC and "
                       "on-board time are distinct: pass tzinfo=datetime.timezone.utc)")
    value = value.astimezone(_dt.timezone.utc)
    seconds = value.hour * 3600 + value.minute * 60 + value.second + value.microsecond * 1e-6
    return UtcDate(value.date().toordinal(), float(seconds), value.isoformat().replace("+00:00", "Z"))


def utc_seconds(date: UtcDate) -> float:
    """Continuous UTC seconds of ``date``: POSIX seconds plus the leap seconds since 1972
    (TAI - UTC - 10 s), so that differences are elapsed SI seconds across leap seconds."""
    return (date.ordinal - _ORDINAL_1970) * _DAY_S + date.seconds_of_day + (tai_minus_utc_s(date) - 10.0)


def format_utc(seconds: float) -> str:
    """ISO 8601 UTC (milliseconds, ``Z``) of continuous UTC seconds: the inverse of
    :func:`utc_seconds`, ``23:59:60.xxx`` during a leap second."""
    seconds = float(seconds)
    table = leap_second_table()
    starts = _continuous_starts()
    index = bisect.bisect_right(starts, seconds) - 1
    offset = table.values[index] - 10.0 if index >= 0 else 0.0
    if index + 1 < len(starts) and seconds >= starts[index + 1] - 1.0:  # inside the inserted second
        posix = starts[index + 1] - (table.values[index + 1] - 10.0)  # midnight after the leap second
        day = _dt.datetime.fromtimestamp(posix - _DAY_S, tz=_dt.timezone.utc)
        fraction = seconds - (starts[index + 1] - 1.0)
        millis = min(int(round(fraction * 1000.0)), 999)
        return f"{day.date().isoformat()}T23:59:60.{millis:03d}Z"
    when = _dt.datetime(1970, 1, 1, tzinfo=_dt.timezone.utc) + _dt.timedelta(seconds=seconds - offset)
    return when.isoformat(timespec="milliseconds").replace("+00:00", "Z")


@functools.lru_cache(maxsize=1)
def _continuous_starts() -> list[float]:
    """Continuous UTC seconds at which each TAI - UTC value of the table starts to hold."""
    table = leap_second_table()
    return [(o - _ORDINAL_1970) * _DAY_S + (v - 10.0) for o, v in zip(table.starts, table.values)]


def _iso(date: UtcDate) -> str:
    day = _dt.date.fromordinal(date.ordinal).isoformat()
    s = date.seconds_of_day
    return f"{day}T{int(s // 3600):02d}:{int(s % 3600 // 60):02d}:{s % 60:06.3f}Z"


# -- other time systems (CCSDS OEM) ----------------------------------------------------------------
#: Time systems whose dates :func:`tdb_seconds` converts (CCSDS 502.0-B TIME_SYSTEM values).  UT1,
#: TCB, TCG, MET/MRT and spacecraft clocks are not: they need Earth orientation data, a relativistic
#: rate or a mission epoch that a trajectory file does not carry.
TIME_SYSTEMS = ("UTC", "TAI", "TT", "TDB", "GPS")
_TT_MINUS_TAI_S = 32.184
_TAI_MINUS_GPS_S = 19.0
_J2000_ORDINAL = _dt.date(2000, 1, 1).toordinal()
_CCSDS_TIME = re.compile(
    r"^(\d{4})-(?:(\d{2})-(\d{2})|(\d{3}))T(\d{2}):(\d{2}):(\d{2}(?:\.\d+)?)(Z?)$")
_CCSDS_EXAMPLE = "2004-06-01T00:00:00.000 or 2004-153T00:00:00.000"


def parse_calendar(text: str, system: str) -> UtcDate:
    """A CCSDS ASCII time code (CCSDS 301.0-B §3.5: ``YYYY-MM-DDThh:mm:ss[.d...]`` or
    ``YYYY-DDDThh:mm:ss[.d...]``, an optional trailing ``Z``) in the time system ``system``.

    ``ss = 60`` is accepted in UTC on a leap-second day only, and never in another system
    (their days all have 86400 s).  Raises :class:`UtcError` with the reason otherwise.
    """
    if system not in TIME_SYSTEMS:
        raise UtcError(f"time system {system!r} is not one of {', '.join(TIME_SYSTEMS)}")
    match = _CCSDS_TIME.match(text.strip()) if isinstance(text, str) else None
    if match is None:
        raise UtcError(f"not a CCSDS ASCII time (expected e.g. {_CCSDS_EXAMPLE})")
    year, month, day, doy, hour, minute = match.groups()[:6]
    second = float(match.group(7))
    try:
        if doy is not None:
            if not 1 <= int(doy) <= (366 if _is_leap_year(int(year)) else 365):
                raise ValueError(f"day of year {int(doy)} does not exist in {year}")
            ordinal = _dt.date(int(year), 1, 1).toordinal() + int(doy) - 1
        else:
            ordinal = _dt.date(int(year), int(month), int(day)).toordinal()
    except ValueError as exc:
        raise UtcError(f"not a date: {exc} (expected e.g. {_CCSDS_EXAMPLE})") from None
    hour, minute = int(hour), int(minute)
    leap = system == "UTC" and hour == 23 and minute == 59 and _leap_day(ordinal)
    if hour > 23 or minute > 59 or second >= (61.0 if leap else 60.0):
        where = ("exist only in the last minute of a UTC leap-second day" if system == "UTC"
                 else f"do not exist in {system}")
        raise UtcError(f"not a valid time of day (hours 0-23, minutes 0-59, seconds below 60; seconds = 60 {where})")
    return UtcDate(ordinal, hour * 3600.0 + minute * 60.0 + second, text.strip())


def _is_leap_year(year: int) -> bool:
    return year % 4 == 0 and (year % 100 != 0 or year % 400 == 0)


def tt_to_tdb_seconds(tt_s):
    """TDB of TT seconds since J2000 (array_like): ``TDB = TT + 0.001657 s sin g``,
    ``g = 357.53 deg + 0.98560028 deg/day * d`` (d: TT days from J2000; Explanatory Supplement,
    USNO Circular 179 eq. 2.6 without its 22 us term; the terms neglected reach 50 us against ERFA's
    full series ``dtdb`` over 1995-2035)."""
    import numpy as np

    tt = np.asarray(tt_s, dtype=float)
    g = np.radians(357.53 + 0.98560028 * tt / _DAY_S)
    return tt + 0.001657 * np.sin(g)


def tdb_seconds(date: UtcDate, system: str) -> float:
    """TDB seconds since J2000 (2000-01-01T12:00:00 TDB) of ``date`` read in the time system ``system``
    (one of :data:`TIME_SYSTEMS`)."""
    count = (date.ordinal - _J2000_ORDINAL) * _DAY_S - 43200.0 + date.seconds_of_day
    if system == "TDB":
        return count
    if system == "UTC":  # the arithmetic of ephemerides.utc_to_tdb_seconds, to the bit
        tt = count + tai_minus_utc_s(date) + _TT_MINUS_TAI_S
    elif system == "TAI":
        tt = count + _TT_MINUS_TAI_S
    elif system == "GPS":
        tt = count + _TAI_MINUS_GPS_S + _TT_MINUS_TAI_S
    elif system == "TT":
        tt = count
    else:
        raise UtcError(f"time system {system!r} is not one of {', '.join(TIME_SYSTEMS)}")
    return float(tt_to_tdb_seconds(tt))


def tdb_seconds_array(dates, system: str):
    """:func:`tdb_seconds` of many dates (ndarray, shape (N,)), with one vectorised TT -> TDB: the
    same floats, bit for bit."""
    import numpy as np

    if system not in TIME_SYSTEMS:
        raise UtcError(f"time system {system!r} is not one of {', '.join(TIME_SYSTEMS)}")
    count = np.array([(d.ordinal - _J2000_ORDINAL) * _DAY_S - 43200.0 + d.seconds_of_day for d in dates], dtype=float)
    if system == "TDB":
        return count
    if system == "UTC":
        return tt_to_tdb_seconds(count + np.array([tai_minus_utc_s(d) for d in dates], dtype=float) + _TT_MINUS_TAI_S)
    if system == "GPS":
        return tt_to_tdb_seconds(count + _TAI_MINUS_GPS_S + _TT_MINUS_TAI_S)
    return tt_to_tdb_seconds(count + _TT_MINUS_TAI_S if system == "TAI" else count)


def format_in_system(tdb_s: float, system: str) -> str:
    """The date of TDB seconds ``tdb_s`` written in ``system`` (ISO 8601, milliseconds), for
    messages: ``2004-06-01T00:00:00.000Z`` in UTC, ``2004-06-01T00:01:04.184 TT`` otherwise.
    TDB -> TT subtracts the periodic term at TDB (off by < 1e-9 s)."""
    import numpy as np

    tdb_s = float(tdb_s)
    if system == "TDB":
        count = tdb_s
    else:
        tt = tdb_s - 0.001657 * float(np.sin(np.radians(357.53 + 0.98560028 * tdb_s / _DAY_S)))
        tai = tt - _TT_MINUS_TAI_S
        if system == "UTC":
            # continuous UTC seconds are TAI seconds since 1970-01-01T00:00:00 TAI minus 10 s (1972: TAI - UTC = 10 s)
            return format_utc(tai + (_J2000_ORDINAL - _ORDINAL_1970) * _DAY_S + 43200.0 - 10.0)
        count = {"TT": tt, "TAI": tai, "GPS": tai - _TAI_MINUS_GPS_S}[system]
    when = _dt.datetime(2000, 1, 1, 12, tzinfo=_dt.timezone.utc) + _dt.timedelta(seconds=round(count, 3))
    return when.strftime("%Y-%m-%dT%H:%M:%S.") + f"{when.microsecond // 1000:03d} {system}"
