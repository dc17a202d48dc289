"""Expressions in procedures: Jinja expressions, statically typed with units and shapes, evaluated
in a sandbox to native Python/numpy values.

What an expression can reach: ``params``, ``sc``, ``tm``, ``steps`` and the helper functions of
:data:`HELPERS` — nothing else.  The sandbox refuses every attribute of every Python object (so
``x.tofile`` or ``x.__class__`` are unreachable); ``a.b`` only looks up key ``b`` of an fcp
namespace.  No ``eval``.

Static typing (:func:`analyse`) gives each expression an :class:`SType` (unit, shape, kind) from
the declared types of its sources, so that ``fcp validate`` finds unit mismatches, wrong shapes and
unknown references before anything runs.  Rules:

* ``+ - < <= ...`` need the same unit on both sides; a bare number literal takes the unit of the
  other side (``tm.t_wol + 10`` is 10 s);
* ``* /`` multiply units, ``x ** 2`` squares them; ``sqrt`` halves the powers;
* ``deg(x)`` needs x in rad, ``rad(x)`` needs x in deg: converting is always explicit;
* ``q(10, 's')`` is a literal with a unit;
* ``a @ b`` is the matrix product (inner dimensions agree, units multiply), as ``dot(a, b)``; a
  shape mismatch of ``*`` where a matrix product fits says so.

Arithmetic is elementwise, on lists too (a list is an array, never repeated or concatenated).

Every expression is handled in bounded time and memory (:data:`MAX_SOURCE`, :data:`MAX_NESTING`,
:data:`MAX_DEPTH`, :data:`MAX_INT_BITS`): Python integers are exact and unbounded, so
``9 ** (9 ** 9)`` would compute for minutes, and Jinja folds constant operators at compile time;
here every arithmetic operator goes through the sandbox's ``call_binop`` (never folded), powers
are estimated before they are computed, and integer literal arithmetic is folded by the analysis
with the same bounds, so that ``fcp validate`` refuses what the run would.
"""
from __future__ import annotations

import difflib
import math
import re
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Any, Callable

import numpy as np
from jinja2 import StrictUndefined, TemplateSyntaxError, nodes
from jinja2 import lexer as jinja_lexer
from jinja2.compiler import CodeGenerator, _make_binop
from jinja2.environment import TemplateExpression
from jinja2.exceptions import SecurityError, UndefinedError
from jinja2.lexer import Lexer, TokenStream
from jinja2.parser import _math_nodes as _MATH_NODES, Parser
from jinja2.sandbox import ImmutableSandboxedEnvironment

from fcp.language.timebase import TimeBaseError
from fcp.language.units import DEG, DIMENSIONLESS, RAD, Unit, UnitSyntaxError

NAMESPACES = ("params", "sc", "tm", "steps")


# ------------------------------------------------------------------------------------------------
# static types
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SType:
    """Static type of a value: kind, unit and shape (None where unknown)."""

    kind: str = "number"  # number | string | bool | time | none | any | namespace | function
    unit: Unit | None = DIMENSIONLESS
    shape: tuple | None = ()
    literal: bool = False  # a bare number: takes the unit of what it is combined with
    values: tuple | None = None  # possible values of an enum-typed string
    path: str = ""  # for namespaces: the reference path so far

    def describe(self) -> str:
        if self.kind == "number":
            shape = "scalar" if self.shape == () else ("array" if self.shape is None else
                    "array of shape " + shape_text(self.shape))
            unit = "unit unknown" if self.unit is None else ("no unit" if self.literal else f"in {self.unit}")
            return f"{shape} {unit}"
        if self.kind == "time":
            return "a date (OBT or UTC)"
        return {"string": "a string", "bool": "a boolean", "none": "none", "any": "a value"}.get(self.kind, self.kind)


ANY = SType(kind="any", unit=None, shape=None)
BOOL = SType(kind="bool", unit=None, shape=())
STRING = SType(kind="string", unit=None, shape=())


def number(unit: Unit | None, shape: tuple | None = ()) -> SType:
    return SType("number", unit, shape)


class ExpressionProblem(Exception):
    """A static mistake in one expression (message only; the caller adds file:line)."""


class Scope:
    """What static analysis may reference.  Subclassed by the validator, which knows the procedure."""

    def param(self, name: str) -> SType:  # pragma: no cover - interface
        raise ExpressionProblem(f"unknown parameter '{name}'")

    def sc(self, path: tuple[str, ...]) -> SType | dict:  # pragma: no cover
        raise ExpressionProblem("no spacecraft database")

    def tm(self, name: str) -> SType:  # pragma: no cover
        raise ExpressionProblem(f"unknown telemetry item '{name}'")

    def step_output(self, step: str, output: str) -> SType:  # pragma: no cover
        raise ExpressionProblem(f"unknown step '{step}'")

    def define_reference(self, name: str) -> str | None:
        """``steps.<id>.<name>`` when ``name`` is a define above the one being typed, in its step
        (a hint for an author who wrote the bare name)."""
        return None


@dataclass
class Analysis:
    stype: SType
    refs: list[str] = field(default_factory=list)  # dotted references, in order of appearance
    tree: nodes.Expr | None = None  # the parsed expression, for Compiled (parsed once)


# ------------------------------------------------------------------------------------------------
# helpers callable from expressions (runtime implementation + static rule)
# ------------------------------------------------------------------------------------------------
def _asarray(x):
    return np.asarray(x, dtype=float)


def _norm(x):
    return float(np.linalg.norm(_asarray(x)))


def _reduce(fn):
    def apply(*args):
        if len(args) == 1:
            return fn(_asarray(args[0]))
        return fn(np.array([_asarray(a) for a in args]), axis=0)

    return apply


class Refused(ValueError):
    """A helper or an operator refuses its operands (singular matrix, result beyond the bounds):
    the message is complete, for the author."""


# a matrix whose condition number exceeds this is singular in double precision: its inverse or a
# solution would be noise (np.linalg only refuses exactly singular matrices)
SINGULAR_CONDITION = 1e15


def _regular(name: str, m) -> np.ndarray:
    m = _asarray(m)
    if m.ndim != 2 or m.shape[0] != m.shape[1]:
        raise Refused(f"{name}() needs a square matrix, got shape {m.shape}")
    condition = np.linalg.cond(m) if m.size and np.all(np.isfinite(m)) else math.inf
    if not condition <= SINGULAR_CONDITION:
        raise Refused(f"{name}(): the matrix is singular (condition number {condition:.3g}, limit "
                         f"{SINGULAR_CONDITION:.0e}): check the matrix, or the step that computed it")
    return m


def _inv(m):
    return np.linalg.inv(_regular("inv", m))


def _solve(a, b):
    return np.linalg.solve(_regular("solve", a), _asarray(b))


def _det(m):
    m = _asarray(m)
    if m.ndim != 2 or m.shape[0] != m.shape[1]:
        raise Refused(f"det() needs a square matrix, got shape {m.shape}")
    return float(np.linalg.det(m))


RUNTIME_HELPERS: dict[str, Callable] = {
    "abs": lambda x: np.abs(x) if isinstance(x, (np.ndarray, list, tuple)) else abs(x),
    "max": _reduce(lambda a, axis=None: np.max(a, axis=axis) if axis is not None else float(np.max(a))),
    "min": _reduce(lambda a, axis=None: np.min(a, axis=axis) if axis is not None else float(np.min(a))),
    "sum": lambda x: float(np.sum(_asarray(x))),
    "mean": lambda x: float(np.mean(_asarray(x))),
    "norm": _norm,
    "dot": lambda a, b: np.dot(_asarray(a), _asarray(b)),
    "cross": lambda a, b: np.cross(_asarray(a), _asarray(b)),
    "transpose": lambda m: _asarray(m).T,
    "inv": _inv,
    "solve": _solve,
    "det": _det,
    "array": _asarray,
    "deg": np.degrees,
    "rad": np.radians,
    "sqrt": np.sqrt,
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "asin": np.arcsin,
    "acos": np.arccos,
    "atan2": np.arctan2,
    "exp": np.exp,
    "log": np.log,
    "round": lambda x, n=0: round(float(x), int(n)),
    "len": len,
    "all": lambda x: bool(np.all(x)),
    "any": lambda x: bool(np.any(x)),
    "q": lambda value, unit: _asarray(value) if isinstance(value, (list, tuple)) else value,
    "convert": lambda value, source, target: _asarray(value) * Unit.parse(source).factor_to(Unit.parse(target))
    if isinstance(value, (list, tuple, np.ndarray)) else value * Unit.parse(source).factor_to(Unit.parse(target)),
}
CONSTANTS = {"pi": math.pi}

HELP = {
    "abs(x)": "absolute value, elementwise; same unit",
    "max(x) / max(a, b, ...)": "largest element of an array, or elementwise largest of several; same unit",
    "min(x) / min(a, b, ...)": "smallest, as max",
    "sum(x), mean(x)": "sum / mean of the elements; same unit",
    "norm(v)": "Euclidean norm; same unit",
    "dot(a, b)": "dot or matrix product; units multiply",
    "a @ b": "matrix product (matrix @ matrix, matrix @ vector, vector @ vector); units multiply",
    "inv(m)": "inverse of a square matrix; unit 1/unit (an error if the matrix is singular)",
    "solve(a, b)": "x such that a @ x = b (a square, b a vector or matrix); unit b/a (an error if a is singular)",
    "det(m)": "determinant of a square matrix; unit to the power n",
    "cross(a, b)": "cross product of 3-vectors; units multiply",
    "transpose(m)": "matrix transpose",
    "array(x)": "a list as a numpy array",
    "deg(x)": "radians to degrees (x must be in rad)",
    "rad(x)": "degrees to radians (x must be in deg)",
    "sqrt(x)": "square root; unit powers halved",
    "sin, cos, tan (x in rad)": "trigonometric functions, dimensionless result",
    "asin, acos, atan2(y, x)": "inverse trigonometric functions, result in rad",
    "exp(x), log(x)": "x dimensionless",
    "round(x, n)": "rounded to n decimals",
    "len(x)": "number of elements",
    "all(x), any(x)": "booleans of an array",
    "q(value, 'unit')": "a literal with a unit, e.g. q(10, 's')",
    "convert(x, 'from', 'to')": "x (in unit 'from') converted to 'to', e.g. convert(a, 'deg/s/min', 'deg/s^2')",
    "pi": "3.14159...",
}


# ------------------------------------------------------------------------------------------------
# sandbox
# ------------------------------------------------------------------------------------------------
class Namespace(Mapping):
    """A read-only mapping whose keys expressions reach with ``a.b`` (and ``a['b']``)."""

    def __init__(self, name: str, data: Mapping | None = None, resolver: Callable[[str], Any] | None = None):
        self._name = name
        self._data = dict(data or {})
        self._resolver = resolver

    def __getitem__(self, key):
        if key not in self._data and self._resolver is not None:
            self._data[key] = self._resolver(key)
        return self._data[key]

    def __contains__(self, key):
        return key in self._data or self._resolver is not None

    def __iter__(self):
        return iter(self._data)

    def __len__(self):
        return len(self._data)

    def __repr__(self):
        return f"<{self._name}>"


# ------------------------------------------------------------------------------------------------
# bounds: every expression is parsed, typed and evaluated in bounded time and memory
# ------------------------------------------------------------------------------------------------
MAX_SOURCE = 4000  # characters of one expression
MAX_NESTING = 30  # brackets, and unary operators in a row, nested (Jinja's parser recurses on each)
MAX_DEPTH = 50  # operators, calls and subscripts nested in the parsed expression
MAX_INT_BITS = 1024  # integers beyond the float range (about 1.8e308) are refused


def _bounded_int(value, what: str):
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > MAX_INT_BITS:
        raise Refused(f"{what} is beyond the float range (about 1.8e308)")
    return value


def _operand(value):
    """A list or tuple in arithmetic is an array (elementwise, as the static typing reads it), never
    Python's repetition or concatenation: ``[0] * 10**8`` is ``[1e8]``, not 10**8 zeros."""
    if isinstance(value, (list, tuple)):
        return _asarray(value)
    if isinstance(value, (str, bytes)):
        raise TypeError("arithmetic on a string")
    return value


def _power(base, exponent):
    # int ** int is exact in Python and unbounded: 9 ** (9 ** 9) would take minutes; estimate the
    # size of the result before computing it
    if isinstance(base, int) and isinstance(exponent, int) and exponent > 0 and abs(base) > 1:
        if exponent * (abs(base).bit_length() - 1) > MAX_INT_BITS:
            raise Refused(f"{base} ** {exponent} is beyond the float range (about 1.8e308)")
    return base**exponent


def _matmul(a, b):
    a, b = _asarray(a), _asarray(b)
    if a.ndim == 0 or b.ndim == 0:
        raise Refused("'@' needs arrays (use * with a scalar)")
    return np.matmul(a, b)


_BINOPS: dict[str, Callable] = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, "/": lambda a, b: a / b,
    "//": lambda a, b: a // b, "%": lambda a, b: a % b, "**": _power, "@": _matmul,
}


def matmul_node(left: nodes.Expr, right: nodes.Expr, lineno: int) -> nodes.Mul:
    """``a @ b``: Jinja has no ``@`` and refuses new node types, so a matrix product is a ``Mul``
    node marked ``fcp_matmul`` -- the analysis types it and the code generator compiles it as ``@``."""
    node = nodes.Mul(left, right, lineno=lineno)
    node.fcp_matmul = True
    return node


def is_matmul(node: nodes.Node) -> bool:
    return getattr(node, "fcp_matmul", False)


class _FcpLexer(Lexer):
    """Jinja's lexer with the operator ``@`` (a token of type ``matmul``)."""

    def __init__(self, environment):
        super().__init__(environment)
        with_matmul = re.compile(f"(@|{jinja_lexer.operator_re.pattern[1:-1]})")
        for rules in self.rules.values():
            for i, rule in enumerate(rules):
                if rule.pattern is jinja_lexer.operator_re:
                    rules[i] = rule._replace(pattern=with_matmul)

    def wrap(self, stream, name=None, filename=None):
        def matmul_tokens(stream):
            for lineno, token, value in stream:
                yield (lineno, "matmul", value) if token == "operator" and value == "@" else (lineno, token, value)

        return super().wrap(matmul_tokens(stream), name, filename)


class _FcpParser(Parser):
    """Jinja's expression parser with ``@`` at the precedence of ``*`` (as in Python)."""

    def parse_math2(self) -> nodes.Expr:
        lineno = self.stream.current.lineno
        left = self.parse_pow()
        while self.stream.current.type in ("mul", "div", "floordiv", "mod", "matmul"):
            kind = self.stream.current.type
            next(self.stream)
            right = self.parse_pow()
            left = matmul_node(left, right, lineno) if kind == "matmul" else _MATH_NODES[kind](left, right, lineno=lineno)
            lineno = self.stream.current.lineno
        return left


class _FcpCodeGenerator(CodeGenerator):
    _visit_matmul = _make_binop("@")
    _visit_mul = _make_binop("*")

    def visit_Mul(self, node, frame):
        (self._visit_matmul if is_matmul(node) else self._visit_mul)(node, frame)

    def visit_Tuple(self, node, frame):
        # m[:, 0] parses as m[(Slice, 0)]: Jinja would write "(:, 0)", which is no Python; a
        # slice inside a tuple becomes slice(start, stop, step)
        if not any(isinstance(item, nodes.Slice) for item in node.items):
            return super().visit_Tuple(node, frame)
        self.write("(")
        for item in node.items:
            if isinstance(item, nodes.Slice):
                self.write("slice(")
                for k, part in enumerate((item.start, item.stop, item.step)):
                    if k:
                        self.write(", ")
                    if part is None:
                        self.write("None")
                    else:
                        self.visit(part, frame)
                self.write(")")
            else:
                self.visit(item, frame)
            self.write(", ")
        self.write(")")


def _whole_index(argument):
    """An index as Python takes it: database integers (table rows, axes) are stored as floats."""
    if isinstance(argument, (float, np.floating)):
        if float(argument) != int(argument):
            raise IndexError(f"index {argument} is not an integer")
        return int(argument)
    return argument


class _FcpSandbox(ImmutableSandboxedEnvironment):
    """Sandbox that reaches keys of namespaces and nothing of any object's attributes.

    Every arithmetic operator goes through :meth:`call_binop` (bounded integers and powers, lists as
    arrays) -- which also keeps Jinja from folding constants such as ``9 ** (9 ** 9)`` at compile
    time, as it does for operators it does not intercept.
    """

    intercepted_binops = frozenset(_BINOPS)
    code_generator_class = _FcpCodeGenerator

    @property
    def lexer(self):
        return _lexer()

    def call_binop(self, context, operator, left, right):
        result = _BINOPS[operator](_operand(left), _operand(right))
        return _bounded_int(result, f"the result of '{operator}'")

    def is_safe_attribute(self, obj, attr, value):
        return False

    def is_safe_callable(self, obj):
        return any(obj is helper for helper in RUNTIME_HELPERS.values())

    def getattr(self, obj, attribute):
        if isinstance(obj, Mapping):
            try:
                return obj[attribute]
            except KeyError:
                return self.undefined(obj=obj, name=attribute)
        raise SecurityError(f"'.{attribute}' is not available on a {type(obj).__name__} in fcp expressions")

    def getitem(self, obj, argument):
        if isinstance(obj, Mapping):
            try:
                return obj[argument]
            except KeyError:
                return self.undefined(obj=obj, name=argument)
        if isinstance(obj, (list, tuple, np.ndarray, str)):
            if isinstance(argument, tuple):  # m[i, j], m[:, 0]: lists are arrays in expressions
                return np.asarray(obj)[tuple(_whole_index(a) for a in argument)]
            return obj[_whole_index(argument)]
        raise SecurityError(f"indexing a {type(obj).__name__} is not available in fcp expressions")

    def call(__self, __context, __obj, *args, **kwargs):  # noqa: N805 - jinja's signature
        if not __self.is_safe_callable(__obj):
            raise SecurityError("only the fcp helper functions can be called in expressions")
        return __obj(*args, **kwargs)


# optimized=False: no constant folding at compile time (call_binop refuses it anyway)
ENV = _FcpSandbox(undefined=StrictUndefined, optimized=False)
ENV.globals.clear()
ENV.filters.clear()
ENV.tests.clear()
ENV.tests.update({"none": lambda x: x is None})
ENV.globals.update(RUNTIME_HELPERS)
ENV.globals.update(CONSTANTS)


@lru_cache(maxsize=1)
def _lexer() -> _FcpLexer:
    return _FcpLexer(ENV)


class EvaluationError(Exception):
    """An expression failed at run time (message only; the caller adds where)."""


_OPEN, _CLOSE = ("lparen", "lbracket", "lbrace"), ("rparen", "rbracket", "rbrace")
_AFTER_OPERAND = ("name", "integer", "float", "string", "rparen", "rbracket", "rbrace")


def _check_nesting(tokens: list) -> None:
    """Refuse, before Jinja's recursive parser sees them, more than MAX_NESTING nested brackets
    and unary operators (``((((1))))``, ``- - - 1``, ``not not x``)."""
    runs: list[int] = []  # unary operators in a row, per open bracket
    run = 0
    previous = None
    for token in tokens:
        kind = token.type
        if kind in _OPEN:
            runs.append(run)
            run = 0
        elif kind in _CLOSE:
            if runs:
                runs.pop()
            run = 0
        elif (kind in ("sub", "add") and previous not in _AFTER_OPERAND) or (kind == "name" and token.value == "not"):
            run += 1
        else:
            run = 0
        previous = kind if not (kind == "name" and token.value in ("not", "and", "or", "in", "if", "else", "is")) else "keyword"
        if len(runs) + sum(runs) + run > MAX_NESTING:
            raise ExpressionProblem(f"nested more than {MAX_NESTING} levels deep (brackets and unary operators): "
                                    "split it into defines")


def _check_depth(tree: nodes.Node) -> None:
    """Refuse parsed expressions deeper than MAX_DEPTH (a chain ``1+1+...+1`` is as deep as it is
    long): the analysis, Jinja's code generator and Python's compiler all recurse on the tree."""
    stack = [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise ExpressionProblem(f"more than {MAX_DEPTH} operations nested: split it into defines")
        stack.extend((child, depth + 1) for child in node.iter_child_nodes())


def parse(source: str) -> nodes.Expr:
    """Parse ``source`` as one Jinja expression; raise ExpressionProblem on syntax errors."""
    if not isinstance(source, str) or not source.strip():
        raise ExpressionProblem("empty expression")
    if len(source) > MAX_SOURCE:
        raise ExpressionProblem(f"expression of {len(source)} characters (limit {MAX_SOURCE}): split it into defines")
    return _parse(source)


@lru_cache(maxsize=2048)
def _parse(source: str) -> nodes.Expr:
    # cached: the validator reads some expressions twice (the steps a telemetry need waits for);
    # the tree is never modified afterwards
    tokens = None
    try:
        tokens = list(_lexer().tokenize(source, state="variable"))
        _check_nesting(tokens)
    except ExpressionProblem as exc:
        raise ExpressionProblem(f"invalid expression '{_shortened(source)}': {exc}") from None
    except TemplateSyntaxError:
        pass  # reported by the parser below, with its own words
    try:
        parser = _FcpParser(ENV, source, state="variable")
        if tokens is not None:  # lexed once: the parser reads the tokens the check has read
            parser.stream = TokenStream(tokens, None, None)
        expr = parser.parse_expression()
        if not parser.stream.eos:
            raise ExpressionProblem(f"unexpected text after the expression: '{parser.stream.current.value}'")
    except TemplateSyntaxError as exc:
        # Jinja speaks of a template; an fcp author wrote an expression
        message = (exc.message or "").replace("end of template", "end of the expression").rstrip(".")
        raise ExpressionProblem(f"invalid expression '{source}': {message}") from None
    except RecursionError:  # a safety net: _check_nesting keeps the parser well within the limit
        raise ExpressionProblem(f"invalid expression '{_shortened(source)}': nested too deeply "
                                f"(limit {MAX_NESTING} levels): split it into defines") from None
    try:
        if tokens is None or len(tokens) > MAX_DEPTH:  # a tree is never deeper than it has tokens
            _check_depth(expr)
    except ExpressionProblem as exc:
        raise ExpressionProblem(f"invalid expression '{_shortened(source)}': {exc}") from None
    return expr


def _shortened(source: str, limit: int = 60) -> str:
    return source if len(source) <= limit else source[:limit] + "..."


class Compiled:
    """A parsed expression, compiled to Python code when first evaluated (``fcp validate`` never
    evaluates, so never compiles)."""

    def __init__(self, source: str, tree: nodes.Expr | None = None):
        self.source = source
        self._tree = tree if tree is not None else parse(source)
        self._expression = None

    def compile(self) -> Callable:
        """The compiled expression; raise ExpressionProblem if Python cannot compile it."""
        if self._expression is None:
            body = [nodes.Assign(nodes.Name("result", "store"), self._tree, lineno=1)]
            template = nodes.Template(body, lineno=1)
            template.set_environment(ENV)
            try:
                with warnings.catch_warnings():
                    # Python's compiler warns about code that can only fail: a mistake of the
                    # author, never a printed warning
                    warnings.simplefilter("error", SyntaxWarning)
                    self._expression = TemplateExpression(ENV.from_string(template), False)
            except TemplateSyntaxError as exc:
                raise ExpressionProblem(f"invalid expression '{_shortened(self.source)}': {exc.message}") from None
            except (SyntaxError, RecursionError, MemoryError) as exc:
                raise ExpressionProblem(f"invalid expression '{_shortened(self.source)}': "
                                        f"{getattr(exc, 'msg', None) or type(exc).__name__}") from None
        return self._expression

    def evaluate(self, context: Mapping[str, Any]):
        try:
            expression = self.compile()
        except ExpressionProblem as exc:
            raise EvaluationError(str(exc)) from None
        try:
            value = expression(**context)
        except (UndefinedError, SecurityError, TimeBaseError, Refused) as exc:
            raise EvaluationError(f"'{self.source}': {exc}") from None
        except (TypeError, ValueError, IndexError, KeyError, ZeroDivisionError, ArithmeticError) as exc:
            raise EvaluationError(f"'{self.source}' could not be evaluated: {type(exc).__name__}: {exc}") from None
        except RecursionError:
            raise EvaluationError(f"'{_shortened(self.source)}' could not be evaluated: nested too deeply") from None
        except MemoryError:
            raise EvaluationError(f"'{_shortened(self.source)}' could not be evaluated: out of memory "
                                  f"(the values it builds are too large)") from None
        if isinstance(value, StrictUndefined):
            raise EvaluationError(f"'{self.source}' is undefined")
        return value


# ------------------------------------------------------------------------------------------------
# static analysis
# ------------------------------------------------------------------------------------------------
def analyse(source: str, scope: Scope) -> Analysis:
    """Static type and references of ``source``; raise ExpressionProblem with every mistake."""
    expr = parse(source)
    refs: list[str] = []
    try:
        stype = _Analyser(scope, refs).visit(expr)
    except UnitSyntaxError as exc:  # a unit algebra beyond its bounds (e.g. x * x * ... * x in km)
        raise ExpressionProblem(str(exc)) from None
    if stype.kind in ("namespace", "function"):
        raise ExpressionProblem(f"'{source}' names {stype.path or 'a function'}, not a value: reference an entry inside it")
    return Analysis(stype, refs, expr)


def _same_unit(a: SType, b: SType, what: str) -> Unit | None:
    """Unit of combining a and b with + - or a comparison; literals adopt the other unit."""
    if a.literal and not b.literal:
        return b.unit
    if b.literal and not a.literal:
        return a.unit
    if a.unit is None or b.unit is None:
        return a.unit or b.unit
    if not a.unit.same_as(b.unit):
        hint = ""
        if {a.unit.factor_to(DEG) is not None, b.unit.factor_to(DEG) is not None} == {True}:
            hint = ": convert explicitly with rad(...) or deg(...)"
        raise ExpressionProblem(f"{what} mixes {a.unit} and {b.unit}{hint}")
    return a.unit


def _broadcast(a: tuple | None, b: tuple | None, what: str) -> tuple | None:
    if a is None or b is None:
        return None
    if a == ():
        return b
    if b == ():
        return a
    if len(a) == len(b) and all(x is None or y is None or x == y for x, y in zip(a, b)):
        return tuple(x if x is not None else y for x, y in zip(a, b))
    raise ExpressionProblem(f"{what} combines shapes {shape_text(a)} and {shape_text(b)}")


def shape_text(shape) -> str:
    """``(n, 3)`` for a shape with a free first dimension, ``scalar`` for (), ``unknown`` for None."""
    if shape is None:
        return "unknown"
    if shape == ():
        return "scalar"
    return "(" + ", ".join("n" if d is None else str(d) for d in shape) + ("," if len(shape) == 1 else "") + ")"



class _Analyser:
    def __init__(self, scope: Scope, refs: list[str]):
        self.scope = scope
        self.refs = refs

    def visit(self, node: nodes.Node) -> SType:
        method = getattr(self, "visit_" + type(node).__name__, None)
        if method is None:
            raise ExpressionProblem(f"'{type(node).__name__}' expressions are not supported in fcp expressions")
        return method(node)

    # -- leaves -----------------------------------------------------------------------------------
    def visit_Const(self, node):
        value = node.value
        if isinstance(value, bool):
            return BOOL
        if isinstance(value, (int, float)):
            if not math.isfinite(value) if isinstance(value, float) else value.bit_length() > MAX_INT_BITS:
                raise ExpressionProblem("a number literal beyond the float range (about 1.8e308)")
            return SType("number", DIMENSIONLESS, (), literal=True)
        if isinstance(value, str):
            return replace(STRING, values=(value,))
        if value is None:
            return SType("none", None, None)
        return ANY

    def visit_List(self, node):
        if not node.items:
            return SType("number", None, (0,))
        items = [self.visit(item) for item in node.items]
        if all(i.kind == "number" for i in items):
            unit_holder = items[0]
            for other in items[1:]:
                unit = _same_unit(unit_holder, other, "a list")
                unit_holder = replace(unit_holder, unit=unit, literal=unit_holder.literal and other.literal)
            shapes = {i.shape for i in items}
            inner = items[0].shape if len(shapes) == 1 else None
            shape = None if inner is None else (len(items), *inner)
            return SType("number", unit_holder.unit, shape, literal=unit_holder.literal)
        return ANY

    visit_Tuple = visit_List

    def visit_Name(self, node):
        if node.name in NAMESPACES:
            return SType("namespace", None, None, path=node.name)
        if node.name in RUNTIME_HELPERS:
            return SType("function", None, None, path=node.name)
        if node.name in CONSTANTS:
            return SType("number", DIMENSIONLESS, (), literal=True)
        reference = self.scope.define_reference(node.name)
        if reference:
            raise ExpressionProblem(f"unknown name '{node.name}': a define above is reached as '{reference}'")
        close = difflib.get_close_matches(node.name, [*NAMESPACES, *RUNTIME_HELPERS, *CONSTANTS], n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise ExpressionProblem(f"unknown name '{node.name}'{hint}: expressions reach params, sc, tm, steps and the helpers ({', '.join(sorted(RUNTIME_HELPERS))})")

    # -- references ---------------------------------------------------------------------------------
    def visit_Getattr(self, node):
        return self._member(self.visit(node.node), node.attr)

    def visit_Getitem(self, node):
        base = self.visit(node.node)
        if isinstance(node.arg, nodes.Tuple):
            return self._multi_index(base, node.arg.items)
        if isinstance(node.arg, nodes.Slice):
            if base.kind != "number" or base.shape == ():
                raise ExpressionProblem("slices apply to arrays only" + (", not to a scalar" if base.shape == () else ""))
            for part in (node.arg.start, node.arg.stop, node.arg.step):
                if part is not None:
                    self.visit(part)
            shape = None if base.shape is None or not base.shape else (None, *base.shape[1:])
            return replace(base, shape=shape)
        if base.kind == "namespace":
            if isinstance(node.arg, nodes.Const) and isinstance(node.arg.value, str):
                return self._member(base, node.arg.value)
            key = self.visit(node.arg)
            if key.kind == "string" and key.values:
                options = [self._member(base, value) for value in key.values]
                return _union(options, base.path)
            raise ExpressionProblem(f"{base.path}[...] needs a string key or an enum parameter, got {key.describe()}")
        index = self.visit(node.arg)
        if base.kind == "any":
            return ANY
        if base.kind != "number":
            raise ExpressionProblem(f"cannot index {base.describe()}")
        if index.kind != "number" or (index.unit is not None and not index.unit.is_dimensionless):
            raise ExpressionProblem(f"an index must be a dimensionless integer, got {index.describe()}")
        if base.shape == ():
            raise ExpressionProblem("cannot index a scalar")
        if base.shape is None:
            return replace(base, shape=None, literal=base.literal)
        constant = node.arg.value if isinstance(node.arg, nodes.Const) else None
        if isinstance(node.arg, nodes.Neg) and isinstance(node.arg.node, nodes.Const):  # Jinja parses -1 as Neg(1)
            constant = -node.arg.node.value if isinstance(node.arg.node.value, int) else None
        if isinstance(constant, int) and not isinstance(constant, bool) and base.shape[0] is not None:
            if not -base.shape[0] <= constant < base.shape[0]:
                raise ExpressionProblem(f"index {constant} is out of range for an array of shape {shape_text(base.shape)}")
        return replace(base, shape=base.shape[1:])

    def _multi_index(self, base: SType, items: list) -> SType:
        """``m[i, j]``, ``m[:, 0]``, ``m[1:3, :]``: an index drops its dimension, a slice keeps it."""
        if base.kind == "any":
            for item in items:
                if not isinstance(item, nodes.Slice):
                    self.visit(item)
            return ANY
        if base.kind != "number" or base.shape == ():
            raise ExpressionProblem(f"cannot index {base.describe()}" if base.kind != "number" else "cannot index a scalar")
        if base.shape is not None and len(items) > len(base.shape):
            raise ExpressionProblem(f"{len(items)} indices for an array of shape {shape_text(base.shape)}")
        shape = []
        for k, item in enumerate(items):
            dim = base.shape[k] if base.shape is not None else None
            if isinstance(item, nodes.Slice):
                parts = [part for part in (item.start, item.stop, item.step) if part is not None]
                for part in parts:
                    self._check_index(self.visit(part))
                shape.append(dim if not parts else None)  # ':' keeps the length, a cut does not say
                continue
            self._check_index(self.visit(item))
            constant = item.value if isinstance(item, nodes.Const) else None
            if isinstance(item, nodes.Neg) and isinstance(item.node, nodes.Const):  # Jinja parses -1 as Neg(1)
                constant = -item.node.value if isinstance(item.node.value, int) else None
            if isinstance(constant, int) and not isinstance(constant, bool) and dim is not None and not -dim <= constant < dim:
                raise ExpressionProblem(f"index {constant} is out of range for dimension {k + 1} of an array of shape "
                                        f"{shape_text(base.shape)}")
        if base.shape is None:
            return replace(base, shape=None)
        return replace(base, shape=(*shape, *base.shape[len(items):]))

    @staticmethod
    def _check_index(index: SType) -> None:
        if index.kind == "any":
            return
        if index.kind != "number" or index.shape != () or (index.unit is not None and not index.unit.is_dimensionless):
            raise ExpressionProblem(f"an index must be a dimensionless integer, got {index.describe()}")

    def _member(self, base: SType, key: str) -> SType:
        if base.kind != "namespace":
            raise ExpressionProblem(f"'.{key}' is not available on a value ({base.describe()}): '.' reaches only the entries "
                                    "of params, sc, tm and steps (use [index] for array elements)")
        path = f"{base.path}.{key}"
        parts = path.split(".")
        root = parts[0]
        if root == "params":
            if len(parts) > 2:
                raise ExpressionProblem(f"'{path}': a parameter has no members")
            self.refs.append(path)
            return self.scope.param(key)
        if root == "tm":
            if len(parts) > 2:
                raise ExpressionProblem(f"'{path}': a telemetry item has no members")
            self.refs.append(path)
            return self.scope.tm(key)
        if root == "steps":
            if len(parts) == 2:
                return SType("namespace", None, None, path=path)
            self.refs.append(path)
            return self.scope.step_output(parts[1], parts[2])
        found = self.scope.sc(tuple(parts[1:]))
        if isinstance(found, SType):
            self.refs.append(path)
            return found
        return SType("namespace", None, None, path=path)

    # -- operators --------------------------------------------------------------------------------
    def _arith(self, node, op: str):
        a, b = self.visit(node.left), self.visit(node.right)
        if op in "+-":
            if a.kind == "time" or b.kind == "time":
                return self._time_arith(a, b, op)
            self._numbers(a, b, op)
            unit = _same_unit(a, b, f"'{op}'")
            return SType("number", unit, _broadcast(a.shape, b.shape, f"'{op}'"), literal=a.literal and b.literal)
        self._numbers(a, b, op)
        try:
            shape = _broadcast(a.shape, b.shape, f"'{op}'")
        except ExpressionProblem as exc:
            if op == "*" and _matmul_shape(a.shape, b.shape) is not None:
                raise ExpressionProblem(f"{exc} (elementwise): for a matrix product write a @ b, or dot(a, b)") from None
            raise
        if a.unit is None or b.unit is None:
            unit = None
        elif op == "*":
            unit = a.unit * b.unit
        elif op == "/":
            unit = a.unit / b.unit
        else:  # // and %
            unit = _same_unit(a, b, f"'{op}'") if op == "%" else a.unit / b.unit
        return SType("number", unit, shape, literal=a.literal and b.literal)

    def _time_arith(self, a: SType, b: SType, op: str) -> SType:
        from fcp.language.units import SECOND

        duration = SType("number", SECOND, ())
        if a.kind == "time" and b.kind == "time":
            if op == "+":
                raise ExpressionProblem("cannot add two dates: add a duration in s to a date")
            return duration
        other = b if a.kind == "time" else a
        if a.kind != "time" and op == "-":
            raise ExpressionProblem("cannot subtract a date from a duration")
        if other.kind != "number" or (other.unit is not None and not other.literal and not other.unit.same_as(SECOND)):
            raise ExpressionProblem(f"a date {op} {other.describe()}: add or subtract a duration in s")
        return SType("time", SECOND, ())

    def _numbers(self, a: SType, b: SType, op: str) -> None:
        for side in (a, b):
            if side.kind not in ("number", "any"):
                raise ExpressionProblem(f"'{op}' needs numbers, got {side.describe()}")

    def visit_Add(self, node):
        return self._arith(node, "+")

    def visit_Sub(self, node):
        return self._arith(node, "-")

    def visit_Mul(self, node):
        return self._matmul(node) if is_matmul(node) else self._arith(node, "*")

    def visit_Div(self, node):
        return self._arith(node, "/")

    def _matmul(self, node):
        a, b = self.visit(node.left), self.visit(node.right)
        self._numbers(a, b, "@")
        return _product_type("'@'", a, b)

    def visit_FloorDiv(self, node):
        return self._arith(node, "//")

    def visit_Mod(self, node):
        return self._arith(node, "%")

    def visit_Pow(self, node):
        base, exponent = self.visit(node.left), self.visit(node.right)
        self._numbers(base, exponent, "**")
        _fold(node)
        if exponent.unit is not None and not exponent.unit.is_dimensionless:
            raise ExpressionProblem(f"an exponent must be dimensionless, got {exponent.describe()}")
        if isinstance(node.right, nodes.Const) and isinstance(node.right.value, (int, float)):
            if base.unit is None:
                unit = None
            elif base.unit.is_dimensionless:
                unit = DIMENSIONLESS
            else:
                unit = base.unit ** node.right.value
        elif base.unit is not None and base.unit.is_dimensionless:
            unit = DIMENSIONLESS
        else:
            raise ExpressionProblem("a number with a unit can only be raised to a constant power")
        return SType("number", unit, base.shape, literal=base.literal)

    def visit_Neg(self, node):
        operand = self.visit(node.node)
        self._numbers(operand, operand, "-")
        return operand

    visit_Pos = visit_Neg

    def visit_Not(self, node):
        self.visit(node.node)
        return BOOL

    def visit_And(self, node):
        self.visit(node.left)
        self.visit(node.right)
        return BOOL

    visit_Or = visit_And

    def visit_Compare(self, node):
        left = self.visit(node.expr)
        for operand in node.ops:
            right = self.visit(operand.expr)
            if operand.op in ("in", "notin"):
                continue
            if left.kind == "number" and right.kind == "number":
                _same_unit(left, right, f"comparison '{_COMPARISONS.get(operand.op, operand.op)}'")
            elif left.kind == "string" and right.kind == "string" and left.values and right.values:
                # either side may be the literal: params.mode == 'x' and 'x' == params.mode
                for literal, other in ((right, left), (left, right)):
                    if len(literal.values) == 1 and literal.values[0] not in other.values:
                        raise ExpressionProblem(f"'{literal.values[0]}' is never a value here: expected one of {', '.join(other.values)}")
            left = right
        return BOOL

    def visit_CondExpr(self, node):
        self.visit(node.test)
        a = self.visit(node.expr1)
        if node.expr2 is None:
            raise ExpressionProblem("a conditional expression needs an else branch")
        b = self.visit(node.expr2)
        return _union([a, b], "the two branches of 'if ... else'")

    def visit_Test(self, node):
        if node.name != "none":
            raise ExpressionProblem(f"only the test 'is none' is available, not 'is {node.name}'")
        self.visit(node.node)
        return BOOL

    def visit_Filter(self, node):
        raise ExpressionProblem(f"filters ('|{node.name}') are not available: use the helper functions, e.g. abs(x)")

    # -- helper calls -------------------------------------------------------------------------------
    def visit_Call(self, node):
        if not isinstance(node.node, nodes.Name):
            self.visit(node.node)  # 'x.method()' is refused as the attribute it reaches
        if not isinstance(node.node, nodes.Name) or node.node.name not in RUNTIME_HELPERS:
            called = node.node.name if isinstance(node.node, nodes.Name) else None
            close = difflib.get_close_matches(called, list(RUNTIME_HELPERS), n=1) if called else []
            what = f"'{called}()' is not a helper function" if called else "only names of helper functions can be called"
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ExpressionProblem(f"{what}{hint}: the helpers are " + ", ".join(sorted(RUNTIME_HELPERS)))
        if node.kwargs or node.dyn_args or node.dyn_kwargs:
            raise ExpressionProblem(f"{node.node.name}(): pass arguments by position")
        name = node.node.name
        if name == "q":
            return self._quantity(node)
        if name == "convert":
            return self._convert(node)
        args = [self.visit(arg) for arg in node.args]
        return _helper_type(name, args)

    def _convert(self, node):
        if len(node.args) != 3 or not all(isinstance(a, nodes.Const) and isinstance(a.value, str) for a in node.args[1:]):
            raise ExpressionProblem("convert(x, 'from', 'to') takes a value and two unit strings, e.g. convert(a, 'deg/s/min', 'deg/s^2')")
        value = self.visit(node.args[0])
        try:
            source, target = (Unit.parse(a.value) for a in node.args[1:])
        except UnitSyntaxError as exc:
            raise ExpressionProblem(str(exc)) from None
        if value.kind != "number":
            raise ExpressionProblem(f"convert() needs a number, got {value.describe()}")
        if value.unit is not None and not value.literal and not value.unit.same_as(source):
            raise ExpressionProblem(f"convert(x, '{source}', '{target}'): x is in {value.unit}, not {source}")
        if source.factor_to(target) is None:
            raise ExpressionProblem(f"convert(): {source} cannot be converted to {target} (different dimensions)")
        return SType("number", target, value.shape)

    def _quantity(self, node):
        if len(node.args) != 2 or not isinstance(node.args[1], nodes.Const) or not isinstance(node.args[1].value, str):
            raise ExpressionProblem("q(value, 'unit') takes a number (or list) and a unit string, e.g. q(10, 's')")
        value = self.visit(node.args[0])
        if value.kind != "number" or not value.literal:
            raise ExpressionProblem("q(value, 'unit') gives a unit to a literal number; for a computed value the unit comes from its sources")
        try:
            unit = Unit.parse(node.args[1].value)
        except UnitSyntaxError as exc:
            raise ExpressionProblem(str(exc)) from None
        return SType("number", unit, value.shape)


_FOLDABLE = {nodes.Add: "+", nodes.Sub: "-", nodes.Mul: "*", nodes.Pow: "**"}


def _fold(node: nodes.Node):
    """Value of an arithmetic of integer literals (``10 ** 5000``, ``9 ** (9 ** 9)``) computed with
    the bounds of evaluation, so that ``fcp validate`` refuses what the run would; None when the
    node is not such an arithmetic."""
    if isinstance(node, nodes.Const):
        return node.value if isinstance(node.value, int) and not isinstance(node.value, bool) else None
    if isinstance(node, nodes.Neg):
        value = _fold(node.node)
        return None if value is None else -value
    operator = _FOLDABLE.get(type(node))
    if operator is None or is_matmul(node):
        return None
    left, right = _fold(node.left), _fold(node.right)
    if left is None or right is None:
        return None
    try:
        return ENV.call_binop(None, operator, left, right)
    except Refused as exc:
        raise ExpressionProblem(str(exc)) from None


_COMPARISONS = {"eq": "==", "ne": "!=", "lt": "<", "lteq": "<=", "gt": ">", "gteq": ">="}  # Jinja's names


def _union(options: list[SType], what: str) -> SType:
    first = options[0]
    for other in options[1:]:
        if other.kind != first.kind:
            if "any" in (first.kind, other.kind):
                return ANY
            raise ExpressionProblem(f"{what} give different kinds of values: {first.describe()} and {other.describe()}")
        if first.kind == "number":
            unit = _same_unit(first, other, what)
            shape = first.shape if first.shape == other.shape else None
            first = SType("number", unit, shape, literal=first.literal and other.literal)
        elif first.kind == "string":
            values = None if first.values is None or other.values is None else tuple(dict.fromkeys(first.values + other.values))
            first = replace(first, values=values)
    return first


def _matmul_shape(a: tuple | None, b: tuple | None) -> tuple | None:
    """Shape of the matrix product of arrays of shapes a and b (numpy's matmul rules for 1-D and
    2-D operands), () for two vectors, None when the product is not defined or not known."""
    if a is None or b is None or not a or not b or len(a) > 2 or len(b) > 2:
        return None
    inner_a, inner_b = a[-1], b[0]
    if inner_a is not None and inner_b is not None and inner_a != inner_b:
        return None
    return a[:-1] + b[1:]


def _product_type(what: str, a: SType, b: SType) -> SType:
    """Static type of a matrix product (``a @ b``, ``dot(a, b)``): units multiply, inner
    dimensions agree."""
    unit = None if a.unit is None or b.unit is None else a.unit * b.unit
    if a.shape is None or b.shape is None:
        return SType("number", unit, None)
    for side in (a, b):
        if side.shape == ():
            raise ExpressionProblem(f"{what} needs arrays, got a scalar: multiply by a scalar with *")
        if len(side.shape) > 2:
            raise ExpressionProblem(f"{what} takes vectors and matrices, got shape {shape_text(side.shape)}")
    shape = _matmul_shape(a.shape, b.shape)
    if shape is None:
        raise ExpressionProblem(f"{what} of shapes {shape_text(a.shape)} and {shape_text(b.shape)}: inner dimensions "
                                f"differ ({a.shape[-1]} and {b.shape[0]})")
    return SType("number", unit, shape)


def _square(name: str, m: SType) -> None:
    if m.shape is None:
        return
    if len(m.shape) != 2 or (None not in m.shape and m.shape[0] != m.shape[1]):
        raise ExpressionProblem(f"{name}() needs a square matrix, got {m.describe()}")


def _arity(name: str, args: list, *counts: int) -> None:
    if len(args) not in counts:
        expected = " or ".join(str(c) for c in counts)
        raise ExpressionProblem(f"{name}() takes {expected} argument(s), got {len(args)}")


def _helper_type(name: str, args: list[SType]) -> SType:
    for arg in args:
        if arg.kind not in ("number", "any") and name not in ("len", "all", "any"):
            raise ExpressionProblem(f"{name}() needs numbers, got {arg.describe()}")
    if name in ("abs", "array", "round"):
        _arity(name, args, 1, 2) if name == "round" else _arity(name, args, 1)
        return args[0]
    if name in ("max", "min"):
        if not args:
            raise ExpressionProblem(f"{name}() needs at least one argument")
        if len(args) == 1:
            return SType("number", args[0].unit, (), literal=args[0].literal)
        result = args[0]
        for other in args[1:]:
            unit = _same_unit(result, other, f"{name}()")
            result = SType("number", unit, _broadcast(result.shape, other.shape, f"{name}()"), literal=result.literal and other.literal)
        return result
    if name in ("sum", "mean", "norm"):
        _arity(name, args, 1)
        return SType("number", args[0].unit, (), literal=args[0].literal)
    if name in ("dot", "cross"):
        _arity(name, args, 2)
        a, b = args
        unit = None if a.unit is None or b.unit is None else a.unit * b.unit
        if name == "cross":
            for side in (a, b):
                if side.shape is not None and side.shape != (3,):
                    raise ExpressionProblem(f"cross() needs 3-vectors, got shape {shape_text(side.shape)}")
            return SType("number", unit, (3,))
        if a.shape == () or b.shape == ():  # np.dot of a scalar is a product
            return SType("number", unit, _broadcast(a.shape, b.shape, "dot()"))
        return _product_type("dot()", a, b)
    if name in ("inv", "det"):
        _arity(name, args, 1)
        m = args[0]
        _square(name, m)
        if name == "inv":
            return SType("number", None if m.unit is None else DIMENSIONLESS / m.unit, m.shape)
        n = None if m.shape is None else m.shape[0]
        unit = None if m.unit is None or (n is None and not m.unit.is_dimensionless) else m.unit ** (n or 1)
        return SType("number", unit, ())
    if name == "solve":
        _arity(name, args, 2)
        a, b = args
        _square(name, a)
        if b.shape == () or (b.shape is not None and len(b.shape) > 2):
            raise ExpressionProblem(f"solve(a, b) needs b a vector or a matrix, got {b.describe()}")
        n = None if a.shape is None else a.shape[0]
        if n is not None and b.shape is not None and b.shape[0] is not None and b.shape[0] != n:
            raise ExpressionProblem(f"solve(a, b) of shapes {shape_text(a.shape)} and {shape_text(b.shape)}: "
                                    f"b needs {n} rows")
        unit = None if a.unit is None or b.unit is None else b.unit / a.unit
        return SType("number", unit, b.shape)
    if name == "transpose":
        _arity(name, args, 1)
        shape = None if args[0].shape is None else tuple(reversed(args[0].shape))
        return replace(args[0], shape=shape)
    if name in ("deg", "rad"):
        _arity(name, args, 1)
        source, target = (RAD, DEG) if name == "deg" else (DEG, RAD)
        arg = args[0]
        if arg.literal or arg.unit is None:
            return SType("number", None if arg.unit is None else target, arg.shape)
        # rad() takes deg, deg/s, deg/s^2 ... (deg to the power 1) and gives rad, rad/s, ...
        converted = arg.unit / source * target
        if arg.unit.angle_power(source) != 1:
            raise ExpressionProblem(f"{name}() converts {source} to {target} (also {source}/s, ...), but its argument is in {arg.unit}")
        return SType("number", converted, arg.shape)
    if name == "sqrt":
        _arity(name, args, 1)
        return SType("number", None if args[0].unit is None else args[0].unit ** 0.5, args[0].shape, literal=args[0].literal)
    if name in ("sin", "cos", "tan", "exp", "log"):
        _arity(name, args, 1)
        arg = args[0]
        allowed = (RAD, DIMENSIONLESS) if name in ("sin", "cos", "tan") else (DIMENSIONLESS,)
        if arg.unit is not None and not arg.literal and not any(arg.unit.same_as(u) for u in allowed):
            raise ExpressionProblem(f"{name}() needs {' or '.join(map(str, allowed))}, got {arg.unit}"
                                    + (": convert with rad(...)" if arg.unit.factor_to(DEG) is not None else ""))
        return SType("number", DIMENSIONLESS, arg.shape)
    if name in ("asin", "acos"):
        _arity(name, args, 1)
        return SType("number", RAD, args[0].shape)
    if name == "atan2":
        _arity(name, args, 2)
        _same_unit(args[0], args[1], "atan2()")
        return SType("number", RAD, _broadcast(args[0].shape, args[1].shape, "atan2()"))
    if name == "len":
        _arity(name, args, 1)
        return SType("number", DIMENSIONLESS, ())
    if name in ("all", "any"):
        _arity(name, args, 1)
        return BOOL
    raise ExpressionProblem(f"no static rule for {name}()")  # pragma: no cover - every helper has one
