"""Exit codes and messages of plain bad input (issue 6): 1 for what the command line names, 2 for
the command line itself, never 70; "cannot write DIR: reason" for a run folder that cannot be
written."""
from __future__ import annotations

import os
import shutil

import pytest

from fcp.cli.app import EXIT_CODES_EPILOG

from tests.conftest import AC0600, REPO

HINT = "Hint: choose another --out (a folder that does not exist, on a writable file system with room)\n"
PROCEDURE = """\
id: FCP-AC9400
title: Set the RWA A reference momentum
version: "1.0"
mission: rosetta
purpose: A run that needs no TM.
parameters:
  h: {type: number, unit: N.m.s, default: 1.5, description: reference momentum}
phases:
  preparation:
    - tc: RWA_A.set_cmd_ang_mom
      with: {ang_mom: params.h}
"""


@pytest.fixture
def quick(tmp_path, approve):
    folder = tmp_path / "rosetta"
    folder.mkdir()
    for name in ("spacecraft.yaml", "tc.yaml", "tm.yaml"):
        shutil.copy(REPO / "procedures" / "rosetta" / name, folder / name)
    (folder / "FCP-AC9400.yaml").write_text(PROCEDURE)
    return approve(folder / "FCP-AC9400.yaml")


def _partial(out) -> str:
    return str(out.parent / f".{out.name}.partial-{os.getpid()}")


@pytest.mark.parametrize("where", ["proc", "sys", "long name", "under a file"])
def test_unwritable_out_is_input_error_with_the_reason(invoke, quick, tmp_path, where):
    (tmp_path / "a-file").write_text("x")
    out, expected = {
        "proc": (tmp_path.joinpath("/proc/fcp-out"), "No such file or directory ({partial})"),
        "sys": (tmp_path.joinpath("/sys/fcp-out"), "Operation not permitted ({partial})"),
        "long name": (tmp_path / ("n" * 300), "File name too long ({partial})"),
        "under a file": (tmp_path / "a-file" / "run", f"{tmp_path / 'a-file'} is not a folder"),
    }[where]
    if where == "sys" and not os.path.isdir("/sys"):
        pytest.skip("no /sys here")
    result = invoke("run", quick, "--out", out)
    assert result.exit_code == 1, result.output
    assert result.output == f"cannot write {out}: {expected.format(partial=_partial(out))}\n{HINT}"
    assert not [p for p in tmp_path.iterdir() if ".partial-" in p.name]


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_folder(invoke, quick, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    result = invoke("run", quick, "--out", folder / "run")
    assert result.exit_code == 1
    assert result.output.startswith(f"cannot write {folder / 'run'}: Permission denied")


def test_dangling_symlink_out_is_refused(invoke, quick, tmp_path):
    (tmp_path / "link").symlink_to(tmp_path / "nowhere")
    result = invoke("run", quick, "--out", tmp_path / "link")
    assert result.exit_code == 1
    assert result.output == (f"{tmp_path / 'link'}: the output folder already exists as a symbolic link to "
                             f"{tmp_path / 'nowhere'}, which does not exist: choose another --out or remove the link\n")
    assert not (tmp_path / "nowhere").exists()


@pytest.mark.parametrize("number", [str(10**30), str(2**63)])
def test_show_of_a_huge_run_number_is_usage(invoke, number):
    result = invoke("show", number)
    assert result.exit_code == 2
    assert f"Invalid value for 'RUN_ID': {number} is not in the range 1<=x<=9223372036854775807." in result.output


def test_show_of_the_largest_run_number_is_no_such_run(invoke, quick, tmp_path):
    assert invoke("run", quick, "--out", tmp_path / "run").exit_code == 0
    result = invoke("show", 2**63 - 1)
    assert result.exit_code == 1 and result.output.startswith(f"no run {2**63 - 1} in ")


@pytest.mark.parametrize("args", [("--param", "mode"), ("--param", "mode="), ("--param", "mode=torsion", "--waive", "one_offloading_cycle")])
def test_a_missing_param_value_and_a_waive_without_reason_are_both_usage(invoke, args):
    result = invoke("dry-run", AC0600, *args)
    assert result.exit_code == 2
    if args[-1] == "one_offloading_cycle":
        assert result.output == "every --waive CHECK_ID needs its --reason TEXT (1 --waive, 0 --reason)\n"
    else:
        assert result.output == f"--param {args[1]}: no value; give --param NAME=VALUE (e.g. --param mode=torsion)\n"


def test_a_missing_required_parameter_is_input(invoke):
    result = invoke("dry-run", AC0600)
    assert result.exit_code == 1 and "--param: missing parameter 'mode'" in result.output


def test_history_of_a_missing_archive_given_explicitly_is_an_error(invoke, tmp_path):
    result = invoke("history", "--archive", tmp_path / "nonexistent" / "x.sqlite")
    assert result.exit_code == 1
    assert result.output == (f"{tmp_path / 'nonexistent' / 'x.sqlite'}: no run archive there (no such file); "
                             "check the --archive path (fcp run creates the archive)\n")
    assert not (tmp_path / "nonexistent").exists()
    result = invoke("show", "1", "--archive", tmp_path / "x.sqlite")
    assert result.exit_code == 1 and "no run archive there" in result.output


def test_history_of_the_default_archive_before_any_run_says_no_runs(invoke, tmp_path):
    result = invoke("history")
    assert result.exit_code == 0 and result.output == f"no runs in {tmp_path / 'archive.sqlite'}\n"


def test_help_epilogue_states_the_exit_codes(invoke):
    result = invoke("--help")
    assert result.exit_code == 0
    for line in EXIT_CODES_EPILOG.splitlines()[2:]:
        assert line.strip() in result.output
    assert "--waive without --reason" in result.output and "--param NAME with no =VALUE" in result.output


def test_docs_state_the_same_exit_codes():
    page = (REPO / "docs" / "operators.md").read_text()
    section = page[page.index("## Exit codes"):]
    for code in ("| 0 |", "| 1 |", "| 2 |", "| 3 |", "| 70 |", "| 130 |", "| 143 |"):
        assert code in section
    assert "`--waive` without `--reason`" in section and "`--param NAME` without `=VALUE`" in section


def test_version_option(invoke):
    from fcp import __version__

    for flag in ("-V", "--version"):
        result = invoke(flag)
        assert result.exit_code == 0 and result.output == f"fcp {__version__}\n"


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(os, "fork"), reason="RLIMIT_FSIZE is POSIX")
@pytest.mark.parametrize("command", ["dry-run", "run"])
def test_file_size_limit_as_a_full_disk_gives_exit_1_and_nothing(quick, tmp_path, command):
    """A full disk, simulated by RLIMIT_FSIZE (writes past it fail with EFBIG, SIGXFSZ ignored):
    the run folder (dry-run) or the archive (run) cannot be written; exit 1, nothing left."""
    import resource
    import signal
    import subprocess
    import sys

    def limited():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))

    env = {k: v for k, v in os.environ.items() if not k.startswith("FCP_")}
    env["FCP_ARCHIVE"] = str(tmp_path / "archive.sqlite")
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "fcp", command, str(quick), "--out", str(out)], cwd=tmp_path,
                            env=env, capture_output=True, text=True, preexec_fn=limited, timeout=120)
    assert result.returncode == 1, result.stderr
    if command == "dry-run":
        assert result.stderr == f"cannot write {out}: File too large\n{HINT}"
    else:
        assert result.stderr.startswith(f"{tmp_path / 'archive.sqlite'}: cannot open the run archive (disk I/O error)")
    assert not out.exists() and not [p for p in tmp_path.iterdir() if ".partial-" in p.name]


def test_read_only_file_system_is_cannot_write(invoke, quick, tmp_path, monkeypatch):
    """A read-only file system (EROFS; root ignores folder permissions, so simulated in the writer)."""
    import errno
    from pathlib import Path

    real = Path.mkdir

    def read_only(self, *args, **kwargs):
        if ".partial-" in self.name:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(self))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Path, "mkdir", read_only)
    out = tmp_path / "run"
    result = invoke("run", quick, "--out", out)
    assert result.exit_code == 1
    assert result.output == f"cannot write {out}: Read-only file system ({_partial(out)})\n{HINT}"
    assert not out.exists()
