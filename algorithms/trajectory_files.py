"""Trajectory files as fcp reads them: the bound on their size and how they are opened.

Shared by the CSV trajectories of :mod:`fcp.algorithms.ephemerides` and the CCSDS OEM of
:mod:`fcp.algorithms.oem_trajectory` (both importable from ephemerides as before).
"""
from __future__ import annotations

import os
import re
import stat
from pathlib import Path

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
