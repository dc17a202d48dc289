"""Operator parameters: typed values from --param name=value, --params file.yaml and defaults."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
import yaml

from fcp.errors import ParameterError, Problem
from fcp.language.timebase import OBT, UTC, TimeBaseError, TimePoint, parse_utc


class ParameterValueError(ValueError):
    """A value that does not fit its parameter's declaration (message only)."""


_EXAMPLES = {
    "number": "1.5", "integer": "3", "boolean": "true", "vector3": "0,0,1", "quaternion": "1,0,0,0",
    "matrix": "[[1,0],[0,1]]", "obt": "1200.0", "utc": "2004-03-02T07:17:44Z", "string": "text",
}


def _numbers(value: Any) -> np.ndarray:
    if isinstance(value, str):
        text = value.strip()
        if not text.startswith("["):
            text = "[" + text + "]"
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            raise ParameterValueError(f"'{value}' is not a list of numbers") from None
    try:
        array = np.array(value, dtype=float)
    except (ValueError, TypeError):
        raise ParameterValueError(f"{value!r} is not a list of numbers") from None
    if not np.all(np.isfinite(array)):
        raise ParameterValueError(f"{value!r} contains NaN or infinity")
    return array


def coerce_parameter(param, value: Any) -> Any:
    """The typed value of ``value`` (a CLI string or a YAML value) for parameter ``param``."""
    spec = param.spec
    kind = param.type
    if kind in ("number", "integer"):
        if isinstance(value, bool):
            raise ParameterValueError(f"expected a {kind}, found a boolean")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ParameterValueError(f"expected a {kind} in {param.unit}, found {value!r} (e.g. {_EXAMPLES[kind]})") from None
        if not math.isfinite(number):
            raise ParameterValueError(f"expected a finite {kind}, found {value!r}")
        if kind == "integer":
            if number != int(number):
                raise ParameterValueError(f"expected an integer, found {value!r}")
            number = int(number)
        if "minimum" in spec and number < spec["minimum"]:
            raise ParameterValueError(f"{number:g} is below the minimum {spec['minimum']:g} {param.unit}")
        if "maximum" in spec and number > spec["maximum"]:
            raise ParameterValueError(f"{number:g} is above the maximum {spec['maximum']:g} {param.unit}")
        return number
    if kind == "boolean":
        if isinstance(value, bool):
            return value
        text = str(value).strip().lower()
        if text in ("true", "yes", "1", "on"):
            return True
        if text in ("false", "no", "0", "off"):
            return False
        raise ParameterValueError(f"expected true or false, found {value!r}")
    if kind == "enum":
        values = spec.get("values", [])
        if str(value) not in values:
            raise ParameterValueError(f"expected one of {', '.join(values)}, found {value!r}")
        return str(value)
    if kind in ("vector3", "quaternion", "matrix"):
        array = _numbers(value)
        expected = {"vector3": (3,), "quaternion": (4,)}.get(kind, tuple(spec.get("shape", ())))
        if array.shape != expected:
            raise ParameterValueError(f"expected shape {expected}, found {array.shape} (e.g. {_EXAMPLES[kind]})")
        if kind == "quaternion":
            norm = float(np.linalg.norm(array))
            if abs(norm - 1.0) > 1e-6:
                raise ParameterValueError(f"a quaternion must be unit norm, found norm {norm:.9f} (scalar first [q0, q1, q2, q3])")
        for bound, test in (("minimum", np.less), ("maximum", np.greater)):
            if bound in spec and np.any(test(array, spec[bound])):
                raise ParameterValueError(f"an element is beyond the {bound} {spec[bound]:g}")
        array.setflags(write=False)
        return array
    if kind == "obt":
        try:
            seconds = float(value) if not isinstance(value, bool) else math.nan
        except (TypeError, ValueError):
            raise ParameterValueError(f"expected an on-board time in seconds, found {value!r}") from None
        if not math.isfinite(seconds):  # float() reads 'nan' and 'inf': neither is a date
            raise ParameterValueError(f"expected a finite on-board time in seconds (e.g. {_EXAMPLES['obt']}), found {value!r}")
        return TimePoint(seconds, OBT)
    if kind == "utc":
        try:
            return TimePoint(parse_utc(str(value)), UTC)
        except TimeBaseError as exc:
            raise ParameterValueError(str(exc)) from None
    return str(value)


def parse_cli_params(pairs: tuple[str, ...]) -> dict[str, str]:
    """``("mode=torsion", ...)`` -> ``{"mode": "torsion"}``; refuse malformed or repeated ones."""
    out: dict[str, str] = {}
    for pair in pairs:
        if "=" not in pair:
            raise ParameterError(Problem("--param", None, None, f"'{pair}' is not name=value (e.g. --param mode=torsion)"))
        name, value = pair.split("=", 1)
        name = name.strip()
        if name in out:
            raise ParameterError(Problem("--param", None, None, f"parameter '{name}' given twice"))
        out[name] = value
    return out


def resolve_parameters(procedure, cli: dict[str, str], from_file: dict[str, Any] | None, file_name: str | None,
                       evaluate_default) -> dict[str, tuple[Any, str]]:
    """Typed parameters with their provenance: (value, "cli" | "file" | "default" | "default_expr")."""
    problems: list[Problem] = []
    declared = procedure.parameters
    for source, given in (("--param", cli), (file_name or "--params", from_file or {})):
        for name in given:
            if name not in declared:
                import difflib

                close = difflib.get_close_matches(name, list(declared), n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                problems.append(Problem(source, None, None,
                    f"unknown parameter '{name}' for {procedure.id}{hint}; parameters are {', '.join(declared) or 'none'}"))
    if problems:
        raise ParameterError(problems)
    values: dict[str, tuple[Any, str]] = {}
    for name, param in declared.items():
        if name in cli:
            raw, source, where = cli[name], "cli", "--param"
        elif from_file and name in from_file:
            raw, source, where = from_file[name], "file", file_name or "--params"
        elif param.spec.get("default") is not None:
            raw, source, where = param.spec["default"], "default", procedure.display
        elif param.default_expr is not None:
            if not problems:  # a default computed from a missing or invalid parameter would only add noise
                values[name] = (evaluate_default(param, values), "default_expr")
            continue
        else:
            example = _EXAMPLES.get(param.type, "...")
            if param.type == "enum":
                example = param.spec["values"][0]
            problems.append(Problem("--param", None, None,
                f"missing parameter '{name}' ({param.description.strip()}): give --param {name}={example}"))
            continue
        try:
            values[name] = (coerce_parameter(param, raw), source)
        except ParameterValueError as exc:
            problems.append(Problem(where, None, None, f"parameter '{name}': {exc}"))
    if problems:
        raise ParameterError(problems)
    return values
