"""The operator's terminal for ``fcp execute``: plain prompts made well.

Every prompt line carries the clock (UTC and the OBT the TM has reached) and the current step, so
that the step being executed is always on the screen where the operator types; colours only on a
terminal and never with ``NO_COLOR`` (https://no-color.org) or ``TERM=dumb``.
"""
from __future__ import annotations

import os
import sys
from fcp.language import timebase

_STYLES = {"bold": "1", "dim": "2", "red": "31;1", "green": "32;1", "yellow": "33;1", "cyan": "36", "magenta": "35;1",
           "reverse": "7"}


def utc_now() -> str:
    """The UTC time of an answer, ISO 8601 with Z (milliseconds)."""
    return timebase.utc_now("milliseconds")


def colours_wanted(stream) -> bool:
    if os.environ.get("NO_COLOR") or os.environ.get("TERM") == "dumb":
        return False
    return bool(getattr(stream, "isatty", lambda: False)())


class Console:
    def __init__(self, out=None, inp=None, colour: bool | None = None):
        self.out = out or sys.stdout
        self.inp = inp or sys.stdin
        self.colour = colours_wanted(self.out) if colour is None else colour
        self.status = ""  # "n/total step_id", shown on every prompt line
        self.obt = None  # OBT (s) the TM has reached, shown on every prompt line

    def style(self, text: str, *names: str) -> str:
        if not self.colour or not names:
            return text
        return "".join(f"\033[{_STYLES[n]}m" for n in names) + text + "\033[0m"

    def line(self, text: str = "", *styles: str) -> None:
        self.out.write(self.style(text, *styles) + "\n")
        self.out.flush()

    def clock(self) -> str:
        obt = f"OBT {self.obt:.3f}" if self.obt is not None else "OBT -"
        return f"{utc_now()[11:19]}Z {obt}"

    def ask(self, label: str) -> str:
        """One line typed by the operator (EOFError when the input is closed)."""
        prompt = f"[{self.clock()}] {self.status} {label}> "
        self.out.write(self.style(prompt, "bold"))
        self.out.flush()
        text = self.inp.readline()
        if not text:
            raise EOFError
        return text.rstrip("\r\n")

    def echo_answer(self, label: str, text: str) -> None:
        """An answer taken from an answers file, shown as if typed."""
        self.out.write(self.style(f"[{self.clock()}] {self.status} {label}> ", "bold") + text + "  (answers file)\n")
        self.out.flush()
