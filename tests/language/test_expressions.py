"""The expression sandbox (engine/language/expressions/): native values at run time, nothing of Python
reachable, and the static rules of units and shapes ``fcp validate`` relies on."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fcp.language.expressions import (BOOL, RUNTIME_HELPERS, STRING, Compiled, EvaluationError, ExpressionProblem,
                                Namespace, Scope, SType, analyse, number)
from fcp.language.units import DEG, DIMENSIONLESS, RAD, SECOND, Unit

NMS = Unit.parse("N.m.s")
HELPERS = ", ".join(sorted(RUNTIME_HELPERS))  # listed in messages about names and calls


class FakeScope(Scope):
    """Declared types of a small procedure, without a procedure file."""

    PARAMS = {
        "angle": number(DEG),
        "angle_rad": number(RAD),
        "duration": number(SECOND),
        "gain": number(DIMENSIONLESS),
        "h": number(NMS, (3,)),
        "quat": number(DIMENSIONLESS, (4,)),
        "matrix": number(DIMENSIONLESS, (3, 3)),
        "rate": number(Unit.parse("rad/s"), (None,)),
        "mode": replace(STRING, values=("out_of_plane", "in_plane", "torsion")),
        "flag": BOOL,
    }
    SC = {("rwa", "sc_to_rw"): number(DIMENSIONLESS, (3, 3)), ("rwa", "h_max"): number(NMS)}
    TM = {"t_wol": SType("time", SECOND, ()), "phase": replace(STRING, values=("GSEP", "WOLP"))}
    STEPS = {("dh", "delta_h_rw"): number(NMS, (3,))}

    def param(self, name):
        if name not in self.PARAMS:
            raise ExpressionProblem(f"unknown parameter '{name}'")
        return self.PARAMS[name]

    def sc(self, path):
        if path in self.SC:
            return self.SC[path]
        if any(p[:len(path)] == path for p in self.SC):
            return {}
        raise ExpressionProblem(f"unknown spacecraft entry 'sc.{'.'.join(path)}'")

    def tm(self, name):
        if name not in self.TM:
            raise ExpressionProblem(f"unknown telemetry item '{name}'")
        return self.TM[name]

    def step_output(self, step, output):
        if (step, output) not in self.STEPS:
            raise ExpressionProblem(f"unknown step output 'steps.{step}.{output}'")
        return self.STEPS[(step, output)]


SCOPE = FakeScope()


def typed(source: str) -> SType:
    return analyse(source, SCOPE).stype


def static_problem(source: str) -> str:
    with pytest.raises(ExpressionProblem) as caught:
        analyse(source, SCOPE)
    return str(caught.value)


def context(**params):
    return {"params": Namespace("params", params),
            "steps": Namespace("steps", {"dh": Namespace("dh", {"delta_h_rw": np.array([1.0, -2.0, 0.5])})}),
            "sc": Namespace("sc", {"rwa": Namespace("rwa", {"h_max": 37.8})}),
            "tm": Namespace("tm", {})}


def evaluate(source: str, **params):
    return Compiled(source).evaluate(context(**params))


def evaluation_problem(source: str, **params) -> str:
    with pytest.raises(EvaluationError) as caught:
        evaluate(source, **params)
    return str(caught.value)


# -- evaluation: native values ---------------------------------------------------------------------
def test_evaluation_returns_native_python_and_numpy_values():
    assert evaluate("params.x + 1", x=2.0) == 3.0 and type(evaluate("params.x + 1", x=2.0)) is float
    assert type(evaluate("max(abs(steps.dh.delta_h_rw))")) is float
    assert evaluate("max(abs(steps.dh.delta_h_rw))") == 2.0
    doubled = evaluate("steps.dh.delta_h_rw * 2")
    assert isinstance(doubled, np.ndarray)
    np.testing.assert_array_equal(doubled, [2.0, -4.0, 1.0])
    assert evaluate("params.mode == 'torsion'", mode="torsion") is True
    assert evaluate("steps.dh.delta_h_rw[1]") == -2.0
    assert evaluate("sc.rwa.h_max - abs(steps.dh.delta_h_rw[1])") == pytest.approx(35.8)
    assert evaluate("sc['rwa']['h_max']") == 37.8


def test_evaluation_of_helpers():
    assert evaluate("deg(pi)") == pytest.approx(180.0)
    assert evaluate("rad(180)") == pytest.approx(np.pi)
    assert evaluate("norm(params.v)", v=np.array([3.0, 4.0])) == 5.0
    np.testing.assert_array_equal(evaluate("cross(params.a, params.b)", a=np.array([1.0, 0, 0]), b=np.array([0, 1.0, 0])),
                                  [0, 0, 1.0])
    np.testing.assert_array_equal(evaluate("q([1, 2], 's')"), [1.0, 2.0])
    assert evaluate("q(10, 's')") == 10
    assert evaluate("params.x if params.flag else 0", x=2.0, flag=False) == 0


def test_evaluation_errors_are_messages():
    assert evaluation_problem("params.v[5]", v=np.zeros(3)) == (
        "'params.v[5]' could not be evaluated: IndexError: index 5 is out of bounds for axis 0 with size 3")
    assert evaluation_problem("1 / params.x", x=0) == "'1 / params.x' could not be evaluated: ZeroDivisionError: division by zero"
    assert evaluation_problem("steps.dh.delta_h_rw[0.5]") == (
        "'steps.dh.delta_h_rw[0.5]' could not be evaluated: IndexError: index 0.5 is not an integer")


def test_database_integers_stored_as_floats_index_arrays():
    assert evaluate("steps.dh.delta_h_rw[params.row]", row=2.0) == 0.5


# -- sandbox: nothing of Python is reachable ----------------------------------------------------------
@pytest.mark.parametrize("source,params,message", [
    pytest.param("steps.dh.delta_h_rw.tofile", {}, "'.tofile' is not available on a ndarray in fcp expressions",
                 id="array-method"),
    pytest.param("params.x.__class__", {"x": 1.0}, "'.__class__' is not available on a float in fcp expressions",
                 id="dunder-of-a-parameter"),
    pytest.param("().__class__", {}, "'.__class__' is not available on a tuple in fcp expressions", id="dunder-of-a-tuple"),
    pytest.param("params.v.__class__.__mro__", {"v": np.zeros(3)},
                 "'.__class__' is not available on a ndarray in fcp expressions", id="mro"),
    pytest.param("params.s.upper()", {"s": "on"}, "'.upper' is not available on a str in fcp expressions",
                 id="string-method"),
    pytest.param("params.f(1)", {"f": print}, "only the fcp helper functions can be called in expressions",
                 id="callable-in-a-namespace"),
    pytest.param("range(3)", {}, "only the fcp helper functions can be called in expressions", id="jinja-global"),
    pytest.param("lipsum()", {}, "only the fcp helper functions can be called in expressions", id="jinja-lipsum"),
])
def test_sandbox_refuses_python_objects(source, params, message):
    assert evaluation_problem(source, **params) == f"'{source}': {message}"


def test_sandbox_namespaces_hide_their_python_attributes():
    # a.b on a namespace is a key lookup: its methods (keys, items, _data) are not reachable
    assert evaluation_problem("params.keys") == "'params.keys' is undefined"
    assert evaluation_problem("params._data") == "'params._data' is undefined"


def test_sandbox_has_no_filters():
    with pytest.raises(ExpressionProblem) as caught:
        Compiled("params.x|abs").compile()  # compiled when first evaluated; the analysis refuses it before
    assert str(caught.value) == "invalid expression 'params.x|abs': No filter named 'abs'."
    assert static_problem("params.h|abs") == "filters ('|abs') are not available: use the helper functions, e.g. abs(x)"
    assert static_problem("params.h|attr('__class__')") == (
        "filters ('|attr') are not available: use the helper functions, e.g. abs(x)")


@pytest.mark.parametrize("source,message", [
    pytest.param("steps.dh.delta_h_rw.tofile", "'.tofile' is not available on a value (array of shape (3,) in N.m.s): "
                 "'.' reaches only the entries of params, sc, tm and steps (use [index] for array elements)",
                 id="array-method"),
    pytest.param("params.angle.__class__", "'.__class__' is not available on a value (scalar in deg): '.' reaches "
                 "only the entries of params, sc, tm and steps (use [index] for array elements)", id="dunder"),
    pytest.param("().__class__", "'.__class__' is not available on a value (array of shape (0,) unit unknown): '.' "
                 "reaches only the entries of params, sc, tm and steps (use [index] for array elements)", id="tuple"),
    pytest.param("params.h.x", "'.x' is not available on a value (array of shape (3,) in N.m.s): '.' reaches only "
                 "the entries of params, sc, tm and steps (use [index] for array elements)", id="member-of-a-parameter"),
    pytest.param("tm.phase.value", "'.value' is not available on a value (a string): '.' reaches only the entries of "
                 "params, sc, tm and steps (use [index] for array elements)", id="member-of-a-tm-item"),
    pytest.param("params.__class__", "unknown parameter '__class__'", id="dunder-of-params"),
    pytest.param("sc.rwa.__dict__", "unknown spacecraft entry 'sc.rwa.__dict__'", id="dunder-of-sc"),
    pytest.param("open('x')", f"'open()' is not a helper function: the helpers are {HELPERS}", id="builtin"),
    pytest.param("maximum(params.h)", f"'maximum()' is not a helper function (did you mean 'max'?): the helpers are "
                 f"{HELPERS}", id="not-a-helper"),
    pytest.param("steps.dh.delta_h_rw.sum()", "'.sum' is not available on a value (array of shape (3,) in N.m.s): "
                 "'.' reaches only the entries of params, sc, tm and steps (use [index] for array elements)",
                 id="method-call"),
    pytest.param("sc.rwa.h_max(1)", f"only names of helper functions can be called: the helpers are {HELPERS}",
                 id="call-of-a-value"),
    pytest.param("max(params.h, axis=0)", "max(): pass arguments by position", id="keyword-argument"),
    pytest.param("foo + 1", f"unknown name 'foo': expressions reach params, sc, tm, steps and the helpers ({HELPERS})",
                 id="unknown-name"),
    pytest.param("param.angle", f"unknown name 'param' (did you mean 'params'?): expressions reach params, sc, tm, "
                 f"steps and the helpers ({HELPERS})", id="unknown-name-suggestion"),
    pytest.param("params.h is defined", "only the test 'is none' is available, not 'is defined'", id="jinja-test"),
    pytest.param("sc.rwa", "'sc.rwa' names sc.rwa, not a value: reference an entry inside it", id="a-group"),
    pytest.param("max", "'max' names max, not a value: reference an entry inside it", id="a-function"),
])
def test_static_analysis_refuses(source, message):
    assert static_problem(source) == message


# -- static types: units -------------------------------------------------------------------------
def test_units_of_addition_and_subtraction():
    assert typed("params.h + steps.dh.delta_h_rw") == number(NMS, (3,))
    assert typed("params.duration - params.duration").unit == SECOND
    assert static_problem("params.h + params.duration") == "'+' mixes N.m.s and s"
    assert static_problem("params.duration - params.gain") == "'-' mixes s and 1"
    assert static_problem("params.angle + params.angle_rad") == "'+' mixes deg and rad: convert explicitly with rad(...) or deg(...)"


def test_units_of_products_quotients_and_powers():
    assert typed("params.h * params.duration").unit == Unit.parse("N.m.s^2")
    assert typed("params.h / params.duration").unit == Unit.parse("N.m")
    assert typed("params.duration ** 2").unit == Unit.parse("s^2")
    assert typed("params.gain ** params.gain").unit == DIMENSIONLESS
    assert static_problem("params.duration ** params.duration") == "an exponent must be dimensionless, got scalar in s"
    assert static_problem("params.duration ** params.gain") == "a number with a unit can only be raised to a constant power"


def test_sqrt_halves_the_unit_powers():
    assert typed("sqrt(params.duration ** 2)").unit == SECOND
    assert typed("sqrt(params.h * params.h)").unit == NMS


def test_deg_and_rad_conversions_are_explicit():
    assert typed("deg(params.angle_rad)") == number(DEG)
    assert typed("rad(params.angle)") == number(RAD)
    assert typed("rad(params.angle) + params.angle_rad") == number(RAD)
    assert typed("rad(30)") == number(RAD)  # a literal is taken as in degrees
    assert static_problem("deg(params.angle)") == "deg() converts rad to deg (also rad/s, ...), but its argument is in deg"
    assert static_problem("rad(params.duration)") == "rad() converts deg to rad (also deg/s, ...), but its argument is in s"
    assert typed("rad(params.angle / params.duration)").unit.same_as(RAD / SECOND)  # deg/s -> rad/s
    assert typed("deg(params.angle_rad / params.duration / params.duration)").unit.same_as(DEG / SECOND / SECOND)
    assert static_problem("sin(params.angle)") == "sin() needs rad or 1, got deg: convert with rad(...)"
    assert typed("sin(params.angle_rad)") == number(DIMENSIONLESS)
    assert typed("atan2(params.gain, params.gain)") == number(RAD)
    assert static_problem("exp(params.duration)") == "exp() needs 1, got s"


def test_convert_states_both_units():
    assert typed("convert(params.duration, 's', 'min')").unit.same_as(Unit.parse("min"))
    assert static_problem("convert(params.duration, 'min', 's')") == "convert(x, 'min', 's'): x is in s, not min"
    assert static_problem("convert(params.duration, 's', 'm')") == "convert(): s cannot be converted to m (different dimensions)"
    assert evaluate("convert(120, 's', 'min')") == 2.0


def test_q_gives_a_literal_its_unit():
    ten_seconds = typed("q(10, 's')")
    assert ten_seconds == number(SECOND) and not ten_seconds.literal
    assert typed("q([1, 2, 3], 'N.m.s')") == number(NMS, (3,))
    assert typed("params.duration + q(10, 's')").unit == SECOND
    assert static_problem("params.duration + q(10, 'min')") == "'+' mixes s and min"
    assert static_problem("q(params.duration, 's')") == (
        "q(value, 'unit') gives a unit to a literal number; for a computed value the unit comes from its sources")
    assert static_problem("q(10, params.mode)") == (
        "q(value, 'unit') takes a number (or list) and a unit string, e.g. q(10, 's')")
    assert static_problem("q(10, 'furlongs_per_fortnight')").startswith("unknown unit 'furlongs_per_fortnight' "
                                                                       "(write units as N.m.s, rad/s, kg.m^2, Hz, deg, 1)")


def test_bare_literals_adopt_the_unit_of_the_other_side():
    assert typed("params.duration + 10") == number(SECOND)
    assert not typed("params.duration + 10").literal
    assert typed("10 + 2").literal
    assert typed("max(abs(params.h)) < 2") == BOOL
    assert typed("params.h * 2") == number(NMS, (3,))
    assert static_problem("params.duration < params.angle") == "comparison '<' mixes s and deg"


def test_dates_and_durations():
    assert typed("tm.t_wol + 10").kind == "time"
    assert typed("tm.t_wol + params.duration").kind == "time"
    assert typed("tm.t_wol - tm.t_wol") == number(SECOND)
    assert static_problem("tm.t_wol + tm.t_wol") == "cannot add two dates: add a duration in s to a date"
    assert static_problem("params.duration - tm.t_wol") == "cannot subtract a date from a duration"
    assert static_problem("tm.t_wol + params.angle") == "a date + scalar in deg: add or subtract a duration in s"


# -- static types: enum strings --------------------------------------------------------------------
def test_comparisons_of_enum_strings_against_impossible_values():
    assert typed("params.mode == 'torsion'") == BOOL
    assert typed("tm.phase != 'WOLP'") == BOOL
    modes = "expected one of out_of_plane, in_plane, torsion"
    assert static_problem("params.mode == 'torsoin'") == f"'torsoin' is never a value here: {modes}"
    assert static_problem("'torsoin' == params.mode") == f"'torsoin' is never a value here: {modes}"
    assert static_problem("tm.phase == 'WOL'") == "'WOL' is never a value here: expected one of GSEP, WOLP"
    assert typed("tm.phase in ['GSEP', 'WOLP']") == BOOL


def test_an_enum_indexes_a_namespace_with_every_value():
    # sc.table[params.mode] is typed once for each mode: every mode needs an entry
    assert static_problem("sc.rwa[params.mode]") == "unknown spacecraft entry 'sc.rwa.out_of_plane'"


def test_the_branches_of_a_conditional_must_agree():
    assert typed("params.duration if params.flag else q(10, 's')") == number(SECOND)
    assert static_problem("params.duration if params.flag else params.angle") == (
        "the two branches of 'if ... else' mixes s and deg")
    assert static_problem("params.duration if params.flag else params.mode") == (
        "the two branches of 'if ... else' give different kinds of values: scalar in s and a string")


# -- static types: shapes --------------------------------------------------------------------------
def test_shapes_of_dot_and_cross():
    assert typed("dot(sc.rwa.sc_to_rw, params.h)") == number(NMS, (3,))
    assert typed("dot(params.h, params.h)") == number(NMS * NMS, ())
    assert typed("dot(params.matrix, sc.rwa.sc_to_rw)") == number(DIMENSIONLESS, (3, 3))
    assert typed("cross(params.h, steps.dh.delta_h_rw)") == number(NMS * NMS, (3,))
    assert static_problem("dot(params.h, params.quat)") == "dot() of shapes (3,) and (4,): inner dimensions differ (3 and 4)"
    assert static_problem("dot(params.matrix, params.quat)") == "dot() of shapes (3, 3) and (4,): inner dimensions differ (3 and 4)"
    assert static_problem("cross(params.h, params.quat)") == "cross() needs 3-vectors, got shape (4,)"


def test_shapes_of_indexing():
    assert typed("params.h[0]") == number(NMS, ())
    assert typed("params.h[-3]") == number(NMS, ())
    assert typed("sc.rwa.sc_to_rw[1]") == number(DIMENSIONLESS, (3,))
    assert typed("sc.rwa.sc_to_rw[1][2]") == number(DIMENSIONLESS, ())
    assert typed("params.rate[0]") == number(Unit.parse("rad/s"), ())  # a free length is not checked
    assert static_problem("params.h[3]") == "index 3 is out of range for an array of shape (3,)"
    assert static_problem("params.h[-4]") == "index -4 is out of range for an array of shape (3,)"
    assert static_problem("params.duration[0]") == "cannot index a scalar"
    assert static_problem("params.h[params.duration]") == "an index must be a dimensionless integer, got scalar in s"
    assert static_problem("params.mode[0]") == "cannot index a string"


def test_shapes_of_indexing_with_several_indices_and_slices():
    # m[i, j] and m[:, k] (a column of a matrix, e.g. one axis of an N x 3 TM window)
    assert typed("params.matrix[1, 2]") == number(DIMENSIONLESS, ())
    assert typed("params.matrix[:, 0]") == number(DIMENSIONLESS, (3,))
    assert typed("params.matrix[0, :]") == number(DIMENSIONLESS, (3,))
    assert typed("params.matrix[1:3, 0]") == number(DIMENSIONLESS, (None,))  # a cut's length is not worked out
    assert typed("sc.rwa.sc_to_rw[-1, ::2]").shape == (None,)
    assert static_problem("params.matrix[3, 0]") == "index 3 is out of range for dimension 1 of an array of shape (3, 3)"
    assert static_problem("params.matrix[0, -4]") == "index -4 is out of range for dimension 2 of an array of shape (3, 3)"
    assert static_problem("params.h[0, 1]") == "2 indices for an array of shape (3,)"
    assert static_problem("params.matrix[:, params.duration]") == "an index must be a dimensionless integer, got scalar in s"
    assert static_problem("params.duration[0, 1]") == "cannot index a scalar"
    assert static_problem("params.mode[0, 1]") == "cannot index a string"


def test_evaluation_of_several_indices_and_slices():
    m = np.arange(12.0).reshape(3, 4)
    np.testing.assert_array_equal(evaluate("params.m[:, 0]", m=m), [0.0, 4.0, 8.0])
    assert evaluate("params.m[1, 2]", m=m) == 6.0
    np.testing.assert_array_equal(evaluate("params.m[-1, ::2]", m=m), [8.0, 10.0])
    np.testing.assert_array_equal(evaluate("params.m[0:2, 1:3]", m=m), [[1.0, 2.0], [5.0, 6.0]])
    assert evaluate("params.m[1.0, 2]", m=m) == 6.0  # database integers stored as floats
    np.testing.assert_array_equal(evaluate("[[1, 2], [3, 4]][:, 1]"), [2, 4])  # lists are arrays
    assert "index 1.5 is not an integer" in evaluation_problem("params.m[1.5, 0]", m=m)


def test_shapes_of_elementwise_operations_and_reductions():
    assert typed("params.h + 1") == number(NMS, (3,))
    assert typed("params.rate * 2").shape == (None,)
    assert typed("params.rate + params.rate[0:3]").shape == (None,)
    assert static_problem("params.h + q([1, 2, 3, 4], 'N.m.s')") == "'+' combines shapes (3,) and (4,)"
    assert typed("max(abs(params.h))") == number(NMS, ())
    assert typed("norm(params.h)") == number(NMS, ())
    assert typed("transpose(params.matrix)").shape == (3, 3)
    assert typed("[1, 2, 3]").shape == (3,)
    assert typed("[params.duration, 10]") == number(SECOND, (2,))
    assert static_problem("[params.duration, params.angle]") == "a list mixes s and deg"


def test_expression_syntax_errors():
    assert static_problem("max(params.h") == "invalid expression 'max(params.h': unexpected end of the expression, expected ','"
    assert static_problem("params.h +") == "invalid expression 'params.h +': unexpected 'end of the expression'"
    assert static_problem("params.h 2") == "unexpected text after the expression: '2'"
    assert static_problem("{{ params.h }}").startswith("invalid expression '{{ params.h }}': ")
    assert static_problem("   ") == "empty expression"
    assert static_problem("params.h if params.flag") == "a conditional expression needs an else branch"


def test_references_are_collected_in_order():
    analysis = analyse("dot(sc.rwa.sc_to_rw, params.h) + steps.dh.delta_h_rw", SCOPE)
    assert analysis.refs == ["sc.rwa.sc_to_rw", "params.h", "steps.dh.delta_h_rw"]


# -- bounds: every expression is parsed, typed and evaluated in bounded time and memory ------------------
# Each of these took minutes or gigabytes, or ended in a RecursionError (exit 70), before the bounds.
@pytest.mark.parametrize("source,message", [
    pytest.param("9 ** (9 ** 9)", "9 ** 387420489 is beyond the float range (about 1.8e308)", id="tower"),
    pytest.param("10 ** 5000", "10 ** 5000 is beyond the float range (about 1.8e308)", id="big-power"),
    pytest.param("1e400", "a number literal beyond the float range (about 1.8e308)", id="float-literal"),
    pytest.param("-1e400 + 1", "a number literal beyond the float range (about 1.8e308)", id="negative-float-literal"),
    pytest.param("(" * 3000 + "1" + ")" * 3000, "expression of 6001 characters (limit 4000): split it into defines",
                 id="3000-parentheses"),
    pytest.param("-" * 5000 + "1", "expression of 5001 characters (limit 4000): split it into defines", id="5000-minus"),
    pytest.param("(" * 31 + "1" + ")" * 31, "invalid expression '" + ("(" * 31 + "1" + ")" * 31)[:60] + "...': nested more "
                 "than 30 levels deep (brackets and unary operators): split it into defines", id="31-parentheses"),
    pytest.param("-" * 31 + "1", "invalid expression '" + "-" * 31 + "1': nested more than 30 levels deep (brackets "
                 "and unary operators): split it into defines", id="31-unary-minus"),
    pytest.param("not " * 31 + "params.flag", "invalid expression '" + ("not " * 31 + "params.flag")[:60] + "...': "
                 "nested more than 30 levels deep (brackets and unary operators): split it into defines", id="31-not"),
    pytest.param("1" + " + 1" * 50, "invalid expression '" + ("1" + " + 1" * 50)[:60] + "...': more than 50 "
                 "operations nested: split it into defines", id="long-chain"),
    pytest.param("q(1, 'm^(9^(9^9))')", "unit 'm^(9^(9^9))': an exponent must be a plain number between -12 and 12, "
                 "one per factor (as in kg.m^2, s^-1, kg^0.5)", id="unit-tower"),
    pytest.param("q(1, 'km') ** 13", "a unit can be raised to a power between -12 and 12, not 13", id="unit-power"),
])
def test_bounds_are_static_problems(source, message):
    assert static_problem(source) == message


def test_within_the_bounds_expressions_type_compile_and_evaluate():
    # the deepest expressions the bounds let through are compiled by Jinja and Python without limit errors
    for source, value in [("(" * 30 + "1" + ")" * 30, 1), ("-" * 30 + "1", 1), ("-(" * 15 + "1" + ")" * 15, -1),
                          ("1" + " + 1" * 49, 50), ("abs(" * 25 + "-1" + ")" * 25, 1), ("2 ** 1000", 2**1000)]:
        typed(source)
        assert evaluate(source) == value


@pytest.mark.parametrize("source,params,message", [
    pytest.param("params.n ** params.n", {"n": 9**9}, "387420489 ** 387420489 is beyond the float range (about 1.8e308)",
                 id="power-of-parameters"),
    pytest.param("params.n * params.n", {"n": 2**1000}, "the result of '*' is beyond the float range (about 1.8e308)",
                 id="product-of-parameters"),
])
def test_bounds_at_evaluation(source, params, message):
    assert evaluation_problem(source, **params) == f"'{source}': {message}"


def test_lists_in_arithmetic_are_arrays_never_repeated_or_concatenated():
    # Python's list * int repeats: [0] * 10**8 was 800 MB; elementwise is what the static typing says
    np.testing.assert_array_equal(evaluate("[0] * 10 ** 8"), [0.0])
    np.testing.assert_array_equal(evaluate("array([1] * 10 ** 8)"), [1e8])
    np.testing.assert_array_equal(evaluate("[1, 2] + [3, 4]"), [4.0, 6.0])
    assert typed("[1, 2] + [3, 4]").shape == (2,)
    assert evaluation_problem("params.s * 3", s="ab") == "'params.s * 3' could not be evaluated: TypeError: arithmetic on a string"


# -- matrix algebra: @, inv, solve, det --------------------------------------------------------------------
def test_matrix_product_operator():
    m = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    v = np.array([1.0, 2.0, 3.0])
    np.testing.assert_array_equal(evaluate("params.m @ params.v", m=m, v=v), m @ v)
    np.testing.assert_array_equal(evaluate("params.m @ params.m @ params.v", m=m, v=v), m @ m @ v)
    assert evaluate("params.v @ params.v", v=v) == 14.0
    # '@' binds as '*' does (Python's precedence), to the left: 2 * m @ v is (2 * m) @ v
    np.testing.assert_array_equal(evaluate("2 * params.m @ params.v + 1", m=m, v=v), (2 * m) @ v + 1)
    assert evaluate("'a@b'") == "a@b"  # inside a string, '@' is a character


def test_static_types_of_the_matrix_product():
    assert typed("sc.rwa.sc_to_rw @ params.h") == number(NMS, (3,))
    assert typed("params.h @ params.h") == number(NMS * NMS, ())
    assert typed("params.matrix @ sc.rwa.sc_to_rw") == number(DIMENSIONLESS, (3, 3))
    assert typed("params.h @ params.matrix") == number(NMS, (3,))
    assert typed("params.rate @ params.rate").shape == ()  # a free dimension may match
    assert static_problem("params.matrix @ params.quat") == "'@' of shapes (3, 3) and (4,): inner dimensions differ (3 and 4)"
    assert static_problem("params.h @ 2") == "'@' needs arrays, got a scalar: multiply by a scalar with *"
    assert static_problem("params.h @ params.mode") == "'@' needs numbers, got a string"


def test_a_missing_matrix_product_is_hinted():
    # a 3x3 matrix times a 3-vector with '*' is elementwise in numpy's sense (broadcast rows): fcp
    # refuses the shapes and says what was probably meant
    assert static_problem("sc.rwa.sc_to_rw * params.h") == (
        "'*' combines shapes (3, 3) and (3,) (elementwise): for a matrix product write a @ b, or dot(a, b)")
    assert static_problem("params.h * params.quat") == "'*' combines shapes (3,) and (4,)"  # no product either


def test_inv_solve_det():
    m = np.array([[2.0, 0.0], [1.0, 4.0]])
    np.testing.assert_allclose(evaluate("inv(params.m) @ params.m", m=m), np.eye(2))
    np.testing.assert_allclose(evaluate("params.m @ solve(params.m, [1, 2])", m=m), [1.0, 2.0])
    assert evaluate("det(params.m)", m=m) == pytest.approx(8.0)
    assert evaluate("det(params.m)", m=np.array([[1.0, 2.0], [2.0, 4.0]])) == 0.0  # det tells a singular matrix


def test_singular_matrices_are_clear_errors():
    singular = np.array([[1.0, 2.0], [2.0, 4.0]])
    condition = f"{np.linalg.cond(singular):.3g}"  # rounding noise of an exactly singular matrix: > 1e15
    assert float(condition) > 1e15
    assert evaluation_problem("inv(params.m)", m=singular) == (
        f"'inv(params.m)': inv(): the matrix is singular (condition number {condition}, limit 1e+15): check the "
        "matrix, or the step that computed it")
    assert evaluation_problem("solve(params.m, [1, 2])", m=singular) == (
        f"'solve(params.m, [1, 2])': solve(): the matrix is singular (condition number {condition}, limit 1e+15): "
        "check the matrix, or the step that computed it")
    assert evaluation_problem("inv(params.m)", m=np.zeros((2, 2))) == (
        "'inv(params.m)': inv(): the matrix is singular (condition number inf, limit 1e+15): check the matrix, "
        "or the step that computed it")


def test_static_types_of_inv_solve_det():
    assert typed("inv(sc.rwa.sc_to_rw)") == number(DIMENSIONLESS, (3, 3))
    assert typed("solve(sc.rwa.sc_to_rw, params.h)") == number(NMS, (3,))
    assert typed("det(sc.rwa.sc_to_rw)") == number(DIMENSIONLESS, ())
    assert static_problem("inv(params.h)") == "inv() needs a square matrix, got array of shape (3,) in N.m.s"
    assert static_problem("solve(sc.rwa.sc_to_rw, params.quat)") == (
        "solve(a, b) of shapes (3, 3) and (4,): b needs 3 rows")
    assert static_problem("det(params.angle)") == "det() needs a square matrix, got scalar in deg"
