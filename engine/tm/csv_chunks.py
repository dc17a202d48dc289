"""How one chunk of whole TM CSV rows becomes a table of cells: the four paths of
fcp.tm.csv_reader (pyarrow.csv, numpy's C parser for dense rows, a numpy split of rows with empty
cells, the csv module for everything else), all giving the same table and the same messages.
:class:`ChunkPaths` is the part of the reader's state machine that holds them.
"""
from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np

from fcp.language.timebase import OBT, UTC
from fcp.language.tm_definitions import TmDefinition

_MAX_FAST_CELL = 64  # characters; a longer cell is cut out one by one (never in a real TM export)
# row k: k ones then zeros, the mask that keeps the first k bytes of a fixed-width cell
_KEEP_FIRST = np.tril(np.ones((_MAX_FAST_CELL + 1, _MAX_FAST_CELL), dtype=np.uint8), -1)


class ChunkPaths:
    """The chunk paths of :class:`fcp.tm.csv_reader._TmParser` (which holds the state they use)."""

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


def _objects(items) -> np.ndarray:
    out = np.empty(len(items), dtype=object)
    out[:] = list(items)
    return out
