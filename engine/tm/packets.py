"""TM as CCSDS space packets (CCSDS 133.0-B), read with ccsdspy against the mission's packet
layouts (procedures/<mission>/packets.yaml).

A file of ``.bin``, ``.dat``, ``.pkt``, ``.ccsds`` or ``.raw`` name is a packet file wherever a
TM CSV is accepted (``--tm``, ``--tm-live``, ``fcp replay --out``).  It becomes the same
:class:`~.telemetry.TmFile` as a CSV: one row per packet, dated by the packet time of its
secondary header (OBT, CUC coarse + fine), its fields as mnemonics of tm.yaml (engineering value
= raw * scale + offset, enum codes mapped to their words), and the eight samples of an 8 Hz
parameter dated each from TIME_DP.CURRENT_FINE_OBT (RO-MMT-TN-2180 §15, engine/tm/datation.py), not by
the header.  Where a CSV says ``line N``, a packet file says ``packet N (byte offset B)``
(N from 1, in file order).

Before anything is decoded, every primary header is walked (no partial output): a truncated
packet, a packet that is not version-0 TM, an APID with no layout or a length that is not its
layout's are errors naming the packet and its byte offset.  A sequence-count jump within an APID
is a TM gap, not an error: it is recorded (:attr:`~.telemetry.TmFile.sequence_gaps`, in the
report's TM provenance) and named in the message of any window that reaches across it.

Why ccsdspy: the field decoding (bit offsets, arrays, big-endian integers and IEEE floats) is
the library's, vectorised over the packets of one APID, rather than hand-written bit fiddling.
"""
from __future__ import annotations

import hashlib
import io
import logging
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fcp.errors import InvalidInput, Problem, TelemetryError
from fcp.tm.tm_file import MAX_TM_SIZE_ENV, Column, TmFile, max_tm_bytes, open_regular_file, row_time
from fcp.language.tm_definitions import TmDefinition
from fcp.tm.csv_reader import read_tm_csv
from fcp.language.packet_layouts import PRIMARY_HEADER_BYTES, Field, Layout, load_layouts
from fcp.language.timebase import OBT

#: file name endings read as CCSDS packet files (anything else is read as CSV)
PACKET_SUFFIXES = (".bin", ".dat", ".pkt", ".ccsds", ".raw")
_SEQUENCE_MODULO = 2 ** 14
_UNSEGMENTED = 0b11


def is_packet_file(path: str | Path) -> bool:
    return Path(path).suffix.lower() in PACKET_SUFFIXES


def read_tm_file(path: str | Path, mission, display: str | None = None, max_bytes: int | None = None) -> TmFile:
    """A TM file of any kind fcp reads: CCSDS packets (:data:`PACKET_SUFFIXES`) or CSV."""
    if is_packet_file(path):
        return read_packets(path, mission, display, max_bytes)
    return read_tm_csv(path, mission.tm, display, max_bytes)


def read_packets(path: str | Path, mission, display: str | None = None, max_bytes: int | None = None) -> TmFile:
    """Read and check a CCSDS packet file against the mission's layouts and TM database."""
    name = display or str(path)
    limit = max_tm_bytes() if max_bytes is None else int(max_bytes)
    with open_regular_file(path, name, "TM packet file", limit, f"--max-tm-size (or {MAX_TM_SIZE_ENV})") as handle:
        data = handle.read(limit + 1)
    if len(data) > limit:
        raise TelemetryError(Problem(name, None, None, f"the TM packet file grew beyond the {limit} bytes bound while read"))
    layouts = load_layouts(mission.folder, mission.tm)
    return decode_packets(data, layouts, mission.tm, name)


@dataclass(frozen=True)
class _Walk:
    offsets: np.ndarray  # byte offset of each packet
    apids: np.ndarray
    counts: np.ndarray
    gaps: tuple  # (packet, offset, apid, count before, count)


def walk_packets(data: bytes, layouts: dict[int, Layout], name: str, final: bool = True) -> tuple[_Walk, int]:
    """Check every primary header; the packets found and the bytes they take.  With
    ``final=False`` (a live file) an incomplete last packet is left for later, not an error."""
    offsets, apids, counts, gaps = [], [], [], []
    last_count: dict[int, int] = {}
    position, size, index = 0, len(data), 0
    while position < size:
        index += 1
        where = f"packet {index} (byte offset {position})"
        if size - position < PRIMARY_HEADER_BYTES:
            if not final:
                break
            raise TelemetryError(Problem(name, None, None,
                f"{where} is truncated: {size - position} byte(s) left, fewer than the 6 of a CCSDS primary header "
                "(the file was cut: export it again)"))
        word0, word1, length = struct.unpack_from(">HHH", data, position)
        version, kind, secondary, apid = word0 >> 13, (word0 >> 12) & 1, (word0 >> 11) & 1, word0 & 0x7FF
        flags, count = word1 >> 14, word1 & 0x3FFF
        total = PRIMARY_HEADER_BYTES + length + 1
        if version != 0:
            raise TelemetryError(Problem(name, None, None,
                f"{where}: CCSDS version {version}, expected 0: not a space packet, or the file is out of step "
                "(a previous packet's length is wrong)"))
        if kind != 0:
            raise TelemetryError(Problem(name, None, None, f"{where}: APID {apid} is a telecommand packet (type 1), not TM"))
        layout = layouts.get(apid)
        if layout is None:
            known = ", ".join(f"{a} ({lay.name})" for a, lay in sorted(layouts.items()))
            raise TelemetryError(Problem(name, None, None,
                f"{where}: APID {apid} has no layout in packets.yaml (known: {known}): wrong APID, or a packet "
                "the mission database does not describe yet"))
        if size - position < total:
            if not final:
                break
            raise TelemetryError(Problem(name, None, None,
                f"{where}, APID {apid} ({layout.name}) is truncated: its header says {total} bytes, the file ends "
                f"after {size - position} (the file was cut: export it again)"))
        if total != layout.packet_bytes:
            raise TelemetryError(Problem(name, None, None,
                f"{where}, APID {apid} ({layout.name}): bad length, the packet length field says {total} bytes, "
                f"the layout is {layout.packet_bytes} bytes"))
        if not secondary:
            raise TelemetryError(Problem(name, None, None,
                f"{where}, APID {apid} ({layout.name}): no secondary header (flag 0), so no packet time"))
        if flags != _UNSEGMENTED:
            raise TelemetryError(Problem(name, None, None,
                f"{where}, APID {apid} ({layout.name}): sequence flags {flags:02b}, a segment of a larger packet "
                "(only unsegmented packets, flags 11, are read)"))
        before = last_count.get(apid)
        if before is not None and count != (before + 1) % _SEQUENCE_MODULO:
            gaps.append((index, position, apid, before, count))
        last_count[apid] = count
        offsets.append(position)
        apids.append(apid)
        counts.append(count)
        position += total
    walk = _Walk(np.array(offsets, dtype=np.int64), np.array(apids, dtype=np.int64), np.array(counts, dtype=np.int64), tuple(gaps))
    return walk, position


def _ccsdspy():
    # ccsdspy logs an INFO line to stderr at import and logs its own warnings on decoding (its
    # sequence and APID checks): fcp has checked the headers itself, with messages that name the
    # packet and the byte offset, and an operator's terminal shows fcp's messages only
    logging.getLogger("ccsdspy").disabled = True
    import ccsdspy

    return ccsdspy


def _ccsdspy_field(ccsdspy, f: Field, name: str):
    kind = f.type  # ccsdspy's data types: uint, int, float, str
    if f.samples > 1:
        return ccsdspy.PacketArray(name=name, data_type=kind, bit_length=f.bits, array_shape=f.samples, array_order="C")
    return ccsdspy.PacketField(name=name, data_type=kind, bit_length=f.bits)


def decode_packets(data: bytes, layouts: dict[int, Layout], tm: dict[str, TmDefinition], name: str,
                   sha256: str | None = None, walk: _Walk | None = None) -> TmFile:
    """The TmFile of the packets in ``data`` (every packet checked first, see :func:`walk_packets`)."""
    if walk is None:
        walk, _ = walk_packets(data, layouts, name)
    n = walk.offsets.size
    if n == 0:
        raise TelemetryError(Problem(name, None, None, "the TM packet file holds no packet"))
    ccsdspy = _ccsdspy()
    buffer = np.frombuffer(data, dtype=np.uint8)
    times = np.empty(n)
    columns: dict[str, tuple[np.ndarray, np.ndarray, object]] = {}  # column -> values, present, enum words
    for apid in np.unique(walk.apids).tolist():
        layout = layouts[apid]
        rows = np.flatnonzero(walk.apids == apid)
        starts = walk.offsets[rows]
        packet_bytes = buffer[starts[:, None] + np.arange(layout.packet_bytes)[None, :]].reshape(-1)
        definition = ccsdspy.FixedLength([_ccsdspy_field(ccsdspy, f, f"h:{f.name}") for f in layout.header]
                                         + [_ccsdspy_field(ccsdspy, f, f.name) for f in layout.fields])
        decoded = definition.load(io.BytesIO(packet_bytes.tobytes()))
        coarse = next(f for f in layout.header if f.role == "obt_coarse")
        t = decoded[f"h:{coarse.name}"].astype(np.float64)
        fine = next((f for f in layout.header if f.role == "obt_fine"), None)
        if fine is not None:
            t = t + decoded[f"h:{fine.name}"].astype(np.float64) * 2.0 ** -fine.bits
        times[rows] = t
        for f in layout.fields:
            raw = np.asarray(decoded[f.name])
            names = [f.name] if f.samples == 1 else [f"{f.name}[{k}]" for k in range(1, f.samples + 1)]
            for j, column in enumerate(names):
                cells = raw if f.samples == 1 else raw[:, j]
                if column not in columns:
                    words = None
                    if f.values is not None or f.type == "str":
                        words = np.full(n, "", dtype=object)
                    columns[column] = (np.full(n, np.nan), np.zeros(n, dtype=bool), words)
                values, present, words = columns[column]
                present[rows] = True
                if f.type == "str":  # NUL-padded ASCII
                    for j, cell in enumerate(cells):
                        try:
                            words[rows[j]] = bytes(cell).rstrip(b"\x00").decode("ascii")
                        except UnicodeDecodeError:
                            k = int(rows[j])
                            raise TelemetryError(Problem(name, None, None,
                                f"packet {k + 1} (byte offset {int(walk.offsets[k])}), {layout.name}: {f.name} is not ASCII text")) from None
                elif f.values is not None:
                    mapped = np.array([f.values.get(int(c)) for c in cells], dtype=object)
                    bad = np.flatnonzero(mapped == None)  # noqa: E711 - elementwise
                    if bad.size:
                        k = int(rows[bad[0]])
                        raise TelemetryError(Problem(name, None, None,
                            f"packet {k + 1} (byte offset {int(walk.offsets[k])}), {layout.name}: {f.name} raw code "
                            f"{int(cells[bad[0]])} is not one of its codes in packets.yaml ({', '.join(map(str, sorted(f.values)))})"))
                    words[rows] = mapped
                else:
                    values[rows] = cells.astype(np.float64) * f.scale + f.offset
    for apid in np.unique(walk.apids).tolist():  # each APID's packets in time order
        rows = np.flatnonzero(walk.apids == apid)
        steps = np.diff(times[rows])
        if steps.size and np.min(steps) <= 0:
            j = int(np.argmax(steps <= 0))
            k, before = int(rows[j + 1]), int(rows[j])
            what = "duplicated" if steps[j] == 0 else "goes backwards"
            raise TelemetryError(Problem(name, None, None,
                f"packet {k + 1} (byte offset {int(walk.offsets[k])}), {layouts[apid].name}: packet time {what}: "
                f"{row_time(times[k], OBT)} after {row_time(times[before], OBT)} at packet {before + 1}; the packets of "
                "one APID must be in time order"))
    lines = np.arange(1, n + 1, dtype=np.int64)
    offsets = walk.offsets
    if n > 1 and np.min(np.diff(times)) <= 0:
        # packets of several APIDs interleaved out of time order, or at one date: one row per date
        # (their fields are disjoint), keeping the first packet's number and offset
        order = np.argsort(times, kind="stable")
        unique, first = np.unique(times[order], return_index=True)
        inverse = np.empty(n, dtype=np.int64)
        inverse[order] = np.cumsum(np.r_[True, np.diff(times[order]) > 0]) - 1
        merged = {}
        for column, (values, present, words) in columns.items():
            m_values = np.full(unique.size, np.nan) if words is None else None
            m_words = None if words is None else np.full(unique.size, "", dtype=object)
            m_present = np.zeros(unique.size, dtype=bool)
            at = inverse[present]
            m_present[at] = True
            if words is None:
                m_values[at] = values[present]
            else:
                m_words[at] = words[present]
            merged[column] = (m_values, m_present, m_words)
        columns = merged
        lines = lines[order][first]
        offsets = offsets[order][first]
        times = unique
    out: dict[str, Column] = {}
    for column, (values, present, words) in columns.items():
        if words is None:
            out[column] = Column(values, present)
        else:
            distinct, codes = np.unique(words.astype(str), return_inverse=True)
            table = np.empty(distinct.size, dtype=object)
            table[:] = distinct.tolist()
            out[column] = Column(table[codes], present, codes.astype(np.int32).reshape(-1), table)
    digest = sha256 if sha256 is not None else hashlib.sha256(data).hexdigest()
    tm_file = TmFile(name, digest, OBT, times, lines, out, record="packet", sequence_gaps=walk.gaps, offsets=offsets)
    from fcp.tm.datation import date_packet_samples

    return date_packet_samples(tm_file, tm)


class LivePackets:
    """A CCSDS packet file followed as it grows (``--tm-live FILE.bin``): each poll reads the
    bytes appended since the last one and returns the Telemetry of every complete packet so far
    (None before the first), with the checks of :func:`read_packets`; an incomplete last packet
    waits for the next poll.  A file that shrinks or is replaced is an error, and an error stays."""

    def __init__(self, path: str | Path, mission, display: str | None = None, max_bytes: int | None = None):
        self.path = Path(path)
        self.mission = mission
        self.name = display or str(path)
        self.limit = max_tm_bytes() if max_bytes is None else int(max_bytes)
        self._data = bytearray()
        self._identity = None
        self._telemetry = None
        self._packets = 0
        self._error: TelemetryError | None = None

    def poll(self):
        from fcp.tm.telemetry import Telemetry

        if self._error is not None:
            raise self._error
        try:
            if not self.path.exists():
                return None
            info = self.path.stat()
            if self._identity is None:
                self._identity = (info.st_dev, info.st_ino)
            elif (info.st_dev, info.st_ino) != self._identity:
                raise TelemetryError(Problem(self.name, None, None,
                    "the TM packet file was replaced by another file while being followed: a live TM file must only grow"))
            if info.st_size < len(self._data):
                raise TelemetryError(Problem(self.name, None, None,
                    f"the TM packet file was truncated while being followed: {info.st_size} bytes now, {len(self._data)} "
                    "read before; a live TM file must only grow"))
            if info.st_size > self.limit:
                raise TelemetryError(Problem(self.name, None, None, f"the TM packet file is larger than the {self.limit} bytes bound"))
            with open_regular_file(self.path, self.name, "TM packet file", self.limit, f"--max-tm-size (or {MAX_TM_SIZE_ENV})") as handle:
                handle.seek(len(self._data))
                self._data += handle.read(self.limit - len(self._data) + 1)
            layouts = load_layouts(self.mission.folder, self.mission.tm)
            data = bytes(self._data)
            walk, used = walk_packets(data, layouts, self.name, final=False)
            if walk.offsets.size and walk.offsets.size != self._packets:
                self._packets = int(walk.offsets.size)
                self._telemetry = Telemetry([decode_packets(data[:used], layouts, self.mission.tm, self.name, walk=walk)])
        except TelemetryError as exc:
            self._error = exc
            raise
        return self._telemetry


# -- writing packets (fcp replay --out FILE.bin) ------------------------------------------------------
def _raw(f: Field, value) -> int:
    """The raw bits of one field value (engineering value -> raw = (value - offset) / scale)."""
    mask = (1 << f.bits) - 1
    if f.type == "str":
        text = str(value).encode("ascii")
        if len(text) > f.bits // 8:
            raise ValueError(f"{f.name} = {value!r} is longer than its {f.bits // 8} bytes")
        return int.from_bytes(text.ljust(f.bits // 8, b"\x00"), "big")
    if f.values is not None:
        codes = {word: code for code, word in f.values.items()}
        if value not in codes:
            raise ValueError(f"{f.name} = {value!r} has no code in packets.yaml ({', '.join(codes)})")
        return int(codes[value])
    if f.type == "float":
        return int.from_bytes(struct.pack(">d" if f.bits == 64 else ">f", float(value)), "big")
    raw = int(round((float(value) - f.offset) / f.scale))
    low, high = (-(1 << (f.bits - 1)), (1 << (f.bits - 1)) - 1) if f.type == "int" else (0, mask)
    if not low <= raw <= high:
        raise ValueError(f"{f.name} = {value!r} is raw {raw}, outside the {f.bits}-bit {f.type} range {low}..{high}")
    return raw & mask


def encode_packet(layout: Layout, count: int, header_values: dict, values: dict) -> bytes:
    """One space packet of ``layout`` (CCSDS 133.0-B primary header, unsegmented TM with a
    secondary header): ``header_values`` by secondary-header field name (0 when absent),
    ``values`` by mnemonic (a list of ``samples`` values for a packed field)."""
    bits, word = 0, 0
    for f in layout.header:
        word = (word << f.bits) | _raw(f, header_values.get(f.name, 0))
        bits += f.bits
    for f in layout.fields:
        for value in (values[f.name] if f.samples > 1 else [values[f.name]]):
            word = (word << f.bits) | _raw(f, value)
            bits += f.bits
    body = word.to_bytes(bits // 8, "big")
    head = struct.pack(">HHH", (1 << 11) | layout.apid, (_UNSEGMENTED << 14) | (count % _SEQUENCE_MODULO), len(body) - 1)
    return head + body


def encode_tm_file(tm_file: TmFile, layouts: dict[int, Layout], tm: dict[str, TmDefinition]):
    """Packets of a TM file at 8 Hz (a dry run's simulated TM), as the AOCMS builds them (RO-MMT-TN-2180
    §15.1): 1 Hz cycle n starts at TIME_DP^n = t_first + n (on the 2^-16 s grid); a packed field
    takes the samples at TIME_DP + (k-1) * 0.125 s, any other field its last sample at or before
    TIME_DP + 0.875 s (the recopy at the end of the 8th cycle); the header is dated
    TIME_DP^(n+1).COARSE + 0.125 s (built in the 2nd 8 Hz cycle, as in the seed's table; no
    jitter).  A cycle lacking a sample is not sent (its sequence count is skipped: a TM gap).

    Returns (packets, their header times, notes) in time order."""
    from fcp.algorithms import datation

    notes = []
    carried = {f.name for lay in layouts.values() for f in lay.fields}
    left = sorted(m for m in tm_file.columns if m.split("[")[0] not in carried and tm_file.columns[m].present.any())
    if left:
        notes.append(f"not in any packet layout, not replayed: {', '.join(left)}")
    out: list[tuple[float, bytes]] = []
    t_first, t_last = float(tm_file.times[0]), float(tm_file.times[-1])
    eps = datation.PRECISION_LSB_S / 2
    for layout in layouts.values():
        missing = [f.name for f in layout.fields if f.name not in tm_file.columns and tm.get(f.name) is not None
                   and tm[f.name].datation is None]
        if missing:
            notes.append(f"{layout.name} (APID {layout.apid}) not replayed: the TM has no {', '.join(missing)}")
            continue
        coarse = next(f for f in layout.header if f.role == "obt_coarse")
        fine = next((f for f in layout.header if f.role == "obt_fine"), None)

        def header_values(t: float) -> dict:
            out = {coarse.name: int(np.floor(t))}
            if fine is not None:
                out[fine.name] = int(round((t - np.floor(t)) * 2**fine.bits))
            return out

        if layout.generation == "per_sample":  # one packet per row holding every field
            rows = np.flatnonzero(np.logical_and.reduce([tm_file.columns[f.name].present for f in layout.fields]))
            for count, row in enumerate(rows.tolist()):
                t = float(tm_file.times[row])
                values = {f.name: tm_file.columns[f.name].values[row] for f in layout.fields}
                out.append((t, encode_packet(layout, count, header_values(t), values)))
            continue
        roles = {d.datation: m for m, d in tm.items() if d.datation}
        count = 0
        n_cycles = int(np.floor(t_last - t_first - 7 * datation.CYCLE_S + eps)) + 1
        for n in range(max(n_cycles, 0)):
            count += 1
            time_dp = round((t_first + n) / datation.PRECISION_LSB_S) * datation.PRECISION_LSB_S
            values = {}
            complete = True
            for f in layout.fields:
                if f.name in (roles.get("time_dp_coarse"), roles.get("time_dp_precision")):
                    c, p = datation.split_fine_obt(time_dp)
                    values[f.name] = c if tm[f.name].datation == "time_dp_coarse" else p
                    continue
                column = tm_file.columns[f.name]
                times = tm_file.times
                if f.samples > 1:
                    wanted = datation.sample_times(time_dp, f.samples)[0]
                    at = np.searchsorted(times, wanted - eps)
                    ok = (at < times.size) & (np.abs(times[np.minimum(at, times.size - 1)] - wanted) <= eps)
                    if not ok.all() or not column.present[at].all():
                        complete = False
                        break
                    values[f.name] = column.values[at].tolist()
                else:
                    rows = np.flatnonzero(column.present[:np.searchsorted(times, time_dp + 7 * datation.CYCLE_S + eps, side="right")])
                    if rows.size == 0:
                        complete = False
                        break
                    values[f.name] = column.values[rows[-1]]
            if not complete:
                continue
            header = np.floor(time_dp + 1.0) + datation.CYCLE_S
            try:
                out.append((float(header), encode_packet(layout, count - 1, header_values(header), values)))
            except ValueError as exc:
                raise InvalidInput(Problem(tm_file.path, None, None, f"{layout.name} packet at OBT {header:.3f} s: {exc}")) from None
    out.sort(key=lambda item: item[0])  # stable: an event at a packet's date comes after it
    return [p for _, p in out], np.array([t for t, _ in out]), notes
