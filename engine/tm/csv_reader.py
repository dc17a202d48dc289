"""Reading TM CSV files into :class:`~fcp.tm.tm_file.TmFile` tables, checked against the mission
TM database.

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
from pathlib import Path

import numpy as np

from fcp.errors import Problem, TelemetryError
from fcp.language.tm_definitions import TmDefinition
from fcp.language.timebase import OBT, UTC, TimeBaseError, parse_utc

from fcp.tm.csv_chunks import ChunkPaths, _arrow_reader, _Coded, _Sparse
from fcp.tm.tm_file import Column, MAX_TM_SIZE_ENV, NUMERIC_TYPES, TmFile, _suggest, _too_large, max_tm_bytes, open_regular_file, row_time
from fcp.tm.utc_dates import utc_column


_CHUNK_BYTES = 4 * 2**20  # read and parse this much at a time: memory stays bounded by the columns


# chunks of this size or more are offered to pyarrow.csv (load_arrow) when it is installed; smaller
# ones (a short file, the end of a long one) are read as fast by numpy, without importing pyarrow
_ARROW_MIN_BYTES = 2**20




# Bytes a chunk may hold to take the vectorised path: printable ASCII except space and the quote,
# and the line feed.  Anything else (quotes, spaces, tabs, lone CR, non-ASCII) goes through the
# csv module, which gives the same result for those chunks, only slower.
_FAST_BYTES = bytes(range(0x21, 0x7F)).replace(b'"', b"") + b"\n"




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


class _TmParser(ChunkPaths):
    """The state of one TM file being read: the header, then chunks of whole rows."""

    def __init__(self, definitions: dict[str, TmDefinition], name: str):
        from fcp.tm.datation import expand_definitions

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
        from fcp.tm.datation import check_header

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
        """Packet-structured TM (sample columns NAME[k]): each sample dated from TIME_DP (engine/tm/datation.py)."""
        if not any("[" in m for m in self.header[1:]):
            return tm_file
        from fcp.tm.datation import date_packet_samples

        return date_packet_samples(tm_file, self.mission_tm)












def _concatenate(chunks: list[np.ndarray]) -> np.ndarray:
    """One array from the chunks, which are released as they are copied (peak memory: one column)."""
    out = chunks[0] if len(chunks) == 1 else np.concatenate(chunks)
    chunks.clear()
    return out




def _text(cell) -> str:
    return cell.decode("utf-8", errors="replace") if isinstance(cell, bytes) else str(cell)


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
