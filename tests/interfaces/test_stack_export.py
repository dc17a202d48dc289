"""fcp export-stack: PUS packets (round trip), Yamcs stack, SPELL procedure, json/txt, failures.

Dry runs of FCP-AC0600 (momenta TCs, a critical TC, verifiers, manual steps, verify steps) and of
FCP-AC0040 (TC(172,100): segment arrays as a PUS repeated group) are exported by the real CLI.
"""
from __future__ import annotations

import ast
import json
import os
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
import yaml

from fcp.language.mission import find_mission_folder, load_mission
from fcp.interfaces.pus_tc import decode_packets

from tests.conftest import AC0600, REPO, pass_tm

DATA = Path(__file__).parents[1] / "data"
# the two the issue names, and two more for the encodings and layouts they add: Galileo's IEEE 754
# floats, enum codes and a free-length array without a declared counter (FCP-GA0211), Rosetta's
# matrices (FCP-AC0300)
CASES = {"ac0600": ("FCP-AC0600", "out_of_plane"), "ac0040": ("FCP-AC0040", "gsp_60deg"),
         "ga0211": ("FCP-GA0211", "sc262_minus_y"), "ac0300": ("FCP-AC0300", "nominal_bol"),
         "ac0220": ("FCP-AC0220", "six_attitudes"),  # free-length arrays without nb_segments
         "ga0501": ("FCP-GA0501", "nominal_orbit")}  # IEEE 754 doubles (t0)
FCP = [sys.executable, "-m", "fcp"]


def case_params(procedure: str, case: str) -> list[str]:
    """--param arguments of a case of tests/dry_run_cases.yaml."""
    cases = yaml.safe_load((REPO / "tests" / "dry_run_cases.yaml").read_text(encoding="utf-8"))
    out = []
    for name, value in cases[procedure][case].items():
        out += ["--param", f"{name}={value}"]
    return out


def fcp(*args, cwd=None, env=None) -> subprocess.CompletedProcess:
    """The real fcp in a process of its own (what an operator runs)."""
    return subprocess.run(FCP + [str(a) for a in args], capture_output=True, text=True, cwd=cwd,
                          env={**os.environ, **(env or {})}, timeout=300)


def export(run, fmt, out, *extra):
    """fcp export-stack through its click command in this process (the subprocess tests above and
    below cover the process itself); returns the exit code and the output."""
    from click.testing import CliRunner

    from fcp.cli.app import cli

    result = CliRunner().invoke(cli, ["export-stack", str(run), "--format", fmt, "--out", str(out), *map(str, extra)],
                                catch_exceptions=False)
    return result.exit_code, result.output


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    """Run folders of dry runs, made by the real fcp."""
    root = tmp_path_factory.mktemp("runs")
    out = {}
    for key, (procedure, case) in CASES.items():
        result = fcp("dry-run", procedure, *case_params(procedure, case), "--out", root / key)
        assert result.returncode == 0, result.stderr
        out[key] = root / key
    return out


@pytest.fixture(scope="module")
def rosetta():
    return load_mission(find_mission_folder("rosetta"))


def _mission(key: str):
    return load_mission(find_mission_folder("galileo-foc" if key.startswith("ga") else "rosetta"))


def _stack(folder: Path) -> dict:
    return json.loads((folder / "tc_stack.json").read_text(encoding="utf-8"))


# -- PUS --------------------------------------------------------------------------------------------
def crc16_ccitt_false(data: bytes) -> int:
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF), the PUS packet error control, bit by bit:
    an implementation independent of the one spacepackets uses."""
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


@pytest.mark.slow
@pytest.mark.parametrize("key", list(CASES))
def test_pus_round_trip_gives_back_every_engineering_value(runs, tmp_path, key):
    out = tmp_path / f"{key}.pus"
    if key == "ac0600":  # the real process once; in this process for the others
        result = fcp("export-stack", runs[key], "--format", "pus", "--out", out, "--seq-start", 16380, "--source-id", 7)
        assert result.returncode == 0, result.stderr
    else:
        code, output = export(runs[key], "pus", out, "--seq-start", 16380, "--source-id", 7)
        assert code == 0, output
    stack = _stack(runs[key])
    data = out.read_bytes()
    decoded = decode_packets(data, _mission(key))
    assert [d.command.id for d in decoded] == [c["id"] for c in stack["commands"]]
    for k, (tc, entry) in enumerate(zip(decoded, stack["commands"])):
        assert (tc.apid, tc.service, tc.subtype) == (entry["apid"], entry["service"]["type"], entry["service"]["subtype"])
        assert tc.seq_count == (16380 + k) % 16384  # one APID: counts follow each other, wrapping at 2**14
        assert tc.source_id == 7
        assert tc.ack_flags & 0b0001  # acceptance report always requested
        for p in entry["parameters"]:
            got, sent, value = tc.values[p["name"]], p["value_sent"], p["value"]
            assert got == sent, p["name"]  # the value the spacecraft decodes is the stack's value_sent
            flat = lambda v: [x for y in v for x in flat(y)] if isinstance(v, list) else [v]  # noqa: E731
            # the words sent are the stack's (its hex form: a 64-bit word has no exact JSON number)
            assert flat(tc.raw[p["name"]]) == [int(h, 16) for h in flat(p["hex"])]
            if p["encoding"] != "ieee754_64":
                assert tc.raw[p["name"]] == p["raw"]
            for g, v in zip(flat(got), flat(value)):
                if p["encoding"] == "mil1750a32":  # truncation on the 24-bit mantissa (RO-MMT-TN-2180 §5.2.4.9)
                    assert abs(g - v) <= 2.0**-22 * abs(v), p["name"]
                elif p["encoding"] == "ieee754_32":  # rounding to single precision
                    assert abs(g - v) <= 2.0**-24 * abs(v), p["name"]
                elif p["encoding"] == "ieee754_64":  # the double itself
                    assert g == v, p["name"]
                else:
                    assert g == v, p["name"]
    # the packets as bytes: primary header fields and CRC checked by hand
    at = 0
    for tc in decoded:
        word0, word1, length = struct.unpack_from(">HHH", data, at)
        assert word0 >> 13 == 0 and (word0 >> 12) & 1 == 1 and (word0 >> 11) & 1 == 1  # version 0, TC, sec. header
        assert word0 & 0x7FF == tc.apid and word1 >> 14 == 0b11 and word1 & 0x3FFF == tc.seq_count
        packet = data[at:at + 7 + length]
        assert data[at + 6] >> 4 == 2  # PUS-C
        assert crc16_ccitt_false(packet[:-2]) == int.from_bytes(packet[-2:], "big")
        at += len(packet)
    assert at == len(data)
    manifest = json.loads(Path(str(out) + ".manifest.json").read_text(encoding="utf-8"))
    assert manifest["stack_sha256"] == stack["sha256"]
    import hashlib

    assert manifest["packets_sha256"] == hashlib.sha256(data).hexdigest()
    assert [p["offset"] for p in manifest["packets"]] == [d.offset for d in decoded]


def test_pus_segments_are_one_repeated_group(runs, tmp_path):
    """TC(172,100): nb_segments then, per segment, tc_date, start, end, degree, the 4 x 8
    coefficients and the acceleration flag (RO-MMT-TN-2180 §5.2.3.2), read here byte by byte."""
    out = tmp_path / "ac0040.pus"
    assert export(runs["ac0040"], "pus", out)[0] == 0
    entry = _stack(runs["ac0040"])["commands"][0]
    params = {p["name"]: p for p in entry["parameters"]}
    data = out.read_bytes()
    app = data[6 + 5:-2]
    n = struct.unpack_from(">H", app, 0)[0]
    assert n == params["nb_segments"]["value"] == len(params["tc_date"]["raw"]) > 1
    at = 2
    for k in range(n):
        row = struct.unpack_from(">IIIB", app, at)
        at += 13
        assert row == (params["tc_date"]["raw"][k], params["segment_start_time"]["raw"][k],
                       params["segment_end_time"]["raw"][k], params["deg_poly"]["raw"][k])
        for name in ("coeff_scal", "coeff_vect_x", "coeff_vect_y", "coeff_vect_z"):
            assert list(struct.unpack_from(">8I", app, at)) == params[name]["raw"][k]
            at += 32
        assert app[at] == params["is_acceleration_computed"]["raw"][k]
        at += 1
    assert at == len(app)


def test_pus_bad_files_give_one_clear_message(runs, rosetta, tmp_path):
    out = tmp_path / "ac0600.pus"
    assert export(runs["ac0600"], "pus", out)[0] == 0
    data = out.read_bytes()
    from fcp.errors import InvalidInput

    with pytest.raises(InvalidInput, match=r"packets: packet 4 at byte \d+: truncated: the file ends"):
        decode_packets(data[:-3], rosetta)
    altered = bytearray(data)
    altered[12] ^= 0x01
    with pytest.raises(InvalidInput, match="packet 1 at byte 0: CRC error: the packet error control does not match"):
        decode_packets(bytes(altered), rosetta)
    from spacepackets.ecss.tc import PusTc

    wrong = PusTc.unpack(data)
    wrong.apid = 5
    with pytest.raises(InvalidInput, match=r"APID 5 TC\(172,1\) is no command of the rosetta TC database"):
        decode_packets(bytes(wrong.pack()), rosetta)


@pytest.mark.slow
def test_pus_refuses_a_tc_the_database_cannot_encode(tmp_path):
    """A TC parameter with no encoding in its TC database (here a copy of the Galileo mission whose
    OBOC.set_sc_orbit t0 lost its encoding): the stack is computed, but no packet can carry it."""
    mission = _galileo_without_t0_encoding(tmp_path)
    run = tmp_path / "ga0501"
    done = fcp("dry-run", mission / "FCP-GA0501.yaml", *case_params("FCP-GA0501", "nominal_orbit"), "--out", run)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "ga.pus"
    result = fcp("export-stack", run, "--format", "pus", "--out", out)
    assert result.returncode == 1
    assert ("TC 1 GAOC0001 OBOC.set_sc_orbit: parameter 't0' has no encoding in the TC database (tc.yaml), so no "
            "PUS packet can carry it: declare its encoding (e.g. encoding: mil1750a32)") in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ga0501", "galileo-foc"]  # nothing written, no temporary file


# -- Yamcs ------------------------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("key", list(CASES))
def test_ycs_stack_loads_against_the_xtce_of_export_mdb(runs, tmp_path, key):
    """What Yamcs does with a stack: every command is found by its alias in the mission database
    fcp export-mdb writes, with exactly that command's arguments (the count arguments the export
    adds before free-length arrays carry the arrays' lengths), and every verified parameter exists."""
    from lxml import etree

    mission = _stack(runs[key])["procedure"]["mission"]
    xtce_file = tmp_path / f"{mission}.xml"
    done = fcp("export-mdb", mission, "--out", xtce_file)
    assert done.returncode == 0, done.stderr
    code, output = export(runs[key], "ycs", tmp_path / "stack.ycs")
    assert code == 0, output
    ycs = json.loads((tmp_path / "stack.ycs").read_text(encoding="utf-8"))
    ns = {"x": "http://www.omg.org/spec/XTCE/20180204"}
    root = etree.parse(str(xtce_file)).getroot()
    by_alias = {}
    for command in root.iterfind(".//x:MetaCommand", ns):
        for alias in command.iterfind("x:AliasSet/x:Alias", ns):
            by_alias[(alias.get("nameSpace"), alias.get("alias"))] = command
    parameters = {f"/{mission}/{p.get('name')}" for p in root.iterfind(".//x:ParameterSet/x:Parameter", ns)}
    commands = [s for s in ycs["steps"] if s["type"] == "command"]
    assert commands
    for step in commands:
        command = by_alias[(step["namespace"], step["name"])]
        declared = [a.get("name") for a in command.iterfind("x:ArgumentList/x:Argument", ns)]
        given = {a["name"]: a["value"] for a in step.get("arguments", [])}
        assert list(given) == declared, step["name"]
        for name, value in given.items():
            if name.endswith("_count") and name[: -len("_count")] in given:
                assert value == len(given[name[: -len("_count")]])
    for step in (s for s in ycs["steps"] if s["type"] == "verify"):
        for condition in step["condition"]:
            assert condition["parameter"] in parameters


@pytest.fixture(scope="module")
def ycs_schema():
    return json.loads((DATA / "yamcs" / "ycs_v2.schema.json").read_text(encoding="utf-8"))


def test_reference_ycs_fits_the_schema(ycs_schema):
    reference = json.loads((DATA / "yamcs" / "reference.ycs").read_text(encoding="utf-8"))
    jsonschema.validate(reference, ycs_schema)
    with pytest.raises(jsonschema.ValidationError):  # the schema does refuse what Yamcs would not read
        jsonschema.validate({**reference, "steps": [{"type": "verify", "condition": [
            {"parameter": "/DEMO/X", "operator": "le", "value": 1}]}]}, ycs_schema)


@pytest.mark.parametrize("key", list(CASES))
def test_ycs_stack_has_the_commands_manual_steps_and_verifications(runs, tmp_path, ycs_schema, key):
    out = tmp_path / f"{key}.ycs"
    code, output = export(runs[key], "ycs", out)
    assert code == 0, output
    ycs = json.loads(out.read_text(encoding="utf-8"))
    jsonschema.validate(ycs, ycs_schema)
    reference = json.loads((DATA / "yamcs" / "reference.ycs").read_text(encoding="utf-8"))
    assert list(ycs) == list(reference)  # $schema, steps, advancement, in Yamcs web's order
    stack = _stack(runs[key])
    report = json.loads((runs[key] / "report.json").read_text(encoding="utf-8"))
    steps = ycs["steps"]
    assert steps[0]["type"] == "text" and stack["sha256"] in steps[0]["text"]
    commands = [s for s in steps if s["type"] == "command"]
    assert [c["name"] for c in commands] == [c["id"] for c in stack["commands"]]
    for c, entry in zip(commands, stack["commands"]):
        assert c["namespace"] == "id" and stack["sha256"][:16] in c["comment"]
        given = [a for a in c.get("arguments", []) if not a["name"].endswith("_count")]
        assert given == [{"name": p["name"], "value": p["value"]} for p in entry["parameters"]]
    texts = "\n".join(s["text"] for s in steps if s["type"] == "text")
    for record in report["steps"]:
        if record["kind"] == "manual":
            assert record["action"] in texts and (record.get("expect") or "") in texts
    verifies = [s for s in steps if s["type"] == "verify"]
    expected = [v for r in report["steps"] if r["kind"] == "tc" for v in r.get("verifiers", [])]
    expected_checks = [r for r in report["steps"] if r["kind"] == "verify" and r.get("check")]
    assert len(verifies) == len(expected) + len(expected_checks)
    if key == "ac0600":
        first = next(s for s in verifies if "ZAC20188" in s["comment"] and "execution" in s["comment"])
        assert first["condition"] == [{"parameter": "/rosetta/AOCMS_PHASE", "operator": "eq", "value": "WOLP"}]
        assert first["timeout"] == 60000 and first["delay"] == 0
        assert any("GO / NO-GO" in s["text"] for s in steps if s["type"] == "text")
        assert any("CRITICAL COMMAND" in s["text"] for s in steps if s["type"] == "text")
        wol = [s for s in verifies if s["comment"].startswith("wol_exited")]
        assert wol[0]["condition"][0]["value"] == "GSEP" and wol[0]["timeout"] == 120000
    assert ycs["advancement"] == {"acknowledgment": "Acknowledge_Released", "wait": 0}


# -- SPELL ------------------------------------------------------------------------------------------
def spell_header(text: str) -> dict:
    """The header properties as the SPELL server reads them (SPELLprocedure.C parseFile)."""
    props, in_header, last = {}, False, None
    for line in text.split("\n"):
        if not line:
            continue
        limit = len(line) > 5 and set(line) == {"#"}
        if line[0] == "#" and not in_header:
            in_header = limit
            continue
        if line[0] != "#" or not in_header:
            continue
        if limit:
            break
        if ":" in line:
            tokens = line[1:].split(":")
            last = tokens[0].strip()
            props[last] = tokens[1].strip() if len(tokens) == 2 else "<?>"
    return props


@pytest.fixture(scope="module")
def spell_language():
    return yaml.safe_load((DATA / "spell" / "language.yaml").read_text(encoding="utf-8"))


@pytest.mark.parametrize("key", list(CASES))
def test_spell_procedure_compiles_and_calls_only_spell(runs, tmp_path, spell_language, key):
    out = tmp_path / f"{key}.py"
    code, output = export(runs[key], "spell", out)
    assert code == 0, output
    text = out.read_text(encoding="utf-8")
    tree = ast.parse(text, filename=str(out))
    compile(tree, str(out), "exec")
    stack = _stack(runs[key])
    header = spell_header(text)
    assert header["STACK SHA-256"] == stack["sha256"]
    assert header["SPACECRAFT"] == stack["procedure"]["spacecraft"]
    assert header["NAME"].startswith(stack["procedure"]["id"]) and "<?>" not in header.values()
    functions = set(spell_language["functions"])
    keywords = set(spell_language["modifiers"]) | set(spell_language["keyword_arguments"])
    constants = {c for group in spell_language["constants"].values() for c in group} | set(spell_language["modifiers"])
    assigned = {t.id for node in ast.walk(tree) if isinstance(node, ast.Assign) for t in node.targets}
    sends = []
    for node in ast.walk(tree):
        assert not isinstance(node, (ast.Import, ast.ImportFrom, ast.FunctionDef, ast.Lambda, ast.Attribute)), ast.dump(node)
        if isinstance(node, ast.Call):
            assert isinstance(node.func, ast.Name) and node.func.id in functions, ast.dump(node.func)
            assert all(k.arg in keywords for k in node.keywords), [k.arg for k in node.keywords]
            if node.func.id == "Send":
                sends.append(node)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load) and node.id not in functions:
            assert node.id in constants | assigned, node.id
    assert len(sends) == len(stack["commands"])
    for send, entry in zip(sends, stack["commands"]):
        kw = {k.arg: k.value for k in send.keywords}
        assert ast.literal_eval(kw["command"]) == entry["id"]
        args = kw["args"].elts if "args" in kw else []
        assert [(ast.literal_eval(a.elts[0]), ast.literal_eval(a.elts[1])) for a in args] == \
            [(p["name"], p["value"]) for p in entry["parameters"]]
        assert ("Confirm" in kw) == bool(entry.get("critical"))


# -- json, txt, runs, failures ----------------------------------------------------------------------
@pytest.mark.parametrize("fmt,name", [("json", "tc_stack.json"), ("txt", "tc_stack.txt")])
def test_json_and_txt_are_the_committed_stack(runs, tmp_path, fmt, name):
    out = tmp_path / f"stack.{fmt}"
    assert export(runs["ac0600"], fmt, out)[0] == 0
    assert out.read_bytes() == (runs["ac0600"] / name).read_bytes()


def test_archived_runs_by_number_and_a_run_without_stack(tmp_path, invoke, approve):
    approve(AC0600)
    tm = pass_tm(tmp_path / "pass.csv", "out_of_plane", (0.82, 0.0, -0.82))
    # the preparation phase alone commits the stack (its TCs are all there): the pass is not needed
    assert invoke("run", AC0600, "--param", "mode=out_of_plane", "--phase", "preparation", "--tm", tm,
                  "--out", tmp_path / "run1").exit_code == 0
    assert invoke("run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--tm", tm).exit_code == 3
    archive = tmp_path / "archive.sqlite"
    result = invoke("export-stack", "1", "--format", "ycs", "--out", tmp_path / "run1.ycs", "--archive", archive)
    assert result.exit_code == 0, result.output
    assert _stack(tmp_path / "run1")["sha256"] in (tmp_path / "run1.ycs").read_text(encoding="utf-8")
    ycs = json.loads((tmp_path / "run1.ycs").read_text(encoding="utf-8"))
    assert "DRY RUN" not in ycs["steps"][0]["text"]
    # the stack was computed before the pass: the pass's steps come from the procedure (same SHA-256)
    exited = [s for s in ycs["steps"] if s["type"] == "verify" and s["comment"].startswith("wol_exited")]
    assert exited and exited[0]["condition"][0]["value"] == "GSEP" and exited[0]["timeout"] == 120000
    assert any("Acquire the IMP ORB rate" in s["text"] for s in ycs["steps"] if s["type"] == "text")
    result = invoke("export-stack", "2", "--format", "pus", "--out", tmp_path / "run2.pus", "--archive", archive)
    assert result.exit_code == 1
    assert ("run 2: run 2 (FCP-AC0600 issue 1.0, status stopped) committed no TC stack: stopped by hold check "
            "'one_offloading_cycle'; there is nothing to export") in result.output
    result = invoke("export-stack", "99", "--format", "pus", "--out", tmp_path / "run99.pus", "--archive", archive)
    assert result.exit_code == 1 and f"no run 99 in {archive} (see fcp history)" in result.output
    assert not list(tmp_path.glob("run2.pus*")) and not list(tmp_path.glob("run99.pus*"))


@pytest.mark.slow
def test_stopped_dry_run_folder_and_unknown_run(tmp_path):
    run = tmp_path / "stop"
    assert fcp("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--out", run).returncode == 3
    result = fcp("export-stack", run, "--format", "spell", "--out", tmp_path / "x.py")
    assert result.returncode == 1
    assert f"{run}: the run committed no TC stack (stopped by hold check 'one_offloading_cycle'): there is nothing to export" \
        in result.stderr
    result = fcp("export-stack", tmp_path / "nowhere", "--format", "pus", "--out", tmp_path / "x.pus")
    assert result.returncode == 1 and "no such run folder, and not a run number either" in result.stderr
    assert not (tmp_path / "x.py").exists() and not (tmp_path / "x.pus").exists()


@pytest.mark.slow
def test_altered_stack_and_existing_output_are_refused(runs, tmp_path):
    run = tmp_path / "altered"
    shutil.copytree(runs["ac0600"], run)
    stack = _stack(run)
    stack["commands"][0]["parameters"][0]["value"] = 9.57
    (run / "tc_stack.json").write_text(json.dumps(stack, indent=2, sort_keys=True), encoding="utf-8")
    result = fcp("export-stack", run, "--format", "json", "--out", tmp_path / "a.json")
    assert result.returncode == 1 and "tc_stack.json was altered: its content hashes to" in result.stderr
    existing = tmp_path / "exists.ycs"
    existing.write_text("keep me", encoding="utf-8")
    result = fcp("export-stack", runs["ac0600"], "--format", "ycs", "--out", existing)
    assert result.returncode == 1 and "already exists: choose another --out or remove it" in result.stderr
    assert existing.read_text(encoding="utf-8") == "keep me"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["altered", "exists.ycs"]


@pytest.mark.slow
def test_a_changed_tc_database_is_refused_for_pus(runs, tmp_path):
    """A stack routed to another APID than the database now says is never packed silently."""
    mission = _mission_copy(tmp_path / "procedures", "rosetta", "apid: 769\n", "apid: 770\n")
    tc = mission / "tc.yaml"
    run = tmp_path / "run"
    assert fcp("dry-run", mission / "FCP-AC0600.yaml", *case_params("FCP-AC0600", "out_of_plane"), "--phase", "preparation",
               "--out", run).returncode == 0
    stack = _stack(run)
    assert stack["commands"][0]["apid"] == 770
    tc.write_text(tc.read_text(encoding="utf-8").replace("apid: 770\n", "apid: 771\n"), encoding="utf-8")
    result = fcp("export-stack", run, "--format", "pus", "--out", tmp_path / "x.pus")
    assert result.returncode == 1
    assert ("the stack routes it to APID 770 TC(172,1), the TC database now to APID 771 TC(172,1): the database "
            "changed since the run; run the procedure again") in result.stderr


def test_acknowledgement_flags_follow_the_verifier_stages():
    """ECSS-E-ST-70-41C §7.4.3.1: acceptance 0b0001, start 0b0010, progress 0b0100, completion 0b1000."""
    from fcp.interfaces.pus_tc import ack_flags

    assert ack_flags([]) == 0b0001  # acceptance is always requested
    assert ack_flags(["acceptance", "execution"]) == 0b0001  # fcp's execution stage is TM, no PUS report
    assert ack_flags(["start", "progress", "completion"]) == 0b1111


def _mission_copy(tmp_path, mission: str, old: str, new: str) -> Path:
    """A copy of procedures/<mission> in tmp_path whose tc.yaml has its first ``old`` replaced by ``new``."""
    folder = tmp_path / mission
    shutil.copytree(REPO / "procedures" / mission, folder)
    tc = folder / "tc.yaml"
    text = tc.read_text(encoding="utf-8")
    assert old in text
    tc.write_text(text.replace(old, new, 1), encoding="utf-8")
    return folder


def test_a_repeat_counter_must_be_an_integer_scalar(tmp_path):
    marker = "      - name: tc_date\n        description: Sending date of the TC, per segment (OBT, s)\n"
    mission = _mission_copy(tmp_path, "rosetta", marker, marker + "        repeat_counter: true\n")
    tc = mission / "tc.yaml"
    from fcp.errors import InvalidInput

    with pytest.raises(InvalidInput) as caught:
        load_mission(mission)
    assert (f"{tc}:" in str(caught.value) and "GRD_GUID.set_segments_initialisation.tc_date: a repeat counter counts "
            "rows: it must be a scalar of type integer" in str(caught.value))


def _galileo_without_t0_encoding(tmp_path) -> Path:
    """A copy of the Galileo mission whose OBOC.set_sc_orbit t0 has no encoding."""
    line = "        encoding: ieee754_64  # representative: a date to the microsecond needs a double, not a single\n"
    return _mission_copy(tmp_path, "galileo-foc", line, "")


def test_decoding_a_parameter_without_encoding_is_a_message(tmp_path):
    from spacepackets.ecss.tc import PusTc

    from fcp.errors import InvalidInput

    galileo = load_mission(_galileo_without_t0_encoding(tmp_path))
    raw = bytes(PusTc(service=200, message_subtype=1, apid=640, app_data=bytes(8)).pack())
    with pytest.raises(InvalidInput, match=r"packets: packet 1 at byte 0: parameter 't0' has no encoding in the TC "
                                           r"database \(tc.yaml\): its words cannot be read"):
        decode_packets(raw, galileo)


def test_ieee754_64_words_are_the_double_in_hex_and_not_a_json_number():
    """A 64-bit word is beyond the integers a JSON number (an IEEE double, RFC 8785) carries
    exactly: the stack gives it in hex, raw stays null; the value sent is the double itself."""
    import struct

    from fcp.run import canonical
    from fcp.language.tc_encoding import encode

    t0 = 4.7e8 + 0.123456
    encoded = encode(t0, "ieee754_64")
    assert encoded["raw"] is None and encoded["value"] == t0
    assert encoded["hex"] == "0x" + struct.pack(">d", t0).hex().upper()
    canonical.jcs({"hex": encoded["hex"], "raw": encoded["raw"]})  # the stack's form hashes (RFC 8785)
    word = int(encoded["hex"], 16)
    with pytest.raises(Exception, match="2\\^53"):  # the word itself could not be a JSON number
        canonical.jcs({"raw": word})
