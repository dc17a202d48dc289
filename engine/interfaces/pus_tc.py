"""PUS telecommand packets of a TC stack (ECSS-E-ST-70-41C, PUS-C), built and read with spacepackets.

One packet per stack command, in stack order:

- CCSDS primary header: TC, secondary header present, unsegmented, the command's APID (tc.yaml
  ``apid``, carried in the stack), the source sequence count (``seq_start`` + k, modulo 2**14,
  counted per APID);
- PUS-C TC secondary header: version 2, acknowledgement flags, service type and message subtype
  (tc.yaml ``service``), the source ID;
- application data: the parameters in tc.yaml order, each as the big-endian word of its declared
  encoding (``encoding``: MIL-STD-1750A 32-bit words for the Rosetta AOCMS, RO-MMT-TN-2180 §5.2.4.9,
  IEEE 754 single for Galileo, unsigned/two's complement integers, 8-bit booleans and enums);
  the words are the stack's own (encoded by engine/language/tc_encoding.py when the stack was computed)
  and are checked against a fresh encoding of the engineering value before being packed;
- the packet error control: CRC-16/CCITT-FALSE over the whole packet (spacepackets).

Arrays are sent row-major. Parameters with a free first dimension (``shape: [null, ...]``, one row
per segment) form a PUS repeated group: the repeat counter N, then N repetitions of one row of
each of them in tc.yaml order — the layout of RO-MMT-TN-2180 §5.2.3 ("nb_segments; and for each
segment: tc_date, segment_start_time, ..."). The counter is the parameter declared
``repeat_counter: true`` (its value must equal the number of rows); a command that declares none
gets an unsigned 16-bit N right before the group.

Acknowledgement flags (ECSS-E-ST-70-41C §7.4.3.1; bit 3, the least significant, is acceptance):
acceptance (0b0001) is always requested, start (0b0010), progress (0b0100) and completion
(0b1000) when the TC declares a verifier of that stage (tc.yaml ``verifiers``). The stage
``execution`` of fcp is a TM effect, not a PUS report: it sets no flag.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass, field

from fcp.errors import InvalidInput, Problem
from fcp.language.mission import Mission, TcCommand, TcParameter
from fcp.language.tc_encoding import EncodingError, encode

#: struct format of each encoding's word (big-endian, as PUS sends them)
WORD_FORMAT = {"mil1750a32": ">I", "ieee754_32": ">I", "ieee754_64": ">Q", "uint8": ">B", "uint16": ">H", "uint32": ">I",
               "int16": ">H", "int32": ">I", "bool8": ">B", "enum8": ">B"}
IMPLICIT_COUNTER_FORMAT = ">H"
ACK_FLAGS = {"acceptance": 0b0001, "start": 0b0010, "progress": 0b0100, "completion": 0b1000}
SEQUENCE_COUNT_MODULO = 1 << 14
MAX_PACKET_BYTES = 6 + 65536  # CCSDS primary header + the largest packet data field


@dataclass(frozen=True)
class Layout:
    """How a command's parameters follow each other in its application data."""

    before: tuple[TcParameter, ...]
    group: tuple[TcParameter, ...]
    after: tuple[TcParameter, ...]
    counter: TcParameter | None  # the declared repeat counter (among ``before``), None: implicit N


def layout(command: TcCommand, where: str) -> Layout:
    """The parameter layout of ``command``; a layout that PUS cannot carry is a clear message."""
    free = [i for i, p in enumerate(command.parameters) if p.shape and p.shape[0] is None]
    params = command.parameters
    if free and free != list(range(free[0], free[-1] + 1)):
        raise InvalidInput(Problem(where, None, None, f"TC {command.id} {command.name}: its parameters of free first "
                                   "dimension (one row per segment) are not consecutive in tc.yaml, so they cannot form "
                                   "one PUS repeated group: put them one after the other"))
    counters = [p for p in params if p.repeat_counter]
    if len(counters) > 1 or (counters and not free):
        raise InvalidInput(Problem(where, None, None, f"TC {command.id} {command.name}: "
                                   + ("more than one parameter is declared repeat_counter" if len(counters) > 1 else
                                      f"'{counters[0].name}' is declared repeat_counter but no parameter has a free first dimension")))
    if counters and params.index(counters[0]) > (free[0] if free else 0):
        raise InvalidInput(Problem(where, None, None, f"TC {command.id} {command.name}: the repeat counter "
                                   f"'{counters[0].name}' must come before the parameters it counts"))
    if not free:
        return Layout(params, (), (), None)
    return Layout(params[:free[0]], params[free[0]:free[-1] + 1], params[free[-1] + 1:], counters[0] if counters else None)


def ack_flags(verifier_stages) -> int:
    """The acknowledgement flags requested for a TC whose verifiers have these stages."""
    flags = ACK_FLAGS["acceptance"]
    for stage in verifier_stages:
        flags |= ACK_FLAGS.get(stage, 0)
    return flags


@dataclass
class Packet:
    """One PUS TC packet of the stack, with what it was made from."""

    order: int
    tc_id: str
    command: str
    apid: int
    seq_count: int
    service: int
    subtype: int
    ack_flags: int
    source_id: int
    data: bytes
    crc: int = 0


def _flat(value) -> list:
    if isinstance(value, list):
        return [x for v in value for x in _flat(v)]
    return [value]


def _words(entry: dict, p: TcParameter, where: str) -> list[int]:
    """The stack's encoded words of one parameter, checked against a fresh encoding of its value."""
    if p.encoding is None:
        raise InvalidInput(Problem(where, None, None, f"parameter '{p.name}' has no encoding in the TC database (tc.yaml), "
                                   "so no PUS packet can carry it: declare its encoding (e.g. encoding: mil1750a32)"))
    if entry.get("encoding") != p.encoding:
        raise InvalidInput(Problem(where, None, None, f"parameter '{p.name}' was encoded as {entry.get('encoding')} when the "
                                   f"stack was computed, and the TC database now says {p.encoding}: the database changed "
                                   "since the run; run the procedure again"))
    # the words from their hex form, which every encoding has (a 64-bit word has no JSON number)
    raws, values = [int(h, 16) for h in _flat(entry["hex"])], _flat(entry["value"])
    for raw, value in zip(raws, values):
        try:
            again = int(encode(int(value) if p.type == "integer" else value, p.encoding, p.values)["hex"], 16)
        except (EncodingError, ValueError) as exc:
            raise InvalidInput(Problem(where, None, None, f"parameter '{p.name}' value {value!r} cannot be encoded as "
                                       f"{p.encoding}: {exc}")) from None
        if again != raw:
            raise InvalidInput(Problem(where, None, None, f"parameter '{p.name}': the stack's word {raw:#x} for {value!r} "
                                       f"is not its {p.encoding} encoding ({again:#x}): the stack was altered or the "
                                       "encoding changed"))
    return raws


def _pack_words(fmt: str, words: list[int]) -> bytes:
    return b"".join(struct.pack(fmt, w) for w in words)


def application_data(entry: dict, command: TcCommand, where: str) -> bytes:
    """The application data of one stack command (see the module docstring for the layout)."""
    by_name = {p["name"]: p for p in entry["parameters"]}
    missing = [p.name for p in command.parameters if p.name not in by_name]
    extra = [n for n in by_name if n not in {p.name for p in command.parameters}]
    if missing or extra:
        raise InvalidInput(Problem(where, None, None, "the stack's parameters differ from the TC database's "
                                   f"(missing {missing or 'none'}, unknown {extra or 'none'}): the database changed since "
                                   "the run; run the procedure again"))
    lay = layout(command, where)
    out = bytearray()
    for p in lay.before:
        out += _pack_words(WORD_FORMAT.get(p.encoding, ">I"), _words(by_name[p.name], p, where))
    if lay.group:
        rows = {p.name: by_name[p.name]["hex"] for p in lay.group}
        words = {p.name: _words(by_name[p.name], p, where) for p in lay.group}
        counts = {name: len(r) for name, r in rows.items()}
        if len(set(counts.values())) != 1:
            raise InvalidInput(Problem(where, None, None, f"the rows of the repeated group differ in number ({counts}): "
                                       "every parameter of free first dimension needs one row per segment"))
        n = next(iter(counts.values()))
        if lay.counter is not None:
            declared = by_name[lay.counter.name]["value"]
            if declared != n:
                raise InvalidInput(Problem(where, None, None, f"repeat counter '{lay.counter.name}' = {declared} but the "
                                           f"group has {n} rows"))
        else:
            out += struct.pack(IMPLICIT_COUNTER_FORMAT, n)
        for k in range(n):
            for p in lay.group:
                per_row = len(words[p.name]) // n
                out += _pack_words(WORD_FORMAT[p.encoding], words[p.name][k * per_row:(k + 1) * per_row])
    for p in lay.after:
        out += _pack_words(WORD_FORMAT.get(p.encoding, ">I"), _words(by_name[p.name], p, where))
    return bytes(out)


def stack_packets(stack: dict, mission: Mission, verifier_stages: dict[int, list[str]] | None = None,
                  seq_start: int = 0, source_id: int = 0) -> list[Packet]:
    """The PUS TC packets of ``stack`` (tc_stack.json), in stack order.

    ``verifier_stages``: stack order -> the stages of the TC's verifiers as run (report.json),
    which set the acknowledgement flags; ``seq_start``: the first source sequence count of each
    APID; ``source_id``: the PUS source ID of the ground station (16 bits).
    """
    from spacepackets.ecss.tc import PusTc

    if not 0 <= seq_start < SEQUENCE_COUNT_MODULO:
        raise InvalidInput(Problem("--seq-start", None, None, f"{seq_start} is not a 14-bit sequence count (0 to 16383)"))
    if not 0 <= source_id <= 0xFFFF:
        raise InvalidInput(Problem("--source-id", None, None, f"{source_id} is not a 16-bit PUS source ID (0 to 65535)"))
    counts: dict[int, int] = {}
    packets = []
    for entry in stack["commands"]:
        where = f"TC {entry['order']} {entry['id']} {entry['command']}"
        command = mission.commands.get(entry["command"])
        if command is None or command.id != entry["id"]:
            raise InvalidInput(Problem(where, None, None, f"not in the TC database of {mission.name} (tc.yaml) as "
                                       f"{entry['id']}: the database changed since the run; run the procedure again"))
        service = entry.get("service")
        apid = entry.get("apid", command.apid)
        if service is None or apid is None:
            raise InvalidInput(Problem(where, None, None, "the stack carries no PUS "
                                       + ("service and subtype" if service is None else "APID")
                                       + f" for this TC: give it in {mission.folder / 'tc.yaml'} (service: [type, subtype], "
                                       "apid:) and run the procedure again"))
        if apid != command.apid or (service["type"], service["subtype"]) != command.service:
            now = f"TC({command.service[0]},{command.service[1]})" if command.service else "no service"
            raise InvalidInput(Problem(where, None, None, f"the stack routes it to APID {apid} TC({service['type']},"
                                       f"{service['subtype']}), the TC database now to APID {command.apid} {now}: "
                                       "the database changed since the run; run the procedure again"))
        data = application_data(entry, command, where)
        seq = (seq_start + counts.get(apid, 0)) % SEQUENCE_COUNT_MODULO
        counts[apid] = counts.get(apid, 0) + 1
        flags = ack_flags((verifier_stages or {}).get(entry["order"], []))
        tc = PusTc(service=service["type"], message_subtype=service["subtype"], apid=apid, seq_count=seq,
                   app_data=data, source_id=source_id, ack_flags=flags)
        raw = bytes(tc.pack())
        if len(raw) > MAX_PACKET_BYTES:
            raise InvalidInput(Problem(where, None, None, f"its packet would be {len(raw):,} bytes, beyond the "
                                       f"{MAX_PACKET_BYTES:,} bytes of a CCSDS space packet: split the command (fewer segments)"))
        packets.append(Packet(entry["order"], entry["id"], entry["command"], apid, seq, service["type"], service["subtype"],
                              flags, source_id, raw, int.from_bytes(raw[-2:], "big")))
    return packets


# -- reading packets back ---------------------------------------------------------------------------
@dataclass
class DecodedTc:
    """One packet read back: its header fields and the engineering value of every parameter."""

    index: int
    offset: int
    apid: int
    seq_count: int
    service: int
    subtype: int
    ack_flags: int
    source_id: int
    command: TcCommand
    values: dict = field(default_factory=dict)
    raw: dict = field(default_factory=dict)


def _decode_word(word: int, p: TcParameter):
    from fcp.algorithms.mil1750a import decode1750

    if p.encoding == "mil1750a32":
        return decode1750(word)
    if p.encoding == "ieee754_32":
        return struct.unpack(">f", struct.pack(">I", word))[0]
    if p.encoding == "ieee754_64":
        return struct.unpack(">d", struct.pack(">Q", word))[0]
    if p.encoding == "bool8":
        return word != 0
    if p.encoding == "enum8":
        labels = {code: label for label, code in (p.values or {}).items()}
        if word not in labels:
            raise ValueError(f"code {word} of '{p.name}' is none of {sorted(labels)}")
        return labels[word]
    bits = struct.calcsize(WORD_FORMAT[p.encoding]) * 8
    if p.encoding.startswith("int") and word >= 1 << (bits - 1):
        return word - (1 << bits)
    return word


class _Reader:
    def __init__(self, data: bytes, where: str):
        self.data, self.at, self.where = data, 0, where

    def take(self, fmt: str, what: str) -> int:
        size = struct.calcsize(fmt)
        if self.at + size > len(self.data):
            raise InvalidInput(Problem(self.where, None, None, f"application data ends at byte {len(self.data)} before "
                                       f"{what} (needs {size} more bytes at byte {self.at})"))
        (value,) = struct.unpack_from(fmt, self.data, self.at)
        self.at += size
        return value


def _read_parameter(reader: _Reader, p: TcParameter, shape: tuple):
    if p.encoding not in WORD_FORMAT:
        raise ValueError(f"parameter '{p.name}' has no encoding in the TC database (tc.yaml): its words cannot be read")
    count = 1
    for d in shape:
        count *= d
    words = [reader.take(WORD_FORMAT[p.encoding], f"'{p.name}'") for _ in range(count)]
    values = [_decode_word(w, p) for w in words]

    def nest(items, dims):
        if not dims:
            return items[0]
        step = len(items) // dims[0]
        return [nest(items[k * step:(k + 1) * step], dims[1:]) for k in range(dims[0])]

    return nest(values, list(shape)), nest(words, list(shape))


def decode_packets(data: bytes, mission: Mission, source: str = "packets") -> list[DecodedTc]:
    """Read PUS TC packets back (CRC checked) into the engineering values of their parameters,
    the command found by APID, service and subtype in ``mission``'s TC database."""
    from spacepackets import BytesTooShortError
    from spacepackets.ecss.tc import InvalidTcCrc16Error, PusTc

    routes = {(c.apid, c.service[0], c.service[1]): c for c in mission.commands.values() if c.service and c.apid is not None}
    decoded, offset, index = [], 0, 0
    while offset < len(data):
        index += 1
        where = f"{source}: packet {index} at byte {offset}"
        try:
            tc = PusTc.unpack(data[offset:])
        except BytesTooShortError:
            raise InvalidInput(Problem(where, None, None, f"truncated: the file ends ({len(data) - offset} bytes left) "
                                       "before the packet its header announces")) from None
        except InvalidTcCrc16Error:
            raise InvalidInput(Problem(where, None, None, "CRC error: the packet error control does not match its content "
                                       "(the packet was altered)")) from None
        except ValueError as exc:
            raise InvalidInput(Problem(where, None, None, f"not a PUS-C telecommand ({exc})")) from None
        command = routes.get((tc.apid, tc.service, tc.message_subtype))
        if command is None:
            raise InvalidInput(Problem(where, None, None, f"APID {tc.apid} TC({tc.service},{tc.message_subtype}) is no "
                                       f"command of the {mission.name} TC database"))
        lay = layout(command, where)
        reader = _Reader(tc.app_data, where)
        out = DecodedTc(index, offset, tc.apid, tc.seq_count, tc.service, tc.message_subtype,
                        tc.pus_tc_sec_header.ack_flags, tc.source_id, command)
        try:
            for p in lay.before:
                out.values[p.name], out.raw[p.name] = _read_parameter(reader, p, p.shape)
            if lay.group:
                n = out.values[lay.counter.name] if lay.counter is not None else reader.take(IMPLICIT_COUNTER_FORMAT, "the repeat counter")
                rows = {p.name: [] for p in lay.group}
                raws = {p.name: [] for p in lay.group}
                for _ in range(n):
                    for p in lay.group:
                        value, word = _read_parameter(reader, p, p.shape[1:])
                        rows[p.name].append(value)
                        raws[p.name].append(word)
                out.values.update(rows)
                out.raw.update(raws)
            for p in lay.after:
                out.values[p.name], out.raw[p.name] = _read_parameter(reader, p, p.shape)
        except ValueError as exc:
            raise InvalidInput(Problem(where, None, None, str(exc))) from None
        if reader.at != len(tc.app_data):
            raise InvalidInput(Problem(where, None, None, f"{len(tc.app_data) - reader.at} bytes of application data beyond "
                                       f"the parameters of {command.id} {command.name}"))
        decoded.append(out)
        offset += tc.packet_len
    return decoded
