"""Critical (hazardous) commands: marked in tc.yaml with a reason, carried by the TC stack, marked on
the checklists, listed in the summary of fcp run and fcp dry-run."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from fcp.errors import InvalidInput
from fcp.language.mission import load_mission

from tests.conftest import AC0600, REPO, pass_tm

ROSETTA = REPO / "procedures" / "rosetta"
WOL_REASON = ("triggers the thruster firings of the wheel off-loading (WOLP), which cannot be taken back once "
              "released (representative)")
TC_YAML_CRITICAL = f"critical:\n      reason: {WOL_REASON}"


def test_rosetta_wheel_offloading_trigger_is_critical():
    commands = load_mission(ROSETTA).commands
    wol = commands["WOL_MGR.switch_on"]
    assert wol.id == "ZAC20188"
    assert wol.critical is True and wol.critical_reason == WOL_REASON
    assert commands["RWA_A.set_cmd_ang_mom"].critical is False
    assert commands["RWA_A.set_cmd_ang_mom"].critical_reason is None


@pytest.fixture
def mission_copy(tmp_path):
    folder = tmp_path / "rosetta"
    folder.mkdir()
    for name in ("spacecraft.yaml", "tc.yaml", "tm.yaml"):
        shutil.copy(ROSETTA / name, folder / name)
    return folder


@pytest.mark.parametrize("marking,message", [
    ("critical: {}", "tc.yaml:{line}:15: commands.WOL_MGR.switch_on.critical: missing required key 'reason'"),
    ("critical: true", "tc.yaml:{line}:15: commands.WOL_MGR.switch_on.critical: expected object, found a boolean"),
    ("critical: {reason: '  '}", "tc.yaml:{line}:24: WOL_MGR.switch_on: a critical command needs a written reason "
                                 "(found an empty one): say why releasing it is hazardous"),
    ("critical: {reason: x, level: 2}", "tc.yaml:{line}:27: unknown key 'level' in commands.WOL_MGR.switch_on.critical; "
                                        "expected one of: reason"),
])
def test_critical_marking_needs_a_reason(mission_copy, marking, message):
    tc = mission_copy / "tc.yaml"
    text = tc.read_text()
    assert TC_YAML_CRITICAL in text
    tc.write_text(text.replace(TC_YAML_CRITICAL, marking))
    with pytest.raises(InvalidInput) as caught:
        load_mission(mission_copy)
    message = message.format(line=text[:text.index(TC_YAML_CRITICAL)].count("\n") + 1)  # the marking's line
    assert str(caught.value) == f"{mission_copy / message.split(':')[0]}:{message.split(':', 1)[1]}"


def test_stack_entry_carries_the_reason_only_for_critical_commands(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "run").exit_code == 0
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    marked = {c["id"]: c.get("critical") for c in stack["commands"]}
    assert marked == {"ZAC20035": None, "ZAC20038": None, "ZAC20041": None, "ZAC20188": {"reason": WOL_REASON}}
    assert all("critical" not in c for c in stack["commands"] if c["id"] != "ZAC20188")


def test_checklists_mark_the_critical_tc_with_its_reason(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "run").exit_code == 0
    md = (tmp_path / "run" / "checklist.md").read_text()
    note = f"**CRITICAL COMMAND**: {WOL_REASON}. Type the identifier **ZAC20188** to release it."
    assert md.count(note) == 1
    assert "## Critical commands\n- **CRITICAL** step 11: TC **ZAC20188 WOL_MGR.switch_on** — " + WOL_REASON in md
    # the note sits in the block of step 11, the step that sends ZAC20188
    block = md.split("### 11. ")[1].split("## Phase: execution")[0]
    assert note in block and "TC **ZAC20188 WOL_MGR.switch_on**" in block
    assert "CRITICAL" not in md.split("### 7. ")[1].split("### 8. ")[0]
    html = (tmp_path / "run" / "checklist.html").read_text()
    section = html.split('id="step-WOL_MGR.switch_on"')[1].split("</section>")[0]
    assert 'class="step stacked is-critical" id="step-WOL_MGR.switch_on"' in html
    assert (f'<div class="critical"><strong>CRITICAL COMMAND</strong>: {WOL_REASON}. Type the identifier '
            '<strong class="tc">ZAC20188</strong> to release it.</div>') in section
    assert html.count("is-critical") == 2  # the CSS rule and step 11


@pytest.mark.slow
def test_dry_run_summary_lists_the_critical_tcs(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "run")
    assert result.exit_code == 0
    line = f"  CRITICAL   TC 4 ZAC20188 WOL_MGR.switch_on (step WOL_MGR.switch_on): {WOL_REASON}\n"
    assert result.output.count("CRITICAL") == 1 and line in result.output


@pytest.mark.slow
def test_run_summary_lists_the_critical_tcs(invoke, approve, tmp_path):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "in_plane", (0.0, 0.82, 0.82))
    result = invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert f"  CRITICAL   TC 4 ZAC20188 WOL_MGR.switch_on (step WOL_MGR.switch_on): {WOL_REASON}\n" in result.output


def test_summary_without_critical_tcs_lists_none(invoke, tmp_path):
    ac0410 = ROSETTA / "FCP-AC0410.yaml"
    result = invoke("dry-run", ac0410, "--param", "q_target=1,0,0,0", "--param", "sun_direction=0.9,0.1,-0.3",
                    "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert "CRITICAL" not in result.output
    assert "Critical commands" not in (tmp_path / "run" / "checklist.md").read_text()


CHILD = """\
id: FCP-AC9101
title: Trigger the off-loading
version: "1.0"
mission: rosetta
purpose: Test sub-procedure sending a critical TC.
phases:
  preparation:
    - manual: Check the reference momenta
    - tc: WOL_MGR.switch_on
"""

PARENT = """\
id: FCP-AC9100
title: Parent
version: "1.0"
mission: rosetta
purpose: Test caller.
phases:
  preparation:
    - manual: Confirm the pass
    - id: trigger
      procedure: FCP-AC9101
"""


def test_critical_tc_of_a_sub_procedure_is_marked(invoke, mission_copy, tmp_path):
    (mission_copy / "FCP-AC9101.yaml").write_text(CHILD)
    (mission_copy / "FCP-AC9100.yaml").write_text(PARENT)
    result = invoke("dry-run", mission_copy / "FCP-AC9100.yaml", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert f"  CRITICAL   TC 1 ZAC20188 WOL_MGR.switch_on (step trigger.WOL_MGR.switch_on): {WOL_REASON}\n" in result.output
    md = (tmp_path / "run" / "checklist.md").read_text()
    assert f"- **CRITICAL** step 2.2: TC **ZAC20188 WOL_MGR.switch_on** — {WOL_REASON}" in md
    assert f"— **CRITICAL COMMAND**: {WOL_REASON}. Type the identifier **ZAC20188** to release it." in md
    html = (tmp_path / "run" / "checklist.html").read_text()
    assert "Type the identifier <strong class=\"tc\">ZAC20188</strong> to release it." in html
