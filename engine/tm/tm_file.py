"""A TM file as a table: its columns (values and where each was sampled), its rows' times and
lines, one sample and one window with where they came from; and the bounds on the size of what
is read (--max-tm-size, FCP_MAX_TM_SIZE).
"""
from __future__ import annotations

import os
import re
import stat
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fcp.errors import Problem, TelemetryError
from fcp.language.timebase import TimePoint



NUMERIC_TYPES = ("float", "integer", "boolean")


_TIME_EPS = 1e-6  # s: tolerance on dates read from text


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
    """packet-structured TM: what engine/tm/datation.py dated per sample (RO-MMT-TN-2180 §15)"""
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


def row_time(seconds: float, base: str) -> str:
    return str(TimePoint(float(seconds), base))


def _suggest(word: str, choices) -> str:
    import difflib

    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""
