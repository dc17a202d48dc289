"""Units of the values bound in procedures, for the static unit check.

Unit text is written as in the seeds and the databases: ``N.m.s``, ``rad/s``, ``kg.m^2``, ``Hz``,
``deg``, ``1`` (dimensionless).  A small dimensional algebra below does the products, quotients and
powers and the reduction to base units, from fcp's own list of units (units.txt).

Two units are *the same* when they reduce to the same SI base units with a factor of exactly 1:
``N.m.s`` is ``kg.m^2/s``, ``Hz`` is ``1/s``.  fcp is stricter than common practice in one way: the
radian is kept as a unit of its own, so ``rad/s`` is not ``Hz`` (a 2π mistake), and ``deg`` is not
``rad`` (the factor is not 1).  Converting is always explicit in the procedure (``rad(x)``, ``deg(x)``).

Why hand-written, not pint: fcp used pint until issue 7.  Importing pint costs 70-190 ms at every
start (pint.compat imports scipy, then importlib.metadata, platformdirs, logging, email,
flexparser/flexcache), most of `fcp validate`'s budget of 1.5x the import floor, for an algebra of
some sixty units.  The rules below are pint 0.25's, followed step by step so that every result is
the same to the bit: the same tokenizer (Python's ``tokenize``) and operator precedence, the same
prefix/plural resolution of names, the same order of the factors multiplied when reducing, the same
display text (``f"{unit:~}"``: numerator then denominator, each sorted by the unit's full name).
pint stays a test-only dependency (the ``test`` extra): tests/language/test_units_pint.py compares both on
every unit text of procedures/ and schemas/ and on generated products, quotients and powers.
"""
from __future__ import annotations

import math
import operator
import re
import token as _tok
import tokenize
from functools import lru_cache
from io import BytesIO
from numbers import Number
from pathlib import Path

_DEFINITIONS = Path(__file__).with_name("units.txt")
_TOKEN_SEPARATOR = re.compile(r"(?<=[A-Za-z0-9)])\.(?=[A-Za-z(])")

# Bounds on unit text: exponents are evaluated as Python numbers, so 'm^(9^(9^9))' would compute
# 9**387420489 before anything could refuse it.  Exponents are plain numbers, one per factor.
MAX_UNIT_TEXT = 80
MAX_EXPONENT = 12
_UNIT_TOKEN = re.compile(r"\s+|\*\*|\d+(?:\.\d+)?|[-+]|\^|.")


class UnitSyntaxError(ValueError):
    """A unit text that cannot be parsed."""


class Unit:
    """An immutable physical unit with its display text."""

    __slots__ = ("_resolved", "text", "_reduced")

    def __init__(self, units: dict | None, text: str):
        self._resolved = units  # {full unit name: exponent}, or None until first needed (module constants)
        self.text = text
        self._reduced = None  # (factor, base units), computed once: the validator compares units often

    @property
    def _units(self) -> dict:
        if self._resolved is None:
            self._resolved = _parse(self.text)._units
        return self._resolved

    # -- construction -----------------------------------------------------------------------------
    @staticmethod
    def parse(text: str) -> "Unit":
        """Parse ``text`` (``"N.m.s"``, ``"rad/s"``, ``"1"``...); raise :class:`UnitSyntaxError`."""
        return _parse(str(text).strip())

    @staticmethod
    def known(text: str) -> "Unit":
        """A unit of fcp's own code (not of a user's file), parsed when first used: importing fcp
        reads no unit table."""
        return Unit(None, text)

    # -- algebra ----------------------------------------------------------------------------------
    def __mul__(self, other: "Unit") -> "Unit":
        # keep the author's spelling when one side is dimensionless (N.m.s, not the sorted m.N.s)
        if other.is_dimensionless:
            return self
        if self.is_dimensionless:
            return other
        return _from_units(_container_combine(self._units, other._units, operator.add))

    def __truediv__(self, other: "Unit") -> "Unit":
        if other.is_dimensionless:
            return self
        return _from_units(_container_combine(self._units, other._units, operator.sub))

    def __pow__(self, exponent: float) -> "Unit":
        if not abs(exponent) <= MAX_EXPONENT:
            raise UnitSyntaxError(f"a unit can be raised to a power between -{MAX_EXPONENT} and {MAX_EXPONENT}, "
                                  f"not {exponent:g}")
        # zero exponents are kept, as pint kept them (m^0 is shown 'm^0' and is dimensionless)
        return _from_units({name: power * exponent for name, power in self._units.items()})

    # -- comparison -------------------------------------------------------------------------------
    def _base(self) -> tuple[float, tuple]:
        if self._reduced is None:
            self._reduced = _registry().reduce(self._units)
        return self._reduced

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
        (name, _), = angle._units.items()
        return float(self._units.get(name, 0))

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


# -- unit containers: {full name: exponent}, in insertion order ---------------------------------------
def _container_combine(left: dict, right: dict, op) -> dict:
    """Product (op=add) or quotient (op=sub) of two containers; a power that reaches 0 is dropped."""
    out = dict(left)
    for name, power in right.items():
        value = op(out.get(name, 0), power)
        if value == 0:
            out.pop(name, None)
        else:
            out[name] = value
    return out


class ParserHelper:
    """A scale and a product of names with exponents: the value of a unit expression while parsed.

    Same arithmetic as pint's ParserHelper (and the same class name, so that the rare message of an
    unsupported operation, e.g. 'unsupported operand type(s) for +: ...', reads as before)."""

    __slots__ = ("scale", "d")

    def __init__(self, scale=1, d: dict | None = None):
        self.scale = scale
        self.d = {} if d is None else d

    def _operate(self, items, op) -> dict:
        d = dict(self.d)
        for key, value in items:
            d[key] = op(d.get(key, 0), value)
        return {k: v for k, v in d.items() if v != 0}

    def __mul__(self, other):
        if isinstance(other, ParserHelper):
            return ParserHelper(self.scale * other.scale, self._operate(other.d.items(), operator.add))
        if isinstance(other, Number):
            return ParserHelper(self.scale * other, dict(self.d))
        return NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, ParserHelper):
            return ParserHelper(self.scale / other.scale, self._operate(other.d.items(), operator.sub))
        if isinstance(other, Number):
            return ParserHelper(self.scale / other, dict(self.d))
        return NotImplemented

    __floordiv__ = __truediv__

    def __rtruediv__(self, other):
        if isinstance(other, Number):
            new = self.__pow__(-1)
            new.scale *= other
            return new
        return NotImplemented

    def __pow__(self, other):
        if not isinstance(other, Number):
            return NotImplemented
        d = {key: value * other for key, value in self.d.items()}
        return ParserHelper(self.scale**other, d)


# Text substitutions before tokenizing, as pint's string_preprocessor
_IDENTIFIER = r"[_a-zA-Z][_a-zA-Z0-9]*"
_SUBSTITUTIONS = [(re.compile(pattern.format(_IDENTIFIER)), replacement) for pattern, replacement in (
    ("\N{DEGREE SIGN}", "degree"),
    (r"([\w\.\-\+\*\\\^])\s+", r"\1 "),  # merge multiple spaces
    (r"({}) squared", r"\1**2"),
    (r"({}) cubed", r"\1**3"),
    (r"cubic ({})", r"\1**3"),
    (r"square ({})", r"\1**2"),
    (r"sq ({})", r"\1**2"),
    (r"\b([0-9]+\.?[0-9]*)(?=[e|E][a-zA-Z]|[a-df-zA-DF-Z])", r"\1*"),  # number then letter: a product
    (r"([\w\.\)])\s+(?=[\w\(])", r"\1*"),  # space between factors: a product
)]
_PRETTY_TABLE = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹·⁻", "0123456789*-")
_PRETTY_EXPONENT = re.compile(r"(⁻?[⁰¹²³⁴⁵⁶⁷⁸⁹]+(?:\.[⁰¹²³⁴⁵⁶⁷⁸⁹]*)?)")


def _preprocess(text: str) -> str:
    text = text.replace(",", "").replace(" per ", "/")
    for pattern, replacement in _SUBSTITUTIONS:
        text = pattern.sub(replacement, text)
    text = _PRETTY_EXPONENT.sub(r"**(\1)", text)
    return text.translate(_PRETTY_TABLE).replace("^", "**")


class _SyntaxError(Exception):
    """A unit expression that does not parse (the text is pint's DefinitionSyntaxError's)."""


_PRIORITY = {"**": 3, "^": 3, "unary": 2, "*": 1, "": 1, "//": 1, "/": 1, "%": 1, "+": 0, "-": 0}
_BINARY = {"**": operator.pow, "*": operator.mul, "": operator.mul, "/": operator.truediv, "+": operator.add,
           "-": operator.sub, "%": operator.mod, "//": operator.floordiv}
_UNARY = {"+": lambda x: x, "-": lambda x: x * -1}


def _tree(tokens, index=0, depth=0, prev_op="<none>"):
    """Operator-precedence tree of the tokens: pint's ``_build_eval_tree``, rule for rule.

    A node is (token,) for a value, (operator_text, operand) for a unary operation and
    (operator_text, left, right) for a binary one (operator '' for an implicit product, 'm(s)')."""
    result = None
    while True:
        current = tokens[index]
        kind, text = current.type, current.string
        if kind == _tok.OP:
            if text == ")":
                if prev_op == "<none>":
                    raise _SyntaxError(f"unopened parentheses in tokens: {current}")
                _present(result)
                return (result, index) if prev_op == "(" else (result, index - 1)
            elif text == "(":
                right, index = _tree(tokens, index + 1, 0, text)
                if not tokens[index][1] == ")":
                    raise _SyntaxError("weird exit from parentheses")
                result = ("", result, right) if result else right
            elif text in _PRIORITY:
                if result:
                    if _PRIORITY[text] <= _PRIORITY.get(prev_op, -1) and text not in ("**", "^"):
                        return result, index - 1
                    right, index = _tree(tokens, index + 1, depth + 1, text)
                    result = (text, result, right)
                else:
                    right, index = _tree(tokens, index + 1, depth + 1, "unary")
                    result = (text, right)
        elif kind in (_tok.NUMBER, _tok.NAME):
            if result:
                if _PRIORITY[""] <= _PRIORITY.get(prev_op, -1):
                    return result, index - 1
                right, index = _tree(tokens, index, depth + 1, "")
                result = ("", result, right)
            else:
                result = (current,)
        if tokens[index][0] == _tok.ENDMARKER:
            if prev_op == "(":
                raise _SyntaxError("unclosed parentheses in tokens")
            _present(result)
            return (result, index) if depth > 0 or prev_op else (result, -1)
        if index + 1 >= len(tokens):
            raise _SyntaxError("unexpected end to tokens")
        index += 1


def _present(node) -> None:
    if node is None:  # pint asserted here: its message was empty
        raise AssertionError()


def _evaluate(node):
    if len(node) == 3 and node[2] is not None:
        op, left, right = node
        if op not in _BINARY:
            raise _SyntaxError(f"missing binary operator '{op}'")
        return _BINARY[op](_evaluate(left), _evaluate(right))
    if len(node) > 1:
        op, operand = node[:2]
        if operand is None:
            raise AssertionError("self.left not EvalTreeNode (4)")
        if op not in _UNARY:
            raise _SyntaxError(f"missing unary operator '{op}'")
        return _UNARY[op](_evaluate(operand))
    token = node[0]
    if token.type == _tok.NUMBER:
        try:
            return int(token.string)
        except ValueError:
            return float(token.string)
    return ParserHelper(1, {token.string: 1})


def _expression(text: str) -> ParserHelper:
    """Scale and names of a unit expression (pint's ParserHelper.from_string)."""
    if not text:
        return ParserHelper()
    text = _preprocess(text)
    brackets = "[" in text
    if brackets:
        text = text.replace("[", "__obra__").replace("]", "__cbra__")
    tokens = [t for t in tokenize.tokenize(BytesIO(text.encode("utf-8")).readline) if t.type != _tok.ENCODING]
    value = _evaluate(_tree(tokens, 0, 0)[0])
    if isinstance(value, Number):
        return ParserHelper(value)
    if brackets:
        value = ParserHelper(value.scale, {k.replace("__obra__", "[").replace("__cbra__", "]"): v
                                           for k, v in value.d.items()})
    for name in list(value.d):
        if name.lower() == "nan":
            del value.d[name]
            value.scale = math.nan
    return value


# -- the table of units (units.txt) ---------------------------------------------------------------------
class _Definition:
    __slots__ = ("name", "symbol", "scale", "reference", "is_base")

    def __init__(self, name, symbol, scale, reference, is_base):
        self.name, self.symbol, self.scale, self.reference, self.is_base = name, symbol, scale, reference, is_base


class _UndefinedUnit(Exception):
    def __str__(self) -> str:
        return f"'{self.args[0]}' is not defined in the unit registry"


class _Table:
    """The units and prefixes of units.txt, looked up as pint looks them up."""

    def __init__(self, lines):
        self.prefixes: dict[str, _Definition] = {"": _Definition("", "", 1, None, False)}
        self.units: dict[str, _Definition] = {}
        for raw in lines:
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            name, value, *names = (part.strip() for part in line.split("="))
            if name.endswith("-"):  # a prefix: 'kilo- = 1e3 = k-'
                names = [n.rstrip("-") for n in names]
                definition = _Definition(name.rstrip("-"), names[0] if names else "", _expression(value).scale,
                                         None, False)
                self._add(self.prefixes, definition, names)
                continue
            if value.startswith("["):  # a base unit: 'meter = [length] = m = metre'
                definition = _Definition(name, None, 1, {value: 1}, True)
            else:
                expression = _expression(value)
                definition = _Definition(name, None, expression.scale, expression.d, False)
            definition.symbol = names[0] if names and names[0] != "_" else name
            self._add(self.units, definition, names)

    @staticmethod
    def _add(target: dict, definition: _Definition, names: list) -> None:
        for key in (definition.name, *names):
            if key and key != "_":
                target[key] = definition

    def _candidates(self, name: str) -> tuple:
        found = {}
        for suffix in ("", "s"):
            for prefix, prefix_definition in self.prefixes.items():
                if name.startswith(prefix) and name.endswith(suffix):
                    stem = name[len(prefix):]
                    if suffix:
                        stem = stem[:-len(suffix)]
                        if len(stem) == 1:
                            continue
                    if stem in self.units:
                        found[(prefix_definition.name, self.units[stem].name)] = None
        for prefix, unit in list(found):
            if prefix:  # prefer 'kilo' 'gram' to 'kilogram' when both spell the same unit
                found.pop(("", prefix + unit), None)
        return tuple(found)

    def name(self, alias: str) -> str:
        """Full name of a unit written ``alias`` ('' for 'dimensionless'); defines prefixed units."""
        if alias == "dimensionless":
            return ""
        if alias in self.units:
            return self.units[alias].name
        candidates = self._candidates(alias)
        if not candidates:
            raise _UndefinedUnit(alias)
        prefix, unit = candidates[0]
        if not prefix:
            return unit
        full = prefix + unit
        if full in self.units:
            # 'kilog' is the kilogram: pint redefined the base unit here as 1000 g, and the next
            # reduction through kilogram recursed without end
            return self.units[full].name
        symbol_prefix, symbol_unit = self._candidates(full)[0]
        symbol = self.prefixes[symbol_prefix].symbol + self.units[symbol_unit].symbol
        self.units[full] = _Definition(full, symbol, self.prefixes[prefix].scale, {unit: 1}, False)
        return full

    def parse(self, text: str) -> dict:
        """{full name: exponent} of a unit text (pint's parse_units)."""
        text = text.replace("%", " percent ")
        if not text:
            return {}
        expression = _expression(text.strip())
        if expression.scale != 1:
            raise ValueError("Unit expression cannot have a scaling factor.")
        units: dict = {}
        for alias, power in expression.d.items():
            name = self.name(alias)
            if not name:
                continue
            value = units.get(name, 0) + power
            if value:
                units[name] = value
            else:
                del units[name]  # KeyError: pint failed the same way on a zero power ('m^0')
        return units

    def _root(self, units: dict) -> tuple:
        """Factor and base units of a container (pint's _get_root_units, same order of products)."""
        if not units:
            return 1, {}
        base: dict = {}
        numerator: dict = {}
        denominator: dict = {}

        def walk(reference, exponent):
            for key, power in reference.items():
                power = exponent * power
                definition = self.units[self.name(key)]
                if definition.is_base:
                    base[definition.name] = base.get(definition.name, 0) + power
                    continue
                if power < 0:
                    denominator[definition.scale] = denominator.get(definition.scale, 0) - power
                else:
                    numerator[definition.scale] = numerator.get(definition.scale, 0) + power
                if definition.reference is not None:
                    walk(definition.reference, power)

        walk(units, 1)
        # cancel a scale found both above and below the line, then multiply in that order
        while any(scale in denominator for scale in numerator):
            for scale, power in numerator.items():
                if scale in denominator and power >= denominator[scale]:
                    numerator[scale] -= denominator.pop(scale)
            for scale, power in denominator.items():
                if scale in numerator and power >= numerator[scale]:
                    denominator[scale] -= numerator.pop(scale)
        factor = 1
        for scale, power in numerator.items():
            if power != 0:
                factor *= scale**power
        for scale, power in denominator.items():
            if power != 0:
                factor *= scale**-power
        return factor, {k: v for k, v in base.items() if v != 0}

    @lru_cache(maxsize=1024)
    def _reduce(self, items: tuple) -> tuple[float, tuple]:
        # as pint's (1.0 * u).to_base_units(): the base units of u, then 1.0 times the factor of
        # u / base (nothing when u is already in base units)
        units = dict(items)
        _, base = self._root(units)
        magnitude = 1.0 if units == base else 1.0 * self._root(_container_combine(units, base, operator.sub))[0]
        return float(magnitude), tuple(sorted(base.items()))

    def reduce(self, units: dict) -> tuple[float, tuple]:
        return self._reduce(tuple(units.items()))

    def symbol(self, name: str) -> str:
        return self.units[name].symbol


@lru_cache(maxsize=1)
def _registry() -> _Table:
    with _DEFINITIONS.open(encoding="utf-8") as lines:
        return _Table(lines)


def _check_bounds(text: str) -> None:
    """Refuse unit text whose evaluation could take unbounded time (see MAX_EXPONENT)."""
    if len(text) > MAX_UNIT_TEXT:
        raise UnitSyntaxError(f"unit text of {len(text)} characters (limit {MAX_UNIT_TEXT}): "
                              "write units as N.m.s, rad/s, kg.m^2, Hz, deg, 1")
    tokens = [t for t in _UNIT_TOKEN.findall(text) if not t.isspace()]
    for i, token in enumerate(tokens):
        if token not in ("^", "**"):
            continue
        rest = tokens[i + 1:i + 3]
        sign = 1 if rest[:1] and rest[0] in "+-" else 0
        number = rest[sign] if len(rest) > sign else ""
        after = tokens[i + 2 + sign] if len(tokens) > i + 2 + sign else ""
        if not number[:1].isdigit() or after in ("^", "**") or not float(number) <= MAX_EXPONENT:
            raise UnitSyntaxError(f"unit '{text}': an exponent must be a plain number between -{MAX_EXPONENT} "
                                  f"and {MAX_EXPONENT}, one per factor (as in kg.m^2, s^-1, kg^0.5)")


@lru_cache(maxsize=512)
def _parse(text: str) -> Unit:
    if text in ("", "1", "-", "dimensionless"):
        return Unit({}, "1")
    _check_bounds(text)
    expression = _TOKEN_SEPARATOR.sub("*", text).replace("^", "**")
    try:
        units = _registry().parse(expression)
    except Exception as exc:  # the parser fails in several ways on bad text; each says why
        raise UnitSyntaxError(
            f"unknown unit '{text}' (write units as N.m.s, rad/s, kg.m^2, Hz, deg, 1): {exc}") from None
    _check_powers(units, text)
    return Unit(units, text)


def _check_powers(units: dict, text: str) -> None:
    worst = max((abs(e) for e in units.values()), default=0)
    if worst > MAX_EXPONENT:
        raise UnitSyntaxError(f"unit '{text}' has a power of {worst:g}, beyond the limit of {MAX_EXPONENT}")


def _format(units: dict) -> str:
    """Display text of a derived unit: symbols, numerator then denominator, each sorted by full name
    (pint's ``f"{unit:~}"`` with fcp's separators: 'kg.m^2/s', 'rad/s/N')."""
    symbol = _registry().symbol
    above = sorted((name, power) for name, power in units.items() if not power < 0)
    below = sorted((name, power) for name, power in units.items() if power < 0)
    top = [symbol(n) if p == 1 else f"{symbol(n)}^{abs(p):n}" for n, p in above]
    bottom = [symbol(n) if p == -1 else f"{symbol(n)}^{abs(p):n}" for n, p in below]
    if not top and not bottom:
        return ""
    numerator = ".".join(top) or "1"
    return "/".join([numerator, *bottom]) if bottom else numerator


def _from_units(units: dict) -> Unit:
    if not units:
        return Unit(units, "1")
    text = _format(units)
    _check_powers(units, text)
    return Unit(units, text)


DIMENSIONLESS = Unit.known("1")
RAD = Unit.known("rad")
DEG = Unit.known("deg")
SECOND = Unit.known("s")
