"""TC values quantised to their encodings (engine/language/quantise.py): the stack's value is a function
of the uplinked word alone, re-encodes to it, and float64 noise does not change the word."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fcp.algorithms.mil1750a import encode1750, fvalue1750
from fcp.language.quantise import ZERO_BELOW, quantised, uplinked
from fcp.language.tc_encoding import encode


def _scalar(value: float, encoding: str) -> dict:
    """A parameter as the TC step builds it before quantisation."""
    e = encode(value, encoding)
    return {"name": "p", "value": value, "unit": "1", "encoding": encoding,
            **{k: v for k, v in e.items() if k not in ("encoding", "value")}, "value_sent": e["value"]}


def _array(values, encoding: str) -> dict:
    array = np.asarray(values, dtype=float)
    return {"name": "p", "value": array, "unit": "1", "encoding": encoding, "shape": list(array.shape),
            "raw": None, "hex": None, "value_sent": None}


@pytest.mark.parametrize("noisy, exact", [(0.9999999999999991, 1.0), (0.49999999999999994, 0.5),
                                          (-1.0000000000000002, -1.0), (2.9999999999999996, 3.0)])
def test_a_1750a_value_just_below_a_representable_one_is_sent_as_it(noisy, exact):
    # plain truncation would take a whole last bit away (0.99999988 for 1.0)
    assert encode1750(noisy).word != encode1750(exact).word
    p = uplinked(_scalar(noisy, "mil1750a32"))
    assert p["hex"] == encode1750(exact).hex and p["value"] == p["value_sent"] == exact
    assert (p["mantissa"], p["exponent"]) == (encode1750(exact).mantissa, encode1750(exact).exponent)


def test_the_value_is_the_shortest_decimal_of_the_word():
    p = uplinked(_scalar(9.56, "mil1750a32"))  # the seed's value survives: it is the shortest of its word
    assert p["value"] == 9.56 and p["value_sent"] == fvalue1750(9.56) and p["hex"] == encode1750(9.56).hex
    p = uplinked(_scalar(0.9347037484885129, "mil1750a32"))
    assert p["value"] == 0.9347038 and encode1750(0.9347038).word == p["raw"]
    p = uplinked(_scalar(0.1, "ieee754_32"))
    assert p["value"] == 0.1 and p["value_sent"] == float(np.float32(0.1)) and p["hex"] == "0x3DCCCCCD"


def test_noise_in_the_last_bits_gives_the_same_parameter():
    for encoding in ("mil1750a32", "ieee754_32"):
        for x in (0.9347037484885129, -0.2764939816781645, 17432.089801463513, 4.803509588827896e-06):
            neighbours = [x, math.nextafter(x, math.inf), math.nextafter(x, -math.inf), x * (1 + 2**-44), x * (1 - 2**-44)]
            assert len({str(uplinked(_scalar(v, encoding))) for v in neighbours}) == 1, (encoding, x)


def test_elements_2_to_the_minus_40_of_the_largest_are_zero_in_an_array():
    noisy = [[0.9999999999999991, 5.249230003207156e-16, 0.7985611510791367], [1.0, 0.0, -1.9032120534504673e-16]]
    clean = [[1.0, 0.0, 0.7985611510791367], [1.0, 0.0, 0.0]]
    for encoding in ("mil1750a32", "ieee754_32"):
        p, q = uplinked(_array(noisy, encoding)), uplinked(_array(clean, encoding))
        assert {k: str(v) for k, v in p.items()} == {k: str(v) for k, v in q.items()}
        assert p["raw"][0][1] == p["raw"][1][2] == 0 and p["hex"][0][1] == "0x00000000"
        np.testing.assert_array_equal(p["value"], quantised(np.array(clean), encoding))
    # just above the threshold an element is kept
    kept = uplinked(_array([1.0, 2 * ZERO_BELOW], "ieee754_32"))
    assert kept["value"][1] == quantised(2 * ZERO_BELOW, "ieee754_32") != 0.0


def test_a_scalar_is_never_zeroed_and_other_encodings_are_left_alone():
    assert uplinked(_scalar(1e-17, "ieee754_32"))["raw"] != 0  # alone, a scalar has no scale to be noise against
    for p in (_scalar(3, "uint16"), _scalar(462093067.18275297, "ieee754_64")):
        assert uplinked(p) is p
    integer = {**_array([1.0, 2.0], "mil1750a32"), "value": np.array([1, 2])}
    assert uplinked(integer) is integer


@settings(max_examples=300, deadline=None)
@given(st.floats(min_value=-1e30, max_value=1e30, allow_nan=False, allow_infinity=False).filter(lambda x: abs(x) > 1e-30),
       st.sampled_from(["mil1750a32", "ieee754_32"]))
def test_the_value_re_encodes_to_the_word_and_stays_within_a_last_bit(x, encoding):
    p = uplinked(_scalar(x, encoding))
    again = encode(p["value"], encoding)
    assert again["hex"] == p["hex"] and again["value"] == p["value_sent"]  # what fcp export-stack checks
    assert abs(p["value"] - x) <= abs(x) * 2.0**-22
    assert float(f"{p['value']:.8e}") == p["value"]  # at most 9 significant digits, as a 24-bit mantissa needs
