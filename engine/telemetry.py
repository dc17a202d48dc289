"""Telemetry input: CSV files checked against the mission TM database, read as snapshots, time
windows and events.

A TM file is CSV with a header row; the first column is ``obt`` (on-board time, s) or ``utc``
(ISO 8601 with Z), then one column per mnemonic of procedures/<mission>/tm.yaml (vector components
are separate mnemonics).  An empty cell means "not sampled in this row" (mnemonics may have
different rates); a cell ``nan`` is a NaN value and is refused when used.

Nothing is ever resampled or interpolated: a window whose samples are not at the rate the
procedure expects, that has a gap, or that reaches outside the file is an error naming the file,
line and time.
"""
from __future__ import annotations

import csv
import hashlib
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import Problem, TelemetryError
from .timebase import OBT, UTC, TimeBaseError, TimePoint, parse_utc

NUMERIC_TYPES = ("float", "integer", "boolean")
_TIME_EPS = 1e-6  # s: tolerance on dates read from text


@dataclass(frozen=True)
class TmDefinition:
    """One mnemonic of the mission TM database (procedures/<mission>/tm.yaml)."""

    mnemonic: str
    description: str
    unit: str
    type: str  # float | integer | boolean | enum | string
    rate_hz: float | None = None
    values: tuple[str, ...] | None = None
    representative: bool = False


@dataclass(frozen=True)
class Column:
    values: np.ndarray  # float64 for numeric types, object (str) otherwise
    present: np.ndarray  # bool: the cell was not empty


@dataclass(frozen=True)
class TmFile:
    """One TM file, parsed and checked (time strictly increasing, every column known)."""

    path: str
    sha256: str
    base: str  # obt | utc
    times: np.ndarray  # s, strictly increasing
    lines: np.ndarray  # file line number of each row (1-based, header is line 1)
    columns: dict[str, Column]

    def provenance(self) -> dict:
        return {"path": self.path, "sha256": self.sha256, "time_base": self.base,
                "rows": int(self.times.size)}


@dataclass(frozen=True)
class Sample:
    """One TM value with where it came from."""

    mnemonic: str
    value: object
    time: TimePoint
    file: str
    line: int

    def provenance(self) -> dict:
        return {"tm": self.mnemonic, "file": self.file, "line": self.line, "time": self.time.to_json()}


@dataclass(frozen=True)
class Window:
    """Samples of one mnemonic between two dates, at the expected rate, without gaps."""

    mnemonic: str
    times: np.ndarray
    values: np.ndarray
    base: str
    file: str
    first_line: int
    last_line: int

    def provenance(self) -> dict:
        return {"tm": self.mnemonic, "file": self.file, "lines": [self.first_line, self.last_line],
                "samples": int(self.times.size),
                "start": TimePoint(float(self.times[0]), self.base).to_json(),
                "end": TimePoint(float(self.times[-1]), self.base).to_json()}


def read_tm_csv(path: str | Path, definitions: dict[str, TmDefinition], display: str | None = None) -> TmFile:
    """Read and check one TM CSV file against the mission TM database."""
    name = display or str(path)
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        raise TelemetryError(Problem(name, None, None, "TM file not found")) from None
    except OSError as exc:
        raise TelemetryError(Problem(name, None, None, f"cannot read the TM file: {exc.strerror}")) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise TelemetryError(Problem(name, None, None, f"not UTF-8 text (byte {exc.start}): export the TM as UTF-8 CSV")) from None
    return parse_tm_csv(text, definitions, name, hashlib.sha256(raw).hexdigest())


def parse_tm_csv(text: str, definitions: dict[str, TmDefinition], name: str, sha256: str = "") -> TmFile:
    if "\x00" in text:
        raise TelemetryError(Problem(name, None, None, "binary data (NUL byte) in a TM CSV file"))
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise TelemetryError(Problem(name, None, None, f"malformed CSV: {exc}")) from None
    if not rows or not any(cell.strip() for cell in rows[0]):
        raise TelemetryError(Problem(name, 1, 1, "empty TM file: expected a header row 'obt,<mnemonic>,...' or 'utc,<mnemonic>,...'"))
    header = [cell.strip() for cell in rows[0]]
    base = header[0].lower()
    if base not in (OBT, UTC):
        raise TelemetryError(Problem(name, 1, 1, f"the first column must be 'obt' (on-board time, s) or 'utc' (ISO 8601, Z), found '{header[0]}'"))
    problems: list[Problem] = []
    seen: dict[str, int] = {}
    col_pos = 1 + len(header[0]) + 1
    for index, mnemonic in enumerate(header[1:], start=1):
        if mnemonic in seen:
            problems.append(Problem(name, 1, col_pos, f"column '{mnemonic}' appears twice (columns {seen[mnemonic] + 1} and {index + 1})"))
        elif mnemonic not in definitions:
            problems.append(Problem(name, 1, col_pos, f"unknown mnemonic '{mnemonic}': not in the mission TM database{_suggest(mnemonic, definitions)}"))
        seen.setdefault(mnemonic, index)
        col_pos += len(mnemonic) + 1
    if problems:
        raise TelemetryError(problems)

    data_rows = [(n, row) for n, row in enumerate(rows[1:], start=2) if any(cell.strip() for cell in row)]
    if not data_rows:
        raise TelemetryError(Problem(name, 2, 1, "the TM file has a header but no samples"))
    times = np.empty(len(data_rows))
    lines = np.empty(len(data_rows), dtype=np.int64)
    cells: list[list[str]] = [[] for _ in header[1:]]
    for i, (line, row) in enumerate(data_rows):
        if len(row) != len(header):
            raise TelemetryError(Problem(name, line, 1, f"expected {len(header)} fields as in the header, found {len(row)}"))
        times[i] = _parse_time(row[0], base, name, line)
        lines[i] = line
        for j, cell in enumerate(row[1:]):
            cells[j].append(cell.strip())
    with np.errstate(over="ignore"):  # OBT near +-1e308: an infinite step still compares right
        steps = np.diff(times)
    if steps.size and np.min(steps) <= 0:
        k = int(np.argmax(steps <= 0))
        what = "duplicated" if steps[k] == 0 else "goes backwards"
        raise TelemetryError(Problem(
            name, int(lines[k + 1]), 1,
            f"time {what}: {row_time(times[k + 1], base)} after {row_time(times[k], base)} at line {int(lines[k])}; "
            "TM time must be strictly increasing (sort the file and remove repeated rows)"))
    columns = {}
    for j, mnemonic in enumerate(header[1:]):
        columns[mnemonic] = _parse_column(cells[j], definitions[mnemonic], name, lines, j + 2)
    return TmFile(name, sha256, base, times, lines, columns)


def row_time(seconds: float, base: str) -> str:
    return str(TimePoint(float(seconds), base))


def _parse_time(cell: str, base: str, name: str, line: int) -> float:
    cell = cell.strip()
    if base == UTC:
        try:
            return parse_utc(cell)
        except TimeBaseError as exc:
            raise TelemetryError(Problem(name, line, 1, str(exc))) from None
    try:
        value = float(cell)
    except ValueError:
        raise TelemetryError(Problem(name, line, 1, f"on-board time must be a number of seconds, found '{cell}'")) from None
    if not math.isfinite(value):
        raise TelemetryError(Problem(name, line, 1, f"on-board time must be finite, found '{cell}'"))
    return value


def _parse_column(cells: list[str], definition: TmDefinition, name: str, lines: np.ndarray, col: int) -> Column:
    present = np.array([cell != "" for cell in cells], dtype=bool)
    if definition.type in NUMERIC_TYPES:
        values = np.full(len(cells), np.nan)
        for i, cell in enumerate(cells):
            if not cell:
                continue
            if definition.type == "boolean" and cell.lower() in ("true", "false"):
                values[i] = 1.0 if cell.lower() == "true" else 0.0
                continue
            try:
                values[i] = float(cell)
            except ValueError:
                raise TelemetryError(Problem(name, int(lines[i]), None,
                    f"{definition.mnemonic} (column {col}) is {definition.type}, found '{cell}'")) from None
        return Column(values, present)
    values = np.array(cells, dtype=object)
    if definition.type == "enum" and definition.values:
        for i, cell in enumerate(cells):
            if cell and cell not in definition.values:
                raise TelemetryError(Problem(name, int(lines[i]), None,
                    f"{definition.mnemonic} (column {col}) must be one of {', '.join(definition.values)}, found '{cell}'"))
    return Column(values, present)


def _suggest(word: str, choices) -> str:
    import difflib

    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


class EventNotFound(TelemetryError):
    """The condition of an event is never met in the TM."""


class Telemetry:
    """The TM files available to one phase of a run, queried by mnemonic."""

    def __init__(self, files: list[TmFile]):
        bases = {f.base for f in files}
        if len(bases) > 1:
            raise TelemetryError(Problem(files[0].path, 1, 1,
                "the TM files of one run mix OBT and UTC dating: "
                + ", ".join(f"{f.path} ({f.base.upper()})" for f in files) + "; export them with one time base"))
        self.files = files
        self.base = files[0].base if files else OBT

    def _series(self, mnemonic: str) -> tuple[TmFile, np.ndarray]:
        for tm_file in self.files:
            column = tm_file.columns.get(mnemonic)
            if column is not None and column.present.any():
                return tm_file, np.flatnonzero(column.present)
        names = ", ".join(f.path for f in self.files) or "no TM file given (use --tm FILE)"
        raise TelemetryError(Problem(names, None, None, f"mnemonic {mnemonic} is needed but has no sample in the TM: add it to the TM export"))

    def _value(self, tm_file: TmFile, mnemonic: str, row: int):
        column = tm_file.columns[mnemonic]
        value = column.values[row]
        if isinstance(value, float):
            if math.isnan(value):
                raise TelemetryError(Problem(tm_file.path, int(tm_file.lines[row]), None,
                    f"{mnemonic} is NaN at {row_time(tm_file.times[row], tm_file.base)}: the sample is invalid"))
        return value

    def check_time(self, when: TimePoint, what: str) -> None:
        if when.base != self.base:
            raise TelemetryError(Problem(self.files[0].path, None, None,
                f"{what} is an {when.base.upper()} date but the TM is dated in {self.base.upper()}: "
                "give the date in the TM's time base"))

    def snapshot(self, mnemonic: str, mode: str = "latest", at: TimePoint | None = None) -> Sample:
        """The latest sample (``mode="latest"``), the first (``"first"``), the last at or before
        ``at`` (``"at"``) or the last strictly before ``at`` (``"before"``)."""
        tm_file, rows = self._series(mnemonic)
        if mode == "first":
            row = rows[0]
        elif mode == "latest":
            row = rows[-1]
        elif mode == "before":
            self.check_time(at, f"the snapshot date of {mnemonic}")
            k = np.searchsorted(tm_file.times[rows], at.seconds - _TIME_EPS, side="left") - 1
            if k < 0:
                raise TelemetryError(Problem(tm_file.path, None, None,
                    f"{mnemonic}: no sample before {at} (the file starts at {row_time(tm_file.times[rows[0]], tm_file.base)})"))
            row = rows[k]
        else:
            self.check_time(at, f"the snapshot date of {mnemonic}")
            k = np.searchsorted(tm_file.times[rows], at.seconds + _TIME_EPS, side="right") - 1
            if k < 0:
                raise TelemetryError(Problem(tm_file.path, None, None,
                    f"{mnemonic}: no sample at or before {at} (the file starts at {row_time(tm_file.times[rows[0]], tm_file.base)})"))
            row = rows[k]
        value = self._value(tm_file, mnemonic, row)
        return Sample(mnemonic, value, TimePoint(float(tm_file.times[row]), tm_file.base), tm_file.path, int(tm_file.lines[row]))

    def window(self, mnemonic: str, start: TimePoint, duration_s: float, rate_hz: float) -> Window:
        """Samples with ``start <= t <= start + duration``, which must be at ``rate_hz`` throughout."""
        self.check_time(start, f"the start of the {mnemonic} window")
        tm_file, rows = self._series(mnemonic)
        times = tm_file.times[rows]
        end = start.seconds + duration_s
        period = 1.0 / rate_hz
        where = f"{mnemonic} window {start} + {duration_s:g} s"
        # a file starting a full period after the window start (or ending one before its end) lacks
        # the window's first (last) sample: the window is not covered
        if times[0] >= start.seconds + period - _TIME_EPS or times[-1] <= end - period + _TIME_EPS:
            raise TelemetryError(Problem(tm_file.path, None, None,
                f"{where} is outside the file, which holds {mnemonic} from {row_time(times[0], tm_file.base)} "
                f"to {row_time(times[-1], tm_file.base)}: record TM covering the window"))
        inside = (times >= start.seconds - _TIME_EPS) & (times <= end + _TIME_EPS)
        sel = rows[inside]
        if sel.size < 2:
            raise TelemetryError(Problem(tm_file.path, None, None, f"{where}: fewer than 2 samples"))
        t = tm_file.times[sel]
        steps = np.diff(t)
        # The rate first: TM stored at a lower rate than the procedure needs (4 Hz for 8 Hz) has
        # every step longer than 1.5 periods and must be reported as a wrong rate, not as a gap.
        median = float(np.median(steps))
        if abs(median - period) > 0.01 * period:
            raise TelemetryError(Problem(tm_file.path, int(tm_file.lines[sel[0]]), None,
                f"{where}: {mnemonic} is sampled every {median:.4f} s ({1 / median:.3f} Hz) but the procedure "
                f"expects {rate_hz:g} Hz; fcp never resamples silently: export the TM at {rate_hz:g} Hz"))
        # gaps, including at the window edges: the samples just outside the window must follow
        # the first and last inside ones at the rate too
        first, last = int(np.flatnonzero(inside)[0]), int(np.flatnonzero(inside)[-1])
        around = rows[max(first - 1, 0):last + 2]
        t_around = tm_file.times[around]
        steps_around = np.diff(t_around)
        worst = int(np.argmax(steps_around))
        if steps_around[worst] > 1.5 * period:
            raise TelemetryError(Problem(tm_file.path, int(tm_file.lines[around[worst + 1]]), None,
                f"{where}: gap of {steps_around[worst]:.3f} s after {row_time(t_around[worst], tm_file.base)} "
                f"(expected a sample every {period:.3f} s at {rate_hz:g} Hz): the TM has missing samples"))
        values = tm_file.columns[mnemonic].values[sel]
        if values.dtype.kind == "f":
            bad = np.flatnonzero(np.isnan(values))
            if bad.size:
                raise TelemetryError(Problem(tm_file.path, int(tm_file.lines[sel[bad[0]]]), None,
                    f"{where}: {mnemonic} is NaN at {row_time(t[bad[0]], tm_file.base)} ({bad.size} NaN samples)"))
        return Window(mnemonic, t, values, tm_file.base, tm_file.path, int(tm_file.lines[sel[0]]), int(tm_file.lines[sel[-1]]))

    def event(self, mnemonic: str, test, description: str, after: TimePoint | None = None) -> Sample:
        """First sample (after ``after``) whose value satisfies ``test``."""
        tm_file, rows = self._series(mnemonic)
        if after is not None:
            self.check_time(after, f"the search start of {description}")
            rows = rows[tm_file.times[rows] >= after.seconds - _TIME_EPS]
        for row in rows:
            value = tm_file.columns[mnemonic].values[row]
            if isinstance(value, float) and math.isnan(value):
                continue
            if test(value):
                return Sample(mnemonic, value, TimePoint(float(tm_file.times[row]), tm_file.base),
                              tm_file.path, int(tm_file.lines[row]))
        span = f" after {after}" if after is not None else ""
        raise EventNotFound(Problem(tm_file.path, None, None, f"{description}: never seen in the TM{span}"))


def write_tm_csv(path: Path, base: str, times: np.ndarray, columns: dict[str, np.ndarray]) -> None:
    """Write TM in the format :func:`read_tm_csv` reads (used for simulated dry-run TM)."""
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow([base, *columns])
        for i, t in enumerate(times):
            row = [repr(float(t))]
            for values in columns.values():
                value = values[i]
                row.append(repr(float(value)) if isinstance(value, (float, np.floating)) else str(value))
            writer.writerow(row)
