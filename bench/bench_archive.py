"""`fcp history` on an archive of 10,000 runs: list columns only vs decoding every row.

Run: ``.venv/bin/python bench/bench_archive.py``.  Builds a 10,000-run archive in a temporary
folder from the report of a real FCP-AC0600 dry run (as `fcp run` records it: summarised rows of at
most 16 KB), then times, best of several runs each, with a new connection every time as the CLI
does:

- ``fcp history`` as the CLI runs it (commands.show_history: query + the printed table) for
  several filters (--limit 20, --limit 10000, --procedure with 10000);
- baseline 1: ``SELECT count(*) FROM runs`` (the floor: opening the database and one query);
- baseline 2: the decode-all path of fcp 0.1.0's history (``RunArchive.runs``: every column of
  every listed row, its JSON decoded).

Then the whole ``fcp history`` process for the same filters, against the start-up floor
``python -c "import click, sqlite3"``. Prints each time, history/count ratio and decode-all/history ratio, after checking that both paths
list the same runs.  Issue 7's goal: history < 0.5 s for any filter on 10,000 runs.
"""
from __future__ import annotations

import contextlib
import io
import json
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fcp.run.archive import RunArchive  # noqa: E402
from fcp.cli.commands import show_history  # noqa: E402

RUNS = 10_000
PROCEDURES = 7  # runs spread over this many procedure ids, so that --procedure filters


def _best_of(function, repeats=5):
    best, result = float("inf"), None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def build(folder: Path) -> Path:
    run = folder / "run"
    subprocess.run([sys.executable, "-m", "fcp", "dry-run", "FCP-AC0600", "--param", "mode=in_plane", "--out", str(run)],
                   check=True, capture_output=True, cwd=Path(__file__).resolve().parents[1])
    report = json.loads((run / "report.json").read_text())
    path = folder / "runs.sqlite"
    archive = RunArchive(path)
    archive.record(report, str(run), "2026-01-01T00:00:00Z", "2026-01-01T00:00:05Z")
    with sqlite3.connect(path) as connection:
        columns = [r[1] for r in connection.execute("PRAGMA table_info(runs)") if r[1] != "run_id"]
        while connection.execute("SELECT count(*) FROM runs").fetchone()[0] < RUNS:  # doubling
            connection.execute(f"INSERT INTO runs ({', '.join(columns)}) SELECT {', '.join(columns)} FROM runs "
                               f"LIMIT {RUNS} - (SELECT count(*) FROM runs)")
        connection.execute(f"UPDATE runs SET procedure_id = 'FCP-AC06' || printf('%02d', run_id % {PROCEDURES})")
    return path


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="bench-archive-") as tmp:
        path = build(Path(tmp))
        size_mb = path.stat().st_size / 1e6
        archive = RunArchive(path)

        def count():
            connection = sqlite3.connect(path)
            try:
                return connection.execute("SELECT count(*) FROM runs").fetchone()[0]
            finally:
                connection.close()

        def history(procedure, limit):
            with contextlib.redirect_stdout(io.StringIO()) as out:
                show_history(procedure, limit, path)
            return out.getvalue()

        assert count() == RUNS
        t_count, _ = _best_of(count)
        print(f"archive: {RUNS} runs, {size_mb:.1f} MB; SELECT count(*): {t_count * 1e3:.2f} ms")
        for procedure, limit in ((None, 20), (None, RUNS), ("FCP-AC0603", RUNS)):
            t_history, text = _best_of(lambda: history(procedure, limit))
            t_decode, rows = _best_of(lambda: archive.runs(procedure, limit), repeats=2)
            listed = [int(line.split()[0]) for line in text.splitlines()[1:]]
            assert listed == [r.run_id for r in rows], "both paths list the same runs"
            label = f"--limit {limit}" + (f" --procedure {procedure}" if procedure else "")
            print(f"history {label:<34} {len(listed):>5} rows  {t_history * 1e3:8.1f} ms  "
                  f"history/count {t_history / t_count:6.1f}x  decode-all/history {t_decode / t_history:6.1f}x"
                  f"  (goal < 500 ms: {'ok' if t_history < 0.5 else 'MISSED'})")
        # the whole command as an operator runs it, against the start-up floor of its libraries
        floor, _ = _best_of(lambda: subprocess.run([sys.executable, "-c", "import click, sqlite3"], check=True), 3)
        for extra in (["--limit", "20"], ["--limit", str(RUNS)], ["--procedure", "FCP-AC0603", "--limit", str(RUNS)]):
            t_process, _ = _best_of(lambda: subprocess.run([sys.executable, "-m", "fcp", "history", "--archive", str(path),
                                                            *extra], check=True, capture_output=True), 3)
            print(f"process fcp history {' '.join(extra):<30} {t_process * 1e3:8.1f} ms  "
                  f"vs python -c 'import click, sqlite3' {t_process / floor:5.1f}x"
                  f"  (goal < 500 ms: {'ok' if t_process < 0.5 else 'MISSED'})")


if __name__ == "__main__":
    main()
