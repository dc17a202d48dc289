"""The hand-written unit algebra (engine/language/units.py) gives pint's results, to the bit.

fcp used pint until issue 7; its import chain cost most of the start-up budget of `fcp validate`,
so engine/language/units.py follows pint's rules itself.  pint stays a test-only dependency (the `test`
extra) so that this file can prove the two agree: on the unit table read from units.txt, on every
unit text written in procedures/, schemas/, the test cases and the algorithm registry, on products,
quotients and powers generated from them (display text, reduced factor compared with ==, base
dimensions) and on the messages for bad unit text.
"""
from __future__ import annotations

import itertools
import json
import re
from functools import lru_cache

import pytest
import yaml

from fcp.language import units as fcp_units
from fcp.language.units import Unit, UnitSyntaxError

from tests.conftest import REPO

pint = pytest.importorskip("pint")


# -- pint's side: what engine/language/units.py did with pint before issue 7 ------------------------------------
@lru_cache(maxsize=1)
def _pint_registry():
    return pint.UnitRegistry(str(fcp_units._DEFINITIONS))


def pint_parse(text: str):
    """(pint unit, text) as the pint-based Unit.parse; raises UnitSyntaxError with its message."""
    text = str(text).strip()
    if text in ("", "1", "-", "dimensionless"):
        return _pint_registry().dimensionless, "1"
    fcp_units._check_bounds(text)
    pint_text = fcp_units._TOKEN_SEPARATOR.sub("*", text).replace("^", "**")
    try:
        parsed = _pint_registry().parse_units(pint_text)
    except Exception as exc:
        raise UnitSyntaxError(
            f"unknown unit '{text}' (write units as N.m.s, rad/s, kg.m^2, Hz, deg, 1): {exc}") from None
    fcp_units._check_powers(dict(parsed._units), text)
    return parsed, text


def pint_text(pint_unit) -> str:
    if pint_unit.dimensionless and not pint_unit._units:
        return "1"
    return f"{pint_unit:~}".replace(" * ", ".").replace(" / ", "/").replace(" ** ", "^").replace("**", "^")


def pint_base(pint_unit) -> tuple:
    # pint caches reductions by container, and its containers compare equal whatever their order: the
    # last bit of km.deg's factor was then that of deg.km if reduced first.  Reduce from clean caches
    # so that the comparison is with pint's rule, not with its history (engine/language/units.py's own cache
    # keeps the order, so its results do not depend on what was reduced before).
    registry = _pint_registry()
    for cache in ("root_units", "conversion_factor", "dimensionality"):
        getattr(registry._cache, cache).clear()
    registry._base_units_cache.clear()
    base = (1.0 * pint_unit).to_base_units()
    return float(base.magnitude), tuple(sorted(base.units._units.items()))


def assert_same(unit: Unit, pint_unit, text: str) -> None:
    assert list(unit._units.items()) == list(pint_unit._units.items()), text
    assert unit._base() == pint_base(pint_unit), text  # the factor compared with ==, not approximately
    assert unit.text == text, text


# -- the unit texts fcp meets -----------------------------------------------------------------------------
_QUOTED_UNIT = re.compile(r"""\b(?:q|convert)\((?:[^'"()]|\([^()]*\))*?((?:,\s*['"][^'"]*['"]\s*)+)\)""")


def _walk_units(node, found: set) -> None:
    if isinstance(node, dict):
        for key, value in node.items():
            if key in ("unit", "units") and isinstance(value, str):
                found.add(value)
            elif key in ("unit", "units") and isinstance(value, dict):  # a schema's unit property
                for word in ("examples", "enum", "default", "const"):
                    entry = value.get(word)
                    found.update(e for e in (entry if isinstance(entry, list) else [entry]) if isinstance(e, str))
                _walk_units(value, found)
            else:
                _walk_units(value, found)
    elif isinstance(node, list):
        for item in node:
            _walk_units(item, found)
    elif isinstance(node, str):
        for match in _QUOTED_UNIT.finditer(node):
            found.update(re.findall(r"""['"]([^'"]*)['"]""", match.group(1)))


@lru_cache(maxsize=1)
def unit_texts() -> tuple[str, ...]:
    found: set[str] = set()
    for path in sorted((REPO / "procedures").rglob("*.yaml")) + [REPO / "tests" / "dry_run_cases.yaml"]:
        _walk_units(yaml.safe_load(path.read_text(encoding="utf-8")), found)
    for path in sorted((REPO / "schemas").glob("*.json")):
        _walk_units(json.loads(path.read_text(encoding="utf-8")), found)
    from fcp.language.registry import ALGORITHMS

    for algorithm in ALGORITHMS.values():
        for port in (*algorithm.inputs.values(), *algorithm.outputs.values(), *algorithm.channels.values()):
            found.add(port.unit)
    # every name, symbol and alias of the table, and each prefix on a few units
    table = _pint_registry()
    found.update(table._units)
    found.update(f"{prefix}{unit}" for prefix in table._prefixes if prefix for unit in ("m", "s", "g", "N", "rad", "Hz"))
    # pint redefines a base unit spelt with a prefix ('kilog' is kilogram), after which its reductions
    # through it never end: engine/language/units.py keeps the base unit (tests/language/test_units.py), pint is not asked
    return tuple(sorted(t for t in found if t is not None and t != "kilog"))


def test_the_texts_cover_the_procedures():
    texts = unit_texts()
    assert {"N.m.s", "rad/s", "deg", "kg.m^2", "s", "1"} <= set(texts)
    assert len(texts) > 150


def test_the_unit_table_is_pints():
    table = fcp_units._registry()
    reference = _pint_registry()
    assert list(table.prefixes) == list(reference._prefixes)
    for key, prefix in reference._prefixes.items():
        mine = table.prefixes[key]
        assert (mine.name, mine.symbol, repr(mine.scale)) == (prefix.name, prefix.symbol, repr(prefix.converter.scale))
    for key, definition in reference._units.items():
        mine = table.units[key]
        assert (mine.name, mine.symbol, mine.is_base) == (definition.name, definition.symbol, definition.is_base), key
        assert (repr(mine.scale), type(mine.scale)) == (repr(definition.converter.scale), type(definition.converter.scale)), key
        assert list(mine.reference.items()) == list(definition.reference.items()), key


def test_every_unit_text_parses_as_pint_parses_it():
    for text in unit_texts():
        try:
            reference, shown = pint_parse(text)
        except UnitSyntaxError as exc:
            with pytest.raises(UnitSyntaxError) as info:
                Unit.parse(text)
            assert str(info.value) == str(exc)
            continue
        assert_same(Unit.parse(text), reference, shown)


def _pool() -> list[str]:
    # a spread of the texts: short and compound ones, angles, prefixes, time, fractional powers
    chosen = ["1", "m", "s", "kg", "rad", "deg", "N.m.s", "mN.m.s", "rad/s", "deg/s", "Hz", "mHz", "kg.m^2",
              "N.m", "arcsec", "km", "au", "min", "h", "day", "%", "ppm", "kg^0.5.m", "rad/s^2", "deg/s/min",
              "W", "V", "T", "A", "bar", "rpm", "sr", "B", "bit", "g_0", "µs", "us", "ms", "Pa", "m/s^2"]
    return chosen + [t for t in unit_texts() if t not in chosen][::7]


def assert_same_result(compute, expected) -> None:
    """``compute()`` gives pint's ``expected`` unit, or the same message when beyond the bounds."""
    try:
        fcp_units._check_powers(dict(expected._units), pint_text(expected))
    except UnitSyntaxError as exc:
        with pytest.raises(UnitSyntaxError) as info:
            compute()
        assert str(info.value) == str(exc)
        return
    assert_same(compute(), expected, pint_text(expected))


def parsed_pool() -> list:
    pool = []
    for text in _pool():
        try:
            pool.append((Unit.parse(text), pint_parse(text)[0]))
        except UnitSyntaxError:
            pass
    return pool


@pytest.mark.slow
@pytest.mark.parametrize("operation", ["mul", "div"])
def test_products_and_quotients_as_pint(operation):
    for (a, pa), (b, pb) in itertools.product(parsed_pool(), repeat=2):
        # engine/language/units.py keeps the author's text when one side is dimensionless (as before)
        if b.is_dimensionless or (operation == "mul" and a.is_dimensionless):
            continue
        if operation == "mul":
            assert_same_result(lambda: a * b, pa * pb)
        else:
            assert_same_result(lambda: a / b, pa / pb)


@pytest.mark.parametrize("exponent", [2, 3, -1, -2, 0.5, 1.5, -0.5, 1 / 3, 0, 12, 2.0])
def test_powers_as_pint(exponent):
    other_unit, other = Unit.parse("deg/s"), pint_parse("deg/s")[0]
    for unit, reference in parsed_pool():
        assert_same_result(lambda: unit**exponent, reference**exponent)
        # chains: (a^k)/b keeps agreeing (the order of the factors in the reduction)
        within = abs(exponent) * max(map(abs, unit._units.values()), default=0) <= fcp_units.MAX_EXPONENT
        if within and not (unit**exponent).is_dimensionless:
            assert_same_result(lambda: unit**exponent / other_unit, reference**exponent / other)


# Texts an author may get wrong, and texts only a parser knows what to do with: same unit or same message.
ODD_TEXTS = [
    "furlongz", "m/", "m*", "(m", "m)", "m+s", "-m", "10*m", "2 m", "m^2m", "m^2e3", "m s", "N m", "/s", "*m",
    "m//s", "m^-2", "m^+2", "s^-1.5", "()", "m()", "m(s)", "1/s", "2/s", "0.5", "m.", ".m", "m..s", "m^", "m^ 2",
    "m ^ 2", "m@s", "m,s", "m per s", "m squared", "meter squared", "µs", "us", "μs", "°", "°/s", "deg²", "m²",
    "m⁻¹", "Ω", "kΩ", "hours", "days", "meters", "degs", "ms", "mins", "Nm", "m/s/s", "(m/s)^2", "m/(s.kg)",
    "m/(s kg)", "1/1", "m/m", "m*1", "nan", "inf", "m^0", "m^0.0", "g_0", "%", "%/s", "ppm", "km/h", "kbit", "kB",
    "dm", "cd", "dd", "Pa", "pA", "[length]", "m[", "m'", 'm"', "m#x", "if", "None", "True", "lambda", "m\ts",
    "m  s", " m ", "m\n", "e", "E", "2e", "m^1e400", "m^-0", "m^0.5^2", "m^(2)", "sec", "metre", "amp", "π", "pi",
    "pis", "arcsecs", "revs", "radians", "Hz.s", "mHz", "MHz", "Mm", "µm", "kK", "gram", "kg.g", "mg", "m/-s",
    "m*-1", "-", "+m", "m**2", "m^12", "m^-12", "kg^0.5", "1/Hz", "(s)", "((m))", "m/(s)", "m(", ")m", "m)(s",
    "s^-1.m", "N.m/rad", "mN.m.s/(kg.m^2)", "rad.s^-1", "m" * 80, "m" * 81, "kilometer", "kilometers", "millis",
    "dimensionless.m", "m/dimensionless", "m^13", "m^(9^(9^9))", "1 / s", "kg m^2 s^-2", "°C", "degC",
]


@pytest.mark.parametrize("text", ODD_TEXTS)
def test_odd_texts_as_pint(text):
    try:
        reference, shown = pint_parse(text)
    except UnitSyntaxError as exc:
        with pytest.raises(UnitSyntaxError) as info:
            Unit.parse(text)
        assert str(info.value) == str(exc)
        return
    assert_same(Unit.parse(text), reference, shown)


def test_angle_power_as_pint():
    for text in _pool():
        try:
            unit, (reference, _) = Unit.parse(text), pint_parse(text)
        except UnitSyntaxError:
            continue
        for angle in ("rad", "deg"):
            (name, _), = pint_parse(angle)[0]._units.items()
            assert unit.angle_power(Unit.parse(angle)) == float(reference._units.get(name, 0))
