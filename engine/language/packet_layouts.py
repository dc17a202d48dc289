"""The TM packet layouts of a mission (procedures/<mission>/packets.yaml): APID, secondary header
and fields of each CCSDS packet, checked against the mission's TM database (a mnemonic, its
samples per packet, its enum words). fcp.tm.packets reads and writes packets with them.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from fcp.errors import InvalidInput, Problem
from fcp.language.tm_definitions import TmDefinition

PRIMARY_HEADER_BYTES = 6


@dataclass(frozen=True)
class Field:
    name: str  # mnemonic (user data) or header field name
    type: str  # uint | int | float
    bits: int
    samples: int = 1
    scale: float = 1.0
    offset: float = 0.0
    values: dict | None = None  # raw code -> enum word
    role: str | None = None  # obt_coarse | obt_fine (secondary header)


@dataclass(frozen=True)
class Layout:
    name: str
    apid: int
    header: tuple[Field, ...]
    fields: tuple[Field, ...]
    generation: str = "periodic"  # periodic (Rosetta AOCMS, 1 Hz) | per_sample (one packet at each date its fields are sampled)

    @property
    def data_bits(self) -> int:
        return sum(f.bits * f.samples for f in self.header + self.fields)

    @property
    def packet_bytes(self) -> int:
        return PRIMARY_HEADER_BYTES + self.data_bits // 8


def load_layouts(folder: Path, tm: dict[str, TmDefinition]) -> dict[int, Layout]:
    """The packet layouts of a mission folder by APID, checked against its TM database."""
    path = folder / "packets.yaml"
    return _load_layouts(path, _stamp(path), tuple(sorted(tm.items())))


def _stamp(path: Path):
    try:
        st = path.stat()
    except OSError:
        return None
    return st.st_size, st.st_mtime_ns, st.st_ino


@lru_cache(maxsize=8)
def _load_layouts(path: Path, stamp, tm_items) -> dict[int, Layout]:
    from fcp.language.schema_check import schema_problems
    from fcp.language.yaml_source import load_yaml

    if stamp is None:
        raise InvalidInput(Problem(str(path), None, None,
            f"no packet layouts for mission {path.parent.name}: a CCSDS packet file needs procedures/{path.parent.name}/packets.yaml "
            "(APID, secondary header, fields), or give the TM as CSV"))
    tm = dict(tm_items)
    data, smap = load_yaml(path)
    problems = schema_problems(data, smap, "packets")
    if problems:
        raise InvalidInput(problems)
    layouts: dict[int, Layout] = {}
    for name, packet in data["packets"].items():
        where = ("packets", name)
        if packet["apid"] in layouts:
            problems.append(smap.key_problem(where, "apid", f"{name}: APID {packet['apid']} is also {layouts[packet['apid']].name}'s"))
        header = []
        for i, f in enumerate(packet["secondary_header"]):
            header.append(Field(f["name"], f["type"], f["bits"], role=f.get("role")))
            _check_bits(f, smap, where + ("secondary_header", i), problems)
        roles = [f.role for f in header]
        if roles.count("obt_coarse") != 1 or roles.count("obt_fine") > 1:
            problems.append(smap.key_problem(where, "secondary_header",
                f"{name}: the secondary header needs one field with role obt_coarse (the packet time's seconds) and at most one obt_fine"))
        fields = []
        for i, f in enumerate(packet["fields"]):
            fpath = where + ("fields", i)
            _check_bits(f, smap, fpath, problems)
            mnemonic = f["mnemonic"]
            definition = tm.get(mnemonic)
            if definition is None:
                problems.append(smap.problem(fpath + ("mnemonic",), f"{name}: {mnemonic} is not a mnemonic of tm.yaml"))
                continue
            samples = int(f.get("samples", 1))
            if samples > 1 and packet.get("generation", "periodic") != "periodic":
                problems.append(smap.problem(fpath, f"{name}: {mnemonic} has {samples} samples per packet: only a periodic "
                                                    "(1 Hz AOCMS) packet carries several samples, dated from TIME_DP"))
            if samples != definition.samples_per_packet:
                problems.append(smap.problem(fpath, f"{name}: {mnemonic} has {samples} sample(s) here but samples_per_packet: "
                                                    f"{definition.samples_per_packet} in tm.yaml"))
            values = {int(k): v for k, v in f["values"].items()} if "values" in f else None
            if definition.type == "enum":
                if values is None:
                    problems.append(smap.problem(fpath, f"{name}: {mnemonic} is an enum: give the words of its raw codes (values)"))
                elif set(values.values()) - set(definition.values):
                    problems.append(smap.problem(fpath + ("values",), f"{name}: {mnemonic} values "
                        f"{', '.join(sorted(set(values.values()) - set(definition.values)))} are not in tm.yaml ({', '.join(definition.values)})"))
            elif values is not None:
                problems.append(smap.problem(fpath + ("values",), f"{name}: {mnemonic} is {definition.type}, not an enum: no values"))
            if (definition.type == "string") != (f["type"] == "str"):
                problems.append(smap.problem(fpath + ("type",), f"{name}: {mnemonic} is a {definition.type} mnemonic: "
                                             + ("carry it as type: str" if definition.type == "string" else "type: str is for string mnemonics")))
            if f["type"] == "str" and f["bits"] % 8:
                problems.append(smap.problem(fpath + ("bits",), f"{name}: a str field has whole bytes, found {f['bits']} bits"))
            fields.append(Field(mnemonic, f["type"], f["bits"], samples, float(f.get("scale", 1.0)), float(f.get("offset", 0.0)), values))
        for f in fields:
            other = next((lay.name for lay in layouts.values() if any(g.name == f.name for g in lay.fields)), None)
            if other is not None:
                problems.append(smap.key_problem(where, "fields", f"{name}: {f.name} is carried by {other} already: one packet per mnemonic"))
        layout = Layout(name, packet["apid"], tuple(header), tuple(fields), packet.get("generation", "periodic"))
        if layout.data_bits % 8:
            problems.append(smap.key_problem(where, "fields", f"{name}: the fields add up to {layout.data_bits} bits, not whole bytes"))
        layouts[layout.apid] = layout
    if problems:
        raise InvalidInput(problems)
    return layouts


def _check_bits(f: dict, smap, path, problems) -> None:
    if f["type"] == "float" and f["bits"] not in (32, 64):
        problems.append(smap.problem(path + ("bits",), f"an IEEE 754 float field has 32 or 64 bits, found {f['bits']}"))
