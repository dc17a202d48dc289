"""TM sources for execution: a CSV file followed as it grows (:class:`LiveTm`) or read once
(:class:`RecordedTm`), both polled the same way.

``source.poll()`` returns a :class:`~.telemetry.Telemetry` over every complete row so far (None
while there is none yet), so that a consumer (``fcp execute``) asks the same questions of live
and of recorded TM.  A live file follows exactly the rules of a recorded one
(engine/tm/telemetry.py): the header is checked against the mission TM database, nothing is
resampled, an empty cell is "not sampled", non-monotonic time and malformed cells are errors
naming the line, gaps and NaN are errors naming the line when a window or a snapshot uses them.
Only complete lines are read: a last line without its line feed waits for the next poll (a
writer may be in the middle of it).

Polling is incremental: each poll reads the bytes appended since the last one, parses the new
rows with the reader's own column parser (``_TmParser``, the very code of
:func:`~.telemetry.read_tm_csv`) and appends them to growable column buffers (capacity doubled
when full), so that following a file to a day of 8 Hz TM costs about one read of it plus a
small cost per poll, never a re-parse per poll (bench/bench_live_tm.py).  The arrays a poll
returns are views of those buffers up to the rows read then: later polls only write past them,
so a Telemetry once returned never changes.

A file that is truncated, replaced (another inode at the path), removed or rewritten under the
reader (the last bytes read no longer the same) is an error (the rows already read would no longer be the file's); so is any error in the
rows, and an error stays: every later poll raises it again.
"""
from __future__ import annotations

import hashlib
import os
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from fcp.errors import Problem, TelemetryError
from fcp.tm.csv_reader import _CHUNK_BYTES, _TmParser, read_tm_csv
from fcp.tm.tm_file import MAX_TM_SIZE_ENV, Column, TmFile, max_tm_bytes, open_regular_file, row_time
from fcp.tm.csv_reader import _last_row_end
from fcp.tm.telemetry import EventNotFound, Telemetry
from fcp.tm.tm_file import _too_large
from fcp.language.tm_definitions import TmDefinition
from fcp.language.timebase import TimePoint

_CHECK_BYTES = 64  # the last bytes read, compared at each poll: a file rewritten in place is noticed
_OPTION = f"--max-tm-size (or {MAX_TM_SIZE_ENV})"


class TmWaitTimeout(TelemetryError):
    """:meth:`LiveTm.wait_until` gave up: the condition was not met in the TM within the timeout."""


class _Growing:
    """A numpy array appended to in chunks, capacity doubled when full (amortised O(1) per row)."""

    def __init__(self, dtype):
        self.data = np.empty(1024, dtype=dtype)
        self.size = 0

    def append(self, chunk: np.ndarray) -> None:
        end = self.size + chunk.size
        if end > self.data.size:
            # a new array: the views handed out before keep the old one, which is never written again
            grown = np.empty(max(end, 2 * self.data.size), dtype=self.data.dtype)
            grown[:self.size] = self.data[:self.size]
            self.data = grown
        self.data[self.size:end] = chunk
        self.size = end

    def view(self) -> np.ndarray:
        return self.data[:self.size]


class TmSource:
    """What a consumer of TM uses: ``poll()``, ``covered_until`` and ``wait_until``."""

    name: str

    def poll(self) -> Telemetry | None:  # pragma: no cover - interface
        raise NotImplementedError

    @property
    def covered_until(self) -> TimePoint | None:  # pragma: no cover - interface
        raise NotImplementedError

    #: True when the TM can still grow (a live file), False for a recorded one
    live = False

    def wait_until(self, condition, timeout_s: float, poll_interval_s: float = 0.25,
                   sleep: Callable[[float], None] = time.sleep, clock: Callable[[], float] = time.monotonic) -> Any:
        """Poll until ``condition`` holds, at most ``timeout_s`` seconds (of the wall clock).

        ``condition`` is a date (:class:`~.timebase.TimePoint` in the TM's base, or seconds in it):
        met when the TM covers it (``covered_until >= date``), and the Telemetry is returned; or a
        function of the Telemetry, met when it returns a true value, which is returned (e.g.
        ``lambda tm: tm.event("AOCMS_PHASE", lambda v: v == "WOLP", "WOLP entry", after=t0)``, which
        returns the Sample of the entry; :class:`~.telemetry.EventNotFound` counts as "not yet").
        Errors in the TM are raised at once.  On timeout (or at once for recorded TM, which does
        not grow) raises :class:`TmWaitTimeout` saying how far the TM goes.  ``sleep`` and
        ``clock`` are for tests.
        """
        deadline = clock() + float(timeout_s)
        if callable(condition):
            test, what = condition, getattr(condition, "description", None) or "the condition"
        else:
            when = condition if isinstance(condition, TimePoint) else None
            seconds = condition.seconds if isinstance(condition, TimePoint) else float(condition)

            def test(tm: Telemetry):
                if when is not None:
                    tm.check_time(when, "the date waited for")
                covered = self.covered_until
                return tm if covered is not None and covered.seconds >= seconds else None

            what = f"TM up to {condition}"
        while True:
            tm = self.poll()
            if tm is not None:
                try:
                    result = test(tm)
                except EventNotFound:
                    result = None
                if result is not None and result is not False:
                    return result
            if not self.live or clock() >= deadline:
                covered = self.covered_until
                span = f"the TM covers until {covered}" if covered is not None else "the TM has no sample yet"
                after = f" after {float(timeout_s):g} s" if self.live else " in recorded TM, which does not grow"
                raise TmWaitTimeout(Problem(self.name, None, None, f"{what} not met{after}: {span}"))
            sleep(max(0.0, min(float(poll_interval_s), deadline - clock())))


class RecordedTm(TmSource):
    """A recorded TM file behind the :class:`LiveTm` interface: ``poll()`` returns the whole
    file's Telemetry (read once, by :func:`~.telemetry.read_tm_csv`, at the first poll)."""

    live = False

    def __init__(self, path: str | Path, definitions: dict[str, TmDefinition], display: str | None = None,
                 max_bytes: int | None = None):
        self.path = Path(path)
        self.definitions = definitions
        self.name = display or str(path)
        self.max_bytes = max_bytes
        self._telemetry: Telemetry | None = None

    def poll(self) -> Telemetry:
        if self._telemetry is None:
            self._telemetry = Telemetry([read_tm_csv(self.path, self.definitions, self.name, self.max_bytes)])
        return self._telemetry

    @property
    def tm_file(self) -> TmFile:
        return self.poll().files[0]

    @property
    def covered_until(self) -> TimePoint:
        tm_file = self.tm_file
        return TimePoint(float(tm_file.times[-1]), tm_file.base)


class LiveTm(TmSource):
    """A TM CSV file followed as it grows (a TM export or ``fcp replay`` writing it).

    ``appear_timeout_s``: how long (wall clock, from the first poll) a file that does not exist
    yet is waited for, ``poll()`` returning None meanwhile; None waits for ever.  ``max_bytes``
    bounds the file as for recorded TM (default ``$FCP_MAX_TM_SIZE`` or 512 MiB).
    """

    live = True

    def __init__(self, path: str | Path, definitions: dict[str, TmDefinition], display: str | None = None,
                 max_bytes: int | None = None, appear_timeout_s: float | None = None,
                 clock: Callable[[], float] = time.monotonic):
        self.path = Path(path)
        self.definitions = definitions
        self.name = display or str(path)
        self.limit = max_tm_bytes() if max_bytes is None else int(max_bytes)
        self.appear_timeout_s = appear_timeout_s
        self.clock = clock
        self._first_poll: float | None = None
        self._handle = None
        self._identity: tuple[int, int] | None = None  # (st_dev, st_ino) of the file opened
        self._read = 0  # bytes of the file read so far
        self._pending = b""  # read, not yet a complete row
        self._offset = 0  # file offset of ``_pending``
        self._started = False  # past the first bytes (BOM check)
        self._tail = b""  # the last bytes read (rewrite check)
        self._digest = hashlib.sha256()  # of the complete rows (and header) parsed
        self._parser = _TmParser(definitions, self.name)
        self._error: TelemetryError | None = None
        self._times = _Growing(np.float64)
        self._lines = _Growing(np.int64)
        self._numeric: dict[str, tuple[_Growing, _Growing]] = {}
        self._text: dict[str, tuple[_Growing, _Growing, _Growing]] = {}  # codes, values, present
        self._words: dict[str, np.ndarray] = {}
        # per mnemonic, the rows where it is sampled (what Telemetry would otherwise find with a
        # scan of the whole column at every poll): the shared 0..n-1 while every row has it
        self._all_rows = _Growing(np.int64)
        self._sampled: dict[str, tuple[_Growing, _Growing] | None] = {}  # None: sampled in every row
        self._telemetry: Telemetry | None = None
        self._rows_in_telemetry = -1
        self.polls = 0
        self.bytes_parsed = 0  # bytes given to the parser: each byte of the file once (tests check it)

    # -- state ------------------------------------------------------------------------------------
    @property
    def rows(self) -> int:
        return self._times.size

    @property
    def covered_until(self) -> TimePoint | None:
        """Time of the last complete row read, None before the first one."""
        last = self._parser.last
        return None if last is None else TimePoint(last[0], self._parser.base)

    def error(self, message: str, line: int | None = None) -> TelemetryError:
        self._error = TelemetryError(Problem(self.name, line, None, message))
        return self._error

    def close(self) -> None:
        if self._handle is not None:
            self._handle.close()
            self._handle = None

    def __del__(self):  # a follower dropped without close() does not leak its descriptor
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- polling ----------------------------------------------------------------------------------
    def poll(self, final: bool = False) -> Telemetry | None:
        """Read what was appended since the last poll; the Telemetry of every complete row so far.

        None while the file does not exist (within ``appear_timeout_s``) or holds no complete data
        row yet.  ``final=True`` says the writer has finished: a last line without its line feed
        is then read as a row, as :func:`~.telemetry.read_tm_csv` reads it.
        """
        if self._error is not None:
            raise self._error
        self.polls += 1
        try:
            if self._handle is None and not self._open():
                return None
            self._check_same_file()
            self._read_new(final)
        except TelemetryError as exc:
            self._error = exc
            self.close()
            raise
        if self._times.size == 0:
            return None
        if self._rows_in_telemetry != self._times.size:
            snapshot = self._snapshot()
            dated = self._parser.dated(snapshot)
            # packet-structured TM dated per sample (RO-MMT-TN-2180 §15) has rows of its own: Telemetry
            # finds the sampled rows itself (one scan per poll of such a file)
            self._telemetry = self._telemetry_of(snapshot) if dated is snapshot else Telemetry([dated])
            self._rows_in_telemetry = self._times.size
        return self._telemetry

    def _open(self) -> bool:
        now = self.clock()
        if self._first_poll is None:
            self._first_poll = now
        if not os.path.lexists(self.path):
            waited = now - self._first_poll
            if self.appear_timeout_s is not None and waited >= self.appear_timeout_s:
                raise self.error(f"TM file not found: waited {waited:.0f} s for it to appear "
                                 "(is the TM export or fcp replay writing it to this path?)")
            return False
        self._handle = open_regular_file(self.path, self.name, "TM file", self.limit, _OPTION)
        info = os.fstat(self._handle.fileno())
        self._identity = (info.st_dev, info.st_ino)
        return True

    def _check_same_file(self) -> None:
        try:
            info = os.stat(self.path)
        except FileNotFoundError:
            raise self.error(f"the TM file was removed while being followed ({self._read} bytes read): "
                             "the TM read so far can no longer be checked against it") from None
        if (info.st_dev, info.st_ino) != self._identity:
            raise self.error(f"the TM file was replaced by another file while being followed ({self._read} bytes "
                             "read): a live TM file must only grow; follow the new file from its start")
        size = os.fstat(self._handle.fileno()).st_size
        if size < self._read:
            raise self.error(f"the TM file was truncated while being followed: {size} bytes now, {self._read} "
                             "read before; a live TM file must only grow")
        if self._tail:
            start = self._read - len(self._tail)
            if self._pread(start, len(self._tail)) != self._tail:
                raise self.error(f"the TM file was rewritten while being followed (bytes {start} to {self._read} "
                                 "changed): a live TM file must only grow")

    def _pread(self, start: int, size: int) -> bytes:
        if hasattr(os, "pread"):
            return os.pread(self._handle.fileno(), size, start)
        position = self._handle.tell()  # Windows: no pread; seek there and back
        self._handle.seek(start)
        data = self._handle.read(size)
        self._handle.seek(position)
        return data

    def _read_new(self, final: bool) -> None:
        handle = self._handle
        while True:
            try:
                block = handle.read(_CHUNK_BYTES)
            except OSError as exc:
                raise self.error(f"cannot read the TM file: {exc.strerror}") from None
            if not block:
                break
            self._read += len(block)
            if self._read > self.limit:
                raise self.error(_too_large("TM file", self._read, self.limit, _OPTION))
            self._tail = (self._tail + block)[-_CHECK_BYTES:]
            data = self._pending + block
            if not self._started:
                if len(data) < 3:  # a byte order mark may be on its way
                    self._pending = data
                    continue
                self._started = True
                if data.startswith(b"\xef\xbb\xbf"):
                    self._digest.update(data[:3])
                    data, self._offset = data[3:], self._offset + 3
            cut = _last_row_end(data)
            if cut < 0:
                self._pending = data
                continue
            self._feed(data[:cut + 1])
            self._pending, self._offset = data[cut + 1:], self._offset + cut + 1
        if final and self._pending:
            data, self._pending = self._pending, b""
            if not self._started and data.startswith(b"\xef\xbb\xbf"):
                self._digest.update(data[:3])
                data, self._offset = data[3:], self._offset + 3
            self._started = True
            self._feed(data if data.endswith(b"\n") else data + b"\n", digest=data)

    def _feed(self, data: bytes, digest: bytes | None = None) -> None:
        parser = self._parser
        parser.feed(data, self._offset)
        self.bytes_parsed += len(data)
        self._digest.update(data if digest is None else digest)
        if parser.header is not None and not self._numeric and not self._text:
            self._start_columns()
        self._drain()

    def _start_columns(self) -> None:
        for mnemonic in self._parser.header[1:]:
            if mnemonic in self._parser.numeric:
                self._numeric[mnemonic] = (_Growing(np.float64), _Growing(bool))
            else:
                self._text[mnemonic] = (_Growing(np.int32), _Growing(object), _Growing(bool))

    def _drain(self) -> None:
        """Move the rows the parser just made into the growing columns (its lists are emptied)."""
        parser = self._parser
        first_row = self._times.size
        for chunk in parser.times:
            self._times.append(chunk)
        for chunk in parser.lines:
            self._lines.append(chunk)
        parser.times.clear()
        parser.lines.clear()
        for mnemonic, (values, present) in parser.numeric.items():
            grow_values, grow_present = self._numeric[mnemonic]
            for chunk in values:
                grow_values.append(chunk)
            for chunk in present:
                grow_present.append(chunk)
            values.clear()
            present.clear()
        for mnemonic, (codes, table) in parser.text.items():
            grow_codes, grow_values, grow_present = self._text[mnemonic]
            words = self._words.get(mnemonic)
            if words is None or words.size != len(table):  # a new word: the table grew
                words = np.empty(len(table), dtype=object)
                words[:] = list(table)
                self._words[mnemonic] = words
            for chunk in codes:
                grow_codes.append(chunk)
                values = words[chunk]
                grow_values.append(values)
                grow_present.append(values != "")
            codes.clear()
        added = self._times.size - first_row
        if added:
            self._all_rows.append(np.arange(first_row, self._times.size, dtype=np.int64))
            for mnemonic in self._parser.header[1:]:
                present = (self._numeric.get(mnemonic) or self._text[mnemonic])[-1].view()
                self._index_sampled(mnemonic, present, first_row)

    def _index_sampled(self, mnemonic: str, present: np.ndarray, first_row: int) -> None:
        new = present[first_row:]
        sampled = self._sampled.get(mnemonic)  # None (also before the first rows): every row so far has it
        if sampled is None:
            if new.all():
                self._sampled[mnemonic] = None
                return
            # the first row without a sample: from now on its own index (one copy of the rows so far)
            sampled = (_Growing(np.int64), _Growing(np.float64))
            sampled[0].append(np.arange(first_row, dtype=np.int64))
            sampled[1].append(self._times.view()[:first_row])
            self._sampled[mnemonic] = sampled
        rows = first_row + np.flatnonzero(new)
        sampled[0].append(rows)
        sampled[1].append(self._times.view()[rows])

    def _snapshot(self) -> TmFile:
        columns = {}
        for mnemonic in self._parser.header[1:]:
            if mnemonic in self._numeric:
                values, present = self._numeric[mnemonic]
                columns[mnemonic] = Column(values.view(), present.view())
            else:
                codes, values, present = self._text[mnemonic]
                columns[mnemonic] = Column(values.view(), present.view(), codes.view(), self._words[mnemonic])
        return TmFile(self.name, self._digest.hexdigest(), self._parser.base, self._times.view(), self._lines.view(), columns)

    def _telemetry_of(self, tm_file: TmFile) -> Telemetry:
        """The Telemetry of the rows so far, given the sampled rows of each mnemonic as it would
        find them itself (a console asking for the latest sample at every poll of a day of TM
        would otherwise scan every column at every poll)."""
        telemetry = Telemetry([tm_file])
        for mnemonic, sampled in self._sampled.items():
            if sampled is None:
                telemetry._rows[mnemonic] = tm_file, self._all_rows.view()
                telemetry._times[mnemonic] = tm_file.times
            elif sampled[0].size:
                telemetry._rows[mnemonic] = tm_file, sampled[0].view()
                telemetry._times[mnemonic] = sampled[1].view()
        return telemetry

    def describe(self) -> str:
        """One line for a console: the file, its rows and how far it goes."""
        covered = self.covered_until
        if covered is None:
            return f"{self.name}: waiting for TM" if self._handle is None else f"{self.name}: no sample yet"
        return f"{self.name}: {self.rows} rows, up to {row_time(covered.seconds, covered.base)}"
