"""MIL-STD-1750A 32-bit floating point, the float format of the Rosetta AOCMS processor module.

RO-MMT-TN-2180 §5.2.4.9 "Procedure fvalue1750" truncates every float sent to the AOCMS (Chebyshev
coefficients of §5.2.4.7, quaternions, gains...) to this format; the TC stack carries both the
engineering value and the encoded word.

Format
------
A 32-bit word is ``mantissa (24 bits) << 8 | exponent (8 bits)``:

- mantissa ``M``: 24-bit two's complement *fraction*, sign bit + 23 bits, ``m = M / 2**23`` in
  ``[-1, 1)``;
- exponent ``E``: 8-bit two's complement integer in ``[-128, 127]``;
- value ``m * 2**E``, i.e. ``M * 2**(E - 23)``.

Normalised numbers have ``m`` in ``[0.5, 1)`` (positive) or ``[-1, -0.5)`` (negative): the sign
bit differs from the next bit.  ``-0.5 * 2**E`` is therefore written ``-1 * 2**(E - 1)``.  Zero is
the all-zero word (there is no negative zero, NaN or infinity).

Representable values: positive ``[2**-129, (1 - 2**-23) * 2**127]``, negative
``[-2**127, -(0.5 + 2**-23) * 2**-128]`` and ``0``.

Truncation (as the seed does it)
--------------------------------
The mantissa is truncated toward minus infinity on its 2**-23 grid, i.e.
``M = floor(m * 2**23)``: toward zero for positive values (``0 <= v1750 <= x``) and away from zero,
toward minus infinity, for negative values (``v1750 <= x < 0``).  Equivalently, for every ``x``
in range, ``fvalue1750(x)`` is the largest representable value not above ``x`` (floor on the
1750 grid), except for underflow.  Relative error ``|x - v1750| / |x| < 2**-22``.

Range
-----
- Inputs whose normalised exponent would be below -128 flush to ``0``: ``|x| < 2**-129``, and
  also ``x = -2**-129`` whose normalised form ``-1 * 2**-129`` needs exponent -129.  (Flushing a
  tiny negative value to zero rounds it *up*; that is the underflow rule, not the truncation rule.)
- Inputs that need exponent 128 raise :class:`AlgorithmInputError`: ``x >= 2**127`` or
  ``x < -2**127``.  Positive values just under ``2**127`` truncate to the largest representable
  ``(1 - 2**-23) * 2**127``; ``-2**127`` itself is representable (``M = -2**23, E = 127``).
- NaN and infinities raise :class:`AlgorithmInputError`.

Inputs are converted to float64 first (integers beyond 2**53 are rounded by that conversion).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError

__all__ = [
    "EXPONENT_MAX",
    "EXPONENT_MIN",
    "MANTISSA_FRACTION_BITS",
    "LARGEST_POSITIVE",
    "MOST_NEGATIVE",
    "SMALLEST_POSITIVE",
    "SMALLEST_NEGATIVE_MAGNITUDE",
    "Float1750",
    "encode1750",
    "encode1750_array",
    "decode1750",
    "fvalue1750",
]

#: number of fraction bits after the sign bit in the 24-bit mantissa
MANTISSA_FRACTION_BITS = 23
EXPONENT_MIN = -128
EXPONENT_MAX = 127
#: 0.5 * 2**-128, the smallest positive representable value
SMALLEST_POSITIVE = math.ldexp(0.5, EXPONENT_MIN)
#: (1 - 2**-23) * 2**127, the largest representable value
LARGEST_POSITIVE = math.ldexp(1.0 - 2.0**-MANTISSA_FRACTION_BITS, EXPONENT_MAX)
#: -1 * 2**127, the most negative representable value
MOST_NEGATIVE = -math.ldexp(1.0, EXPONENT_MAX)
#: (0.5 + 2**-23) * 2**-128, the smallest magnitude of a normalised negative value
SMALLEST_NEGATIVE_MAGNITUDE = math.ldexp(0.5 + 2.0**-MANTISSA_FRACTION_BITS, EXPONENT_MIN)

_MANTISSA_SCALE = 1 << MANTISSA_FRACTION_BITS  # 2**23
_RANGE_TEXT = "[-2^127, 2^127) (the MIL-STD-1750A 32-bit float range)"
_RANGE_FIX = "rescale the quantity or express it in another unit before sending it to the AOCMS"
_FINITE_FIX = "MIL-STD-1750A has no NaN or infinity: check the computation that produced it"


@dataclass(frozen=True)
class Float1750:
    """One MIL-STD-1750A 32-bit float.

    Attributes
    ----------
    mantissa : int
        Signed 24-bit two's complement mantissa ``M`` in ``[-2**23, 2**23)``; the fraction is
        ``M / 2**23``.
    exponent : int
        Signed 8-bit exponent ``E`` in ``[-128, 127]``.
    word : int
        Unsigned 32-bit word ``(M & 0xFFFFFF) << 8 | (E & 0xFF)``.
    value : float
        The represented value ``M * 2**(E - 23)``, exact in float64.
    """

    mantissa: int
    exponent: int
    word: int
    value: float

    @property
    def hex(self) -> str:
        """The word as ``"0x%08X"``, e.g. ``"0x40000001"`` for 1.0."""
        return f"0x{self.word:08X}"


def _pack(mantissa: int, exponent: int) -> int:
    return ((mantissa & 0xFFFFFF) << 8) | (exponent & 0xFF)


def _scalar_float(x: object) -> float:
    """``x`` as a float, or AlgorithmInputError saying what was expected."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
        if isinstance(x, np.ndarray) or isinstance(x, (list, tuple)):
            raise AlgorithmInputError(
                f"x: expected a real number, got {type(x).__name__} of shape {np.shape(x)}; "
                "use encode1750_array for arrays")
        raise AlgorithmInputError(
            f"x: expected a real number, got {type(x).__name__} {x!r}")
    try:
        value = float(x)
    except OverflowError:
        raise AlgorithmInputError(
            f"x: expected a value in {_RANGE_TEXT}, got {x}; {_RANGE_FIX}") from None
    if not math.isfinite(value):
        raise AlgorithmInputError(f"x: expected a finite number, got {value}; {_FINITE_FIX}")
    return value


def _normalise_scalar(value: float) -> tuple[int, int]:
    """Mantissa ``M`` and exponent ``E`` of the truncated value (``(0, 0)`` for zero/underflow).

    The seed's Step 1 finds the exponent from ``log(value) / log(2)``; two corrections, and we use
    the exact ``frexp`` instead of a logarithm (which rounds near powers of two):

    - the logarithm must be of ``abs(value)``: the seed calls ``log(value)`` on negative values;
    - its "temp = log2 exactly" case: a positive exact power of two ``2**k`` is ``0.5 * 2**(k+1)``
      and a negative one ``-2**k`` is ``-1 * 2**k``.  The seed only adds 1 for positive values,
      which is right for ``k <= 0``, but for ``k > 0`` its ``int(...) + 1`` branch gives a negative
      ``-2**k`` the exponent ``k + 1`` and mantissa ``-0.5``: the right value but unnormalised (its
      bit loop then produces a "bit" equal to 2).  ``frexp`` returns ``m = -0.5`` exactly for
      ``-2**k``; we rewrite it ``(-1, e - 1)``.

    Step 2's negative branch ``u = 1 - y`` is a sign slip: with ``y`` in ``[-1, -0.5)`` it gives
    ``u`` in ``(1.5, 2]``, which no sum of the 22 bits 2**-2..2**-23 can reach.  A normalised
    negative two's complement mantissa is ``-1 + sum(b_k * 2**-k, k = 2..23)`` (sign bit 1, the
    2**-1 bit 0), so the bits are those of ``u = 1 + y`` in ``[0, 0.5)``; the seed's loop takes
    them with ``int(u / Coef(i))``, i.e. ``floor``, and ends with ``Mantissa = bits - 1``.  Hence
    ``Mantissa = floor((1 + y) * 2**23) / 2**23 - 1 = floor(y * 2**23) / 2**23``: truncation toward
    minus infinity (away from zero) for negatives.  The positive branch ``u = y - 0.5`` gives
    ``floor(y * 2**23) / 2**23`` too, toward zero there.  One formula covers both:
    ``M = floor(m * 2**23)``.
    """
    if value == 0.0:
        return 0, 0
    m, e = math.frexp(value)  # value = m * 2**e, |m| in [0.5, 1), exact
    if m == -0.5:
        m, e = -1.0, e - 1
    if e > EXPONENT_MAX:
        raise AlgorithmInputError(f"x: expected a value in {_RANGE_TEXT}, got {value!r}; {_RANGE_FIX}")
    if e < EXPONENT_MIN:
        return 0, 0  # underflow: flush to zero
    # m * 2**23 is exact (a power-of-two scaling); floor keeps M normalised: for m in [0.5, 1)
    # M in [2**22, 2**23), for m in [-1, -0.5) M in [-2**23, -2**22).
    return math.floor(math.ldexp(m, MANTISSA_FRACTION_BITS)), e


def encode1750(x: float) -> Float1750:
    """Encode a real number as a MIL-STD-1750A 32-bit float, truncating as RO-MMT-TN-2180 §5.2.4.9.

    Parameters
    ----------
    x : float
        Value to encode, any unit (the format is unit-less); within ``[-2**127, 2**127)``.

    Returns
    -------
    Float1750
        Normalised mantissa and exponent, the 32-bit word and the represented value.
        Truncation: toward zero for positive ``x`` (``value <= x``), toward minus infinity for
        negative ``x`` (``value <= x``, so ``|value| >= |x|``), i.e. ``M = floor(m * 2**23)``.
        ``|x| < 2**-129`` (and ``x = -2**-129``) flush to the zero word; ``-0.0`` encodes as 0.

    Raises
    ------
    AlgorithmInputError
        For NaN, infinities, non-real input, or ``x`` outside ``[-2**127, 2**127)``.

    Examples
    --------
    >>> encode1750(1.0).hex  # 0.5 * 2**1: M = 0x400000, E = 1
    '0x40000001'
    >>> encode1750(-1.0).hex  # -1 * 2**0: M = -2**23 = 0x800000, E = 0
    '0x80000000'
    """
    value = _scalar_float(x)
    mantissa, exponent = _normalise_scalar(value)
    return Float1750(
        mantissa=mantissa,
        exponent=exponent,
        word=_pack(mantissa, exponent),
        value=math.ldexp(float(mantissa), exponent - MANTISSA_FRACTION_BITS),
    )


def decode1750(word: int) -> float:
    """Value of a MIL-STD-1750A 32-bit word: ``M * 2**(E - 23)``, M and E sign-extended.

    Parameters
    ----------
    word : int
        Unsigned 32-bit word, ``mantissa (24 bits) << 8 | exponent (8 bits)``.  Unnormalised words
        decode to their literal value.

    Returns
    -------
    float
        The value, exact in float64.  ``decode1750(encode1750(x).word) == fvalue1750(x)``.

    Raises
    ------
    AlgorithmInputError
        If ``word`` is not an integer in ``[0, 0xFFFFFFFF]``.
    """
    if isinstance(word, (bool, np.bool_)) or not isinstance(word, numbers.Integral):
        raise AlgorithmInputError(
            f"word: expected an unsigned 32-bit integer, got {type(word).__name__} {word!r}")
    word = int(word)
    if not 0 <= word <= 0xFFFFFFFF:
        raise AlgorithmInputError(
            f"word: expected an unsigned 32-bit integer in [0, 0xFFFFFFFF], got {word}")
    mantissa = word >> 8
    if mantissa & 0x800000:
        mantissa -= 1 << 24
    exponent = word & 0xFF
    if exponent & 0x80:
        exponent -= 1 << 8
    return math.ldexp(float(mantissa), exponent - MANTISSA_FRACTION_BITS)


def _first_index(mask: np.ndarray) -> tuple[int, ...]:
    return tuple(int(i) for i in np.argwhere(mask)[0])


def _at(index: tuple[int, ...]) -> str:
    return f" at index {index}" if index else ""


def _as_float_array(x: object) -> np.ndarray:
    """``x`` as a float64 array, checked finite and within range (message names the index)."""
    arr = np.asarray(x)
    if arr.dtype == np.bool_ or not (np.issubdtype(arr.dtype, np.integer)
                                     or np.issubdtype(arr.dtype, np.floating)):
        raise AlgorithmInputError(
            f"x: expected an array of real numbers, got dtype {arr.dtype} of shape {arr.shape}")
    arr = arr.astype(np.float64, copy=False)  # every numpy integer dtype fits in float64's range
    bad = ~np.isfinite(arr)
    if bad.any():
        first = _first_index(bad)
        raise AlgorithmInputError(
            f"x: expected finite values, got {arr[first]}{_at(first)} "
            f"({int(bad.sum())} of {arr.size} elements non-finite); {_FINITE_FIX}")
    return arr


def _normalise_array(arr: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised :func:`_normalise_scalar` (same derivation): int64 mantissas and exponents."""
    m, e = np.frexp(arr)
    e = e.astype(np.int64)
    neg_half = m == -0.5  # -2**k is -1 * 2**k, not the unnormalised -0.5 * 2**(k+1)
    m = np.where(neg_half, -1.0, m)
    e = np.where(neg_half, e - 1, e)
    over = e > EXPONENT_MAX
    if over.any():
        first = _first_index(over)
        raise AlgorithmInputError(
            f"x: expected values in {_RANGE_TEXT}, got {float(arr[first])!r}{_at(first)} "
            f"({int(over.sum())} of {arr.size} elements out of range); {_RANGE_FIX}")
    mantissa = np.floor(np.ldexp(m, MANTISSA_FRACTION_BITS)).astype(np.int64)
    flush = (arr == 0.0) | (e < EXPONENT_MIN)  # zero and underflow -> the zero word
    # np.where (not item assignment) so that 0-d inputs give 0-d arrays, not numpy scalars
    return np.asarray(np.where(flush, 0, mantissa)), np.asarray(np.where(flush, 0, e))


def encode1750_array(x: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised :func:`encode1750`: elementwise, same truncation and range rules.

    Parameters
    ----------
    x : array_like of real numbers, any shape

    Returns
    -------
    mantissa : ndarray of int64, shape of ``x``
        Signed 24-bit mantissas ``M`` in ``[-2**23, 2**23)``.
    exponent : ndarray of int64, shape of ``x``
        Exponents ``E`` in ``[-128, 127]``.
    word : ndarray of uint32, shape of ``x``
        ``(M & 0xFFFFFF) << 8 | (E & 0xFF)``.

    Raises
    ------
    AlgorithmInputError
        For NaN/inf or out-of-range elements (the message gives the first offending index).
    """
    arr = _as_float_array(x)
    mantissa, exponent = _normalise_array(arr)
    word = np.asarray(((mantissa & 0xFFFFFF) << 8) | (exponent & 0xFF)).astype(np.uint32)
    return mantissa, exponent, word


def fvalue1750(x: object) -> float | np.ndarray:
    """RO-MMT-TN-2180 §5.2.4.9 ``fvalue1750``: the value of ``x`` after truncation to MIL-STD-1750A.

    Parameters
    ----------
    x : float or array_like of real numbers
        Scalar, or array of any shape (vectorised, e.g. thousands of Chebyshev coefficients,
        §5.2.4.7).  Any unit.

    Returns
    -------
    float or ndarray of float64, shape of ``x``
        ``floor(m * 2**23) * 2**(E - 23)`` for ``x = m * 2**E`` normalised: truncation toward
        zero for positive values and toward minus infinity for negative ones, so
        ``fvalue1750(x) <= x`` always (except underflow), relative error ``< 2**-22``, and
        ``fvalue1750(fvalue1750(x)) == fvalue1750(x)``.  Zero stays zero; ``|x| < 2**-129`` (and
        ``x = -2**-129``) flush to 0.  Equals ``decode1750(encode1750(x).word)``.

    Raises
    ------
    AlgorithmInputError
        For NaN, infinities or values outside ``[-2**127, 2**127)``.
    """
    if np.ndim(x) == 0:
        return encode1750(x.item() if isinstance(x, np.ndarray) else x).value
    arr = _as_float_array(x)
    mantissa, exponent = _normalise_array(arr)
    return np.ldexp(mantissa.astype(np.float64), (exponent - MANTISSA_FRACTION_BITS).astype(np.int32))
