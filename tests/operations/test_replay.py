"""``fcp replay`` (engine/operations/replay.py): the dry run's simulated TM written progressively, followed by
a LiveTm while it is written, stopped cleanly by Ctrl-C.  Speeds make every replay last < 2 s."""
from __future__ import annotations

import functools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from fcp.tm.live_tm import LiveTm
from fcp.language.procedure import load_procedure
from fcp.operations.replay import play, simulated_tm
from fcp.run.runner import RunOptions, execute
from fcp.tm.tm_file import TmFile
from fcp.tm.csv_reader import read_tm_csv

from tests.conftest import AC0600

DEFS = load_procedure(AC0600).mission.tm


@functools.lru_cache(maxsize=None)
def dry_run_tm(phase: str, mode: str = "torsion") -> TmFile:
    """The simulated TM of ``phase`` as ``fcp dry-run`` makes and reads it."""
    result = execute(load_procedure(AC0600), RunOptions(params={"mode": mode}, dry_run=True))
    try:
        return read_tm_csv(result.simulated_tm[phase], DEFS)
    finally:
        result.cleanup()


def same_rows(a: TmFile, b: TmFile, rows: int | None = None) -> None:
    n = b.times.size if rows is None else rows
    np.testing.assert_array_equal(a.times, b.times[:n])
    np.testing.assert_array_equal(a.lines, b.lines[:n])
    assert list(a.columns) == list(b.columns)
    for name, column in a.columns.items():
        assert column.values.tolist() == b.columns[name].values[:n].tolist(), name


def start_replay(tmp_path: Path, out: Path, *args) -> subprocess.Popen:
    env = {k: v for k, v in os.environ.items() if not k.startswith("FCP_")}
    (tmp_path / "tmp").mkdir(exist_ok=True)
    env["TMPDIR"] = str(tmp_path / "tmp")
    return subprocess.Popen([sys.executable, "-m", "fcp", "replay", str(AC0600), "--param", "mode=torsion",
                             "--out", str(out), *args], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.slow
def test_a_replay_followed_live_gives_the_dry_runs_simulated_tm(tmp_path):
    out = tmp_path / "pass.csv"
    process = start_replay(tmp_path, out, "--phase", "execution", "--speed", "1000")
    live = LiveTm(out, DEFS, "pass.csv", appear_timeout_s=120)
    seen = []
    while process.poll() is None:
        tm = live.poll()
        if tm is not None and (not seen or seen[-1].files[0].times.size != tm.files[0].times.size):
            seen.append(tm)
        time.sleep(0.01)  # waiting for the other process, not measuring it
    stdout, stderr = process.communicate()
    assert process.returncode == 0, stderr
    final = live.poll(final=True)
    live.close()
    expected = dry_run_tm("execution")
    same_rows(final.files[0], expected)
    for tm in seen:  # whatever was seen while the file grew was the start of it
        same_rows(tm.files[0], expected, tm.files[0].times.size)
    assert f"replay complete: {expected.times.size} rows in {out}" in stderr
    assert "replaying 1361 rows of simulated TM (execution: OBT 1190.000 s to OBT 1360.000 s, 170 s)" in stderr
    assert os.listdir(tmp_path / "tmp") == []  # the dry run's temporary folder was removed


@pytest.mark.slow
def test_ctrl_c_leaves_complete_lines_only(tmp_path):
    out = tmp_path / "pass.csv"
    process = start_replay(tmp_path, out, "--phase", "execution", "--speed", "100")
    live = LiveTm(out, DEFS, appear_timeout_s=120)
    while live.rows == 0 and process.poll() is None:
        live.poll()
        time.sleep(0.005)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    live.close()
    assert process.returncode == 130, stderr
    data = out.read_bytes()
    assert data.endswith(b"\n")
    written = read_tm_csv(out, DEFS)
    expected = dry_run_tm("execution")
    assert 0 < written.times.size < expected.times.size
    same_rows(written, expected, written.times.size)
    assert (f"fcp replay: interrupted by SIGINT: {out} holds the first {written.times.size} of "
            f"{expected.times.size} rows, complete lines only") in stderr


def test_rows_are_written_when_their_time_has_come_in_whole_lines(tmp_path):
    tm = simulated_tm(str(AC0600), ["mode=torsion"], phases=["execution"])
    clock = {"now": 0.0}
    out = tmp_path / "pass.csv"
    states = []

    def sleep(seconds):
        # at every sleep the file holds the header and exactly the rows due by now, whole lines
        data = out.read_bytes()
        assert data.endswith(b"\n")
        due = np.count_nonzero(tm.times - tm.times[0] <= 10.0 * (clock["now"] - 2.0) + 1e-9)
        assert data.count(b"\n") == 1 + due
        states.append(due)
        clock["now"] += seconds

    written = play(tm, out, speed=10.0, start_delay_s=2.0, clock=lambda: clock["now"], sleep=sleep)
    assert written == tm.times.size == 1361
    assert states[0] == 0 and states == sorted(states) and len(set(states)) > 100
    assert out.read_bytes() == tm.header + tm.body
    same_rows(read_tm_csv(out, DEFS), dry_run_tm("execution"))
    # stopped half way: the rows due by then, complete
    stopped_out = tmp_path / "stopped.csv"
    clock["now"] = 0.0
    n = play(tm, stopped_out, speed=10.0, clock=lambda: clock["now"],
             sleep=lambda s: clock.__setitem__("now", clock["now"] + s),
             stopped=lambda: signal.SIGINT if clock["now"] >= 8.56 else None)
    assert n == np.count_nonzero(tm.times - tm.times[0] <= 85.5 + 1e-9)  # due by 8.55 s; the next at 8.5625 s
    same_rows(read_tm_csv(stopped_out, DEFS), dry_run_tm("execution"), n)


@pytest.mark.slow
def test_every_phase_in_order_without_repeating_the_boundary_sample(tmp_path):
    tm = simulated_tm(str(AC0600), ["mode=torsion"])
    preparation, execution = dry_run_tm("preparation"), dry_run_tm("execution")
    # the execution TM starts with the sample the preparation TM ends with: it is replayed once
    assert execution.times[0] == preparation.times[-1]
    np.testing.assert_array_equal(tm.times, np.concatenate([preparation.times, execution.times[1:]]))
    assert tm.phases == ["preparation", "execution"]
    assert tm.notes == ["phase evaluation has no simulator: it reads the TM of phase execution",
                        "phase execution: 1 row(s) at or before OBT 1190.000 s, the end of the phase before, not replayed"]
    out = tmp_path / "all.csv"
    play(tm, out, speed=1e9)
    assert read_tm_csv(out, DEFS).times.tolist() == tm.times.tolist()


@pytest.mark.parametrize("args, code, message", [
    (["--speed", "10", "--realtime"], 2, "give --speed X or --realtime, not both"),
    (["--speed", "0"], 2, "--speed 0: give a factor > 0 (1 is real time, 100 a hundred times faster)"),
    (["--start-delay", "-1"], 2, "--start-delay -1: give seconds >= 0"),
    (["--phase", "pass"], 1, "--phase: procedure FCP-AC0600 has no phase 'pass' (phases: preparation, execution, evaluation)"),
    (["--param", "mode=sideways"], 1, "mode"),
])
def test_bad_command_lines(invoke, args, code, message):
    result = invoke("replay", AC0600, "--param", "mode=torsion", "--out", "tm.csv", *args)
    assert result.exit_code == code
    assert message in result.output
    assert not Path("tm.csv").exists()


def test_an_existing_file_is_not_overwritten(invoke):
    Path("tm.csv").write_text("keep me\n")
    result = invoke("replay", AC0600, "--param", "mode=torsion", "--out", "tm.csv")
    assert result.exit_code == 1
    assert "tm.csv: exists already: a replay writes a new file; remove it or give another --out" in result.output
    assert Path("tm.csv").read_text() == "keep me\n"


@pytest.mark.slow
def test_a_dry_run_stopped_before_the_phase_or_a_procedure_without_simulation(invoke):
    hold = ["--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--speed", "1e9"]
    stopped = invoke("replay", AC0600, *hold, "--out", "tm.csv")
    assert stopped.exit_code == 3
    assert ("the dry run of FCP-AC0600 stopped at hold check one_offloading_cycle before the TM of phase 'execution' "
            "was simulated: fix the parameters, or waive the check (--waive one_offloading_cycle --reason TEXT) "
            "to rehearse with it") in stopped.output
    assert not Path("tm.csv").exists()
    waived = invoke("replay", AC0600, *hold, "--out", "tm.csv", "--waive", "one_offloading_cycle", "--reason", "rehearsal")
    assert waived.exit_code == 0
    assert "replay complete: 1841 rows in tm.csv" in waived.output
    none = invoke("replay", AC0600.parent / "FCP-AC0410.yaml", "--out", "other.csv")
    assert none.exit_code == 1
    assert "FCP-AC0410 has no simulation section: there is no simulated TM to replay" in none.output
