"""Canonical JSON: the byte-exact form of tc_stack.json and report.json, and the stack hash.

Same inputs give the same bytes: keys sorted, no timestamps, floats written with Python's
shortest round-trip repr, numpy values converted. NaN and infinity are refused
(:class:`NonFiniteNumber`, naming where the value sits): JSON has none, and a stack must never
carry one (the runner turns such a value into a failed check before it gets here). The report may
say that a check's value was NaN: :func:`plain` with ``nonfinite="text"`` writes the strings
``"NaN"``, ``"Infinity"``, ``"-Infinity"`` (the spellings of JavaScript and JSON5).

The stack hash (:func:`sha256`) is the SHA-256 of the RFC 8785 JSON Canonicalization Scheme
(JCS) form, so that any uplink tool can recompute it with any JCS implementation (README, "The
stack hash"): ``sha256(rfc8785.dumps(body))``.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from typing import Any, Literal

import numpy as np
import rfc8785

from fcp.language.checks import nonfinite_word
from fcp.language.timebase import TimePoint

NONFINITE_TEXT = {"nan": "NaN", "inf": "Infinity", "-inf": "-Infinity"}


class NotCanonical(ValueError):
    """A value that canonical JSON cannot carry exactly; ``str()`` names where it sits."""


class NonFiniteNumber(NotCanonical):
    """A NaN or infinity where canonical JSON needs a number; ``path`` says where (``a.b[2]``)."""

    def __init__(self, path: str, number: float):
        self.path = path or "(top level)"
        self.number = number
        super().__init__(f"{self.path}: value is {nonfinite_word(number)}, which JSON cannot carry")


def plain(value: Any, nonfinite: Literal["refuse", "text"] = "refuse", _path: str = "") -> Any:
    """``value`` as JSON-ready Python data.

    ``nonfinite="refuse"`` (the default) raises :class:`NonFiniteNumber` on NaN or infinity;
    ``"text"`` writes them as ``"NaN"``, ``"Infinity"``, ``"-Infinity"`` (report.json only).
    """
    if isinstance(value, dict):
        return {str(k): plain(v, nonfinite, f"{_path}.{k}" if _path else str(k)) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v, nonfinite, f"{_path}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.ndarray):
        return plain(value.tolist(), nonfinite, _path)
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            if nonfinite == "text":
                return NONFINITE_TEXT["nan" if math.isnan(number) else ("inf" if number > 0 else "-inf")]
            raise NonFiniteNumber(_path, number)
        return number
    if isinstance(value, TimePoint):
        return value.to_json()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name), nonfinite, f"{_path}.{f.name}" if _path else f.name)
                for f in dataclasses.fields(value) if f.repr}
    if value is None or isinstance(value, (int, str)):
        return value
    return str(value)


def dumps(value: Any) -> str:
    """The file form: canonical data, keys sorted, indented for people, UTF-8."""
    return json.dumps(plain(value), sort_keys=True, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


JCS_INTEGER_LIMIT = 2**53 - 1  # RFC 8785 numbers are IEEE doubles: larger integers are not all exact


def _exact_integers(value: Any, path: str = "") -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _exact_integers(v, f"{path}.{k}" if path else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _exact_integers(v, f"{path}[{i}]")
    elif isinstance(value, int) and not isinstance(value, bool) and abs(value) > JCS_INTEGER_LIMIT:
        raise NotCanonical(f"{path or '(top level)'}: integer {value} is beyond 2^53 - 1, which RFC 8785 "
                           "(IEEE double numbers) cannot carry exactly")


def jcs(value: Any) -> bytes:
    """RFC 8785 (JSON Canonicalization Scheme) bytes of ``value``: the hashed form."""
    data = plain(value)
    _exact_integers(data)
    return rfc8785.dumps(data)


def sha256(value: Any) -> str:
    """SHA-256 (hex) of the RFC 8785 form of ``value``."""
    return hashlib.sha256(jcs(value)).hexdigest()
