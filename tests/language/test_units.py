"""Unit algebra of the static unit check (engine/language/units.py)."""
from __future__ import annotations

import pytest

from fcp.language.units import DEG, DIMENSIONLESS, RAD, Unit, UnitSyntaxError

U = Unit.parse


def test_same_unit_reduces_to_si_base_with_factor_one():
    assert U("N.m.s").same_as(U("kg.m^2/s"))
    assert U("Hz").same_as(U("1/s"))
    assert U("N.m").same_as(U("kg.m^2.s^-2"))


def test_radian_is_kept_apart_so_hz_is_not_rad_per_s():
    assert not U("rad/s").same_as(U("Hz"))  # a 2 pi mistake
    assert not RAD.same_as(DIMENSIONLESS)


def test_degree_is_not_radian_but_converts():
    assert not DEG.same_as(RAD)
    assert DEG.factor_to(RAD) == pytest.approx(0.017453292519943295)
    assert U("km").factor_to(U("m")) == pytest.approx(1000.0)
    assert U("s").factor_to(U("m")) is None


def test_products_quotients_powers():
    assert (U("N.m.s") / U("s")).same_as(U("N.m"))
    assert (U("rad") / U("s")).text == "rad/s"
    assert (U("m") / U("m")).is_dimensionless and (U("m") / U("m")).text == "1"
    assert (U("m") ** 2).same_as(U("m^2"))
    assert (U("kg.m^2") ** 0.5).same_as(U("kg^0.5.m"))


def test_dimensionless_spellings():
    for text in ("1", "", "dimensionless"):
        assert U(text).is_dimensionless and U(text).text == "1"


def test_unknown_unit_message():
    with pytest.raises(UnitSyntaxError) as info:
        U("furlongz")
    assert str(info.value).startswith("unknown unit 'furlongz' (write units as N.m.s, rad/s, kg.m^2, Hz, deg, 1)")


# -- bounds: pint evaluates exponents as Python numbers; fcp refuses any but small plain ones ----------------
@pytest.mark.parametrize("text,message", [
    pytest.param("m^(9^(9^9))", "unit 'm^(9^(9^9))': an exponent must be a plain number between -12 and 12, one per "
                 "factor (as in kg.m^2, s^-1, kg^0.5)", id="tower"),
    pytest.param("m**9**9", "unit 'm**9**9': an exponent must be a plain number between -12 and 12, one per factor "
                 "(as in kg.m^2, s^-1, kg^0.5)", id="python-power-chain"),
    pytest.param("m^13", "unit 'm^13': an exponent must be a plain number between -12 and 12, one per factor "
                 "(as in kg.m^2, s^-1, kg^0.5)", id="big-exponent"),
    pytest.param("(((km^12)^12)^12)", "unit '(((km^12)^12)^12)' has a power of 1728, beyond the limit of 12",
                 id="nested-powers"),
    pytest.param("m" * 81, "unit text of 81 characters (limit 80): write units as N.m.s, rad/s, kg.m^2, Hz, deg, 1",
                 id="long-text"),
])
def test_unit_text_is_bounded(text, message):
    with pytest.raises(UnitSyntaxError) as info:
        U(text)
    assert str(info.value) == message


def test_powers_of_units_are_bounded():
    assert (U("m") ** 12).same_as(U("m^12"))
    with pytest.raises(UnitSyntaxError) as info:
        U("km") ** 1e300
    assert str(info.value) == "a unit can be raised to a power between -12 and 12, not 1e+300"
    with pytest.raises(UnitSyntaxError) as info:
        U("m^7") * U("m^6")
    assert str(info.value) == "unit 'm^13' has a power of 13, beyond the limit of 12"


def test_the_units_of_the_databases_and_seeds_are_known():
    # fcp reads its own short list of units (engine/language/units.txt), not pint's default thousand
    for text in ("N.m.s", "mN.m.s", "kg.m^2", "rad/s^2", "deg/s/min", "km", "au", "min", "h", "day", "Hz", "N.m",
                 "arcsec", "kg^0.5.m", "bar", "W", "V", "%", "rpm"):
        U(text)
    assert U("day").factor_to(U("s")) == 86400.0
    assert U("au").factor_to(U("km")) == pytest.approx(149597870.7)


def test_importing_fcp_builds_no_unit_registry():
    import subprocess
    import sys

    code = ("import sys; import fcp.language.units as u; from fcp.language.units import RAD, DEG; "
            "print(u._registry.cache_info().currsize, 'pint' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["0", "False"]


def test_a_prefixed_spelling_of_a_base_unit_keeps_the_base_unit():
    # 'kilog' is the kilogram; pint redefined the base unit as 1000 g there, and every later reduction
    # through the kilogram (N, J, W...) recursed without end
    assert U("kilog").same_as(U("kg"))
    assert U("mN").factor_to(U("N")) == pytest.approx(1e-3)
