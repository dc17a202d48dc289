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
from fcp.interfaces.xtce_export import SIDE_FORMAT, side_path

from fcp.interfaces.xtce_reading import SCALAR_TYPES, _Reader, _child, _children, _description, _local, _ordered, _unit
from fcp.interfaces.xtce_commands import _read_commands


MAX_XTCE_BYTES = 64 * 1024 * 1024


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
