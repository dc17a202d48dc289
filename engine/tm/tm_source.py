"""Where ``fcp execute`` reads its TM from: a small source abstraction, ``poll() -> Telemetry``.

A recorded file (CSV or CCSDS packets) is a source whose poll always returns the same Telemetry
(``final``: it will not grow, so a verification window it does not reach is *unverified*, not
*pending*). A live source
follows a CSV file as a TM export or ``fcp replay`` writes it and returns, at each poll, the
Telemetry of every complete row so far, with the same rules as recorded files; a live packet
file (``FILE.bin``) the Telemetry of every complete packet so far.
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Protocol

from fcp.errors import InvalidInput, Problem
from fcp.tm.telemetry import Telemetry


class TmSource(Protocol):
    final: bool
    """True when the TM will not grow (a recorded file)"""
    label: str

    def poll(self) -> Telemetry:
        """The TM available now."""


class RecordedTm:
    """Recorded TM: every poll returns the same Telemetry."""

    final = True

    def __init__(self, telemetry: Telemetry, label: str):
        self.telemetry = telemetry
        self.label = label

    def poll(self) -> Telemetry:
        return self.telemetry


class _Live:
    final = False

    def __init__(self, follower, label: str, first_row_timeout_s: float = 60.0):
        self.follower = follower
        self.label = label
        self.first_row_timeout_s = first_row_timeout_s

    def poll(self) -> Telemetry:
        telemetry = self.follower.poll()
        if telemetry is not None:
            return telemetry
        # the file does not exist yet, or has no complete row: wait for the first one (bounded)
        deadline = time.monotonic() + self.first_row_timeout_s
        while telemetry is None:
            if time.monotonic() > deadline:
                raise InvalidInput(Problem(self.label, None, None,
                    f"no TM row arrived within {self.first_row_timeout_s:g} s: start the TM export (or fcp replay) "
                    "writing this file, or give the recorded TM with --tm FILE"))
            time.sleep(0.1)
            telemetry = self.follower.poll()
        return telemetry


def live_source(path: Path, definitions: dict, display: str | None = None,
                first_row_timeout_s: float = 60.0) -> TmSource:
    """``--tm-live FILE``: the TM of a file that grows while fcp executes (engine/tm/live_tm.py)."""
    from fcp.tm.live_tm import LiveTm

    return _Live(LiveTm(path, definitions, display), f"{display or path} (live)", first_row_timeout_s)


def live_packet_source(path: Path, mission, display: str | None = None, first_row_timeout_s: float = 60.0) -> TmSource:
    """``--tm-live FILE.bin``: CCSDS packets of the mission's layouts appended while fcp executes
    (engine/tm/packets.py, :class:`~.packets.LivePackets`), polled as a CSV is."""
    from fcp.tm.packets import LivePackets

    return _Live(LivePackets(path, mission, display), f"{display or path} (live)", first_row_timeout_s)
