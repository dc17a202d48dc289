"""SIGINT and SIGTERM during a run: clean up, then exit 130 or 143.

While a run is computed or its folder rendered, a signal raises :class:`~.errors.Interrupted`
at once; the ``finally``/``except`` blocks on the way out remove the temporary folders, and the CLI
exits ``128 + signal number``. While the run folder is being committed (engine/run/run_commit.py) a
signal is held instead: the commit checks :func:`pending` just before its point of no return and
rolls back if one came; one that comes after that point lets the run finish (it is complete and
archived, so it exits with the run's own code and says that the signal came too late).

The fcp command holds the signals until its process has exited (:data:`hold_until_exit`), and
that includes Python's own shutdown: once the atexit callbacks have run, the interpreter gives
every signal with a Python handler its default action back before it frees its modules (numpy,
scipy, ... a few hundred milliseconds under load), so a SIGTERM then would kill a complete,
archived run with -15. So such a process registers :func:`_ignore_from_exit` when its run ends
(after every other atexit callback, hence called first): SIGINT and SIGTERM are ignored from
there, and the interpreter leaves an ignored signal ignored to the end.
"""
from __future__ import annotations

import atexit
import contextlib
import signal
import threading
from typing import Iterator

from fcp.errors import Interrupted

_HANDLED = (signal.SIGINT, signal.SIGTERM)
_state = {"deferring": False, "received": None, "raised": False, "committed": False, "exit_guard": False}
# Set by the fcp command (cli.main), whose process ends with the command: after a run has been
# committed, SIGINT/SIGTERM stay held until the exit instead of getting their default action
# back, which would end a complete, archived run with 130/143. In-process callers (tests, scripts)
# get their handlers back.
hold_until_exit = False


def _handler(signum, frame):  # noqa: ARG001 - the signal module's signature
    if _state["deferring"] or _state["committed"]:
        _state["received"] = _state["received"] or signum
        return
    if _state["raised"]:  # a second Ctrl-C while cleaning up: let the cleanup finish
        return
    _state["raised"] = True
    raise Interrupted(signum)


@contextlib.contextmanager
def handled() -> Iterator[None]:
    """SIGINT/SIGTERM raise Interrupted inside the block (main thread only; elsewhere a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in _HANDLED}
    _state.update(deferring=False, received=None, raised=False, committed=False)
    for s in _HANDLED:
        signal.signal(s, _handler)
    try:
        yield
    except BaseException:
        for s, h in previous.items():
            signal.signal(s, h)
        _state.update(deferring=False, received=None, raised=False, committed=False)
        raise
    if hold_until_exit:
        _state["deferring"] = True  # _handler now only notes the signal
        if not _state["exit_guard"]:
            _state["exit_guard"] = True
            atexit.register(_ignore_from_exit)  # registered last, so called first
        return
    for s, h in previous.items():
        signal.signal(s, h)
    _state.update(deferring=False, received=None, raised=False, committed=False)


def _ignore_from_exit() -> None:
    """From the atexit callbacks to the end of the process, SIGINT and SIGTERM are ignored: the
    interpreter would otherwise restore their default action before freeing its modules (module
    docstring). A signal noted before stays noted; the exit code is the command's."""
    for s in _HANDLED:
        signal.signal(s, signal.SIG_IGN)


def commit_point_passed() -> None:
    """The run is committed (engine/run/run_commit.py): from here to the end of the :func:`handled`
    block a signal is only noted, whatever code runs (removing the temporary folder, printing the
    summary): a complete, archived run must not exit 130/143."""
    _state["committed"] = True


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Hold SIGINT/SIGTERM inside the block; :func:`pending` tells whether one came."""
    before = _state["deferring"]
    _state["deferring"] = True
    try:
        yield
    finally:
        _state["deferring"] = before


def pending() -> int | None:
    """The signal number held by :func:`deferred`, if any."""
    return _state["received"]


def raise_if_pending() -> None:
    """Called at the last moment a run can still be rolled back."""
    if _state["received"] is not None and not _state["raised"]:
        _state["raised"] = True
        raise Interrupted(_state["received"])
