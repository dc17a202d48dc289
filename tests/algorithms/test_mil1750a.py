"""MIL-STD-1750A 32-bit floats (RO-MMT-TN-2180 §5.2.4.9 fvalue1750): layout, truncation, range, errors."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.mil1750a import (
    LARGEST_POSITIVE,
    MOST_NEGATIVE,
    SMALLEST_NEGATIVE_MAGNITUDE,
    SMALLEST_POSITIVE,
    Float1750,
    decode1750,
    encode1750,
    encode1750_array,
    fvalue1750,
)

TWO_127 = 2.0**127
TWO_M129 = 2.0**-129
REL_ERR_BOUND = 2.0**-22  # mantissa >= 0.5 in magnitude, truncation error < 2**-23 of the scale

in_range_floats = st.floats(min_value=-TWO_127, max_value=TWO_127, exclude_max=True,
                            allow_nan=False, allow_infinity=False)
property_settings = settings(max_examples=200, deadline=None)


def _raises_exactly(message: str):
    return pytest.raises(AlgorithmInputError, match="^" + re.escape(message) + "$")


def _random_values(n: int, seed: int) -> np.ndarray:
    """Log-uniform magnitudes over the whole exponent range, random signs, some on the grid."""
    rng = np.random.default_rng(seed)
    magnitude = np.exp2(rng.uniform(-129.0, 127.0, n))
    sign = rng.choice([-1.0, 1.0], n)
    return sign * magnitude


def _seed_fvalue1750(value: float) -> tuple[float, float, int]:
    """RO-MMT-TN-2180 §5.2.4.9 transcribed step by step, with the corrections of algorithms/mil1750a.py:
    ``log`` of ``abs(value)``, ``-2**k`` normalised as ``-1 * 2**k`` for every k, and the negative
    branch ``u = 1 + y`` (the seed prints ``1 - y``).  An independent reference for the module."""
    if value == 0:
        return 0.0, 0.0, 0
    sign = 1 if value > 0 else -1
    log2 = math.log2(abs(value))  # the seed's log(value) / log(2), of abs(value), exact for 2**k
    temp = int(log2) if log2 <= 0 else int(log2) + 1
    if temp == log2 and sign > 0:
        temp = temp + 1
    if log2 == int(log2) and sign < 0:  # -2**k is -1 * 2**k (the seed gives k + 1 for k > 0)
        temp = int(log2)
    exponent = temp
    y = value / 2.0**exponent
    u = y - 0.5 if sign > 0 else 1 + y
    coef = 0.5
    bits_value = 0.0
    for _ in range(22):
        coef = coef / 2
        bit = int(u / coef)
        assert bit in (0, 1), f"bit field overflow for {value!r}: {bit}"
        u = u - bit * coef
        bits_value += bit * coef
    mantissa = bits_value + 0.5 if sign > 0 else bits_value - 1
    return mantissa * 2.0**exponent, mantissa, exponent


# --- word layout, worked by hand -------------------------------------------------------------

# word = (M & 0xFFFFFF) << 8 | (E & 0xFF), value = M * 2**(E - 23):
#   1.0  = 0.5 * 2**1:   M = 0.5 * 2**23 = 2**22 = 0x400000, E = 1 = 0x01   -> 0x40000001
#   0.5  = 0.5 * 2**0:   M = 0x400000, E = 0                               -> 0x40000000
#  -1.0  = -1 * 2**0:    M = -2**23, 24-bit two's complement 0x800000, E=0 -> 0x80000000
#  -0.5  = -1 * 2**-1 (not -0.5 * 2**0, unnormalised): E = -1 = 0xFF      -> 0x800000FF
#   3.0  = 0.75 * 2**2:  M = 0.75 * 2**23 = 0x600000, E = 2               -> 0x60000002
#  -3.0  = -0.75 * 2**2: M = -0x600000 = 2**24 - 0x600000 = 0xA00000       -> 0xA0000002
#   0.1  = 0.8 * 2**-3:  0.8 * 2**23 = 6710886.4, floor 6710886 = 0x666666, E = -3 = 0xFD
#                                                                          -> 0x666666FD
#  -0.1  = -0.8 * 2**-3: floor(-6710886.4) = -6710887 (toward minus infinity)
#                        = 2**24 - 6710887 = 0x999999 (bitwise NOT of 0x666666) -> 0x999999FD
HAND_EXAMPLES = [
    (1.0, 0x400000, 1, 0x40000001, 1.0),
    (0.5, 0x400000, 0, 0x40000000, 0.5),
    (-1.0, -0x800000, 0, 0x80000000, -1.0),
    (-0.5, -0x800000, -1, 0x800000FF, -0.5),
    (3.0, 0x600000, 2, 0x60000002, 3.0),
    (-3.0, -0x600000, 2, 0xA0000002, -3.0),
    (0.1, 6710886, -3, 0x666666FD, 6710886 * 2.0**-26),
    (-0.1, -6710887, -3, 0x999999FD, -6710887 * 2.0**-26),
    (0.0, 0, 0, 0x00000000, 0.0),
]


@pytest.mark.parametrize("x, mantissa, exponent, word, value", HAND_EXAMPLES)
def test_word_layout_hand_computed(x, mantissa, exponent, word, value):
    f = encode1750(x)
    assert f == Float1750(mantissa=mantissa, exponent=exponent, word=word, value=value)
    assert f.hex == f"0x{word:08X}"
    assert decode1750(word) == value
    assert fvalue1750(x) == value


# MIL-STD-1750A TABLE III, 32-bit floating point examples (word, value exactly).
TABLE_III = [
    (0x7FFFFF7F, (1 - 2.0**-23) * 2.0**127),  # 0.9999998 x 2^127
    (0x4000007F, 0.5 * 2.0**127),
    (0x50000004, 0.625 * 2.0**4),
    (0x40000001, 0.5 * 2.0**1),
    (0x40000000, 0.5 * 2.0**0),
    (0x400000FF, 0.5 * 2.0**-1),
    (0x40000080, 0.5 * 2.0**-128),
    (0x00000000, 0.0),
    (0x80000000, -1.0),
    (0xBFFFFF80, -(0.5 + 2.0**-23) * 2.0**-128),  # -0.5000001 x 2^-128
    (0x9FFFFF04, -(0.75 + 2.0**-23) * 2.0**4),  # -0.7500001 x 2^4
]


@pytest.mark.parametrize("word, value", TABLE_III)
def test_mil_std_1750a_table_iii(word, value):
    assert decode1750(word) == value
    assert encode1750(value).word == word


# --- normalisation of powers of two and range ends -------------------------------------------

def test_powers_of_two_positive_are_half_times_2_to_k_plus_1():
    for exponent in range(-128, 128):
        x = 2.0 ** (exponent - 1)
        f = encode1750(x)
        assert (f.mantissa, f.exponent, f.value) == (0x400000, exponent, x)
        assert f.word == (0x400000 << 8) | (exponent & 0xFF)


def test_powers_of_two_negative_are_minus_one_times_2_to_k():
    for exponent in range(-128, 128):
        x = -(2.0**exponent)
        f = encode1750(x)
        assert (f.mantissa, f.exponent, f.value) == (-0x800000, exponent, x)
        assert f.word == (0x800000 << 8) | (exponent & 0xFF)


def test_powers_of_two_vectorised():
    exponents = np.arange(-128, 128)
    x = np.concatenate([np.exp2(exponents - 1.0), -np.exp2(exponents.astype(float))])
    mantissa, exponent, word = encode1750_array(x)
    assert mantissa.tolist() == [0x400000] * 256 + [-0x800000] * 256
    assert exponent.tolist() == exponents.tolist() * 2
    assert np.array_equal(fvalue1750(x), x)
    assert word.dtype == np.uint32


def test_range_constants():
    assert encode1750(SMALLEST_POSITIVE).hex == "0x40000080"
    assert encode1750(LARGEST_POSITIVE).hex == "0x7FFFFF7F"
    assert encode1750(MOST_NEGATIVE).hex == "0x8000007F"
    assert encode1750(-SMALLEST_NEGATIVE_MAGNITUDE).hex == "0xBFFFFF80"
    assert encode1750(-(2.0**-128)).hex == "0x80000080"
    assert SMALLEST_POSITIVE == TWO_M129
    assert MOST_NEGATIVE == -TWO_127


def test_just_below_2_to_127_truncates_to_largest():
    assert fvalue1750(math.nextafter(TWO_127, 0.0)) == LARGEST_POSITIVE


def test_underflow_flushes_to_zero():
    for x in (math.nextafter(TWO_M129, 0.0), 2.0**-130, 5e-324, -(2.0**-130), -TWO_M129):
        f = encode1750(x)
        assert (f.mantissa, f.exponent, f.word, f.value) == (0, 0, 0, 0.0), x
    values = fvalue1750(np.array([2.0**-140, -TWO_M129, -(2.0**-200)]))
    assert values.tolist() == [0.0, 0.0, 0.0]


def test_just_beyond_minus_2_to_minus_129_truncates_toward_minus_infinity():
    # -(2**-129)(1 + 2**-52) = m * 2**-128 with m just below -0.5: floor gives -(2**22 + 1)
    x = -math.nextafter(TWO_M129, 1.0)
    assert encode1750(x).hex == "0xBFFFFF80"
    assert fvalue1750(x) == -SMALLEST_NEGATIVE_MAGNITUDE


def test_zero_and_negative_zero_encode_to_the_zero_word():
    for x in (0.0, -0.0, 0):
        f = encode1750(x)
        assert (f.word, f.value) == (0, 0.0)
        assert math.copysign(1.0, f.value) == 1.0
    assert math.copysign(1.0, fvalue1750(np.array([-0.0]))[0]) == 1.0


# --- truncation direction and accuracy on random values --------------------------------------

def test_truncation_toward_zero_for_positive_toward_minus_infinity_for_negative():
    x = _random_values(2000, seed=1750)
    v = fvalue1750(x)
    pos, neg = x > 0, x < 0
    assert np.all((v[pos] >= 0) & (v[pos] <= x[pos]))  # |v| <= |x|
    assert np.all(v[neg] <= x[neg])  # |v| >= |x|
    assert fvalue1750(-0.1) < -0.1 < -fvalue1750(0.1)  # same magnitude, opposite directions


def test_relative_error_below_2_to_minus_22():
    x = _random_values(5000, seed=22)
    v = fvalue1750(x)
    kept = v != 0
    assert kept.sum() > 4900  # only the few log-uniform draws below 2**-129 flush
    assert np.all(np.abs(x[kept] - v[kept]) < REL_ERR_BOUND * np.abs(x[kept]))
    assert np.all(np.abs(x[~kept]) <= TWO_M129)


def test_idempotent_and_round_trip_equals_fvalue1750():
    x = _random_values(2000, seed=3)
    v = fvalue1750(x)
    assert np.array_equal(fvalue1750(v), v)
    _, _, words = encode1750_array(x)
    assert [decode1750(int(w)) for w in words] == v.tolist()


def test_matches_the_seed_procedure_transcribed():
    for x in _random_values(300, seed=5):
        value, mantissa, exponent = _seed_fvalue1750(float(x))
        f = encode1750(float(x))
        if f.word == 0:  # underflow: the seed's loop has no exponent limit
            continue
        assert (f.value, f.mantissa, f.exponent) == (value, mantissa * 2**23, exponent)


def test_seed_negative_branch_as_printed_is_not_a_bit_field():
    # y = -0.75 (x = -3 = -0.75 * 2**2): the seed's u = 1 - y = 1.75 gives a first "bit"
    # int(1.75 / 0.25) = 7; u = 1 + y = 0.25 gives bit 1 then zeros, mantissa 0.25 - 1 = -0.75.
    assert int((1 - -0.75) / 0.25) == 7
    assert _seed_fvalue1750(-3.0) == (-3.0, -0.75, 2)


def test_vectorised_agrees_with_scalar_on_10000_values():
    x = _random_values(10_000, seed=10_000)
    mantissa, exponent, word = encode1750_array(x)
    scalar = [encode1750(float(xi)) for xi in x]
    assert mantissa.tolist() == [f.mantissa for f in scalar]
    assert exponent.tolist() == [f.exponent for f in scalar]
    assert word.tolist() == [f.word for f in scalar]
    assert fvalue1750(x).tolist() == [f.value for f in scalar]


def test_fvalue1750_types_and_shapes():
    assert isinstance(fvalue1750(0.1), float)
    assert isinstance(fvalue1750(np.float64(0.1)), float)
    assert isinstance(fvalue1750(np.array(0.1)), float)
    coeff = np.arange(12.0).reshape(3, 4) / 7.0
    out = fvalue1750(coeff)
    assert out.shape == (3, 4) and out.dtype == np.float64
    assert fvalue1750([1, 2, 3]).tolist() == [1.0, 2.0, 3.0]
    mantissa, exponent, word = encode1750_array(coeff)
    assert mantissa.shape == exponent.shape == word.shape == (3, 4)
    zero_d = encode1750_array(np.array(-0.1))
    assert all(isinstance(a, np.ndarray) and a.shape == () for a in zero_d)
    assert [int(a) for a in zero_d] == [-6710887, -3, 0x999999FD]


# --- properties -----------------------------------------------------------------------------

@property_settings
@given(in_range_floats)
def test_property_fvalue_is_the_floor_on_the_1750_grid(x):
    f = encode1750(x)
    assert fvalue1750(f.value) == f.value  # idempotent: representable
    assert decode1750(f.word) == f.value
    if f.word == 0:
        assert abs(x) <= TWO_M129
        return
    ulp = 2.0 ** (f.exponent - 23)
    assert f.value <= x < f.value + ulp
    assert abs(x - f.value) < REL_ERR_BOUND * abs(x)


@property_settings
@given(in_range_floats, in_range_floats)
def test_property_monotone(a, b):
    lo, hi = min(a, b), max(a, b)
    assert fvalue1750(lo) <= fvalue1750(hi)


@property_settings
@given(st.integers(-128, 127), st.booleans(), st.integers(0, 2**22 - 1))
def test_property_normalised_words_round_trip(exponent, negative, low_bits):
    mantissa = (-(2**23) + low_bits) if negative else (2**22 + low_bits)
    word = ((mantissa & 0xFFFFFF) << 8) | (exponent & 0xFF)
    f = encode1750(decode1750(word))
    assert (f.word, f.mantissa, f.exponent) == (word, mantissa, exponent)


@pytest.mark.slow
@property_settings
@given(st.lists(in_range_floats, min_size=1, max_size=50))
def test_property_vectorised_equals_scalar(values):
    x = np.array(values)
    mantissa, exponent, word = encode1750_array(x)
    assert word.tolist() == [encode1750(v).word for v in values]
    assert fvalue1750(x).tolist() == [fvalue1750(v) for v in values]


# --- bad input ------------------------------------------------------------------------------

FIX_RANGE = "rescale the quantity or express it in another unit before sending it to the AOCMS"
FIX_FINITE = "MIL-STD-1750A has no NaN or infinity: check the computation that produced it"
RANGE = "[-2^127, 2^127) (the MIL-STD-1750A 32-bit float range)"


@pytest.mark.parametrize("x, shown", [(math.nan, "nan"), (math.inf, "inf"), (-math.inf, "-inf")])
def test_non_finite_scalar_message(x, shown):
    with _raises_exactly(f"x: expected a finite number, got {shown}; {FIX_FINITE}"):
        encode1750(x)
    with _raises_exactly(f"x: expected a finite number, got {shown}; {FIX_FINITE}"):
        fvalue1750(x)


def test_non_finite_zero_d_array_message():
    with _raises_exactly(f"x: expected a finite number, got nan; {FIX_FINITE}"):
        fvalue1750(np.array(np.nan))
    with _raises_exactly(
            f"x: expected finite values, got nan (1 of 1 elements non-finite); {FIX_FINITE}"):
        encode1750_array(np.array(np.nan))


def test_non_finite_array_message_names_the_index():
    x = np.zeros((2, 3))
    x[1, 2] = np.nan
    x[0, 1] = np.inf
    with _raises_exactly(
            f"x: expected finite values, got inf at index (0, 1) (2 of 6 elements non-finite); "
            f"{FIX_FINITE}"):
        fvalue1750(x)


@pytest.mark.parametrize("x", [TWO_127, -math.nextafter(TWO_127, math.inf), 1e300, -1e300])
def test_out_of_range_scalar_message(x):
    with _raises_exactly(f"x: expected a value in {RANGE}, got {x!r}; {FIX_RANGE}"):
        encode1750(x)


def test_out_of_range_huge_int_message():
    with _raises_exactly(f"x: expected a value in {RANGE}, got 1e+40; {FIX_RANGE}"):
        encode1750(10**40)
    with _raises_exactly(f"x: expected a value in {RANGE}, got {10**400}; {FIX_RANGE}"):
        encode1750(10**400)


def test_out_of_range_array_message_names_the_index():
    with _raises_exactly(
            f"x: expected values in {RANGE}, got {TWO_127!r} at index (2,) "
            f"(1 of 3 elements out of range); {FIX_RANGE}"):
        encode1750_array([1.0, -TWO_127, TWO_127])


def test_non_numeric_messages():
    with _raises_exactly("x: expected a real number, got str '1.0'"):
        encode1750("1.0")
    with _raises_exactly("x: expected a real number, got bool True"):
        encode1750(True)
    with _raises_exactly("x: expected a real number, got list of shape (2,); "
                         "use encode1750_array for arrays"):
        encode1750([1.0, 2.0])
    with _raises_exactly("x: expected an array of real numbers, got dtype complex128 of shape (1,)"):
        fvalue1750(np.array([1 + 2j]))


@pytest.mark.parametrize("word, message", [
    (-1, "word: expected an unsigned 32-bit integer in [0, 0xFFFFFFFF], got -1"),
    (2**32, "word: expected an unsigned 32-bit integer in [0, 0xFFFFFFFF], got 4294967296"),
    (1.5, "word: expected an unsigned 32-bit integer, got float 1.5"),
    ("0x40000001", "word: expected an unsigned 32-bit integer, got str '0x40000001'"),
])
def test_decode_bad_word_message(word, message):
    with _raises_exactly(message):
        decode1750(word)


def test_decode_accepts_numpy_integers():
    assert decode1750(np.uint32(0x40000001)) == 1.0
