"""The TM of a run: the files given for each phase (CSV or CCSDS packets), the TM a dry run
simulates phase by phase (with the TC history of the TCs stacked so far), and the values of the
procedure's telemetry needs read from them, with where each value came from (for the report)."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.errors import InvalidInput, Problem, TelemetryError
from fcp.language.checks import CONDITIONS, OPS
from fcp.language.procedure_model import Procedure
from fcp.language.timebase import OBT, TimeBaseError, TimePoint
from fcp.tm.csv_reader import read_tm_csv
from fcp.tm.telemetry import EventNotFound, Telemetry, write_tm_csv
from fcp.tm.tm_file import TmFile

Evaluate = Callable[[Any, str], Any]


class RunTelemetry:
    def __init__(self, procedure: Procedure, max_tm_bytes: int | None):
        self.p = procedure
        self.max_tm_bytes = max_tm_bytes  # bound on each TM file; None: $FCP_MAX_TM_SIZE or the default
        self.by_phase: dict[str, Telemetry] = {}
        self.files: dict[str, TmFile] = {}
        self.provenance: dict[str, dict] = {}  # need -> where its value was read
        self.simulated: dict[str, Path] = {}  # phase -> its simulated TM file
        self.released_in_simulation = 0  # stack entries whose release a simulated TM already shows

    def of_phase(self, phase: str) -> Telemetry:
        if phase in self.by_phase:
            return self.by_phase[phase]
        raise TelemetryError(Problem(self.p.display, None, None,
            f"phase '{phase}' reads TM but no TM file was given for it: use --tm FILE (or --tm {phase}=FILE)"))

    def value(self, name: str, phase: str, evaluate: Evaluate) -> Any:
        """tm.<name> in ``phase``; ``evaluate`` computes the need's dates, durations and switch."""
        need = self.p.telemetry[name]
        tm = self.of_phase(phase)
        spec = need.spec
        if need.switch is not None:
            key = evaluate(need.switch, f"tm.{name} switch")
            mnemonics = (need.cases[key],)
        else:
            mnemonics = need.mnemonics
        try:
            if "event" in spec:
                event = spec["event"]
                op = next(k for k in CONDITIONS if k in event)
                test_fn, symbol = OPS[op]
                limit = event[op]
                after = evaluate(need.expressions["after"], f"tm.{name} after") if "after" in need.expressions else None
                sample = tm.event(event["mnemonic"], lambda v: test_fn(v, limit),
                                  f"tm.{name} ({event['mnemonic']} {symbol} {limit})", after)
                self.provenance[name] = {"phase": phase, "kind": "event", **sample.provenance()}
                return sample.time
            if "window" in spec:
                return self._window(name, phase, tm, mnemonics, evaluate)
            snap = spec["snapshot"]
            note = None
            if isinstance(snap, str):
                mode, at = snap, None
            elif "before_event" in snap:
                try:
                    mode, at = "before", self.value(snap["before_event"], phase, evaluate)
                    note = f"last sample before tm.{snap['before_event']}"
                except EventNotFound:
                    mode, at = "latest", None
                    note = f"tm.{snap['before_event']} is not in the TM yet: latest sample"
            else:
                mode, at = "at", evaluate(need.expressions["at"], f"tm.{name} snapshot date")
            samples = [tm.snapshot(m, mode, at) for m in mnemonics]
        except TimeBaseError as exc:
            raise TelemetryError(Problem(self.p.display, None, None, f"tm.{name}: {exc}")) from None
        self.provenance[name] = {"phase": phase, "kind": "snapshot", "samples": [s.provenance() for s in samples]}
        if note:
            self.provenance[name]["note"] = note
        values = [s.value for s in samples]
        if need.stype.kind == "number":
            values = [float(v) for v in values]
            return values[0] if len(values) == 1 else np.array(values)
        return values[0] if len(values) == 1 else values

    def _window(self, name: str, phase: str, tm: Telemetry, mnemonics, evaluate: Evaluate) -> np.ndarray:
        need = self.p.telemetry[name]
        start = evaluate(need.expressions["start"], f"tm.{name} window start")
        duration = float(evaluate(need.expressions["duration"], f"tm.{name} window duration"))
        if "rate" in need.expressions:
            rate = float(evaluate(need.expressions["rate"], f"tm.{name} rate"))
        else:
            rate = float(self.p.mission.tm[mnemonics[0]].rate_hz)
        if not isinstance(start, TimePoint):
            raise InvalidInput(Problem(self.p.display, None, None, f"tm.{name}: the window start is not a date ({start!r})"))
        window = tm.window(mnemonics[0], start, duration, rate)
        self.provenance[name] = {"phase": phase, "kind": "window", **window.provenance()}
        if len(mnemonics) > 1:  # a packet's fields, sampled together: (samples, mnemonics)
            windows = [window] + [tm.window(m, start, duration, rate) for m in mnemonics[1:]]
            odd = [(m, len(w.values)) for m, w in zip(mnemonics[1:], windows[1:]) if len(w.values) != len(window.values)]
            if odd:
                listed = ", ".join(f"{m} has {k}" for m, k in odd[:3]) + (f" (and {len(odd) - 3} more)" if len(odd) > 3 else "")
                raise InvalidInput(Problem(self.p.display, None, None,
                    f"tm.{name}: the window's mnemonics must be sampled together: {mnemonics[0]} has "
                    f"{len(window.values)} samples in the window, {listed}: export them sampled together"))
            for m, w in zip(mnemonics[1:], windows[1:]):
                if not np.array_equal(w.times, window.times):  # same count, other dates: not one packet
                    k = int(np.flatnonzero(w.times != window.times)[0])
                    raise InvalidInput(Problem(self.p.display, None, None,
                        f"tm.{name}: {m} is not sampled with {mnemonics[0]} (sample {k}: "
                        f"{TimePoint(float(w.times[k]), w.base)} vs "
                        f"{TimePoint(float(window.times[k]), window.base)}): export them sampled together"))
            return np.column_stack([np.asarray(w.values, dtype=float) for w in windows])
        return np.array(window.values, dtype=float)

    def load(self, phases: list[str], files_by_phase: dict[str | None, list[Path]]) -> None:
        """The recorded TM of each phase (files given for it, else for every phase)."""
        from fcp.tm.packets import read_tm_file  # a CSV or a CCSDS packet file (engine/tm/packets.py)

        cache: dict[Path, TmFile] = {}

        def read(path: Path) -> TmFile:
            if path not in cache:
                cache[path] = read_tm_file(path, self.p.mission, str(path), max_bytes=self.max_tm_bytes)
                self.files[str(path)] = cache[path]
            return cache[path]

        for phase in phases:
            files = files_by_phase.get(phase) or files_by_phase.get(None)
            if files:
                self.by_phase[phase] = Telemetry([read(Path(f)) for f in files])

    def simulate(self, phase: str, simulator, arguments: dict, workdir: Path, stack: list[dict]) -> None:
        """Dry run: the phase's TM from the procedure's simulator (written as CSV, read back)."""
        sim = self.p.simulation
        try:
            channels = simulator.call(arguments)["tm"]
        except AlgorithmInputError as exc:
            raise InvalidInput(Problem(self.p.display, None, None, f"simulation of phase '{phase}': {exc}")) from None
        mapping = sim["tm"]
        missing = [c for c in mapping.values() if c not in channels]
        if missing:
            raise InvalidInput(Problem(self.p.display, None, None,
                f"simulation of phase '{phase}': the simulator has no channel {', '.join(missing)} (channels: {', '.join(channels)})"))
        path = workdir / f"tm_simulated_{phase}.csv"
        columns = {m: channels[c] for m, c in mapping.items()}
        columns.update(self._tc_history(np.asarray(channels["obt"], dtype=float), stack))
        write_tm_csv(path, OBT, channels["obt"], columns)
        tm_file = read_tm_csv(path, self.p.mission.tm, f"tm_simulated_{phase}.csv")
        self.files[tm_file.path] = tm_file
        self.simulated[phase] = path
        self.by_phase[phase] = Telemetry([tm_file])

    def _tc_history(self, obt: np.ndarray, stack: list[dict]) -> dict[str, np.ndarray]:
        """Dry run: the ground's TC history (and the on-board acceptance reports) for the TCs
        stacked by the earlier phases, as a pass would record them: released one per second from
        the first sample of the phase's simulated TM, in stack order, each accepted 0.25 s later."""
        history = self.p.mission.tc_history
        pending = stack[self.released_in_simulation:]
        if history is None or not pending or obt.size == 0:
            return {}
        released = np.full(obt.size, "", dtype=object)
        accepted = np.full(obt.size, "", dtype=object)
        for k, entry in enumerate(pending):
            row = int(np.searchsorted(obt, obt[0] + k - 1e-9))
            ack = int(np.searchsorted(obt, obt[0] + k + 0.25 - 1e-9))
            if ack >= obt.size:
                break
            released[row], accepted[ack] = entry["id"], entry["id"]
        self.released_in_simulation = len(stack)
        out = {history: released}
        if self.p.mission.tc_accepted is not None:
            out[self.p.mission.tc_accepted] = accepted
        return out
