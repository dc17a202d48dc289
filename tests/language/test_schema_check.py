"""The faster JSON Schema validator of engine/language/schema_check.py reports what jsonschema reports.

schema_check's validator rules out oneOf/anyOf branches that certainly reject an instance and
resolves local $refs once (issue 7: validating the documents was most of `fcp validate`'s time per
procedure).  These tests compare it with jsonschema's plain Draft 2020-12 validator on every
document of the repository and on a few hundred broken variants of them: the same errors in the
same order, with the same messages, paths, schema paths and nested contexts.
"""
from __future__ import annotations

import copy
import json

import pytest
from jsonschema import Draft202012Validator

from fcp.language.yaml_source import load_yaml
from fcp.resources import schema_path
from fcp.language.schema_check import validator

from tests.conftest import REPO

DOCUMENTS = [(path, "procedure") for path in sorted((REPO / "procedures").rglob("FCP-*.yaml"))] + [
    (REPO / "procedures" / "rosetta" / "spacecraft.yaml", "spacecraft"),
    (REPO / "procedures" / "rosetta" / "tc.yaml", "tc_database"),
    (REPO / "procedures" / "rosetta" / "tm.yaml", "tm_database"),
    (REPO / "tests" / "dry_run_cases.yaml", "test_cases"),
]


def plain(name: str) -> Draft202012Validator:
    return Draft202012Validator(json.loads(schema_path(name).read_text(encoding="utf-8")))


def described(error) -> tuple:
    return (error.message, error.validator, list(error.absolute_path), list(error.absolute_schema_path),
            repr(error.validator_value), [described(e) for e in error.context])


def assert_same_errors(data, name: str) -> list:
    expected = [described(e) for e in plain(name).iter_errors(data)]
    assert [described(e) for e in validator(name).iter_errors(data)] == expected
    assert validator(name).is_valid(data) == (not expected)
    return expected


def variants(data):
    """Broken copies of ``data``: at spread-out places, a value replaced by another type, a key removed, an
    unknown key added, a second step kind."""
    places = []

    def walk(node, path):
        places.append(path)
        if isinstance(node, dict):
            for key, value in node.items():
                walk(value, (*path, key))
        elif isinstance(node, list):
            for index, value in enumerate(node):
                walk(value, (*path, index))

    walk(data, ())
    for number, path in enumerate(places[1::max(1, len(places) // 25)]):
        replacements = [1, "x", [], {}, None, True, 2.5, [1, [2, "a"]], {"value": 1}][number % 9::5]
        for replacement in replacements:
            broken = copy.deepcopy(data)
            node = broken
            for part in path[:-1]:
                node = node[part]
            node[path[-1]] = replacement
            yield broken
        broken = copy.deepcopy(data)
        node = broken
        for part in path[:-1]:
            node = node[part]
        if isinstance(node, dict):
            del node[path[-1]]
            yield broken
            node["bogus_key"] = 1
            node["check"] = {"value": 1}
            yield broken


@pytest.mark.parametrize("path,name", DOCUMENTS, ids=[p.name for p, _ in DOCUMENTS])
def test_the_documents_validate_as_with_jsonschema(path, name):
    data = load_yaml(path)[0]  # as fcp reads them (YAML 1.2 core schema: 1.5e9 is a number)
    assert assert_same_errors(data, name) == []


BROKEN = [d for d in DOCUMENTS if d[0].name in ("FCP-AC0600.yaml", "FCP-AC0410.yaml")] + DOCUMENTS[-4:]


@pytest.mark.slow
@pytest.mark.parametrize("path,name", BROKEN, ids=[p.name for p, _ in BROKEN])
def test_broken_documents_get_jsonschemas_errors(path, name):
    data = load_yaml(path)[0]
    invalid = 0
    for broken in variants(data):
        invalid += bool(assert_same_errors(broken, name))
    assert invalid > 15  # the variants do break the documents, in many ways
