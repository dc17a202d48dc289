"""fcp's own JSON Schemas are valid 2020-12 schemas (checked here once, not at every start of fcp)."""
from __future__ import annotations

import json

import pytest
from jsonschema import Draft202012Validator

from fcp.resources import data_dir

SCHEMAS = sorted(data_dir("schemas").glob("*.schema.json"))


def test_the_schemas_folder_is_found():
    assert len(SCHEMAS) >= 6


@pytest.mark.parametrize("path", SCHEMAS, ids=lambda p: p.name)
def test_schema_is_valid_against_the_2020_12_meta_schema(path):
    Draft202012Validator.check_schema(json.loads(path.read_text(encoding="utf-8")))
