"""Evaluation: a parsed expression run in a sandbox to a native Python/numpy value.

:class:`Compiled` turns the tree once into a tree of closures (``fcp validate`` never evaluates,
so never compiles) and runs it on a context of :class:`Namespace` values.  What an expression
reaches: the names of its context, the helper functions and ``pi`` -- nothing else.  ``a.b`` and
``a['b']`` look up key ``b`` of a mapping (a missing key is :class:`StrictUndefined`, an error as
soon as it is used); every attribute of every other object is refused (``x.tofile``,
``x.__class__``), and only the helpers can be called.  No ``eval``, no ``compile``.

Every arithmetic operator goes through :func:`binop`: lists are arrays (elementwise, never
repeated or concatenated), powers are estimated before they are computed and integer results are
bounded, so that ``9 ** (9 ** 9)`` is refused in no time.
"""
from __future__ import annotations

import ast
import operator
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from fcp.language.expressions.helpers import CONSTANTS, RUNTIME_HELPERS, Refused
from fcp.language.expressions.parsing import MAX_INT_BITS, Filter, Test, parse, shortened
from fcp.language.expressions.types import ExpressionProblem
from fcp.language.timebase import TimeBaseError


class EvaluationError(Exception):
    """An expression failed at run time (message only; the caller adds where)."""


class Namespace(Mapping):
    """A read-only mapping whose keys expressions reach with ``a.b`` (and ``a['b']``)."""

    __module__ = "fcp.language.expressions"  # its public home, named by the messages about it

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
# what is not defined, and what is not allowed
# ------------------------------------------------------------------------------------------------
class _Undefined(Exception):
    """A value that is not defined was used."""


class _Forbidden(Exception):
    """An expression reached for something of Python (an attribute, a call, an index)."""


_MISSING = object()


def _type_repr(obj) -> str:
    if obj is None:
        return "None"
    cls = type(obj)
    return f"{cls.__name__} object" if cls.__module__ == "builtins" else f"{cls.__module__}.{cls.__name__} object"


class StrictUndefined:
    """What a missing name or key evaluates to: any use of it (arithmetic, comparison, truth,
    iteration, call) is an error saying what was missing; only ``is none`` may look at it."""

    __slots__ = ("_name", "_obj")

    def __init__(self, obj: Any = _MISSING, name: Any = None):
        self._obj = obj
        self._name = name

    @property
    def message(self) -> str:
        if self._obj is _MISSING:
            return f"{self._name!r} is undefined"
        if not isinstance(self._name, str):
            return f"{_type_repr(self._obj)} has no element {self._name!r}"
        return f"{_type_repr(self._obj)!r} has no attribute {self._name!r}"

    def _fail(self, *args, **kwargs):
        raise _Undefined(self.message)

    def __getattr__(self, name):
        if name[:2] == "__" and name[-2:] == "__":  # Python's probing of protocols (numpy's too)
            raise AttributeError(name)
        return self._fail()

    __add__ = __radd__ = __sub__ = __rsub__ = __mul__ = __rmul__ = __truediv__ = __rtruediv__ = _fail
    __floordiv__ = __rfloordiv__ = __mod__ = __rmod__ = __pow__ = __rpow__ = __pos__ = __neg__ = _fail
    __call__ = __getitem__ = __lt__ = __le__ = __gt__ = __ge__ = __int__ = __float__ = __complex__ = _fail
    __iter__ = __str__ = __len__ = __eq__ = __ne__ = __bool__ = __hash__ = __contains__ = _fail

    def __repr__(self):
        return "Undefined"


# ------------------------------------------------------------------------------------------------
# operators
# ------------------------------------------------------------------------------------------------
def _bounded_int(value, what: str):
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > MAX_INT_BITS:
        raise Refused(f"{what} is beyond the float range (about 1.8e308)")
    return value


def _operand(value):
    """A list or tuple in arithmetic is an array (elementwise, as the static typing reads it), never
    Python's repetition or concatenation: ``[0] * 10**8`` is ``[1e8]``, not 10**8 zeros."""
    if isinstance(value, (list, tuple)):
        return np.asarray(value, dtype=float)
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
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.ndim == 0 or b.ndim == 0:
        raise Refused("'@' needs arrays (use * with a scalar)")
    return np.matmul(a, b)


_BINOPS: dict[str, Callable] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv, "//": operator.floordiv,
    "%": operator.mod, "**": _power, "@": _matmul,
}
_SYMBOLS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.FloorDiv: "//", ast.Mod: "%",
            ast.Pow: "**", ast.MatMult: "@"}


def binop(symbol: str, left, right):
    """``left <symbol> right`` as expressions compute it (the analysis folds literals with it)."""
    result = _BINOPS[symbol](_operand(left), _operand(right))
    return _bounded_int(result, f"the result of '{symbol}'")


def _whole_index(argument):
    """An index as Python takes it: database integers (table rows, axes) are stored as floats."""
    if isinstance(argument, (float, np.floating)):
        if float(argument) != int(argument):
            raise IndexError(f"index {argument} is not an integer")
        return int(argument)
    return argument


def _member(obj, name: str):
    if isinstance(obj, Mapping):
        try:
            return obj[name]
        except KeyError:
            return StrictUndefined(obj, name)
    raise _Forbidden(f"'.{name}' is not available on a {type(obj).__name__} in fcp expressions")


def _item(obj, key):
    if isinstance(obj, Mapping):
        try:
            return obj[key]
        except KeyError:
            return StrictUndefined(obj, key)
    if isinstance(obj, (list, tuple, np.ndarray, str)):
        if isinstance(key, tuple):  # m[i, j], m[:, 0]: lists are arrays in expressions
            return np.asarray(obj)[tuple(_whole_index(k) for k in key)]
        return obj[_whole_index(key)]
    raise _Forbidden(f"indexing a {type(obj).__name__} is not available in fcp expressions")


_HELPER_IDS = frozenset(id(helper) for helper in RUNTIME_HELPERS.values())


def _call(function, args, kwargs):
    if id(function) not in _HELPER_IDS:
        raise _Forbidden("only the fcp helper functions can be called in expressions")
    return function(*args, **kwargs)


def _lookup(context: Mapping, name: str):
    value = context.get(name, _MISSING)
    if value is _MISSING:
        value = RUNTIME_HELPERS.get(name, CONSTANTS.get(name, _MISSING))
    return StrictUndefined(name=name) if value is _MISSING else value


# ------------------------------------------------------------------------------------------------
# the tree of closures
# ------------------------------------------------------------------------------------------------
_COMPARISONS: dict[type, Callable] = {
    ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt,
    ast.GtE: operator.ge, ast.In: lambda a, b: a in b, ast.NotIn: lambda a, b: a not in b,
    ast.Is: operator.is_, ast.IsNot: operator.is_not,
}
Closure = Callable[[Mapping], Any]


class _Compiler:
    """One closure per node of the tree, each taking the context (the names the expression reaches);
    compiled once, run at every evaluation."""

    def __init__(self, source: str):
        self.source = source

    def compile(self, node: ast.expr) -> Closure:
        method = getattr(self, "compile_" + type(node).__name__, None)
        if method is None:
            raise ExpressionProblem(f"'{type(node).__name__}' expressions are not supported in fcp expressions")
        return method(node)

    def _refused(self, what: str, name: str):
        raise ExpressionProblem(f"invalid expression '{shortened(self.source)}': No {what} named {name!r}.")

    def compile_Filter(self, node: Filter) -> Closure:
        self._refused("filter", node.name)

    def compile_Test(self, node: Test) -> Closure:
        self._refused("test", node.name)

    # -- leaves and references -------------------------------------------------------------------
    def compile_Constant(self, node: ast.Constant) -> Closure:
        value = node.value
        return lambda context: value

    def compile_Name(self, node: ast.Name) -> Closure:
        name = node.id
        return lambda context: _lookup(context, name)

    def compile_Attribute(self, node: ast.Attribute) -> Closure:
        value, name = self.compile(node.value), node.attr
        return lambda context: _member(value(context), name)

    def compile_Subscript(self, node: ast.Subscript) -> Closure:
        value = self.compile(node.value)
        if isinstance(node.slice, ast.Slice):  # a single slice is Python's own: obj[1:3] of a string too
            if isinstance(node.value, ast.Constant) and not isinstance(node.value.value, (str, bytes, tuple)):
                raise ExpressionProblem(f"invalid expression '{shortened(self.source)}': '{type(node.value.value).__name__}' "
                                        "object is not subscriptable; perhaps you missed a comma?")
            cut = self._slice(node.slice)
            return lambda context: value(context)[cut(context)]
        if isinstance(node.slice, ast.Tuple):
            parts = [self._slice(item) if isinstance(item, ast.Slice) else self.compile(item) for item in node.slice.elts]
            return lambda context: _item(value(context), tuple(part(context) for part in parts))
        key = self.compile(node.slice)
        return lambda context: _item(value(context), key(context))

    def _slice(self, node: ast.Slice) -> Closure:
        parts = [None if part is None else self.compile(part) for part in (node.lower, node.upper, node.step)]
        return lambda context: slice(*(None if part is None else part(context) for part in parts))

    def compile_List(self, node: ast.List) -> Closure:
        items = [self.compile(item) for item in node.elts]
        return lambda context: [item(context) for item in items]

    def compile_Tuple(self, node: ast.Tuple) -> Closure:
        items = [self.compile(item) for item in node.elts]
        return lambda context: tuple(item(context) for item in items)

    def compile_Dict(self, node: ast.Dict) -> Closure:
        pairs = [(self.compile(key), self.compile(value)) for key, value in zip(node.keys, node.values)]
        return lambda context: {key(context): value(context) for key, value in pairs}

    def compile_Call(self, node: ast.Call) -> Closure:
        function = self.compile(node.func)
        args = [(isinstance(arg, ast.Starred), self.compile(arg.value if isinstance(arg, ast.Starred) else arg))
                for arg in node.args]
        keywords = [(keyword.arg, self.compile(keyword.value)) for keyword in node.keywords]

        def call(context):
            called = function(context)
            positional = []
            for starred, arg in args:
                if starred:
                    positional.extend(arg(context))
                else:
                    positional.append(arg(context))
            named = {}
            for name, value in keywords:
                if name is None:
                    named.update(value(context))
                else:
                    named[name] = value(context)
            return _call(called, positional, named)

        return call

    # -- operators -------------------------------------------------------------------------------
    def compile_BinOp(self, node: ast.BinOp) -> Closure:
        symbol = _SYMBOLS[type(node.op)]
        left, right, compute = self.compile(node.left), self.compile(node.right), _BINOPS[symbol]
        what = f"the result of '{symbol}'"

        def arithmetic(context):
            a, b = left(context), right(context)  # both operands first, as Python computes them
            return _bounded_int(compute(_operand(a), _operand(b)), what)

        return arithmetic

    def compile_UnaryOp(self, node: ast.UnaryOp) -> Closure:
        operand = self.compile(node.operand)
        if isinstance(node.op, ast.Not):
            return lambda context: not operand(context)
        if isinstance(node.op, ast.USub):
            return lambda context: -operand(context)
        return lambda context: +operand(context)

    def compile_BoolOp(self, node: ast.BoolOp) -> Closure:
        *first, last = [self.compile(value) for value in node.values]
        stop_at = bool(isinstance(node.op, ast.Or))  # 'and' stops at a false operand, 'or' at a true one

        def chain(context):
            for value in first:
                result = value(context)
                if bool(result) is stop_at:
                    return result
            return last(context)

        return chain

    def compile_Compare(self, node: ast.Compare) -> Closure:
        left = self.compile(node.left)
        steps = [(_COMPARISONS[type(op)], self.compile(operand)) for op, operand in zip(node.ops, node.comparators)]
        if len(steps) == 1:
            (compare, right), = steps
            return lambda context: compare(left(context), right(context))

        *first, (last, last_operand) = steps

        def chained(context):  # a < b < c is (a < b) and (b < c), b computed once
            a = left(context)
            for compare, operand in first:
                b = operand(context)
                result = compare(a, b)
                if not result:
                    return result
                a = b
            return last(a, last_operand(context))

        return chained

    def compile_IfExp(self, node: ast.IfExp) -> Closure:
        test, body, orelse = self.compile(node.test), self.compile(node.body), self.compile(node.orelse)
        return lambda context: body(context) if test(context) else orelse(context)


class Compiled:
    """A parsed expression, compiled to closures when first evaluated (``fcp validate`` never
    evaluates, so never compiles)."""

    def __init__(self, source: str, tree: ast.expr | None = None):
        self.source = source
        self._tree = tree if tree is not None else parse(source)
        self._expression: Closure | None = None

    def compile(self) -> Closure:
        """The compiled expression, a function of the context; raise ExpressionProblem if the tree
        holds what cannot be evaluated (a filter, a test other than ``is none``)."""
        if self._expression is None:
            try:
                self._expression = _Compiler(self.source).compile(self._tree)
            except RecursionError:  # a safety net: the bounds of parsing keep trees shallow
                raise ExpressionProblem(f"invalid expression '{shortened(self.source)}': RecursionError") from None
        return self._expression

    def evaluate(self, context: Mapping[str, Any]):
        try:
            expression = self.compile()
        except ExpressionProblem as exc:
            raise EvaluationError(str(exc)) from None
        try:
            value = expression(context)
        except (_Undefined, _Forbidden, TimeBaseError, Refused) as exc:
            raise EvaluationError(f"'{self.source}': {exc}") from None
        except (TypeError, ValueError, IndexError, KeyError, ZeroDivisionError, ArithmeticError) as exc:
            raise EvaluationError(f"'{self.source}' could not be evaluated: {type(exc).__name__}: {exc}") from None
        except RecursionError:
            raise EvaluationError(f"'{shortened(self.source)}' could not be evaluated: nested too deeply") from None
        except MemoryError:
            raise EvaluationError(f"'{shortened(self.source)}' could not be evaluated: out of memory "
                                  f"(the values it builds are too large)") from None
        if isinstance(value, StrictUndefined):
            raise EvaluationError(f"'{self.source}' is undefined")
        return value
