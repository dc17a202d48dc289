"""``fcp replay``: a dry run's simulated TM written to a file progressively, in TM-time order, at
real or accelerated time, so that an execution against live TM (engine/tm/live_tm.py) can be
rehearsed and tested.

The TM is the dry run's own: the procedure is dry-run by the runner (engine/run/runner.py, as ``fcp
dry-run`` does, same parameters, phases and waivers), and the rows of the simulated TM of the
selected phases are copied byte for byte from the files the runner wrote and read back.  Row k is
written when ``(t_k - t_0) / speed`` seconds have passed since the start (after ``--start-delay``);
every write is whole lines (one ``os.write`` of complete rows, no buffer in between), so that a
reader never sees a row that will change and an interrupted replay leaves complete lines only.
"""
from __future__ import annotations

import math
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from fcp.errors import EXIT_HOLD, EXIT_SIGNAL_BASE, FcpError, InvalidInput, Problem, UsageError
from fcp.language.timebase import TimePoint

_STEP_S = 0.1  # longest sleep: Ctrl-C and the progress line are served at least this often
_PROGRESS_S = 0.5  # seconds between two progress lines on a terminal


@dataclass
class ReplayTm:
    """The TM to replay: the header line, the rows' bytes (one buffer), their offsets and times."""

    header: bytes
    body: bytes
    offsets: np.ndarray  # row k is body[offsets[k]:offsets[k + 1]]
    times: np.ndarray  # s, strictly increasing
    base: str
    phases: list[str]
    notes: list[str] = field(default_factory=list)


def simulated_tm(procedure: str, params=(), params_file: Path | None = None, phases=(), waive=(), reasons=()) -> ReplayTm:
    """Dry-run ``procedure`` and return the simulated TM of the selected phases (every phase when
    none is given), in phase order; a phase without a simulator of its own reads the TM of the
    phase before it (as in the dry run), which is then replayed for it."""
    from fcp.run import interrupts
    from fcp.language.procedure_files import resolve_procedure
    from fcp.run.waivers import check_command_line
    from fcp.language.params import parse_cli_params
    from fcp.language.procedure import load_procedure
    from fcp.run.runner import RunOptions, execute
    from fcp.tm.csv_reader import read_tm_csv

    check_command_line(params, waive, reasons)
    proc = load_procedure(resolve_procedure(procedure))
    if not proc.simulation:
        raise InvalidInput(Problem(proc.display, None, None, f"{proc.id} has no simulation section: there is no simulated TM to replay"))
    wanted = list(phases) or None
    run_phases = wanted
    if wanted and all(p in proc.phases for p in wanted):
        # the dry run computes every phase up to the last one replayed: the TM of a phase is made from
        # the results of the phases before it (the TCs stacked in preparation are released in the
        # execution TM's TC history), as fcp execute will expect it
        run_phases = proc.phases[:max(proc.phases.index(p) for p in wanted) + 1]
    options = RunOptions(params=parse_cli_params(params), params_file=params_file, phases=run_phases,
                         waivers=dict(zip(waive, reasons)), dry_run=True)
    with interrupts.handled():  # Ctrl-C during the dry run: its temporary folder is removed
        result = execute(proc, options)
        try:
            selected = [p for p in proc.phases if p in wanted] if wanted else result.report["phases"]
            notes: list[str] = []
            files: list[tuple[str, Path]] = []  # (phase, simulated file), in phase order, once each
            for phase in selected:
                source = next((p for p in reversed(proc.phases[:proc.phases.index(phase) + 1]) if p in (proc.simulation or {})), None)
                if source is None:
                    raise InvalidInput(Problem(proc.display, None, None,
                        f"phase '{phase}' of {proc.id} has no simulated TM (no simulator for it or a phase before it): "
                        f"choose a phase with --phase ({', '.join(p for p in proc.phases if p in proc.simulation)})"))
                path = result.simulated_tm.get(source)
                if path is None:  # the dry run stopped before simulating it
                    stop = result.report.get("stopped_by") or {}
                    raise _Stopped(f"the dry run of {proc.id} stopped at hold check {stop.get('check')} before the TM of "
                                   f"phase '{source}' was simulated: fix the parameters, or waive the check "
                                   f"(--waive {stop.get('check')} --reason TEXT) to rehearse with it")
                if source != phase:
                    notes.append(f"phase {phase} has no simulator: it reads the TM of phase {source}")
                if all(p != path for _, p in files):
                    files.append((source, path))
            parts = []
            for source, path in files:
                data = path.read_bytes()
                parts.append((source, data, read_tm_csv(path, proc.mission.tm, path.name)))
        finally:
            result.cleanup()
    return _join(parts, notes)


class _Stopped(FcpError):
    exit_code = EXIT_HOLD


def _join(parts, notes: list[str]) -> ReplayTm:
    """One stream of rows from the phases' files; rows of a phase at or before the end of the one
    before it are left out (the phases' simulations may share their boundary sample). A phase may
    add columns at the end of the one before it (the execution TM carries the TC history): the
    header is the widest one and the rows of the narrower phases get empty cells (not sampled)."""
    heads = [data[:data.index(b"\n") + 1] for _, data, _ in parts]
    header = max(heads, key=len)
    columns = header.rstrip(b"\r\n").split(b",")
    bodies, offsets, times = [], [], []
    size = 0
    last = -math.inf
    for (source, data, tm_file), head in zip(parts, heads):
        own = head.rstrip(b"\r\n").split(b",")
        if own != columns[:len(own)]:
            raise InvalidInput(Problem(source, 1, None, "the simulated TM of the phases have different columns: replay one phase with --phase"))
        pad = b"," * (len(columns) - len(own))
        buf = np.frombuffer(data, dtype=np.uint8)
        line_starts = np.concatenate([[0], np.flatnonzero(buf == 0x0A) + 1])
        keep = tm_file.times > last
        if not keep.all():
            notes.append(f"phase {source}: {int((~keep).sum())} row(s) at or before {TimePoint(float(last), tm_file.base)}, "
                         "the end of the phase before, not replayed")
        starts = line_starts[tm_file.lines - 1]  # the first byte of each row's line (up to the next row's)
        kept = np.flatnonzero(keep)
        if kept.size:
            first, stop = int(starts[kept[0]]), len(data)
            body = data[first:stop] if data.endswith(b"\n") else data[first:stop] + b"\n"
            shift = np.zeros(kept.size, dtype=np.int64)
            if pad:  # every line of the body gets the empty cells of the columns it lacks
                body = body.replace(b"\r\n", b"\n").replace(b"\n", pad + b"\n")
                shift = np.arange(kept.size, dtype=np.int64) * len(pad)
            bodies.append(body)
            offsets.append(size + starts[kept] - first + shift)
            times.append(tm_file.times[kept])
            size += len(bodies[-1])
            last = float(tm_file.times[-1])
    offsets.append(np.array([size]))
    return ReplayTm(header, b"".join(bodies), np.concatenate(offsets).astype(np.int64),
                    np.concatenate(times) if times else np.empty(0), parts[0][2].base, [s for s, _, _ in parts], notes)


def _as_packets(procedure: str, tm: ReplayTm) -> ReplayTm:
    """The replay's rows as the mission's TM packets, each due at its header date."""
    from fcp.language.procedure_files import resolve_procedure
    from fcp.tm.packets import encode_tm_file, load_layouts
    from fcp.language.procedure import load_procedure
    from fcp.tm.csv_reader import parse_tm_csv

    mission = load_procedure(resolve_procedure(procedure)).mission
    tm_file = parse_tm_csv((tm.header + tm.body).decode("utf-8"), mission.tm, "simulated TM")
    packets, times, notes = encode_tm_file(tm_file, load_layouts(mission.folder, mission.tm), mission.tm)
    if not packets:
        raise InvalidInput(Problem(procedure, None, None, "the simulated TM fills no packet of the mission's layouts: "
                                   "replay it as CSV (--out FILE.csv)"))
    offsets = np.concatenate([[0], np.cumsum([len(p) for p in packets])]).astype(np.int64)
    return ReplayTm(b"", b"".join(packets), offsets, times, tm.base, tm.phases, tm.notes + notes)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def play(tm: ReplayTm, out: Path, speed: float, start_delay_s: float = 0.0,
         progress: Callable[[int, float, bool], None] | None = None,
         clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep,
         stopped: Callable[[], int | None] = lambda: None) -> int:
    """Write ``tm`` to ``out`` (created; it must not exist): the header at once, then each row
    when its time has come.  Returns the rows written; stops early when ``stopped()`` returns a
    signal number (the file then holds complete rows only)."""
    try:
        fd = os.open(out, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o644)
    except FileExistsError:
        raise InvalidInput(Problem(str(out), None, None, "exists already: a replay writes a new file; remove it or give another --out")) from None
    except OSError as exc:
        raise InvalidInput(Problem(str(out), None, None, f"cannot write the replay file: {exc.strerror}")) from None
    n = tm.times.size
    written = 0
    try:
        _write_all(fd, tm.header)
        start = clock() + start_delay_s
        t0 = float(tm.times[0]) if n else 0.0
        shown = -math.inf
        while written < n and stopped() is None:
            now = clock()
            due = int(np.searchsorted(tm.times, t0 + (now - start) * speed + 1e-9, side="right"))
            if due > written:
                _write_all(fd, tm.body[tm.offsets[written]:tm.offsets[due]])
                written = due
            if progress is not None and (now - shown >= _PROGRESS_S or written == n):
                progress(written, now - start, False)
                shown = now
            if written < n:
                wait = start + (float(tm.times[written]) - t0) / speed - clock()
                if wait > 0:
                    sleep(min(wait, _STEP_S))
    finally:
        os.close(fd)
    if progress is not None:
        progress(written, clock() - start if n else 0.0, True)
    return written


def run_replay(procedure: str, params, params_file, phases, out: Path, speed: float | None, realtime: bool,
               start_delay: float, waive=(), reasons=()) -> int:
    """``fcp replay``: returns the exit code (0, or 130/143 when interrupted)."""
    import click

    if speed is not None and realtime:
        raise UsageError("give --speed X or --realtime, not both")
    speed = 1.0 if speed is None else float(speed)
    if not math.isfinite(speed) or speed <= 0:
        raise UsageError(f"--speed {speed:g}: give a factor > 0 (1 is real time, 100 a hundred times faster)")
    if not math.isfinite(start_delay) or start_delay < 0:
        raise UsageError(f"--start-delay {start_delay:g}: give seconds >= 0")
    if out.exists():
        raise InvalidInput(Problem(str(out), None, None, "exists already: a replay writes a new file; remove it or give another --out"))
    tm = simulated_tm(procedure, params, params_file, phases, waive, reasons)
    from fcp.tm.packets import is_packet_file

    if is_packet_file(out):  # CCSDS space packets of the mission's layouts (engine/tm/packets.py)
        tm = _as_packets(procedure, tm)
    for note in tm.notes:
        click.echo(f"note: {note}", err=True)
    n = tm.times.size
    span = float(tm.times[-1] - tm.times[0]) if n else 0.0
    first = TimePoint(float(tm.times[0]), tm.base) if n else None
    last = TimePoint(float(tm.times[-1]), tm.base) if n else None
    pace = "real time" if speed == 1 else f"{speed:g}x real time"
    rows = "packets" if tm.header == b"" else "rows"
    click.echo(f"replaying {n} {rows} of simulated TM ({', '.join(tm.phases)}: {first} to {last}, {span:g} s) into {out} "
               f"at {pace}: {span / speed:.1f} s" + (f" after a {start_delay:g} s delay" if start_delay else ""), err=True)
    terminal = sys.stderr.isatty()

    def progress(written: int, elapsed: float, done: bool) -> None:
        if not terminal and not done:
            return
        at = TimePoint(float(tm.times[written - 1]), tm.base) if written else "(none yet)"
        fraction = written / n if n else 1.0
        bar = "#" * int(30 * fraction) + "." * (30 - int(30 * fraction))
        line = f"  replay [{bar}] {100 * fraction:5.1f} %  {written}/{n} {rows}  up to {at}  {max(elapsed, 0):.1f} s"
        if terminal:
            sys.stderr.write("\r" + line + ("\n" if done else ""))
        elif done:
            sys.stderr.write(line + "\n")
        sys.stderr.flush()

    received: dict[str, int | None] = {"signal": None}

    def note_signal(signum, frame):  # noqa: ARG001 - the signal module's signature
        received["signal"] = received["signal"] or signum

    handled = (signal.SIGINT, signal.SIGTERM)
    previous = {s: signal.getsignal(s) for s in handled}
    for s in handled:  # noted, acted on between two writes: a write is never cut
        signal.signal(s, note_signal)
    try:
        written = play(tm, out, speed, start_delay, progress, stopped=lambda: received["signal"])
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
    if received["signal"] is not None:
        name = signal.Signals(received["signal"]).name
        click.echo(f"fcp replay: interrupted by {name}: {out} holds the first {written} of {n} rows, complete lines only", err=True)
        return EXIT_SIGNAL_BASE + received["signal"]
    click.echo(f"replay complete: {written} {rows} in {out}", err=True)
    return 0
