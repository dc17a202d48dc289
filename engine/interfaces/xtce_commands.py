"""The commands of an XTCE document as tc.yaml commands for ``fcp import-mdb``: arguments and
their encodings and ranges, array dimensions, PUS service/APID assignments from base commands,
and the verifiers (stages, conditions, windows).
"""
from __future__ import annotations



from fcp.interfaces.xtce_export import count_argument_description

from fcp.interfaces.xtce_reading import SCALAR_TYPES, _Reader, _child, _children, _description, _duration, _encoding, _local, _number, _plain, _unit


OPERATORS = {"==": "eq", "!=": "ne", "<": "lt", "<=": "le", ">": "gt", ">=": "ge",
             "&lt;": "lt", "&lt;=": "le", "&gt;": "gt", "&gt;=": "ge"}


STAGES = {"AcceptedVerifier": "acceptance", "CompleteVerifier": "completion"}


EXECUTION_STAGES = ("start", "progress", "execution")


GROUND_VERIFIERS = ("TransferredToRangeVerifier", "SentFromRangeVerifier", "ReceivedVerifier", "QueuedVerifier", "FailedVerifier")


APID_ARGUMENTS = ("ccsds_apid", "apid")


TYPE_ARGUMENTS = ("pus_type", "service_type", "type")


SUBTYPE_ARGUMENTS = ("pus_subtype", "service_subtype", "subtype")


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
