"""Units of the values bound in procedures, for the static unit check.

Unit text is written as in the seeds and the databases: ``N.m.s``, ``rad/s``, ``kg.m^2``, ``Hz``,
``deg``, ``1`` (dimensionless).  pint does the dimensional algebra (products, quotients, powers).

Two units are *the same* when they reduce to the same SI base units with a factor of exactly 1:
``N.m.s`` is ``kg.m^2/s``, ``Hz`` is ``1/s``.  fcp is stricter than pint in one way: the radian is
kept as a unit of its own, so ``rad/s`` is not ``Hz`` (a 2π mistake), and ``deg`` is not ``rad``
(the factor is not 1).  Converting is always explicit in the procedure (``rad(x)``, ``deg(x)``).
"""
from __future__ import annotations

import math
import re
from functools import lru_cache

import pint

_REGISTRY = pint.UnitRegistry()
_TOKEN_SEPARATOR = re.compile(r"(?<=[A-Za-z0-9)])\.(?=[A-Za-z(])")


class UnitSyntaxError(ValueError):
    """A unit text that cannot be parsed."""


class Unit:
    """An immutable physical unit with its display text."""

    __slots__ = ("_pint", "text")

    def __init__(self, pint_unit: pint.Unit, text: str):
        self._pint = pint_unit
        self.text = text

    # -- construction -----------------------------------------------------------------------------
    @staticmethod
    def parse(text: str) -> "Unit":
        """Parse ``text`` (``"N.m.s"``, ``"rad/s"``, ``"1"``...); raise :class:`UnitSyntaxError`."""
        return _parse(str(text).strip())

    # -- algebra ----------------------------------------------------------------------------------
    def __mul__(self, other: "Unit") -> "Unit":
        # keep the author's spelling when one side is dimensionless (N.m.s, not pint's m.N.s)
        if other.is_dimensionless:
            return self
        if self.is_dimensionless:
            return other
        return _from_pint(self._pint * other._pint)

    def __truediv__(self, other: "Unit") -> "Unit":
        if other.is_dimensionless:
            return self
        return _from_pint(self._pint / other._pint)

    def __pow__(self, exponent: float) -> "Unit":
        return _from_pint(self._pint**exponent)

    # -- comparison -------------------------------------------------------------------------------
    def _base(self) -> tuple[float, tuple]:
        base = (1.0 * self._pint).to_base_units()
        return float(base.magnitude), tuple(sorted(base.units._units.items()))

    def same_as(self, other: "Unit") -> bool:
        """True when both reduce to the same SI base units with factor 1 (radian kept apart)."""
        f1, b1 = self._base()
        f2, b2 = other._base()
        return b1 == b2 and math.isclose(f1, f2, rel_tol=1e-12)

    def factor_to(self, other: "Unit") -> float | None:
        """Multiplicative factor converting a value in ``self`` to ``other``, None if incompatible."""
        f1, b1 = self._base()
        f2, b2 = other._base()
        return f1 / f2 if b1 == b2 else None

    def angle_power(self, angle: "Unit") -> float:
        """Exponent of the angle unit ``angle`` (rad or deg) in this unit: 1 for deg/s, 0 for m."""
        (name, _), = angle._pint._units.items()
        return float(self._pint._units.get(name, 0))

    @property
    def is_dimensionless(self) -> bool:
        return self._base() == (1.0, ())

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Unit) and self.same_as(other)

    def __hash__(self) -> int:
        return hash(self._base()[1])

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return f"Unit({self.text!r})"


@lru_cache(maxsize=512)
def _parse(text: str) -> Unit:
    if text in ("", "1", "-", "dimensionless"):
        return Unit(_REGISTRY.dimensionless, "1")
    pint_text = _TOKEN_SEPARATOR.sub("*", text).replace("^", "**")
    try:
        parsed = _REGISTRY.parse_units(pint_text)
    except Exception as exc:  # pint raises several unrelated types for bad text
        raise UnitSyntaxError(
            f"unknown unit '{text}' (write units as N.m.s, rad/s, kg.m^2, Hz, deg, 1): {exc}") from None
    return Unit(parsed, text)


def _from_pint(pint_unit: pint.Unit) -> Unit:
    if pint_unit.dimensionless and not pint_unit._units:
        return Unit(pint_unit, "1")
    text = f"{pint_unit:~}".replace(" * ", ".").replace(" / ", "/").replace(" ** ", "^").replace("**", "^")
    return Unit(pint_unit, text)


DIMENSIONLESS = Unit.parse("1")
RAD = Unit.parse("rad")
DEG = Unit.parse("deg")
SECOND = Unit.parse("s")
