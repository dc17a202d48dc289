"""The value a TC parameter is uplinked with: each float of a TC stack quantised to its encoding.

The same procedure, parameters and TM must give a byte-identical tc_stack.json (and stack hash)
on every machine, but float64 results differ in their last bits from one CPU to another: numpy
runs other SIMD kernels for sin, cos, exp, arctan2... on AVX-512 machines, OpenBLAS picks its
matrix kernels per CPU (with or without FMA, other accumulation orders), and so do the LAPACK
solvers and the LP code above them. What the spacecraft receives is a 32-bit word whose 24-bit
mantissa is ~2^29 times coarser than that noise, so the stack records the word and values that
are functions of the word alone (:func:`uplinked`):

- ``raw`` / ``hex``: the word; ``value_sent``: the value it decodes to;
- ``value``: the shortest decimal that the encoding turns into that same word: the engineering
  value to the precision the TC carries (9.56 stays 9.56, a computed 0.9347037484885129 becomes
  0.9347038). Encoding ``value`` again gives the word again, which fcp export-stack checks.

Quantising absorbs the noise unless a value lies within the noise of a rounding boundary of the
encoding (about 1 in 2^20 for the noisiest results, an inertia matrix from 10^4 TM samples), except
for values that sit on a boundary by construction. Two rules take care of those:

1. Zero in an array (:data:`ZERO_BELOW`): an element of an array parameter whose magnitude is at
   most 2^-40 of the array's largest is 0. An array parameter has one unit in the TC database: its
   elements are one quantity (an activation table, the coefficients of a polynomial), and an
   element 2^-40 of the largest is 2^-16 of that element's last encoded bit: the spacecraft cannot
   tell it from 0. Such elements are zeros by construction computed as float64 noise (a degenerate
   LP variable at 5e-16 beside ratios of 1, the odd Chebyshev coefficients of a profile symmetric
   over its segment at 1e-17 beside 0.47), which a float encoding would otherwise carry in full
   (1e-17 and 4e-17 are different words). In the shipped procedures the smallest non-zero element
   of every array parameter is above 1e-8 of its largest, and that noise below 1e-15.
2. MIL-STD-1750A truncation (:data:`SNAP_1750A`): the encoding truncates toward minus infinity, so
   each representable value is a boundary: 1.0 computed as 0.9999999999999991 would be sent as
   0.99999988, a whole last bit away. Before truncating, a value is raised by 2^-39 of its
   magnitude (1/65536 to 1/131072 of a last bit): a value that close below a representable value
   is sent as that value; every other value truncates as RO-MMT-TN-2180 §5.2.4.9 says. IEEE single
   precision rounds to nearest: its boundaries are half-way between representable values, where
   no value of the procedures sits by construction, so it needs no such rule.

Scalars get rule 2 only (alone, a scalar has no scale to call a value noise against: a zero by
construction is made exact where it is computed). Integers, enumerations, booleans and 64-bit
floats are left as they are: exact already, or (``ieee754_64``, a date to the microsecond) no
coarser than the float64 itself.
"""
from __future__ import annotations

import numpy as np

from fcp.algorithms.mil1750a import LARGEST_POSITIVE, MOST_NEGATIVE, encode1750_array
from fcp.language.tc_encoding import encode

ZERO_BELOW = 2.0 ** -40  # rule 1, relative to the largest magnitude of the array
SNAP_1750A = 2.0 ** -39  # rule 2, relative to the value's own magnitude
QUANTISED = ("mil1750a32", "ieee754_32")


def uplinked(parameter: dict) -> dict:
    """One parameter of a stack entry, as the TC step builds it (``value``, ``encoding``,
    ``raw``, ``hex``, ``value_sent``, ``shape`` for an array), with those fields computed from
    the value quantised to its encoding (module docstring); other parameters are returned as
    they are. The value has been range-checked and encoded once already, so this cannot fail."""
    encoding, value = parameter.get("encoding"), parameter.get("value")
    if encoding not in QUANTISED:
        return parameter
    if "shape" in parameter:
        array = np.asarray(value)
        if array.dtype.kind != "f":  # an integer parameter: exact
            return parameter
        return {**parameter, **_array_fields(array, encoding)}
    if not isinstance(value, float):  # an integer parameter: exact
        return parameter
    return {**parameter, **_scalar_fields(value, encoding)}


def quantised(value, encoding: str):
    """The ``value`` a stack records for the engineering value ``value`` (a float or an array of
    floats) of a parameter with this encoding: what :func:`uplinked` writes, for a test or a
    tool that recomputes a stack value from the algorithm that gave it."""
    if encoding not in QUANTISED:
        return value
    if np.ndim(value):
        return _array_fields(np.asarray(value, dtype=np.float64), encoding)["value"]
    return _scalar_fields(float(value), encoding)["value"]


def _scalar_fields(value: float, encoding: str) -> dict:
    flat = np.array([value])
    word = _words(flat, encoding)
    # raw, hex (and a 1750A word's mantissa and exponent) as tc_encoding gives them for the word
    fields = {k: v for k, v in encode(float(_raised(flat, encoding)[0]), encoding).items() if k not in ("encoding", "value")}
    return {**fields, "value": float(_shortest(word, encoding)[0]), "value_sent": float(_decoded(word, encoding)[0])}


def _array_fields(array: np.ndarray, encoding: str) -> dict:
    words = _words(_zero_small(array.astype(np.float64).ravel()), encoding)
    shape = array.shape
    nest = (lambda xs: np.asarray(xs, dtype=object).reshape(shape).tolist()) if len(shape) > 1 else list
    raw = [int(w) for w in words]
    return {"value": _shortest(words, encoding).reshape(shape), "raw": nest(raw), "hex": nest([f"0x{w:08X}" for w in raw]),
            "value_sent": nest(_decoded(words, encoding).tolist())}


def _zero_small(flat: np.ndarray) -> np.ndarray:
    """Rule 1: elements at most ZERO_BELOW of the largest magnitude are 0."""
    scale = float(np.max(np.abs(flat))) if flat.size > 1 else 0.0
    if scale == 0.0:
        return flat
    return np.where(np.abs(flat) <= scale * ZERO_BELOW, 0.0, flat)


def _raised(flat: np.ndarray, encoding: str) -> np.ndarray:
    """The values whose plain encoding is the word uplinked: for MIL-STD-1750A the values raised by
    rule 2 (where that stays in range), for IEEE single the values themselves."""
    if encoding != "mil1750a32":
        return flat
    raised = flat + np.abs(flat) * SNAP_1750A
    return np.where(raised <= LARGEST_POSITIVE, raised, flat)


def _words(flat: np.ndarray, encoding: str) -> np.ndarray:
    return _plain_words(_raised(flat, encoding), encoding)


def _plain_words(values: np.ndarray, encoding: str) -> np.ndarray:
    """The words of ``values`` as the encoding gives them (no rule applied), as int64; -1 for a
    value the encoding cannot carry. What fcp export-stack recomputes from a stack's values."""
    if encoding == "mil1750a32":
        fits = (values >= MOST_NEGATIVE) & (values <= LARGEST_POSITIVE)
        return np.where(fits, encode1750_array(np.where(fits, values, 0.0))[2].astype(np.int64), -1)
    # IEEE round to nearest even: numpy's float64 -> float32 conversion, as struct.pack(">f") does
    with np.errstate(over="ignore"):
        singles = values.astype(np.float32)
    return np.where(np.isfinite(singles), singles.view(np.uint32).astype(np.int64), -1)


def _decoded(words: np.ndarray, encoding: str) -> np.ndarray:
    """The values of ``words`` (exact in float64)."""
    if encoding == "mil1750a32":
        mantissa, exponent = words >> 8, words & 0xFF
        mantissa = mantissa - ((mantissa & 0x800000) << 1)
        exponent = exponent - ((exponent & 0x80) << 1)
        return np.ldexp(mantissa.astype(np.float64), (exponent - 23).astype(np.int32))
    return words.astype(np.uint32).view(np.float32).astype(np.float64)


MAX_DIGITS = 17  # a float64 printed with 17 significant digits reads back as itself


def _shortest(words: np.ndarray, encoding: str) -> np.ndarray:
    """For each word, the shortest decimal whose plain encoding is that word.

    Candidates are the centre of the word's interval rounded to n significant digits: the interval
    is [value, value + last bit) for MIL-STD-1750A (truncation), centred on the value for IEEE
    single. Rounded to more digits the candidate gets no farther from the centre, so the fewest
    digits that work are found by bisection over 1..17 (17 always works: the centre itself).
    Python's decimal formatting and parsing are correctly rounded, hence the same everywhere."""
    sent = _decoded(words, encoding)
    centre = sent.copy()
    if encoding == "mil1750a32":
        exponent = (words & 0xFF) - ((words & 0x80) << 1)
        centre = sent + np.ldexp(0.5, (exponent - 23).astype(np.int32))
    centre = np.where(sent == 0.0, 0.0, centre)
    low = np.ones(words.shape, dtype=np.int64)
    high = np.full(words.shape, MAX_DIGITS, dtype=np.int64)
    while np.any(low < high):
        open_ = np.flatnonzero(low < high)
        middle = (low[open_] + high[open_]) // 2
        fits = _plain_words(_rounded(centre[open_], middle), encoding) == words[open_]
        high[open_] = np.where(fits, middle, high[open_])
        low[open_] = np.where(fits, low[open_], middle + 1)
    return _rounded(centre, low)


def _rounded(values: np.ndarray, digits: np.ndarray) -> np.ndarray:
    return np.array([float(f"{v:.{d - 1}e}") for v, d in zip(values.tolist(), digits.tolist())], dtype=np.float64)
