"""Start-up of the CLI: heavy libraries only where used, single-threaded BLAS by default.

Speed itself is measured by bench/bench_commands.py (ratios, never timed assertions here)."""
from __future__ import annotations

import pytest

import json
import subprocess
import sys

from fcp.cli.app import single_threaded_blas_default

from tests.conftest import REPO

_PROBE = """
import json, os, sys
sys.argv = ["fcp", *sys.argv[1:]]
from fcp.cli.app import main
try:
    main()
except SystemExit:
    pass
print(json.dumps({"modules": sorted(sys.modules), "threads": os.environ.get("OPENBLAS_NUM_THREADS")}))
"""


def _probe(*args, env=None):
    done = subprocess.run([sys.executable, "-c", _PROBE, *args], cwd=REPO, capture_output=True, text=True, env=env)
    return json.loads(done.stdout.splitlines()[-1])


def test_validate_imports_neither_scipy_numerics_nor_matplotlib():
    modules = set(_probe("validate", "procedures/rosetta/FCP-AC0600.yaml")["modules"])
    heavy = sorted(m for m in modules if m.startswith(("scipy.linalg", "scipy.optimize", "matplotlib", "cvxpy")))
    assert heavy == []
    # algorithms are loaded on first call only; the one UTC parser (plain Python) is the engine's time base
    assert sorted(m for m in modules if m.startswith("fcp.algorithms.")) == ["fcp.algorithms.timescales"]
    assert "erfa" not in modules  # ERFA's leap-second table is read when a UTC date is first converted
    assert "fcp.language.registry" in modules  # the registry itself was loaded: validate checks the ports


def test_blas_is_single_threaded_unless_the_user_chose():
    environ = {"OPENBLAS_CORETYPE": "Haswell"}
    single_threaded_blas_default(environ)
    assert environ == {"OPENBLAS_CORETYPE": "Haswell", "OPENBLAS_NUM_THREADS": "1"}
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        chosen = {name: "4"}
        single_threaded_blas_default(chosen)
        assert chosen == {name: "4"}


def test_the_fcp_command_sets_the_default_before_numpy_loads():
    import os

    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    assert _probe("algorithms", env=env)["threads"] == "1"
    assert _probe("algorithms", env={**env, "OMP_NUM_THREADS": "2"})["threads"] is None


@pytest.mark.slow
def test_dry_run_of_fcp_ac0600_imports_no_scipy(tmp_path):
    """The FCP-AC0600 estimator runs on numpy alone (issue 7: scipy.optimize was a quarter of the
    dry run); plots still import matplotlib."""
    import os

    env = {**os.environ, "FCP_ARCHIVE": str(tmp_path / "runs.sqlite"), "FCP_CACHE_DIR": str(tmp_path / "cache")}
    modules = set(_probe("dry-run", "FCP-AC0600", "--param", "mode=out_of_plane", "--out", str(tmp_path / "run"),
                         env=env)["modules"])
    assert (tmp_path / "run" / "tc_stack.json").is_file()
    assert sorted(m for m in modules if m == "scipy" or m.startswith("scipy.")) == []
    assert "matplotlib.figure" in modules


def _dry_run_with_cache(tmp_path, cache: str, out: str):
    import os

    env = {**os.environ, "FCP_ARCHIVE": str(tmp_path / "runs.sqlite"), "FCP_CACHE_DIR": cache}
    return subprocess.run([sys.executable, "-m", "fcp", "dry-run", "FCP-AC0410", "--param", "q_target=1,0,0,0",
                           "--param", "sun_direction=0.9,0.1,-0.3", "--out", str(tmp_path / out)],
                          cwd=REPO, capture_output=True, text=True, env=env)


def test_compiled_templates_are_cached_between_runs(tmp_path):
    cache = tmp_path / "cache"
    first = _dry_run_with_cache(tmp_path, str(cache), "run1")
    assert first.returncode == 0, first.stderr
    entries = sorted(p.name for p in (cache / "templates").iterdir())
    assert entries and all(name.endswith(".cache") for name in entries)
    second = _dry_run_with_cache(tmp_path, str(cache), "run2")
    assert second.returncode == 0, second.stderr
    assert sorted(p.name for p in (cache / "templates").iterdir()) == entries  # reused, not rewritten anew
    assert (tmp_path / "run1" / "checklist.md").read_text() != ""
    assert ((tmp_path / "run1" / "tc_stack.txt").read_text().splitlines()[2:]
            == (tmp_path / "run2" / "tc_stack.txt").read_text().splitlines()[2:])


def test_an_unusable_template_cache_costs_only_the_compile(tmp_path):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the cache folder would be\n")
    for cache, out in ((str(blocker), "run1"), ("", "run2")):  # cannot be made; turned off
        done = _dry_run_with_cache(tmp_path, cache, out)
        assert done.returncode == 0, done.stderr
        assert done.stderr == ""
        assert (tmp_path / out / "tc_stack.json").is_file()
