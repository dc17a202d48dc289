"""Start-up cost of the commands, as whole processes, in ratios to the import floor.

Run: ``.venv/bin/python bench/bench_commands.py [--repeats N] [--no-bytecode-cache]``.  Times (CPU
time, user + system, of each whole process, medians of N runs, all in this run so the ratios
compare like with like; CPU rather than wall clock because the machine is often shared):

- the import floor: ``python -c "import numpy, yaml, jinja2, click, jsonschema"`` — what any
  command of fcp pays before it does anything of its own;
- ``fcp validate`` of one procedure (FCP-AC0410);
- ``fcp dry-run FCP-AC0600`` (plots included) into a fresh folder;
- the same dry run with OpenBLAS threads on every core, as without fcp's single-thread default.

and prints each command's ratio to the floor against the goals of issue 7 (validate <= 1.5x,
dry-run <= 4x).  Plain Python, no external timing tool; the environment is the caller's (so a
user's OPENBLAS_NUM_THREADS, if any, is kept), except that the processes keep bytecode caches (in a
temporary PYTHONPYCACHEPREFIX, even where PYTHONDONTWRITEBYTECODE is set) as an installed fcp does:
without them every run would compile fcp's modules again, which no user pays; likewise fcp's own
cache of compiled Jinja templates (``FCP_CACHE_DIR``, a temporary folder here) is warmed by a first
run, as it is after a user's first run.  ``--no-bytecode-cache`` measures with the caller's Python
setting and without the template cache instead.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
FLOOR = [sys.executable, "-c", "import numpy, yaml, jinja2, click, jsonschema"]
FCP = [sys.executable, "-m", "fcp"]
GOALS = {"validate": 1.5, "dry-run": 4.0}


def _cpu_seconds(argv: list[str], env: dict) -> float:
    """User + system CPU time of one whole process (waited for with its resource usage)."""
    process = subprocess.Popen(argv, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(process.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(argv)} failed ({os.waitstatus_to_exitcode(status)}):\n{process.stderr.read().decode()}")
    process.stderr.close()
    return usage.ru_utime + usage.ru_stime


def _median_seconds(command: list[str], repeats: int, env: dict, fresh_out: bool = False) -> float:
    times = []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as tmp:
            argv = [*command, "--out", str(Path(tmp) / "run")] if fresh_out else command
            times.append(_cpu_seconds(argv, env))
    return statistics.median(times)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--no-bytecode-cache", action="store_true",
                        help="keep the caller's PYTHONDONTWRITEBYTECODE (fcp's modules compiled at every run)")
    arguments = parser.parse_args()
    repeats = arguments.repeats
    with tempfile.TemporaryDirectory() as pycache, tempfile.TemporaryDirectory() as fcp_cache:
        env = dict(os.environ)
        if arguments.no_bytecode_cache:
            env["FCP_CACHE_DIR"] = ""  # no template cache
        else:
            env.pop("PYTHONDONTWRITEBYTECODE", None)
            env["PYTHONPYCACHEPREFIX"] = pycache
            env["FCP_CACHE_DIR"] = fcp_cache
        validate_command = [*FCP, "validate", "procedures/rosetta/FCP-AC0410.yaml"]
        dry_run_command = [*FCP, "dry-run", "FCP-AC0600", "--param", "mode=out_of_plane"]
        for command, fresh in ((FLOOR, False), (validate_command, False), (dry_run_command, True)):
            _median_seconds(command, 1, env, fresh)  # warm the file cache and the bytecode caches
        floor = _median_seconds(FLOOR, repeats, env)
        validate = _median_seconds(validate_command, repeats, env)
        dry_run = _median_seconds(dry_run_command, max(3, repeats // 3), env, fresh_out=True)
        threaded = _median_seconds(dry_run_command, max(3, repeats // 3),
                                   {**env, "OPENBLAS_NUM_THREADS": str(os.cpu_count() or 2)}, fresh_out=True)
    print(f"(CPU time, medians; bytecode caches {'as the caller set them' if arguments.no_bytecode_cache else 'on'})")
    print(f"import floor       {floor * 1000:7.0f} ms")
    for name, seconds in (("validate", validate), ("dry-run", dry_run)):
        ratio = seconds / floor
        verdict = "meets" if ratio <= GOALS[name] else "misses"
        print(f"fcp {name:<14} {seconds * 1000:7.0f} ms  {ratio:5.2f}x the floor ({verdict} the goal <= {GOALS[name]}x)")
    print(f"fcp dry-run, OPENBLAS_NUM_THREADS={os.cpu_count() or 2} (fcp's default is 1): {threaded * 1000:.0f} ms, "
          f"{threaded / dry_run:.2f}x the default")
    return 0


if __name__ == "__main__":
    sys.exit(main())
