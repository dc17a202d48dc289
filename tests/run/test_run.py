"""FCP-AC0600 end to end through the CLI: seed numbers, failure semantics, determinism, phases,
waivers, recorded TM and the run archive."""
from __future__ import annotations

import json
import multiprocessing
import sqlite3
from pathlib import Path

import pytest

from fcp.algorithms.gyro_simulator import FlexibleMode
from fcp.run.archive import RunArchive

from tests.conftest import AC0600, pass_tm

SEED_H_RW_REF = {  # RO-MMT-TN-2180 §14.5.1: H_RWinit (8.74, 11.02, 11.41) + delta H_RW, N.m.s
    "out_of_plane": (9.56, 11.02, 10.59),
    "in_plane": (8.74, 11.84, 12.23),
    "torsion": (10.74, 9.02, 11.41),
}
SEED_DELTA_H_RW = {"out_of_plane": (0.82, 0.0, -0.82), "in_plane": (0.0, 0.82, 0.82), "torsion": (2.0, -2.0, 0.0)}


def _report(folder: Path) -> dict:
    return json.loads((folder / "report.json").read_text())


def _step(report: dict, step_id: str) -> dict:
    return next(s for s in report["steps"] if s["id"] == step_id)


@pytest.mark.slow
@pytest.mark.parametrize("mode", sorted(SEED_H_RW_REF))
def test_dry_run_reproduces_the_seed_momenta(invoke, tmp_path, mode):
    result = invoke("dry-run", AC0600, "--param", f"mode={mode}", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    assert [c["id"] for c in stack["commands"]] == ["ZAC20035", "ZAC20038", "ZAC20041", "ZAC20188"]
    sent = [c["parameters"][0]["value"] for c in stack["commands"][:3]]
    assert sent == pytest.approx(SEED_H_RW_REF[mode], abs=1e-12)
    for command in stack["commands"][:3]:
        p = command["parameters"][0]
        assert p["encoding"] == "mil1750a32" and p["unit"] == "N.m.s"
        assert abs(p["value_sent"] - p["value"]) <= abs(p["value"]) * 2.0**-22  # 1750A truncation
    report = _report(tmp_path / "run")
    assert _step(report, "dh")["outputs"]["delta_h_rw"]["value"] == pytest.approx(SEED_DELTA_H_RW[mode], abs=1e-12)
    assert report["status"] == "completed" and report["warnings"] == []
    assert (tmp_path / "run" / "plots" / "dft.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "TC stack" in result.output and "checklist" in result.output


@pytest.mark.slow
def test_dry_run_estimates_the_simulated_modes(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    report = _report(tmp_path / "run")
    f1, f2 = _step(report, "freq")["outputs"]["frequencies"]["value"]
    # the simulator's default out-of-plane modes: 0.1929 Hz and 0.4683 Hz (Table 14.2-3 unrounded)
    from fcp.algorithms.gyro_simulator import DEFAULT_CALIBRATION_MODES

    truth1, truth2 = (m.frequency_hz for m in DEFAULT_CALIBRATION_MODES["out_of_plane"])
    assert f1 == pytest.approx(truth1, rel=0.01) and f2 == pytest.approx(truth2, rel=0.01)
    assert _step(report, "damping")["outputs"]["xi"]["value"] == pytest.approx(7.5e-3, rel=0.10)
    window = report["telemetry"]["items"]["rate"]
    assert window["tm"] == "NACW0P02" and window["samples"] == 801  # T_calib * 8 Hz + 1, seed §14.3.4
    assert window["start"]["seconds"] == pytest.approx(1210.0)  # t_WOL + 10 s


@pytest.mark.slow
def test_identical_inputs_give_byte_identical_stack_and_report(invoke, tmp_path):
    for name in ("a", "b"):
        assert invoke("dry-run", AC0600, "--param", "mode=torsion", "--out", tmp_path / name).exit_code == 0
    for name in ("tc_stack.json", "report.json", "checklist.md", "tc_stack.txt"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name


def test_hold_failure_writes_no_stack_and_exits_3(invoke, tmp_path):
    # delta H_SC = 3 N.m.s about Y -> delta H_RW = (3, -3, 0): two off-loading cycles
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--out", tmp_path / "run")
    assert result.exit_code == 3
    assert "STOPPED by hold check 'one_offloading_cycle'" in result.output
    assert "max(abs(steps.dh.delta_h_rw)) = 3 N.m.s, limit le 2 N.m.s, margin -1 N.m.s" in result.output
    assert not (tmp_path / "run" / "tc_stack.json").exists() and not (tmp_path / "run" / "tc_stack.txt").exists()
    report = _report(tmp_path / "run")
    assert report["status"] == "stopped" and report["exit_code"] == 3 and report["tc_stack_sha256"] is None
    assert report["stopped_by"] == {"check": "one_offloading_cycle", "value": 3.0, "limit": 2.0, "unit": "N.m.s", "margin": -1.0}
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    assert "STOPPED by hold check `one_offloading_cycle`" in checklist and "Do not uplink" in checklist


@pytest.mark.slow
def test_waiver_is_recorded_and_lets_the_run_continue(invoke, approve, tmp_path):
    approve(AC0600)
    result = invoke("run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0",
                    "--tm", pass_tm(tmp_path / "pass.csv", "torsion", (3.0, -3.0, 0.0)),
                    "--waive", "one_offloading_cycle", "--reason", "two cycles accepted by the flight director",
                    "--operator", "SPACON-1", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert "WAIVED  one_offloading_cycle" in result.output
    report = _report(tmp_path / "run")
    assert report["waivers"] == [{"check": "one_offloading_cycle", "operator": "SPACON-1",
                                  "reason": "two cycles accepted by the flight director", "status": "applied"}]
    assert "waived by SPACON-1" in (tmp_path / "run" / "checklist.md").read_text()
    run = RunArchive().runs()[0]
    assert run.waivers == report["waivers"] and run.operator == "SPACON-1"


def test_waiver_needs_a_reason(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "one_offloading_cycle")
    assert result.exit_code == 2
    assert "every --waive CHECK_ID needs its --reason TEXT (1 --waive, 0 --reason)" in result.output


def test_waiver_of_an_unknown_check_is_refused(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--waive", "no_such_check", "--reason", "x")
    assert result.exit_code == 1
    assert result.output.startswith("--waive: no check 'no_such_check' in FCP-AC0600; checks that can be waived: ")


@pytest.mark.slow
def test_warn_check_is_flagged_and_the_stack_still_written(invoke, approve, tmp_path):
    approve(AC0600)
    # a 1st out-of-plane mode at 0.25 Hz, above the predicted 0.17-0.22 Hz (Table 14.2-6)
    modes = [FlexibleMode(0.25, 7.5e-3, 2e-4), FlexibleMode(0.47, 2.8e-3, 5e-5)]
    tm = pass_tm(tmp_path / "pass.csv", "out_of_plane", (0.82, 0.0, -0.82), modes=modes)
    result = invoke("run", AC0600, "--param", "mode=out_of_plane", "--tm", tm, "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert "WARNING f1_in_predicted_range" in result.output
    report = _report(tmp_path / "run")
    assert report["warnings"] == ["f1_in_predicted_range"]
    f1 = _step(report, "freq")["outputs"]["frequencies"]["value"][0]
    assert f1 == pytest.approx(0.25, rel=0.01)
    assert (tmp_path / "run" / "tc_stack.json").exists()
    checklist = (tmp_path / "run" / "checklist.md").read_text()
    assert "## Warnings" in checklist and "(WARNING)" in checklist
    assert "warn-failed" in (tmp_path / "run" / "checklist.html").read_text()


@pytest.mark.slow
def test_run_on_recorded_tm_is_archived(invoke, approve, tmp_path):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "in_plane", (0.0, 0.82, 0.82))
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--operator", "ops", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert "DRY RUN" not in (tmp_path / "run" / "checklist.md").read_text()
    history = invoke("history")
    assert history.exit_code == 0 and "FCP-AC0600" in history.output and "completed" in history.output
    run = RunArchive().runs()[0]
    assert run.exit_code == 0 and run.parameters["mode"] == "in_plane"
    assert run.tm_files[0]["path"].endswith("pass.csv") and len(run.tm_files[0]["sha256"]) == 64
    assert run.output_dir == str((tmp_path / "run").resolve())
    assert run.stack_sha256 == json.loads((tmp_path / "run" / "tc_stack.json").read_text())["sha256"]
    shown = invoke("show", run.run_id)
    assert shown.exit_code == 0 and f"run {run.run_id}: FCP-AC0600 issue 1.0" in shown.output
    assert "one_offloading_cycle" in shown.output


@pytest.mark.slow
def test_dry_runs_are_not_archived(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=in_plane").exit_code == 0
    assert RunArchive().runs() == []


def test_stopped_run_is_archived_with_exit_3(invoke, approve, tmp_path):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "torsion", (3.0, -3.0, 0.0))
    result = invoke("run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--tm", tm)
    assert result.exit_code == 3
    run = RunArchive().runs()[0]
    assert run.status == "stopped" and run.exit_code == 3 and run.stack_sha256 is None


def _record_many(args):
    path, worker = args
    archive = RunArchive(path)
    report = json.loads(Path(path).with_name("report.json").read_text())
    for i in range(5):
        archive.record(report, f"/runs/{worker}-{i}", "2026-01-01T00:00:00Z", "2026-01-01T00:00:01Z")


@pytest.mark.slow
def test_concurrent_runs_do_not_corrupt_the_archive(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=in_plane", "--out", tmp_path / "run").exit_code == 0
    (tmp_path / "report.json").write_bytes((tmp_path / "run" / "report.json").read_bytes())
    path = tmp_path / "shared.sqlite"
    with multiprocessing.get_context("spawn").Pool(4) as pool:
        pool.map(_record_many, [(str(path), w) for w in range(8)])
    rows = RunArchive(path).runs(limit=100)
    assert len(rows) == 40 and len({r.output_dir for r in rows}) == 40
    with sqlite3.connect(path) as connection:
        assert connection.execute("PRAGMA integrity_check").fetchone() == ("ok",)


@pytest.mark.slow
def test_phase_preparation_then_evaluation(invoke, approve, tmp_path):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "torsion", (2.0, -2.0, 0.0))
    prep = invoke("run", AC0600, "--param", "mode=torsion", "--phase", "preparation", "--tm", tm, "--out", tmp_path / "prep")
    assert prep.exit_code == 0, prep.output
    stack = json.loads((tmp_path / "prep" / "tc_stack.json").read_text())
    assert stack["phases"] == ["preparation"] and len(stack["commands"]) == 4
    # the file runs past the WOL: H_RWinit is its last sample before the WOL entry, not the latest
    sent = [c["parameters"][0]["value"] for c in stack["commands"][:3]]
    assert sent == pytest.approx(SEED_H_RW_REF["torsion"], abs=1e-12)
    note = _report(tmp_path / "prep")["telemetry"]["items"]["h_rw_init"]["note"]
    assert note == "last sample before tm.wol_entry"
    evaluation = invoke("run", AC0600, "--param", "mode=torsion", "--phase", "evaluation", "--tm", tm, "--out", tmp_path / "eval")
    assert evaluation.exit_code == 0, evaluation.output
    report = _report(tmp_path / "eval")
    assert report["phases"] == ["evaluation"]
    recomputed = {s["id"] for s in report["steps"] if s.get("recomputed")}
    assert recomputed == {"participation", "prediction", "acquisition"}
    assert json.loads((tmp_path / "eval" / "tc_stack.json").read_text())["commands"] == []
    assert _step(report, "freq")["outputs"]["frequencies"]["value"][0] == pytest.approx(0.555, rel=0.01)


def test_unknown_phase_is_refused(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--phase", "pass")
    assert result.exit_code == 1
    assert result.output == "--phase: procedure FCP-AC0600 has no phase 'pass' (phases: preparation, execution, evaluation)\n"


def test_missing_and_unknown_parameters(invoke, tmp_path):
    result = invoke("dry-run", AC0600)
    assert result.exit_code == 1
    assert "--param: missing parameter 'mode'" in result.output and "give --param mode=out_of_plane" in result.output
    result = invoke("dry-run", AC0600, "--param", "mdoe=torsion")
    assert result.exit_code == 1
    assert "--param: unknown parameter 'mdoe' for FCP-AC0600 (did you mean 'mode'?)" in result.output
    result = invoke("dry-run", AC0600, "--param", "mode=sideways")
    assert result.output == "--param: parameter 'mode': expected one of out_of_plane, in_plane, torsion, found 'sideways'\n"
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=1,2")
    assert result.output == "--param: parameter 'delta_h_sc': expected shape (3,), found (2,) (e.g. 0,0,1)\n"


@pytest.mark.slow
def test_params_file(invoke, tmp_path):
    (tmp_path / "p.yaml").write_text("mode: in_plane\nrcs_orb_switched_on: false\n")
    result = invoke("dry-run", AC0600, "--params", tmp_path / "p.yaml", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    params = _report(tmp_path / "run")["parameters"]
    assert params["mode"] == {"value": "in_plane", "source": "file", "unit": "1"}
    assert params["rcs_orb_switched_on"]["value"] is False


def test_malformed_tm_gives_one_clear_message_and_no_output(invoke, approve, tmp_path):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "in_plane", (0.0, 0.82, 0.82))
    lines = tm.read_text().splitlines(keepends=True)
    lines[40], lines[41] = lines[41], lines[40]  # two rows swapped: time goes backwards
    tm.write_text("".join(lines))
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert "Traceback" not in result.output
    assert result.output.startswith(f"{tm}:42:1: time goes backwards: OBT 1164.750 s after OBT 1164.875 s at line 41")
    assert result.output.count("\n") == 1
    assert not (tmp_path / "run").exists() and not list(tmp_path.glob(".run.partial-*"))
    assert RunArchive().runs() == []


def test_malformed_yaml_gives_one_clear_message(invoke, tmp_path):
    bad = tmp_path / "FCP-AC0600.yaml"
    bad.write_text(AC0600.read_text().replace("  mode:\n    type: enum", "  mode:\n  type: enum", 1))
    result = invoke("dry-run", bad, "--param", "mode=torsion", "--out", tmp_path / "run")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert result.output.startswith(f"{bad}:")
    assert not (tmp_path / "run").exists()


def test_run_without_tm_is_refused(invoke):
    result = invoke("run", AC0600, "--param", "mode=torsion")
    assert result.exit_code == 1
    assert result.output == "--tm: FCP-AC0600 reads TM: give the recorded TM with --tm FILE (or use fcp dry-run for simulated TM)\n"


@pytest.mark.slow
def test_existing_output_folder_is_refused(invoke, tmp_path):
    (tmp_path / "run").mkdir()
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == f"{tmp_path / 'run'}: the output folder already exists: choose another --out or remove it\n"


def test_algorithms_command(invoke):
    listing = invoke("algorithms")
    assert listing.exit_code == 0 and "flexible_modes.free_free_frequencies" in listing.output
    one = invoke("algorithms", "flexible_modes.wheel_momentum_variation")
    assert one.exit_code == 0
    assert "delta_h_sc             (3,)       N.m.s" in one.output
    assert "delta_h_rw             (3,)       N.m.s" in one.output
    unknown = invoke("algorithms", "flexible_modes.wheel_momentum")
    assert unknown.exit_code == 1 and "did you mean 'flexible_modes.wheel_momentum_variation'?" in unknown.output


def test_show_unknown_run(invoke):
    result = invoke("show", 99)
    assert result.exit_code == 1 and "no run 99 in" in result.output


@pytest.mark.slow
def test_outputs_follow_their_schemas(invoke, tmp_path):
    import jsonschema
    from referencing import Registry, Resource

    from fcp.resources import schema_path

    schemas = {name: json.loads(schema_path(name).read_text()) for name in ("tc_stack", "report")}
    registry = Registry().with_resources(
        [(s["$id"], Resource.from_contents(s)) for s in schemas.values()]
        + [("tc_stack.schema.json", Resource.from_contents(schemas["tc_stack"]))])
    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "ok").exit_code == 0
    assert invoke("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--out", tmp_path / "stop").exit_code == 3
    for folder in ("ok", "stop"):
        report = _report(tmp_path / folder)
        jsonschema.Draft202012Validator(schemas["report"], registry=registry).validate(report)
    stack = json.loads((tmp_path / "ok" / "tc_stack.json").read_text())
    jsonschema.Draft202012Validator(schemas["tc_stack"], registry=registry).validate(stack)
    from fcp.run import canonical

    body = {k: v for k, v in stack.items() if k not in ("schema", "schema_version", "sha256")}
    assert canonical.sha256(body) == stack["sha256"]


def test_internal_error_gives_exit_70_and_a_log_file(invoke, tmp_path, monkeypatch):
    from fcp.algorithms import flexible_modes
    from fcp.language import registry

    def broken(**kwargs):
        raise RuntimeError("simulated bug")

    entry = registry.ALGORITHMS["flexible_modes.wheel_momentum_variation"]
    monkeypatch.setitem(registry.ALGORITHMS, entry.name, registry.Algorithm(
        entry.name, broken, entry.summary, entry.reference, entry.inputs, entry.outputs))
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--out", tmp_path / "run")
    assert result.exit_code == 70
    assert result.output.startswith("internal error in fcp (a bug, not your input): the details are in ")
    log = Path(result.output.split("the details are in ")[1].split(";")[0])
    assert "RuntimeError: simulated bug" in log.read_text()
    assert "Traceback" not in result.output and not (tmp_path / "run").exists()
    assert flexible_modes.wheel_momentum_variation is not broken


@pytest.mark.slow
def test_one_file_for_the_whole_pass_gives_the_dry_run_commands(invoke, approve, tmp_path):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "out_of_plane", (0.82, 0.0, -0.82))
    assert invoke("run", AC0600, "--param", "mode=out_of_plane", "--tm", tm, "--out", tmp_path / "run").exit_code == 0
    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "dry").exit_code == 0
    run, dry = (json.loads((tmp_path / f / "tc_stack.json").read_text())["commands"] for f in ("run", "dry"))
    assert run == dry


@pytest.mark.slow
def test_dry_run_of_the_evaluation_phase_alone(invoke, tmp_path):
    # the pass TM is simulated from the preparation results, recomputed for it (delta H_RW)
    result = invoke("dry-run", AC0600, "--param", "mode=in_plane", "--phase", "evaluation", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    report = _report(tmp_path / "run")
    assert {s["id"] for s in report["steps"] if s.get("recomputed")} == {"participation", "prediction", "dh", "acquisition"}
    assert _step(report, "freq")["outputs"]["frequencies"]["value"][0] == pytest.approx(0.76, rel=0.01)
    assert json.loads((tmp_path / "run" / "tc_stack.json").read_text())["commands"] == []


def test_preparation_on_a_tm_extract_taken_before_the_pass(invoke, approve, tmp_path):
    approve(AC0600)
    from fcp.algorithms import gyro_simulator

    from tests.conftest import H_RW_INIT, write_channels

    tm = write_channels(tmp_path / "prep.csv", gyro_simulator.simulate_pre_pass_tm(H_RW_INIT, t_end=1150.0, seed=5))
    result = invoke("run", AC0600, "--param", "mode=out_of_plane", "--phase", "preparation", "--tm", tm, "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    sent = [c["parameters"][0]["value"] for c in json.loads((tmp_path / "run" / "tc_stack.json").read_text())["commands"][:3]]
    assert sent == pytest.approx(SEED_H_RW_REF["out_of_plane"], abs=1e-12)
    note = _report(tmp_path / "run")["telemetry"]["items"]["h_rw_init"]["note"]
    assert note == "tm.wol_entry is not in the TM yet: latest sample"


def test_unwritable_archive_refuses_the_run_before_it_starts(invoke, tmp_path, monkeypatch):
    (tmp_path / "not-a-folder").write_text("a file")
    monkeypatch.setenv("FCP_ARCHIVE", str(tmp_path / "not-a-folder" / "runs.sqlite"))
    tm = pass_tm(tmp_path / "pass.csv", "in_plane", (0.0, 0.82, 0.82))
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--out", tmp_path / "run")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert result.output.startswith(f"{tmp_path / 'not-a-folder' / 'runs.sqlite'}: cannot open the run archive")
    assert "give another path with --archive or FCP_ARCHIVE" in result.output
    assert not (tmp_path / "run").exists()


def test_a_fifo_as_tm_is_refused_at_once(invoke, approve, tmp_path):
    approve(AC0600)
    import os

    os.mkfifo(tmp_path / "pass.csv")
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", "pass.csv", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == "pass.csv: the TM file is a FIFO (named pipe), not a regular file: give a CSV file\n"
    assert not (tmp_path / "run").exists()


@pytest.mark.slow
def test_max_tm_size_bounds_the_tm_file_and_can_be_raised(invoke, approve, tmp_path):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "in_plane", (0.0, 0.82, 0.82))
    size = tm.stat().st_size
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--max-tm-size", "64K", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == (
        f"{tm}: the TM file is larger than the 64 KiB bound ({size} bytes): split it, or raise the bound with "
        "--max-tm-size (or FCP_MAX_TM_SIZE) if the machine has the memory (about 2 bytes per byte of CSV)\n")
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--max-tm-size", "1M", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--max-tm-size", "big", "--out", tmp_path / "r2")
    assert result.exit_code == 2 and "the size 'big' is not a size: write e.g. 512M, 2G or 1073741824" in result.output
