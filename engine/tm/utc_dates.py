"""UTC date columns of TM files: ISO 8601 cells of one length converted once per minute.
"""
from __future__ import annotations

import numpy as np

from fcp.language.timebase import TimeBaseError, parse_utc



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
