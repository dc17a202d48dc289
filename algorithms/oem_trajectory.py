"""Spacecraft trajectories from CCSDS Orbit Ephemeris Messages (OEM, CCSDS 502.0-B-2), KVN or XML.

A flight dynamics team hands the trajectory over as an OEM: one or more segments, each with its
metadata (``CENTER_NAME``, ``REF_FRAME``, ``TIME_SYSTEM``, ``START_TIME``/``STOP_TIME``, the optional
``USEABLE_START_TIME``/``USEABLE_STOP_TIME`` and ``INTERPOLATION``/``INTERPOLATION_DEGREE``) and its
state vectors ``EPOCH X Y Z X_DOT Y_DOT Z_DOT [X_DDOT Y_DDOT Z_DDOT]`` in km and km/s.

Reading
    The file is read by the ``oem`` package (B. Sease, MIT): it checks the message against the
    standard (keywords, required metadata, one TIME_SYSTEM and one object per message, epochs in
    order, useable windows inside START/STOP and not overlapping) and parses the state values.
    Epochs are *not* taken from its astropy ``Time`` objects: their text goes through the one date
    parser of fcp (:func:`fcp.algorithms.timescales.parse_calendar` and ``tdb_seconds``), so that an
    OEM date and a TM or parameter date agree on leap seconds and on TAI - UTC.  A light scan of the
    text beside it gives the line of every segment, keyword and state for the messages (the reader
    names none for most of its errors).
Interpolation
    As the segment's metadata says, in TDB seconds (the TDB - TT periodic term, 1.7 ms over a year,
    changes no interpolant by more than a micrometre): ``LAGRANGE`` of degree d over the d + 1 states
    nearest the date (barycentric form on a time scaled to [0, 1], so the degree costs no precision),
    ``HERMITE`` of degree d over ceil((d + 1) / 2) states with their velocities (degree 2n - 1 from n
    states), ``LINEAR`` between the two states around the date.  Never across two segments, never
    outside a segment's useable window or its states (no extrapolation).  A segment without
    ``INTERPOLATION`` is used at its own epochs only.  The reader's own interpolator (``segment(epoch)``)
    gives the same positions to 1e-6 km (tests/algorithms/test_oem_trajectory.py) but costs 1.7 ms a date
    through astropy, a quarter of an hour for an arc of a year at 60 s; the one here, vectorised,
    1.1 us a date (bench/bench_oem_interpolation.py).
Units
    Positions km, velocities km/s, times TDB seconds since J2000 (2000-01-01T12:00:00 TDB).

Messages never quote the file's content except metadata values that are short plain identifiers
(a frame or a centre name): the path comes from a procedure parameter.

This module is the subject's entry point (the segments, reading, interpolation); the scanning of
the file's lines and the messages locating an error at its line are :mod:`fcp.algorithms._oem_scan`.
"""
from __future__ import annotations

import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fcp.algorithms import timescales
from fcp.algorithms._oem_scan import (_ScannedSegment, _locate, _reason, _scan_kvn, _scan_xml, _time_system_message,
                                      shown)
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.trajectory_files import max_trajectory_bytes, open_trajectory, too_large

__all__ = [
    "MAX_INTERPOLATION_DEGREE", "OemSegment", "OemTrajectory", "is_oem", "read_oem", "interpolate",
    "lagrange_interpolate", "hermite_interpolate", "shown",
]

#: Highest INTERPOLATION_DEGREE accepted: beyond it, equally spaced Lagrange nodes amplify the noise
#: of the states by more than ~500 (Lebesgue constant of 16 nodes), and a degree of 10^9 in a file
#: must not decide how much memory a run takes.
MAX_INTERPOLATION_DEGREE = 15
#: A requested date within this of a state epoch takes that state as it is (s), in a segment without
#: INTERPOLATION: the rule of the CSV files.
EXACT_S = 1e-3
#: The same in a segment that interpolates: 1 us (30 um at 30 km/s), so that a file on the arc's grid
#: gives its states bit for bit, and a date a millisecond off is interpolated, not rounded to a state.
EXACT_INTERPOLATED_S = 1e-6
#: How far past its window's ends a segment is still used (s), as the CSV's 1 ms: the arc's grid
#: counts TDB seconds, a UTC or TT file's dates drift from it by up to 28 us a day (the TDB - TT
#: periodic term), so an arc ending on a file's last state may end microseconds past it.  The
#: interpolant over that millisecond beyond the last state moves by micrometres.
WINDOW_EDGE_S = 1e-3
_INTERPOLATIONS = ("LAGRANGE", "HERMITE", "LINEAR")
_COMPRESSED = {b"\x1f\x8b": "gzip", b"BZh": "bzip2", b"\xfd7zXZ\x00": "xz", b"\x5d\x00\x00": "lzma"}
_CHUNK = 4096  # requested dates interpolated at once: bounds the (dates, nodes, nodes) work arrays


@dataclass(frozen=True)
class OemSegment:
    """One ephemeris data segment of an OEM.

    Attributes
    ----------
    number : int
        1 for the first segment of the file.
    line : int
        Line of its ``META_START`` (KVN) or ``<segment>`` (XML).
    center, ref_frame, time_system : str
        ``CENTER_NAME``, ``REF_FRAME``, ``TIME_SYSTEM`` as written (upper case, stripped).
    tdb_s : ndarray, shape (N,), s
        Epochs of the states, TDB seconds since J2000, strictly increasing.
    position_km : ndarray, shape (N, 3), km
    velocity_km_s : ndarray, shape (N, 3), km/s
    state_lines : ndarray of int, shape (N,)
        Line of each state in the file.
    start_tdb_s, stop_tdb_s : float
        Where the segment may be used: its useable window (``START_TIME``/``STOP_TIME`` without
        one) intersected with its first and last states.
    window : str
        That window as the file writes it, for messages.
    interpolation : str or None
        ``LAGRANGE``, ``HERMITE``, ``LINEAR``, or None (the segment is used at its epochs only).
    degree : int or None
        ``INTERPOLATION_DEGREE``.
    """

    number: int
    line: int
    center: str
    ref_frame: str
    time_system: str
    tdb_s: np.ndarray
    position_km: np.ndarray
    velocity_km_s: np.ndarray
    state_lines: np.ndarray
    start_tdb_s: float
    stop_tdb_s: float
    window: str
    interpolation: str | None
    degree: int | None

    @property
    def where(self) -> str:
        return f"segment {self.number} (line {self.line})"

    @property
    def tolerance_s(self) -> float:
        """How close to a state a date counts as on it, s."""
        return EXACT_S if self.interpolation is None else EXACT_INTERPOLATED_S

    @property
    def nodes(self) -> int:
        """States the interpolation uses around a date."""
        if self.interpolation == "HERMITE":
            return (int(self.degree) + 2) // 2
        if self.interpolation == "LINEAR":
            return 2
        return int(self.degree) + 1 if self.degree is not None else 1


@dataclass(frozen=True)
class OemTrajectory:
    """An OEM as fcp uses it: ``segments`` (tuple of :class:`OemSegment`), ``source`` (path),
    ``encoding`` (``KVN`` or ``XML``), ``version`` (``CCSDS_OEM_VERS``)."""

    source: str
    encoding: str
    version: str
    segments: tuple[OemSegment, ...]

    def covered(self, tdb_s: float | None = None) -> str:
        """The useable windows of the segments, for messages: all of them up to six, else the two
        around ``tdb_s`` and the first and the last."""
        shown = list(range(len(self.segments)))
        if len(shown) > 6:
            after = next((k for k, s in enumerate(self.segments) if s.start_tdb_s > (tdb_s or -np.inf)), len(shown))
            shown = sorted({0, max(after - 1, 0), min(after, len(shown) - 1), len(shown) - 1})
        parts, last = [], -1
        for k in shown:
            if k > last + 1:
                parts.append(f"{k - last - 1} more segment{'s' if k - last - 1 > 1 else ''}")
            parts.append(f"{self.segments[k].where} from {self.segments[k].window}")
            last = k
        return "; ".join(parts)


# --------------------------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------------------------

def is_oem(head: bytes) -> bool:
    """Whether a file starting with ``head`` is an OEM (KVN ``CCSDS_OEM_VERS`` or XML) rather than
    a trajectory CSV."""
    text = head.lstrip(b"\xef\xbb\xbf \t\r\n")
    return text.startswith(b"CCSDS_OEM_VERS") or text.startswith(b"<") \
        or any(head.startswith(magic) for magic in _COMPRESSED)


def read_oem(path, max_bytes: int | None = None) -> OemTrajectory:
    """Read a CCSDS OEM (KVN or XML) trajectory file.

    The file must be a regular file of at most ``max_bytes`` (default
    ``ephemerides.max_trajectory_bytes()``, ``$FCP_MAX_TRAJECTORY_SIZE``), not compressed, in one of
    the time systems of :data:`fcp.algorithms.timescales.TIME_SYSTEMS`.  Frames and centres are not
    checked here (the caller knows what it needs: :func:`fcp.algorithms.ephemerides.trajectory_arc`).

    Raises
    ------
    AlgorithmInputError
        Naming the file, the line and what was expected.
    """
    path = Path(path)
    limit = max_trajectory_bytes() if max_bytes is None else int(max_bytes)
    with open_trajectory(path, limit) as handle:
        data = handle.read(limit + 1)
    if len(data) > limit:
        raise AlgorithmInputError(too_large(path, None, limit))
    for magic, kind in _COMPRESSED.items():
        if data.startswith(magic):
            raise AlgorithmInputError(
                f"{path}: expected an OEM as text (KVN or XML), found a {kind}-compressed file (decompress "
                f"it first: the size bound of trajectory files applies to the text)")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise AlgorithmInputError(
            f"{path}:{line}: expected ASCII text (CCSDS 502.0-B), found bytes that are not UTF-8") from None
    xml = text.lstrip().startswith("<")
    if xml and not text.startswith("<?xml"):
        raise AlgorithmInputError(
            f"{path}:1: expected the XML declaration <?xml version=\"1.0\" ...?> on the first line of an "
            "OEM in XML (NDM/XML, CCSDS 505.0-B)")
    scanned = _scan_xml(path, data) if xml else _scan_kvn(text)
    message = _read_with_library(data.removeprefix(b"\xef\xbb\xbf"), path.suffix)  # the reader takes no BOM
    if isinstance(message, str):
        raise AlgorithmInputError(_locate(path, message, scanned, xml))
    values = [np.array([np.concatenate([s.position, s.velocity]) for s in segment.states], dtype=float).reshape(-1, 6)
              for segment in message.segments]
    if len(values) != len(scanned) or any(len(s.rows) != len(v) for s, v in zip(scanned, values)):
        raise AlgorithmInputError(
            f"{path}: the segments and states fcp finds in the file do not match those the OEM reader "
            "finds (report this file to the fcp maintainers)")
    segments = tuple(_segment(path, k + 1, s, v) for k, (s, v) in enumerate(zip(scanned, values)))
    return OemTrajectory(str(path), "XML" if xml else "KVN", str(message.version), segments)


def _read_with_library(data: bytes, suffix: str):
    """The ``oem`` reader's message, or its error text (str).

    The reader opens files by name: it is given a private copy of the bytes fcp checked and
    scanned, so that both read the same content (a file replaced meanwhile, by a FIFO say, cannot
    reach it).  Its warnings (an unsupported TIME_SYSTEM) are dropped: fcp checks the time system
    itself, by name.  astropy never downloads a leap-second table during the read."""
    import tempfile

    import oem
    from astropy.utils import iers

    ending = suffix if re.fullmatch(r"\.[A-Za-z0-9]{1,8}", suffix) else ""
    with tempfile.TemporaryDirectory(prefix="fcp-oem-") as folder:
        copy = Path(folder) / f"trajectory{ending}"
        copy.write_bytes(data)
        with warnings.catch_warnings(), iers.conf.set_temp("auto_download", False):
            warnings.simplefilter("ignore")
            try:
                return oem.OrbitEphemerisMessage.open(str(copy))
            except Exception as exc:  # the reader raises ValueError, KeyError, ParseError, IndexError ...
                return f"{type(exc).__name__}: {exc}"


def _segment(path: Path, number: int, scanned: _ScannedSegment, states: np.ndarray) -> OemSegment:
    keys = scanned.keys
    system = keys["TIME_SYSTEM"][0].upper()
    if system not in timescales.TIME_SYSTEMS:
        raise AlgorithmInputError(_time_system_message(path, keys["TIME_SYSTEM"], number))

    def date(key: str) -> float:
        value, line = keys[key]
        try:
            return timescales.tdb_seconds(timescales.parse_calendar(value, system), system)
        except timescales.UtcError as exc:
            raise AlgorithmInputError(f"{path}:{line}: expected {key} in {system} as a CCSDS time, found {_reason(exc)}") from None

    lines = np.array([line for line, _ in scanned.rows], dtype=int)
    dates = []
    for line, epoch in scanned.rows:
        try:
            dates.append(timescales.parse_calendar(epoch, system))
        except timescales.UtcError as exc:
            raise AlgorithmInputError(
                f"{path}:{line}: expected the state's EPOCH in {system} as a CCSDS time, found {_reason(exc)}") from None
    try:
        tdb = timescales.tdb_seconds_array(dates, system)
    except timescales.UtcError:  # a UTC date before 1972: find its line
        for (line, _), date_k in zip(scanned.rows, dates):
            try:
                timescales.tdb_seconds(date_k, system)
            except timescales.UtcError as exc:
                raise AlgorithmInputError(
                    f"{path}:{line}: expected the state's EPOCH in {system} as a CCSDS time, found {_reason(exc)}") from None
        raise
    for k in np.flatnonzero(np.diff(tdb) <= 0.0):  # the reader compares the texts; a leap second or a day-of-year date is only ordered here
        raise AlgorithmInputError(
            f"{path}:{lines[k + 1]}: expected epochs increasing within segment {number}, found one not after "
            f"that of line {lines[k]}")
    if not np.all(np.isfinite(states)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(states), axis=1))[0])
        raise AlgorithmInputError(f"{path}:{lines[bad]}: expected finite position and velocity, found NaN or infinity")
    useable = "USEABLE_START_TIME" in keys
    first_key, last_key = ("USEABLE_START_TIME", "USEABLE_STOP_TIME") if useable else ("START_TIME", "STOP_TIME")
    start, stop = max(date(first_key), float(tdb[0])), min(date(last_key), float(tdb[-1]))
    window = (f"{keys[first_key][0]} to {keys[last_key][0]} {system}" + (" (useable window)" if useable else ""))
    if date(first_key) < float(tdb[0]) or date(last_key) > float(tdb[-1]):  # never extrapolated
        window += f", states only from {timescales.format_in_system(tdb[0], system)} to {timescales.format_in_system(tdb[-1], system)}"
    interpolation = degree = None
    if "INTERPOLATION" in keys:
        value, line = keys["INTERPOLATION"]
        interpolation = value.upper()
        if interpolation not in _INTERPOLATIONS:
            raise AlgorithmInputError(
                f"{path}:{line}: segment {number}: expected INTERPOLATION {', '.join(_INTERPOLATIONS)}, found "
                f"{shown(value)} (ask for the trajectory with one of those, or sampled on the arc's grid)")
        value, line = keys["INTERPOLATION_DEGREE"]
        try:
            degree = int(value)
        except ValueError:
            degree = -1
        if not 1 <= degree <= MAX_INTERPOLATION_DEGREE:
            raise AlgorithmInputError(
                f"{path}:{line}: segment {number}: expected INTERPOLATION_DEGREE an integer from 1 to "
                f"{MAX_INTERPOLATION_DEGREE}, found {shown(value) if degree == -1 else degree}")
    return OemSegment(number, scanned.line, keys["CENTER_NAME"][0].strip().upper(), keys["REF_FRAME"][0].strip().upper(),
                      system, tdb, states[:, :3].copy(), states[:, 3:6].copy(), lines, start, stop, window,
                      interpolation, degree)


# --------------------------------------------------------------------------------------------
# Interpolation
# --------------------------------------------------------------------------------------------

def lagrange_interpolate(t_nodes, values, t) -> np.ndarray:
    """Lagrange interpolant through ``(t_nodes[i, j], values[i, j])`` at ``t[i]``, row by row.

    Barycentric form on times scaled to [0, 1] per row (x = (t - t_0) / (t_last - t_0)), so that a
    degree of 15 on dates 1e8 s from J2000 loses no digit.

    Parameters
    ----------
    t_nodes : array_like, shape (M, k), s, distinct in each row
    values : array_like, shape (M, k, D)
    t : array_like, shape (M,), s

    Returns
    -------
    ndarray, shape (M, D)
    """
    t_nodes, values, t = np.asarray(t_nodes, float), np.asarray(values, float), np.asarray(t, float)
    origin, span = t_nodes[:, :1], t_nodes[:, -1:] - t_nodes[:, :1]
    x, at = (t_nodes - origin) / span, (t[:, None] - origin) / span
    difference = x[:, :, None] - x[:, None, :]  # x_j - x_m
    k = x.shape[1]
    difference[:, np.arange(k), np.arange(k)] = 1.0
    weights = 1.0 / np.prod(difference, axis=2)
    offset = at - x
    hit = offset == 0.0
    offset[hit] = 1.0
    terms = weights / offset
    out = np.einsum("mk,mkd->md", terms, values) / np.sum(terms, axis=1)[:, None]
    rows, cols = np.nonzero(hit)
    out[rows] = values[rows, cols]
    return out


def hermite_interpolate(t_nodes, values, derivatives, t) -> np.ndarray:
    """Hermite interpolant (degree 2k - 1) through values and first derivatives at ``t_nodes``.

    ``H(t) = sum_j [1 - 2 (x - x_j) l_j'(x_j)] l_j(x)^2 y_j + (x - x_j) l_j(x)^2 y'_j`` with the
    Lagrange basis l_j on times scaled to [0, 1] per row (x = (t - t_0) / h, so y'_j = h dy/dt).

    Parameters
    ----------
    t_nodes : array_like, shape (M, k), s
    values, derivatives : array_like, shape (M, k, D); derivatives per second
    t : array_like, shape (M,), s

    Returns
    -------
    ndarray, shape (M, D)
    """
    t_nodes, t = np.asarray(t_nodes, float), np.asarray(t, float)
    values, derivatives = np.asarray(values, float), np.asarray(derivatives, float)
    origin, span = t_nodes[:, :1], t_nodes[:, -1:] - t_nodes[:, :1]
    if t_nodes.shape[1] == 1:  # one state: its first-order Taylor expansion (degree 1)
        return values[:, 0] + (t - t_nodes[:, 0])[:, None] * derivatives[:, 0]
    x, at = (t_nodes - origin) / span, (t[:, None] - origin) / span
    k = x.shape[1]
    difference = x[:, :, None] - x[:, None, :]  # x_j - x_m
    eye = np.eye(k, dtype=bool)
    difference[:, eye] = 1.0
    factors = (at[:, :, None] - x[:, None, :]) / difference  # (x - x_m) / (x_j - x_m)
    factors[:, eye] = 1.0
    basis = np.prod(factors, axis=2)  # l_j(x)
    inverse = 1.0 / difference
    inverse[:, eye] = 0.0
    slope = np.sum(inverse, axis=2)  # l_j'(x_j)
    offset = at - x
    square = basis**2
    value_weight = (1.0 - 2.0 * offset * slope) * square
    slope_weight = offset * square * span
    return np.einsum("mk,mkd->md", value_weight, values) + np.einsum("mk,mkd->md", slope_weight, derivatives)


def interpolate(segment: OemSegment, tdb_s, describe) -> np.ndarray:
    """Positions (N, 3), km, of ``segment`` at ``tdb_s`` (all inside its window), as its metadata says.

    ``describe(k)`` names the k-th requested date for a message."""
    t = np.asarray(tdb_s, dtype=float)
    out = np.empty((t.size, 3))
    epochs = segment.tdb_s
    after = np.minimum(np.searchsorted(epochs, t), epochs.size - 1)
    before = np.maximum(after - 1, 0)
    pick = np.where(np.abs(epochs[before] - t) <= np.abs(epochs[after] - t), before, after)
    exact = np.abs(epochs[pick] - t) <= segment.tolerance_s
    out[exact] = segment.position_km[pick[exact]]
    todo = np.flatnonzero(~exact)
    if todo.size == 0:
        return out
    if segment.interpolation is None:
        raise AlgorithmInputError(
            f"{segment.where}: no state at {describe(int(todo[0]))} and no INTERPOLATION in its metadata "
            "(give INTERPOLATION and INTERPOLATION_DEGREE, or states on the arc's grid)")
    k = segment.nodes
    if epochs.size < k:
        raise AlgorithmInputError(
            f"{segment.where}: {segment.interpolation} of degree {segment.degree} needs {k} states around a date, "
            f"the segment has {epochs.size} (give more states or a lower INTERPOLATION_DEGREE)")
    interval = np.clip(np.searchsorted(epochs, t[todo], side="right") - 1, 0, epochs.size - 2)
    first = np.clip(interval - (k - 1) // 2, 0, epochs.size - k)
    for lo in range(0, todo.size, _CHUNK):
        rows = todo[lo: lo + _CHUNK]
        index = first[lo: lo + _CHUNK, None] + np.arange(k)
        if segment.interpolation == "HERMITE":
            out[rows] = hermite_interpolate(epochs[index], segment.position_km[index],
                                            segment.velocity_km_s[index], t[rows])
        else:
            out[rows] = lagrange_interpolate(epochs[index], segment.position_km[index], t[rows])
    return out

