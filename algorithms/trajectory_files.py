"""Spacecraft trajectory files as fcp reads them: the bound on their size, how they are opened,
and the CSV trajectories (:func:`read_trajectory_csv`).

The bound and the opening are shared with the CCSDS OEM trajectories of
:mod:`fcp.algorithms.oem_trajectory`; :mod:`fcp.algorithms.ephemerides` samples both on an arc,
and its names for them (``read_trajectory_csv``, ``Trajectory``, ``max_trajectory_bytes``...) are
importable from there as before.
"""
from __future__ import annotations

import csv
import math
import os
import re
import stat
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fcp.algorithms._ephemerides_time import utc_to_tdb_seconds
from fcp.algorithms.errors import AlgorithmInputError

#: Bound on the size of a trajectory file (bytes): a year at 60 s is about 35 MB of CSV.
DEFAULT_MAX_TRAJECTORY_BYTES = 256 * 2**20
MAX_TRAJECTORY_SIZE_ENV = "FCP_MAX_TRAJECTORY_SIZE"


def max_trajectory_bytes() -> int:
    """``$FCP_MAX_TRAJECTORY_SIZE`` (bytes, or with a K/M/G suffix) if set, else the default."""
    text = os.environ.get(MAX_TRAJECTORY_SIZE_ENV, "").strip()
    if not text:
        return DEFAULT_MAX_TRAJECTORY_BYTES
    match = re.fullmatch(r"(\d+)([kKmMgG]?)", text)
    if not match:
        raise AlgorithmInputError(
            f"{MAX_TRAJECTORY_SIZE_ENV}: expected a size such as 512M or 1073741824, got {text!r}")
    return int(match.group(1)) * 1024 ** " KMG".index(match.group(2).upper() or " ")


def open_trajectory(path: Path, max_bytes: int):
    """The file opened for reading if it is a regular file within ``max_bytes``.

    Opened non-blocking and checked on the descriptor: a FIFO would block the read forever, a
    device (/dev/zero) never ends."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        raise AlgorithmInputError(
            f"{path}: expected a readable trajectory file (CSV or CCSDS OEM), got {exc.strerror or exc} "
            "(check the path)") from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):
        os.close(fd)
        what = ("a directory" if stat.S_ISDIR(info.st_mode) else "a FIFO (named pipe)"
                if stat.S_ISFIFO(info.st_mode) else "a device or special file")
        raise AlgorithmInputError(
            f"{path}: expected a regular trajectory file (CSV or CCSDS OEM), got {what} (give the path of the file)")
    if info.st_size > max_bytes:
        os.close(fd)
        raise AlgorithmInputError(too_large(path, info.st_size, max_bytes))
    if hasattr(os, "set_blocking"):
        os.set_blocking(fd, True)
    return os.fdopen(fd, "rb")


def too_large(path, size: int | None, max_bytes: int) -> str:
    found = f"{size} bytes" if size is not None else "more"
    return (f"{path}: expected a trajectory file of at most {max_bytes} bytes, got {found} (sample the "
            f"trajectory on the arc's grid only, or raise the bound with {MAX_TRAJECTORY_SIZE_ENV}=SIZE)")


# --------------------------------------------------------------------------------------------
# Spacecraft trajectory from a CSV file
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Trajectory:
    """A spacecraft trajectory, heliocentric J2000 equatorial.

    Attributes
    ----------
    tdb_s : ndarray, shape (N,), s
        TDB seconds since J2000, strictly increasing.
    sc_helio_km : ndarray, shape (N, 3), km
        S/C position w.r.t. the centre of the Sun.
    source : str
        Where it came from (file path), for messages and reports.
    """

    tdb_s: np.ndarray
    sc_helio_km: np.ndarray
    source: str = ""


_CSV_COLUMNS = ("x_km", "y_km", "z_km")
_CSV_TIME_COLUMNS = ("utc", "tdb_s")


def read_trajectory_csv(path, max_bytes: int | None = None) -> Trajectory:
    """Read a spacecraft trajectory: position w.r.t. the SUN (heliocentric), J2000 equatorial, km.

    Format: a header ``utc,x_km,y_km,z_km`` (ISO 8601 UTC with Z) or ``tdb_s,x_km,y_km,z_km``
    (TDB seconds since J2000), then one row per time.  Blank lines and lines starting with ``#``
    are ignored.  Times must be strictly increasing (no duplicates), values finite, at least two
    rows.  The file must be a regular file of at most ``max_bytes`` (default
    :func:`max_trajectory_bytes`); it is read line by line.

    Messages name the line and the column but never quote the file's content: the path comes from
    a procedure parameter and could name any file readable by the operator.

    Returns
    -------
    Trajectory

    Raises
    ------
    AlgorithmInputError
        With ``file:line:`` in front of what was expected, what was found and how to fix it.
    """
    path = Path(path)
    limit = max_trajectory_bytes() if max_bytes is None else int(max_bytes)
    lines, times, xyz = [], [], []
    header = None
    total = 0
    with open_trajectory(path, limit) as handle:
        for number, raw in enumerate(handle, start=1):
            total += len(raw)
            if total > limit:
                raise AlgorithmInputError(too_large(path, None, limit))
            try:
                line = raw.decode("utf-8-sig" if number == 1 else "utf-8")
            except UnicodeDecodeError:
                raise AlgorithmInputError(
                    f"{path}:{number}: expected UTF-8 text CSV, got undecodable bytes (export it as "
                    "CSV)") from None
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            fields = [f.strip() for f in next(csv.reader([line]))]
            if header is None:
                header = tuple(fields)
                if len(header) != 4 or header[0] not in _CSV_TIME_COLUMNS or header[1:] != _CSV_COLUMNS:
                    raise AlgorithmInputError(
                        f"{path}:{number}: expected the header 'utc,x_km,y_km,z_km' or "
                        f"'tdb_s,x_km,y_km,z_km', found a first row of {len(header)} field{'s' if len(header) != 1 else ''} with other "
                        "names (positions are heliocentric J2000 equatorial in km; rename the columns)")
                continue
            where = f"{path}:{number}"
            if len(fields) != 4:
                raise AlgorithmInputError(
                    f"{where}: expected 4 fields ({','.join(header)}), found {len(fields)} (one time "
                    "and three coordinates per row)")
            if header[0] == "utc":
                try:
                    times.append(utc_to_tdb_seconds(fields[0]))
                except AlgorithmInputError:
                    raise AlgorithmInputError(
                        f"{where}: expected an ISO 8601 UTC time with Z in column utc (such as "
                        "2020-01-05T07:48:00Z, on or after 1972), found a cell that is not one") from None
            else:
                times.append(_csv_float(fields[0], "tdb_s", where))
            xyz.append([_csv_float(f, c, where) for f, c in zip(fields[1:], _CSV_COLUMNS)])
            lines.append(number)
    if header is None:
        raise AlgorithmInputError(
            f"{path}: expected a header 'utc,x_km,y_km,z_km' or 'tdb_s,x_km,y_km,z_km', found an "
            "empty file")
    if len(times) < 2:
        raise AlgorithmInputError(
            f"{path}: expected at least 2 trajectory rows, found {len(times)} (give the "
            "trajectory over the whole ephemerides window)")
    tdb = np.array(times)
    steps = np.diff(tdb)
    for k in np.flatnonzero(steps <= 0.0):
        previous, current = lines[k], lines[k + 1]
        if steps[k] == 0.0:
            raise AlgorithmInputError(
                f"{path}:{current}: expected strictly increasing times, found the time of line "
                f"{previous} again (remove one of the two rows)")
        raise AlgorithmInputError(
            f"{path}:{current}: expected strictly increasing times, found a time before that of "
            f"line {previous} (sort the rows by time)")
    return Trajectory(tdb, np.array(xyz, dtype=float), str(path))


def _csv_float(text: str, column: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        found = "an empty cell" if not text else "a cell that is not a number"
        raise AlgorithmInputError(f"{where}: expected a number in column {column}, found {found}") from None
    if not math.isfinite(value):
        raise AlgorithmInputError(
            f"{where}: expected a finite number in column {column}, found NaN or infinity "
            "(fill the gap or remove the row)")
    return value
