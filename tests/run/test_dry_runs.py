"""Every procedure dry-runs on simulated TM, and its TC stack matches the reviewed golden file.

The cases are tests/dry_run_cases.yaml; the comparison is the one ``fcp test`` does for any
procedures folder (fcp.run.testing), so fcp's own suite and a mission's CI judge alike.
Regenerate after a reviewed change with ``FCP_UPDATE_GOLDEN=1 python -m pytest tests/run/test_dry_runs.py``
(or ``fcp test tests/dry_run_cases.yaml --update``)."""
from __future__ import annotations

import os

import pytest

from fcp.language.procedure_files import find_procedures
from fcp.language.procedure import load_procedure
from fcp.run.testing import find_procedure, load_cases, run_case

from tests.conftest import REPO

CASES_FILE = REPO / "tests" / "dry_run_cases.yaml"
CASES = load_cases(CASES_FILE)
GOLDEN = REPO / "tests" / "golden"
PROCEDURES = {load_procedure(p).id for p in find_procedures([REPO / "procedures"])}


def test_every_procedure_has_dry_run_cases():
    covered = {case.procedure for case in CASES}
    assert PROCEDURES <= covered, f"add dry-run cases for {sorted(PROCEDURES - covered)}"


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES, ids=[case.label for case in CASES])
def test_dry_run_matches_golden_stack(case):
    outcome = run_case(case, find_procedure(case.procedure, REPO / "procedures"), GOLDEN,
                       update=bool(os.environ.get("FCP_UPDATE_GOLDEN")), strict=False)
    assert not outcome.failed, f"{outcome.message}\n{outcome.details}"
