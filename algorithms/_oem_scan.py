"""An OEM file as fcp scans it, part of :mod:`fcp.algorithms.oem_trajectory` (import from there): the
segments and the lines of their metadata and states (KVN and XML), and the messages that locate
an error of the file at its line.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from fcp.algorithms import timescales
from fcp.algorithms.errors import AlgorithmInputError


_IDENTIFIER = re.compile(r"[A-Za-z0-9][A-Za-z0-9 _.+-]{0,39}")
_REQUIRED = ("OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "TIME_SYSTEM", "START_TIME", "STOP_TIME")


@dataclass
class _ScannedSegment:
    line: int
    keys: dict  # keyword -> (text, line)
    rows: list  # (line, epoch text)


def _scan_kvn(text: str) -> list[_ScannedSegment]:
    """Line of every segment, keyword and state of a KVN OEM, as the standard lays it out."""
    segments: list[_ScannedSegment] = []
    section = "header"
    # lines as the reader's text mode splits them (universal newlines: \n, \r\n, \r), not str.splitlines,
    # which also breaks at \f, \x1c, \u2028 ... and would shift every line number after one
    for number, raw in enumerate(text.replace("\r\n", "\n").replace("\r", "\n").split("\n"), start=1):
        line = raw.strip()
        if not line or line.startswith("COMMENT"):
            continue
        if line == "META_START":
            segments.append(_ScannedSegment(number, {}, []))
            section = "meta"
        elif line == "META_STOP":
            section = "data"
        elif line == "COVARIANCE_START":
            section = "covariance"
        elif line == "COVARIANCE_STOP":
            section = "data"
        elif section == "meta":
            key, _, value = line.partition("=")
            segments[-1].keys.setdefault(key.strip(), (value.strip(), number))
        elif section == "data":
            segments[-1].rows.append((number, line.split(None, 1)[0]))
    return segments


def _scan_xml(path: Path, data: bytes) -> list[_ScannedSegment]:
    """Line of every segment, metadata keyword and state vector of an NDM/XML OEM (lxml, entities
    and network access off)."""
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False, remove_comments=True)
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        line = exc.position[0] if exc.position else "?"
        raise AlgorithmInputError(f"{path}:{line}: expected well-formed XML (NDM/XML OEM), found a syntax error "
                                  f"at column {exc.position[1] if exc.position else '?'}") from None
    segments = []
    for element in root.iter("{*}segment", "segment"):
        scanned = _ScannedSegment(element.sourceline or 0, {}, [])
        for metadata in element.iter("{*}metadata", "metadata"):
            for child in metadata:
                if isinstance(child.tag, str):
                    scanned.keys.setdefault(etree.QName(child).localname, ((child.text or "").strip(), child.sourceline))
        for vector in element.iter("{*}stateVector", "stateVector"):
            epoch = next((c for c in vector if isinstance(c.tag, str) and etree.QName(c).localname == "EPOCH"), None)
            scanned.rows.append((vector.sourceline or 0, (epoch.text or "").strip() if epoch is not None else ""))
        segments.append(scanned)
    return segments


def shown(value: str) -> str:
    """A metadata value quoted only when it is a short identifier (see the module docstring)."""
    return repr(value) if _IDENTIFIER.fullmatch(value) else "a value that is not an identifier"


def _locate(path: Path, error: str, scanned: list[_ScannedSegment], xml: bool) -> str:
    """One message, with a line, for an error of the OEM reader."""
    found = re.search(r"Error on line (\d+): (.*)", error)
    if found:  # the reader's KVN line errors
        line, what = int(found.group(1)), found.group(2).rstrip(".")
        if what.startswith('OEM file must start with "CCSDS_OEM_VERS"'):
            line = 1  # the reader counts this one from 2 (its first line is read before its loop)
        expected = {
            'OEM file must start with "CCSDS_OEM_VERS" keyword': "the keyword CCSDS_OEM_VERS on the first line",
            "Malformed data entry": "a state 'EPOCH X Y Z X_DOT Y_DOT Z_DOT' (6 or 9 numbers after the epoch)",
            "Data contains mix of data lengths": "as many numbers as the segment's first state (6, or 9 with accelerations)",
            "Invalid header entry": "a header line 'KEYWORD = value' or META_START",
            "Invalid meta entry": "a metadata line 'KEYWORD = value' or META_STOP",
        }.get(what)
        if expected is None and what.startswith(("Duplicate header", "Duplicate entry")):
            return f"{path}:{line}: expected each keyword once per section (CCSDS 502.0-B), found one repeated"
        return f"{path}:{line}: expected {expected or 'a valid OEM line'} (CCSDS 502.0-B), found a line that is not one"
    if not scanned:
        where = "<oem> with <segment> elements" if xml else "META_START ... META_STOP then its states"
        return f"{path}: expected at least one OEM segment ({where}), found none"
    for number, segment in enumerate(scanned, start=1):
        where = f"{path}:{segment.line}: segment {number}"
        missing = [k for k in _REQUIRED if k not in segment.keys]
        if missing:
            return f"{where}: expected the metadata keyword{'s' if len(missing) > 1 else ''} {', '.join(missing)} (CCSDS 502.0-B)"
        system = segment.keys["TIME_SYSTEM"][0].upper()
        if system not in timescales.TIME_SYSTEMS:
            return _time_system_message(path, segment.keys["TIME_SYSTEM"], number)
        if not segment.rows:
            return f"{where}: expected at least one state after META_STOP, found none"
        previous = None
        for line, epoch in segment.rows:
            try:
                tdb = timescales.tdb_seconds(timescales.parse_calendar(epoch, system), system)
            except timescales.UtcError as exc:
                return f"{path}:{line}: expected the state's EPOCH in {system} as a CCSDS time, found {_reason(exc)}"
            if previous is not None and tdb <= previous:
                return f"{path}:{line}: expected epochs increasing within segment {number}, found one not after the state before"
            previous = tdb
        for key in ("START_TIME", "STOP_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME"):
            if key in segment.keys:
                value, line = segment.keys[key]
                try:
                    timescales.parse_calendar(value, system)
                except timescales.UtcError as exc:
                    return f"{path}:{line}: expected {key} in {system} as a CCSDS time, found {_reason(exc)}"
        if "INTERPOLATION" in segment.keys and "INTERPOLATION_DEGREE" not in segment.keys:
            return f"{where}: expected INTERPOLATION_DEGREE with INTERPOLATION (CCSDS 502.0-B)"
    try:
        located = _constraint(path, scanned)
    except timescales.UtcError:  # a metadata date the reader took and fcp cannot convert: said below
        located = None
    if located:
        return located
    reason = error.split(": ", 1)[-1].rstrip(".")
    if not re.fullmatch(r"[A-Za-z0-9_ .,()-]{1,120}", reason):  # the reader's own words only, never the file's
        reason = "a message that cannot be shown"
    return (f"{path}: expected an OEM as CCSDS 502.0-B writes it, found one the OEM reader refuses: {reason} "
            f"(segments at line{'s' if len(scanned) > 1 else ''} {', '.join(str(s.line) for s in scanned)})")


def _constraint(path: Path, scanned: list[_ScannedSegment]) -> str | None:
    """The first segment breaking a rule of CCSDS 502.0-B between its dates or with the segments
    before it (the reader says which rule, not where); dates of well-formed texts only."""
    def date(segment, key):
        value, _ = segment.keys[key]
        system = segment.keys["TIME_SYSTEM"][0].upper()
        return timescales.tdb_seconds(timescales.parse_calendar(value, system), system)

    first = scanned[0]
    previous_stop = None
    for number, segment in enumerate(scanned, start=1):
        keys = segment.keys
        for key in ("TIME_SYSTEM", "OBJECT_NAME", "OBJECT_ID"):
            if keys[key][0].strip() != first.keys[key][0].strip():
                return (f"{path}:{keys[key][1]}: segment {number}: expected the {key} of segment 1 in every segment "
                        "(one object, one time system per OEM, CCSDS 502.0-B), found another")
        if date(segment, "START_TIME") > date(segment, "STOP_TIME"):
            return f"{path}:{keys['START_TIME'][1]}: segment {number}: expected START_TIME at or before STOP_TIME, found it after"
        useable = [k for k in ("USEABLE_START_TIME", "USEABLE_STOP_TIME") if k in keys]
        if len(useable) == 1:
            other = "USEABLE_STOP_TIME" if useable[0] == "USEABLE_START_TIME" else "USEABLE_START_TIME"
            return f"{path}:{keys[useable[0]][1]}: segment {number}: expected {other} with {useable[0]}, found it alone"
        if useable:
            start, stop = date(segment, "USEABLE_START_TIME"), date(segment, "USEABLE_STOP_TIME")
            if start > stop:
                return (f"{path}:{keys['USEABLE_START_TIME'][1]}: segment {number}: expected USEABLE_START_TIME at or "
                        "before USEABLE_STOP_TIME, found it after")
            if start < date(segment, "START_TIME") or stop > date(segment, "STOP_TIME"):
                key = "USEABLE_START_TIME" if start < date(segment, "START_TIME") else "USEABLE_STOP_TIME"
                return (f"{path}:{keys[key][1]}: segment {number}: expected the useable window inside START_TIME .. "
                        f"STOP_TIME, found {key} outside")
        else:
            start, stop = date(segment, "START_TIME"), date(segment, "STOP_TIME")
        if previous_stop is not None and start < previous_stop:
            return (f"{path}:{segment.line}: segment {number}: expected it to start at or after the end of segment "
                    f"{number - 1} (segments in time order, not overlapping, CCSDS 502.0-B), found it earlier")
        previous_stop = stop
    return None


def _reason(exc: Exception) -> str:
    return str(exc).replace("not a", "a text that is not a", 1) if str(exc).startswith("not a") else str(exc)


def _time_system_message(path: Path, entry, number: int) -> str:
    value, line = entry
    return (f"{path}:{line}: segment {number}: expected TIME_SYSTEM {', '.join(timescales.TIME_SYSTEMS)}, found "
            f"{shown(value)} (UT1, TCB, TCG, MET and spacecraft clocks need data an OEM does not carry: "
            "convert the epochs to one of those)")
