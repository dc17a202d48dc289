"""Canonical JSON: the byte-exact form of tc_stack.json and report.json.

Same inputs give the same bytes: keys sorted, no timestamps, floats written with Python's
shortest round-trip repr, numpy values converted, NaN/inf refused (JSON has none).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from typing import Any

import numpy as np

from .timebase import TimePoint


def plain(value: Any) -> Any:
    """``value`` as JSON-ready Python data."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            return None if math.isnan(number) else ("inf" if number > 0 else "-inf")
        return number
    if isinstance(value, TimePoint):
        return value.to_json()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value) if f.repr}
    if value is None or isinstance(value, (int, str)):
        return value
    return str(value)


def dumps(value: Any) -> str:
    return json.dumps(plain(value), sort_keys=True, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def sha256(value: Any) -> str:
    compact = json.dumps(plain(value), sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return hashlib.sha256(compact.encode("utf-8")).hexdigest()
