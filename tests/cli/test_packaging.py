"""The distribution as a user installs it: one wheel, one import package ``fcp``, run from outside
the repository (no checkout folder on the path)."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """``pip wheel .`` then the wheel unpacked by pip into a folder of its own (its dependencies
    are this environment's). The wheel is built from a copy of the checkout without its build/
    folder: setuptools copies modules into build/lib and never removes one deleted from the
    source, so a wheel built in a checkout that has one can ship modules that no longer exist."""
    work = tmp_path_factory.mktemp("wheel")
    source = work / "source"
    shutil.copytree(REPO, source, ignore=shutil.ignore_patterns(
        ".git", ".venv", "build", "*.egg-info", "__pycache__", "fcp-runs", "site", ".pytest_cache"))
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(work / "dist"), str(source)],
                           capture_output=True, text=True, check=False)
    if built.returncode != 0:
        pytest.fail(f"pip wheel failed:\n{built.stderr[-2000:]}")
    (wheel,) = (work / "dist").glob("fcp-*.whl")
    target = work / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(wheel)],
                   capture_output=True, text=True, check=True)
    return wheel, target


def _fcp(target: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(target), "FCP_ARCHIVE": str(cwd / "runs.sqlite")}
    return subprocess.run([sys.executable, "-m", "fcp", *args], cwd=cwd, env=env, capture_output=True, text=True,
                          check=False, timeout=300)


@pytest.mark.slow
def test_the_wheel_has_one_top_level_package(installed):
    wheel, _ = installed
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert tops == {"fcp"}
    for inside in ("fcp/__main__.py", "fcp/cli/app.py", "fcp/algorithms/slew.py", "fcp/procedures/rosetta/tc.yaml",
                   "fcp/templates/checklist.html.j2", "fcp/schemas/procedure.schema.json", "fcp/language/units.txt"):
        assert inside in names, inside
    # every subpackage of engine/ (the package fcp in the repository), at any depth, is in the wheel
    for package in sorted(p.parent.relative_to(REPO / "engine") for p in (REPO / "engine").glob("*/**/__init__.py")):
        assert f"fcp/{package.as_posix()}/__init__.py" in names, package.as_posix()


def test_installed_wheel_validates_and_dry_runs_outside_the_repository(installed, tmp_path):
    _, target = installed
    where = subprocess.run(
        [sys.executable, "-c", "import fcp, fcp.algorithms.slew as s; print(fcp.__file__); print(s.__file__)"],
        cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(target)}, capture_output=True, text=True, check=True)
    assert all(line.startswith(str(target)) for line in where.stdout.split()), where.stdout  # not the checkout
    procedures = target / "fcp" / "procedures" / "rosetta"
    validated = _fcp(target, tmp_path, "validate", str(procedures))
    assert validated.returncode == 0, validated.stderr
    assert validated.stdout.count(": ok (") >= 6
    run = _fcp(target, tmp_path, "dry-run", "FCP-AC0600", "--param", "mode=torsion", "--out", str(tmp_path / "run"))
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "run" / "tc_stack.json").is_file() and (tmp_path / "run" / "checklist.html").is_file()
    version = _fcp(target, tmp_path, "-V")
    assert version.returncode == 0 and version.stdout.startswith("fcp ")
