"""The one error hierarchy of fcp, with the process exit code each kind of failure gives.

Every failure a user can cause is a subclass of :class:`FcpError`; the CLI prints its message (never
a traceback) and exits with its ``exit_code``:

====  =====================================================================
0     success
1     invalid input: what the command line names is wrong — procedure, parameters (missing,
      unknown, out of range), TM, spacecraft/TC/TM database, a run folder or archive that cannot
      be written or read ("cannot write DIR: reason")
2     usage: the command line itself is malformed — unknown option, an option or argument
      without its value (``--param NAME`` with no ``=VALUE``, ``--waive`` without its
      ``--reason``, an empty ``--reason``), a value of the wrong kind (``fcp show abc``, a run
      number out of range); click's own code
3     stopped by a failed ``hold`` check (a NaN or infinite value is one): no TC stack written
70    internal error: a bug in fcp; the traceback goes to a log file
130   interrupted by SIGINT (Ctrl-C), 143 by SIGTERM: cleaned up, nothing left that holds a stack
====  =====================================================================
"""
from __future__ import annotations

from dataclasses import dataclass

EXIT_OK = 0
EXIT_INVALID_INPUT = 1
EXIT_USAGE = 2
EXIT_HOLD = 3
EXIT_INTERNAL = 70
EXIT_SIGNAL_BASE = 128  # + the signal number: 130 SIGINT, 143 SIGTERM (the shells' convention)


@dataclass(frozen=True, order=True)
class Problem:
    """One mistake found in an input file, located as precisely as its source allows.

    ``str(problem)`` is ``file:line:col: message`` (line and column 1-based), the format editors
    and CI annotators understand.
    """

    file: str
    line: int | None
    col: int | None
    message: str

    def __str__(self) -> str:
        where = self.file
        if self.line is not None:
            where += f":{self.line}"
            if self.col is not None:
                where += f":{self.col}"
        return f"{where}: {self.message}"


class FcpError(Exception):
    """Base of every user-facing failure. ``str(error)`` is the complete message to print."""

    exit_code = EXIT_INVALID_INPUT


class InvalidInput(FcpError):
    """A procedure, parameter, TM file or database that cannot be used, with every problem found."""

    def __init__(self, problems: list[Problem] | Problem | str, hint: str | None = None):
        if isinstance(problems, (Problem, str)):
            problems = [problems]
        self.problems = list(problems)
        self.hint = hint
        super().__init__(self._format())

    def _format(self) -> str:
        lines = [str(p) for p in self.problems]
        if self.hint:
            lines.append(f"Hint: {self.hint}")
        return "\n".join(lines)


class TelemetryError(InvalidInput):
    """TM that cannot be used: unknown mnemonic, gap, NaN, non-monotonic time, window outside file."""


class ParameterError(InvalidInput):
    """An operator parameter (--param / --params) that is unknown, mistyped or out of bounds."""


class UsageError(FcpError):
    """The command line itself is wrong (exit 2, as click's own usage errors)."""

    exit_code = EXIT_USAGE


class ArchiveError(FcpError):
    """The run archive cannot be opened, written or queried."""



class Interrupted(BaseException):
    """SIGINT or SIGTERM during a run (engine/run/interrupts.py). A BaseException, like
    KeyboardInterrupt, so that no ``except Exception`` on the way out swallows it."""

    def __init__(self, signum: int):
        import signal

        self.signum = int(signum)
        self.exit_code = EXIT_SIGNAL_BASE + self.signum
        name = signal.Signals(self.signum).name
        super().__init__(f"fcp: interrupted by {name}: the run was abandoned and its temporary folders removed; "
                         "nothing was written")
