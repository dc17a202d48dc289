"""Static analysis: the type (unit, shape, kind) and the references of an expression, from the
declared types of what it reaches, so that ``fcp validate`` finds unit mismatches, wrong shapes
and unknown references before anything runs.

* ``+ - < <= ...`` need the same unit on both sides; a bare number literal takes the unit of the
  other side (``tm.t_wol + 10`` is 10 s);
* ``* /`` multiply units, ``x ** 2`` squares them; ``sqrt`` halves the powers;
* ``deg(x)`` needs x in rad, ``rad(x)`` needs x in deg: converting is always explicit;
* ``q(10, 's')`` is a literal with a unit;
* ``a @ b`` is the matrix product (inner dimensions agree, units multiply), as ``dot(a, b)``; a
  shape mismatch of ``*`` where a matrix product fits says so.

Integer literal arithmetic (``10 ** 5000``) is folded with the evaluation's own bounded operators,
so that ``fcp validate`` refuses what the run would.
"""
from __future__ import annotations

import ast
import difflib
import math
from dataclasses import dataclass, field, replace

from fcp.language.expressions.evaluation import binop
from fcp.language.expressions.helpers import (CONSTANTS, RUNTIME_HELPERS, Refused, convert_type, helper_type,
                                              quantity_type)
from fcp.language.expressions.parsing import MAX_INT_BITS, Filter, Test, parse
from fcp.language.expressions.types import (ANY, BOOL, NAMESPACES, STRING, ExpressionProblem, Scope, SType,
                                            broadcast, matmul_shape, product_type, same_unit, shape_text, union)
from fcp.language.units import DIMENSIONLESS, SECOND, UnitSyntaxError


@dataclass
class Analysis:
    stype: SType
    refs: list[str] = field(default_factory=list)  # dotted references, in order of appearance
    tree: ast.expr | None = None  # the parsed expression, for Compiled (parsed once)


def analyse(source: str, scope: Scope) -> Analysis:
    """Static type and references of ``source``; raise ExpressionProblem with every mistake."""
    tree = parse(source)
    refs: list[str] = []
    try:
        stype = _Analyser(scope, refs).visit(tree)
    except UnitSyntaxError as exc:  # a unit algebra beyond its bounds (e.g. x * x * ... * x in km)
        raise ExpressionProblem(str(exc)) from None
    if stype.kind in ("namespace", "function"):
        raise ExpressionProblem(f"'{source}' names {stype.path or 'a function'}, not a value: reference an entry inside it")
    return Analysis(stype, refs, tree)


_ARITHMETIC = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.FloorDiv: "//", ast.Mod: "%"}
_COMPARISONS = {ast.Eq: "==", ast.NotEq: "!=", ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">="}
_FOLDABLE = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Pow: "**"}


def _fold(node: ast.expr):
    """Value of an arithmetic of integer literals (``10 ** 5000``, ``9 ** (9 ** 9)``) computed with
    the bounds of evaluation, so that ``fcp validate`` refuses what the run would; None when the
    node is not such an arithmetic."""
    if isinstance(node, ast.Constant):
        return node.value if isinstance(node.value, int) and not isinstance(node.value, bool) else None
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        value = _fold(node.operand)
        return None if value is None else -value
    operator = _FOLDABLE.get(type(node.op)) if isinstance(node, ast.BinOp) else None
    if operator is None:
        return None
    left, right = _fold(node.left), _fold(node.right)
    if left is None or right is None:
        return None
    try:
        return binop(operator, left, right)
    except Refused as exc:
        raise ExpressionProblem(str(exc)) from None


def _constant_int(node: ast.expr) -> int | None:
    """``3`` or ``-1`` written as an index (a literal, not a computed value)."""
    if isinstance(node, ast.Constant):
        value = node.value
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
        value = -node.operand.value if isinstance(node.operand.value, int) else None
    else:
        return None
    return value if isinstance(value, int) and not isinstance(value, bool) else None


class _Analyser:
    def __init__(self, scope: Scope, refs: list[str]):
        self.scope = scope
        self.refs = refs

    def visit(self, node: ast.expr) -> SType:
        method = getattr(self, "visit_" + type(node).__name__, None)
        if method is None:
            raise ExpressionProblem(f"'{type(node).__name__}' expressions are not supported in fcp expressions")
        return method(node)

    # -- leaves -----------------------------------------------------------------------------------
    def visit_Constant(self, node):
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
        return ANY  # pragma: no cover - the grammar has no other literal

    def visit_List(self, node):
        if not node.elts:
            return SType("number", None, (0,))
        items = [self.visit(item) for item in node.elts]
        if all(i.kind == "number" for i in items):
            unit_holder = items[0]
            for other in items[1:]:
                unit = same_unit(unit_holder, other, "a list")
                unit_holder = replace(unit_holder, unit=unit, literal=unit_holder.literal and other.literal)
            shapes = {i.shape for i in items}
            inner = items[0].shape if len(shapes) == 1 else None
            shape = None if inner is None else (len(items), *inner)
            return SType("number", unit_holder.unit, shape, literal=unit_holder.literal)
        return ANY

    visit_Tuple = visit_List

    def visit_Name(self, node):
        name = node.id
        if name in NAMESPACES:
            return SType("namespace", None, None, path=name)
        if name in RUNTIME_HELPERS:
            return SType("function", None, None, path=name)
        if name in CONSTANTS:
            return SType("number", DIMENSIONLESS, (), literal=True)
        reference = self.scope.define_reference(name)
        if reference:
            raise ExpressionProblem(f"unknown name '{name}': a define above is reached as '{reference}'")
        close = difflib.get_close_matches(name, [*NAMESPACES, *RUNTIME_HELPERS, *CONSTANTS], n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise ExpressionProblem(f"unknown name '{name}'{hint}: expressions reach params, sc, tm, steps and the helpers ({', '.join(sorted(RUNTIME_HELPERS))})")

    # -- references ---------------------------------------------------------------------------------
    def visit_Attribute(self, node):
        return self._member(self.visit(node.value), node.attr)

    def visit_Subscript(self, node):
        base = self.visit(node.value)
        index = node.slice
        if isinstance(index, ast.Tuple):
            return self._multi_index(base, index.elts)
        if isinstance(index, ast.Slice):
            if base.kind != "number" or base.shape == ():
                raise ExpressionProblem("slices apply to arrays only" + (", not to a scalar" if base.shape == () else ""))
            for part in (index.lower, index.upper, index.step):
                if part is not None:
                    self.visit(part)
            shape = None if base.shape is None or not base.shape else (None, *base.shape[1:])
            return replace(base, shape=shape)
        if base.kind == "namespace":
            if isinstance(index, ast.Constant) and isinstance(index.value, str):
                return self._member(base, index.value)
            key = self.visit(index)
            if key.kind == "string" and key.values:
                options = [self._member(base, value) for value in key.values]
                return union(options, base.path)
            raise ExpressionProblem(f"{base.path}[...] needs a string key or an enum parameter, got {key.describe()}")
        key = self.visit(index)
        if base.kind == "any":
            return ANY
        if base.kind != "number":
            raise ExpressionProblem(f"cannot index {base.describe()}")
        if key.kind != "number" or (key.unit is not None and not key.unit.is_dimensionless):
            raise ExpressionProblem(f"an index must be a dimensionless integer, got {key.describe()}")
        if base.shape == ():
            raise ExpressionProblem("cannot index a scalar")
        if base.shape is None:
            return replace(base, shape=None, literal=base.literal)
        constant = _constant_int(index)
        if constant is not None and base.shape[0] is not None and not -base.shape[0] <= constant < base.shape[0]:
            raise ExpressionProblem(f"index {constant} is out of range for an array of shape {shape_text(base.shape)}")
        return replace(base, shape=base.shape[1:])

    def _multi_index(self, base: SType, items: list) -> SType:
        """``m[i, j]``, ``m[:, 0]``, ``m[1:3, :]``: an index drops its dimension, a slice keeps it."""
        if base.kind == "any":
            for item in items:
                if not isinstance(item, ast.Slice):
                    self.visit(item)
            return ANY
        if base.kind != "number" or base.shape == ():
            raise ExpressionProblem(f"cannot index {base.describe()}" if base.kind != "number" else "cannot index a scalar")
        if base.shape is not None and len(items) > len(base.shape):
            raise ExpressionProblem(f"{len(items)} indices for an array of shape {shape_text(base.shape)}")
        shape = []
        for k, item in enumerate(items):
            dim = base.shape[k] if base.shape is not None else None
            if isinstance(item, ast.Slice):
                parts = [part for part in (item.lower, item.upper, item.step) if part is not None]
                for part in parts:
                    self._check_index(self.visit(part))
                shape.append(dim if not parts else None)  # ':' keeps the length, a cut does not say
                continue
            self._check_index(self.visit(item))
            constant = _constant_int(item)
            if constant is not None and dim is not None and not -dim <= constant < dim:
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
    def visit_BinOp(self, node):
        if isinstance(node.op, ast.Pow):
            return self._power(node)
        if isinstance(node.op, ast.MatMult):
            a, b = self.visit(node.left), self.visit(node.right)
            self._numbers(a, b, "@")
            return product_type("'@'", a, b)
        return self._arith(node, _ARITHMETIC[type(node.op)])

    def _arith(self, node, op: str):
        a, b = self.visit(node.left), self.visit(node.right)
        if op in "+-":
            if a.kind == "time" or b.kind == "time":
                return self._time_arith(a, b, op)
            self._numbers(a, b, op)
            unit = same_unit(a, b, f"'{op}'")
            return SType("number", unit, broadcast(a.shape, b.shape, f"'{op}'"), literal=a.literal and b.literal)
        self._numbers(a, b, op)
        try:
            shape = broadcast(a.shape, b.shape, f"'{op}'")
        except ExpressionProblem as exc:
            if op == "*" and matmul_shape(a.shape, b.shape) is not None:
                raise ExpressionProblem(f"{exc} (elementwise): for a matrix product write a @ b, or dot(a, b)") from None
            raise
        if a.unit is None or b.unit is None:
            unit = None
        elif op == "*":
            unit = a.unit * b.unit
        elif op == "/":
            unit = a.unit / b.unit
        else:  # // and %
            unit = same_unit(a, b, f"'{op}'") if op == "%" else a.unit / b.unit
        return SType("number", unit, shape, literal=a.literal and b.literal)

    @staticmethod
    def _time_arith(a: SType, b: SType, op: str) -> SType:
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

    @staticmethod
    def _numbers(a: SType, b: SType, op: str) -> None:
        for side in (a, b):
            if side.kind not in ("number", "any"):
                raise ExpressionProblem(f"'{op}' needs numbers, got {side.describe()}")

    def _power(self, node):
        base, exponent = self.visit(node.left), self.visit(node.right)
        self._numbers(base, exponent, "**")
        _fold(node)
        if exponent.unit is not None and not exponent.unit.is_dimensionless:
            raise ExpressionProblem(f"an exponent must be dimensionless, got {exponent.describe()}")
        right = node.right
        if isinstance(right, ast.Constant) and isinstance(right.value, (int, float)):
            if base.unit is None:
                unit = None
            elif base.unit.is_dimensionless:
                unit = DIMENSIONLESS
            else:
                unit = base.unit ** right.value
        elif base.unit is not None and base.unit.is_dimensionless:
            unit = DIMENSIONLESS
        else:
            raise ExpressionProblem("a number with a unit can only be raised to a constant power")
        return SType("number", unit, base.shape, literal=base.literal)

    def visit_UnaryOp(self, node):
        operand = self.visit(node.operand)
        if isinstance(node.op, ast.Not):
            return BOOL
        self._numbers(operand, operand, "-")  # '+x' is said as '-x' is
        return operand

    def visit_BoolOp(self, node):
        for value in node.values:
            self.visit(value)
        return BOOL

    def visit_Compare(self, node):
        left = self.visit(node.left)
        for op, operand in zip(node.ops, node.comparators):
            right = self.visit(operand)
            if isinstance(op, (ast.In, ast.NotIn, ast.Is, ast.IsNot)):  # 'x is none' tests x only
                continue
            if left.kind == "number" and right.kind == "number":
                same_unit(left, right, f"comparison '{_COMPARISONS[type(op)]}'")
            elif left.kind == "string" and right.kind == "string" and left.values and right.values:
                # either side may be the literal: params.mode == 'x' and 'x' == params.mode
                for literal, other in ((right, left), (left, right)):
                    if len(literal.values) == 1 and literal.values[0] not in other.values:
                        raise ExpressionProblem(f"'{literal.values[0]}' is never a value here: expected one of {', '.join(other.values)}")
            left = right
        return BOOL

    def visit_IfExp(self, node):
        self.visit(node.test)
        a = self.visit(node.body)
        b = self.visit(node.orelse)
        return union([a, b], "the two branches of 'if ... else'")

    def visit_Test(self, node: Test):
        raise ExpressionProblem(f"only the test 'is none' is available, not 'is {node.name}'")

    def visit_Filter(self, node: Filter):
        raise ExpressionProblem(f"filters ('|{node.name}') are not available: use the helper functions, e.g. abs(x)")

    # -- helper calls -------------------------------------------------------------------------------
    def visit_Call(self, node):
        function = node.func
        if not isinstance(function, ast.Name):
            self.visit(function)  # 'x.method()' is refused as the attribute it reaches
        if not isinstance(function, ast.Name) or function.id not in RUNTIME_HELPERS:
            called = function.id if isinstance(function, ast.Name) else None
            close = difflib.get_close_matches(called, list(RUNTIME_HELPERS), n=1) if called else []
            what = f"'{called}()' is not a helper function" if called else "only names of helper functions can be called"
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ExpressionProblem(f"{what}{hint}: the helpers are " + ", ".join(sorted(RUNTIME_HELPERS)))
        if node.keywords or any(isinstance(arg, ast.Starred) for arg in node.args):
            raise ExpressionProblem(f"{function.id}(): pass arguments by position")
        name = function.id
        if name == "q":
            return quantity_type(node.args, self.visit)
        if name == "convert":
            return convert_type(node.args, self.visit)
        return helper_type(name, [self.visit(arg) for arg in node.args])
