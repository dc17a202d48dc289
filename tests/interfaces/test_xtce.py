"""Mission database to and from XTCE (issue 14): fcp export-mdb / fcp import-mdb.

The export is checked against the OMG XTCE 1.2 schema (tests/schemas/README.md says where it comes
from), read back element by element independently of fcp's importer (lxml XPath), and round-tripped:
export then import gives the databases the mission has, as data."""
from __future__ import annotations

import copy
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xmlschema
import yaml
from elementpath.datatypes import Duration
from lxml import etree

from fcp.errors import InvalidInput
from fcp.language.mission import load_mission
from fcp.language.yaml_source import load_yaml
from fcp.interfaces.xtce_export import mission_to_xtce, split_name
from fcp.interfaces.xtce_import import read_xtce

from tests.conftest import REPO

XSD = REPO / "tests" / "schemas" / "xtce-1.2-SpaceSystem.xsd"
NS = {"x": "http://www.omg.org/spec/XTCE/20180204"}
MISSIONS = sorted(p.parent.name for p in (REPO / "procedures").glob("*/tc.yaml"))


@pytest.fixture(scope="module")
def schema():
    return xmlschema.XMLSchema(str(XSD))


def _fcp(cwd: Path, *args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fcp", *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=120)


def _raw(mission: str) -> tuple[dict, dict, dict]:
    folder = REPO / "procedures" / mission
    m = load_mission(folder)
    windows = {n: {s: (v.start_s, v.stop_s) for s, v in c.verifiers.items()} for n, c in m.commands.items()}
    return load_yaml(folder / "tc.yaml")[0], load_yaml(folder / "tm.yaml")[0], windows


def _export(mission: str, tmp_path: Path, tc=None, tm=None) -> tuple[Path, dict]:
    tc0, tm0, windows = _raw(mission)
    xml, side = mission_to_xtce(mission, tc or tc0, tm or tm0, windows)
    path = tmp_path / f"{mission}.xml"
    path.write_text(xml, encoding="utf-8")
    return path, yaml.safe_load(yaml.safe_dump(side))  # as the side file carries it


def _errors(schema, path: Path) -> list[str]:
    return [f"{e.path}: {e.reason}" for e in schema.iter_errors(str(path))]


@pytest.mark.slow
@pytest.mark.parametrize("mission", MISSIONS)
def test_export_is_valid_xtce_1_2(mission, tmp_path, schema):
    path, _ = _export(mission, tmp_path)
    assert _errors(schema, path) == []


@pytest.mark.slow
def test_the_xsd_check_catches_an_invalid_document(tmp_path, schema):
    path, _ = _export("rosetta", tmp_path)
    path.write_text(path.read_text().replace("<ValidRange ", "<ValidRangeX ", 1))
    assert _errors(schema, path) != []


@pytest.mark.slow
@pytest.mark.parametrize("mission", MISSIONS)
def test_export_then_import_gives_the_same_databases(mission, tmp_path):
    """fcp export-mdb, fcp import-mdb into a temporary procedures folder (real subprocesses), then
    the imported databases compared with the mission's as data and as loaded by fcp."""
    done = _fcp(tmp_path, "export-mdb", REPO / "procedures" / mission, "--out", "mdb.xml")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "mdb.fcp.yaml").is_file()
    done = _fcp(tmp_path, "import-mdb", "mdb.xml", "--mission", mission, "--procedures", "imported")
    assert done.returncode == 0, done.stderr
    original, imported = REPO / "procedures" / mission, tmp_path / "imported" / mission
    for name in ("tc.yaml", "tm.yaml"):
        assert load_yaml(imported / name)[0] == load_yaml(original / name)[0], name
    shutil.copy(original / "spacecraft.yaml", imported / "spacecraft.yaml")
    a, b = load_mission(original), load_mission(imported)
    assert a.commands == b.commands and a.tm == b.tm
    assert {n: c.verifiers for n, c in a.commands.items()} == {n: c.verifiers for n, c in b.commands.items()}
    assert (a.tc_history, a.tc_accepted) == (b.tc_history, b.tc_accepted)
    # the order of the databases survives too (pymdb sorts the XTCE by name)
    assert list(load_yaml(imported / "tc.yaml")[0]["commands"]) == list(load_yaml(original / "tc.yaml")[0]["commands"])


def _arg_type(root, command: str, param: str):
    """The argument type of ``param`` of the fcp command, found by XPath in the XTCE alone."""
    system, short = split_name(command)
    ss = root.xpath(f"//x:SpaceSystem[@name='{system}']", namespaces=NS)[0] if system else root
    arg = ss.xpath(f"x:CommandMetaData/x:MetaCommandSet/x:MetaCommand[@name='{short}']/x:ArgumentList/x:Argument[@name='{param}']",
                   namespaces=NS)[0]
    return ss, ss.xpath(f"x:CommandMetaData/x:ArgumentTypeSet/*[@name='{arg.get('argumentTypeRef')}']", namespaces=NS)[0]


def _scalar(ss, t):
    """(element type, dimensions) of an argument type: arrays of arrays unwound."""
    dims = []
    while etree.QName(t).localname == "ArrayArgumentType":
        for d in t.xpath("x:DimensionList/x:Dimension/x:EndingIndex", namespaces=NS):
            fixed = d.xpath("x:FixedValue", namespaces=NS)
            dims.append(int(fixed[0].text) + 1 if fixed else d.xpath("x:DynamicValue/x:ArgumentInstanceRef", namespaces=NS)[0].get("argumentRef"))
        t = ss.xpath(f"x:CommandMetaData/x:ArgumentTypeSet/*[@name='{t.get('arrayTypeRef')}']", namespaces=NS)[0]
    return t, dims


@pytest.mark.parametrize("mission, scheme", [("rosetta", "MILSTD_1750A"), ("galileo-foc", "IEEE754_1985")])
def test_float_encodings_are_xtce_float_data_encodings(mission, scheme, tmp_path):
    path, _ = _export(mission, tmp_path)
    root = etree.parse(str(path)).getroot()
    tc, _, _ = _raw(mission)
    checked = 0
    for name, cmd in tc["commands"].items():
        for p in cmd["parameters"]:
            if p["type"] != "float" or "encoding" not in p:
                continue
            ss, t = _arg_type(root, name, p["name"])
            scalar, _ = _scalar(ss, t)
            enc = scalar.xpath("x:FloatDataEncoding", namespaces=NS)[0]
            bits = "64" if p["encoding"] == "ieee754_64" else "32"
            assert (enc.get("encoding"), enc.get("sizeInBits")) == (scheme, bits), (name, p["name"])
            checked += 1
    assert checked > 10


def _golden(pattern: str) -> list[dict]:
    return [json.loads(p.read_text()) for p in sorted((REPO / "tests" / "golden").glob(pattern))]


@pytest.mark.slow
@pytest.mark.parametrize("procedure", ["FCP-AC0600", "FCP-AC0040"])
def test_rosetta_xtce_carries_every_tc_of_the_stacks(procedure, tmp_path, schema):
    """The Rosetta XTCE for the dry-run stacks of FCP-AC0600 and FCP-AC0040 (segment arrays): every
    TC of every reviewed stack is a MetaCommand with its identifier, its arguments in the stack's
    order, their encodings, array lengths (a segment array as long as nb_segments) and ranges
    holding every value sent."""
    out = tmp_path / "rosetta.xml"
    done = _fcp(tmp_path, "export-mdb", "rosetta", "--out", out)
    assert done.returncode == 0, done.stderr
    assert _errors(schema, out) == []
    root = etree.parse(str(out)).getroot()
    encodings = {"mil1750a32": ("FloatDataEncoding", "MILSTD_1750A", "32"), "uint8": ("IntegerDataEncoding", "unsigned", "8"),
                 "uint16": ("IntegerDataEncoding", "unsigned", "16"), "uint32": ("IntegerDataEncoding", "unsigned", "32")}
    stacks = _golden(f"{procedure}__*.tc_stack.json")
    assert stacks
    seen = set()
    for stack in stacks:
        for tc in stack["commands"]:
            system, short = split_name(tc["command"])
            ss = root.xpath(f"//x:SpaceSystem[@name='{system}']", namespaces=NS)[0]
            mc = ss.xpath(f"x:CommandMetaData/x:MetaCommandSet/x:MetaCommand[@name='{short}']", namespaces=NS)[0]
            assert mc.xpath("x:AliasSet/x:Alias[@nameSpace='id']/@alias", namespaces=NS) == [tc["id"]]
            names = mc.xpath("x:ArgumentList/x:Argument/@name", namespaces=NS)
            assert names == [p["name"] for p in tc["parameters"]]
            values = {p["name"]: p["value_sent"] for p in tc["parameters"]}
            for p in tc["parameters"]:
                _, t = _arg_type(root, tc["command"], p["name"])
                scalar, dims = _scalar(ss, t)
                tag, scheme, bits = encodings[p["encoding"]]
                enc = scalar.xpath(f"x:{tag}", namespaces=NS)[0]
                assert (enc.get("encoding"), enc.get("sizeInBits")) == (scheme, bits)
                sent = np.asarray(p["value_sent"], dtype=float)
                want = [values[d] if isinstance(d, str) else d for d in dims]
                assert list(sent.shape) == want, (tc["command"], p["name"], dims)
                rng = scalar.xpath("x:ValidRangeSet/x:ValidRange", namespaces=NS)
                for v in sent.ravel():
                    if rng:
                        low, high = rng[0].get("minInclusive"), rng[0].get("maxInclusive")
                        assert low is None or v >= float(low)
                        assert high is None or v <= float(high)
            seen.add(tc["id"])
    assert seen  # the procedure's TCs were all looked at
    if procedure == "FCP-AC0040":
        assert "ZAG17200" in seen  # the guidance segments upload, with its segment arrays


def test_critical_command_and_verifiers_in_xtce(tmp_path):
    path, _ = _export("rosetta", tmp_path)
    root = etree.parse(str(path)).getroot()
    mc = root.xpath("//x:SpaceSystem[@name='WOL_MGR']//x:MetaCommand[@name='switch_on']", namespaces=NS)[0]
    sig = mc.xpath("x:DefaultSignificance", namespaces=NS)[0]
    assert sig.get("consequenceLevel") == "critical" and "thruster firings" in sig.get("reasonForWarning")
    execution = mc.xpath("x:VerifierSet/x:ExecutionVerifier[@name='execution']", namespaces=NS)[0]
    cond = execution.xpath("x:BooleanExpression/x:Condition", namespaces=NS)[0]
    assert cond.xpath("x:ParameterInstanceRef/@parameterRef", namespaces=NS) == ["../AOCMS_PHASE"]
    assert cond.xpath("x:Value/text()", namespaces=NS) == ["WOLP"]
    window = execution.xpath("x:CheckWindow", namespaces=NS)[0]
    # the window's sc.flexible_mode_calibration.wol_entry_timeout, resolved from spacecraft.yaml
    timeout = load_mission(REPO / "procedures" / "rosetta").commands["WOL_MGR.switch_on"].verifiers["execution"].stop_s
    assert float(Duration.fromstring(window.get("timeToStopChecking")).seconds) == timeout
    assert float(Duration.fromstring(window.get("timeToStartChecking")).seconds) == 0.0
    assert window.get("timeWindowIsRelativeTo") == "commandRelease"
    accepted = mc.xpath("x:VerifierSet/x:AcceptedVerifier[@name='acceptance']", namespaces=NS)
    assert accepted


def test_service_and_apid_become_pus_header_assignments(tmp_path, schema):
    """A mission APID, a command's own APID and services: assigned to the PUS base command's
    arguments, read back identical (issue 14, c14b's apid and service fields)."""
    tc, tm, _ = _raw("rosetta")
    tc = copy.deepcopy(tc)
    tc = {"mission": "rosetta", "apid": 0x3A5, "commands": tc["commands"]}
    tc["commands"]["RWA_A.set_cmd_ang_mom"]["service"] = [8, 1]
    tc["commands"]["RWA_A.set_cmd_ang_mom"]["apid"] = 0x3A6
    tc["commands"]["SADE.resume_tracking"]["apid"] = 0x3A7  # no service: only the side file carries it
    path, side = _export("rosetta", tmp_path, tc=tc, tm=tm)
    assert _errors(schema, path) == []
    root = etree.parse(str(path)).getroot()
    mc = root.xpath("//x:SpaceSystem[@name='GRD_GUID']//x:MetaCommand[@name='set_segments_initialisation']", namespaces=NS)[0]
    assigned = {a.get("argumentName"): a.get("argumentValue")
                for a in mc.xpath("x:BaseMetaCommand/x:ArgumentAssignmentList/x:ArgumentAssignment", namespaces=NS)}
    assert assigned == {"pus_type": "172", "pus_subtype": "100", "ccsds_apid": str(0x3A5)}
    own = root.xpath("//x:SpaceSystem[@name='RWA_A']//x:ArgumentAssignment[@argumentName='ccsds_apid']/@argumentValue", namespaces=NS)
    assert own == [str(0x3A6)]
    tc2, tm2, _ = read_xtce(path, "rosetta", side)
    assert tc2 == tc and tm2 == tm


def test_import_without_side_file_keeps_names_types_units_ranges(tmp_path):
    tc, tm, _ = _raw("rosetta")
    path, _ = _export("rosetta", tmp_path)
    tc2, tm2, notes = read_xtce(path, "rosetta")
    assert notes == []  # every description is in the XTCE
    keep = ("name", "description", "type", "unit", "encoding", "min", "max", "values", "shape")
    for name, cmd in tc["commands"].items():
        got = tc2["commands"][name]
        assert (got["id"], got["description"], got.get("service"), got.get("critical")) == \
            (cmd["id"], cmd["description"], cmd.get("service"), cmd.get("critical"))
        assert [{k: p[k] for k in keep if k in p} for p in cmd["parameters"]] == got["parameters"]
        assert got["source"] == "mission database rosetta.xml (XTCE, fcp import-mdb)"
        for stage, v in (cmd.get("verifiers") or {}).items():
            w = got["verifiers"][stage]
            assert (w["tm"], [k for k in w if k in ("eq", "ne", "lt", "le", "gt", "ge")]) == (v["tm"], [k for k in v if k in ("eq", "ne", "lt", "le", "gt", "ge")])
    for m, d in tm["mnemonics"].items():
        assert {k: tm2["mnemonics"][m].get(k) for k in ("description", "unit", "type", "values")} == \
            {k: d.get(k) for k in ("description", "unit", "type", "values")}


FOREIGN = """<?xml version="1.0" encoding="UTF-8"?>
<SpaceSystem xmlns="http://www.omg.org/spec/XTCE/20180204" name="demo">
  <TelemetryMetaData>
    <ParameterTypeSet>
      <IntegerParameterType name="mode_t" signed="false"><UnitSet/></IntegerParameterType>
      {extra_type}
    </ParameterTypeSet>
    <ParameterSet>
      <Parameter name="MODE" parameterTypeRef="mode_t" shortDescription="Mode"/>
      {extra_parameter}
    </ParameterSet>
  </TelemetryMetaData>
  <CommandMetaData>
    <ArgumentTypeSet>
      <IntegerArgumentType name="gain_t" signed="true">
        <UnitSet><Unit>1</Unit></UnitSet>
        <IntegerDataEncoding sizeInBits="16" encoding="twosComplement"/>
        <ValidRangeSet><ValidRange minInclusive="-5" maxInclusive="5"/></ValidRangeSet>
      </IntegerArgumentType>
      <FloatArgumentType name="matrix_el"><FloatDataEncoding sizeInBits="32"/></FloatArgumentType>
      <ArrayArgumentType name="matrix_t" arrayTypeRef="{array_ref}">
        <DimensionList>
          <Dimension><StartingIndex><FixedValue>0</FixedValue></StartingIndex><EndingIndex><FixedValue>2</FixedValue></EndingIndex></Dimension>
          <Dimension><StartingIndex><FixedValue>0</FixedValue></StartingIndex><EndingIndex><FixedValue>3</FixedValue></EndingIndex></Dimension>
        </DimensionList>
      </ArrayArgumentType>
    </ArgumentTypeSet>
    <MetaCommandSet>
      <MetaCommand name="SET_GAIN">
        <ArgumentList>
          <Argument name="gain" argumentTypeRef="gain_t"/>
          <Argument name="matrix" argumentTypeRef="matrix_t"/>
        </ArgumentList>
        <VerifierSet>
          <CompleteVerifier>
            <Comparison parameterRef="MODE" value="3" comparisonOperator="&gt;="/>
            <CheckWindow timeToStopChecking="PT1M30S" timeWindowIsRelativeTo="commandRelease"/>
          </CompleteVerifier>
        </VerifierSet>
      </MetaCommand>
    </MetaCommandSet>
  </CommandMetaData>
</SpaceSystem>
"""


def _foreign(tmp_path: Path, extra_type: str = "", extra_parameter: str = "", array_ref: str = "matrix_el") -> Path:
    path = tmp_path / "demo.xml"
    path.write_text(FOREIGN.format(extra_type=extra_type, extra_parameter=extra_parameter, array_ref=array_ref))
    return path


def test_import_of_a_mission_database_written_elsewhere(tmp_path):
    """XTCE as another tool writes it: no aliases or descriptions, a multi-dimension array, a
    Comparison verifier, a window in minutes and seconds."""
    tc, tm, notes = read_xtce(_foreign(tmp_path), "demo")
    assert tc == {"mission": "demo", "commands": {"SET_GAIN": {
        "id": "SET_GAIN", "description": "SET_GAIN", "source": "mission database demo.xml (XTCE, fcp import-mdb)",
        "parameters": [
            {"name": "gain", "description": "gain", "type": "integer", "unit": "1", "encoding": "int16", "min": -5, "max": 5},
            {"name": "matrix", "description": "matrix", "type": "float", "encoding": "ieee754_32", "shape": [3, 4]}],
        "verifiers": {"completion": {"tm": "MODE", "ge": 3, "window": {"start": 0, "stop": 90}}}}}}
    assert tm == {"mission": "demo", "mnemonics": {"MODE": {"description": "Mode", "unit": "1", "type": "integer",
                                                             "source": "mission database demo.xml (XTCE, fcp import-mdb)"}}}
    assert notes == ["command SET_GAIN: no description in the XTCE, its name stands for it"]


def test_import_refuses_an_unknown_type_at_its_line(tmp_path):
    xml = _foreign(tmp_path, extra_type='<AbsoluteTimeParameterType name="time_t"/>',
                   extra_parameter='<Parameter name="OBT" parameterTypeRef="time_t"/>')
    done = _fcp(tmp_path, "import-mdb", xml, "--mission", "demo", "--procedures", "out")
    assert done.returncode == 1
    assert done.stderr.strip() == (
        f"{xml}:6: /SpaceSystem[demo]/TelemetryMetaData/ParameterTypeSet/AbsoluteTimeParameterType[time_t]: unknown type "
        "AbsoluteTimeParameterType for fcp (a TM mnemonic is a float, integer, boolean, enumerated or string parameter)")
    assert not (tmp_path / "out").exists()  # no partial output


def test_import_refuses_a_dangling_reference(tmp_path):
    xml = _foreign(tmp_path, array_ref="no_such_type")
    done = _fcp(tmp_path, "import-mdb", xml, "--mission", "demo", "--procedures", "out")
    assert done.returncode == 1
    assert done.stderr.strip() == (
        f"{xml}:21: /SpaceSystem[demo]/CommandMetaData/ArgumentTypeSet/ArrayArgumentType[matrix_t]: "
        "arrayTypeRef 'no_such_type' names no argument type of this file")
    assert not (tmp_path / "out").exists()


def test_import_refuses_malformed_xml(tmp_path):
    path, _ = _export("rosetta", tmp_path)
    text = path.read_text()
    path.write_text(text[: len(text) // 2])  # truncated
    done = _fcp(tmp_path, "import-mdb", path, "--mission", "rosetta", "--procedures", "out")
    assert done.returncode == 1
    first = done.stderr.splitlines()[0]
    assert first.startswith(f"{path}:") and ": malformed XML: " in first
    assert "Hint: the file must be an XTCE document" in done.stderr
    assert not (tmp_path / "out").exists()


def test_import_never_overwrites_a_mission_without_force(tmp_path):
    xml = _foreign(tmp_path)
    mission = tmp_path / "procedures" / "demo"
    mission.mkdir(parents=True)
    (mission / "tc.yaml").write_text("mission: demo\ncommands: {}\n")
    done = _fcp(tmp_path, "import-mdb", xml, "--mission", "demo")
    assert done.returncode == 1
    assert done.stderr.strip() == (f"{Path('procedures/demo/tc.yaml')}: mission demo has its databases already: "
                                   "give --force to replace tc.yaml and tm.yaml")
    assert (mission / "tc.yaml").read_text() == "mission: demo\ncommands: {}\n"
    done = _fcp(tmp_path, "import-mdb", xml, "--mission", "demo", "--force")
    assert done.returncode == 0, done.stderr
    assert "SET_GAIN" in load_yaml(mission / "tc.yaml")[0]["commands"]
    assert sorted(p.name for p in (tmp_path / "procedures").iterdir()) == ["demo"]  # no temporary folder left


def test_export_never_overwrites_without_force(tmp_path):
    (tmp_path / "rosetta.xml").write_text("keep")
    done = _fcp(tmp_path, "export-mdb", "rosetta", "--out", "rosetta.xml")
    assert done.returncode == 1
    assert done.stderr.strip() == "rosetta.xml: exists already: give another --out, or --force to replace it"
    assert (tmp_path / "rosetta.xml").read_text() == "keep"
    assert not (tmp_path / "rosetta.fcp.yaml").exists()


@pytest.mark.slow
def test_import_with_force_replaces_the_databases_of_a_working_mission(tmp_path):
    """Into a copy of the Rosetta folder (spacecraft.yaml and procedures kept): the verifiers are
    checked against its spacecraft database, and the procedures still validate afterwards."""
    site = tmp_path / "procedures"
    shutil.copytree(REPO / "procedures" / "rosetta", site / "rosetta")
    done = _fcp(tmp_path, "export-mdb", "rosetta", "--out", "rosetta.xml")
    assert done.returncode == 0, done.stderr
    before = {n: (site / "rosetta" / n).read_bytes() for n in ("spacecraft.yaml", "FCP-AC0600.yaml")}
    done = _fcp(tmp_path, "import-mdb", "rosetta.xml", "--mission", "rosetta", "--force")
    assert done.returncode == 0, done.stderr
    assert {n: (site / "rosetta" / n).read_bytes() for n in before} == before
    for name in ("tc.yaml", "tm.yaml"):
        assert load_yaml(site / "rosetta" / name)[0] == load_yaml(REPO / "procedures" / "rosetta" / name)[0]
    done = _fcp(tmp_path, "validate", site / "rosetta" / "FCP-AC0600.yaml", site / "rosetta" / "FCP-AC0040.yaml")
    assert done.returncode == 0, done.stdout + done.stderr
    assert sorted(p.name for p in site.iterdir()) == ["rosetta"]


def test_every_verifier_stage_and_comparison_round_trips(tmp_path, schema):
    """Five stages, five comparisons, a window in minutes and the fcp policies: valid XTCE (one
    AcceptedVerifier, three named ExecutionVerifiers, one CompleteVerifier), identical back with the
    side file, the windows in seconds without it."""
    tc, tm, windows = _raw("rosetta")
    tc = copy.deepcopy(tc)
    tc["commands"]["SADE.rotate_and_hold"]["verifiers"] = {
        "acceptance": {"tm": "TC_ACCEPTED", "eq": "ZAS00410", "window": {"stop": 10}},
        "start": {"tm": "NACW0P00", "lt": 0.1, "window": {"start": 1, "stop": {"value": 2, "unit": "min"}}, "on_fail": {"retry": 2}},
        "progress": {"tm": "NACW0P01", "ge": -0.5, "window": {"stop": 30}, "on_fail": "continue"},
        "execution": {"tm": "RCS_ORB_STATUS", "ne": "ON", "window": {"stop": 30}},
        "completion": {"tm": "NACW0P02", "le": 0.2, "window": {"start": 5, "stop": 40}, "source": "test"}}
    xml, side = mission_to_xtce("rosetta", tc, tm, windows)
    path = tmp_path / "v.xml"
    path.write_text(xml)
    assert _errors(schema, path) == []
    root = etree.parse(str(path)).getroot()
    vset = root.xpath("//x:SpaceSystem[@name='SADE']//x:MetaCommand[@name='rotate_and_hold']/x:VerifierSet/*", namespaces=NS)
    assert [(etree.QName(v).localname, v.get("name")) for v in vset] == [
        ("AcceptedVerifier", "acceptance"), ("ExecutionVerifier", "start"), ("ExecutionVerifier", "progress"),
        ("ExecutionVerifier", "execution"), ("CompleteVerifier", "completion")]
    assert read_xtce(path, "rosetta", yaml.safe_load(yaml.safe_dump(side)))[0] == tc
    bare = read_xtce(path, "rosetta")[0]["commands"]["SADE.rotate_and_hold"]["verifiers"]
    assert bare["start"] == {"tm": "NACW0P00", "lt": 0.1, "window": {"start": 1, "stop": 120}}
    assert bare["execution"] == {"tm": "RCS_ORB_STATUS", "ne": "ON", "window": {"start": 0, "stop": 30}}


def test_a_free_array_without_count_gets_a_count_argument_fcp_removes_on_import(tmp_path):
    """Galileo's AOCS.slew_x angles ([null], no nb_segments): XTCE arrays need a length, so the
    export adds angles_count before it; the side file names it and the import drops it."""
    path, side = _export("galileo-foc", tmp_path)
    root = etree.parse(str(path)).getroot()
    names = root.xpath("//x:SpaceSystem[@name='AOCS']//x:MetaCommand[@name='slew_x']/x:ArgumentList/x:Argument/@name", namespaces=NS)
    assert names == ["angles_count", "angles"]
    ss, t = _arg_type(root, "AOCS.slew_x", "angles")
    assert _scalar(ss, t)[1] == ["angles_count"]
    assert side["commands"]["AOCS.slew_x"]["count_arguments"] == ["angles_count"]
    params = read_xtce(path, "galileo-foc", side)[0]["commands"]["AOCS.slew_x"]["parameters"]
    assert [p["name"] for p in params] == ["angles"] and params[0]["shape"] == [None]


def test_export_refuses_names_xtce_cannot_hold():
    tc = {"mission": "m", "commands": {n: {"id": "X", "description": "d", "source": "s", "parameters": []}
                                       for n in ("A B.c", "A.B.c", "pus_tc")}}
    with pytest.raises(InvalidInput) as exc:
        mission_to_xtce("m", tc, {"mission": "m", "mnemonics": {}})
    assert str(exc.value) == ("tc.yaml: command A B.c: XTCE names hold no ' ' (only the '.' of SUBSYSTEM.command)\n"
                              "tc.yaml: command A.B.c: XTCE names hold no '.': one level SUBSYSTEM.command only\n"
                              "tc.yaml: command pus_tc: the name is the PUS base command of the export; rename it")
