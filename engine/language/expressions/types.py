"""Static types of expression values (:class:`SType`: kind, unit, shape), what an analysis may
reference (:class:`Scope`), and the rules for combining types that operators and helpers share
(same unit, broadcast shapes, matrix products, the branches of a conditional)."""
from __future__ import annotations

from dataclasses import dataclass, replace

from fcp.language.units import DEG, DIMENSIONLESS, Unit

NAMESPACES = ("params", "sc", "tm", "steps")


class ExpressionProblem(Exception):
    """A static mistake in one expression (message only; the caller adds file:line)."""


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


def shape_text(shape) -> str:
    """``(n, 3)`` for a shape with a free first dimension, ``scalar`` for (), ``unknown`` for None."""
    if shape is None:
        return "unknown"
    if shape == ():
        return "scalar"
    return "(" + ", ".join("n" if d is None else str(d) for d in shape) + ("," if len(shape) == 1 else "") + ")"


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


# ------------------------------------------------------------------------------------------------
# combining types
# ------------------------------------------------------------------------------------------------
def same_unit(a: SType, b: SType, what: str) -> Unit | None:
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


def broadcast(a: tuple | None, b: tuple | None, what: str) -> tuple | None:
    """Shape of an elementwise combination: a scalar goes with anything, arrays need equal shapes
    (a free dimension matches any length)."""
    if a is None or b is None:
        return None
    if a == ():
        return b
    if b == ():
        return a
    if len(a) == len(b) and all(x is None or y is None or x == y for x, y in zip(a, b)):
        return tuple(x if x is not None else y for x, y in zip(a, b))
    raise ExpressionProblem(f"{what} combines shapes {shape_text(a)} and {shape_text(b)}")


def union(options: list[SType], what: str) -> SType:
    """One type for values that may each be the result (the branches of ``if ... else``, the
    entries ``sc.table[params.mode]`` may name)."""
    first = options[0]
    for other in options[1:]:
        if other.kind != first.kind:
            if "any" in (first.kind, other.kind):
                return ANY
            raise ExpressionProblem(f"{what} give different kinds of values: {first.describe()} and {other.describe()}")
        if first.kind == "number":
            unit = same_unit(first, other, what)
            shape = first.shape if first.shape == other.shape else None
            first = SType("number", unit, shape, literal=first.literal and other.literal)
        elif first.kind == "string":
            values = None if first.values is None or other.values is None else tuple(dict.fromkeys(first.values + other.values))
            first = replace(first, values=values)
    return first


def matmul_shape(a: tuple | None, b: tuple | None) -> tuple | None:
    """Shape of the matrix product of arrays of shapes a and b (numpy's matmul rules for 1-D and
    2-D operands), () for two vectors, None when the product is not defined or not known."""
    if a is None or b is None or not a or not b or len(a) > 2 or len(b) > 2:
        return None
    inner_a, inner_b = a[-1], b[0]
    if inner_a is not None and inner_b is not None and inner_a != inner_b:
        return None
    return a[:-1] + b[1:]


def product_type(what: str, a: SType, b: SType) -> SType:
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
    shape = matmul_shape(a.shape, b.shape)
    if shape is None:
        raise ExpressionProblem(f"{what} of shapes {shape_text(a.shape)} and {shape_text(b.shape)}: inner dimensions "
                                f"differ ({a.shape[-1]} and {b.shape[0]})")
    return SType("number", unit, shape)
