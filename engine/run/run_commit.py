"""Committing a run folder: the order of writes that makes a failed or killed run leave nothing
that holds a TC stack, and every archived run a folder (the failure semantics of docs/operators.md).

1. ``.<out>.partial-<pid>/`` is created beside ``--out`` with a marker file ``.fcp-uncommitted``
   (pid, host; later the archive and run number); the report, checklists and plots are rendered
   into it and the stack last, under names no tool takes for a stack
   (``uncommitted.stack-json.part``, ``uncommitted.stack-text.part``); every file and the folder
   are fsynced.
2. The archive row is written ``pending`` (not a run yet).
3. The folder is renamed to ``--out``, refusing (never replacing) an ``--out`` that appeared in
   the meantime; the parent folder is fsynced.
4. Last moment to roll back: a SIGINT/SIGTERM held since step 2 undoes everything now (exit 130
   or 143). The row becomes ``committed``: from here the run counts.
5. The stack files take their names ``tc_stack.json``, ``tc_stack.txt``, the marker goes, the
   folder is fsynced, the row becomes ``complete``.

Any failure before step 4 (the archive corrupted or locked past its busy timeout, a full disk, a
signal) removes the partial or renamed folder and marks the row ``interrupted``: exit != 0 never
leaves a stack.  A process killed outright (kill -9) is cleaned up by the next ``fcp run`` (and
``fcp history``/``show``): :func:`sweep` removes partial folders and marked folders of dead
processes beside its own ``--out``, and the ``fcp-run-<pid>-*`` temporary folders of dead
processes; :func:`resolve_unfinished` removes the folders of the ``pending`` rows of dead processes
(marking them ``interrupted``) and finishes step 5 for their ``committed`` rows.

Test hook (for tests/run/test_run_lifecycle.py only, never set in operations): with
``FCP_TEST_PAUSE_AT=<point>`` the process prints ``fcp test hook: paused at <point> (pid N)`` on
stderr and waits there up to ``FCP_TEST_PAUSE_S`` seconds (default 30), until a signal, or until the
file ``FCP_TEST_RESUME_FILE`` exists, so that a test can kill it, or break something, at a known
moment. Points: ``partial`` (marker written, nothing rendered),
``rendered`` (stack file written, before the archive), ``pending``, ``renamed``, ``committed``,
``returned`` (the folder committed, the temporary folder of the run not yet removed),
``done`` (the run printed, the command about to return).
"""
from __future__ import annotations

import ctypes
import ctypes.util
import errno
import json
import os
import re
import shutil
import socket
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

from fcp.run import interrupts
from fcp.errors import ArchiveError, InvalidInput, Problem

MARKER = ".fcp-uncommitted"
UNCOMMITTED = {"tc_stack.json": "uncommitted.stack-json.part", "tc_stack.txt": "uncommitted.stack-text.part"}
_PARTIAL = re.compile(r"^\.(?P<name>.+)\.partial-(?P<pid>\d+)$")
_TEMP = re.compile(r"^fcp-run-(?P<pid>\d+)-")


def pause(point: str) -> None:
    """The test hook (module docstring)."""
    if os.environ.get("FCP_TEST_PAUSE_AT") != point:
        return
    sys.stderr.write(f"fcp test hook: paused at {point} (pid {os.getpid()})\n")
    sys.stderr.flush()
    deadline = time.monotonic() + float(os.environ.get("FCP_TEST_PAUSE_S", "30"))
    resume = os.environ.get("FCP_TEST_RESUME_FILE")
    while time.monotonic() < deadline and interrupts.pending() is None and not (resume and os.path.exists(resume)):
        time.sleep(0.02)


# -- processes, files -------------------------------------------------------------------------------
def process_alive(pid: int | None, host: str | None = None) -> bool:
    """Whether ``pid`` may still be running (a process of another host is assumed alive)."""
    if pid is None or (host is not None and host != socket.gethostname()):
        return True
    if pid == os.getpid() or os.name == "nt":  # Windows: os.kill(pid, 0) would stop the process
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _fsync(path: Path, directory: bool = False) -> None:
    fd = os.open(path, os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if directory else 0))
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def fsync_tree(root: Path) -> None:
    """fsync every file and folder under ``root``, ``root`` last."""
    for folder, _, files in os.walk(root, topdown=False):
        for name in files:
            _fsync(Path(folder) / name)
        _fsync(Path(folder), directory=True)


def fsync_dir(path: Path) -> None:
    try:
        _fsync(path, directory=True)
    except OSError:  # some file systems (and Windows) cannot fsync a folder: the rename stands
        pass


_libc = None


def rename_noreplace(source: Path, target: Path) -> None:
    """Rename ``source`` to ``target``, raising FileExistsError if ``target`` exists (a folder, a
    file or a dangling link), atomically on Linux (renameat2 RENAME_NOREPLACE); elsewhere the test
    and the rename are two steps (POSIX rename would replace an empty folder)."""
    global _libc
    if sys.platform.startswith("linux"):
        if _libc is None:
            _libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        renameat2 = getattr(_libc, "renameat2", None)
        if renameat2 is not None:
            at_fdcwd, rename_noreplace_flag = -100, 1
            if renameat2(at_fdcwd, os.fsencode(source), at_fdcwd, os.fsencode(target), rename_noreplace_flag) == 0:
                return
            code = ctypes.get_errno()
            if code not in (errno.ENOSYS, errno.EINVAL):  # EINVAL: the file system lacks the flag
                raise OSError(code, os.strerror(code), str(target))
    if os.path.lexists(target):
        raise FileExistsError(errno.EEXIST, os.strerror(errno.EEXIST), str(target))
    os.rename(source, target)


def cannot_write(out: Path, exc: OSError) -> InvalidInput:
    reason = exc.strerror or str(exc)
    where = f" ({exc.filename})" if exc.filename and Path(str(exc.filename)) != Path(out) else ""
    return InvalidInput(f"cannot write {out}: {reason}{where}",
                        hint="choose another --out (a folder that does not exist, on a writable file system with room)")


def refuse_existing(out: Path) -> None:
    if os.path.islink(out) and not out.exists():
        raise InvalidInput(Problem(str(out), None, None, f"the output folder already exists as a symbolic link to "
                                   f"{os.readlink(out)}, which does not exist: choose another --out or remove the link"))
    if os.path.lexists(out):
        raise InvalidInput(Problem(str(out), None, None, "the output folder already exists: choose another --out or remove it"))


# -- markers and finalisation ---------------------------------------------------------------------
def write_marker(folder: Path, **info) -> None:
    path = folder / MARKER
    with open(path, "w", encoding="utf-8") as stream:
        json.dump({"pid": os.getpid(), "host": socket.gethostname(), **info}, stream, sort_keys=True)
        stream.flush()
        os.fsync(stream.fileno())


def read_marker(folder: Path) -> dict | None:
    try:
        data = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def finalise(folder: Path) -> None:
    """Step 5: the stack files take their final names, the marker goes."""
    for final, uncommitted in UNCOMMITTED.items():
        if (folder / uncommitted).exists():
            os.rename(folder / uncommitted, folder / final)
    if (folder / MARKER).exists():
        os.unlink(folder / MARKER)
    fsync_dir(folder)


# -- cleaning up after dead processes -------------------------------------------------------------
def _archive_at(path: str | None):
    from fcp.run.archive import RunArchive

    return RunArchive(path) if path else None


def _settle_folder(folder: Path, marker: dict) -> None:
    """A renamed folder whose (dead) process did not finalise it: finish it if its archive row is
    committed, else remove it."""
    archive = _archive_at(marker.get("archive"))
    state = None
    if archive is not None and marker.get("run_id") is not None:
        try:
            state = archive.state(int(marker["run_id"]))
        except ArchiveError:
            return  # cannot tell: leave it for a later run rather than guess
    if state in ("committed", "complete"):
        finalise(folder)
        if state == "committed":
            archive.set_state(int(marker["run_id"]), "complete")
        return
    shutil.rmtree(folder, ignore_errors=True)
    if state == "pending":
        archive.set_state(int(marker["run_id"]), "interrupted")


def sweep(parent: Path) -> None:
    """Remove what dead fcp processes left in ``parent``: partial folders, and renamed folders
    still marked uncommitted (finished instead when their archive row says they were committed)."""
    try:
        entries = list(os.scandir(parent))
    except OSError:
        return
    for entry in entries:
        try:
            if not entry.is_dir(follow_symlinks=False):
                continue
            match = _PARTIAL.match(entry.name)
            if match:
                if not process_alive(int(match["pid"]), (read_marker(Path(entry.path)) or {}).get("host")):
                    shutil.rmtree(entry.path, ignore_errors=True)
                continue
            marker = read_marker(Path(entry.path)) if os.path.exists(os.path.join(entry.path, MARKER)) else None
            if marker is not None and not process_alive(marker.get("pid"), marker.get("host")):
                _settle_folder(Path(entry.path), marker)
        except (OSError, ArchiveError):
            continue  # best effort: never fail a run because of another run's leftovers


def sweep_temp() -> None:
    """Remove the ``fcp-run-<pid>-*`` temporary folders of dead processes."""
    root = Path(tempfile.gettempdir())
    try:
        entries = list(os.scandir(root))
    except OSError:
        return
    for entry in entries:
        match = _TEMP.match(entry.name)
        if match and entry.is_dir(follow_symlinks=False) and not process_alive(int(match["pid"])):
            shutil.rmtree(entry.path, ignore_errors=True)


def resolve_unfinished(archive) -> None:
    """Settle the unfinished rows of dead processes: a ``pending`` row's folders are removed and the
    row marked ``interrupted``; a ``committed`` row's folder is finalised and the row ``complete``."""
    if not archive.path.exists():
        return
    for row in archive.unfinished():
        if process_alive(row.pid, row.host):
            continue
        if row.state == "committed":
            if row.output_dir and os.path.isdir(row.output_dir):
                finalise(Path(row.output_dir))
            archive.set_state(row.run_id, "complete")
            continue
        if row.partial_dir and _PARTIAL.match(Path(row.partial_dir).name):
            shutil.rmtree(row.partial_dir, ignore_errors=True)
        if row.output_dir and os.path.isdir(row.output_dir):
            marker = read_marker(Path(row.output_dir))
            if marker is not None and marker.get("run_id") == row.run_id:
                shutil.rmtree(row.output_dir, ignore_errors=True)
        archive.set_state(row.run_id, "interrupted")


# -- the commit -----------------------------------------------------------------------------------
def commit_run_folder(out: Path, render: Callable[[Path], None], archive=None, report: dict | None = None,
                      started_utc: str | None = None, ended_utc: str | None = None) -> tuple[Path, int | None]:
    """Render into a partial folder and commit it as ``out`` (steps 1–5 of the module docstring);
    with ``archive``, the run is recorded as it goes. Returns (folder, run number or None)."""
    out = Path(out)
    refuse_existing(out)
    parent = out.parent
    ancestor = parent
    while not os.path.lexists(ancestor) and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise InvalidInput(f"cannot write {out}: {ancestor} is not a folder",
                           hint="choose another --out (a folder that does not exist, on a writable file system with room)")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise cannot_write(out, exc) from None
    sweep(parent)
    partial = parent / f".{out.name}.partial-{os.getpid()}"
    run_id = None
    renamed = False
    try:
        try:
            if os.path.lexists(partial):  # left by a dead process that had our pid
                shutil.rmtree(partial)
            partial.mkdir()
            write_marker(partial)
            pause("partial")
            render(partial)
            fsync_tree(partial)
        except OSError as exc:
            raise cannot_write(out, exc) from None
        pause("rendered")
        with interrupts.deferred():
            if archive is not None:
                run_id = archive.begin(report, str(out.resolve()), started_utc, ended_utc, str(partial.resolve()))
                write_marker(partial, archive=str(archive.path.resolve()), run_id=run_id)
                pause("pending")
            try:
                rename_noreplace(partial, out)
            except FileExistsError:
                raise InvalidInput(f"cannot write {out}: it appeared while the run was being written (another "
                                   "process?); it was left as it is and nothing was written",
                                   hint="choose another --out") from None
            except OSError as exc:
                raise cannot_write(out, exc) from None
            renamed = True
            fsync_dir(parent)
            pause("renamed")
            interrupts.raise_if_pending()  # the last moment a signal undoes the run
            interrupts.commit_point_passed()
            if archive is not None:
                archive.set_state(run_id, "committed")
            pause("committed")
            try:
                finalise(out)
            except OSError as exc:
                raise cannot_write(out, exc) from None
            if archive is not None:
                try:
                    archive.set_state(run_id, "complete")
                except ArchiveError:
                    pass  # committed is a run already; the next fcp marks it complete
    except BaseException:
        # before the commit, or the folder could not be finalised: nothing of this run may stay
        shutil.rmtree(partial, ignore_errors=True)
        if renamed:
            shutil.rmtree(out, ignore_errors=True)
        if run_id is not None:
            try:
                archive.set_state(run_id, "interrupted")
            except ArchiveError:
                pass  # the row stays pending: resolve_unfinished settles it once we are gone
        raise
    return out, run_id
