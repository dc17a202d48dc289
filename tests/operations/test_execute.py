"""fcp execute in a real terminal (pexpect): TC releases and their verifiers on TM, Go/No-Go,
critical commands, contingencies, the as-run log in the archive, kill -9 and --resume, and the
answers file giving the same as-run as the operator at the keyboard.

The TM is the dry run's simulated TM of the pass (pre-pass and pass merged in one recorded file,
with the TC history of the releases the dry run writes): verification windows are judged on TM
time, so nothing waits on the wall clock.
"""
from __future__ import annotations

import csv
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from fcp.run.archive import RunArchive
from fcp.cli.app import cli

from tests.conftest import AC0600, H_RW_INIT, write_channels

pexpect = pytest.importorskip("pexpect")
FCP = str(Path(sys.executable).with_name("fcp"))
FAST = ["--phase", "preparation", "--phase", "execution"]  # no evaluation (its mode fit costs seconds)
GO_EVERYWHERE = [  # the operator's answers at every point of FCP-AC0600, a critical identifier mistyped once
    {"step": "RWA_A.set_cmd_ang_mom", "answer": "go"},
    {"step": "RWA_B.set_cmd_ang_mom", "answer": "go"},
    {"step": "RWA_C.set_cmd_ang_mom", "answer": "comment", "text": "C released last"},
    {"step": "RWA_C.set_cmd_ang_mom", "answer": "go"},
    {"step": "manual_switch_on_the_rcs_orb", "answer": "go"},
    {"step": "WOL_MGR.switch_on", "answer": "go", "by": "F. Director"},
    {"step": "WOL_MGR.switch_on", "answer": "go", "confirm": "ZAC2018"},
    {"step": "WOL_MGR.switch_on", "answer": "go", "confirm": "ZAC20188"},
    {"step": "manual_acquire_the_imp_orb_rate", "answer": "go"},
]


@pytest.fixture(scope="module")
def pass_csv(tmp_path_factory) -> Path:
    """The dry run's preparation and execution TM merged into one recorded pass file."""
    root = tmp_path_factory.mktemp("pass")
    result = CliRunner().invoke(cli, ["dry-run", str(AC0600), "--param", "mode=out_of_plane", *FAST,
                                      "--out", str(root / "dry")], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    header_p, *prep = (root / "dry" / "tm_simulated_preparation.csv").read_text().rstrip("\n").split("\n")
    header_e, *execution = (root / "dry" / "tm_simulated_execution.csv").read_text().rstrip("\n").split("\n")
    assert header_e.startswith(header_p) and "TCH_RELEASED" in header_e
    pad = "," * (header_e.count(",") - header_p.count(","))
    t0 = float(execution[0].split(",")[0])
    kept = [row + pad for row in prep if t0 - 20 <= float(row.split(",")[0]) < t0]
    path = root / "pass.csv"
    path.write_text("\n".join([header_e, *kept, *execution]) + "\n", encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def no_wol_csv(pass_csv, tmp_path_factory) -> Path:
    """The same pass in which the AOCMS never enters WOLP."""
    path = tmp_path_factory.mktemp("nowol") / "pass_no_wol.csv"
    path.write_text(pass_csv.read_text().replace(",WOLP,", ",GSEP,"), encoding="utf-8")
    return path


def spawn(args, cwd: Path):
    env = {**os.environ, "NO_COLOR": "1", "FCP_ARCHIVE": str(cwd / "archive.sqlite")}
    return pexpect.spawn(FCP, [str(a) for a in args], cwd=str(cwd), env=env, encoding="utf-8", timeout=60,
                         dimensions=(50, 200))


def prompt(child, step: str, choices: str = "go/no-go/skip/hold/abort/comment") -> None:
    child.expect_exact(f"{step} {choices}> ")


def answer_go_everywhere(child, stop_before: str | None = None) -> None:
    for step in ("RWA_A.set_cmd_ang_mom", "RWA_B.set_cmd_ang_mom"):
        prompt(child, step)
        if step == stop_before:
            return
        child.sendline("go")
    prompt(child, "RWA_C.set_cmd_ang_mom")
    if stop_before == "RWA_C.set_cmd_ang_mom":
        return
    child.sendline("comment C released last")
    prompt(child, "RWA_C.set_cmd_ang_mom")
    child.sendline("go")
    prompt(child, "manual_switch_on_the_rcs_orb")
    child.sendline("go")
    prompt(child, "WOL_MGR.switch_on", "go/no-go/hold/abort/comment")
    child.sendline("go")
    child.expect_exact("flight director's name> ")
    child.sendline("F. Director")
    prompt(child, "WOL_MGR.switch_on")
    child.sendline("go")
    child.expect_exact("CRITICAL: type the identifier ZAC20188 to release it> ")
    child.sendline("ZAC2018")  # one character short: refused, nothing released
    child.expect_exact("REFUSED: ZAC20188 is critical; type its identifier exactly to release it (typed 'ZAC2018')")
    prompt(child, "WOL_MGR.switch_on")
    child.sendline("go")
    child.expect_exact("CRITICAL: type the identifier ZAC20188 to release it> ")
    child.sendline("ZAC20188")
    child.expect_exact("RELEASED ZAC20188 at OBT")
    prompt(child, "manual_acquire_the_imp_orb_rate")
    child.sendline("go")


def events(archive: Path, run_id: int) -> list[dict]:
    return RunArchive(archive).asrun(run_id)


def comparable(evs: list[dict]) -> list[tuple]:
    """The as-run without the wall-clock times and the run's own folder."""
    out = []
    for e in evs:
        data = dict(e["data"])
        if e["kind"] == "start":
            data["options"] = {k: v for k, v in data["options"].items() if k != "out"}
        out.append((e["seq"], e["kind"], e["step"], e["operator"], e["obt"], data))
    return out


def run_answers(tmp_path: Path, tm: Path, answers: list[dict], *extra, name="run"):
    (tmp_path / f"{name}.answers.yaml").write_text(yaml.safe_dump(answers, sort_keys=False), encoding="utf-8")
    result = CliRunner().invoke(cli, ["execute", "--allow-unapproved", str(AC0600), "--param", "mode=out_of_plane", "--tm", str(tm),
                                      "--answers", str(tmp_path / f"{name}.answers.yaml"), "--operator", "J. Doe",
                                      "--out", str(tmp_path / name), "--archive", str(tmp_path / f"{name}.sqlite"), *extra],
                                catch_exceptions=False)
    return result


# -- the whole procedure, go at every point --------------------------------------------------------
@pytest.mark.slow
def test_execute_go_at_every_point_in_a_terminal_and_the_answers_file_gives_the_same_as_run(pass_csv, tmp_path):
    child = spawn(["execute", "--allow-unapproved", AC0600, "--param", "mode=out_of_plane", "--tm", pass_csv, "--operator", "J. Doe",
                   "--out", tmp_path / "run"], tmp_path)
    answer_go_everywhere(child)
    child.expect(pexpect.EOF)
    child.close()
    transcript = child.before
    assert child.exitstatus == 0, transcript
    assert "FCP-AC0600: execution COMPLETED" in transcript
    assert "\x1b[" not in transcript  # NO_COLOR: no colour codes
    archive = tmp_path / "archive.sqlite"
    log = events(archive, 1)
    kinds = [e["kind"] for e in log]
    releases = [e["data"]["id"] for e in log if e["kind"] == "release"]
    assert releases == ["ZAC20035", "ZAC20038", "ZAC20041", "ZAC20188"]
    verifiers = [(e["step"], e["data"]["stage"], e["data"]["outcome"]) for e in log if e["kind"] == "verifier"]
    assert verifiers == [("RWA_A.set_cmd_ang_mom", "acceptance", "passed"), ("RWA_B.set_cmd_ang_mom", "acceptance", "passed"),
                         ("RWA_C.set_cmd_ang_mom", "acceptance", "passed"), ("WOL_MGR.switch_on", "acceptance", "passed"),
                         ("WOL_MGR.switch_on", "execution", "passed")]
    assert kinds.count("release_refused") == 1 and kinds[-1] == "end"
    assert log[-1]["data"]["status"] == "completed"
    # the release is the TC history sample of ZAC20188; WOLP is judged from it on TM time
    rows = list(csv.DictReader(pass_csv.read_text().splitlines()))
    t_release = next(float(r["obt"]) for r in rows if r["TCH_RELEASED"] == "ZAC20188")
    t_wolp = next(float(r["obt"]) for r in rows if r["AOCMS_PHASE"] == "WOLP")
    wol = next(e for e in log if e["kind"] == "verifier" and e["data"]["stage"] == "execution")
    assert wol["data"]["after_release_s"] == pytest.approx(t_wolp - t_release)
    assert next(e for e in log if e["kind"] == "release" and e["data"]["id"] == "ZAC20188")["obt"] == t_release
    decision = next(e for e in log if e["kind"] == "answer" and e["data"].get("by"))
    assert decision["data"] == {"prompt": "flight director decision", "answer": "go", "by": "F. Director"}
    assert all(e["operator"] == "J. Doe" for e in log)
    folder = tmp_path / "run"
    assert (folder / "tc_stack.json").is_file() and (folder / "report.json").is_file()
    md = (folder / "asrun.md").read_text()
    assert "**COMPLETED**" in md and "release of ZAC20188 REFUSED: typed 'ZAC2018'" in md
    assert "flight decision" not in md and "flight director decision GO (flight director F. Director)" in md
    assert "RELEASED ZAC20188 WOL_MGR.switch_on at OBT" in (folder / "asrun.html").read_text()
    shown = CliRunner().invoke(cli, ["show", "1", "--asrun", "--archive", str(archive)])
    assert shown.exit_code == 0 and "verifier execution AOCMS_PHASE = WOLP: PASSED after 7 s" in shown.output

    # the same answers from a file, by the same command (a process, as the operator's): the same as-run
    import subprocess

    (tmp_path / "answers.yaml").write_text(yaml.safe_dump(GO_EVERYWHERE, sort_keys=False), encoding="utf-8")
    done = subprocess.run([FCP, "execute", "--allow-unapproved", str(AC0600), "--param", "mode=out_of_plane", "--tm", str(pass_csv),
                           "--answers", "answers.yaml", "--operator", "J. Doe", "--out", "file",
                           "--archive", "file.sqlite"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert comparable(events(tmp_path / "file.sqlite", 1)) == comparable(log)


# -- failures ---------------------------------------------------------------------------------------
def test_wolp_never_entered_names_the_contingency_and_records_the_abort(no_wol_csv, tmp_path):
    result = run_answers(tmp_path, no_wol_csv, GO_EVERYWHERE[:6] + GO_EVERYWHERE[7:8], *FAST)
    assert result.exit_code == 3, result.output
    assert "verifier execution AOCMS_PHASE = WOLP: TIMEOUT" in result.output
    assert ("CONTINGENCY CRP-AC0601: WOL not entered or not exited (representative CRP identifier)\n"
            "    when: AOCMS_PHASE does not reach WOLP, or does not return to GSEP, within the timeouts\n"
            "    entered: ZAC20188 verifier execution (AOCMS_PHASE = WOLP) timeout") in result.output
    log = events(tmp_path / "run.sqlite", 1)
    crp = next(e for e in log if e["kind"] == "contingency")
    assert crp["step"] == "WOL_MGR.switch_on" and crp["data"]["id"] == "CRP-AC0601"
    assert log[-1]["kind"] == "end" and log[-1]["data"] == {
        "status": "contingency", "reason": "ZAC20188 verifier execution (AOCMS_PHASE = WOLP) timeout: aborted"}
    assert not (tmp_path / "run" / "tc_stack.json").exists()
    assert "Contingencies entered" in (tmp_path / "run" / "asrun.md").read_text()


def test_no_go_of_the_flight_director_stops_the_execution(pass_csv, tmp_path):
    answers = GO_EVERYWHERE[:5] + [{"step": "WOL_MGR.switch_on", "answer": "no-go",
                                    "reason": "RWA C reference not confirmed", "by": "F. Director"}]
    result = run_answers(tmp_path, pass_csv, answers, *FAST)
    assert result.exit_code == 3, result.output
    assert "execution NO-GO: NO-GO at WOL_MGR.switch_on: RWA C reference not confirmed (flight director F. Director)" in result.output
    log = events(tmp_path / "run.sqlite", 1)
    assert "ZAC20188" not in [e["data"].get("id") for e in log if e["kind"] == "release"]
    assert log[-1]["data"]["status"] == "no-go"
    assert RunArchive(tmp_path / "run.sqlite").get(1).status == "stopped"
    import json

    import jsonschema
    from referencing import Registry, Resource

    from fcp.resources import schema_path

    report = json.loads((tmp_path / "run" / "report.json").read_text())
    schemas = {name: json.loads(schema_path(name).read_text()) for name in ("tc_stack", "report")}
    registry = Registry().with_resources([(s["$id"], Resource.from_contents(s)) for s in schemas.values()]
                                         + [("tc_stack.schema.json", Resource.from_contents(schemas["tc_stack"]))])
    schema = schemas["report"]
    jsonschema.Draft202012Validator(schema, registry=registry).validate(report)
    assert report["execution"] == {"run": 1, "status": "no-go", "reason": "NO-GO at WOL_MGR.switch_on: RWA C reference "
                                   "not confirmed (flight director F. Director)"}
    assert not (tmp_path / "run" / "tc_stack.json").exists()


def test_skip_is_a_deviation_and_a_missing_answer_names_the_step(pass_csv, tmp_path):
    answers = [{"step": "RWA_A.set_cmd_ang_mom", "answer": "skip", "reason": "already at the reference"}]
    result = run_answers(tmp_path, pass_csv, answers, *FAST)
    assert result.exit_code == 1
    assert "no answer left for step RWA_B.set_cmd_ang_mom (release ZAC20038)" in result.output
    log = events(tmp_path / "run.sqlite", 1)
    deviation = next(e for e in log if e["kind"] == "deviation")
    assert deviation["data"]["reason"] == "TC ZAC20035 not released (step RWA_A.set_cmd_ang_mom skipped): already at the reference"


# -- kill -9 and resume -----------------------------------------------------------------------------
@pytest.mark.slow
def test_kill_9_mid_execution_then_resume_loses_nothing(pass_csv, tmp_path):
    child = spawn(["execute", "--allow-unapproved", AC0600, "--param", "mode=out_of_plane", "--tm", pass_csv, *FAST, "--operator", "J. Doe",
                   "--out", tmp_path / "run"], tmp_path)
    answer_go_everywhere(child, stop_before="RWA_C.set_cmd_ang_mom")
    archive = tmp_path / "archive.sqlite"
    before = events(archive, 1)
    assert [e["data"]["id"] for e in before if e["kind"] == "release"] == ["ZAC20035", "ZAC20038"]
    os.kill(child.pid, signal.SIGKILL)
    child.expect(pexpect.EOF)
    child.close()
    assert child.signalstatus == signal.SIGKILL
    assert RunArchive(archive).get(1).state == "executing"
    (tmp_path / "rest.yaml").write_text(yaml.safe_dump(GO_EVERYWHERE[2:], sort_keys=False), encoding="utf-8")
    result = CliRunner().invoke(cli, ["execute", "--allow-unapproved", str(AC0600), "--resume", "1", "--answers", str(tmp_path / "rest.yaml"),
                                      "--operator", "K. Smith", "--archive", str(archive)], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    after = events(archive, 1)
    assert after[:len(before)] == before  # the as-run up to the kill, untouched
    assert after[len(before)]["kind"] == "resume" and after[len(before)]["operator"] == "K. Smith"
    releases = [e["data"]["id"] for e in after if e["kind"] == "release"]
    assert releases == ["ZAC20035", "ZAC20038", "ZAC20041", "ZAC20188"]  # nothing released twice
    assert after[-1]["data"]["status"] == "completed"
    assert RunArchive(archive).get(1).state == "complete"
    assert (tmp_path / "run" / "asrun.md").is_file()


def test_resume_refuses_an_edited_procedure(pass_csv, tmp_path):
    folder = tmp_path / "rosetta"
    shutil.copytree(AC0600.parent, folder)
    procedure = folder / "FCP-AC0600.yaml"
    (tmp_path / "none.yaml").write_text("[]\n")
    result = CliRunner().invoke(cli, ["execute", "--allow-unapproved", str(procedure), "--param", "mode=out_of_plane", "--tm", str(pass_csv),
                                      *FAST, "--answers", str(tmp_path / "none.yaml"), "--operator", "J. Doe",
                                      "--out", str(tmp_path / "run"), "--archive", str(tmp_path / "a.sqlite")])
    assert result.exit_code == 1 and "no answer left for step RWA_A.set_cmd_ang_mom" in result.output
    procedure.write_text(procedure.read_text().replace("version: \"1.0\"", "version: \"1.1\""))
    result = CliRunner().invoke(cli, ["execute", "--allow-unapproved", str(procedure), "--resume", "1", "--answers", str(tmp_path / "none.yaml"),
                                      "--operator", "J. Doe", "--archive", str(tmp_path / "a.sqlite")])
    assert result.exit_code == 1
    assert "the procedure changed since run 1 started" in result.output


# -- verify ... within in batch runs, checklists, validation ----------------------------------------
def test_batch_verify_counts_from_the_release_in_the_tc_history(invoke, tmp_path, pass_csv):
    assert invoke("run", "--allow-unapproved", AC0600, "--param", "mode=out_of_plane", "--tm", pass_csv, *FAST, "--out", tmp_path / "run").exit_code == 0
    import json

    report = json.loads((tmp_path / "run" / "report.json").read_text())
    check = next(c for c in report["checks"] if c["id"] == "wol_entered")
    rows = list(csv.DictReader(pass_csv.read_text().splitlines()))
    t_release = next(float(r["obt"]) for r in rows if r["TCH_RELEASED"] == "ZAC20188")
    t_wolp = next(float(r["obt"]) for r in rows if r["AOCMS_PHASE"] == "WOLP")
    assert check["value"] == pytest.approx(t_wolp - t_release)
    assert check["reference"]["seconds"] == t_release and check["counted_from"] == "release of step WOL_MGR.switch_on"
    assert t_release > float(rows[0]["obt"])  # not the first sample of the file


def test_batch_verify_without_tc_history_names_the_missing_column(invoke, tmp_path):
    from fcp.algorithms import gyro_simulator

    channels = gyro_simulator.simulate_calibration_tm("out_of_plane", H_RW_INIT, (0.82, 0.0, -0.82))
    tm = write_channels(tmp_path / "pass.csv", channels)  # no TC history
    result = invoke("run", "--allow-unapproved", AC0600, "--param", "mode=out_of_plane", "--tm", tm, *FAST, "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert ("verify 'wol_entered' (" in result.output and "'within' counts from the release of ZAC20188 (WOL_MGR.switch_on, "
            "step WOL_MGR.switch_on), but the TC history TCH_RELEASED of the TM shows no release of it: export the TM "
            "with the TC history column TCH_RELEASED, or give the verify step after: (the date it counts from)") in result.output


def test_preparation_checklist_keeps_the_windows_of_the_steps_to_execute(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=torsion", "--phase", "preparation", "--out", tmp_path / "run").exit_code == 0
    md = (tmp_path / "run" / "checklist.md").read_text()
    assert "  - Verifier execution: AOCMS_PHASE = WOLP within [0, 60] s after the release; on fail abort\n" in md
    assert "  - Verifier acceptance: TC_ACCEPTED = ZAC20035 within [0, 10] s after the release; on fail ask (representative)\n" in md
    assert "  - Expected TM: AOCMS_PHASE = WOLP within 60 s of the release of ZAC20188 (step WOL_MGR.switch_on)\n" in md
    assert "  - Expected TM: AOCMS_PHASE = GSEP within 120 s after tm.wol_entry\n" in md
    html = (tmp_path / "run" / "checklist.html").read_text()
    assert "Verifier execution: AOCMS_PHASE = WOLP within [0, 60] s after the release; on fail abort" in html


def _mission_copy(tmp_path: Path) -> Path:
    folder = tmp_path / "rosetta"
    shutil.copytree(AC0600.parent, folder)
    return folder


def test_validate_refuses_bad_verifiers_at_file_line_col(invoke, tmp_path):
    folder = _mission_copy(tmp_path)
    tc = folder / "tc.yaml"
    text = tc.read_text()
    text = text.replace("        tm: AOCMS_PHASE\n        eq: WOLP\n", "        tm: AOCMS_PHASE\n        eq: WOL\n")
    text = text.replace("        tm: TC_ACCEPTED\n        eq: ZAC20035\n", "        tm: TC_ACCEPTD\n        eq: ZAC20035\n")
    tc.write_text(text)
    result = invoke("validate", folder / "FCP-AC0600.yaml")
    assert result.exit_code == 1
    lines = text.split("\n")
    wol = next(i for i, l in enumerate(lines) if l == "        eq: WOL") + 1
    acc = next(i for i, l in enumerate(lines) if l == "        tm: TC_ACCEPTD") + 1
    assert (f"tc.yaml:{wol}:13: WOL_MGR.switch_on verifier 'execution': AOCMS_PHASE is never 'WOL': expected one of "
            "SHM_EPP, SHM_WOLP, GSEP, WOLP, WDP, GSP, FPAP") in result.output
    assert (f"tc.yaml:{acc}:13: RWA_A.set_cmd_ang_mom verifier 'acceptance': unknown mnemonic 'TC_ACCEPTD' "
            "(did you mean 'TC_ACCEPTED'?) (not in tm.yaml)") in result.output


def test_validate_checks_a_step_override_and_a_verify_without_a_tc(invoke, tmp_path):
    folder = _mission_copy(tmp_path)
    procedure = folder / "FCP-AC0600.yaml"
    text = procedure.read_text()
    text = text.replace("      contingency: CRP-AC0601  # its execution", "      verifiers:\n        execution: {tm: AOCMS_PHASE, eq: WOLP, window: {stop: sc.flexible_mode_calibration.t_calibb}}\n"
                        "      contingency: CRP-AC0601  # its execution")
    text = text.replace("  preparation:\n    - id: participation", "  preparation:\n    - id: early\n"
                        "      verify: {tm: AOCMS_PHASE, eq: GSEP, within: {value: 5, unit: s}}\n    - id: participation")
    procedure.write_text(text)
    result = invoke("validate", procedure)
    assert result.exit_code == 1
    lines = text.split("\n")
    over = next(i for i, l in enumerate(lines) if "t_calibb" in l) + 1
    early = next(i for i, l in enumerate(lines) if "within: {value: 5" in l) + 1
    assert (f"FCP-AC0600.yaml:{over}:") in result.output
    assert ("step 'WOL_MGR.switch_on' (WOL_MGR.switch_on) verifier 'execution': unknown spacecraft entry "
            "'sc.flexible_mode_calibration.t_calibb' (not in spacecraft.yaml)") in result.output
    assert (f"FCP-AC0600.yaml:{early}:") in result.output
    assert ("verify 'early': 'within' counts from the release of the TC the step follows, and no TC comes before "
            "this step: give after: (the date it counts from)") in result.output


def test_hold_then_a_failed_acceptance_asks_retry_then_continue(pass_csv, tmp_path):
    """ZAC20035's acceptance report is missing: its verifier (on_fail ask) times out; the operator
    has the TC released again (retry), which fails the same way, then continues (a deviation)."""
    tm = tmp_path / "no_ack.csv"
    text = pass_csv.read_text()
    assert text.count(",,ZAC20035\n") == 1
    tm.write_text(text.replace(",,ZAC20035\n", ",,\n"), encoding="utf-8")
    answers = [{"step": "RWA_A.set_cmd_ang_mom", "answer": "hold"},
               {"step": "RWA_A.set_cmd_ang_mom", "answer": "go"},
               {"step": "RWA_A.set_cmd_ang_mom", "answer": "retry"},
               {"step": "RWA_A.set_cmd_ang_mom", "answer": "go"},
               {"step": "RWA_A.set_cmd_ang_mom", "answer": "continue", "reason": "NACW0G06 shows the reference"},
               {"step": "RWA_B.set_cmd_ang_mom", "answer": "abort"}]
    result = run_answers(tmp_path, tm, answers, *FAST)
    assert result.exit_code == 3, result.output
    assert "ON HOLD at step RWA_A.set_cmd_ang_mom" in result.output
    log = [e for e in events(tmp_path / "run.sqlite", 1) if e["step"] == "RWA_A.set_cmd_ang_mom"]
    assert [e["kind"] for e in log] == ["shown", "answer", "answer", "release", "verifier", "answer", "answer", "release",
                                        "verifier", "answer", "deviation"]
    assert [e["data"]["attempt"] for e in log if e["kind"] == "release"] == [0, 1]
    assert [e["data"]["outcome"] for e in log if e["kind"] == "verifier"] == ["timeout", "timeout"]
    assert log[-1]["data"]["reason"] == ("ZAC20035 verifier acceptance (TC_ACCEPTED = ZAC20035) timeout; continued: "
                                         "NACW0G06 shows the reference")
    end = events(tmp_path / "run.sqlite", 1)[-1]
    assert end["data"] == {"status": "aborted", "reason": "aborted by the operator at RWA_B.set_cmd_ang_mom"}


class _GrowingTm:
    """A stand-in for the live follower (engine/tm/live_tm.py): each poll shows 10 more rows of the file (1.25 s of 8 Hz TM)."""

    def __init__(self, path, definitions, display=None):
        from fcp.tm.telemetry import Telemetry
        from fcp.tm.csv_reader import parse_tm_csv

        self.header, *self.rows = Path(path).read_text().rstrip("\n").split("\n")
        self.k, self.definitions, self.name = 0, definitions, display or str(path)
        self.parse, self.telemetry = parse_tm_csv, Telemetry

    def poll(self):
        self.k = min(len(self.rows), self.k + 10)
        text = "\n".join([self.header, *self.rows[:self.k]]) + "\n"
        return self.telemetry([self.parse(text, self.definitions, self.name)])


def test_live_tm_steps_and_verifiers_wait_for_the_tm(pass_csv, tmp_path, monkeypatch):
    from fcp.operations import execution
    from fcp.tm import tm_source

    monkeypatch.setattr(execution, "POLL_S", 0.01)
    monkeypatch.setattr(execution, "live_source",
                        lambda path, definitions, display=None: tm_source._Live(_GrowingTm(path, definitions, display), "live"))
    (tmp_path / "answers.yaml").write_text(yaml.safe_dump([a for a in GO_EVERYWHERE if "ZAC2018" != a.get("confirm")],
                                                          sort_keys=False), encoding="utf-8")
    result = CliRunner().invoke(cli, ["execute", "--allow-unapproved", str(AC0600), "--param", "mode=out_of_plane", "--tm-live", str(pass_csv),
                                      *FAST, "--answers", str(tmp_path / "answers.yaml"), "--operator", "J. Doe",
                                      "--out", str(tmp_path / "run"), "--archive", str(tmp_path / "a.sqlite")],
                                catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert "RELEASED ZAC20188 at OBT 1193.000 s (TC history TCH_RELEASED" in result.output
    log = events(tmp_path / "a.sqlite", 1)
    assert [e["data"]["outcome"] for e in log if e["kind"] == "verifier"] == ["passed"] * 5
    wol = next(e for e in log if e["kind"] == "verify" and e["step"] == "wol_entered")
    assert wol["data"]["status"] == "passed"


def test_a_window_the_tm_has_not_reached_is_pending_live_and_unverified_recorded(pass_csv):
    from fcp.language.mission import load_mission
    from fcp.tm.telemetry import Telemetry
    from fcp.tm.csv_reader import parse_tm_csv
    from fcp.language.timebase import OBT, TimePoint
    from fcp.operations.verifiers import judge

    mission = load_mission(AC0600.parent.resolve())
    verifier = mission.commands["WOL_MGR.switch_on"].verifiers["execution"]
    header, *rows = pass_csv.read_text().rstrip("\n").split("\n")
    release = TimePoint(1193.0, OBT)
    early = [r for r in rows if float(r.split(",")[0]) < 1199.0]  # before the WOL entry (1200 s)
    tm = Telemetry([parse_tm_csv("\n".join([header, *early]) + "\n", mission.tm, "head.csv")])
    assert judge(verifier, tm, release, final=False)["outcome"] == "pending"
    unverified = judge(verifier, tm, release, final=True)
    assert unverified["outcome"] == "unverified"
    assert unverified["note"] == "the TM ends at OBT 1198.875 s, before the window closes at OBT 1253.000 s"
    whole = Telemetry([parse_tm_csv("\n".join([header, *rows]) + "\n", mission.tm, "pass.csv")])
    passed = judge(verifier, whole, release, final=False)
    assert passed["outcome"] == "passed" and passed["seen"]["seconds"] == 1200.0


def test_execute_refuses_unapproved_content_as_fcp_run_does(pass_csv, tmp_path):
    """The approval gate of fcp run (engine/run/approvals.py) holds for fcp execute: an unapproved or
    edited procedure is refused before anything is shown; once approved, the execution starts."""
    folder = tmp_path / "rosetta"
    shutil.copytree(AC0600.parent, folder)
    procedure = folder / "FCP-AC0600.yaml"
    archive = str(tmp_path / "a.sqlite")
    (tmp_path / "none.yaml").write_text("[]\n")
    args = ["execute", str(procedure), "--param", "mode=out_of_plane", "--tm", str(pass_csv), *FAST,
            "--answers", str(tmp_path / "none.yaml"), "--operator", "J. Doe", "--archive", archive]
    refused = CliRunner().invoke(cli, [*args, "--out", str(tmp_path / "run1")])
    assert refused.exit_code == 1 and "not approved: FCP-AC0600 has never been approved" in refused.output
    assert CliRunner().invoke(cli, ["approve", str(procedure), "--by", "T. Approver", "--archive", archive]).exit_code == 0
    started = CliRunner().invoke(cli, [*args, "--out", str(tmp_path / "run2")])
    assert "no answer left for step RWA_A.set_cmd_ang_mom" in started.output  # past the gate: the first step asks
    procedure.write_text(procedure.read_text().replace("version: \"1.0\"", "version: \"1.1\""))
    edited = CliRunner().invoke(cli, [*args, "--out", str(tmp_path / "run3")])
    assert edited.exit_code == 1 and "not approved" in edited.output and "FCP-AC0600.yaml" in edited.output


def replay_and_execute(tmp_path, live):
    """fcp replay writing FCP-AC0600's simulated execution-phase TM to ``live`` (200x) while fcp
    execute follows it with every Go given: (execute's result, replay's stderr)."""
    replay = subprocess.Popen([FCP, "replay", str(AC0600), "--param", "mode=out_of_plane", "--phase", "execution",
                               "--speed", "200", "--out", str(live)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        (tmp_path / "answers.yaml").write_text(yaml.safe_dump([a for a in GO_EVERYWHERE if "ZAC2018" != a.get("confirm")],
                                                              sort_keys=False), encoding="utf-8")
        result = subprocess.run([FCP, "execute", "--allow-unapproved", str(AC0600), "--param", "mode=out_of_plane",
                                 "--tm-live", str(live), *FAST, "--answers", str(tmp_path / "answers.yaml"),
                                 "--operator", "J. Doe", "--out", str(tmp_path / "run"),
                                 "--archive", str(tmp_path / "a.sqlite")],
                                capture_output=True, text=True, timeout=300)
    finally:
        _, replay_err = replay.communicate(timeout=120)
    assert replay.returncode == 0, replay_err
    return result, replay_err


@pytest.mark.slow
def test_execute_follows_tm_replayed_from_the_simulator_with_the_real_follower(tmp_path):
    """The rehearsal an operator runs: fcp replay writes the simulated pass TM progressively
    (accelerated), fcp execute follows the growing file through engine/tm/live_tm.py (no stand-in),
    releases the TCs and judges every verifier on the TM as it arrives."""
    result, _ = replay_and_execute(tmp_path, tmp_path / "live.csv")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "RELEASED ZAC20188 at OBT" in result.stdout
    log = events(tmp_path / "a.sqlite", 1)
    assert [e["data"]["outcome"] for e in log if e["kind"] == "verifier"] == ["passed"] * 5
    assert next(e for e in log if e["kind"] == "verify" and e["step"] == "wol_entered")["data"]["status"] == "passed"
