"""Live TM: following a file that grows to a day of 8 Hz TM vs reading it once.

Run: ``.venv/bin/python bench/bench_live_tm.py`` (standalone).

It writes 24 h of FCP-AC0600 TM at 8 Hz (bench_tm.py's file, 691 201 rows, 35 MB), reads it once
with read_tm_csv (the baseline, CPU best of 3), then appends the same bytes to a new file in N
pieces cut at arbitrary byte offsets (mid-line) and polls a LiveTm after each append, for N =
1 000 and 10 000 polls (one every 86 s and every 8.6 s of a day).  It prints the CPU time of the
polls alone (the appends are not counted), and of the polls plus what a console asks at each poll
(the latest AOCMS_PHASE sample), as ratios to the baseline.  Goal: the polls <= 2x one read at
N = 1 000 and growing with N by the per-poll cost only (a re-parse per poll would be ~N/2 reads).
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_tm import write_tm  # noqa: E402

from fcp.tm.live_tm import LiveTm  # noqa: E402
from fcp.language.mission import load_mission  # noqa: E402
from fcp.resources import data_dir  # noqa: E402
from fcp.tm.csv_reader import read_tm_csv  # noqa: E402


def follow(data: bytes, path: Path, definitions, polls: int, query: bool) -> tuple[float, object]:
    cuts = np.sort(np.random.default_rng(polls).choice(np.arange(1, len(data)), size=polls - 1, replace=False))
    live = LiveTm(path, definitions)
    cpu = 0.0
    start = 0
    with open(path, "wb", buffering=0) as out:
        for cut in [*cuts.tolist(), len(data)]:
            out.write(data[start:cut])
            start = cut
            begin = time.process_time()
            tm = live.poll()
            if query and tm is not None:
                tm.snapshot("AOCMS_PHASE")
            cpu += time.process_time() - begin
    live.close()
    return cpu, tm


def main() -> int:
    definitions = load_mission(data_dir("procedures") / "rosetta").tm
    with tempfile.TemporaryDirectory(prefix="fcp-bench-live-") as folder:
        source = write_tm(Path(folder) / "day.csv", 24.0)
        data = source.read_bytes()
        baseline, recorded = float("inf"), None
        for _ in range(3):
            begin = time.process_time()
            recorded = read_tm_csv(source, definitions)
            baseline = min(baseline, time.process_time() - begin)
        print(f"one read_tm_csv of 24 h at 8 Hz ({recorded.times.size} rows, {len(data) / 1e6:.0f} MB): CPU {baseline:.3f} s")
        for polls in (1_000, 10_000):
            for query in (False, True):
                path = Path(folder) / f"live-{polls}-{query}.csv"
                cpu, tm = follow(data, path, definitions, polls, query)
                assert np.array_equal(tm.files[0].times, recorded.times)
                assert np.array_equal(tm.files[0].columns["NACW0P02"].values, recorded.columns["NACW0P02"].values)
                what = "polls + latest AOCMS_PHASE" if query else "polls"
                print(f"  {polls:6d} {what:28s} CPU {cpu:7.3f} s   ratio to one read {cpu / baseline:6.2f}"
                      f"   per poll {1e3 * cpu / polls:.3f} ms")
                path.unlink()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
