"""The run archive: schema version and migration of an archive written by fcp 0.1.0, bounded rows,
a history that reads list columns only, the default path, and the stack hash recipe of docs/interfaces.md."""
from __future__ import annotations

import hashlib
import json
import re
import shutil
import sqlite3
from pathlib import Path

import numpy as np
import pytest

from fcp.run import archive as archive_module
from fcp.run.archive import ROW_LIMIT, SCHEMA_VERSION, RunArchive, default_archive_path
from fcp.errors import ArchiveError

from tests.conftest import AC0600, REPO

V0 = REPO / "tests" / "data" / "archive_v0.sqlite"
V1 = REPO / "tests" / "data" / "archive_v1.sqlite"
JSON_COLUMNS = ("phases", "parameters", "tm_files", "outputs", "checks", "waivers")


def _row_bytes(path: Path) -> list[int]:
    with sqlite3.connect(path) as connection:
        return [n for (n,) in connection.execute(
            f"SELECT {' + '.join(f'length({c})' for c in JSON_COLUMNS)} FROM runs ORDER BY run_id")]


@pytest.fixture
def v0(tmp_path) -> Path:
    copy = tmp_path / "v0.sqlite"
    shutil.copy(V0, copy)
    return copy


def test_archive_of_fcp_0_1_0_is_migrated_and_read(invoke, v0):
    assert max(_row_bytes(v0)) > 100_000  # the fixture holds the spectra, as 0.1.0 wrote them
    with sqlite3.connect(v0) as connection:
        assert connection.execute("PRAGMA user_version").fetchone() == (0,)
    rows = RunArchive(v0).runs()
    assert [(r.run_id, r.status, r.exit_code, r.operator) for r in rows] == [
        (3, "completed", 0, None), (2, "stopped", 3, "ops2"), (1, "completed", 0, "A. Ops")]
    assert rows[2].parameters["mode"] == "in_plane" and rows[1].stack_sha256 is None
    assert [c["id"] for c in rows[1].checks] == ["one_offloading_cycle"]
    with sqlite3.connect(v0) as connection:
        assert connection.execute("PRAGMA user_version").fetchone() == (SCHEMA_VERSION,)
        assert connection.execute("PRAGMA integrity_check").fetchone() == ("ok",)
    assert max(_row_bytes(v0)) <= ROW_LIMIT
    history = invoke("history", "--archive", v0)
    assert history.exit_code == 0
    assert [line.split()[0] for line in history.output.splitlines()[1:]] == ["3", "2", "1"]
    shown = invoke("show", "2", "--archive", v0)
    assert shown.exit_code == 0 and "status     stopped (exit 3)" in shown.output


@pytest.mark.slow
@pytest.mark.parametrize("fixture, runs", [(V0, [3, 2, 1]), (V1, [2, 1])])
def test_archives_of_schema_0_and_1_are_migrated_to_approvals(invoke, tmp_path, fixture, runs):
    """Schema 2 adds the approvals (engine/run/approvals.py): the runs archived before have none
    recorded, the archive takes approvals and approved runs at once."""
    path = tmp_path / fixture.name
    shutil.copy(fixture, path)
    with sqlite3.connect(path) as connection:
        assert connection.execute("PRAGMA user_version").fetchone() == (int(fixture.stem[-1]),)
    rows = RunArchive(path).runs()
    assert [r.run_id for r in rows] == runs
    assert {(r.approval_state, r.approval_id, r.approved_by, r.approval) for r in rows} == {(None, None, None, None)}
    with sqlite3.connect(path) as connection:
        assert connection.execute("PRAGMA user_version").fetchone() == (SCHEMA_VERSION,) == (3,)
        assert connection.execute("PRAGMA integrity_check").fetchone() == ("ok",)
        tables = {name for (name,) in connection.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    assert {"runs", "approvals", "approval_revocations"} <= tables
    history = invoke("history", "--archive", path).output.splitlines()
    assert [line.split()[0] for line in history[1:]] == [str(r) for r in runs]
    assert all(line.endswith("  -") for line in history[1:])  # no approval recorded then
    shown = invoke("show", str(runs[-1]), "--archive", path).output
    assert "\n  approval   not recorded (archived before fcp recorded approvals)\n" in shown
    # the migrated archive records approvals and approved runs
    assert invoke("approve", AC0600, "--by", "J. Doe", "--archive", path).exit_code == 0
    assert invoke("dry-run", AC0600, "--param", "mode=in_plane", "--out", tmp_path / "dry").exit_code == 0
    report = json.loads((tmp_path / "dry" / "report.json").read_text())
    from fcp.run.approvals import require_approval
    from fcp.language.procedure import load_procedure

    report["approval"] = require_approval(load_procedure(AC0600), path, False)
    run_id = RunArchive(path).record(report, None, "2026-01-01T00:00:00Z", "2026-01-01T00:00:01Z")
    assert run_id == runs[0] + 1
    assert invoke("history", "--archive", path).output.splitlines()[1].endswith("  #1 J. Doe")


def test_migrated_outputs_keep_a_summary_that_identifies_the_values(v0):
    with sqlite3.connect(f"file:{V0}?immutable=1", uri=True) as connection:  # the fixture itself, read-only
        old = json.loads(connection.execute("SELECT outputs FROM runs WHERE run_id = 1").fetchone()[0])
    new = RunArchive(v0).get(1).outputs
    for step, outputs in old.items():
        for name, value in outputs.items():
            array = np.asarray(value, dtype=object)
            if isinstance(value, list) and array.size > archive_module.ARRAY_LIMIT:
                data = np.asarray(value, dtype=np.float64)
                summary = new[step][name]
                assert summary["shape"] == list(data.shape)
                assert summary["min"] == float(data.min()) and summary["max"] == float(data.max())
                assert summary["sha256_float64"] == hashlib.sha256(data.tobytes()).hexdigest()
            else:
                assert new[step][name] == value


def test_archive_of_a_newer_fcp_is_refused(tmp_path):
    path = tmp_path / "future.sqlite"
    RunArchive(path).check_writable()
    with sqlite3.connect(path) as connection:
        connection.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
    with pytest.raises(ArchiveError) as caught:
        RunArchive(path).runs()
    assert f"the run archive has schema version {SCHEMA_VERSION + 1}, written by a newer fcp" in str(caught.value)


@pytest.mark.slow
def test_rows_stay_within_16_kb_and_report_keeps_the_values(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=in_plane", "--out", tmp_path / "run").exit_code == 0
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    path = tmp_path / "a.sqlite"
    run_id = RunArchive(path).record(report, str(tmp_path / "run"), "2026-01-01T00:00:00Z", "2026-01-01T00:00:01Z")
    assert max(_row_bytes(path)) <= ROW_LIMIT
    assert len(json.dumps(report)) > 10 * ROW_LIMIT  # the report is where the values are
    freq = next(s for s in report["steps"] if s["id"] == "freq")["outputs"]
    archived = RunArchive(path).get(run_id).outputs["freq"]
    for name, entry in freq.items():
        value = entry["value"]
        if isinstance(value, list) and np.asarray(value).size > archive_module.ARRAY_LIMIT:
            data = np.asarray(value, dtype=np.float64)
            assert archived[name]["sha256_float64"] == hashlib.sha256(data.tobytes()).hexdigest()
        else:
            assert archived[name] == value


def test_too_many_outputs_are_replaced_by_a_pointer_to_the_report(tmp_path):
    with sqlite3.connect(f"file:{V0}?immutable=1", uri=True) as connection:
        connection.row_factory = sqlite3.Row
        row = dict(connection.execute("SELECT * FROM runs WHERE run_id = 2").fetchone())
    report = {"procedure": {"id": "X", "version": "1", "sha256": "0" * 64, "file": "x.yaml", "mission": "m"},
              "phases": ["p"], "parameters": {}, "telemetry": {"files": []}, "checks": [], "waivers": [],
              "status": "completed", "exit_code": 0, "tc_stack_sha256": None, "operator": None,
              "steps": [{"id": f"s{i}", "outputs": {f"o{j}": {"value": float(i * j)} for j in range(50)}} for i in range(100)]}
    path = tmp_path / "a.sqlite"
    run_id = RunArchive(path).record(report, None, row["started_utc"], row["ended_utc"])
    assert max(_row_bytes(path)) <= ROW_LIMIT
    outputs = RunArchive(path).get(run_id).outputs
    assert outputs["summary"] == "too large for the archive: see report.json in the run folder"


def test_history_reads_no_json_column(invoke, v0):
    RunArchive(v0).check_writable()  # migrate, then break every JSON column of run 2
    with sqlite3.connect(v0) as connection:
        connection.execute(f"UPDATE runs SET {', '.join(f'{c} = ?' for c in JSON_COLUMNS)} WHERE run_id = 2",
                           ["not json"] * len(JSON_COLUMNS))
    result = invoke("history", "--archive", v0, "--procedure", "FCP-AC0600")
    assert result.exit_code == 0 and len(result.output.splitlines()) == 4
    assert "    2  " in result.output


def test_default_archive_path_is_the_user_data_folder(monkeypatch, tmp_path):
    monkeypatch.delenv("FCP_ARCHIVE", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    import platformdirs

    assert default_archive_path() == platformdirs.user_data_path("fcp", appauthor=False) / "runs.sqlite"
    assert default_archive_path() == tmp_path / "data" / "fcp" / "runs.sqlite"
    monkeypatch.setenv("FCP_ARCHIVE", str(tmp_path / "mine.sqlite"))
    assert default_archive_path() == tmp_path / "mine.sqlite"


def _docs_recipe() -> str:
    page = (REPO / "docs" / "interfaces.md").read_text()
    section = page[page.index("## The stack hash"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


@pytest.mark.slow
def test_docs_recipe_recomputes_the_stored_stack_hash(invoke, tmp_path, monkeypatch):
    recipe = _docs_recipe()
    assert len(recipe.strip().splitlines()) <= 5
    assert invoke("dry-run", AC0600, "--param", "mode=torsion", "--out", tmp_path / "run").exit_code == 0
    folders = [tmp_path / "run"] + [tmp_path / f"g{i}" for i, _ in enumerate(sorted((REPO / "tests" / "golden").glob("*.json")))]
    for folder, golden in zip(folders[1:], sorted((REPO / "tests" / "golden").glob("*.json"))):
        folder.mkdir()
        shutil.copy(golden, folder / "tc_stack.json")
    for folder in folders:
        monkeypatch.chdir(folder)
        namespace: dict = {}
        exec(recipe, namespace)  # the recipe asserts the equality itself
        assert namespace["digest"] == json.loads((folder / "tc_stack.json").read_text())["sha256"]


def test_stack_hash_form_is_rfc_8785():
    """The example of RFC 8785 §3.2.2 (numbers in ES6 form, keys sorted, no whitespace)."""
    from fcp.run import canonical

    value = {"numbers": [333333333.33333329, 1e30, 4.50, 2e-3, 0.000000000000000000000000001],
             "string": "\u20ac$\u000f\nA'B\"\\\\\"/", "literals": [None, True, False]}
    assert canonical.jcs(value) == (
        '{"literals":[null,true,false],"numbers":[333333333.3333333,1e+30,4.5,0.002,1e-27],'
        '"string":"\u20ac$\\u000f\\nA\'B\\"\\\\\\\\\\"/"}').encode("utf-8")
