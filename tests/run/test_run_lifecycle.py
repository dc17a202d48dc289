"""A failed, interrupted or killed run never leaves anything that holds a TC stack, and every
archived run has its folder (engine/run/run_commit.py; docs/operators.md "Failure semantics").

Real ``fcp run`` processes are stopped at named moments of the commit with the test hook of
engine/run/run_commit.py (``FCP_TEST_PAUSE_AT``, ``FCP_TEST_RESUME_FILE``), killed there (SIGKILL,
SIGTERM, SIGINT) or fed a broken archive, and one loop kills runs at random moments (seeded,
bounded). After each: either a complete, archived run or nothing containing a stack; and the next
fcp command removes what a killed process left.
"""
from __future__ import annotations

import os
import random
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest

from fcp.run.archive import RunArchive

from tests.conftest import REPO

PROCEDURE = """\
id: FCP-AC9200
title: Set the RWA A reference momentum
version: "1.0"
mission: rosetta
purpose: A run that needs no TM, for the lifecycle tests.
parameters:
  h: {type: number, unit: N.m.s, default: 1.5, description: reference momentum}
phases:
  preparation:
    - id: in_range
      check: {value: "abs(params.h)", le: sc.rwa.h_w_max_warning}
      severity: hold
    - tc: RWA_A.set_cmd_ang_mom
      with: {ang_mom: params.h}
"""
POINTS = ["partial", "rendered", "pending", "renamed", "committed"]


@pytest.fixture
def site(tmp_path, approve):
    """A mission folder with the test procedure (approved in the archive), an archive path, a
    TMPDIR of its own."""
    mission = tmp_path / "rosetta"
    mission.mkdir()
    for name in ("spacecraft.yaml", "tc.yaml", "tm.yaml"):
        shutil.copy(REPO / "procedures" / "rosetta" / name, mission / name)
    (mission / "FCP-AC9200.yaml").write_text(PROCEDURE)
    approve(mission / "FCP-AC9200.yaml")  # into tmp_path / "archive.sqlite", the archive of _env
    (tmp_path / "tmp").mkdir()
    (tmp_path / "runs").mkdir()
    return tmp_path


def _env(site: Path, **extra) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("FCP_")}
    env.update(FCP_ARCHIVE=str(site / "archive.sqlite"), TMPDIR=str(site / "tmp"), **extra)
    return env


def _fcp(site: Path, *args, **extra) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fcp", *map(str, args)], cwd=site, env=_env(site, **extra),
                          capture_output=True, text=True, timeout=120)


def _start(site: Path, out: Path, point: str, **extra) -> subprocess.Popen:
    """``fcp run`` paused at ``point`` (returns once the hook said so)."""
    process = subprocess.Popen([sys.executable, "-m", "fcp", "run", str(site / "rosetta" / "FCP-AC9200.yaml"),
                                "--out", str(out)], cwd=site, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env=_env(site, FCP_TEST_PAUSE_AT=point, FCP_TEST_PAUSE_S="60", **extra))
    line = process.stderr.readline()
    assert line.startswith(f"fcp test hook: paused at {point} (pid {process.pid})"), line + process.stderr.read()
    return process


def _stacks(root: Path) -> list[Path]:
    """Every file anywhere under ``root`` that a tool would take for a TC stack."""
    return sorted(p for p in root.rglob("*") if p.is_file() and "tc_stack" in p.name)


def _runs(site: Path) -> list:
    archive = site / "archive.sqlite"
    return RunArchive(archive).runs(limit=1000) if archive.exists() else []


def _assert_stack_only_in_archived_runs(site: Path) -> None:
    """The invariant at any moment: a file that looks like a stack lies in the folder of an
    archived run (committed or complete), and nowhere else."""
    archived = {Path(r.output_dir) for r in _runs(site)}
    for stack in _stacks(site):
        assert stack.parent.resolve() in archived, f"{stack} is not in an archived run's folder"


def _assert_settled(site: Path) -> None:
    """After the next fcp command: no leftovers, every history row has its complete folder and
    every folder under runs/ is an archived run."""
    runs_dir = site / "runs"
    assert not [p for p in runs_dir.iterdir() if ".partial-" in p.name]
    assert not list(runs_dir.rglob(".fcp-uncommitted")) and not list(runs_dir.rglob("uncommitted.*"))
    assert not list((site / "tmp").glob("fcp-run-*"))
    rows = _runs(site)
    assert {Path(r.output_dir) for r in rows} == {p.resolve() for p in runs_dir.iterdir()}
    for r in rows:
        assert (Path(r.output_dir) / "tc_stack.json").is_file() and (Path(r.output_dir) / "report.json").is_file()
    with sqlite3.connect(site / "archive.sqlite") as connection:
        states = {s for (s,) in connection.execute("SELECT state FROM runs")}
    assert states <= {"complete", "interrupted"}


def _next_run(site: Path, name: str = "next") -> None:
    result = _fcp(site, "run", site / "rosetta" / "FCP-AC9200.yaml", "--out", site / "runs" / name)
    assert result.returncode == 0, result.stderr


@pytest.mark.slow
@pytest.mark.parametrize("point", POINTS)
def test_kill_9_leaves_a_complete_archived_run_or_nothing_with_a_stack(site, point):
    out = site / "runs" / "run"
    process = _start(site, out, point)
    process.kill()
    process.communicate(timeout=30)
    _assert_stack_only_in_archived_runs(site)
    if point == "committed":  # past the point of no return: the run counts (its folder is finished next)
        assert [r.output_dir for r in _runs(site)] == [str(out.resolve())]
    else:
        assert _runs(site) == [] and not (out / "tc_stack.json").exists()
    history = _fcp(site, "history")
    assert history.returncode == 0, history.stderr
    _next_run(site)  # sweeps what the killed process left beside its --out and in TMPDIR
    _assert_settled(site)
    expected = {"next"} | ({"run"} if point == "committed" else set())
    assert {p.name for p in (site / "runs").iterdir()} == expected
    if point in ("pending", "renamed"):  # its row was settled, not shown as a run
        from fcp.errors import ArchiveError

        with pytest.raises(ArchiveError, match="run 1 in .* was interrupted before it completed: it left no run folder"):
            RunArchive(site / "archive.sqlite").get(1)


@pytest.mark.slow
@pytest.mark.parametrize(("point", "signum", "code"), [
    ("partial", signal.SIGTERM, 143), ("rendered", signal.SIGINT, 130), ("pending", signal.SIGTERM, 143),
    ("renamed", signal.SIGINT, 130)])
def test_signal_before_the_commit_cleans_up_and_exits_128_plus_signal(site, point, signum, code):
    out = site / "runs" / "run"
    process = _start(site, out, point)
    process.send_signal(signum)
    stdout, stderr = process.communicate(timeout=30)
    assert process.returncode == code, stderr
    assert f"fcp: interrupted by {signal.Signals(signum).name}: the run was abandoned" in stderr
    assert "Traceback" not in stderr and stdout == ""
    assert list((site / "runs").iterdir()) == [] and _stacks(site) == []
    assert not list((site / "tmp").glob("fcp-run-*"))
    assert _runs(site) == []
    _assert_settled(site)


@pytest.mark.slow
@pytest.mark.parametrize("point", ["committed", "returned"])
def test_signal_after_the_commit_lets_the_run_finish(site, point):
    """Past the point of no return, whatever runs next (finishing the folder, removing the
    temporary folder, printing) a signal is only noted: a complete, archived run exits 0."""
    out = site / "runs" / "run"
    process = _start(site, out, point)
    process.send_signal(signal.SIGTERM)
    stdout, stderr = process.communicate(timeout=30)
    assert process.returncode == 0, stderr
    assert "fcp: SIGTERM came after the run was committed: the run is complete and archived" in stderr
    assert "archived   run 1" in stdout
    _assert_settled(site)
    assert [Path(r.output_dir) for r in _runs(site)] == [out.resolve()]


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_signal_after_the_run_returned_does_not_change_the_exit_code(site, signum):
    """The default action of SIGTERM (or KeyboardInterrupt) between the end of a complete run and
    the exit would end an archived run with a non-zero code."""
    out = site / "runs" / "run"
    process = _start(site, out, "done")
    process.send_signal(signum)
    stdout, stderr = process.communicate(timeout=30)
    assert process.returncode == 0, stderr
    assert "archived   run 1" in stdout and (out / "tc_stack.json").is_file()
    _assert_settled(site)


@pytest.mark.slow
def test_corrupted_archive_at_the_record_leaves_no_folder(site):
    out = site / "runs" / "run"
    resume = site / "resume"
    process = _start(site, out, "rendered", FCP_TEST_RESUME_FILE=str(resume))
    (site / "archive.sqlite").write_bytes(b"this is not a database" * 200)
    for extra in ("-wal", "-shm"):
        Path(f"{site / 'archive.sqlite'}{extra}").unlink(missing_ok=True)
    resume.touch()
    stdout, stderr = process.communicate(timeout=30)
    assert process.returncode == 1, stderr
    assert stderr.startswith(f"{site / 'archive.sqlite'}: cannot open the run archive (file is not a database)")
    assert list((site / "runs").iterdir()) == [] and _stacks(site) == []


def test_archive_locked_past_the_busy_timeout_leaves_no_folder(invoke, site, monkeypatch):
    monkeypatch.setattr(RunArchive, "busy_timeout_s", 0.2)
    archive = RunArchive(site / "archive.sqlite")
    archive.check_writable()
    holder = sqlite3.connect(archive.path, isolation_level=None)
    holder.execute("BEGIN IMMEDIATE")  # another process holds the write lock
    try:
        result = invoke("run", site / "rosetta" / "FCP-AC9200.yaml", "--out", site / "runs" / "run")
    finally:
        holder.execute("ROLLBACK")
        holder.close()
    assert result.exit_code == 1
    assert result.output == f"{archive.path}: cannot record the run (database is locked)\n"
    assert list((site / "runs").iterdir()) == [] and _stacks(site) == []
    assert archive.runs() == []


@pytest.mark.slow
def test_out_appearing_during_the_run_is_refused_not_replaced(site):
    out = site / "runs" / "run"
    resume = site / "resume"
    process = _start(site, out, "pending", FCP_TEST_RESUME_FILE=str(resume))
    out.mkdir()  # empty: a plain rename(2) would silently replace it
    (out / "someone-elses").write_text("keep me")
    resume.touch()
    stdout, stderr = process.communicate(timeout=30)
    assert process.returncode == 1, stderr
    assert stderr.startswith(f"cannot write {out}: it appeared while the run was being written (another process?); "
                             "it was left as it is and nothing was written\nHint: choose another --out")
    assert [p.name for p in out.iterdir()] == ["someone-elses"]
    assert [p.name for p in (site / "runs").iterdir()] == ["run"] and _stacks(site) == []
    assert _runs(site) == []


@pytest.mark.slow
def test_empty_out_appearing_is_refused_too(site):
    out = site / "runs" / "run"
    resume = site / "resume"
    process = _start(site, out, "rendered", FCP_TEST_RESUME_FILE=str(resume))
    out.mkdir()
    resume.touch()
    _, stderr = process.communicate(timeout=30)
    assert process.returncode == 1 and "it appeared while the run was being written" in stderr
    assert list(out.iterdir()) == [] and _stacks(site) == []


@pytest.mark.slow
def test_stale_partial_folder_of_a_dead_process_is_removed_by_the_next_run(site):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(dead.stdout)
    stale = site / "runs" / f".old.partial-{pid}"
    stale.mkdir()
    (stale / "tc_stack.json").write_text("{}")  # as fcp 0.1.0 left them
    live = site / "runs" / f".mine.partial-{os.getpid()}"  # a live process's: left alone
    live.mkdir()
    (site / "tmp" / f"fcp-run-{pid}-abcd").mkdir()
    _next_run(site)
    assert not stale.exists() and live.exists()
    assert not (site / "tmp" / f"fcp-run-{pid}-abcd").exists()


@pytest.mark.slow
def test_random_kills_leave_complete_runs_or_nothing(site):
    """Runs killed (SIGKILL, SIGTERM in turn) at random moments (seeded, bounded): the invariant
    holds after each, a SIGTERM leaves nothing of its run, and the archive and the folders agree
    once the next command has run."""
    rng = random.Random(20261215)
    completed = 0
    for i in range(6):
        process = subprocess.Popen([sys.executable, "-m", "fcp", "run", str(site / "rosetta" / "FCP-AC9200.yaml"),
                                    "--out", str(site / "runs" / f"r{i}")], cwd=site, env=_env(site),
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.3, 2.5))
        if i % 2:  # SIGTERM: handled once fcp runs (143), the default action before (-15)
            process.terminate()
            code = process.wait(timeout=30)
            assert code in (0, 143, -signal.SIGTERM), code
            if code != 0:
                assert not (site / "runs" / f"r{i}").exists()
                assert not [p for p in (site / "runs").iterdir() if p.name.startswith(f".r{i}.partial-")]
        else:
            process.kill()
            code = process.wait(timeout=30)
        completed += code == 0
        _assert_stack_only_in_archived_runs(site)
    _next_run(site)
    _assert_settled(site)
    assert len(_runs(site)) >= completed + 1


SHUTDOWN = """
import os, signal, sys, time
from fcp.run import interrupts
interrupts.hold_until_exit = True  # as the fcp command sets it
with interrupts.handled():
    pass  # a complete run


class Freed:
    def __del__(self):  # while the interpreter frees the modules, after its atexit callbacks
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.2)
        print("freed", flush=True)


freed = Freed()
sys.exit(0)
"""


def test_a_signal_during_python_shutdown_does_not_change_the_exit_code(site):
    """Python gives every signal with a Python handler its default action back before it frees its
    modules: a SIGTERM then ended complete, archived runs with -15 (what the random kills found
    under load). The signal comes here from the freeing itself, deterministically."""
    result = subprocess.run([sys.executable, "-c", SHUTDOWN], cwd=site, env=_env(site), capture_output=True,
                            text=True, timeout=60, check=False)
    assert (result.returncode, result.stdout) == (0, "freed\n"), result.stderr


KILLS_UNDER_LOAD = 40


@pytest.mark.slow
def test_sigterm_near_the_end_of_runs_under_load(site):
    """The bounded CI variant of the random kills above, aimed at the end of the run on a loaded
    CPU, KILLS_UNDER_LOAD times: there Python's shutdown gives the signals their default action back
    before it frees its modules, which killed complete, archived runs with -15 (the window
    engine/run/interrupts.py closes; before, 7 of 200 SIGTERMs sent 0.8 to 3 s into loaded runs hit
    it, and this loop failed at its first kill). A process spinning on the CPU widens the windows as
    the shared machine's own load does."""
    load = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    codes: Counter = Counter()
    try:
        start = time.monotonic()
        _next_run(site, "probe")
        duration = time.monotonic() - start  # a whole run, start-up and shutdown included
        rng = random.Random(20260523)
        for i in range(KILLS_UNDER_LOAD):
            out = site / "runs" / f"k{i}"
            process = subprocess.Popen([sys.executable, "-m", "fcp", "run", str(site / "rosetta" / "FCP-AC9200.yaml"),
                                        "--out", str(out)], cwd=site, env=_env(site),
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(rng.uniform(0.5, 1.3) * duration)
            process.terminate()
            code = process.wait(timeout=60)
            codes[code] += 1
            assert code in (0, 143, -signal.SIGTERM), code
            if code != 0:
                assert not out.exists(), f"kill {i}: exit {code}, but {out} is there ({sorted(p.name for p in out.iterdir())})"
                assert not [p for p in (site / "runs").iterdir() if p.name.startswith(f".k{i}.partial-")]
            else:
                assert out.resolve() in {Path(r.output_dir) for r in _runs(site)}, f"kill {i}: exit 0, {out} not archived"
            _assert_stack_only_in_archived_runs(site)
    finally:
        load.kill()
        load.wait()
    _next_run(site)
    _assert_settled(site)
    print(f"exit codes of the {KILLS_UNDER_LOAD} runs killed: {dict(codes)}")


def test_failed_render_leaves_nothing(invoke, site, monkeypatch):
    """A full disk while the folder is written: 'cannot write DIR: reason', exit 1, nothing left."""
    import errno

    from fcp.run import artefacts

    real = artefacts._write_text

    def full(path, text):
        if path.name == "checklist.html":
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        real(path, text)

    monkeypatch.setattr(artefacts, "_write_text", full)
    out = site / "runs" / "run"
    result = invoke("run", site / "rosetta" / "FCP-AC9200.yaml", "--out", out)
    assert result.exit_code == 1
    partial = site / "runs" / f".run.partial-{os.getpid()}"
    assert result.output == (f"cannot write {out}: No space left on device ({partial / 'checklist.html'})\n"
                             "Hint: choose another --out (a folder that does not exist, on a writable file system with room)\n")
    assert list((site / "runs").iterdir()) == [] and RunArchive().runs() == []


def test_a_run_calling_a_sub_procedure_leaves_no_temporary_folder(site):
    from tests.language.test_subprocedure import CHILD, PARENT

    (site / "rosetta" / "FCP-AC9001.yaml").write_text(CHILD)
    (site / "rosetta" / "FCP-AC9000.yaml").write_text(PARENT)
    result = _fcp(site, "dry-run", site / "rosetta" / "FCP-AC9000.yaml", "--out", site / "runs" / "call")
    assert result.returncode == 0, result.stderr
    assert list((site / "tmp").iterdir()) == []
