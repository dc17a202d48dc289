"""Reading an XTCE document for ``fcp import-mdb``: elements by local name in any XTCE namespace
(1.1, 1.2, 1.3), each problem located at ``file:line`` with the element's path, and the pieces
every item shares (descriptions, numbers, durations, units, data encodings).
"""
from __future__ import annotations

import re
from pathlib import Path


from fcp.errors import Problem



SCALAR_TYPES = {"Float": "float", "Integer": "integer", "Boolean": "boolean", "Enumerated": "enum", "String": "string"}


def _local(el) -> str:
    tag = el.tag
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


class _Reader:
    """One XTCE document: its SpaceSystem tree, with every problem found at file:line."""

    def __init__(self, path: Path, root):
        self.file = str(path)
        self.problems: list[Problem] = []
        self.systems: dict[tuple, object] = {}
        self.types: dict[tuple, object] = {}  # (system path..., "P"|"A", name) -> type element
        self.parameters: dict[tuple, object] = {}
        self.commands: dict[tuple, object] = {}
        self._walk(root, ())

    def problem(self, el, message: str) -> None:
        self.problems.append(Problem(self.file, getattr(el, "sourceline", None), None, f"{self.where(el)}: {message}"))

    @staticmethod
    def where(el) -> str:
        """Element path: /SpaceSystem[rosetta]/CommandMetaData/.../Argument[ang_mom]."""
        parts = []
        while el is not None:
            name = el.get("name") if hasattr(el, "get") else None
            parts.append(_local(el) + (f"[{name}]" if name else ""))
            el = el.getparent()
        return "/" + "/".join(reversed(parts))

    def _walk(self, system, path: tuple) -> None:
        if _local(system) != "SpaceSystem":
            self.problem(system, "the root element of an XTCE file is SpaceSystem")
            return
        name = system.get("name")
        if not name:
            self.problem(system, "a SpaceSystem needs a name")
            return
        path = path + (name,)
        self.systems[path] = system
        for child in system:
            kind = _local(child)
            if kind == "SpaceSystem":
                self._walk(child, path)
            elif kind == "TelemetryMetaData":
                for group in child:
                    if _local(group) == "ParameterTypeSet":
                        for t in group:
                            if _local(t):
                                self.types[path + ("P", t.get("name"))] = t
                    elif _local(group) == "ParameterSet":
                        for p in group:
                            if _local(p) == "Parameter":
                                self.parameters[path + (p.get("name"),)] = p
            elif kind == "CommandMetaData":
                for group in child:
                    if _local(group) == "ArgumentTypeSet":
                        for t in group:
                            if _local(t):
                                self.types[path + ("A", t.get("name"))] = t
                    elif _local(group) == "MetaCommandSet":
                        for c in group:
                            if _local(c) == "MetaCommand":
                                self.commands[path + (c.get("name"),)] = c

    def resolve(self, table: dict, system: tuple, ref: str, kind: tuple = ()):
        """(key, element) of a reference, relative to ``system`` (then its ancestors) or absolute."""
        if ref is None:
            return None, None
        parts = [p for p in ref.split("/") if p not in ("", ".")]
        if ref.startswith("/"):
            base = ()
        elif "/" in ref:
            base = system
        else:  # a bare name: this system, then the enclosing ones
            for depth in range(len(system), 0, -1):
                key = system[:depth] + kind + (ref,)
                if key in table:
                    return key, table[key]
            return None, None
        for part in parts[:-1]:
            base = base[:-1] if part == ".." else base + (part,)
        key = base + kind + (parts[-1],) if parts else None
        return (key, table[key]) if key in table else (None, None)


def _children(el, name: str):
    return [c for c in el if _local(c) == name]


def _child(el, name: str):
    found = _children(el, name)
    return found[0] if found else None


def _description(el) -> str | None:
    long = _child(el, "LongDescription")
    if long is not None and (long.text or "").strip():
        return long.text
    return el.get("shortDescription")


def _number(text: str, integer: bool):
    value = float(text)
    if integer or re.fullmatch(r"[+-]?\d+", text.strip()):
        if value != int(value):
            raise ValueError(text)
        return int(value)
    return value


_DURATION = re.compile(r"^(-)?P(?:(\d+(?:\.\d+)?)D)?(?:T(?:(\d+(?:\.\d+)?)H)?(?:(\d+(?:\.\d+)?)M)?(?:(\d+(?:\.\d+)?)S)?)?$")


def _duration(text: str) -> float:
    """An xs:duration of days, hours, minutes and seconds (PT1M30S) in seconds."""
    m = _DURATION.match((text or "").strip())
    if not m or text.strip() in ("P", "PT"):
        raise ValueError(text)
    days, hours, minutes, seconds = (float(g) if g else 0.0 for g in m.groups()[1:])
    total = ((days * 24 + hours) * 60 + minutes) * 60 + seconds
    return -total if m.group(1) else total


def _plain(x: float):
    return int(x) if float(x).is_integer() else x


def _ordered(items: dict, order: dict) -> dict:
    rank = {name: i for i, name in enumerate(order)}
    return dict(sorted(items.items(), key=lambda kv: rank.get(kv[0], len(rank))))


def _unit(type_el) -> str | None:
    unit_set = _child(type_el, "UnitSet")
    units = _children(unit_set, "Unit") if unit_set is not None else []
    return (units[0].text or "").strip() or None if units else None


def _encoding(reader: _Reader, t, kind: str) -> str | None:
    enc = _child(t, "FloatDataEncoding") if kind == "float" else _child(t, "IntegerDataEncoding")
    other = [c for c in t if _local(c).endswith("DataEncoding") and c is not enc]
    if other:
        reader.problem(other[0], f"unknown encoding {_local(other[0])} of a {kind} argument for fcp")
        return None
    if enc is None:
        return None
    bits = enc.get("sizeInBits")
    if kind == "float":
        scheme, bits = enc.get("encoding", "IEEE754_1985"), bits or "32"
        found = {("MILSTD_1750A", "32"): "mil1750a32", ("IEEE754_1985", "32"): "ieee754_32", ("IEEE754", "32"): "ieee754_32",
                 ("IEEE754_1985", "64"): "ieee754_64", ("IEEE754", "64"): "ieee754_64"}.get((scheme, bits))
    else:
        scheme, bits = enc.get("encoding", "unsigned"), bits or "8"
        table = {("unsigned", "8"): "uint8", ("unsigned", "16"): "uint16", ("unsigned", "32"): "uint32",
                 ("twosComplement", "16"): "int16", ("twosComplement", "32"): "int32"}
        found = table.get((scheme, bits))
        if kind == "boolean":
            found = "bool8" if found == "uint8" else None
        elif kind == "enum":
            found = "enum8" if found == "uint8" else None
    if enc.get("byteOrder", "mostSignificantByteFirst") != "mostSignificantByteFirst":
        found = None
    if found is None:
        reader.problem(enc, f"unknown encoding for fcp: {scheme} of {bits} bits ({enc.get('byteOrder', 'big endian')}) "
                            f"for a {kind} (fcp encodes mil1750a32, ieee754_32, ieee754_64, uint8/16/32, int16/32, bool8, enum8, big endian)")
    return found
