"""Expressions as a procedure author writes them (issue 7): defines that use the defines above
them, the matrix product and its hint, inv/solve/det -- through ``fcp validate`` at file:line:col."""
from __future__ import annotations

from click.testing import CliRunner

from fcp.cli.app import cli
from tests.language.test_validate import check, mutate, procedure_text, write

H_REF = "        h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw\n"


def defines(*lines: str) -> str:
    return mutate(procedure_text(), H_REF, "".join(f"        {line}\n" for line in lines))


def test_a_define_uses_the_defines_above_it(tmp_path):
    text = defines("h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw",
                   "doubled: 2 * steps.h_ref.h_rw_ref",
                   "norm_doubled: norm(steps.h_ref.doubled)")
    result = CliRunner().invoke(cli, ["validate", str(write(tmp_path, text))])
    assert result.exit_code == 0, result.output


def test_a_define_below_is_not_yet_defined(tmp_path):
    text = defines("early: 2 * steps.h_ref.h_rw_ref", "h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw")
    check(tmp_path, text, ("2 * steps.h_ref.h_rw_ref", "step 'h_ref' define 'early': steps.h_ref.h_rw_ref is defined "
                           "at or below this define of step 'h_ref': a define can use the defines above it in the same step"))


def test_a_bare_name_of_a_define_above_is_hinted(tmp_path):
    text = defines("h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw", "doubled: 2 * h_rw_ref")
    check(tmp_path, text, ("2 * h_rw_ref", "step 'h_ref' define 'doubled': unknown name 'h_rw_ref': a define above is "
                           "reached as 'steps.h_ref.h_rw_ref'"))


def test_matrix_product_and_its_hint(tmp_path):
    text = defines("h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw",
                   "h_sc: inv(sc.rwa.sc_to_rw) @ steps.h_ref.h_rw_ref",
                   "h_sc2: solve(sc.rwa.sc_to_rw, steps.h_ref.h_rw_ref)",
                   "wrong: sc.rwa.sc_to_rw * steps.h_ref.h_rw_ref")
    check(tmp_path, text, ("sc.rwa.sc_to_rw * steps", "step 'h_ref' define 'wrong': '*' combines shapes (3, 3) and (3,) "
                           "(elementwise): for a matrix product write a @ b, or dot(a, b)"))


def test_matrix_product_of_mismatched_shapes(tmp_path):
    text = defines("h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw", "bad: sc.rwa.sc_to_rw @ [1, 2]")
    check(tmp_path, text, ("sc.rwa.sc_to_rw @ [1, 2]", "step 'h_ref' define 'bad': '@' of shapes (3, 3) and (2,): "
                           "inner dimensions differ (3 and 2)"))
