"""``fcp validate``: every class of mistake a procedure author makes, reported at file:line:col.

Each bad procedure is a small text mutation of one minimal valid procedure on the Rosetta databases
(:func:`procedure_text`).  Every test asserts the whole message of every problem; the expected
position is computed from the text (:func:`where`), never copied from the output.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from fcp.cli.app import cli
from fcp.errors import InvalidInput, Problem
from fcp.language.expressions import RUNTIME_HELPERS
from fcp.language.mission import load_mission
from fcp.language.procedure import load_procedure
from fcp.resources import data_dir
from fcp.language.schema_check import STEP_KINDS

REPO = Path(__file__).resolve().parents[2]
ROSETTA = data_dir("procedures") / "rosetta"  # the databases of any procedure with mission: rosetta
HELPERS = ", ".join(sorted(RUNTIME_HELPERS))  # listed in messages about names and calls

HEADER = """\
id: FCP-AC9001
title: Minimal procedure for validation tests
version: "1.0"
mission: rosetta
purpose: One computation, one hold check and one TC on the Rosetta databases.
parameters:
  delta_h_sc:
    type: vector3
    unit: N.m.s
    default: [0, 0, 1]
    description: Wheel momentum variation in the spacecraft frame
  slew_angle:
    type: number
    unit: deg
    default: 10
    description: A parameter in degrees
telemetry:
  h_rw_init:
    mnemonics: [NACW0G06, NACW0G0I, NACW0G0U]
    snapshot: latest
    description: Wheel angular momentum before the off-loading
phases:
  preparation:
"""
DH = """\
    - id: dh
      compute: flexible_modes.wheel_momentum_variation
      with:
        delta_h_sc: params.delta_h_sc
        sc_to_rw: sc.rwa.sc_to_rw
"""
CHECK = """\
    - id: one_cycle
      check:
        value: max(abs(steps.dh.delta_h_rw))
        le: sc.rwa.max_delta_h_per_offloading
      severity: hold
"""
H_REF = """\
    - id: h_ref
      define:
        h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw
"""
TC = """\
    - tc: RWA_A.set_cmd_ang_mom
      with: {ang_mom: "steps.h_ref.h_rw_ref[0]"}
"""
STEPS = (DH, CHECK, H_REF, TC)


def procedure_text(steps=STEPS) -> str:
    """A minimal valid procedure: wheel momentum variation from a vector3 parameter in N.m.s and
    sc.rwa.sc_to_rw, a hold check, a define from TM, and a TC bound to an output element."""
    return HEADER + "".join(steps)


def mutate(text: str, old: str, new: str) -> str:
    """``text`` with the one occurrence of ``old`` replaced by ``new``."""
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "FCP-AC9001.yaml"  # a procedure's file is named after its id
    path.write_text(text, encoding="utf-8")
    return path


def where(path: Path, text: str, fragment: str, occurrence: int = 0) -> str:
    """``file:line:col`` of the start of ``fragment`` (its ``occurrence``-th match) in ``text``."""
    start = -1
    for _ in range(occurrence + 1):
        start = text.index(fragment, start + 1)
    line = text.count("\n", 0, start) + 1
    col = start - text.rfind("\n", 0, start)
    return f"{path}:{line}:{col}"


def problems(path: Path) -> list[str]:
    """Every problem ``load_procedure`` reports for ``path``, as printed."""
    with pytest.raises(InvalidInput) as caught:
        load_procedure(path)
    assert all(isinstance(p, Problem) for p in caught.value.problems)
    return [str(p) for p in caught.value.problems]


def check(tmp_path: Path, text: str, *expected: tuple[str, str] | tuple[str, int, str]) -> None:
    """Validate ``text``; assert exactly the problems ``(fragment[, occurrence], message)``, in order."""
    path = write(tmp_path, text)
    wanted = []
    for item in expected:
        fragment, message = item[0], item[-1]
        occurrence = item[1] if len(item) == 3 else 0
        wanted.append(f"{where(path, text, fragment, occurrence)}: {message}")
    assert problems(path) == wanted


# ------------------------------------------------------------------------------------------------
def test_minimal_procedure_is_valid(tmp_path):
    procedure = load_procedure(write(tmp_path, procedure_text()))
    assert procedure.id == "FCP-AC9001"
    assert [(s.id, s.kind) for s in procedure.steps] == [
        ("dh", "compute"), ("one_cycle", "check"), ("h_ref", "define"), ("RWA_A.set_cmd_ang_mom", "tc")]
    assert procedure.mission.files["tc"] == ROSETTA / "tc.yaml"


def test_where_counts_lines_and_columns_from_one():
    text = "a: 1\nbb: {c: 2}\n"
    assert where(Path("f.yaml"), text, "a:") == "f.yaml:1:1"
    assert where(Path("f.yaml"), text, "c: 2") == "f.yaml:2:6"


# -- 1. schema ----------------------------------------------------------------------------------
@pytest.mark.parametrize("old,new,fragment,message", [
    pytest.param("      severity: hold", "      severty: hold", "severty:",
                 "unknown key 'severty' in phases.preparation[1]; did you mean 'severity'?", id="unknown-step-key"),
    pytest.param('version: "1.0"', "version: 1.0", "1.0",
                 "version: expected string, found a number 1.0: put the value in quotes", id="wrong-type"),
    pytest.param("      severity: hold", "      severity: stop", "stop",
                 "phases.preparation[1].severity: expected one of hold, warn, found a string 'stop'", id="bad-enum"),
    pytest.param("    - id: one_cycle\n", "    - id: one_cycle\n      manual: Check it by hand\n", "manual:",
                 "phases.preparation[1]: a step has exactly one kind, found both 'check' and 'manual': split it into two steps",
                 id="two-kinds"),
    pytest.param("    - id: one_cycle", "    - id: One-Cycle", "One-Cycle",
                 "phases.preparation[1].id: a string 'One-Cycle' is not lower_snake_case (letters, digits, _; starting with a letter)",
                 id="bad-step-id"),
    pytest.param("id: FCP-AC9001", "id: FCP-9001", "FCP-9001",
                 "id: a string 'FCP-9001' is not an FCP identifier such as FCP-AC0600", id="bad-procedure-id"),
    pytest.param("      compute: flexible_modes.wheel_momentum_variation", "      compute: wheel_momentum_variation",
                 "wheel_momentum_variation",
                 "phases.preparation[0].compute: a string 'wheel_momentum_variation' is not module.function, "
                 "e.g. flexible_modes.wheel_momentum_variation", id="bad-algorithm-name"),
])
def test_schema_violation(tmp_path, old, new, fragment, message):
    check(tmp_path, mutate(procedure_text(), old, new), (fragment, message))


def test_schema_missing_required_key_points_at_the_document(tmp_path):
    text = mutate(procedure_text(), "title: Minimal procedure for validation tests\n", "")
    check(tmp_path, text, ("id:", "the document: missing required key 'title'"))


def test_schema_step_without_kind(tmp_path):
    text = procedure_text((DH, "    - id: nothing\n      title: A step that does nothing\n", CHECK, H_REF, TC))
    check(tmp_path, text, ("id: nothing", f"phases.preparation[1]: a step needs one of {', '.join(STEP_KINDS)}; "
                                          "found keys id, title"))


# -- 2. duplicate step ids -------------------------------------------------------------------------
def test_duplicate_step_id(tmp_path):
    text = mutate(procedure_text(), "    - id: one_cycle", "    - id: dh")
    path = write(tmp_path, text)
    first = where(path, text, "id: dh")  # file:line:col of the first one
    check(tmp_path, text, ("id: dh", 1, f"duplicate step id 'dh': also the id of the step at {first}; step ids must be unique"))


# -- 3. references ---------------------------------------------------------------------------------
# the entries of sc.rwa the message lists, read from the database rather than copied
SC_RWA = ", ".join(sorted(path[-1] for path in load_mission(ROSETTA).sc_entries if path[:-1] == ("rwa",)))


@pytest.mark.parametrize("old,new,message", [
    pytest.param("max(abs(steps.dh.delta_h_rw))", "max(abs(steps.dhh.delta_h_rw))",
                 "check 'one_cycle' value: unknown step 'steps.dhh' (did you mean 'dh'?)", id="step"),
    pytest.param("max(abs(steps.dh.delta_h_rw))", "max(abs(steps.dh.delta_h_rx))",
                 "check 'one_cycle' value: step 'dh' has no output 'delta_h_rx' (did you mean 'delta_h_rw'?); "
                 "its outputs are delta_h_rw", id="step-output"),
    pytest.param("params.delta_h_sc", "params.delta_hsc",
                 "step 'dh' (flexible_modes.wheel_momentum_variation) input 'delta_h_sc': unknown parameter "
                 "'params.delta_hsc' (did you mean 'delta_h_sc'?): declare it under parameters:", id="param"),
    pytest.param("tm.h_rw_init", "tm.h_rw_int",
                 "step 'h_ref' define 'h_rw_ref': unknown telemetry item 'tm.h_rw_int' (did you mean 'h_rw_init'?): "
                 "declare it under telemetry:", id="tm"),
    pytest.param("sc.rwa.sc_to_rw", "sc.rwa.sc_to_rwa",
                 "step 'dh' (flexible_modes.wheel_momentum_variation) input 'sc_to_rw': unknown spacecraft entry "
                 f"'sc.rwa.sc_to_rwa' (did you mean 'sc_to_rw'?): sc.rwa has {SC_RWA} ({ROSETTA / 'spacecraft.yaml'})",
                 id="sc-entry"),
])
def test_unknown_reference(tmp_path, old, new, message):
    check(tmp_path, mutate(procedure_text(), old, new), (new, message))


# -- 4. use before produced --------------------------------------------------------------------------
def test_step_output_used_before_the_step_produces_it(tmp_path):
    text = procedure_text((CHECK, DH, H_REF, TC))
    path = write(tmp_path, text)
    dh_at = where(path, text, "- id: dh").rsplit(":", 1)[0]
    check(tmp_path, text, ("max(abs(", "check 'one_cycle' value: steps.dh.delta_h_rw is used before step 'dh' "
                                       f"produces it (step 'dh' is at {dh_at}): move the step earlier"))


# -- 5. algorithm not registered ---------------------------------------------------------------------
def test_algorithm_not_registered_is_reported_once(tmp_path):
    # the later uses of steps.dh are not reported: its outputs are unknown, not missing
    text = mutate(procedure_text(), "flexible_modes.wheel_momentum_variation", "flexible_modes.wheel_momentum_variations")
    check(tmp_path, text, ("flexible_modes.", "step 'dh': algorithm 'flexible_modes.wheel_momentum_variations' is not "
                                              "registered (did you mean 'flexible_modes.wheel_momentum_variation'?); "
                                              "see 'fcp algorithms'"))


# -- 6. algorithm inputs ---------------------------------------------------------------------------
def test_missing_algorithm_input(tmp_path):
    text = mutate(procedure_text(), "        sc_to_rw: sc.rwa.sc_to_rw\n", "")
    check(tmp_path, text, ("id: dh", "step 'dh' (flexible_modes.wheel_momentum_variation): missing input 'sc_to_rw' "
                                     "(M_SC->RW, S/C frame to wheel frame (RWA A, B, C), (3, 3) in 1)"))


def test_unknown_algorithm_input(tmp_path):
    text = mutate(procedure_text(), "        sc_to_rw: sc.rwa.sc_to_rw\n",
                  "        sc_to_rw: sc.rwa.sc_to_rw\n        sc_to_wr: sc.rwa.sc_to_rw\n")
    check(tmp_path, text, ("sc_to_wr:", "step 'dh' (flexible_modes.wheel_momentum_variation): unknown input 'sc_to_wr' "
                                        "(did you mean 'sc_to_rw'?); inputs are delta_h_sc, sc_to_rw"))


# -- 7. units --------------------------------------------------------------------------------------
def test_deg_parameter_bound_to_an_input_in_nms(tmp_path):
    text = mutate(procedure_text(), '"steps.h_ref.h_rw_ref[0]"', "params.slew_angle")
    check(tmp_path, text, ("params.slew_angle", "TC RWA_A.set_cmd_ang_mom parameter 'ang_mom': unit mismatch: "
                                                "expected N.m.s, found deg"))


def test_deg_value_where_rad_is_expected_suggests_rad(tmp_path):
    limit_in_rad = "    - id: small_slew\n      check: {value: params.slew_angle, le: {value: 0.5, unit: rad}}\n"
    value_in_rad = "    - id: small_slew_rad\n      check: {value: params.slew_angle, le: 0.25, unit: rad}\n"
    expression = "    - id: s\n      define: {c: sin(params.slew_angle)}\n"
    text = procedure_text(STEPS + (limit_in_rad, value_in_rad, expression))
    check(tmp_path, text,
          ("{value: 0.5", "check 'small_slew': the value is in deg but the limit in rad "
                          "(convert the limit explicitly with deg(...))"),
          ("0.25", "check 'small_slew_rad': the value is in deg but the limit in rad "
                         "(convert the limit explicitly with deg(...))"),
          ("rad}", 1, "check 'small_slew_rad': unit rad given, but the value is in deg "
                            "(convert the value explicitly with rad(...))"),
          ("sin(", "step 's' define 'c': sin() needs rad or 1, got deg: convert with rad(...)"))


def test_same_dimension_other_unit_says_the_factor_not_rad_deg(tmp_path):
    # 40 mN.m.s is 0.04 N.m.s: inside [-37.8, 37.8] N.m.s, so only the unit is reported
    text = mutate(procedure_text(), '"steps.h_ref.h_rw_ref[0]"', "{value: 40, unit: mN.m.s}")
    check(tmp_path, text, ("{value: 40", "TC RWA_A.set_cmd_ang_mom parameter 'ang_mom': unit mismatch: expected N.m.s, "
                                         "found mN.m.s (1 mN.m.s = 0.001 N.m.s: state the value in N.m.s)"))


def test_rad_per_second_is_not_hertz(tmp_path):
    step = "    - id: window\n      compute: flexible_modes.damping_time_window\n" \
           "      with: {xi_th: 0.01, f_est: {value: 1.0, unit: rad/s}}\n"
    check(tmp_path, procedure_text(STEPS + (step,)),
          ("{value: 1.0", "step 'window' (flexible_modes.damping_time_window) input 'f_est': unit mismatch: "
                          "expected Hz, found rad/s"))


@pytest.mark.parametrize("old,new,what,unit", [
    pytest.param("params.delta_h_sc", "[0, 1, 0]",
                 "step 'dh' (flexible_modes.wheel_momentum_variation) input 'delta_h_sc'", "N.m.s", id="algorithm"),
    pytest.param('"steps.h_ref.h_rw_ref[0]"', "3.5", "TC RWA_A.set_cmd_ang_mom parameter 'ang_mom'", "N.m.s", id="tc"),
])
def test_bare_number_for_an_input_with_a_unit(tmp_path, old, new, what, unit):
    check(tmp_path, mutate(procedure_text(), old, new),
          (new, f"{what}: a bare number for an input in {unit}: write {{value: ..., unit: {unit}}} "
                f"(or q(x, '{unit}') in an expression) so the unit is stated"))


# -- 8. TC database ------------------------------------------------------------------------------
TC_PARAM = "TC RWA_A.set_cmd_ang_mom parameter 'ang_mom'"


def test_unknown_tc(tmp_path):
    text = mutate(procedure_text(), "tc: RWA_A.set_cmd_ang_mom", "tc: RWA_D.set_cmd_ang_mom")
    check(tmp_path, text, ("RWA_D", f"unknown TC 'RWA_D.set_cmd_ang_mom' (did you mean 'RWA_C.set_cmd_ang_mom'?) "
                                    f"(not in {ROSETTA / 'tc.yaml'})"))


@pytest.mark.parametrize("binding,found", [
    pytest.param("true", "a boolean", id="boolean"),
    pytest.param("\"'fast'\"", "a string", id="string"),
])
def test_tc_parameter_of_the_wrong_type(tmp_path, binding, found):
    text = mutate(procedure_text(), '"steps.h_ref.h_rw_ref[0]"', binding)
    check(tmp_path, text, (binding, f"{TC_PARAM}: expected a number in N.m.s, found {found}"))


@pytest.mark.parametrize("value", ["40.0", "-37.9"])
def test_tc_parameter_literal_outside_its_range(tmp_path, value):
    text = mutate(procedure_text(), '"steps.h_ref.h_rw_ref[0]"', f"{{value: {value}, unit: N.m.s}}")
    check(tmp_path, text, ("{value:", f"{TC_PARAM}: {value} is outside its range [-37.8, 37.8] N.m.s"))


def test_tc_parameter_at_its_range_limit_is_valid(tmp_path):
    load_procedure(write(tmp_path, mutate(procedure_text(), '"steps.h_ref.h_rw_ref[0]"', "{value: -37.8, unit: N.m.s}")))


def test_unknown_and_missing_tc_parameter(tmp_path):
    text = mutate(procedure_text(), 'with: {ang_mom: "steps', 'with: {ang_mon: "steps')
    check(tmp_path, text,
          ("tc: RWA_A", "TC RWA_A.set_cmd_ang_mom: missing parameter 'ang_mom' (Reference angular momentum of RWA A "
                    "(wheel frame), N.m.s)"),
          ("ang_mon", "TC RWA_A.set_cmd_ang_mom: unknown parameter 'ang_mon' (did you mean 'ang_mom'?); "
                      "parameters are ang_mom"))


# -- 9. shapes -------------------------------------------------------------------------------------
@pytest.mark.parametrize("old,new,message", [
    pytest.param("params.delta_h_sc", "{value: 1.0, unit: N.m.s}",
                 "step 'dh' (flexible_modes.wheel_momentum_variation) input 'delta_h_sc': expected shape (3,), "
                 "found a scalar", id="scalar-for-vector"),
    pytest.param('"steps.h_ref.h_rw_ref[0]"', "steps.h_ref.h_rw_ref",
                 f"{TC_PARAM}: expected a scalar, found shape (3,)", id="vector-for-scalar"),
    pytest.param('"steps.h_ref.h_rw_ref[0]"', '"steps.h_ref.h_rw_ref[3]"',
                 f"{TC_PARAM}: index 3 is out of range for an array of shape (3,)", id="index-out-of-range"),
])
def test_wrong_shape(tmp_path, old, new, message):
    check(tmp_path, mutate(procedure_text(), old, new), (new, message))


def test_shapes_that_cannot_combine(tmp_path):
    text = mutate(procedure_text(), "tm.h_rw_init + steps.dh.delta_h_rw", "tm.h_rw_init + params.delta_h_sc[0:2] + [1, 2]")
    check(tmp_path, text, ("tm.h_rw_init +", "step 'h_ref' define 'h_rw_ref': '+' combines shapes (3,) and (2,)"))


# -- 10. expressions -------------------------------------------------------------------------------
CHECK_VALUE = "check 'one_cycle' value"


@pytest.mark.parametrize("new,message", [
    pytest.param("max(abs(steps.dh.delta_h_rw)", "invalid expression 'max(abs(steps.dh.delta_h_rw)': "
                                                 "unexpected end of the expression, expected ','", id="syntax"),
    pytest.param("max(abs(steps.dh.delta_h_rw)) 2", "unexpected text after the expression: '2'", id="trailing-text"),
    pytest.param("max(steps.dh.delta_h_rw|abs)", "filters ('|abs') are not available: use the helper functions, "
                                                 "e.g. abs(x)", id="filter"),
    pytest.param("max(abs(steps.dh.delta_h_rw.tofile))",
                 "'.tofile' is not available on a value (array of shape (3,) in N.m.s): '.' reaches only the entries "
                 "of params, sc, tm and steps (use [index] for array elements)", id="attribute-of-an-array"),
    pytest.param("params.slew_angle.__class__",
                 "'.__class__' is not available on a value (scalar in deg): '.' reaches only the entries "
                 "of params, sc, tm and steps (use [index] for array elements)", id="dunder-attribute"),
    pytest.param("max(abs(step.dh.delta_h_rw))",
                 f"unknown name 'step' (did you mean 'steps'?): expressions reach params, sc, tm, steps and the "
                 f"helpers ({HELPERS})", id="unknown-name"),
    pytest.param("maximum(abs(steps.dh.delta_h_rw))",
                 f"'maximum()' is not a helper function (did you mean 'max'?): the helpers are {HELPERS}",
                 id="not-a-helper"),
    pytest.param("max(abs(steps.dh.delta_h_rw)) if true", "a conditional expression needs an else branch",
                 id="if-without-else"),
])
def test_invalid_expression(tmp_path, new, message):
    text = mutate(procedure_text(), "max(abs(steps.dh.delta_h_rw))", new)
    check(tmp_path, text, (new, f"{CHECK_VALUE}: {message}"))


def test_check_against_an_impossible_enum_value(tmp_path):
    text = mutate(procedure_text(), "parameters:\n", "parameters:\n  mode:\n    type: enum\n"
                  "    values: [out_of_plane, in_plane, torsion]\n    description: Mode family\n")
    steps = ("    - id: is_torsion\n      check: {value: params.mode, eq: \"'torsoin'\"}\n",
             "    - id: t\n      define: {x: \"params.mode == 'inplane'\"}\n")
    text = text + "".join(steps)
    check(tmp_path, text,
          ("\"'torsoin'\"", "check 'is_torsion': the value is never 'torsoin': expected one of out_of_plane, "
                            "in_plane, torsion"),
          ("\"params.mode ==", "step 't' define 'x': 'inplane' is never a value here: expected one of out_of_plane, "
                               "in_plane, torsion"))


# -- 11. YAML ------------------------------------------------------------------------------------
def test_yaml_syntax_error_points_at_the_error(tmp_path):
    text = mutate(procedure_text(), "purpose: One computation, one", "purpose: One computation: one")
    check(tmp_path, text, (": one", "invalid YAML: mapping values are not allowed here"))


def test_yaml_unclosed_flow_mapping_says_where_it_was_opened(tmp_path):
    text = mutate(procedure_text(), '"steps.h_ref.h_rw_ref[0]"}', '"steps.h_ref.h_rw_ref[0]"')
    path = write(tmp_path, text)
    opened = where(path, text, "{ang_mom").split(":")[-2:]
    end = f"{path}:{text.count(chr(10)) + 1}:1"  # the end of the file, where PyYAML notices it
    assert problems(path) == [f"{end}: invalid YAML: while parsing a flow mapping (started at line {opened[0]}, "
                              f"column {opened[1]}), expected ',' or '}}', but got '<stream end>'"]


def test_yaml_bad_indentation(tmp_path):
    text = mutate(procedure_text(), "        sc_to_rw: sc.rwa.sc_to_rw\n",
                  "        sc_to_rw: sc.rwa.sc_to_rw\n       title: misaligned\n")
    check(tmp_path, text, ("title: misaligned", "invalid YAML: while parsing a block mapping, expected <block end>, "
                                                "but found '<block mapping start>': check the indentation of this line"))


def test_yaml_duplicate_keys_are_all_reported(tmp_path):
    text = mutate(procedure_text(), "      severity: hold\n", "      severity: hold\n      severity: warn\n")
    text = mutate(text, 'version: "1.0"\n', 'version: "1.0"\nversion: "1.1"\n')
    path = write(tmp_path, text)
    version_line = where(path, text, "version:").split(":")[-2]
    severity_line = where(path, text, "severity:").split(":")[-2]
    check(tmp_path, text,
          ("version: \"1.1\"", f"duplicate key 'version' (first defined at line {version_line}): remove one of them"),
          ("severity: warn", f"duplicate key 'severity' (first defined at line {severity_line}): remove one of them"))


def test_yaml_1_1_booleans_stay_strings(tmp_path):
    # YAML 1.1 would read ON as true; the TM value ON must stay the string 'ON'
    step = "    - id: rcs_on\n      verify: {tm: RCS_ORB_STATUS, eq: ON, within: {value: 1, unit: s}}\n"
    procedure = load_procedure(write(tmp_path, procedure_text(STEPS + (step,))))
    assert procedure.step("rcs_on").spec["verify"]["eq"] == "ON"


# -- 12. every mistake at once -----------------------------------------------------------------------
def test_every_static_mistake_is_reported_at_once_in_line_order(tmp_path):
    text = procedure_text(STEPS + ("    - id: dh\n      manual: A second step named dh\n",))
    for old, new in [("tc: RWA_A", "tc: RWA_D"), ("tm.h_rw_init", "tm.h_rw_int"),
                     ("params.delta_h_sc", "params.delta_hsc"), ("abs(steps.dh.delta_h_rw)", "steps.dh.delta_h_rw|abs")]:
        text = mutate(text, old, new)
    path = write(tmp_path, text)
    first_dh = where(path, text, "id: dh")
    check(tmp_path, text,
          ("params.delta_hsc", "step 'dh' (flexible_modes.wheel_momentum_variation) input 'delta_h_sc': unknown "
                               "parameter 'params.delta_hsc' (did you mean 'delta_h_sc'?): declare it under parameters:"),
          ("max(steps", f"{CHECK_VALUE}: filters ('|abs') are not available: use the helper functions, e.g. abs(x)"),
          ("tm.h_rw_int", "step 'h_ref' define 'h_rw_ref': unknown telemetry item 'tm.h_rw_int' (did you mean "
                          "'h_rw_init'?): declare it under telemetry:"),
          ("RWA_D", f"unknown TC 'RWA_D.set_cmd_ang_mom' (did you mean 'RWA_C.set_cmd_ang_mom'?) "
                    f"(not in {ROSETTA / 'tc.yaml'})"),
          ("id: dh", 1, f"duplicate step id 'dh': also the id of the step at {first_dh}; step ids must be unique"))


def test_every_schema_mistake_is_reported_at_once_in_line_order(tmp_path):
    text = procedure_text()
    for old, new in [('version: "1.0"', "version: 1.0"), ("      severity: hold", "      severty: hold"),
                     ("    - id: one_cycle", "    - id: One-Cycle")]:
        text = mutate(text, old, new)
    check(tmp_path, text,
          ("1.0", "version: expected string, found a number 1.0: put the value in quotes"),
          ("One-Cycle", "phases.preparation[1].id: a string 'One-Cycle' is not lower_snake_case "
                        "(letters, digits, _; starting with a letter)"),
          ("severty", "unknown key 'severty' in phases.preparation[1]; did you mean 'severity'?"))


def test_problems_on_one_line_are_ordered_by_column(tmp_path):
    text = mutate(procedure_text(), '{ang_mom: "steps.h_ref.h_rw_ref[0]"}', "{ang_mom: true, ang_mon: 1}")
    check(tmp_path, text,
          ("true", f"{TC_PARAM}: expected a number in N.m.s, found a boolean"),
          ("ang_mon", "TC RWA_A.set_cmd_ang_mom: unknown parameter 'ang_mon' (did you mean 'ang_mom'?); "
                      "parameters are ang_mom"))


# -- CLI -----------------------------------------------------------------------------------------------
def test_cli_validate_bad_file_prints_every_problem_and_exits_1(tmp_path):
    text = mutate(mutate(procedure_text(), "tc: RWA_A", "tc: RWA_D"), "tm.h_rw_init", "tm.h_rw_int")
    path = write(tmp_path, text)
    result = CliRunner().invoke(cli, ["validate", str(path)], catch_exceptions=False)
    assert result.exit_code == 1
    assert "Traceback" not in result.output
    lines = result.output.splitlines()
    assert lines == [*problems(path), "0 of 1 procedures valid"]
    assert all(re.match(rf"{re.escape(str(path))}:\d+:\d+: ", line) for line in lines[:-1])
    assert len(lines) == 3


def test_cli_validate_invalid_yaml_exits_1_without_traceback(tmp_path):
    path = write(tmp_path, "id: [FCP-AC9001\n")
    result = CliRunner().invoke(cli, ["validate", str(path)], catch_exceptions=False)
    assert result.exit_code == 1
    assert result.output == (f"{path}:2:1: invalid YAML: while parsing a flow sequence (started at line 1, "
                             "column 5), expected ',' or ']', but got '<stream end>'\n0 of 1 procedures valid\n")


def test_cli_validate_good_and_bad_files_reports_both(tmp_path):
    good = tmp_path / "good" / "FCP-AC9001.yaml"
    good.parent.mkdir()
    good.write_text(procedure_text(), encoding="utf-8")
    bad = write(tmp_path, mutate(procedure_text(), "tc: RWA_A", "tc: RWA_D"))
    result = CliRunner().invoke(cli, ["validate", str(good), str(bad)], catch_exceptions=False)
    assert result.exit_code == 1
    assert result.output.splitlines() == [f"{good}: ok (FCP-AC9001 issue 1.0, 4 steps)", *problems(bad),
                                          "1 of 2 procedures valid"]


def test_cli_validate_the_repository_procedures_exits_0(monkeypatch):
    monkeypatch.chdir(REPO)
    result = CliRunner().invoke(cli, ["validate", "procedures/"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    assert "procedures/rosetta/FCP-AC0600.yaml: ok (FCP-AC0600 issue 1.0, " in result.output
    databases = {"spacecraft.yaml", "tc.yaml", "tm.yaml", "packets.yaml"}
    count = sum(1 for p in (REPO / "procedures").rglob("*.yaml") if p.name not in databases)
    assert result.output.splitlines()[-1] == f"{count} of {count} procedures valid"


def test_unknown_keys_and_static_mistakes_are_reported_together(tmp_path):
    # a typo of an optional key leaves the structure intact: the static checks still run
    path = tmp_path / "FCP-AC9999.yaml"
    path.write_text(
        "id: FCP-AC9999\ntitle: t\nversion: \"1\"\nmission: rosetta\npurpose: p\n"
        "parameters:\n  h: {type: vector3, unit: deg, description: x, defualt: [0, 0, 1]}\n"
        "phases:\n  preparation:\n    - id: dh\n      compute: flexible_modes.wheel_momentum_variation\n"
        "      with: {delta_h_sc: params.h, sc_to_rw: sc.rwa.sc_to_rw}\n      titel: typo\n")
    with pytest.raises(InvalidInput) as info:
        load_procedure(path)
    assert [str(p) for p in info.value.problems] == [
        f"{path}:7:49: unknown key 'defualt' in parameters.h; did you mean 'default'?",
        f"{path}:12:26: step 'dh' (flexible_modes.wheel_momentum_variation) input 'delta_h_sc': unit mismatch: expected N.m.s, found deg",
        f"{path}:13:7: unknown key 'titel' in phases.preparation[0]; did you mean 'title'?",
    ]


# -- stable step ids ---------------------------------------------------------------------------------
def test_step_ids_come_from_what_the_step_is(tmp_path):
    text = procedure_text(STEPS + ("    - manual: Switch on the RCS ORB (recommended)\n",
                                   "    - wait: {value: 30, unit: s}\n"))
    procedure = load_procedure(write(tmp_path, text))
    assert [s.id for s in procedure.steps] == [
        "dh", "one_cycle", "h_ref", "RWA_A.set_cmd_ang_mom", "manual_switch_on_the_rcs_orb", "wait_30_s"]


def test_inserting_a_step_leaves_the_ids_of_the_others_unchanged(tmp_path):
    original = (REPO / "procedures" / "rosetta" / "FCP-AC0600.yaml").read_text(encoding="utf-8")
    before = [(s.phase, s.id) for s in load_procedure(REPO / "procedures" / "rosetta" / "FCP-AC0600.yaml").steps]
    head, rest = original.split("\nphases:\n", 1)
    steps, tail = rest.split("\nplots:\n", 1)

    def revised(with_ids: bool) -> str:
        """A manual step inserted first in each phase and a TC first in the preparation, as an
        author revising the procedure would."""
        def insert(match):
            phase = match.group(2)
            step = "    - manual: Confirm the ground station is ready\n"
            if with_ids:
                step += f"      id: ready_{phase}\n"
            if phase == "preparation":
                step += "    - tc: WOL_MGR.switch_on\n      id: early_switch_on\n"
            return match.group(1) + step
        return head + "\nphases:\n" + re.sub(r"^(  (preparation|execution|evaluation):\n)", insert, steps, flags=re.M) \
            + "\nplots:\n" + tail

    path = tmp_path / "FCP-AC0600.yaml"
    text = revised(with_ids=False)
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InvalidInput) as caught:  # the same manual step in three phases: ids are needed
        load_procedure(path)
    assert [p.message for p in caught.value.problems] == 2 * [
        "duplicate step id 'manual_confirm_the_ground_station_is' (the id a manual step without id: gets): also the id "
        f"of the step at {where(path, text, 'manual: Confirm')}; give this step an explicit id: "
        "(e.g. id: manual_confirm_the_ground_station_is_2)"]
    path.write_text(revised(with_ids=True), encoding="utf-8")
    after = [(s.phase, s.id) for s in load_procedure(path).steps]
    inserted = {"ready_preparation", "ready_execution", "ready_evaluation", "early_switch_on"}
    assert [item for item in after if item[1] not in inserted] == before
    assert {sid for _, sid in after} >= inserted and len(after) == len(before) + 4


def test_two_steps_with_the_same_generated_id_need_an_explicit_one(tmp_path):
    text = procedure_text(STEPS + (TC,))
    path = write(tmp_path, text)
    first = where(path, text, "tc: RWA_A")
    check(tmp_path, text, ("tc: RWA_A", 1, f"duplicate step id 'RWA_A.set_cmd_ang_mom' (the id a tc step without id: "
                                           f"gets): also the id of the step at {first}; give this step an explicit "
                                           f"id: (e.g. id: rwa_a_set_cmd_ang_mom_2)"))


def test_a_procedure_step_needs_an_id(tmp_path):
    call = "    - procedure: FCP-AC0410\n      with: {q_target: [1, 0, 0, 0], sun_direction: [1, 0, 0]}\n"
    text = procedure_text(STEPS + (call,))
    check(tmp_path, text, ("procedure: FCP-AC0410", "a procedure step needs an id (its outputs and results are named by it)"))


# -- what validate also catches ----------------------------------------------------------------------
def test_id_differing_from_the_file_name(tmp_path):
    text = procedure_text()
    path = tmp_path / "FCP-AC9002.yaml"
    path.write_text(text, encoding="utf-8")
    assert problems(path) == [f"{where(path, text, 'FCP-AC9001')}: id 'FCP-AC9001' differs from the file name "
                              "'FCP-AC9002.yaml': rename the file FCP-AC9001.yaml or set id: FCP-AC9002 (procedures "
                              "are found by id)"]


CRPS = "contingencies:\n  - {id: CRP-AC9011, title: Wheel off-loading not entered, when: AOCMS_PHASE not WOLP}\nparameters:\n"


def test_contingency_naming_no_declared_crp(tmp_path):
    text = mutate(procedure_text(), "parameters:\n", CRPS)
    text = mutate(text, "      severity: hold\n", "      severity: hold\n      contingency: CRP-AC9001\n")
    check(tmp_path, text, ("CRP-AC9001", "step 'one_cycle': contingency 'CRP-AC9001' is not declared (did you mean "
                                         "'CRP-AC9011'?); declared: CRP-AC9011 (declare it under contingencies: with "
                                         "id, title and when, its trigger)"))


def test_contingency_without_any_crp_section(tmp_path):
    text = mutate(procedure_text(), "      severity: hold\n", "      severity: hold\n      contingency: CRP-AC9001\n")
    check(tmp_path, text, ("CRP-AC9001", "step 'one_cycle': contingency 'CRP-AC9001' is not declared; declared: none "
                                         "(declare it under contingencies: with id, title and when, its trigger)"))


def test_declared_contingency_is_valid(tmp_path):
    text = mutate(procedure_text(), "parameters:\n", CRPS)
    text = mutate(text, "      severity: hold\n", "      severity: hold\n      contingency: CRP-AC9011\n")
    assert load_procedure(write(tmp_path, text)).step("one_cycle").spec["contingency"] == "CRP-AC9011"


@pytest.mark.parametrize("wait, shown", [("{value: -5, unit: s}", "-5"), ("{value: -0.5, unit: s}", "-0.5")])
def test_negative_wait(tmp_path, wait, shown):
    text = procedure_text(STEPS + (f"    - wait: {wait}\n      id: settle\n",))
    check(tmp_path, text, (f"wait: {wait}"[6:], f"wait step 'settle': a wait of {shown} s is negative: give the "
                                                "duration to wait, >= 0 s"))


def test_parameter_minimum_greater_than_maximum(tmp_path):
    text = mutate(procedure_text(), "    default: 10\n", "    default: 10\n    minimum: 20\n    maximum: 5\n")
    check(tmp_path, text,
          ("10\n    minimum", "parameter 'slew_angle': invalid default: 10 is below the minimum 20 deg"),  # as before
          ("minimum: 20", "parameter 'slew_angle': minimum 20 is greater than maximum 5, so no value "
                          "is valid: swap them or correct one"))


SIMULATION = """\
simulation:
  preparation:
    simulator: gyro_simulator.pre_pass_tm
    with:
      h_rw_init: {value: [8.74, 11.02, 11.41], unit: N.m.s}
  tm:
    NACW0G06: h_rw_a
    NACW0G0I: h_rw_b
    NACW0G0U: h_rw_c
"""


def test_simulation_of_the_minimal_procedure_is_valid(tmp_path):
    assert load_procedure(write(tmp_path, procedure_text() + SIMULATION)).simulation["tm"]["NACW0G06"] == "h_rw_a"


def test_simulator_input_reading_tm(tmp_path):
    text = mutate(procedure_text() + SIMULATION, "{value: [8.74, 11.02, 11.41], unit: N.m.s}", "tm.h_rw_init")
    check(tmp_path, text, ("tm.h_rw_init\n", "simulator gyro_simulator.pre_pass_tm input 'h_rw_init': tm.h_rw_init "
                                             "cannot feed a simulator: the simulator makes the TM of the dry run (bind "
                                             "a parameter, a step output of an earlier phase or a literal)"))


def test_unknown_simulator_channel(tmp_path):
    text = mutate(procedure_text() + SIMULATION, "NACW0G0I: h_rw_b", "NACW0G0I: h_rwb")
    check(tmp_path, text, ("h_rwb", "simulation: NACW0G0I is mapped to 'h_rwb', but the simulator of phase "
                                    "'preparation' (gyro_simulator.pre_pass_tm) has no such channel (did you mean "
                                    "'h_rw_b'?); its channels are rate_x, rate_y, rate_z, h_rw_a, h_rw_b, h_rw_c, "
                                    "aocms_phase, rcs_orb"))


def test_declared_simulator_channels_are_what_the_simulators_return():
    from fcp.algorithms import gyro_simulator, thrusters
    from fcp.language.registry import SIMULATOR_CHANNELS, SIMULATORS

    made = {
        "gyro_simulator.pre_pass_tm": gyro_simulator.simulate_pre_pass_tm([8.74, 11.02, 11.41]),
        "gyro_simulator.pointing_tm": gyro_simulator.simulate_pointing_tm([1.0, 0, 0, 0], [80.9, 102.0, 105.6], 100.0),
        "gyro_simulator.calibration_pass_tm": gyro_simulator.simulate_calibration_tm(
            "torsion", [8.74, 11.02, 11.41], [2.0, -2.0, 0.0]),
        "thrusters.rcs_orb_tm": thrusters.simulate_rcs_orb_tm(1.0),
    }
    # Galileo FOC (Lopez Merida et al.), issue 13: the simulators' own arguments, as fcp algorithms tests them
    from tests.cli.test_author_commands import SIMULATOR_ARGUMENTS

    made.update({name: SIMULATORS[name].function(**arguments) for name, arguments in SIMULATOR_ARGUMENTS.items()
                 if name.startswith(("leop_simulator.", "blinding_simulator.", "inertia_simulator.",
                                     "star_simulator."))})
    assert set(made) == set(SIMULATORS) == set(SIMULATOR_CHANNELS)
    for name, tm in made.items():
        assert sorted(SIMULATOR_CHANNELS[name]) == sorted(k for k in tm if k != "obt"), name
