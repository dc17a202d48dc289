"""``fcp import-mdb``: tc.yaml and tm.yaml of a mission from an XTCE file (the mission database
maintained elsewhere is the source of truth).

The reading is the inverse of engine/interfaces/xtce_export.py (its docstring gives the mapping); any XTCE
1.1/1.2/1.3 document is read by element names. The side file beside the XTCE (``FILE.fcp.yaml``,
written by ``fcp export-mdb``) gives back what XTCE cannot say; without one, sources say the XTCE
file and descriptions missing from it are the item's name.

What fcp cannot represent is refused with one message per problem, each at ``file:line``
with the element's path: a type fcp has no form for (absolute time, binary, aggregate, a string
argument, a float of 64 bits...), a reference to a type or parameter that does not exist,
malformed XML. Nothing is written unless every problem is gone: the databases are built in a
temporary folder, checked against the schemas (and the mission, when it has a spacecraft.yaml),
then renamed into place; an existing mission's databases are replaced only with ``--force``.
"""
from __future__ import annotations

import os
import re
import shutil
import tempfile
from pathlib import Path

import yaml

from fcp.errors import InvalidInput, Problem
from fcp.interfaces.xtce_export import SIDE_FORMAT, count_argument_description, side_path

MAX_XTCE_BYTES = 64 * 1024 * 1024
SCALAR_TYPES = {"Float": "float", "Integer": "integer", "Boolean": "boolean", "Enumerated": "enum", "String": "string"}
OPERATORS = {"==": "eq", "!=": "ne", "<": "lt", "<=": "le", ">": "gt", ">=": "ge",
             "&lt;": "lt", "&lt;=": "le", "&gt;": "gt", "&gt;=": "ge"}
STAGES = {"AcceptedVerifier": "acceptance", "CompleteVerifier": "completion"}
EXECUTION_STAGES = ("start", "progress", "execution")
GROUND_VERIFIERS = ("TransferredToRangeVerifier", "SentFromRangeVerifier", "ReceivedVerifier", "QueuedVerifier", "FailedVerifier")
APID_ARGUMENTS = ("ccsds_apid", "apid")
TYPE_ARGUMENTS = ("pus_type", "service_type", "type")
SUBTYPE_ARGUMENTS = ("pus_subtype", "service_subtype", "subtype")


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


def read_xtce(path: Path, mission: str, side: dict | None = None) -> tuple[dict, dict, list[str]]:
    """(tc.yaml data, tm.yaml data, notes) of the XTCE file ``path`` for ``mission``.

    Raises :class:`InvalidInput` with every problem (file:line, element path) when fcp cannot
    represent the file."""
    from lxml import etree

    try:
        size = path.stat().st_size
    except OSError as exc:
        raise InvalidInput(Problem(str(path), None, None, f"cannot read the file: {exc.strerror}")) from None
    if size > MAX_XTCE_BYTES:
        raise InvalidInput(Problem(str(path), None, None, f"{size} bytes: larger than the {MAX_XTCE_BYTES // 2**20} MiB fcp reads as an XTCE file"))
    # no entity expansion, no network, no DTD: an XTCE file is plain data
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False, remove_comments=True)
    try:
        tree = etree.parse(str(path), parser)
    except etree.XMLSyntaxError as exc:
        line, col = exc.position if exc.position else (None, None)
        raise InvalidInput(Problem(str(path), line, col, f"malformed XML: {exc.msg}"),
                           hint="the file must be an XTCE document (a SpaceSystem element), e.g. as fcp export-mdb writes it") from None
    except OSError as exc:
        raise InvalidInput(Problem(str(path), None, None, f"cannot read the file: {exc}")) from None
    reader = _Reader(path, tree.getroot())
    if reader.problems:
        raise InvalidInput(reader.problems)
    side = side or {}
    origin = f"mission database {path.name} (XTCE, fcp import-mdb)"
    notes: list[str] = []
    tm = _read_parameters(reader, side.get("mnemonics", {}), origin, notes)
    tc = _read_commands(reader, side, tm, origin, notes)
    if reader.problems:
        raise InvalidInput(reader.problems)
    tc_data = {"mission": mission}
    apid = tc.pop(None, None)
    # the databases' own order (kept by the side file; pymdb writes the XTCE sorted by name)
    tc = _ordered(tc, side.get("commands", {}))
    tm = _ordered(tm, side.get("mnemonics", {}))
    if apid is not None:
        tc_data["apid"] = apid
        if "apid_source" in side:
            tc_data["apid_source"] = side["apid_source"]
    tc_data["commands"] = tc
    return tc_data, {"mission": mission, "mnemonics": {n: d for n, (d, _) in tm.items()}}, notes


def _ordered(items: dict, order: dict) -> dict:
    rank = {name: i for i, name in enumerate(order)}
    return dict(sorted(items.items(), key=lambda kv: rank.get(kv[0], len(rank))))


def _unit(type_el) -> str | None:
    unit_set = _child(type_el, "UnitSet")
    units = _children(unit_set, "Unit") if unit_set is not None else []
    return (units[0].text or "").strip() or None if units else None


def _read_parameters(reader: _Reader, side: dict, origin: str, notes: list) -> dict:
    """mnemonic -> (tm.yaml entry, type kind)."""
    out: dict = {}
    where: dict = {}
    for key, el in reader.parameters.items():
        name = key[-1]
        system = key[:-1]
        if not name or not re.fullmatch(r"[A-Za-z0-9_]+", name):
            reader.problem(el, f"parameter name {name!r}: fcp mnemonics are letters, digits and underscores")
            continue
        if name in out:
            reader.problem(el, f"parameter {name} is also defined at {'/'.join(where[name])}: fcp mnemonics are one flat name space")
            continue
        _, t = reader.resolve(reader.types, system, el.get("parameterTypeRef"), ("P",))
        if t is None:
            reader.problem(el, f"parameterTypeRef {el.get('parameterTypeRef')!r} names no parameter type of this file")
            continue
        tag = _local(t)
        kind = SCALAR_TYPES.get(tag.removesuffix("ParameterType"))
        if kind is None:
            reader.problem(t, f"unknown type {tag} for fcp (a TM mnemonic is a float, integer, boolean, enumerated "
                              "or string parameter)")
            continue
        description = _description(el) or _description(t)
        if description is None:
            notes.append(f"parameter {name}: no description in the XTCE, its name stands for it")
        d = {"description": description or name, "unit": _unit(t) or "1", "type": kind}
        if kind == "enum":
            entries = []
            for e in _children(_child(t, "EnumerationList") if _child(t, "EnumerationList") is not None else t, "Enumeration"):
                try:
                    entries.append((int(e.get("value")), e.get("label")))
                except (TypeError, ValueError):
                    reader.problem(e, f"enumeration value {e.get('value')!r} is not an integer")
            if not entries:
                reader.problem(t, "an enumerated parameter needs its Enumeration list")
                continue
            d["values"] = [label for _, label in sorted(entries)]
        extra = side.get(name, {})
        for k in ("rate_hz", "samples_per_packet", "datation"):
            if k in extra:
                d[k] = extra[k]
        d["source"] = extra.get("source", origin)
        for k in ("representative", "tc_history"):
            if k in extra:
                d[k] = extra[k]
        out[name] = (d, (system, el))
        where[name] = key
    return out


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


def _argument(reader: _Reader, system: tuple, arg, command: str, count_args: set) -> dict | None:
    key, t = reader.resolve(reader.types, system, arg.get("argumentTypeRef"), ("A",))
    if t is None:
        reader.problem(arg, f"argumentTypeRef {arg.get('argumentTypeRef')!r} names no argument type of this file")
        return None
    shape: list = []
    seen = set()
    while _local(t) == "ArrayArgumentType":
        if key in seen:
            reader.problem(t, "array type refers to itself")
            return None
        seen.add(key)
        dims = _children(_child(t, "DimensionList"), "Dimension") if _child(t, "DimensionList") is not None else []
        if not dims:
            reader.problem(t, "an array argument type needs its DimensionList")
            return None
        for dim in dims:
            size = _dimension(reader, dim, count_args)
            if size is False:
                return None
            shape.append(size)
        array = t
        key, t = reader.resolve(reader.types, key[:-2], array.get("arrayTypeRef"), ("A",))
        if t is None:
            reader.problem(array, f"arrayTypeRef {array.get('arrayTypeRef')!r} names no argument type of this file")
            return None
    tag = _local(t)
    kind = SCALAR_TYPES.get(tag.removesuffix("ArgumentType"))
    if kind is None or kind == "string":
        reader.problem(t, f"unknown type {tag} for fcp (a TC parameter is a float, integer, boolean or enumerated "
                          "argument, or an array of them)")
        return None
    if len(shape) > 2:
        reader.problem(t, f"{len(shape)} dimensions: fcp TC parameters have at most 2")
        return None
    description = _description(arg)
    p = {"name": arg.get("name"), "description": description or arg.get("name"), "type": kind}
    if description is None:
        p["description"] = arg.get("name")
    unit = _unit(t)
    if unit is not None:
        p["unit"] = unit
    encoding = _encoding(reader, t, kind)
    if encoding is not None:
        p["encoding"] = encoding
    if kind == "enum":
        values = {}
        for e in _children(_child(t, "EnumerationList"), "Enumeration") if _child(t, "EnumerationList") is not None else []:
            try:
                values[e.get("label")] = int(e.get("value"))
            except (TypeError, ValueError):
                reader.problem(e, f"enumeration value {e.get('value')!r} is not an integer")
        p["values"] = values
    if kind in ("float", "integer"):
        range_set = _child(t, "ValidRangeSet")
        valid = _child(range_set, "ValidRange") if range_set is not None else _child(t, "ValidRange")
        if valid is not None:
            for attr in ("minExclusive", "maxExclusive"):
                if valid.get(attr) is not None:
                    reader.problem(valid, f"{attr}: fcp ranges are inclusive (give minInclusive/maxInclusive)")
            for attr, k in (("minInclusive", "min"), ("maxInclusive", "max")):
                if valid.get(attr) is not None:
                    try:
                        p[k] = _number(valid.get(attr), kind == "integer")
                    except ValueError:
                        reader.problem(valid, f"{attr}={valid.get(attr)!r} is not a number of a {kind} argument")
    if shape:
        p["shape"] = shape
    return p


def _dimension(reader: _Reader, dim, count_args: set):
    """The size of one Dimension (None: given by another argument), False after a problem."""
    start = _child(dim, "StartingIndex")
    fixed = _child(start, "FixedValue") if start is not None else None
    if fixed is None or (fixed.text or "").strip() != "0":
        reader.problem(dim, "fcp arrays start at index 0 (StartingIndex FixedValue 0)")
        return False
    end = _child(dim, "EndingIndex")
    if end is not None and _child(end, "FixedValue") is not None:
        try:
            return int(_child(end, "FixedValue").text) + 1
        except (TypeError, ValueError):
            reader.problem(end, "EndingIndex FixedValue is not an integer")
            return False
    dynamic = _child(end, "DynamicValue") if end is not None else None
    ref = _child(dynamic, "ArgumentInstanceRef") if dynamic is not None else None
    if ref is None:
        reader.problem(dim, "an array dimension ends at a FixedValue or at an ArgumentInstanceRef (DynamicValue)")
        return False
    count_args.add(ref.get("argumentRef"))
    return None


def _base_assignments(reader: _Reader, system: tuple, cmd) -> dict:
    """Argument assignments of the command's base chain, the nearest first."""
    found: dict = {}
    seen = set()
    while True:
        base = _child(cmd, "BaseMetaCommand")
        if base is None:
            return found
        assignments = _child(base, "ArgumentAssignmentList")
        for a in _children(assignments, "ArgumentAssignment") if assignments is not None else []:
            found.setdefault(a.get("argumentName"), a.get("argumentValue"))
        key, parent = reader.resolve(reader.commands, system, base.get("metaCommandRef"))
        if parent is None:
            reader.problem(base, f"metaCommandRef {base.get('metaCommandRef')!r} names no MetaCommand of this file")
            return found
        if key in seen:
            reader.problem(base, "the MetaCommand derives from itself")
            return found
        seen.add(key)
        system, cmd = key[:-1], parent


def _int_assignment(reader, el, assignments: dict, names: tuple):
    for name in names:
        if name in assignments:
            try:
                return int(assignments[name], 0)
            except (TypeError, ValueError):
                reader.problem(el, f"argument assignment {name}={assignments[name]!r} is not an integer")
    return None


def _read_commands(reader: _Reader, side: dict, tm: dict, origin: str, notes: list) -> dict:
    out: dict = {}
    root = next(iter(reader.systems))
    apids: dict = {}
    side_cmds = side.get("commands", {})
    for key, cmd in reader.commands.items():
        if cmd.get("abstract") in ("true", "1"):
            continue
        system = key[:-1]
        aliases = {a.get("nameSpace"): a.get("alias") for a in _children(_child(cmd, "AliasSet"), "Alias")} if _child(cmd, "AliasSet") is not None else {}
        name = aliases.get("fcp") or ".".join(system[len(root):] + (key[-1],))
        if name in out:
            reader.problem(cmd, f"command {name} is defined twice")
            continue
        extra = side_cmds.get(name, {})
        description = _description(cmd)
        if description is None:
            notes.append(f"command {name}: no description in the XTCE, its name stands for it")
        c = {"id": aliases.get("id") or key[-1]}
        if "representative" in extra:
            c["representative"] = extra["representative"]
        c["description"] = description or name
        c["source"] = extra.get("source", origin)
        assignments = _base_assignments(reader, system, cmd)
        pus_type = _int_assignment(reader, cmd, assignments, TYPE_ARGUMENTS)
        pus_subtype = _int_assignment(reader, cmd, assignments, SUBTYPE_ARGUMENTS)
        if pus_type is not None and pus_subtype is not None:
            c["service"] = [pus_type, pus_subtype]
            if "service_source" in extra:
                c["service_source"] = extra["service_source"]
        apid = _int_assignment(reader, cmd, assignments, APID_ARGUMENTS)
        if apid is None and "apid" in extra:
            apid = extra["apid"]
        apids[name] = (apid, bool(extra.get("apid_own")))
        significance = _child(cmd, "DefaultSignificance")
        level = significance.get("consequenceLevel") if significance is not None else None
        if level in ("critical", "forbidden"):
            reason = (significance.get("reasonForWarning") or "").strip()
            c["critical"] = {"reason": reason or f"consequence level {level} in the mission database"}
        args = _children(_child(cmd, "ArgumentList"), "Argument") if _child(cmd, "ArgumentList") is not None else []
        count_args: set = set()
        params = [_argument(reader, system, a, name, count_args) for a in args]
        # the count arguments fcp added for its free dimensions go; a mission's own stay parameters
        added = set(extra.get("count_arguments", ()))
        # without a side file, fcp's own count arguments are still known by the description the
        # export gives them (engine/interfaces/xtce_export.py), when they count the array argument they name
        names = {p["name"] for p in params if p is not None}
        added |= {p["name"] for p in params if p is not None and p["name"].endswith("_count")
                  and p["name"][: -len("_count")] in names
                  and p.get("description") == count_argument_description(p["name"][: -len("_count")])}
        side_params = extra.get("parameters", {})
        c["parameters"] = []
        for p in params:
            if p is None or p["name"] in added:
                continue
            for k in ("range_source", "repeat_counter"):
                if k in side_params.get(p["name"], {}):
                    p[k] = side_params[p["name"]][k]
            c["parameters"].append(p)
        verifiers = _read_verifiers(reader, system, cmd, tm, extra.get("verifiers", {}), notes, name)
        if verifiers:
            c["verifiers"] = verifiers
        out[name] = c
    # mission APID: the side file's, else the one most commands have; a command's own otherwise
    mission_apid = side.get("apid")
    if mission_apid is None:
        counts: dict = {}
        for apid, _ in apids.values():
            if apid is not None:
                counts[apid] = counts.get(apid, 0) + 1
        mission_apid = max(sorted(counts), key=counts.get) if counts else None
    for name, (apid, own) in apids.items():
        if apid is not None and (own or apid != mission_apid):
            c = out[name]
            c = _insert_after(c, "source", "apid", apid)
            if "apid_source" in side_cmds.get(name, {}):
                c = _insert_after(c, "apid", "apid_source", side_cmds[name]["apid_source"])
            out[name] = c
    if mission_apid is not None:
        out[None] = mission_apid
    return out


def _insert_after(d: dict, after: str, key: str, value) -> dict:
    out = {}
    for k, v in d.items():
        out[k] = v
        if k == after:
            out[key] = value
    return out


def _read_verifiers(reader: _Reader, system: tuple, cmd, tm: dict, side: dict, notes: list, name: str) -> dict:
    vset = _child(cmd, "VerifierSet")
    out: dict = {}
    for v in list(vset) if vset is not None else []:
        tag = _local(v)
        if not tag:
            continue
        if tag in GROUND_VERIFIERS:
            notes.append(f"command {name}: {tag} left out (fcp judges the on-board stages acceptance to completion)")
            continue
        if tag == "ExecutionVerifier":
            stage = v.get("name") if v.get("name") in EXECUTION_STAGES else "execution"
        elif tag in STAGES:
            stage = STAGES[tag]
        else:
            reader.problem(v, f"unknown verifier {tag} for fcp")
            continue
        if stage in out:
            reader.problem(v, f"a second {stage} verifier: fcp has one verifier per stage")
            continue
        condition = _condition(reader, system, v, tm)
        if condition is None:
            continue
        window = _child(v, "CheckWindow")
        if window is None:
            reader.problem(v, "fcp verifiers need a CheckWindow (the window after the release)")
            continue
        if window.get("timeWindowIsRelativeTo", "timeLastVerifierPassed") != "commandRelease":
            reader.problem(window, "fcp windows are counted from the release: give timeWindowIsRelativeTo=\"commandRelease\"")
            continue
        try:
            start_s = _duration(window.get("timeToStartChecking", "PT0S"))
            stop_s = _duration(window.get("timeToStopChecking"))
        except ValueError as exc:
            reader.problem(window, f"duration {exc} is not an xs:duration such as PT10S")
            continue
        extra = side.get(stage, {})
        entry = {"tm": condition[0], condition[1]: condition[2]}
        if list(extra.get("window_s", ())) == [start_s, stop_s] and "window" in extra:
            entry["window"] = extra["window"]
        else:
            entry["window"] = {"start": _plain(start_s), "stop": _plain(stop_s)}
        for k in ("on_fail", "representative", "source"):
            if k in extra:
                entry[k] = extra[k]
        out[stage] = entry
    return out


def _condition(reader: _Reader, system: tuple, v, tm: dict):
    """(mnemonic, op, value) of a verifier's single comparison."""
    expr = _child(v, "BooleanExpression")
    cond = _child(expr, "Condition") if expr is not None else None
    comparison = _child(v, "Comparison")
    if cond is not None:
        ref = _child(cond, "ParameterInstanceRef")
        op_el, value_el = _child(cond, "ComparisonOperator"), _child(cond, "Value")
        ref_name = ref.get("parameterRef") if ref is not None else None
        op_text = (op_el.text or "").strip() if op_el is not None else None
        value = value_el.text if value_el is not None else None
    elif comparison is not None:
        ref_name, op_text, value = comparison.get("parameterRef"), comparison.get("comparisonOperator", "=="), comparison.get("value")
    else:
        reader.problem(v, "fcp verifiers check one TM comparison (a Comparison, or a BooleanExpression with one Condition)")
        return None
    mnemonic = (ref_name or "").rstrip("/").rsplit("/", 1)[-1]
    if mnemonic not in tm:
        reader.problem(cond if cond is not None else comparison, f"parameterRef {ref_name!r} names no parameter of this file")
        return None
    op = OPERATORS.get(op_text)
    if op is None:
        reader.problem(v, f"unknown comparison operator {op_text!r}")
        return None
    kind = tm[mnemonic][0]["type"]
    if kind in ("float", "integer"):
        try:
            value = _number(value, kind == "integer")
        except (TypeError, ValueError):
            reader.problem(v, f"comparison value {value!r} is not a number of the {kind} parameter {mnemonic}")
            return None
    elif kind == "boolean":
        value = str(value).strip().lower() in ("true", "1")
    return mnemonic, op, value


def import_mdb(xml_path: Path, mission: str, procedures: Path | None = None, side: Path | None = None, force: bool = False) -> int:
    """CLI: write procedures/<mission>/tc.yaml and tm.yaml from the XTCE file ``xml_path``."""
    import click

    from fcp.language.mission import load_mission
    from fcp.language.schema_check import schema_problems
    from fcp.language.yaml_source import load_yaml

    if not re.fullmatch(r"[a-z0-9][a-z0-9_-]*", mission):
        raise InvalidInput(Problem(mission, None, None, "a mission name is lower-case letters, digits, - and _ (a folder of procedures/)"))
    procedures = procedures or Path("procedures")
    side_file = side or side_path(xml_path)
    side_data = None
    if side_file.is_file():
        data, _ = load_yaml(side_file)
        if not isinstance(data, dict) or data.get("format") != SIDE_FORMAT:
            raise InvalidInput(Problem(str(side_file), 1, None, f"not an fcp side file (format: {SIDE_FORMAT} expected)"))
        for key in ("commands", "mnemonics"):
            entries = data.get(key, {})
            if not isinstance(entries, dict) or not all(isinstance(v, dict) for v in entries.values()):
                raise InvalidInput(Problem(str(side_file), None, None, f"{key}: a mapping of names to mappings expected (as fcp export-mdb writes it)"))
        side_data = data
    elif side is not None:
        raise InvalidInput(Problem(str(side), None, None, "side file not found"))
    tc_data, tm_data, notes = read_xtce(xml_path, mission, side_data)
    target = procedures / mission
    existing = [target / f for f in ("tc.yaml", "tm.yaml") if (target / f).exists()]
    if existing and not force:
        raise InvalidInput(Problem(str(existing[0]), None, None,
                                   f"mission {mission} has its databases already: give --force to replace tc.yaml and tm.yaml"))
    try:
        procedures.mkdir(parents=True, exist_ok=True)
        temp = Path(tempfile.mkdtemp(prefix=f".{mission}.import-", dir=procedures))
    except OSError as exc:
        raise InvalidInput(Problem(str(procedures), None, None, f"cannot write here: {exc.strerror}")) from None
    try:
        header = f"# {{}} of {mission}, imported from {xml_path.name} by fcp import-mdb (the XTCE is the source of truth).\n"
        texts = {"tc.yaml": header.format("TC database") + _dump(tc_data), "tm.yaml": header.format("TM database") + _dump(tm_data)}
        problems = []
        for filename, text in texts.items():
            (temp / filename).write_text(text, encoding="utf-8")
            data, smap = load_yaml(temp / filename, display_name=str(target / filename))
            problems.extend(schema_problems(data, smap, "tc_database" if filename == "tc.yaml" else "tm_database"))
        if problems:
            raise InvalidInput(problems, hint=f"{xml_path} says something fcp's databases cannot hold; nothing was written")
        if (target / "spacecraft.yaml").is_file():
            shutil.copy2(target / "spacecraft.yaml", temp / "spacecraft.yaml")
            try:
                load_mission(temp)  # verifier references to TM and to the spacecraft database
            except InvalidInput as exc:  # named as the files will be, not as the temporary ones
                raise InvalidInput([Problem(p.file.replace(str(temp), str(target)), p.line, p.col, p.message) for p in exc.problems],
                                   hint=f"{xml_path} does not fit the mission's spacecraft database; nothing was written") from None
        if target.exists():
            for filename in ("tm.yaml", "tc.yaml"):
                os.replace(temp / filename, target / filename)
        else:
            (temp / "spacecraft.yaml").unlink(missing_ok=True)
            os.replace(temp, target)
    except OSError as exc:
        raise InvalidInput(Problem(str(target), None, None, f"cannot write the databases: {exc.strerror}")) from None
    finally:
        shutil.rmtree(temp, ignore_errors=True)
    for note in notes:
        click.echo(f"note: {note}", err=True)
    click.echo(f"{target}: tc.yaml ({len(tc_data['commands'])} commands) and tm.yaml ({len(tm_data['mnemonics'])} mnemonics) "
               f"from {xml_path}" + ("" if side_data else " (no side file: sources name the XTCE file)"))
    if not (target / "spacecraft.yaml").is_file():
        click.echo(f"{target}: add its spacecraft.yaml before procedures use the mission", err=True)
    return 0


def _dump(data: dict) -> str:
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=110)
