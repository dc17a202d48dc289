"""TM fine datation applied to a TM file (RO-MMT-TN-2180 §15; the arithmetic is fcp.algorithms.datation).

Packet-structured TM carries, per packet (one row of a CSV, one packet of a CCSDS file), the
packet header time (the row's ``obt``), TIME_DP.CURRENT_FINE_OBT as its two TM parts (the
mnemonics declared ``datation: time_dp_coarse`` / ``time_dp_precision`` in tm.yaml, NAWD0500 and
NAWD0501 for Rosetta) and, for a parameter declared ``samples_per_packet: 8``, its eight 8 Hz
samples as the columns ``NAME[1]`` .. ``NAME[8]``.  Sample k was acquired at
``TIME_DP + (k-1) * 0.125 s``, up to 2.05 s before the header date: :func:`date_packet_samples`
turns such a file into the one fcp reads everywhere else, where ``NAME`` is one column sampled at
those acquisition dates, and every other column stays dated by its packet header.  Nothing is
resampled: the rows of the result are the union of the header dates and the sample dates, and
each mnemonic is present only at its own dates.  Every row keeps the line (or packet) of the
packet it came from, so that messages still name it.
"""
from __future__ import annotations

import re

import numpy as np

from fcp.algorithms import datation

from fcp.errors import Problem, TelemetryError
from fcp.tm.tm_file import Column, TmFile, row_time
from fcp.language.tm_definitions import TmDefinition
from fcp.language.timebase import OBT

_SAMPLE = re.compile(r"^(?P<name>[A-Za-z0-9_]+)\[(?P<k>[1-9])\]$")


def sample_column(name: str, k: int) -> str:
    """The column of sample ``k`` (1-based) of a packed parameter: ``NAME[k]``."""
    return f"{name}[{k}]"


def expand_definitions(definitions: dict[str, TmDefinition]) -> dict[str, TmDefinition]:
    """The definitions with the sample columns ``NAME[1..n]`` of every parameter with n samples
    per packet (a TM file may carry those instead of ``NAME``); the same dict when there is none."""
    packed = [d for d in definitions.values() if d.samples_per_packet > 1]
    if not packed:
        return definitions
    out = dict(definitions)
    for d in packed:
        for k in range(1, d.samples_per_packet + 1):
            name = sample_column(d.mnemonic, k)
            out[name] = TmDefinition(name, f"{d.description} (sample {k} of the packet)", d.unit, d.type, d.rate_hz,
                                     d.values, d.representative)
    return out


def packed_columns(header) -> dict[str, dict[int, str]]:
    """name -> {k: column} for the sample columns of a header."""
    groups: dict[str, dict[int, str]] = {}
    for column in header:
        match = _SAMPLE.match(column)
        if match:
            groups.setdefault(match["name"], {})[int(match["k"])] = column
    return groups


def check_header(header: list[str], definitions: dict[str, TmDefinition], base: str, name: str,
                 position=lambda column: (1, None)) -> None:
    """The header of packet-structured TM: every sample column of a parameter, the TIME_DP
    parts, OBT dating, not the parameter itself besides its samples. ``position(column)`` gives
    the (line, col) a problem is reported at (the header line of a CSV)."""
    groups = packed_columns(header)
    if not groups:
        return
    problems = []
    first = next(iter(groups.values()))
    where = position(next(iter(first.values())))
    if base != OBT:
        problems.append(Problem(name, where[0], 1,
            f"sample columns ({', '.join(sorted(groups))}) are dated from TIME_DP.CURRENT_FINE_OBT, an on-board time: "
            "the first column must be 'obt' (the packet header time), not 'utc'"))
    for mnemonic, samples in groups.items():
        n = definitions[mnemonic].samples_per_packet
        missing = [sample_column(mnemonic, k) for k in range(1, n + 1) if k not in samples]
        if missing:
            problems.append(Problem(name, *position(next(iter(samples.values()))),
                f"{mnemonic} has {n} samples per packet: the columns {', '.join(missing)} are missing "
                f"(give {sample_column(mnemonic, 1)} .. {sample_column(mnemonic, n)})"))
        if mnemonic in header:
            problems.append(Problem(name, *position(mnemonic),
                f"{mnemonic} is given both as a column and as its samples {sample_column(mnemonic, 1)} .. "
                f"{sample_column(mnemonic, n)}: keep one of them"))
    for role, label in (("time_dp_coarse", "COARSE_OBT"), ("time_dp_precision", "PRECISION")):
        mnemonic = next((m for m, d in definitions.items() if d.datation == role), None)
        if mnemonic not in header:
            problems.append(Problem(name, *where,
                f"sample columns ({', '.join(sorted(groups))}) are dated from TIME_DP.CURRENT_FINE_OBT: the column "
                f"{mnemonic} (TIME_DP.CURRENT_FINE_OBT.{label}) is missing (seed 000 §15.1)"))
    if problems:
        raise TelemetryError(problems)


def date_packet_samples(tm_file: TmFile, definitions: dict[str, TmDefinition]) -> TmFile:
    """The TM file with each packed parameter ``NAME`` dated per sample (see the module docstring).

    Errors name the packet's line (``packet N (byte offset B)`` in a CCSDS file): a packet with
    samples but no TIME_DP, a TIME_DP part out of its range, samples whose dates do not increase
    from packet to packet.
    """
    groups = packed_columns(tm_file.columns)
    if not groups:
        return tm_file

    def fail(row: int, message: str) -> TelemetryError:
        return TelemetryError(tm_file.problem(row, message))

    check_header(["obt", *tm_file.columns], definitions, tm_file.base, tm_file.path, lambda column: (None, None))
    roles = {d.datation: m for m, d in definitions.items() if d.datation}
    coarse_name, precision_name = roles["time_dp_coarse"], roles["time_dp_precision"]
    coarse, precision = tm_file.columns[coarse_name], tm_file.columns[precision_name]
    rows_with_samples = np.zeros(tm_file.times.size, dtype=bool)
    for samples in groups.values():
        for column in samples.values():
            rows_with_samples |= tm_file.columns[column].present
    rows = np.flatnonzero(rows_with_samples)
    for part, column in ((coarse_name, coarse), (precision_name, precision)):
        lacking = rows[~column.present[rows]]
        if lacking.size:
            row = int(lacking[0])
            raise fail(row, f"the packet at {row_time(tm_file.times[row], tm_file.base)} has samples of "
                            f"{', '.join(sorted(groups))} but no {part}: its samples cannot be dated (seed 000 §15)")
    c, p = coarse.values[rows], precision.values[rows]
    for part, values, high in ((coarse_name, c, 2.0**32 - 1), (precision_name, p, datation.PRECISION_MAX_COUNTS)):
        bad = np.flatnonzero(~((values >= 0) & (values <= high) & (values == np.round(values))))
        if bad.size:
            row = int(rows[bad[0]])
            unit = "whole seconds" if part == coarse_name else "counts of 2^-16 s"
            raise fail(row, f"{part} at {row_time(tm_file.times[row], tm_file.base)} is "
                            f"{float(tm_file.columns[part].values[row]):.17g}: expected {unit}, 0..{int(high)}")
    time_dp = datation.fine_obt(c, p)
    # the columns dated by the packet header (TIME_DP itself among them), then each packed parameter
    header_columns = {m: col for m, col in tm_file.columns.items() if not any(m in s.values() for s in groups.values())}
    sources_t = [tm_file.times]
    sources_line = [tm_file.lines]
    packed: dict[str, tuple[np.ndarray, np.ndarray]] = {}  # name -> sample times, values
    for name, samples in groups.items():
        n = definitions[name].samples_per_packet
        times = datation.sample_times(time_dp, n)  # (packets, n)
        values = np.column_stack([tm_file.columns[samples[k]].values[rows] for k in range(1, n + 1)])
        present = np.column_stack([tm_file.columns[samples[k]].present[rows] for k in range(1, n + 1)])
        flat_t, flat_present = times.ravel(), present.ravel()
        kept = np.flatnonzero(flat_present)
        steps = np.diff(flat_t[kept])
        if steps.size and np.min(steps) <= 0:
            j = int(np.argmax(steps <= 0))
            after, before = kept[j + 1] // n, kept[j] // n
            row, row_before = int(rows[after]), int(rows[before])
            before_where = f"packet {int(tm_file.lines[row_before])}" if tm_file.record == "packet" else f"line {int(tm_file.lines[row_before])}"
            raise fail(row, f"{name}: the samples of the packet at {row_time(tm_file.times[row], tm_file.base)} "
                            f"(TIME_DP {time_dp[after]:.6f} s) are not after those of {before_where} "
                            f"(TIME_DP {time_dp[before]:.6f} s): TIME_DP.CURRENT_FINE_OBT must advance by about 1 s per packet")
        packed[name] = (flat_t[kept], values.ravel()[kept])
        sources_t.append(flat_t[kept])
        sources_line.append(tm_file.lines[np.repeat(rows, n)[kept]])
    all_t = np.concatenate(sources_t)
    all_lines = np.concatenate(sources_line)
    times, inverse = np.unique(all_t, return_inverse=True)
    inverse = inverse.reshape(-1)
    # a row merged from several sources at one date keeps the smallest line (lines increase with
    # the packets, so its packet's byte offset goes with it)
    lines = np.full(times.size, np.iinfo(np.int64).max, dtype=np.int64)
    np.minimum.at(lines, inverse, all_lines)
    offsets = None
    if tm_file.offsets is not None:
        by_line = np.argsort(tm_file.lines, kind="stable")
        offsets = np.asarray(tm_file.offsets)[by_line][np.searchsorted(tm_file.lines[by_line], lines)]
    offset = tm_file.times.size
    at_header = inverse[:offset]
    columns: dict[str, Column] = {}
    for mnemonic, column in header_columns.items():
        columns[mnemonic] = _spread(column, at_header, times.size)
    for name, (t, values) in packed.items():
        at = inverse[offset:offset + t.size]
        offset += t.size
        full = np.full(times.size, np.nan)
        full[at] = values
        present = np.zeros(times.size, dtype=bool)
        present[at] = True
        columns[name] = Column(full, present)
    info = {"packets": int(rows.size), "time_dp": [coarse_name, precision_name],
            "dated_per_sample": sorted(groups), "seed": "000 §15"}
    return TmFile(tm_file.path, tm_file.sha256, tm_file.base, times, lines, columns, datation=info,
                  record=tm_file.record, sequence_gaps=tm_file.sequence_gaps, offsets=offsets)


def _spread(column: Column, at: np.ndarray, size: int) -> Column:
    """A column of the packet rows moved to rows ``at`` of a table of ``size`` rows (not present elsewhere)."""
    present = np.zeros(size, dtype=bool)
    present[at] = column.present
    if column.codes is None:
        values = np.full(size, np.nan) if column.values.dtype.kind == "f" else np.full(size, "", dtype=object)
        values[at] = column.values
        return Column(values, present)
    words = list(column.words)
    if "" not in words:
        words.append("")
    empty = words.index("")
    codes = np.full(size, empty, dtype=np.int32)
    codes[at] = column.codes
    table = np.empty(len(words), dtype=object)
    table[:] = words
    return Column(table[codes], present, codes, table)
