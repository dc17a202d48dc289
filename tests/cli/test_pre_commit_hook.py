"""The pre-commit hook a procedure repository uses: .pre-commit-hooks.yaml at the top of fcp."""
from __future__ import annotations

import re
import shlex
import shutil

import yaml

from tests.conftest import REPO

HOOKS = yaml.safe_load((REPO / ".pre-commit-hooks.yaml").read_text())


def _hook():
    (hook,) = [h for h in HOOKS if h["id"] == "fcp-validate"]
    return hook


def test_hook_declares_what_pre_commit_needs():
    hook = _hook()
    assert {"id", "name", "entry", "language"} <= set(hook)
    assert hook["language"] == "python" and hook["pass_filenames"] is True


def test_hook_selects_procedures_but_not_the_mission_databases():
    hook = _hook()
    selected = [name for name in ("procedures/m/FCP-AC0001.yaml", "FCP-AC0002.yml", "procedures/m/spacecraft.yaml",
                                  "procedures/m/tc.yaml", "tm.yml", "README.md", "procedures/m/atc.yaml")
                if re.search(hook["files"], name) and not re.search(hook["exclude"], name)]
    assert selected == ["procedures/m/FCP-AC0001.yaml", "FCP-AC0002.yml", "procedures/m/atc.yaml"]


def test_hook_entry_runs_on_the_file_list_pre_commit_passes(invoke, tmp_path):
    """pre-commit runs ``entry`` followed by the file names: the same argument list here."""
    command, *arguments = shlex.split(_hook()["entry"])
    assert command == "fcp"
    good = tmp_path / "FCP-AC0410.yaml"
    shutil.copy(REPO / "procedures" / "rosetta" / "FCP-AC0410.yaml", good)
    bad = tmp_path / "FCP-AC0450.yaml"
    bad.write_text((REPO / "procedures" / "rosetta" / "FCP-AC0450.yaml").read_text().replace("title:", "titel:", 1))
    passed = invoke(*arguments, good)
    assert passed.exit_code == 0, passed.output
    failed = invoke(*arguments, good, bad)
    assert failed.exit_code == 1
    assert f"{bad}:" in failed.output and "unknown key 'titel'" in failed.output
    assert failed.output.splitlines()[-1] == "1 of 2 procedures valid"


def test_hook_entry_is_the_installed_console_script(tmp_path):
    """The entry names the console script pip installs with fcp (what pre-commit's python hook env has)."""
    import subprocess
    import sys
    from pathlib import Path

    command, *arguments = shlex.split(_hook()["entry"])
    script = Path(sys.executable).parent / command
    assert script.exists(), f"{script} is not installed"
    procedure = tmp_path / "FCP-AC0410.yaml"
    shutil.copy(REPO / "procedures" / "rosetta" / "FCP-AC0410.yaml", procedure)
    done = subprocess.run([str(script), *arguments, str(procedure)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(f"{procedure}: ok (FCP-AC0410 issue")
