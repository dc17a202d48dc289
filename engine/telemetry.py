"""Telemetry input: CSV files checked against the mission TM database, read as snapshots, time
windows and events.

A TM file is CSV with a header row; the first column is ``obt`` (on-board time, s) or ``utc``
(ISO 8601 with Z), then one column per mnemonic of procedures/<mission>/tm.yaml (vector components
are separate mnemonics).  An empty cell means "not sampled in this row" (mnemonics may have
different rates); a cell ``nan`` is a NaN value and is refused when used.

Packet-structured TM (seed 000 §15) may carry, instead of a column ``NAME`` of a parameter with
8 samples per packet, its columns ``NAME[1]`` .. ``NAME[8]`` with the TIME_DP columns: each sample
is then dated from TIME_DP.CURRENT_FINE_OBT, not by the row's (the packet header's) time
(engine/datation.py); a CCSDS packet file is read into the same table (engine/packets.py).

Nothing is ever resampled or interpolated: a window whose samples are not at the rate the
procedure expects, that has a gap, or that reaches outside the file is an error naming the file,
line and time.

Reading scales with the file: it is streamed in chunks of whole rows (:data:`_CHUNK_BYTES`) and
each chunk becomes numpy columns by the first of four paths that applies, all giving the same
table and the same messages:

* pyarrow.csv (:meth:`_TmParser.load_arrow`), for chunks of 1 MiB or more whose every byte is in
  a small alphabet: digits, ``, . + - e E``, the letters of ``nan``, ``inf`` and ``infinity``
  (all letters and ``_`` when the file has a free-text column such as the TC history), of
  the enum values of the header's columns and of UTC dates (no quote, space, CR, ``_`` or
  parenthesis); float, integer, enum and text columns only; every row with a time.  In that alphabet a
  number pyarrow reads is the double Python's ``float`` reads (both round correctly; the
  tests compare them cell by cell), and what one of them refuses (``1e``, ``1_000``, text in a
  number column, a wrong field count, a blank line) makes pyarrow fail or the chunk fall back,
  so that the exact paths below give their message with its line.  Empty cells are read as
  nulls (not sampled), never as NaN, and enum columns as dictionary codes;
* dense plain rows (ASCII, no quote, space or empty cell) through numpy's C CSV parser;
* plain rows with empty cells through a numpy split of the bytes;
* anything else (quotes, spaces, lone CR, non-ASCII) through the csv module.

Why pyarrow: every numpy text parser (``loadtxt``, ``fromstring``, ``astype(float)``) calls
Python's own correctly rounded dtoa, which alone takes about 1.5x pyarrow's whole read of a day
of 8 Hz TM; pyarrow's fast_float is several times faster with the same results.  With it the
reader takes about 1.5x pyarrow.csv on that file, OBT or UTC, instead of 3x (bench/bench_tm.py);
without it (it is imported only when a chunk is offered to it, and fcp runs without it) the
numpy paths read everything.  After the parse, every path shares the same checks (time strictly
increasing, enum values, finite OBT) and the UTC dates of one length are converted once per
minute (:func:`utc_column`).
"""
from __future__ import annotations

import hashlib
import io
import math
import os
import re
import stat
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
    samples_per_packet: int = 1
    """8: stored at 8 Hz in a 1 Hz packet, each sample dated from TIME_DP (engine/datation.py)"""
    datation: str | None = None
    """time_dp_coarse (NAWD0500) | time_dp_precision (NAWD0501): the parts of TIME_DP.CURRENT_FINE_OBT"""


@dataclass(frozen=True)
class Column:
    values: np.ndarray  # float64 for numeric types, object (str) otherwise
    present: np.ndarray  # bool: the cell was not empty
    # text columns also as codes into their distinct words (values == words[codes]): a test on
    # a day of 8 Hz enum samples is a test on a handful of words
    codes: np.ndarray | None = None
    words: np.ndarray | None = None


@dataclass(frozen=True)
class TmFile:
    """One TM file, parsed and checked (time strictly increasing, every column known)."""

    path: str
    sha256: str
    base: str  # obt | utc
    times: np.ndarray  # s, strictly increasing
    lines: np.ndarray  # file line number of each row (1-based, header is line 1)
    columns: dict[str, Column]
    datation: dict | None = None
    """packet-structured TM: what engine/datation.py dated per sample (seed 000 §15)"""
    record: str = "line"
    """what ``lines`` count: file lines of a CSV, packets (1-based) of a CCSDS packet file"""
    sequence_gaps: tuple = ()
    """CCSDS packet file: the sequence-count gaps, (packet, byte offset, APID, count before, count found)"""
    offsets: np.ndarray | None = None
    """CCSDS packet file: the byte offset of each row's packet"""

    def problem(self, row: int, message: str, col: int | None = None) -> Problem:
        """A problem at row ``row``: ``file:line[:col]: message`` for a CSV, ``file: packet N (byte
        offset B): message`` for a packet file."""
        if self.record == "packet":
            return Problem(self.path, None, None, f"packet {int(self.lines[row])} (byte offset {int(self.offsets[row])}): {message}")
        return Problem(self.path, int(self.lines[row]), col, message)

    def gap_note(self, row: int) -> str:
        """The sequence-count gaps just before the packet of row ``row`` (CCSDS files), as a note."""
        packet = int(self.lines[row])
        notes = [f"sequence count of APID {apid} jumps from {before} to {count} at packet {index} (byte offset {offset}): "
                 f"{(count - before - 1) % 2**14} packet(s) lost"
                 for index, offset, apid, before, count in self.sequence_gaps if index == packet]
        return f" ({'; '.join(notes)})" if notes else ""

    def provenance(self) -> dict:
        out = {"path": self.path, "sha256": self.sha256, "time_base": self.base,
               "rows": int(self.times.size)}
        if self.record != "line":
            out["record"] = self.record
        if self.datation:
            out["fine_datation"] = self.datation
        if self.sequence_gaps:
            out["sequence_gaps"] = [{"packet": g[0], "byte_offset": g[1], "apid": g[2], "count_before": g[3],
                                     "count": g[4]} for g in self.sequence_gaps]
        return out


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


#: Default bound on the size of one TM file (bytes): a day of 8 Hz TM with 9 mnemonics is 34 MB,
#: so this holds about two weeks of it; memory grows by about 2 bytes per byte of CSV.
DEFAULT_MAX_TM_BYTES = 512 * 2**20
MAX_TM_SIZE_ENV = "FCP_MAX_TM_SIZE"
_CHUNK_BYTES = 4 * 2**20  # read and parse this much at a time: memory stays bounded by the columns
# chunks of this size or more are offered to pyarrow.csv (load_arrow) when it is installed; smaller
# ones (a short file, the end of a long one) are read as fast by numpy, without importing pyarrow
_ARROW_MIN_BYTES = 2**20
_MAX_FAST_CELL = 64  # characters; a longer cell is cut out one by one (never in a real TM export)
# Bytes a chunk may hold to take the vectorised path: printable ASCII except space and the quote,
# and the line feed.  Anything else (quotes, spaces, tabs, lone CR, non-ASCII) goes through the
# csv module, which gives the same result for those chunks, only slower.
_FAST_BYTES = bytes(range(0x21, 0x7F)).replace(b'"', b"") + b"\n"
# row k: k ones then zeros, the mask that keeps the first k bytes of a fixed-width cell
_KEEP_FIRST = np.tril(np.ones((_MAX_FAST_CELL + 1, _MAX_FAST_CELL), dtype=np.uint8), -1)


def parse_size(text: str, what: str = "size") -> int:
    """Bytes of a size written ``123``, ``512M``, ``2G`` or ``1.5GiB`` (K/M/G/T are powers of 1024)."""
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([kKmMgGtT]?)(?:i?[bB])?\s*", str(text))
    if not match:
        raise ValueError(f"{what} '{text}' is not a size: write e.g. 512M, 2G or 1073741824")
    factor = 1024 ** " KMGT".index(match.group(2).upper() or " ")
    return int(float(match.group(1)) * factor)


def format_size(n_bytes: int) -> str:
    for unit, factor in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n_bytes >= factor:
            return f"{n_bytes / factor:g} {unit}"
    return f"{n_bytes} bytes"


def max_tm_bytes() -> int:
    """The TM file size bound: ``$FCP_MAX_TM_SIZE`` if set, else :data:`DEFAULT_MAX_TM_BYTES`."""
    text = os.environ.get(MAX_TM_SIZE_ENV)
    if not text:
        return DEFAULT_MAX_TM_BYTES
    try:
        return parse_size(text, MAX_TM_SIZE_ENV)
    except ValueError as exc:
        raise TelemetryError(Problem(MAX_TM_SIZE_ENV, None, None, str(exc))) from None


def open_regular_file(path: str | Path, name: str, kind: str, max_bytes: int, option: str):
    """Open ``path`` for reading if it is a regular file within ``max_bytes``.

    A FIFO, a device (/dev/zero), a socket or a directory is refused before anything is read: a
    FIFO would block forever and a device never ends.  The file is opened non-blocking so that a
    FIFO cannot block the open itself, then checked on the open descriptor (no race with a rename).
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except FileNotFoundError:
        raise TelemetryError(Problem(name, None, None, f"{kind} not found")) from None
    except OSError as exc:
        raise TelemetryError(Problem(name, None, None, f"cannot read the {kind}: {exc.strerror}")) from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):
        os.close(fd)
        what = ("a directory" if stat.S_ISDIR(info.st_mode) else "a FIFO (named pipe)" if stat.S_ISFIFO(info.st_mode)
                else "a device" if stat.S_ISCHR(info.st_mode) or stat.S_ISBLK(info.st_mode) else "a socket or special file")
        raise TelemetryError(Problem(name, None, None, f"the {kind} is {what}, not a regular file: give a CSV file"))
    if info.st_size > max_bytes:
        os.close(fd)
        raise TelemetryError(Problem(name, None, None, _too_large(kind, info.st_size, max_bytes, option)))
    if hasattr(os, "set_blocking"):
        os.set_blocking(fd, True)
    return os.fdopen(fd, "rb")


def _too_large(kind: str, size: int | None, max_bytes: int, option: str) -> str:
    found = f"{size} bytes" if size is not None else "more than that"
    return (f"the {kind} is larger than the {format_size(max_bytes)} bound ({found}): split it, or raise the bound "
            f"with {option} if the machine has the memory (about 2 bytes per byte of CSV)")


def read_tm_csv(path: str | Path, definitions: dict[str, TmDefinition], display: str | None = None,
                max_bytes: int | None = None) -> TmFile:
    """Read and check one TM CSV file against the mission TM database.

    The file is streamed in chunks of a few MiB and parsed column-wise (pyarrow.csv or numpy,
    see the module docstring), so that time and memory grow with the columns, not with Python
    objects per cell.  ``max_bytes`` (default
    :func:`max_tm_bytes`) bounds the file size; non-regular files are refused.
    """
    name = display or str(path)
    limit = max_tm_bytes() if max_bytes is None else int(max_bytes)
    option = f"--max-tm-size (or {MAX_TM_SIZE_ENV})"
    digest = hashlib.sha256()
    with open_regular_file(path, name, "TM file", limit, option) as handle:
        parser = _TmParser(definitions, name)
        pending = b""
        offset = 0  # bytes of the file before ``pending``
        total = 0
        first = True
        while True:
            # the block is read after the rest of the previous one, in place: no copy of the chunk
            data = bytearray(len(pending) + _CHUNK_BYTES)
            data[:len(pending)] = pending
            try:
                with memoryview(data) as view:
                    got = handle.readinto(view[len(pending):])
                    digest.update(view[len(pending):len(pending) + got])
            except OSError as exc:
                raise TelemetryError(Problem(name, None, None, f"cannot read the TM file: {exc.strerror}")) from None
            del data[len(pending) + got:]
            block = got > 0
            total += got
            if total > limit:  # the size grew while reading, or the file lies about its size (/proc)
                raise TelemetryError(Problem(name, None, None, _too_large("TM file", None, limit, option)))
            if first and data:
                if len(data) < 3 and block:
                    pending = data
                    continue
                first = False
                if data.startswith(b"\xef\xbb\xbf"):
                    data, offset = data[3:], offset + 3
            if not block:
                if data:
                    parser.feed(data if data.endswith(b"\n") else data + b"\n", offset)
                break
            cut = _last_row_end(data)
            if cut < 0:
                pending = data
                continue
            pending = bytes(data[cut + 1:])
            del data[cut + 1:]  # the chunk ends at a row end, cut off in place
            parser.feed(data, offset)
            offset += cut + 1
    return parser.finish(digest.hexdigest())


def parse_tm_csv(text: str, definitions: dict[str, TmDefinition], name: str, sha256: str = "") -> TmFile:
    """Parse TM CSV text already in memory (see :func:`read_tm_csv`)."""
    parser = _TmParser(definitions, name)
    data = text.encode("utf-8", errors="surrogatepass")
    if data:
        parser.feed(data if data.endswith(b"\n") else data + b"\n", 0)
    return parser.finish(sha256)


def _last_row_end(data: bytes) -> int:
    """Index of the last line feed of ``data`` that ends a CSV row (not inside a quoted cell), or -1."""
    cut = data.rfind(b"\n")
    if cut < 0 or b'"' not in data:
        return cut
    # a line feed inside quotes has an odd number of quotes before it ("" escapes count twice)
    buf = np.frombuffer(data, dtype=np.uint8)
    ends = np.flatnonzero(buf == 0x0A)
    even = (np.cumsum(buf == 0x22)[ends] % 2) == 0
    return int(ends[even][-1]) if even.any() else -1


class _TmParser:
    """The state of one TM file being read: the header, then chunks of whole rows."""

    def __init__(self, definitions: dict[str, TmDefinition], name: str):
        from .datation import expand_definitions

        self.mission_tm = definitions
        self.definitions = expand_definitions(definitions)  # NAME[k]: the samples of a packed parameter
        self.name = name
        self.header: list[str] | None = None
        self.base = OBT
        self.line = 1  # file line number of the next chunk's first line
        self.times: list[np.ndarray] = []
        self.lines: list[np.ndarray] = []
        self.numeric: dict[str, tuple[list[np.ndarray], list[np.ndarray]]] = {}
        self.text: dict[str, tuple[list[np.ndarray], dict[str, int]]] = {}
        self.last: tuple[float, int] | None = None  # time and line of the last row so far
        self.dense_dtype: np.dtype | None = None
        self.arrow: tuple | None = None  # pyarrow and the options of load_arrow, when it applies

    def error(self, line: int | None, col: int | None, message: str) -> TelemetryError:
        return TelemetryError(Problem(self.name, line, col, message))

    # -- bytes to a table of cells ---------------------------------------------------------------
    def feed(self, data: bytes, offset: int) -> None:
        """Parse whole rows (``data`` ends with a line feed at a row end; ``offset`` in the file)."""
        if b"\x00" in data:
            raise self.error(None, None, "binary data (NUL byte) in a TM CSV file")
        if self.header is None:
            end = data.index(b"\n")
            # the header line through the csv module (it may quote names); nothing else is on it
            self.read_header(self.decode(data[:end + 1], offset))
            data, offset = data[end + 1:], offset + end + 1
            self.line = 2
            if not data:
                return
        split = None
        if self.arrow is not None and len(data) >= _ARROW_MIN_BYTES and not data.translate(None, self.arrow[2]):
            fast_lines = plain = True  # the alphabet of load_arrow has no CR, quote or space
            split = self.load_arrow(data)
        rows_are_lines = split is not None  # load_arrow: every line of the chunk is a row
        if split is None:
            if b"\r" in data and data.count(b"\r\n") == data.count(b"\r"):
                data = data.replace(b"\r\n", b"\n")  # CRLF line ends, as the csv module reads them
                fast_lines = True
            else:
                fast_lines = b"\r" not in data
            plain = fast_lines and not data.translate(None, _FAST_BYTES)
        if split is None and plain:
            split = self.load_dense(data) or self.split_fast(data)
        cells, lines = split if split is not None else self.split_csv(self.decode(data, offset))
        self.line += lines.size if rows_are_lines else data.count(b"\n") if fast_lines else self.physical_lines
        if lines.size:
            self.convert(cells, lines)

    def decode(self, data: bytes, offset: int) -> str:
        try:
            return data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise self.error(None, None, f"not UTF-8 text (byte {offset + exc.start}): export the TM as UTF-8 CSV") from None

    def read_header(self, text: str) -> None:
        import csv  # imported where used: `fcp validate` reads no TM (start-up, issue 7)

        try:
            rows = list(csv.reader(io.StringIO(text, newline="")))
        except csv.Error as exc:
            raise self.error(1, None, f"malformed CSV: {exc}") from None
        if not rows or not any(cell.strip() for cell in rows[0]):
            raise self.error(1, 1, "empty TM file: expected a header row 'obt,<mnemonic>,...' or 'utc,<mnemonic>,...'")
        header = [cell.strip() for cell in rows[0]]
        base = header[0].lower()
        if base not in (OBT, UTC):
            raise self.error(1, 1, f"the first column must be 'obt' (on-board time, s) or 'utc' (ISO 8601, Z), found '{header[0]}'")
        problems: list[Problem] = []
        seen: dict[str, int] = {}
        col_pos = 1 + len(header[0]) + 1
        positions: dict[str, int] = {}
        for index, mnemonic in enumerate(header[1:], start=1):
            positions.setdefault(mnemonic, col_pos)
            if mnemonic in seen:
                problems.append(Problem(self.name, 1, col_pos, f"column '{mnemonic}' appears twice (columns {seen[mnemonic] + 1} and {index + 1})"))
            elif mnemonic not in self.definitions:
                problems.append(Problem(self.name, 1, col_pos, f"unknown mnemonic '{mnemonic}': not in the mission TM database{_suggest(mnemonic, self.definitions)}"))
            seen.setdefault(mnemonic, index)
            col_pos += len(mnemonic) + 1
        if problems:
            raise TelemetryError(problems)
        from .datation import check_header

        check_header(header, self.mission_tm, base, self.name, lambda column: (1, positions.get(column)))
        self.header, self.base = header, base
        # the row type of :meth:`load_dense`: float for numbers, enough bytes for any enum value
        # plus one (a cell filling its field is suspect); none for free text of unknown length
        fields = [("t", "f8" if base == OBT else "S40")]
        for index, mnemonic in enumerate(header[1:]):
            definition = self.definitions[mnemonic]
            if definition.type in ("float", "integer"):
                fields.append((f"c{index}", "f8"))
            elif definition.type == "enum" and definition.values:
                fields.append((f"c{index}", f"S{max(len(v.encode()) for v in definition.values) + 1}"))
            else:
                fields = None
                break
        self.dense_dtype = np.dtype(fields) if fields else None
        # pyarrow also takes free text (the TC history: a TC identifier at each release, empty
        # elsewhere), which the fixed-width rows of load_dense cannot; not booleans
        arrow_types = ("float", "integer", "enum", "string")
        self.arrow = (_arrow_reader(header, base, [self.definitions[m] for m in header[1:]])
                      if all(self.definitions[m].type in arrow_types for m in header[1:]) else None)
        for mnemonic in header[1:]:
            if self.definitions[mnemonic].type in NUMERIC_TYPES:
                self.numeric[mnemonic] = ([], [])
            else:
                self.text[mnemonic] = ([], {})

    def load_arrow(self, data: bytes) -> tuple[list[np.ndarray], np.ndarray] | None:
        """Plain rows through pyarrow.csv, when it is installed and the chunk passes the
        exactness test: float, integer and enum columns only, nothing in the chunk but digits,
        ``, . + - e E``, the letters of ``nan``/``inf``/``infinity``, of the column's enum values
        and of UTC dates, every row with a time and no blank line (every line a row, so row k is
        line ``self.line + k``).  Within that alphabet pyarrow's numbers are Python's (both round
        correctly; what one of them refuses, e.g. ``1e``, is a conversion error and the exact
        paths read the chunk).  None otherwise: the other paths read the chunk and say exactly
        what is wrong."""
        pa, pcsv, _, names, parse_options, convert_options = self.arrow
        # one block: the whole chunk is one array per column.  The system allocator, not pyarrow's
        # jemalloc pool: that pool keeps the freed arrays of every chunk (a day of 8 Hz TM peaked
        # 50 MiB higher with it), malloc gives them back as the columns are assembled
        read_options = pcsv.ReadOptions(column_names=names, use_threads=False, block_size=len(data) + 1)
        try:
            table = pcsv.read_csv(pa.py_buffer(data), read_options=read_options,
                                  parse_options=parse_options, convert_options=convert_options,
                                  memory_pool=pa.system_memory_pool())
        except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
            return None
        n = table.num_rows
        if n == 0:
            return None
        cells = []
        for index, name in enumerate(table.column_names):
            column = table.column(name)
            if column.num_chunks != 1:
                if pa.types.is_dictionary(column.type):
                    column = column.unify_dictionaries()
                array = column.combine_chunks()
            else:
                array = column.chunk(0)
            if index == 0:
                if array.null_count:
                    return None  # a row without a time (all cells empty: a blank row, skipped)
                if pa.types.is_string(array.type):
                    offsets = np.frombuffer(array.buffers()[1], dtype=np.int32, count=n + 1, offset=4 * array.offset)
                    length = int(offsets[1] - offsets[0]) if n else 0
                    if length == 0 or offsets[-1] - offsets[0] != n * length or np.any(np.diff(offsets) != length):
                        return None  # dates of several lengths: the numpy splitter reads the chunk
                    cells.append(np.frombuffer(array.buffers()[2], dtype=f"S{length}", count=n, offset=int(offsets[0])))
                else:
                    times = array.to_numpy()
                    if not np.isfinite(times).all():
                        return None  # the message quotes the cell as written: the exact paths
                    cells.append(times)
            elif pa.types.is_dictionary(array.type):
                if array.null_count:  # never (text is not null): the exact paths, should it happen
                    return None
                cells.append(_Coded(array.indices.to_numpy(), array.dictionary.to_pylist()))
            elif array.null_count:
                cells.append(_Sparse(array.to_numpy(zero_copy_only=False), array.is_valid().to_numpy(zero_copy_only=False)))
            else:
                cells.append(array.to_numpy())
        return cells, self.line + np.arange(n)

    def load_dense(self, data: bytes) -> tuple[list[np.ndarray], np.ndarray] | None:
        """Dense plain rows (no blank line, no empty cell) through numpy's C CSV parser, which
        parses numbers as Python's float does (it accepts a subset: ``1_000`` is left to
        :meth:`split_fast`).  None when the chunk is not dense or the parser refuses it: the other
        paths then read it and say exactly what is wrong."""
        if self.dense_dtype is None:
            return None
        buf = np.frombuffer(data, dtype=np.uint8)
        separator = (buf == 0x2C) | (buf == 0x0A)
        if separator[0] or np.any(separator[1:] & separator[:-1]):  # an empty cell or a blank line
            return None
        try:
            table = np.loadtxt(io.BytesIO(data), delimiter=",", dtype=self.dense_dtype, comments=None,
                               ndmin=1, encoding=None, quotechar=None)
        except ValueError:
            return None
        raw = table.view(np.uint8).reshape(table.size, -1)
        for name in table.dtype.names:
            field, offset = table.dtype.fields[name][:2]
            # a text cell filling its field may have been cut: the exact paths read the chunk
            if field.kind == "S" and raw[:, offset + field.itemsize - 1].any():
                return None
        # contiguous copies: a field view would keep the whole table alive until the last column
        # is assembled (peak memory), a copy of one column is freed when that column is
        return [np.ascontiguousarray(table[name]) for name in table.dtype.names], self.line + np.arange(table.size)

    def split_fast(self, data: bytes) -> tuple[list[np.ndarray], np.ndarray] | None:
        """Cells of plain rows (no quote, no space, ASCII) found with numpy on the bytes: one
        ``S`` array per column, and the file line of each row; blank rows are skipped.  None when
        a cell is too long for a fixed-width table (the csv module then reads the chunk)."""
        n_fields = len(self.header)
        buf = np.frombuffer(data, dtype=np.uint8)
        ends = np.flatnonzero(buf == 0x0A)
        starts = np.empty_like(ends)
        starts[0] = 0
        starts[1:] = ends[:-1] + 1
        comma_at = np.flatnonzero(buf == 0x2C)
        # commas on each line, from where the line's bounds fall in the sorted comma positions
        commas = np.searchsorted(comma_at, ends) - np.searchsorted(comma_at, starts)
        blank = commas == ends - starts  # nothing but commas: no cell holds anything
        bad = ~blank & (commas != n_fields - 1)
        if bad.any():
            k = int(np.argmax(bad))
            raise self.error(self.line + k, 1, f"expected {n_fields} fields as in the header, found {int(commas[k]) + 1}")
        if blank.any():
            kept = np.flatnonzero(~blank)
            comma_at = comma_at[~blank[np.searchsorted(ends, comma_at)]]
        else:
            kept = np.arange(ends.size)
        lines = self.line + kept
        comma_at = comma_at.reshape(kept.size, n_fields - 1)
        # every cell becomes a fixed-width row of bytes, NUL-padded (an ``S`` array ignores NULs)
        windows = np.lib.stride_tricks.sliding_window_view(
            np.concatenate([buf, np.zeros(_MAX_FAST_CELL, dtype=np.uint8)]), _MAX_FAST_CELL)
        cells = []
        for j in range(n_fields):
            first = starts[kept] if j == 0 else comma_at[:, j - 1] + 1
            length = (comma_at[:, j] if j < n_fields - 1 else ends[kept]) - first
            width = max(int(length.max()) if length.size else 0, 1)
            if width > _MAX_FAST_CELL:
                return None  # a fixed-width table of that many bytes per cell would not pay
            block = windows[first, :width]  # a copy: the bytes from the cell's start on
            block *= _KEEP_FIRST[length, :width]  # the bytes past the cell's end set to NUL
            cells.append(block.view(f"S{width}").reshape(-1))
        return cells, lines

    def split_csv(self, text: str) -> tuple[list[np.ndarray], np.ndarray]:
        """Cells of any rows through the csv module (quotes, spaces, CR line ends, non-ASCII)."""
        import csv

        n_fields = len(self.header)
        reader = csv.reader(io.StringIO(text, newline=""))
        rows, lines = [], []
        row_line = self.line
        try:
            for row in reader:
                line, row_line = row_line, self.line + reader.line_num
                cells = [cell.strip() for cell in row]
                if not any(cells):
                    continue
                if len(cells) != n_fields:
                    raise self.error(line, 1, f"expected {n_fields} fields as in the header, found {len(cells)}")
                rows.append(cells)
                lines.append(line)
        except csv.Error as exc:
            raise self.error(row_line, None, f"malformed CSV: {exc}") from None
        self.physical_lines = reader.line_num
        # object arrays: memory follows the text, whatever the length of one cell
        columns = [_objects(column) for column in zip(*rows)] if rows else [_objects(())] * n_fields
        return columns, np.array(lines, dtype=np.int64)

    # -- cells to values --------------------------------------------------------------------------
    def convert(self, cells: list[np.ndarray], lines: np.ndarray) -> None:
        times = self.parse_times(cells[0], lines)
        with np.errstate(over="ignore"):  # OBT near +-1e308: an infinite step still compares right
            steps = np.diff(times, prepend=self.last[0] if self.last else times[0] - np.inf)
        if steps.size and np.min(steps) <= 0:
            k = int(np.argmax(steps <= 0))
            before, before_line = (times[k - 1], int(lines[k - 1])) if k else self.last
            what = "duplicated" if steps[k] == 0 else "goes backwards"
            raise self.error(
                int(lines[k]), 1,
                f"time {what}: {row_time(times[k], self.base)} after {row_time(before, self.base)} at line {before_line}; "
                "TM time must be strictly increasing (sort the file and remove repeated rows)")
        self.last = (float(times[-1]), int(lines[-1]))
        self.times.append(times)
        self.lines.append(lines)
        for j, mnemonic in enumerate(self.header[1:]):
            definition = self.definitions[mnemonic]
            if mnemonic in self.numeric:
                values, present = self.parse_numbers(cells[j + 1], definition, lines, j + 2)
                self.numeric[mnemonic][0].append(values)
                self.numeric[mnemonic][1].append(present)
            else:
                self.text[mnemonic][0].append(self.parse_text(cells[j + 1], definition, lines, j + 2))

    def parse_times(self, cells: np.ndarray, lines: np.ndarray) -> np.ndarray:
        if self.base == UTC:
            times, done = utc_column(cells) if cells.dtype.kind == "S" else (np.empty(cells.size), np.zeros(cells.size, bool))
            rest = np.flatnonzero(~done)
            texts = [_text(cell) for cell in cells[rest]]
            try:
                times[rest] = list(map(parse_utc, texts))
            except TimeBaseError:  # the first bad date, with its line
                for cell, line in zip(texts, lines[rest]):
                    _parse_time(cell, UTC, self.name, int(line))
                raise
            return times
        try:
            times = cells if cells.dtype.kind == "f" else cells.astype(np.float64)
        except ValueError:
            for cell, line in zip(cells, lines):
                _parse_time(_text(cell), OBT, self.name, int(line))
            raise
        bad = ~np.isfinite(times)
        if bad.any():
            k = int(np.argmax(bad))
            raise self.error(int(lines[k]), 1, f"on-board time must be finite, found '{_text(cells[k])}'")
        return times

    def parse_numbers(self, cells: np.ndarray, definition: TmDefinition, lines: np.ndarray, col: int):
        if isinstance(cells, _Sparse):  # parsed by load_arrow, with empty cells
            return cells.values, cells.present
        if cells.dtype.kind == "f":  # parsed by load_dense or load_arrow: every cell held a number
            return cells, np.ones(cells.size, dtype=bool)
        empty = b"" if cells.dtype.kind == "S" else ""
        present = cells != empty
        values = np.full(cells.size, np.nan)
        numbers = present.copy()
        if definition.type == "boolean":
            lower = np.array([_text(c).lower() for c in cells], dtype=object)
            true, false = lower == "true", lower == "false"
            values[true], values[false] = 1.0, 0.0
            numbers &= ~(true | false)
        try:
            if numbers.all():  # the usual column, a number in every row: no gather, no scatter
                values = cells.astype(np.float64)
            else:
                values[numbers] = cells[numbers].astype(np.float64)
        except ValueError:
            for k in np.flatnonzero(numbers):
                try:
                    float(cells[k])
                except ValueError:
                    raise self.error(int(lines[k]), None,
                        f"{definition.mnemonic} (column {col}) is {definition.type}, found '{_text(cells[k])}'") from None
            raise
        return values, present

    def parse_text(self, cells: np.ndarray, definition: TmDefinition, lines: np.ndarray, col: int) -> np.ndarray:
        """Codes into the column's table of distinct strings (a TM enum has a handful of values)."""
        if isinstance(cells, _Coded):  # parsed by load_arrow: the chunk's words and codes into them
            used = np.flatnonzero(np.bincount(cells.codes, minlength=len(cells.words)))
            order = sorted(used.tolist(), key=cells.words.__getitem__)  # as np.unique orders them
            remap = np.zeros(len(cells.words), dtype=np.intp)
            remap[order] = np.arange(len(order))
            words, inverse = [cells.words[k] for k in order], remap[cells.codes]
        else:
            distinct, inverse = np.unique(cells, return_inverse=True)
            words = [_text(value) for value in distinct]
        table = self.text[definition.mnemonic][1]
        if definition.type == "enum" and definition.values:
            wrong = [i for i, word in enumerate(words) if word and word not in definition.values]
            if wrong:
                k = int(np.argmax(np.isin(inverse, wrong)))
                raise self.error(int(lines[k]), None,
                    f"{definition.mnemonic} (column {col}) must be one of {', '.join(definition.values)}, found '{words[inverse[k]]}'")
        codes = np.array([table.setdefault(word, len(table)) for word in words], dtype=np.int32)
        return codes[inverse.reshape(-1)]

    def finish(self, sha256: str) -> TmFile:
        if self.header is None:
            raise self.error(1, 1, "empty TM file: expected a header row 'obt,<mnemonic>,...' or 'utc,<mnemonic>,...'")
        if not self.times:
            raise self.error(2, 1, "the TM file has a header but no samples")
        times, lines = _concatenate(self.times), _concatenate(self.lines)
        columns = {}
        for mnemonic in self.header[1:]:
            if mnemonic in self.numeric:
                values, present = self.numeric.pop(mnemonic)
                columns[mnemonic] = Column(_concatenate(values), _concatenate(present))
            else:
                codes, table = self.text.pop(mnemonic)
                codes = _concatenate(codes)
                words = np.empty(len(table), dtype=object)
                words[:] = list(table)
                values = words[codes]
                empty = table.get("")  # the code of the empty cell, if the column has one
                present = codes != empty if empty is not None else np.ones(codes.size, dtype=bool)
                columns[mnemonic] = Column(values, present, codes, words)
        return self.dated(TmFile(self.name, sha256, self.base, times, lines, columns))

    def dated(self, tm_file: TmFile) -> TmFile:
        """Packet-structured TM (sample columns NAME[k]): each sample dated from TIME_DP (engine/datation.py)."""
        if not any("[" in m for m in self.header[1:]):
            return tm_file
        from .datation import date_packet_samples

        return date_packet_samples(tm_file, self.mission_tm)


@dataclass(frozen=True)
class _Coded:
    """An enum column of one chunk as codes into the chunk's distinct words (from load_arrow)."""

    codes: np.ndarray
    words: list[str]

    @property
    def size(self) -> int:
        return self.codes.size


@dataclass(frozen=True)
class _Sparse:
    """A numeric column of one chunk with empty cells (from load_arrow): NaN where not present."""

    values: np.ndarray
    present: np.ndarray

    @property
    def size(self) -> int:
        return self.values.size


_ARROW: list = []  # pyarrow and pyarrow.csv once imported, or None when it is not installed


def _pyarrow():
    if not _ARROW:
        try:
            import pyarrow
            import pyarrow.csv
        except ImportError:
            _ARROW.append(None)
        else:
            _ARROW.append((pyarrow, pyarrow.csv))
    return _ARROW[0]


def _arrow_reader(header: list[str], base: str, definitions: list[TmDefinition]) -> tuple | None:
    """pyarrow, pyarrow.csv, the alphabet of :meth:`_TmParser.load_arrow`, the column names it
    gives pyarrow and its parse and convert options; None without pyarrow."""
    modules = _pyarrow()
    if modules is None:
        return None
    pa, pcsv = modules
    names = [f"c{k}" for k in range(len(header))]
    types = {names[0]: pa.float64() if base == OBT else pa.string()}
    alphabet = set(b"0123456789,.+-eE\n") | set(b"naifNAIFtyTY")
    if base == UTC:
        alphabet |= set(b"T:Z")
    for name, definition in zip(names[1:], definitions):
        if definition.type == "enum":
            types[name] = pa.dictionary(pa.int32(), pa.string())
            alphabet |= set("".join(definition.values).encode())
        elif definition.type == "string":
            # words of letters, digits and _ (a TC identifier): any other byte sends the chunk to
            # the exact paths.  Letters in a number column are a conversion error for pyarrow
            # unless they spell nan/inf/infinity, which Python reads the same
            types[name] = pa.dictionary(pa.int32(), pa.string())
            alphabet |= set(b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_")
        else:
            types[name] = pa.float64()
    parse_options = pcsv.ParseOptions(delimiter=",", quote_char=False, double_quote=False, escape_char=False,
                                      newlines_in_values=False, ignore_empty_lines=False)
    # an empty cell is null (not sampled), never a NaN; text is never null; nothing else is null
    convert_options = pcsv.ConvertOptions(column_types=types, null_values=[""], true_values=[], false_values=[],
                                          strings_can_be_null=False, quoted_strings_can_be_null=False,
                                          check_utf8=False)
    return pa, pcsv, bytes(sorted(alphabet)), names, parse_options, convert_options


_UTC_DIGITS = np.array([0, 1, 2, 3, 5, 6, 8, 9, 11, 12, 14, 15, 17, 18])  # YYYY-MM-DDTHH:MM:SS
_UTC_MARKS = {4: b"-", 7: b"-", 10: b"T", 13: b":", 16: b":"}


def utc_column(cells: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """UTC dates ``YYYY-MM-DDTHH:MM:SS[.ffffff]Z`` of an ``S`` array, as :func:`parse_utc` gives them.

    :func:`parse_utc` is called once per run of rows in the same minute (``...THH:MM:00Z``) and
    the seconds of the minute are added in whole microseconds, so that the sum is exact before its
    one rounding, as in ``datetime.timestamp()``.  Returns ``(seconds, done)``: the cells of
    another form (other offsets, second 60, more than 6 decimals, a malformed date) are not done
    and are left to :func:`parse_utc` one by one.  A column of dates of one length (the usual
    export) takes :func:`_utc_one_length`, which reads the same values with fewer passes.
    """
    n = cells.size
    times = np.empty(n)
    if cells.dtype.itemsize < 20 or n == 0:
        return times, np.zeros(n, dtype=bool)
    uniform = _utc_one_length(cells)
    if uniform is not None:
        return uniform
    width = min(cells.dtype.itemsize, 28)  # 27 characters at most, and one NUL
    b = np.ascontiguousarray(cells).view(np.uint8).reshape(n, -1)[:, :width]
    length = np.count_nonzero(b, axis=1)  # no NUL inside a TM cell (refused on reading)
    digits = b - np.uint8(0x30)  # wraps above 9 for anything that is not a digit
    is_digit = digits <= 9
    ok = (length >= 20) & (length <= 27) & np.all(is_digit[:, _UTC_DIGITS], axis=1)
    for position, mark in _UTC_MARKS.items():
        ok &= b[:, position] == mark[0]
    ok &= b[np.arange(n), np.maximum(length - 1, 0)] == ord("Z")
    fraction_digits = length - 21  # after "SS."
    ok &= (length == 20) | ((b[:, 19] == ord(".")) & (fraction_digits >= 1))
    columns = np.arange(20, min(width, 26))
    in_fraction = columns[None, :] < (20 + fraction_digits)[:, None]
    ok &= np.all(~in_fraction | is_digit[:, columns], axis=1)
    seconds = digits[:, 17].astype(np.int64) * 10 + digits[:, 18]
    ok &= seconds < 60
    weights = 10 ** (5 - np.arange(columns.size, dtype=np.int64))
    micro = (np.where(in_fraction, digits[:, columns], 0).astype(np.int64) * weights).sum(axis=1)
    # rows of one minute follow each other in a TM file: one parse_utc per run of them
    new_minute = np.ones(n, dtype=bool)
    new_minute[1:] = np.any(b[1:, :17] != b[:-1, :17], axis=1)
    firsts = np.flatnonzero(new_minute)
    base = np.empty(firsts.size)
    for k, row in enumerate(firsts.tolist()):
        try:
            base[k] = parse_utc(bytes(b[row, :17]).decode("ascii") + "00Z")
        except (TimeBaseError, UnicodeDecodeError):
            base[k] = np.nan  # an invalid date: parse_utc says why, cell by cell
    start = base[np.cumsum(new_minute) - 1]
    ok &= np.isfinite(start) & (start == np.round(start))
    times[ok] = (start[ok] * 1e6 + (seconds[ok] * 1_000_000 + micro[ok])) / 1e6
    return times, ok


_ASCII_0 = np.uint64(0x3030303030303030)
_HIGH_NIBBLES = np.uint64(0xF0F0F0F0F0F0F0F0)
_PLUS_6 = np.uint64(0x0606060606060606)


def _utc_one_length(cells: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """:func:`utc_column` for the usual export, every date of one length (``...:SSZ`` or 1 to 6
    decimals), or None for any other column.

    The date and minute ``YYYY-MM-DDTHH:MM`` are checked and parsed once per minute; in each
    row only ``SS[.ffffff]`` is read, as the eight digits ``SSffffff`` (decimals padded with
    zeros: microseconds of the minute) of one 64-bit word, checked and converted with integer
    arithmetic on the word (SWAR) instead of byte by byte.
    """
    n, width = cells.size, cells.dtype.itemsize
    length = len(cells[0])
    if length not in (20, 22, 23, 24, 25, 26, 27):
        return None
    b = np.ascontiguousarray(cells).view(np.uint8).reshape(n, width)
    # no NUL inside a cell (refused on reading): byte length-1 set and byte length NUL in every
    # row means every cell has exactly that length
    if not np.all(b[:, length - 1] == ord("Z")) or (width > length and b[:, length].any()):
        return None
    decimals = max(length - 21, 0)
    if decimals and not np.all(b[:, 19] == ord(".")):
        return None
    digits = np.full((n, 8), 0x30, dtype=np.uint8)
    digits[:, :2 + decimals] = b[:, [17, 18, *range(20, 20 + decimals)]]
    word = digits.view("<u8").reshape(n)  # first character in the lowest byte
    ok = ((word & _HIGH_NIBBLES) == _ASCII_0) & (((word + _PLUS_6) & _HIGH_NIBBLES) == _ASCII_0)
    # eight decimal digits to their value in three multiply-shift steps (as in simdjson)
    value = word - _ASCII_0
    value = (value * np.uint64(10) + (value >> np.uint64(8))) & np.uint64(0x00FF00FF00FF00FF)
    value = (value * np.uint64(100) + (value >> np.uint64(16))) & np.uint64(0x0000FFFF0000FFFF)
    value = (value * np.uint64(10000) + (value >> np.uint64(32))) & np.uint64(0xFFFFFFFF)
    micro = value.astype(np.int64)  # microseconds of the minute
    ok &= micro < 60_000_000  # second 60 (a leap second) is left to parse_utc
    # rows of one minute follow each other: the 17 bytes YYYY-MM-DDTHH:MM compared as words
    head = np.ascontiguousarray(b[:, :16]).view("<u8")
    new_minute = np.ones(n, dtype=bool)
    new_minute[1:] = (head[1:, 0] != head[:-1, 0]) | (head[1:, 1] != head[:-1, 1]) | (b[1:, 16] != b[:-1, 16])
    firsts = np.flatnonzero(new_minute)
    prefix = b[firsts, :17]
    valid = np.all((prefix[:, _UTC_DIGITS[:12]] - np.uint8(0x30)) <= 9, axis=1)
    for position, mark in _UTC_MARKS.items():
        valid &= prefix[:, position] == mark[0]
    base = np.full(firsts.size, np.nan)
    for k in np.flatnonzero(valid).tolist():
        try:
            base[k] = parse_utc(bytes(prefix[k]).decode("ascii") + "00Z")
        except (TimeBaseError, UnicodeDecodeError):
            pass  # an invalid date: parse_utc says why, cell by cell
    start = base[np.cumsum(new_minute) - 1]
    ok &= np.isfinite(start) & (start == np.round(start))
    times = np.empty(n)
    times[ok] = (start[ok] * 1e6 + micro[ok]) / 1e6
    return times, ok


def _concatenate(chunks: list[np.ndarray]) -> np.ndarray:
    """One array from the chunks, which are released as they are copied (peak memory: one column)."""
    out = chunks[0] if len(chunks) == 1 else np.concatenate(chunks)
    chunks.clear()
    return out


def _objects(items) -> np.ndarray:
    out = np.empty(len(items), dtype=object)
    out[:] = list(items)
    return out


def _text(cell) -> str:
    return cell.decode("utf-8", errors="replace") if isinstance(cell, bytes) else str(cell)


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
