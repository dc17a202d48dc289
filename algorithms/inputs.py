"""The input checks the algorithms share: finite arrays of a shape, positive values, directions.

Each check has one behaviour; the wording of its messages is a parameter, because the modules
word the same check for their own subject (and tests assert those messages verbatim).  A message
is a :meth:`str.format` template, filled only when the check fails, with these fields:

``name``      the input's name;
``value``     the value as given (``{value!r}`` for its repr);
``type``      the name of its type;
``expected``  the shape expected, free dimensions shown as ``n``;
``shape``     the shape found;
``values``    the values found, as a list;
``shown``     the values found as a list if there are fewer than 10, else their shape;
``at``        ``" at DATE"`` when the check is given a date, else empty;

plus any keyword field the caller passes (e.g. ``unit``).  A check given no ``not_numbers``
template lets numpy's own error through for values that are not numbers, as its callers always did.
"""
from __future__ import annotations

import math

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError

NOT_FINITE = "{name}: expected finite numbers, found NaN or infinity"
WRONG_SHAPE = "{name}: expected shape {expected}, got {shape}"
NOT_A_DIRECTION = "{name}: expected a non-zero 3-vector, got [0, 0, 0]"
NOT_POSITIVE = "{name}: expected a {sign} finite value, got {value!r}"
_VALUE = object()  # positive_number shows the value it checks unless told another


def at(date) -> str:
    """`` at DATE`` for a message about a value at that date, nothing without a date."""
    return f" at {date}" if date is not None else ""


class _Fields(dict):
    """The fields of a failed check's message, the costly ones computed only if the template uses them."""

    def __init__(self, found: np.ndarray | None, **fields):
        super().__init__(**fields)
        self.found = found

    def __missing__(self, key):
        if self.found is None or key not in ("shape", "values", "shown"):
            raise KeyError(key)
        found = self.found
        return {"shape": lambda: found.shape, "values": found.tolist,
                "shown": lambda: found.tolist() if found.size < 10 else found.shape}[key]()


def _error(template: str, name: str, value, found: np.ndarray | None = None, shape=None, date=None,
           **fields) -> AlgorithmInputError:
    if shape is not None:
        fields["expected"] = tuple("n" if e is None else e for e in shape)
    return AlgorithmInputError(template.format_map(_Fields(found, name=name, value=value, type=type(value).__name__,
                                                           at=at(date), **fields)))


def _matches(found: tuple, shape) -> bool:
    return len(found) == len(shape) and all(e is None or e == f for e, f in zip(shape, found))


def finite(name: str, value, shape=None, *, date=None, not_numbers: str | None = None,
           wrong_shape: str = WRONG_SHAPE, not_finite: str = NOT_FINITE, **fields) -> np.ndarray:
    """``value`` as a float array, checked to be numbers of ``shape`` (None: any; a None in it: a
    free dimension) and finite."""
    if not_numbers is None:
        a = np.asarray(value, dtype=float)
    else:
        try:
            a = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise _error(not_numbers, name, value, shape=shape, date=date, **fields) from None
    if shape is not None and not _matches(a.shape, shape):
        raise _error(wrong_shape, name, value, a, shape, date, **fields)
    if not np.all(np.isfinite(a)):
        raise _error(not_finite, name, value, a, shape, date, **fields)
    return a


def direction(name: str, value, date=None, *, zero: str = NOT_A_DIRECTION, smallest: float | None = None,
              **messages) -> np.ndarray:
    """The unit vector of a finite 3-vector (checked as :func:`finite` with the ``messages``): an
    error ``zero`` for the zero vector, or for a norm below ``smallest`` if given."""
    v = finite(name, value, (3,), date=date, **messages)
    norm = float(np.linalg.norm(v))
    if (norm == 0.0) if smallest is None else (norm < smallest):
        raise _error(zero, name, value, v, date=date)
    return v / norm


def positive_number(name: str, value, *, allow_zero: bool = False, message: str = NOT_POSITIVE,
                    message_for_non_numbers: bool = False, given=_VALUE, **fields) -> float:
    """One finite number > 0 (>= 0 with ``allow_zero``) as a float; ``{sign}`` in the message says
    which ("positive" or "non-negative").

    ``message_for_non_numbers``: a value that is not a number fails with ``message`` too (else
    float()'s own TypeError or ValueError goes through).  ``given``: what the message shows as
    ``{value}`` when the caller checks a number it derived (e.g. a norm) from what it was given."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        if not message_for_non_numbers:
            raise
        v = math.nan
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise _error(message, name, value if given is _VALUE else given,
                     sign="non-negative" if allow_zero else "positive", **fields)
    return v


def finite_positive(name: str, value, *, allow_zero: bool = False, not_finite: str = NOT_FINITE,
                    not_positive: str, **fields) -> np.ndarray:
    """``value`` as a finite float array (:func:`finite`) whose every element is > 0 (>= 0 with
    ``allow_zero``); ``not_positive`` is told the first element that is not as ``{bad}``."""
    a = finite(name, value, not_finite=not_finite, **fields)
    bad = a < 0.0 if allow_zero else a <= 0.0
    if np.any(bad):
        raise _error(not_positive, name, value, a, bad=float(a[bad].flat[0]), **fields)
    return a
