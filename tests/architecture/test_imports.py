"""The layers of fcp hold (import-linter's contracts in pyproject.toml, .ci/lint-imports) and no
module imports itself back through others: imports inside functions count. Both checks are shown
to catch what they are for, an upward import and a cycle planted in a staged copy."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import grimp
import pytest

REPO = Path(__file__).resolve().parents[2]
LINT = REPO / ".ci" / "lint-imports"


def stage(where: Path) -> Path:
    """fcp as installed: engine/ as fcp/, algorithms/ as fcp/algorithms/ (Python files only)."""
    only_python = shutil.ignore_patterns("__pycache__", "*.pyc", "*.txt")
    shutil.copytree(REPO / "engine", where / "fcp", ignore=only_python)
    shutil.copytree(REPO / "algorithms", where / "fcp" / "algorithms", ignore=only_python)
    return where


def cycles(stage_dir: Path) -> list[list[str]]:
    """The strongly connected components of more than one module of fcp's import graph (Tarjan)."""
    code = (
        "import grimp, json, sys\n"
        "g = grimp.build_graph('fcp', cache_dir=None)\n"
        "print(json.dumps({m: sorted(g.find_modules_directly_imported_by(m)) for m in g.modules}))\n")
    out = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(stage_dir)},
                         capture_output=True, text=True, check=True).stdout
    import json

    edges = json.loads(out)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, []):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in sorted(edges):
        if v not in index:
            strong(v)
    return found


def lint(stage_dir: Path | None = None) -> subprocess.CompletedProcess:
    if stage_dir is None:
        return subprocess.run([sys.executable, str(LINT)], capture_output=True, text=True, cwd=REPO)
    env = {**os.environ, "PYTHONPATH": str(stage_dir)}
    linter = Path(sys.executable).with_name("lint-imports")
    return subprocess.run([str(linter), "--no-cache"], capture_output=True, text=True, cwd=REPO, env=env)


@pytest.mark.slow
def test_every_contract_is_kept():
    result = lint()
    assert result.returncode == 0, result.stdout + result.stderr
    assert "2 kept, 0 broken" in result.stdout


def test_the_import_graph_has_no_cycle(tmp_path):
    assert cycles(stage(tmp_path)) == []


@pytest.mark.slow
def test_an_upward_import_breaks_the_layers_and_is_named(tmp_path):
    staged = stage(tmp_path)
    units = staged / "fcp" / "language" / "units.py"
    units.write_text(units.read_text() + "\n\ndef _late():\n    from fcp.run import runner  # noqa\n")
    result = lint(staged)
    assert result.returncode != 0
    assert "fcp.language.units -> fcp.run.runner" in result.stdout


@pytest.mark.slow
def test_the_algorithms_importing_the_engine_breaks_a_contract(tmp_path):
    staged = stage(tmp_path)
    quaternion = staged / "fcp" / "algorithms" / "quaternion.py"
    quaternion.write_text(quaternion.read_text() + "\nfrom fcp.errors import Problem  # noqa\n")
    result = lint(staged)
    assert result.returncode != 0
    assert "fcp.algorithms.quaternion -> fcp.errors" in result.stdout


def test_a_cycle_hidden_in_a_function_is_found(tmp_path):
    staged = stage(tmp_path)
    timebase = staged / "fcp" / "language" / "timebase.py"
    timebase.write_text(timebase.read_text() + "\n\ndef _late():\n    from fcp.language import params  # noqa\n")
    assert ["fcp.language.params", "fcp.language.timebase"] in cycles(staged)
