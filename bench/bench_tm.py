"""TM reader and `fcp run` against the TM length: 24 h of 8 Hz TM vs 1 h, and the reader vs pyarrow.csv.

Run: ``.venv/bin/python bench/bench_tm.py`` (standalone; the reader comparison needs pyarrow,
a dependency of fcp that fcp can do without).

It writes, in a temporary folder, 1 h and 24 h of FCP-AC0600 TM at 8 Hz (the IMP rates, the wheel
momenta, AOCMS_PHASE, RCS_ORB_STATUS) with the wheel off-loading 10 s after the start, as a
recorded pass followed by hours of NM, then prints:

* the reader (fcp.tm.csv_reader.read_tm_csv) vs ``pyarrow.csv.read_csv`` (one thread, and
  its default of several) on the 24 h file dated in OBT, then the same file dated in UTC: CPU
  time, medians of calls in turn, after checking that both read the same numbers; goal: <= 2x.
  The reader without pyarrow (its numpy paths, as where pyarrow is not installed) for reference;
* whole ``fcp run FCP-AC0600 --tm ...`` processes on 24 h vs 1 h: CPU time (user + system) and
  peak memory (max RSS) of each child process from ``os.wait4`` (its rusage), medians of several
  runs interleaved, BLAS on one thread (its spinning threads are noise here, not TM work); goals:
  CPU <= 1.5x, peak memory <= 2x.
"""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fcp.algorithms import gyro_simulator  # noqa: E402
from fcp.language.mission import load_mission  # noqa: E402
from fcp.tm.csv_reader import read_tm_csv  # noqa: E402
from fcp.resources import data_dir  # noqa: E402

F_TM_HZ = 8.0
T_WOL_OBT_S = 100_000.0
H_RW_INIT = (8.74, 11.02, 11.41)  # RO-MMT-TN-2180 §14.5.1, N.m.s
DELTA_H_RW = (0.82, 0.0, -0.82)  # RO-MMT-TN-2180 §14.5.1, out of plane
COLUMNS = {"NACW0P00": "rate_x", "NACW0P01": "rate_y", "NACW0P02": "rate_z", "NACW0G06": "h_rw_a",
           "NACW0G0I": "h_rw_b", "NACW0G0U": "h_rw_c", "AOCMS_PHASE": "aocms_phase", "RCS_ORB_STATUS": "rcs_orb"}
RUNS = 5  # whole processes per TM length (medians)
REPEATS = 9  # reader calls per reader (medians)


def write_tm(path: Path, hours: float) -> Path:
    """`hours` of 8 Hz TM: 10 s of NM, the off-loading, then NM until the end."""
    with np.errstate(over="ignore"):  # the simulator's exp() of the samples before the firing
        channels = gyro_simulator.simulate_calibration_tm(
            "out_of_plane", H_RW_INIT, DELTA_H_RW, t_wol=T_WOL_OBT_S, t_before=10.0,
            duration=hours * 3600.0 - 10.0, f_tm=F_TM_HZ, seed=3)
    columns = [[repr(float(v)) for v in channels["obt"]]]
    for channel in COLUMNS.values():
        values = channels[channel]
        columns.append([repr(float(v)) for v in values] if values.dtype.kind == "f" else [str(v) for v in values])
    # the ground's TC history, as a pass records it (and as a dry run simulates it): FCP-AC0600's
    # TCs released one per second from the first sample, in stack order, each accepted 0.25 s
    # later; its verify steps count from the release of WOL_MGR.switch_on
    released, accepted = [""] * len(columns[0]), [""] * len(columns[0])
    for k, tc_id in enumerate(_stacked_tc_ids()):
        released[int(k * F_TM_HZ)], accepted[int((k + 0.25) * F_TM_HZ)] = tc_id, tc_id
    columns += [released, accepted]
    with open(path, "w", encoding="utf-8", newline="") as handle:
        handle.write(",".join(["obt", *COLUMNS, "TCH_RELEASED", "TC_ACCEPTED"]) + "\n")
        handle.writelines(",".join(row) + "\n" for row in zip(*columns))
    return path


def _stacked_tc_ids() -> list[str]:
    """TC identifiers of FCP-AC0600's TC steps, in stack order."""
    from fcp.language.procedure import load_procedure

    procedure = load_procedure(data_dir("procedures") / "rosetta" / "FCP-AC0600.yaml")
    return [procedure.mission.commands[step.id].id for step in procedure.steps if step.kind == "tc"]


def median_cpu(functions: dict, repeats: int = REPEATS) -> dict[str, float]:
    """Median CPU time (user + system of this process, all threads) of each function, the
    functions called in turn ``repeats`` times so that a busy moment of the machine hits all."""
    times: dict[str, list[float]] = {name: [] for name in functions}
    for _ in range(repeats):
        for name, function in functions.items():
            start = time.process_time()
            function()
            times[name].append(time.process_time() - start)
    return {name: statistics.median(values) for name, values in times.items()}


def utc_copy(path: Path) -> Path:
    """The same TM dated in UTC (``YYYY-MM-DDTHH:MM:SS.ffffffZ``, 8 Hz across many minutes)."""
    from fcp.language.timebase import format_utc

    out = path.with_name(path.stem + "_utc.csv")
    with open(path, encoding="utf-8") as source, open(out, "w", encoding="utf-8", newline="") as target:
        header = source.readline()
        target.write("utc" + header[3:])
        epoch = 1.0e9  # UTC 2001-09-09T01:46:40Z + OBT
        for line in source:
            obt, rest = line.split(",", 1)
            date = format_utc(epoch + float(obt))  # milliseconds; written with microseconds
            target.write(f"{date[:-1]}000Z,{rest}")
    return out


def reader_vs_pyarrow(path: Path) -> None:
    try:
        import pyarrow.csv as pcsv
    except ImportError:
        print("reader vs pyarrow.csv: skipped (pip install pyarrow to compare)")
        return
    import fcp.tm.csv_chunks as chunks

    definitions = load_mission(data_dir("procedures") / "rosetta").tm
    one_thread = pcsv.ReadOptions(use_threads=False)
    for tm_path in (path, utc_copy(path)):
        tm = read_tm_csv(tm_path, definitions)
        table = pcsv.read_csv(tm_path, read_options=one_thread)
        if tm.base == "obt":
            assert np.array_equal(tm.times, table.column("obt").to_numpy())
        for mnemonic in COLUMNS:
            ours, theirs = tm.columns[mnemonic].values, table.column(mnemonic).to_numpy(zero_copy_only=False)
            assert np.array_equal(ours, theirs) if ours.dtype.kind == "f" else list(ours) == list(theirs), mnemonic

        def numpy_only(tm_path=tm_path):  # the reader where pyarrow is not installed
            saved, chunks._ARROW[:] = chunks._ARROW[:], [None]
            try:
                read_tm_csv(tm_path, definitions)
            finally:
                chunks._ARROW[:] = saved

        # pyarrow turns the UTC column into timestamps (its own date parser): as text, the
        # cheapest read pyarrow can do of that file, for a stricter comparison
        as_text = pcsv.ConvertOptions(column_types={"utc": "string"})
        cpu = median_cpu({"fcp": lambda: read_tm_csv(tm_path, definitions),
                          "arrow": lambda: pcsv.read_csv(tm_path, read_options=one_thread),
                          "arrow text": lambda: pcsv.read_csv(tm_path, read_options=one_thread, convert_options=as_text),
                          "arrow threads": lambda: pcsv.read_csv(tm_path),
                          "fcp numpy": numpy_only})
        size_mb = tm_path.stat().st_size / 1e6
        print(f"reader, 24 h in {tm.base.upper()} ({tm.times.size} rows, {size_mb:.0f} MB), CPU median of {REPEATS}:")
        print(f"  fcp read_tm_csv               {cpu['fcp']:6.3f} s   ratio fcp/pyarrow {cpu['fcp'] / cpu['arrow']:5.2f}  (goal <= 2)")
        print(f"  pyarrow.csv, 1 thread         {cpu['arrow']:6.3f} s")
        if tm.base == "utc":
            print(f"  pyarrow.csv, dates as text    {cpu['arrow text']:6.3f} s   ratio fcp/pyarrow {cpu['fcp'] / cpu['arrow text']:5.2f}")
        print(f"  pyarrow.csv, threads          {cpu['arrow threads']:6.3f} s   ratio fcp/pyarrow {cpu['fcp'] / cpu['arrow threads']:5.2f}")
        print(f"  fcp without pyarrow (numpy)   {cpu['fcp numpy']:6.3f} s   ratio fcp/pyarrow {cpu['fcp numpy'] / cpu['arrow']:5.2f}")


# A forked child starts with its parent's peak RSS (Linux keeps the high-water mark across fork
# and exec), and this process holds the generated TM: each `fcp run` is started by a small,
# fresh Python that reports the child's rusage from os.wait4.
_SPAWNER = """
import os, subprocess, sys
process = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
stderr = process.stderr.read()
_, status, usage = os.wait4(process.pid, 0)
code = os.waitstatus_to_exitcode(status)
print(code, usage.ru_utime + usage.ru_stime, usage.ru_maxrss)
sys.stderr.write(stderr.decode(errors="replace")[-2000:] if code else "")
"""


def fcp_run(tm: Path, workdir: Path, k: int) -> tuple[float, float]:
    """CPU seconds (user + system) and max RSS (MiB) of one `fcp run` process."""
    out = workdir / f"run-{tm.stem}-{k}"
    env = dict(os.environ, FCP_ARCHIVE=str(workdir / f"archive-{tm.stem}-{k}.sqlite"))
    # BLAS threads spinning in the estimator's SVD cost CPU time that has nothing to do with the
    # TM length and varies from run to run: one thread, unless the caller chose otherwise
    for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(variable, "1")
    # approved in the run's archive first (fcp run refuses unapproved content), outside the measure
    subprocess.run([sys.executable, "-m", "fcp", "approve", "FCP-AC0600", "--by", "bench"], env=env,
                   capture_output=True, text=True, check=True)
    done = subprocess.run([sys.executable, "-c", _SPAWNER, sys.executable, "-m", "fcp", "run", "FCP-AC0600",
                           "--param", "mode=out_of_plane", "--tm", str(tm), "--out", str(out)],
                          env=env, capture_output=True, text=True, check=True)
    code, cpu, maxrss = done.stdout.split()
    if int(code) != 0:
        raise SystemExit(f"fcp run on {tm.name} failed ({code}): {done.stderr}")
    # ru_maxrss is in KiB on Linux, in bytes on macOS
    return float(cpu), int(maxrss) / (2**20 if sys.platform == "darwin" else 2**10)


def runs_24h_vs_1h(short: Path, long: Path, workdir: Path) -> None:
    measured: dict[str, list[tuple[float, float]]] = {short.stem: [], long.stem: []}
    for k in range(RUNS):  # interleaved, so that a busy moment of the machine hits both
        for tm in (short, long):
            measured[tm.stem].append(fcp_run(tm, workdir, k))
    cpu = {name: statistics.median(c for c, _ in values) for name, values in measured.items()}
    rss = {name: statistics.median(r for _, r in values) for name, values in measured.items()}
    print(f"fcp run FCP-AC0600, median of {RUNS} processes:")
    for name in measured:
        print(f"  {name:6s}  CPU {cpu[name]:6.2f} s   max RSS {rss[name]:7.1f} MiB")
    print(f"  24 h / 1 h: CPU {cpu[long.stem] / cpu[short.stem]:5.2f} (goal <= 1.5)   "
          f"max RSS {rss[long.stem] / rss[short.stem]:5.2f} (goal <= 2)")


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="fcp-bench-tm-") as folder:
        workdir = Path(folder)
        short, long = write_tm(workdir / "tm_1h.csv", 1.0), write_tm(workdir / "tm_24h.csv", 24.0)
        reader_vs_pyarrow(long)
        runs_24h_vs_1h(short, long, workdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
