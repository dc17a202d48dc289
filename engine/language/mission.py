"""Mission databases: spacecraft.yaml, tc.yaml and tm.yaml of procedures/<mission>/."""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from fcp.errors import InvalidInput, Problem
from fcp.resources import data_dir
from fcp.language.schema_check import schema_problems
from fcp.language.tm_definitions import TmDefinition
from fcp.language.units import Unit, UnitSyntaxError
from fcp.language.yaml_source import load_yaml


@dataclass(frozen=True)
class ScEntry:
    """One spacecraft database value."""

    path: tuple[str, ...]
    value: Any  # float, str, bool or numpy array
    unit: Unit
    shape: tuple
    source: str
    description: str
    representative: bool
    location: str  # file:line

    @property
    def dotted(self) -> str:
        return "sc." + ".".join(self.path)


@dataclass(frozen=True)
class TcParameter:
    name: str
    description: str
    type: str
    unit: Unit
    encoding: str | None
    minimum: float | None
    maximum: float | None
    values: dict[str, int] | None
    range_source: str | None
    shape: tuple = ()  # () scalar; (None,) one value per segment; (None, 8) ... (None: any length)
    repeat_counter: bool = False
    """Counts the rows of the command's free-dimension arrays (the PUS repeat counter N)."""


@dataclass(frozen=True)
class TcCommand:
    name: str
    id: str
    description: str
    source: str
    service: tuple[int, int] | None
    parameters: tuple[TcParameter, ...]
    representative: bool
    critical_reason: str | None = None
    """Why the command is critical (hazardous), from tc.yaml ``critical: {reason: ...}``; None if it is not."""
    verifiers: dict = field(default_factory=dict, hash=False, compare=False)
    """stage -> :class:`~.verifiers.Verifier` from tc.yaml ``verifiers:`` (engine/language/verifiers.py)"""
    apid: int | None = None
    """CCSDS APID of the command's PUS packet: its own ``apid:``, else the mission's (tc.yaml)."""

    @property
    def critical(self) -> bool:
        """A critical command is marked on the checklists and released only after its identifier is typed."""
        return self.critical_reason is not None


@dataclass
class Mission:
    name: str
    folder: Path
    spacecraft: str
    sc_entries: dict[tuple[str, ...], ScEntry]
    sc_groups: set[tuple[str, ...]]
    commands: dict[str, TcCommand]
    tm: dict[str, TmDefinition]
    files: dict[str, Path] = field(default_factory=dict)
    sha256: dict[str, str] = field(default_factory=dict)
    """SHA-256 of each database file as loaded, by file name (``tc.yaml`` ...): what an approval of
    a procedure covers besides the procedure itself (engine/run/approvals.py)."""
    tc_history: str | None = None
    """The TC history mnemonic (tm.yaml ``tc_history: true``): the released TC's identifier, sampled
    at each release; verify ... within and the TC verifiers count from it in recorded TM."""
    tc_accepted: str | None = None
    """The mnemonic of the on-board acceptance reports (tm.yaml ``tc_history: accepted``), which dry runs simulate."""


def find_mission_folder(name: str, near: Path | None = None) -> Path:
    """procedures/<name>/: next to the procedure file if it is there, else the installed one."""
    if near is not None:
        for candidate in (near, near.parent / name):
            if candidate.name == name and (candidate / "spacecraft.yaml").is_file():
                return candidate
    folder = data_dir("procedures") / name
    if not folder.is_dir():
        known = sorted(p.name for p in data_dir("procedures").iterdir() if p.is_dir()) if data_dir("procedures").is_dir() else []
        raise InvalidInput(Problem(str(folder), None, None,
            f"unknown mission '{name}': no folder procedures/{name}/ (missions: {', '.join(known) or 'none'})"))
    return folder


DATABASES = (("sc", "spacecraft.yaml", "spacecraft"), ("tc", "tc.yaml", "tc_database"), ("tm", "tm.yaml", "tm_database"))


def load_mission(folder: Path) -> Mission:
    """Load and check the three databases of a mission folder; every problem at once.

    Cached while the three files are unchanged (same size, modification and change times, inode):
    a process that lives on (tests, a long execution) sees an edited database at its next load,
    so that the content an approval is checked against is the content the run uses."""
    return _load_mission(folder, _signature(folder))


def _signature(folder: Path) -> tuple:
    stamps = []
    for _, filename, _ in (*DATABASES, (None, "packets.yaml", None)):
        try:
            st = (folder / filename).stat()
            stamps.append((st.st_size, st.st_mtime_ns, st.st_ctime_ns, st.st_ino))
        except OSError:
            stamps.append(None)  # load_yaml names the problem
    return tuple(stamps)


@lru_cache(maxsize=8)
def _load_mission(folder: Path, signature: tuple) -> Mission:
    problems: list[Problem] = []
    docs = {}
    digests = {}
    for key, filename, schema in DATABASES:
        path = folder / filename
        try:
            data, smap = load_yaml(path)
            digests[filename] = hashlib.sha256(path.read_bytes()).hexdigest()
        except InvalidInput as exc:
            problems.extend(exc.problems)
            continue
        except OSError as exc:  # removed or made unreadable between the two reads
            problems.append(Problem(str(path), None, None, f"cannot read the file: {exc.strerror}"))
            continue
        found = schema_problems(data, smap, schema)
        problems.extend(found)
        if not found:
            docs[key] = (data, smap, path)
    if problems:
        raise InvalidInput(problems)
    sc_entries: dict[tuple, ScEntry] = {}
    groups: set[tuple] = set()
    data, smap, path = docs["sc"]
    _flatten(data["data"], (), smap, sc_entries, groups, problems)
    commands = {}
    data, smap, _ = docs["tc"]
    for name, cmd in data["commands"].items():
        params = []
        for i, p in enumerate(cmd["parameters"]):
            unit = _unit(p.get("unit", "1"), smap, ("commands", name, "parameters", i, "unit"), problems)
            params.append(TcParameter(p["name"], p["description"], p["type"], unit, p.get("encoding"),
                                      p.get("min"), p.get("max"), p.get("values"), p.get("range_source"),
                                      tuple(p.get("shape", ())), bool(p.get("repeat_counter", False))))
        for i, p in enumerate(cmd["parameters"]):
            if p.get("repeat_counter") and (p["type"] != "integer" or p.get("shape")):
                problems.append(smap.problem(("commands", name, "parameters", i, "repeat_counter"),
                    f"{name}.{p['name']}: a repeat counter counts rows: it must be a scalar of type integer"))
        service = tuple(cmd["service"]) if "service" in cmd else None
        if "critical" in cmd and not cmd["critical"]["reason"].strip():
            problems.append(smap.problem(("commands", name, "critical", "reason"),
                f"{name}: a critical command needs a written reason (found an empty one): say why releasing it is hazardous"))
        commands[name] = TcCommand(name, cmd["id"], cmd["description"], cmd["source"], service, tuple(params),
                                   bool(cmd.get("representative", False)),
                                   cmd["critical"]["reason"].strip() if "critical" in cmd else None,
                                   apid=cmd.get("apid", data.get("apid")))
    tm = {}
    data, smap, _ = docs["tm"]
    roles = {}
    for role in ("released", "accepted"):
        found = [m for m, d in data["mnemonics"].items() if d.get("tc_history") == role]
        for extra in found[1:]:
            problems.append(smap.key_problem(("mnemonics", extra), "tc_history",
                f"{extra}: only one 'tc_history: {role}' mnemonic per mission ({found[0]} is one already)"))
        for m in found:
            if data["mnemonics"][m]["type"] != "string":
                problems.append(smap.key_problem(("mnemonics", m), "type",
                    f"{m}: a TC history mnemonic carries TC identifiers: give it type: string"))
        roles[role] = found[0] if found else None
    for mnemonic, d in data["mnemonics"].items():
        _unit(d["unit"], smap, ("mnemonics", mnemonic, "unit"), problems)
        if d["type"] == "enum" and "values" not in d:
            problems.append(smap.problem(("mnemonics", mnemonic), f"{mnemonic}: an enum mnemonic needs its list of values"))
        tm[mnemonic] = TmDefinition(mnemonic, d["description"], d["unit"], d["type"], d.get("rate_hz"),
                                    tuple(d["values"]) if "values" in d else None, bool(d.get("representative", False)),
                                    int(d.get("samples_per_packet", 1)), d.get("datation"))
    _check_datation(data["mnemonics"], smap, problems)
    if not problems:  # verifiers name TM mnemonics and spacecraft entries: checked once both are read
        from types import SimpleNamespace

        from fcp.language.verifiers import parse_verifiers

        data, smap, _ = docs["tc"]
        known = SimpleNamespace(tm=tm, sc_entries=sc_entries)
        for name, cmd in data["commands"].items():
            if cmd.get("verifiers"):
                found = parse_verifiers(cmd["verifiers"], known, smap, ("commands", name, "verifiers"), f"{name}", problems)
                commands[name] = replace(commands[name], verifiers=found)
    if not problems and (folder / "packets.yaml").is_file():  # the TM packet layouts (engine/tm/packets.py)
        from fcp.language.packet_layouts import load_layouts

        try:
            load_layouts(folder, tm)
        except InvalidInput as exc:
            problems.extend(exc.problems)
    if problems:
        raise InvalidInput(problems)
    sc_name = docs["sc"][0]["spacecraft"]
    return Mission(folder.name, folder, sc_name, sc_entries, groups, commands, tm,
                   {k: v[2] for k, v in docs.items()}, digests, roles["released"], roles["accepted"])


def _check_datation(mnemonics: dict, smap, problems: list) -> None:
    """TM fine datation (RO-MMT-TN-2180 §15): one TIME_DP coarse and one precision mnemonic, integers,
    wherever a parameter has 8 samples per packet; those are stored at 8 Hz."""
    roles: dict[str, list[str]] = {"time_dp_coarse": [], "time_dp_precision": []}
    for m, d in mnemonics.items():
        if "datation" in d:
            roles[d["datation"]].append(m)
            if d["type"] != "integer":
                problems.append(smap.key_problem(("mnemonics", m), "type",
                    f"{m}: a TIME_DP part (datation: {d['datation']}) is an integer (whole seconds or counts of 2^-16 s): give it type: integer"))
    for role, found in roles.items():
        for extra in found[1:]:
            problems.append(smap.key_problem(("mnemonics", extra), "datation",
                f"{extra}: only one 'datation: {role}' mnemonic per mission ({found[0]} is one already)"))
    packed = [m for m, d in mnemonics.items() if d.get("samples_per_packet", 1) > 1]
    for m in packed:
        d = mnemonics[m]
        if d.get("rate_hz") != 8:
            problems.append(smap.key_problem(("mnemonics", m), "samples_per_packet",
                f"{m}: 8 samples per 1 Hz packet is 8 Hz storage: give it rate_hz: 8 (found {d.get('rate_hz')})"))
        if d["type"] not in ("float", "integer", "boolean"):
            problems.append(smap.key_problem(("mnemonics", m), "samples_per_packet",
                f"{m}: only numeric parameters can have several samples per packet (found type {d['type']})"))
    if packed and not all(roles.values()):
        missing = [r for r, found in roles.items() if not found]
        problems.append(smap.key_problem(("mnemonics", packed[0]), "samples_per_packet",
            f"{packed[0]}: its samples are dated from TIME_DP.CURRENT_FINE_OBT, but no mnemonic has "
            f"{' nor '.join('datation: ' + r for r in missing)} (seed 000 §15: NAWD0500 and NAWD0501)"))


def _unit(text: str, smap, path, problems) -> Unit:
    try:
        return Unit.parse(text)
    except UnitSyntaxError as exc:
        problems.append(smap.problem(path, str(exc)))
        return Unit.parse("1")


def _flatten(group: dict, prefix: tuple, smap, out: dict, groups: set, problems: list) -> None:
    groups.add(prefix)
    for key, node in group.items():
        path = prefix + (key,)
        if isinstance(node, dict) and "value" in node:
            spath = ("data",) + path
            unit = _unit(node["unit"], smap, spath + ("unit",), problems)
            value = node["value"]
            if isinstance(value, list):
                try:
                    value = np.array(value, dtype=float)
                except ValueError:
                    problems.append(smap.problem(spath + ("value",), f"sc.{'.'.join(path)}: a list value must be a rectangular array of numbers"))
                    continue
                value.setflags(write=False)
                shape = value.shape
            elif isinstance(value, (int, float)) and not isinstance(value, bool):
                value, shape = (value if isinstance(value, int) else float(value)), ()  # integers stay integers (degrees, counts)
            else:
                shape = ()
            line, col = smap.locate(spath)
            out[path] = ScEntry(path, value, unit, shape, node["source"], node["description"],
                                bool(node.get("representative", False)), f"{smap.file}:{line}")
        elif isinstance(node, dict):
            _flatten(node, path, smap, out, groups, problems)
