"""Telemetry input: CSV files checked against the mission TM database, read as snapshots, time
windows and events.

A TM file is CSV with a header row; the first column is ``obt`` (on-board time, s) or ``utc``
(ISO 8601 with Z), then one column per mnemonic of procedures/<mission>/tm.yaml (vector components
are separate mnemonics).  An empty cell means "not sampled in this row" (mnemonics may have
different rates); a cell ``nan`` is a NaN value and is refused when used.

Packet-structured TM (RO-MMT-TN-2180 §15) may carry, instead of a column ``NAME`` of a parameter with
8 samples per packet, its columns ``NAME[1]`` .. ``NAME[8]`` with the TIME_DP columns: each sample
is then dated from TIME_DP.CURRENT_FINE_OBT, not by the row's (the packet header's) time
(engine/tm/datation.py); a CCSDS packet file is read into the same table (engine/tm/packets.py).

Nothing is ever resampled or interpolated: a window whose samples are not at the rate the
procedure expects, that has a gap, or that reaches outside the file is an error naming the file,
line and time.

Reading scales with the file: it is streamed in chunks of whole rows (:data:`_CHUNK_BYTES`) and
each chunk becomes numpy columns by the first of four paths that applies, all giving the same
table and the same messages:

The files themselves are read by fcp.tm.csv_reader and fcp.tm.packets into
:class:`~fcp.tm.tm_file.TmFile` tables.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fcp.errors import Problem, TelemetryError
from fcp.language.timebase import OBT, TimePoint

from fcp.tm.tm_file import Sample, TmFile, Window, _TIME_EPS, row_time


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
        self._rows: dict[str, tuple[TmFile, np.ndarray]] = {}  # mnemonic -> its sampled rows
        self._times: dict[str, np.ndarray] = {}  # mnemonic -> the times of those rows

    def _series(self, mnemonic: str) -> tuple[TmFile, np.ndarray]:
        if mnemonic in self._rows:  # a day at 8 Hz: not scanned again for every snapshot and window
            return self._rows[mnemonic]
        for tm_file in self.files:
            column = tm_file.columns.get(mnemonic)
            if column is not None and column.present.any():
                self._rows[mnemonic] = tm_file, np.flatnonzero(column.present)
                return self._rows[mnemonic]
        names = ", ".join(f.path for f in self.files) or "no TM file given (use --tm FILE)"
        raise TelemetryError(Problem(names, None, None, f"mnemonic {mnemonic} is needed but has no sample in the TM: add it to the TM export"))

    def _sample_times(self, mnemonic: str) -> np.ndarray:
        """Times of the rows where ``mnemonic`` is sampled (the file's own array when it is in every row)."""
        if mnemonic not in self._times:
            tm_file, rows = self._series(mnemonic)
            self._times[mnemonic] = tm_file.times if rows.size == tm_file.times.size else tm_file.times[rows]
        return self._times[mnemonic]

    def _value(self, tm_file: TmFile, mnemonic: str, row: int):
        column = tm_file.columns[mnemonic]
        value = column.values[row]
        if isinstance(value, float):
            if math.isnan(value):
                raise TelemetryError(tm_file.problem(row,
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
            k = np.searchsorted(self._sample_times(mnemonic), at.seconds - _TIME_EPS, side="left") - 1
            if k < 0:
                raise TelemetryError(Problem(tm_file.path, None, None,
                    f"{mnemonic}: no sample before {at} (the file starts at {row_time(tm_file.times[rows[0]], tm_file.base)})"))
            row = rows[k]
        else:
            self.check_time(at, f"the snapshot date of {mnemonic}")
            k = np.searchsorted(self._sample_times(mnemonic), at.seconds + _TIME_EPS, side="right") - 1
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
        times = self._sample_times(mnemonic)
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
            raise TelemetryError(tm_file.problem(int(sel[0]),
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
            raise TelemetryError(tm_file.problem(int(around[worst + 1]),
                f"{where}: gap of {steps_around[worst]:.3f} s after {row_time(t_around[worst], tm_file.base)} "
                f"(expected a sample every {period:.3f} s at {rate_hz:g} Hz): the TM has missing samples"
                + tm_file.gap_note(int(around[worst + 1]))))
        values = tm_file.columns[mnemonic].values[sel]
        if values.dtype.kind == "f":
            bad = np.flatnonzero(np.isnan(values))
            if bad.size:
                raise TelemetryError(tm_file.problem(int(sel[bad[0]]),
                    f"{where}: {mnemonic} is NaN at {row_time(t[bad[0]], tm_file.base)} ({bad.size} NaN samples)"))
        return Window(mnemonic, t, values, tm_file.base, tm_file.path, int(tm_file.lines[sel[0]]), int(tm_file.lines[sel[-1]]))

    def event(self, mnemonic: str, test, description: str, after: TimePoint | None = None) -> Sample:
        """First sample (after ``after``) whose value satisfies ``test``, NaN samples skipped.

        ``test`` is elementwise: it takes the array of values and returns an array of booleans
        (``lambda v: v == "WOLP"``), so that a day of 8 Hz TM is searched in one numpy pass."""
        tm_file, rows = self._series(mnemonic)
        if after is not None:
            self.check_time(after, f"the search start of {description}")
            rows = rows[np.searchsorted(self._sample_times(mnemonic), after.seconds - _TIME_EPS, side="left"):]
        column = tm_file.columns[mnemonic]
        if column.codes is not None:  # the test of each distinct word, then of each sample
            hits = np.asarray(test(column.words), dtype=bool)
            if hits.shape != column.words.shape:
                raise TypeError(f"the test of {description} is not elementwise (got shape {hits.shape} for {column.words.shape})")
            hits = hits[column.codes[rows]]
        else:
            values = column.values[rows]
            if values.dtype.kind == "f":
                valid = ~np.isnan(values)
                rows, values = rows[valid], values[valid]
            hits = np.asarray(test(values), dtype=bool)
            if hits.shape != values.shape:
                raise TypeError(f"the test of {description} is not elementwise (got shape {hits.shape} for {values.shape})")
        if hits.any():
            row = int(rows[np.argmax(hits)])
            return Sample(mnemonic, tm_file.columns[mnemonic].values[row], TimePoint(float(tm_file.times[row]), tm_file.base),
                          tm_file.path, int(tm_file.lines[row]))
        span = f" after {after}" if after is not None else ""
        raise EventNotFound(Problem(tm_file.path, None, None, f"{description}: never seen in the TM{span}"))


def write_tm_csv(path: Path, base: str, times: np.ndarray, columns: dict[str, np.ndarray]) -> None:
    """Write TM in the format :func:`read_tm_csv` reads (used for simulated dry-run TM)."""
    import csv

    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow([base, *columns])
        for i, t in enumerate(times):
            row = [repr(float(t))]
            for values in columns.values():
                value = values[i]
                row.append(repr(float(value)) if isinstance(value, (float, np.floating)) else str(value))
            writer.writerow(row)
