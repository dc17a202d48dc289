"""Bounded time and memory for procedure files and expressions, through the CLI (issue 6).

Each input below took minutes or gigabytes, or ended in an internal error (exit 70), before the
bounds: YAML alias bombs, integer towers folded or evaluated without limit, nesting that overflowed
Jinja's recursive parser, unit exponents pint evaluated, a ragged literal.  Each is now one message
at file:line:col (``fcp validate``) or naming the step (``fcp dry-run``, where the expression is
evaluated from a parameter), and exit 1.  No timing is asserted: the bounds make them finish.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from fcp.cli.app import cli
from tests.language.test_validate import mutate, procedure_text, where, write
from tests.language.test_yaml_source import alias_bomb

EXIT_INVALID = 1


def validate(path: Path):
    result = CliRunner().invoke(cli, ["validate", str(path)], catch_exceptions=False)
    assert "Traceback" not in result.output and "internal error" not in result.output, result.output
    return result


def validation_problem(tmp_path: Path, text: str, fragment: str, message: str) -> None:
    path = write(tmp_path, text)
    result = validate(path)
    assert result.exit_code == EXIT_INVALID, result.output
    assert f"{where(path, text, fragment)}: {message}" in result.output.split("\n"), result.output


def test_yaml_alias_bomb(tmp_path):
    bomb = alias_bomb()
    text = bomb + procedure_text()
    path = write(tmp_path, text)
    result = validate(path)
    assert result.exit_code == EXIT_INVALID
    assert result.output.split("\n")[0] == (f"{where(path, text, '&a5')}: YAML aliases expand this value to more "
                                            "than 200,000 values (limit): write the values out, or use fewer aliases")


def define(expression: str) -> str:
    """The minimal procedure with its define replaced by ``expression`` (YAML single-quoted)."""
    quoted = "'" + expression.replace("'", "''") + "'"
    return mutate(procedure_text(), "h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw", f"h_rw_ref: {quoted}")


DEFINE = "step 'h_ref' define 'h_rw_ref'"


@pytest.mark.parametrize("expression,message", [
    pytest.param("9**(9**9)", "9 ** 387420489 is beyond the float range (about 1.8e308)", id="tower"),
    pytest.param("10**5000", "10 ** 5000 is beyond the float range (about 1.8e308)", id="big-power"),
    pytest.param("1e400", "a number literal beyond the float range (about 1.8e308)", id="float-literal"),
    pytest.param("(" * 3000 + "1" + ")" * 3000, "expression of 6001 characters (limit 4000): split it into defines",
                 id="3000-parentheses"),
    pytest.param("-" * 5000 + "1", "expression of 5001 characters (limit 4000): split it into defines",
                 id="5000-unary-minus"),
    pytest.param("(" * 100 + "1" + ")" * 100, "invalid expression '" + "(" * 60 + "...': nested more than 30 levels "
                 "deep (brackets and unary operators): split it into defines", id="100-parentheses"),
    pytest.param("-" * 100 + "1", "invalid expression '" + "-" * 60 + "...': nested more than 30 levels deep "
                 "(brackets and unary operators): split it into defines", id="100-unary-minus"),
    pytest.param("q(1, 'm^(9^(9^9))')", "unit 'm^(9^(9^9))': an exponent must be a plain number between -12 and 12, "
                 "one per factor (as in kg.m^2, s^-1, kg^0.5)", id="unit-tower-in-q"),
])
def test_expression_bounds_in_validate(tmp_path, expression, message):
    text = define(expression)
    fragment = "'" + expression.replace("'", "''")
    validation_problem(tmp_path, text, fragment, f"{DEFINE}: {message}")


def test_unit_tower_in_a_unit_field(tmp_path):
    text = mutate(procedure_text(), "unit: deg\n", "unit: m^(9^(9^9))\n")
    validation_problem(tmp_path, text, "m^(9^(9^9))", "parameter 'slew_angle': unit 'm^(9^(9^9))': an exponent "
                       "must be a plain number between -12 and 12, one per factor (as in kg.m^2, s^-1, kg^0.5)")


def test_ragged_quantity_literal(tmp_path):
    # exit 70 (ValueError of numpy) before
    text = mutate(procedure_text(), "delta_h_sc: params.delta_h_sc", "delta_h_sc: {value: [1, [2]], unit: N.m.s}")
    validation_problem(tmp_path, text, "[1, [2]]", "step 'dh' (flexible_modes.wheel_momentum_variation) input "
                       "'delta_h_sc': the value of a quantity must be a number or a rectangular array of numbers "
                       "(every row of the same length), found [1, [2]]")


def test_ragged_check_limit(tmp_path):
    text = mutate(procedure_text(), "le: sc.rwa.max_delta_h_per_offloading", "le: {value: [1, [2]], unit: deg}")
    validation_problem(tmp_path, text, "[1, [2]]", "check 'one_cycle' limit: the value of a quantity must be a number "
                       "or a rectangular array of numbers (every row of the same length), found [1, [2]]")


# -- evaluated from parameters: fcp dry-run ------------------------------------------------------------------
EVALUATED = """\
id: FCP-AC9002
title: Expressions evaluated from parameters
version: "1.0"
mission: rosetta
purpose: Bounds of evaluation and the matrix helpers, from operator parameters.
parameters:
  n:
    type: integer
    default: 2
    description: An exponent
  m:
    type: matrix
    shape: [3, 3]
    default: [[1, 0, 0], [0, 2, 0], [0, 0, 4]]
    description: A matrix
phases:
  preparation:
    - id: values
      define:
        power: 9 ** params.n
        twice: steps.values.power * 2
        x: solve(params.m, [1, 2, 4])
        elementwise: array([0] * 10 ** 8) + [1] * 10 ** 8
"""


def dry_run(tmp_path: Path, *params: str):
    path = tmp_path / "FCP-AC9002.yaml"
    path.write_text(EVALUATED, encoding="utf-8")
    args = ["dry-run", str(path), "--out", str(tmp_path / "run")]
    for param in params:
        args += ["--param", param]
    result = CliRunner().invoke(cli, args, catch_exceptions=False)
    assert "Traceback" not in result.output and "internal error" not in result.output, result.output
    return path, result


def test_dry_run_within_the_bounds(tmp_path):
    _, result = dry_run(tmp_path)
    assert result.exit_code == 0, result.output
    report = (tmp_path / "run" / "report.json").read_text()
    assert '"value": 81' in report and '"value": 162' in report  # a define uses the one above it
    # [0] * 10**8 allocated 10**8 elements: arithmetic on lists is elementwise in fcp, as it is typed
    outputs = json.loads(report)["steps"][0]["outputs"]
    assert outputs["elementwise"]["value"] == [1e8]


def test_dry_run_power_of_a_parameter_beyond_the_bound(tmp_path):
    path, result = dry_run(tmp_path, "n=387420489")
    assert result.exit_code == EXIT_INVALID
    line = EVALUATED.split("\n").index("    - id: values") + 1
    assert f"{path}:{line}: step 'values' define 'power': '9 ** params.n': 9 ** 387420489 is beyond the float " \
           "range (about 1.8e308)" in result.output
    assert not (tmp_path / "run").exists()


def test_dry_run_singular_matrix(tmp_path):
    path, result = dry_run(tmp_path, "m=[[1, 2, 3], [2, 4, 6], [1, 1, 1]]")
    assert result.exit_code == EXIT_INVALID
    assert f"{path}:" in result.output
    assert "step 'values' define 'x': 'solve(params.m, [1, 2, 4])': solve(): the matrix is singular (condition " \
           "number " in result.output
    assert "limit 1e+15): check the matrix, or the step that computed it" in result.output
    assert not (tmp_path / "run").exists()
