"""The typing rules shared by the validator and the step kinds: the static type of a literal,
shape compatibility, the static type of an algorithm's port, and the hints of the messages (unit
conversions, 'did you mean')."""
from __future__ import annotations

import difflib
from typing import Any

import numpy as np

from fcp.language.expressions import ANY, BOOL, STRING, SType, number, shape_text
from fcp.language.registry import Port
from fcp.language.units import DEG, DIMENSIONLESS, RAD, SECOND, Unit


def suggest(word: str, choices) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def literal_stype(value: Any, unit: Unit | None) -> SType:
    """Static type of a literal (number, bool, list) written in YAML."""
    if isinstance(value, bool):
        return BOOL
    if isinstance(value, str):
        return STRING
    try:
        shape = np.shape(np.array(value, dtype=float))
    except (ValueError, TypeError):
        return ANY
    if unit is None:
        return SType("number", DIMENSIONLESS, shape, literal=True)
    return SType("number", unit, shape)


def quoted(value: Any, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


def shape_compatible(found: tuple | None, expected: tuple) -> bool:
    if found is None:
        return True
    if len(found) != len(expected):
        return False
    return all(e is None or f is None or e == f for f, e in zip(found, expected))


def shape_phrase(shape) -> str:
    """'a scalar' or 'shape (3,)', to read well after 'expected' and 'found'."""
    return "a scalar" if shape == () else f"shape {shape_text(shape)}"


def conversion_hint(found: Unit, expected: Unit, noun: str = "the value") -> str:
    """How to fix ``noun`` in ``found`` where ``expected`` is needed ('' if the dimensions differ).

    deg <-> rad is converted in the expression (``rad(x)``, ``deg(x)``); any other unit of the right
    dimension (mN.m.s for N.m.s, min for s) is best stated in the expected unit.
    """
    if found.same_as(DEG) and expected.same_as(RAD):
        return f" (convert {noun} explicitly with rad(...))"
    if found.same_as(RAD) and expected.same_as(DEG):
        return f" (convert {noun} explicitly with deg(...))"
    factor = found.factor_to(expected)
    if factor is None:
        return ""
    return f" (1 {found} = {factor:g} {expected}: state {noun} in {expected})"


def port_stype(port: Port) -> SType:
    """The static type of what an algorithm's port gives (its outputs are steps.<id>.<name>)."""
    if port.kind == "time":
        return SType("time", SECOND, ())
    if port.kind == "bool":
        return BOOL
    if port.kind == "string":
        return STRING
    if port.kind == "any":
        return ANY
    return number(port.unit_obj, port.shape)
