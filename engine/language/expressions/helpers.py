"""The helper functions expressions can call: what each computes (:data:`RUNTIME_HELPERS`, numpy
in, numpy out), the static rule that types it (:func:`helper_type`, with the literals ``q(10, 's')``
and ``convert(x, 'from', 'to')`` typed from their unit strings), the constants (``pi``) and the
one-line help ``fcp`` prints (:data:`HELP`)."""
from __future__ import annotations

import ast
import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from fcp.language.expressions.types import (BOOL, ExpressionProblem, SType, broadcast, product_type, same_unit,
                                            shape_text)
from fcp.language.units import DEG, DIMENSIONLESS, RAD, Unit, UnitSyntaxError


class Refused(ValueError):
    """A helper or an operator refuses its operands (singular matrix, result beyond the bounds):
    the message is complete, for the author."""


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
# static rules
# ------------------------------------------------------------------------------------------------
def _is_string(node: ast.expr) -> bool:
    return isinstance(node, ast.Constant) and isinstance(node.value, str)


def convert_type(args: list[ast.expr], visit: Callable[[ast.expr], SType]) -> SType:
    """``convert(x, 'from', 'to')``: x in 'from' (or a bare number), the result in 'to'."""
    if len(args) != 3 or not all(_is_string(a) for a in args[1:]):
        raise ExpressionProblem("convert(x, 'from', 'to') takes a value and two unit strings, e.g. convert(a, 'deg/s/min', 'deg/s^2')")
    value = visit(args[0])
    try:
        source, target = (Unit.parse(a.value) for a in args[1:])
    except UnitSyntaxError as exc:
        raise ExpressionProblem(str(exc)) from None
    if value.kind != "number":
        raise ExpressionProblem(f"convert() needs a number, got {value.describe()}")
    if value.unit is not None and not value.literal and not value.unit.same_as(source):
        raise ExpressionProblem(f"convert(x, '{source}', '{target}'): x is in {value.unit}, not {source}")
    if source.factor_to(target) is None:
        raise ExpressionProblem(f"convert(): {source} cannot be converted to {target} (different dimensions)")
    return SType("number", target, value.shape)


def quantity_type(args: list[ast.expr], visit: Callable[[ast.expr], SType]) -> SType:
    """``q(value, 'unit')``: a literal number (or list) given a unit."""
    if len(args) != 2 or not _is_string(args[1]):
        raise ExpressionProblem("q(value, 'unit') takes a number (or list) and a unit string, e.g. q(10, 's')")
    value = visit(args[0])
    if value.kind != "number" or not value.literal:
        raise ExpressionProblem("q(value, 'unit') gives a unit to a literal number; for a computed value the unit comes from its sources")
    try:
        unit = Unit.parse(args[1].value)
    except UnitSyntaxError as exc:
        raise ExpressionProblem(str(exc)) from None
    return SType("number", unit, value.shape)


def _square(name: str, m: SType) -> None:
    if m.shape is None:
        return
    if len(m.shape) != 2 or (None not in m.shape and m.shape[0] != m.shape[1]):
        raise ExpressionProblem(f"{name}() needs a square matrix, got {m.describe()}")


def _arity(name: str, args: list, *counts: int) -> None:
    if len(args) not in counts:
        expected = " or ".join(str(c) for c in counts)
        raise ExpressionProblem(f"{name}() takes {expected} argument(s), got {len(args)}")


def helper_type(name: str, args: list[SType]) -> SType:
    """The static type of ``name(*args)`` for a helper other than q and convert."""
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
            unit = same_unit(result, other, f"{name}()")
            result = SType("number", unit, broadcast(result.shape, other.shape, f"{name}()"), literal=result.literal and other.literal)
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
            return SType("number", unit, broadcast(a.shape, b.shape, "dot()"))
        return product_type("dot()", a, b)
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
        same_unit(args[0], args[1], "atan2()")
        return SType("number", RAD, broadcast(args[0].shape, args[1].shape, "atan2()"))
    if name == "len":
        _arity(name, args, 1)
        return SType("number", DIMENSIONLESS, ())
    if name in ("all", "any"):
        _arity(name, args, 1)
        return BOOL
    raise ExpressionProblem(f"no static rule for {name}()")  # pragma: no cover - every helper has one
