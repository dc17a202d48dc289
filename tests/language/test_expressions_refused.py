"""What the expression language refuses, each with its message (engine/language/expressions/).

Expressions are parsed by Python's ``ast`` but written in fcp's own syntax (Jinja's expression
syntax): Python's constructs beyond it are refused in the words of that syntax, a grouping the two
read differently is refused until brackets say which is meant, and at run time nothing of
Python's objects is reachable -- no attribute, no call but of a helper, no name but those of the
context.  The parts of the syntax Python has not (``true``, ``none``, ``x is none``) mean what
they always meant.
"""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from fcp.language.expressions import BOOL, Compiled, ExpressionProblem, number, parse
from fcp.language.units import DIMENSIONLESS
from tests.language.test_expressions import HELPERS, evaluate, evaluation_problem, static_problem, typed


# -- Python beyond fcp's syntax: refused by parse(), so by fcp validate and by a run ----------------
@pytest.mark.parametrize("source,message", [
    pytest.param("lambda: 1", "unexpected text after the expression: ':'", id="lambda"),
    pytest.param("lambda x: params.gain", "unexpected text after the expression: 'x'", id="lambda-with-argument"),
    pytest.param("[x for x in params.h]", "invalid expression '[x for x in params.h]': expected token ',', got 'for'",
                 id="list-comprehension"),
    pytest.param("sum(x for x in params.h)", "invalid expression 'sum(x for x in params.h)': expected token ',', got "
                 "'for'", id="generator"),
    pytest.param("(n := 1)", "invalid expression '(n := 1)': expected token ')', got ':'", id="walrus"),
    pytest.param("[*params.h]", "invalid expression '[*params.h]': unexpected '*'", id="starred-in-a-list"),
    pytest.param("f'{params.gain}'", "unexpected text after the expression: '{params.gain}'", id="f-string"),
    pytest.param("b'x'", "unexpected text after the expression: 'x'", id="bytes"),
    pytest.param("{1, 2}", "invalid expression '{1, 2}': expected token ':', got ','", id="set"),
    pytest.param("1j", "unexpected text after the expression: 'j'", id="complex"),
    pytest.param(".5", "invalid expression '.5': unexpected '.'", id="float-without-integer-part"),
    pytest.param("params.gain, 1", "unexpected text after the expression: ','", id="tuple-without-brackets"),
    pytest.param("~params.gain", "invalid expression '~params.gain': unexpected '~'", id="bitwise-not"),
    pytest.param("params.gain ^ 2", "invalid expression 'params.gain ^ 2': unexpected char '^' at 12", id="xor"),
    pytest.param("params.gain & 1", "invalid expression 'params.gain & 1': unexpected char '&' at 12", id="and"),
    pytest.param("params.gain << 1", "invalid expression 'params.gain << 1': unexpected '<'", id="shift"),
    pytest.param("params.gain # a comment", "invalid expression 'params.gain # a comment': unexpected char '#' at "
                 "12", id="comment"),
    pytest.param("params.gain if params.flag", "a conditional expression needs an else branch", id="if-without-else"),
    pytest.param("'a' ~ 'b'", "'Concat' expressions are not supported in fcp expressions", id="concatenation"),
])
def test_python_beyond_the_syntax_is_refused(source, message):
    with pytest.raises(ExpressionProblem) as caught:
        parse(source)
    assert str(caught.value) == message
    assert static_problem(source) == message


# -- groupings Python and the syntax read differently: brackets say which is meant ------------------------
POWER = "ambiguous without brackets: write (-a) ** b or -(a ** b), and (a ** b) ** c or a ** (b ** c)"


@pytest.mark.parametrize("source,message", [
    pytest.param("-2 ** 2", f"invalid expression '-2 ** 2': {POWER}", id="minus-and-power"),
    pytest.param("2 ** 3 ** 2", f"invalid expression '2 ** 3 ** 2': {POWER}", id="chain-of-powers"),
    pytest.param("params.gain + 1 is none", "invalid expression 'params.gain + 1 is none': ambiguous without "
                 "brackets: put brackets around what 'is none' tests, e.g. (a - b) is none", id="what-is-none-tests"),
])
def test_groupings_read_differently_are_refused(source, message):
    assert static_problem(source) == message


def test_with_brackets_each_grouping_is_accepted():
    for source, value in [("(-2) ** 2", 4), ("-(2 ** 2)", -4), ("(2 ** 3) ** 2", 64), ("2 ** (3 ** 2)", 512),
                          ("2 ** -1", 0.5), ("-2 * 3", -6), ("(params.x + 1) is none", False)]:
        assert evaluate(source, x=1.0) == value, source
    assert typed("(-params.gain) ** 2") == number(DIMENSIONLESS)


# -- the syntax's own literals and test keep their meaning ---------------------------------------------
def test_literals_and_the_none_test():
    assert evaluate("true") is True and evaluate("false") is False and evaluate("none") is None
    assert evaluate("True") is True and evaluate("None") is None
    assert evaluate("params.x is none", x=None) is True
    assert evaluate("params.x is not none", x=None) is False
    assert evaluate("not params.x is none", x=1.0) is True
    assert evaluate("1 if params.x is none else 2", x=None) == 1
    assert typed("params.flag is none") == BOOL
    assert typed("params.flag is not none and true") == BOOL
    assert static_problem("params.flag is None") == "only the test 'is none' is available, not 'is None'"


def test_names_python_reserves_and_dotted_indices_are_read_as_always():
    # x.lambda and x.0 are no Python, but they are the syntax's: a key named lambda, an element
    assert static_problem("params.lambda") == "unknown parameter 'lambda'"
    assert static_problem("params.gain + not") == (f"unknown name 'not' (did you mean 'dot'?): expressions reach "
                                                   f"params, sc, tm, steps and the helpers ({HELPERS})")
    assert evaluate("params.lambda + params.h.0", h=np.array([1.0, 2.0]), **{"lambda": 2.0}) == 3.0
    assert typed("params.h.0") == typed("params.h[0]")


def test_operators_keep_their_precedence():
    # the precedence of fcp's syntax, which is Python's for everything it accepts
    assert evaluate("1 + 2 * 3 - 4 / 2") == 5.0
    assert evaluate("not params.x < 1 and params.x < 3 or false", x=2.0) is True
    assert evaluate("1 < params.x <= 2 < 3", x=2.0) is True
    np.testing.assert_array_equal(evaluate("1 < params.v", v=np.array([0.0, 2.0])), [False, True])
    assert evaluate("params.x if params.x > 1 else 0 if params.x > 0 else -1", x=0.5) == 0
    assert evaluate("'a' 'b'") == "ab"


# -- calls, keywords and attributes: refused by the analysis ----------------------------------------------
@pytest.mark.parametrize("source,message", [
    pytest.param("__import__('os')", f"'__import__()' is not a helper function: the helpers are {HELPERS}",
                 id="dunder-call"),
    pytest.param("__builtins__", f"unknown name '__builtins__': expressions reach params, sc, tm, steps and the "
                 f"helpers ({HELPERS})", id="dunder-name"),
    pytest.param("round(params.gain, n=2)", "round(): pass arguments by position", id="keyword-argument"),
    pytest.param("max(*params.h)", "max(): pass arguments by position", id="starred-argument"),
    pytest.param("max(**params)", "max(): pass arguments by position", id="keyword-arguments-unpacked"),
    pytest.param("max(params.h)(1)", f"only names of helper functions can be called: the helpers are {HELPERS}",
                 id="call-of-a-call"),
    pytest.param("params.h.__class__.__mro__", "'.__class__' is not available on a value (array of shape (3,) in "
                 "N.m.s): '.' reaches only the entries of params, sc, tm and steps (use [index] for array elements)",
                 id="dunder-attribute"),
    pytest.param("{'a': params.gain}", "'Dict' expressions are not supported in fcp expressions", id="dict"),
])
def test_the_analysis_refuses(source, message):
    assert static_problem(source) == message


# -- at run time: nothing of Python is reachable ------------------------------------------------------------
@pytest.mark.parametrize("source,params,message", [
    pytest.param("__import__('os')", {}, "'__import__('os')': only the fcp helper functions can be called in "
                 "expressions", id="dunder-call"),
    pytest.param("params.x.__class__.__subclasses__()", {"x": 1.0}, "'params.x.__class__.__subclasses__()': "
                 "'.__class__' is not available on a float in fcp expressions", id="subclasses"),
    pytest.param("params.l.append(1)", {"l": [1]}, "'params.l.append(1)': '.append' is not available on a list in "
                 "fcp expressions", id="method-of-a-list"),
    pytest.param("max.__globals__", {}, "'max.__globals__': '.__globals__' is not available on a function in fcp "
                 "expressions", id="globals-of-a-helper"),
    pytest.param("max[0]", {}, "'max[0]': indexing a function is not available in fcp expressions",
                 id="index-of-a-helper"),
    pytest.param("params.s.format(1)", {"s": "{}"}, "'params.s.format(1)': '.format' is not available on a str in "
                 "fcp expressions", id="string-format"),
    pytest.param("params.none.x", {"none": None}, "'params.none.x': '.x' is not available on a NoneType in fcp "
                 "expressions", id="attribute-of-none"),
    pytest.param("max(params.f)", {"f": print}, None, id="a-function-as-an-argument-is-not-called"),
])
def test_the_sandbox_refuses(source, params, message):
    if message is None:  # max() of a function: numpy's error, never a call of it
        assert "could not be evaluated" in evaluation_problem(source, **params)
        return
    assert evaluation_problem(source, **params) == message


def test_names_outside_the_context_are_undefined():
    assert evaluation_problem("__builtins__") == "'__builtins__' is undefined"
    assert evaluation_problem("self") == "'self' is undefined"
    assert evaluation_problem("params.nope + 1") == (
        "'params.nope + 1': 'fcp.language.expressions.Namespace object' has no attribute 'nope'")


def test_filters_and_tests_are_refused_when_compiled():
    for source, message in [("params.x|round(2)", "No filter named 'round'."),
                            ("params.x is defined", "No test named 'defined'.")]:
        with pytest.raises(ExpressionProblem) as caught:
            Compiled(source).compile()
        assert str(caught.value) == f"invalid expression '{source}': {message}"


def test_an_expression_is_compiled_once():
    compiled = Compiled("params.x * 2")
    assert compiled.compile() is compiled.compile()
    assert [compiled.evaluate({"params": {"x": x}}) for x in (1.0, 2.0)] == [2.0, 4.0]


def test_the_procedure_language_does_not_import_jinja():
    # Jinja renders the run folder's templates (engine/run/artefacts.py); validation needs none of it
    probe = "import sys, fcp.language.procedure; print(sorted(m for m in sys.modules if m.startswith('jinja2')))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
