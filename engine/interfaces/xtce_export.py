"""``fcp export-mdb``: a mission's TC and TM databases as XTCE 1.2, written with yamcs-pymdb.

What goes where (``fcp import-mdb`` reads it back, engine/interfaces/xtce_import.py):

- the mission is the root ``SpaceSystem``; a command ``RWA_A.set_cmd_ang_mom`` is the MetaCommand
  ``set_cmd_ang_mom`` of the child SpaceSystem ``RWA_A`` (XTCE names cannot hold a dot), so that
  Yamcs knows it as ``/rosetta/RWA_A/set_cmd_ang_mom``; the fcp name and the TC identifier
  (ZAC20035) are aliases of it (name spaces ``fcp`` and ``id``);
- a TC parameter is an argument with a type of its own: float (``mil1750a32`` as a
  FloatDataEncoding ``MILSTD_1750A`` of 32 bits, ``ieee754_32``/``ieee754_64`` as ``IEEE754_1985`` of 32/64 bits), integer
  (unsigned or two's complement of 8/16/32 bits), boolean and enumerated (8 bits), with its unit,
  its range as a ValidRange on the calibrated value, and its shape as arrays of arrays (``[3, 12]``
  an array of 3 arrays of 12); a free dimension (``[null]``, one value per segment) ends at the
  command's ``nb_segments`` argument, or at an argument ``<name>_count`` (uint16) fcp adds before
  the array when the command has none (its XTCE needs a length; the side file says it is fcp's);
- a command with ``service: [type, subtype]`` (and a mission-level ``apid``, a command's own
  ``apid`` overriding it) derives from the abstract ``pus_tc`` command: CCSDS primary header
  (yamcs-pymdb's ``ccsds_space_packet``) and the PUS-C TC secondary header, with the APID, the
  service type and subtype assigned per command, so that Yamcs encodes the same packet header;
- ``critical: {reason}`` is the consequence level ``critical`` with the reason as its warning;
- a verifier stage is an XTCE verifier (acceptance: AcceptedVerifier; start, progress and
  execution: ExecutionVerifiers of that name; completion: CompleteVerifier) whose check is the TM
  comparison and whose CheckWindow is the window in seconds from the release (``sc.<path>`` bounds
  resolved from spacecraft.yaml);
- a TM mnemonic is a telemetered parameter with its unit and type (enumeration values coded 0, 1,
  ... in their order).

XTCE has no place for fcp's sources, ``representative`` flags, range sources, on-board rates, TC
history roles, verifier ``on_fail`` policies and the windows as written: they go to the side file
(``FILE.fcp.yaml`` beside ``FILE.xml``), so that export then import gives back identical databases.
"""
from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

import yaml

from fcp.errors import InvalidInput, Problem

XTCE_NS = "http://www.omg.org/spec/XTCE/20180204"
SIDE_FORMAT = "fcp-xtce-side/1"
# fcp verifier stage -> (XTCE verifier element, name given to it)
STAGE_VERIFIERS = {"acceptance": "AcceptedVerifier", "start": "ExecutionVerifier", "progress": "ExecutionVerifier",
                   "execution": "ExecutionVerifier", "completion": "CompleteVerifier"}
# fcp integer encodings: (bits, signed)
INTEGER_ENCODINGS = {"uint8": (8, False), "uint16": (16, False), "uint32": (32, False), "int16": (16, True), "int32": (32, True)}
COUNT_ARGUMENT = "nb_segments"
# XTCE NameType is [^./:\[\] ]+; a command name keeps one '.' (subsystem.command)
_XTCE_NAME_BAD = re.compile(r"[/:\[\] ]")
RESERVED = ("pus_tc", "ccsds_space_packet")
# the PUS-C TC secondary header (ECSS-E-ST-70-41C §7.4.4.1) before the application data
PUS_VERSION = 2
ACK_FLAGS = 0b1111


def side_path(xml_path: Path) -> Path:
    """The side file of an XTCE file: ``rosetta.xml`` -> ``rosetta.fcp.yaml``."""
    return xml_path.with_name(xml_path.stem + ".fcp.yaml")


def split_name(name: str) -> tuple[str | None, str]:
    """fcp command name -> (subsystem, XTCE command name): ``RWA_A.set_cmd_ang_mom`` -> (RWA_A, set_cmd_ang_mom)."""
    system, dot, command = name.rpartition(".")
    return (system or None) if dot else None, command


def export_mdb(mission_name: str, out: Path, side: Path | None = None, force: bool = False) -> int:
    """CLI: write the XTCE of MISSION (a name or a mission folder) to ``out`` and its side file;
    refuses to overwrite either without ``force``."""
    import click

    from fcp.language.mission import find_mission_folder, load_mission
    from fcp.language.yaml_source import load_yaml

    # a mission folder, else procedures/<name> of the current folder, else the installed mission
    given = Path(mission_name)
    if given.is_dir() and (given / "tc.yaml").is_file():
        folder = given
    elif (Path("procedures") / mission_name / "tc.yaml").is_file():
        folder = Path("procedures") / mission_name
    else:
        folder = find_mission_folder(mission_name)
    mission = load_mission(folder)  # every database problem at once, before anything is written
    tc_data, _ = load_yaml(folder / "tc.yaml")
    tm_data, _ = load_yaml(folder / "tm.yaml")
    side = side or side_path(out)
    for target in (out, side):
        if target.exists() and not force:
            raise InvalidInput(Problem(str(target), None, None, "exists already: give another --out, or --force to replace it"))
    windows = {name: {stage: (v.start_s, v.stop_s) for stage, v in cmd.verifiers.items()}
               for name, cmd in mission.commands.items()}
    xml, side_data = mission_to_xtce(folder.name, tc_data, tm_data, windows)
    _write_atomically([(out, xml), (side, _side_text(side_data, out.name))])
    click.echo(f"{out}: XTCE 1.2 of {folder.name}, {len(tc_data['commands'])} commands, {len(tm_data['mnemonics'])} parameters")
    click.echo(f"{side}: what XTCE cannot say (sources, representative flags, rates, verifier policies)")
    return 0


def _side_text(data: dict, xml_name: str) -> str:
    head = (f"# Side file of {xml_name}: what the TC and TM databases say that XTCE cannot (fcp export-mdb).\n"
            f"# fcp import-mdb reads it beside the XTCE; the XTCE stays the source of truth for the rest.\n")
    return head + yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)


def _write_atomically(files: list[tuple[Path, str]]) -> None:
    """Each file is written to a temporary file beside it, then renamed: never a partial file."""
    temps = []
    try:
        for path, text in files:
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                handle, temp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
            except OSError as exc:
                raise InvalidInput(Problem(str(path), None, None, f"cannot write the file: {exc.strerror}")) from None
            temps.append(temp)
            with os.fdopen(handle, "w", encoding="utf-8") as stream:
                stream.write(text)
        for (path, _), temp in zip(files, temps):
            os.replace(temp, path)
    finally:
        for temp in temps:
            if os.path.exists(temp):
                os.unlink(temp)


def mission_to_xtce(mission: str, tc_data: dict, tm_data: dict, windows: dict | None = None) -> tuple[str, dict]:
    """(XTCE text, side data) of the raw tc.yaml / tm.yaml documents of ``mission``.

    ``windows``: command -> stage -> (start_s, stop_s), the verifier windows resolved to seconds
    (engine/language/verifiers.py); without it only numeric bounds and ``{value, unit}`` in s are accepted.
    """
    from yamcs import pymdb

    problems = [Problem("tc.yaml", None, None, f"command {name}: XTCE names hold no {bad!r} (only the '.' of SUBSYSTEM.command)")
                for name in tc_data["commands"] for bad in _XTCE_NAME_BAD.findall(name)]
    problems += [Problem("tc.yaml", None, None, f"command {name}: XTCE names hold no '.': one level SUBSYSTEM.command only")
                 for name in tc_data["commands"] if name.count(".") > 1]
    problems += [Problem("tc.yaml", None, None, f"command {name}: the name is the PUS base command of the export; rename it")
                 for name in tc_data["commands"] if name in RESERVED]
    if problems:
        raise InvalidInput(problems)
    root = pymdb.System(mission, short_description=f"{mission}: TC and TM databases of fcp")
    side: dict = {"format": SIDE_FORMAT, "mission": mission, "commands": {}, "mnemonics": {}}
    parameters = {}
    for mnemonic, d in tm_data["mnemonics"].items():
        parameters[mnemonic] = _parameter(pymdb, root, mnemonic, d)
        # fcp-only facts of a mnemonic: its rate, the §15 fine datation (samples per packet, the
        # TIME_DP words), its TC-history role
        extra = {k: d[k] for k in ("source", "representative", "rate_hz", "samples_per_packet", "datation",
                                   "tc_history") if k in d}
        side["mnemonics"][mnemonic] = extra
    base = _pus_base(pymdb, root) if any("service" in c for c in tc_data["commands"].values()) else None
    subsystems: dict[str, object] = {}
    mission_apid = tc_data.get("apid")
    for name, cmd in tc_data["commands"].items():
        system_name, short = split_name(name)
        system = root
        if system_name:
            if system_name not in subsystems:
                subsystems[system_name] = pymdb.Subsystem(root, system_name)
            system = subsystems[system_name]
        cmd_side = {k: cmd[k] for k in ("source", "representative", "service_source", "apid_source") if k in cmd}
        arguments, synthesized, param_side = _arguments(pymdb, name, cmd["parameters"])
        if synthesized:
            cmd_side["count_arguments"] = synthesized
        if param_side:
            cmd_side["parameters"] = param_side
        kwargs = {}
        apid = cmd.get("apid", mission_apid)
        if "service" in cmd and base is not None:
            assignments = {"pus_type": cmd["service"][0], "pus_subtype": cmd["service"][1]}
            if apid is not None:
                assignments["ccsds_apid"] = apid
            kwargs = {"base": base, "assignments": assignments}
        if "apid" in cmd:
            cmd_side["apid_own"] = True
        level = pymdb.CommandLevel.CRITICAL if "critical" in cmd else pymdb.CommandLevel.NORMAL
        description = cmd["description"]
        command = pymdb.Command(system, short, aliases={"fcp": name, "id": cmd["id"]},
                                arguments=arguments, level=level,
                                warning_message=cmd["critical"]["reason"] if "critical" in cmd else None,
                                **_descriptions(description), **kwargs)
        if "service" not in cmd and "apid" in cmd:
            cmd_side["apid"] = cmd["apid"]  # no PUS header carries it without a service
        verifier_side = _verifiers(pymdb, command, name, cmd.get("verifiers") or {}, parameters, (windows or {}).get(name, {}))
        if verifier_side:
            cmd_side["verifiers"] = verifier_side
        side["commands"][name] = cmd_side
    if mission_apid is not None:
        side["apid"] = mission_apid
    if "apid_source" in tc_data:
        side["apid_source"] = tc_data["apid_source"]
    xml = root.dumps(format="xtce-1.2", top_comment=f"\nTC and TM databases of the mission {mission}, exported by fcp export-mdb\n"
                     "(yamcs-pymdb). Side file: what XTCE cannot say (sources, rates, verifier policies).\n")
    return xml, side


def _descriptions(text: str) -> dict:
    # an attribute value loses its line breaks in any XML parser (attribute-value normalisation)
    return {"long_description": text} if "\n" in text else {"short_description": text}


def _pus_base(pymdb, root):
    """Abstract CCSDS + PUS-C TC command that every command with a service derives from."""
    from yamcs.pymdb import ccsds

    header = ccsds.add_ccsds_header(root)
    # the TM side of the header (packet id, sequence, length and their container) is packet
    # layout, which the TM database does not describe: only the TC part is kept
    for parameter in ("ccsds_packet_id", "ccsds_packet_sequence", "ccsds_packet_length"):
        root.remove_parameter(parameter)
    root.remove_container("ccsds_space_packet")
    pus_type = pymdb.IntegerArgument("pus_type", signed=False, bits=8, encoding=pymdb.uint8_t, short_description="PUS service type")
    pus_subtype = pymdb.IntegerArgument("pus_subtype", signed=False, bits=8, encoding=pymdb.uint8_t, short_description="PUS service subtype")
    return pymdb.Command(
        root, "pus_tc", abstract=True, base=header.tc_command,
        assignments={"ccsds_secondary_header": True},
        short_description="PUS-C telecommand (ECSS-E-ST-70-41C): CCSDS primary header and TC secondary header",
        arguments=[pus_type, pus_subtype],
        entries=[pymdb.FixedValueEntry(bytes([PUS_VERSION]), "pus_version", bits=4),
                 pymdb.FixedValueEntry(bytes([ACK_FLAGS]), "pus_ack_flags", bits=4),
                 pymdb.ArgumentEntry(pus_type), pymdb.ArgumentEntry(pus_subtype),
                 pymdb.FixedValueEntry(bytes(2), "pus_source_id", bits=16)])


def _scalar_type(pymdb, where: str, p: dict):
    """A pymdb data type (not yet an argument) for the scalar element of TC parameter ``p``."""
    encoding = p.get("encoding")
    common = {"units": p.get("unit")}
    if p["type"] == "float":
        enc = None
        if encoding == "mil1750a32":
            enc = pymdb.FloatEncoding(32, scheme=pymdb.FloatEncodingScheme.MILSTD_1750A)
        elif encoding == "ieee754_32":
            enc = pymdb.FloatEncoding(32, scheme=pymdb.FloatEncodingScheme.IEEE754_1985)
        elif encoding == "ieee754_64":
            enc = pymdb.FloatEncoding(64, scheme=pymdb.FloatEncodingScheme.IEEE754_1985)
        elif encoding is not None:
            raise _unsupported(where, p)
        return pymdb.FloatDataType, {"bits": 64 if encoding == "ieee754_64" else 32, "minimum": p.get("min"), "maximum": p.get("max"), "encoding": enc, **common}
    if p["type"] == "integer":
        if encoding is None:
            return pymdb.IntegerDataType, {"signed": True, "bits": 32, "minimum": p.get("min"), "maximum": p.get("max"), **common}
        if encoding not in INTEGER_ENCODINGS:
            raise _unsupported(where, p)
        bits, signed = INTEGER_ENCODINGS[encoding]
        scheme = pymdb.IntegerEncodingScheme.TWOS_COMPLEMENT if signed else pymdb.IntegerEncodingScheme.UNSIGNED
        return pymdb.IntegerDataType, {"signed": signed, "bits": bits, "minimum": p.get("min"), "maximum": p.get("max"),
                                       "encoding": pymdb.IntegerEncoding(bits, scheme=scheme), **common}
    if p["type"] == "boolean":
        if encoding not in (None, "bool8"):
            raise _unsupported(where, p)
        return pymdb.BooleanDataType, {"encoding": pymdb.uint8_t if encoding else None, **common}
    if p["type"] == "enum":
        if encoding not in (None, "enum8"):
            raise _unsupported(where, p)
        choices = [(code, label) for label, code in (p.get("values") or {}).items()]
        return pymdb.EnumeratedDataType, {"choices": choices, "encoding": pymdb.uint8_t if encoding else None, **common}
    raise _unsupported(where, p)


def _unsupported(where: str, p: dict) -> InvalidInput:
    return InvalidInput(Problem(where, None, None, f"parameter {p['name']}: type {p['type']} with encoding "
                                f"{p.get('encoding')} has no XTCE form in fcp export-mdb"))


def added_count_arguments(params) -> dict[str, str]:
    """The count arguments the export adds: ``{array parameter: its count argument}``.

    XTCE arrays need a length: a free dimension is counted by the command's ``nb_segments`` when
    it has one, else by an argument ``<name>_count`` added before the array.  ``params`` are the
    TC database's parameters (dicts or fcp.language.mission.TcParameter); engine/interfaces/yamcs_stack.py
    gives the added counts their values so that a Yamcs stack loads against the exported XTCE.
    """
    def get(p, key):
        return p.get(key) if isinstance(p, dict) else getattr(p, key, None)

    has_count = any(get(p, "name") == COUNT_ARGUMENT and get(p, "type") == "integer" and not get(p, "shape")
                    for p in params)
    if has_count:
        return {}
    return {get(p, "name"): f"{get(p, 'name')}_count" for p in params if None in tuple(get(p, "shape") or ())}


def count_argument_description(array: str) -> str:
    """The description of the count argument the export adds before ``array``: fcp import-mdb
    knows these arguments by it when the side file is missing."""
    return f"Number of elements of {array} (added by fcp: XTCE arrays need a length)"


def _arguments(pymdb, command: str, params: list) -> tuple[list, list, dict]:
    """(pymdb arguments, names of the count arguments fcp added, side data per parameter)."""
    names = {p["name"] for p in params}
    counts = added_count_arguments(params)
    arguments, synthesized, side = [], [], {}
    for p in params:
        # fcp-only facts of an argument: where its range comes from, whether it counts the
        # repeated groups of a PUS packet (engine/interfaces/pus_tc.py)
        extra = {k: p[k] for k in ("range_source", "repeat_counter") if k in p}
        if extra:
            side[p["name"]] = extra
        cls, kwargs = _scalar_type(pymdb, f"tc.yaml {command}", p)
        shape = list(p.get("shape") or [])
        description = _descriptions(p["description"])
        if not shape:
            arg_cls = {pymdb.FloatDataType: pymdb.FloatArgument, pymdb.IntegerDataType: pymdb.IntegerArgument,
                       pymdb.BooleanDataType: pymdb.BooleanArgument, pymdb.EnumeratedDataType: pymdb.EnumeratedArgument}[cls]
            arguments.append(arg_cls(p["name"], **{k: v for k, v in kwargs.items() if v is not None or k == "encoding"}, **description))
            continue
        if p["name"] in counts:
            count = counts[p["name"]]
            if count in names:
                raise InvalidInput(Problem(f"tc.yaml {command}", None, None,
                                           f"parameter {p['name']}: a free dimension needs a count argument and {count} is taken"))
            arguments.append(pymdb.IntegerArgument(count, signed=False, bits=16, encoding=pymdb.uint16_t,
                                                   short_description=count_argument_description(p["name"])))
            synthesized.append(count)
        length_ref = pymdb.ArgumentValue(counts.get(p["name"], COUNT_ARGUMENT))
        element = cls(**{k: v for k, v in kwargs.items() if v is not None or k == "encoding"})
        for dim in reversed(shape[1:]):
            element = pymdb.ArrayDataType(element, length=dim if dim is not None else length_ref)
        first = shape[0] if shape[0] is not None else length_ref
        arguments.append(pymdb.ArrayArgument(p["name"], element, first, **description))
    return arguments, synthesized, side


OPERATORS = {"eq": "EqExpression", "ne": "NeExpression", "lt": "LtExpression", "le": "LteExpression",
             "gt": "GtExpression", "ge": "GteExpression"}


def _verifiers(pymdb, command, name: str, verifiers: dict, parameters: dict, windows: dict) -> dict:
    side = {}
    for stage, v in verifiers.items():
        if v is None:
            continue
        ops = [op for op in OPERATORS if op in v]
        parameter = parameters.get(v["tm"])
        if parameter is None:
            raise InvalidInput(Problem(f"tc.yaml {name}", None, None, f"verifier {stage}: unknown TM mnemonic {v['tm']}"))
        expressions = [getattr(pymdb, OPERATORS[op])(parameter, v[op]) for op in ops]
        check = pymdb.ExpressionCheck(expressions[0] if len(expressions) == 1 else pymdb.AndExpression(*expressions))
        start_s, stop_s = windows.get(stage) or (_seconds(v["window"].get("start", 0)), _seconds(v["window"]["stop"]))
        on_fail = v.get("on_fail", "abort")
        # abort: the command has failed when the window closes without the condition
        fail = pymdb.TerminationAction.FAIL if on_fail == "abort" else None
        cls = {"AcceptedVerifier": pymdb.AcceptedVerifier, "ExecutionVerifier": pymdb.ExecutionVerifier,
               "CompleteVerifier": pymdb.CompleteVerifier}[STAGE_VERIFIERS[stage]]
        verifier = cls(check=check, timeout=stop_s, delay=start_s, name=stage, on_fail=fail, on_timeout=fail)
        if stage == "acceptance":
            command.accepted_verifier = verifier
        elif stage == "completion":
            command.complete_verifiers.append(verifier)
        else:
            command.execution_verifiers.append(verifier)
        extra = {k: v[k] for k in ("on_fail", "representative", "source") if k in v}
        extra["window"] = dict(v["window"])
        extra["window_s"] = [start_s, stop_s]
        side[stage] = extra
    return side


def _seconds(bound) -> float:
    if isinstance(bound, (int, float)):
        return float(bound)
    if isinstance(bound, dict):
        from fcp.language.units import SECOND, Unit

        return float(bound["value"]) * Unit.parse(bound["unit"]).factor_to(SECOND)
    raise InvalidInput(Problem("tc.yaml", None, None, f"window bound {bound!r} needs the spacecraft database to be resolved"))


def _parameter(pymdb, root, mnemonic: str, d: dict):
    common = {"units": d["unit"], **_descriptions(d["description"])}
    kind = d["type"]
    if kind == "float":
        return pymdb.FloatParameter(root, mnemonic, bits=64, **common)
    if kind == "integer":
        return pymdb.IntegerParameter(root, mnemonic, signed=True, bits=64, **common)
    if kind == "boolean":
        return pymdb.BooleanParameter(root, mnemonic, **common)
    if kind == "enum":
        return pymdb.EnumeratedParameter(root, mnemonic, choices=list(enumerate(d["values"])), **common)
    if kind == "string":
        return pymdb.StringParameter(root, mnemonic, **common)
    raise InvalidInput(Problem("tm.yaml", None, None, f"{mnemonic}: type {kind} has no XTCE form in fcp export-mdb"))
