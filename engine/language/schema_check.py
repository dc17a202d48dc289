"""JSON Schema validation of YAML documents, reported at file:line:col with actionable messages."""
from __future__ import annotations

import difflib
import json
from functools import lru_cache
from typing import Any

import jsonschema
from jsonschema import Draft202012Validator

from fcp.errors import Problem
from fcp.resources import schema_path
from fcp.language.yaml_source import SourceMap

_TYPE_NAMES = {dict: "a mapping", list: "a list", str: "a string", int: "an integer", float: "a number",
               bool: "a boolean", type(None): "nothing (null)"}
_PATTERN_HINTS = {
    "^[a-z][a-z0-9_]*$": "lower_snake_case (letters, digits, _; starting with a letter)",
    "^FCP-[A-Z]{2}[0-9]{4}[A-Z0-9-]*$": "an FCP identifier such as FCP-AC0600",
    "^[a-z0-9_]+\\.[a-z0-9_]+$": "module.function, e.g. flexible_modes.wheel_momentum_variation",
    "^[a-z0-9-]+$": "a mission folder name such as rosetta",
}
STEP_KINDS = ("compute", "define", "check", "tc", "manual", "verify", "wait", "procedure")


@lru_cache(maxsize=None)
def validator(name: str) -> Draft202012Validator:
    # fcp's own schemas are checked against the 2020-12 meta-schema by the tests
    # (tests/language/test_schemas.py), not at every start: that check cost more than validating the documents
    with open(schema_path(name), encoding="utf-8") as handle:
        schema = json.load(handle)
    return _validator_class(schema)(schema) if _single_resource(schema) else Draft202012Validator(schema)


def _validator_class(root: dict) -> type:
    """Draft 2020-12 with a faster oneOf/anyOf for valid documents, the same errors for the others.

    jsonschema's oneOf validates the instance against every branch and collects the errors of each
    (a step against all eight step kinds): most of `fcp validate`'s time on a valid procedure.  Here a
    branch is first ruled out when it certainly rejects the instance (its type, or a required key
    absent: necessary conditions only), and the remaining ones are checked until the outcome is
    known.  When the keyword holds (one valid branch for oneOf, any for anyOf), it reports nothing,
    as jsonschema would; otherwise jsonschema's own implementation runs and yields its errors, so
    every message, path and context is jsonschema's (tests/language/test_schema_check.py compares both)."""
    one_of, any_of = Draft202012Validator.VALIDATORS["oneOf"], Draft202012Validator.VALIDATORS["anyOf"]
    plain_ref = Draft202012Validator.VALIDATORS["$ref"]

    def pointer(ref: str):
        node = root
        for part in ref[2:].split("/"):
            node = node[part.replace("~1", "/").replace("~0", "~")]
        return node

    local = {ref: pointer(ref) for ref in _local_refs(root)}
    summaries: dict[int, tuple] = {}  # id(branch) -> (branch, types or None, required keys)

    def summary(branch) -> tuple:
        found = summaries.get(id(branch))
        if found is None:
            schema = branch
            if isinstance(branch, dict) and len(branch) == 1 and branch.get("$ref") in local:
                schema = local[branch["$ref"]]  # siblings of a $ref: the branch is taken as it is
            types = schema.get("type") if isinstance(schema, dict) else None
            required = schema.get("required", ()) if isinstance(schema, dict) else ()
            found = summaries[id(branch)] = (branch, [types] if isinstance(types, str) else types, tuple(required))
        return found

    def may_accept(validator, branch, instance) -> bool:
        if branch is False:
            return False
        _, types, required = summary(branch)
        if types is not None and not any(validator.is_type(instance, t) for t in types):
            return False
        return not (required and isinstance(instance, dict) and any(key not in instance for key in required))

    def holds(validator, branch, instance) -> bool:
        # every $ref is local and no subschema has an $id: the resolver stays the root's
        return next(validator.descend(instance, branch, resolver=validator._resolver), None) is None

    def fast_one_of(validator, branches, instance, schema):
        valid = 0
        for branch in branches:
            if may_accept(validator, branch, instance) and holds(validator, branch, instance):
                valid += 1
                if valid > 1:
                    break
        if valid != 1:
            yield from one_of(validator, branches, instance, schema)

    def fast_any_of(validator, branches, instance, schema):
        if not any(may_accept(validator, branch, instance) and holds(validator, branch, instance) for branch in branches):
            yield from any_of(validator, branches, instance, schema)

    def fast_ref(validator, ref, instance, schema):
        # a local reference ('#/$defs/step'): the referencing library's lookup and sub-resource per
        # use resolved once, the same subschema validated
        resolved = local.get(ref)
        if resolved is None:
            yield from plain_ref(validator, ref, instance, schema)
            return
        yield from validator.descend(instance, resolved, resolver=validator._resolver)

    return jsonschema.validators.extend(Draft202012Validator, {"oneOf": fast_one_of, "anyOf": fast_any_of,
                                                               "$ref": fast_ref})


def _single_resource(root: dict) -> bool:
    """True when every $ref of ``root`` is local ('#/...') and no subschema has its own $id or anchor:
    then every reference means the same subschema wherever it is met (the fast path's premise)."""
    def walk(node, top):
        if isinstance(node, dict):
            ref = node.get("$ref")
            if (ref is not None and not str(ref).startswith("#/")) or "$dynamicRef" in node:
                return False
            if not top and ({"$id", "$anchor", "$dynamicAnchor"} & set(node)):
                return False
            return all(walk(value, False) for value in node.values())
        if isinstance(node, list):
            return all(walk(value, False) for value in node)
        return True

    return walk(root, True)


def _local_refs(node) -> set:
    found = set()
    if isinstance(node, dict):
        ref = node.get("$ref")
        if isinstance(ref, str) and ref.startswith("#/"):
            found.add(ref)
        for value in node.values():
            found |= _local_refs(value)
    elif isinstance(node, list):
        for value in node:
            found |= _local_refs(value)
    return found


def _found(instance: Any) -> str:
    text = _TYPE_NAMES.get(type(instance), type(instance).__name__)
    if isinstance(instance, (str, int, float)) and not isinstance(instance, bool):
        shown = repr(instance) if len(repr(instance)) < 60 else repr(instance)[:57] + "..."
        return f"{text} {shown}"
    return text


def _where(path) -> str:
    parts = []
    for element in path:
        parts.append(f"[{element}]" if isinstance(element, int) else (("." if parts else "") + str(element)))
    return "".join(parts) or "the document"


def schema_problems(data: Any, smap: SourceMap, schema: str) -> list[Problem]:
    """Every schema violation of ``data``, each located and explained once."""
    problems: dict[tuple, Problem] = {}
    for error in validator(schema).iter_errors(data):
        for path, key, message in _explain(error):
            location = smap.key_problem(path, key, message) if key is not None else smap.problem(path, message)
            problems.setdefault((location.line, location.col, message), location)
    return sorted(problems.values(), key=lambda p: (p.line or 0, p.col or 0, p.message))


def only_unknown_keys(data: Any, schema: str) -> bool:
    """True when every schema violation of ``data`` is an unknown key (nothing missing, no wrong
    type): the document is still structurally what the validator expects."""
    return all(error.validator == "additionalProperties" for error in validator(schema).iter_errors(data))


def _explain(error: jsonschema.ValidationError):
    """(path, key or None, message) for one error, descending into oneOf/anyOf for the best cause."""
    path = tuple(error.absolute_path)
    where = _where(path)
    instance = error.instance
    kind = error.validator
    if kind == "additionalProperties" and isinstance(instance, dict):
        allowed = sorted(error.schema.get("properties", {}))
        for key in sorted(set(instance) - set(allowed)):
            if error.schema.get("patternProperties"):
                continue
            close = difflib.get_close_matches(key, allowed, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else (f"; expected one of: {', '.join(allowed)}" if allowed else "")
            yield path, key, f"unknown key '{key}' in {where}{hint}"
        return
    if kind == "required":
        missing = error.message.split("'")[1] if "'" in error.message else error.message
        yield path, None, f"{where}: missing required key '{missing}'"
        return
    if kind == "oneOf" and isinstance(instance, dict) and any(k in instance for k in STEP_KINDS + ("id",)) \
            and any("required" in branch and branch["required"][0] in STEP_KINDS for branch in error.validator_value):
        present = [k for k in STEP_KINDS if k in instance]
        if not present:
            yield path, None, f"{where}: a step needs one of {', '.join(STEP_KINDS)}; found keys {', '.join(instance) or 'none'}"
        else:
            yield path, present[1], f"{where}: a step has exactly one kind, found both '{present[0]}' and '{present[1]}': split it into two steps"
        return
    if kind == "oneOf" and isinstance(instance, dict) and {"snapshot", "window", "event"} & set(instance):
        present = [k for k in ("snapshot", "window", "event") if k in instance]
        yield path, None, f"{where}: a telemetry need is one of snapshot, window or event; found {' and '.join(present)}"
        return
    if kind in ("oneOf", "anyOf") and error.context:
        # the branch that went deepest explains the mistake best
        best = jsonschema.exceptions.best_match(error.context)
        if best is not None and (len(best.absolute_path) > len(error.absolute_path) or best.validator not in ("type",)):
            yield from _explain(best)
            return
        yield path, None, f"{where}: {_found(instance)} is not an accepted form ({error.schema.get('description', 'see the schema')})"
        return
    if kind == "type":
        expected = error.validator_value
        expected = " or ".join(expected) if isinstance(expected, list) else expected
        # YAML reads an unquoted 1.0 or true as a number or a boolean
        hint = ": put the value in quotes" if expected == "string" and isinstance(instance, (int, float, bool)) else ""
        yield path, None, f"{where}: expected {expected}, found {_found(instance)}{hint}"
        return
    if kind == "enum":
        yield path, None, f"{where}: expected one of {', '.join(map(str, error.validator_value))}, found {_found(instance)}"
        return
    if kind == "pattern":
        hint = _PATTERN_HINTS.get(error.validator_value, f"the pattern {error.validator_value}")
        yield path, None, f"{where}: {_found(instance)} is not {hint}"
        return
    yield path, None, f"{where}: {error.message}"
