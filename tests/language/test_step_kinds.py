"""The registry of step kinds (fcp.language.steps): one module and one class per kind, each with
its schema fragment, validation, ground run, execution and checklist hook; the registry, the
schema's step oneOf and schema_check.STEP_KINDS name the same kinds, in the same order, so that a
kind cannot be half-added. And the check records the kinds make (CheckResult): one JSON form,
read back as it was written."""
from __future__ import annotations

import ast
import importlib
import inspect
import json
import textwrap
from pathlib import Path

import pytest

from fcp.language.checks import CheckResult
from fcp.language.schema_check import STEP_KINDS
from fcp.language.steps import KIND, KINDS, kind_in
from fcp.language.steps.base import StepKind
from fcp.language.timebase import OBT, TimePoint
from fcp.resources import schema_path

STEPS_FOLDER = Path(__file__).resolve().parents[2] / "engine" / "language" / "steps"
HOOKS = ("validate", "run", "execute", "checklist")


def _pointer(document: dict, pointer: str):
    node = document
    for part in pointer.removeprefix("#/").split("/"):
        node = node[part]
    return node


def registry_problems(kinds, step_kinds, schema: dict) -> list[str]:
    """What is missing for the kinds to be whole: a module, its class, its hooks, its schema."""
    problems = []
    names = [kind.name for kind in kinds]
    branches = [branch["required"][0] for branch in schema["$defs"]["step"]["oneOf"]]
    if names != list(step_kinds):
        problems.append(f"registry {names} != schema_check.STEP_KINDS {list(step_kinds)}")
    if names != branches:
        problems.append(f"registry {names} != the step oneOf of procedure.schema.json {branches}")
    if len(set(names)) != len(names):
        problems.append(f"a kind is registered twice: {names}")
    for kind in kinds:
        cls = type(kind)
        if cls.__module__ != f"fcp.language.steps.{kind.name}":
            problems.append(f"{kind.name}: its class {cls.__name__} is in {cls.__module__}, not fcp.language.steps.{kind.name}")
        for hook in HOOKS:
            if hook not in vars(cls):
                problems.append(f"{kind.name}: {cls.__name__} has no {hook} of its own")
        try:
            fragment = _pointer(schema, kind.schema)
        except (KeyError, TypeError):
            problems.append(f"{kind.name}: no schema fragment {kind.schema}")
        else:
            if not isinstance(fragment, dict):
                problems.append(f"{kind.name}: {kind.schema} is not a schema")
    return problems


@pytest.fixture(scope="module")
def schema() -> dict:
    return json.loads(schema_path("procedure").read_text(encoding="utf-8"))


def test_every_kind_is_whole_and_named_alike_everywhere(schema):
    assert registry_problems(KINDS, STEP_KINDS, schema) == []
    assert KIND == {kind.name: kind for kind in KINDS}


def test_a_half_added_kind_is_found(schema):
    class Teleport(StepKind):  # registered, but neither in the schema nor in STEP_KINDS, and no hooks
        name = "teleport"

    Teleport.__abstractmethods__ = frozenset()  # instantiable despite the missing hooks
    found = registry_problems(KINDS + (Teleport(),), STEP_KINDS, schema)
    assert any("STEP_KINDS" in p for p in found)
    assert any("oneOf" in p for p in found)
    assert any("no schema fragment #/$defs/step/properties/teleport" in p for p in found)
    assert any("has no execute of its own" in p for p in found)
    assert any("not fcp.language.steps.teleport" in p for p in found)
    shorter = {**schema, "$defs": {**schema["$defs"], "step": {**schema["$defs"]["step"],
                                                               "oneOf": schema["$defs"]["step"]["oneOf"][:-1]}}}
    assert any("oneOf" in p for p in registry_problems(KINDS, STEP_KINDS, shorter))


def test_one_module_per_kind_holding_one_kind_class():
    modules = sorted(p.stem for p in STEPS_FOLDER.glob("*.py") if p.stem not in ("__init__", "base"))
    assert modules == sorted(KIND)
    for name in modules:
        module = importlib.import_module(f"fcp.language.steps.{name}")
        classes = [c for _, c in inspect.getmembers(module, inspect.isclass)
                   if issubclass(c, StepKind) and c is not StepKind and c.__module__ == module.__name__]
        assert [c.name for c in classes] == [name]


def test_the_kinds_import_neither_the_runner_nor_the_tm_nor_the_executor():
    # they work against the contexts of base.py, which the runner and the executor implement
    for path in STEPS_FOLDER.glob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        imported = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module}
        imported |= {alias.name for node in ast.walk(tree) if isinstance(node, ast.Import) for alias in node.names}
        assert not {m for m in imported if m.startswith(("fcp.run", "fcp.tm", "fcp.operations", "fcp.cli"))}, path.name


def _members(protocol) -> set[str]:
    names = set(getattr(protocol, "__annotations__", {}))
    names |= {n for n, v in vars(protocol).items() if not n.startswith("_") and (callable(v) or isinstance(v, property))}
    return names


def test_the_contexts_are_what_the_validator_runner_executor_and_checklist_offer():
    from fcp.language.procedure import _ProcedureValidator
    from fcp.language.steps import base
    from fcp.operations.execution import Executor
    from fcp.run.artefacts import _Checklist
    from fcp.run.runner import Runner

    # attributes set in __init__ are not on the class: the members the kinds use are looked for in
    # the class and in the names __init__ assigns
    def offered(cls) -> set[str]:
        names = {n for n in dir(cls) if not n.startswith("__")}
        source = inspect.getsource(cls)
        names |= {node.attr for node in ast.walk(ast.parse(textwrap.dedent(source)))
                  if isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store)}
        names |= set(getattr(cls, "__dataclass_fields__", {}))
        return names

    for protocol, implementation in ((base.ValidationContext, _ProcedureValidator), (base.GroundContext, Runner),
                                     (base.SubRun, Runner), (base.OperatorContext, Executor),
                                     (base.ChecklistContext, _Checklist)):
        classes = [c for c in implementation.__mro__ if c is not object]
        available = set().union(*(offered(c) for c in classes))
        assert _members(protocol) - available == set(), (protocol.__name__, implementation.__name__)


def test_a_step_is_of_the_kind_whose_key_it_has():
    assert kind_in({"id": "x", "check": {"value": "1", "lt": 2}}) is KIND["check"]
    assert kind_in({"manual": "Switch on", "expect": "ON"}) is KIND["manual"]
    assert [k.name for k in KINDS if not k.needs_id] == ["tc", "manual", "wait"]
    assert [k.name for k in KINDS if k.waivable] == ["check", "verify"]
    assert [k.name for k in KINDS if k.recomputable] == ["compute", "define"]


# -- check records ------------------------------------------------------------------------------------
def _value_check(**extra) -> CheckResult:
    return CheckResult(id="rate_ok", phase="execution", title="Rate", severity="hold", expression="steps.a.rate",
                       comparison="between", limit=[0.0, 1.0], unit="deg/s", why=None, location="f.yaml:12",
                       value=0.5, worst=0.5, margin=0.5, passed=True, **extra)


def _within_check(**extra) -> CheckResult:
    return CheckResult(id="seen_on", phase="execution", title="On", severity="warn", expression="MODE == ON",
                       comparison="within", limit=30.0, unit="s", why="seed", location="f.yaml:20",
                       reference=TimePoint(100.0, OBT), counted_from="release of step tc_on",
                       value=4.0, worst=4.0, margin=26.0, passed=True, seen={"line": 3}, **extra)


def test_check_json_keeps_the_report_s_keys_in_their_order():
    assert list(_value_check(status="passed").to_json()) == [
        "id", "phase", "title", "severity", "expression", "value", "worst", "comparison", "limit", "unit", "margin",
        "passed", "why", "location", "status"]
    assert list(_value_check(status="failed", problem="value is NaN", via="FCP-AC0021").to_json())[-3:] == [
        "problem", "status", "via"]
    assert list(_within_check(status="waived", waiver={"reason": "r", "operator": None}).to_json()) == [
        "id", "phase", "title", "severity", "expression", "comparison", "unit", "limit", "why", "location",
        "reference", "counted_from", "value", "worst", "margin", "passed", "seen", "status", "waiver"]
    never = CheckResult(id="v", phase="p", title="t", severity="hold", expression="X == 1", comparison="within",
                        limit=None, unit="s", why=None, location="f:1", status="failed")
    assert list(never.to_json())[-6:] == ["value", "worst", "margin", "passed", "seen", "status"]


def test_a_check_reads_back_as_it_was_written():
    for check in (_value_check(status="passed"), _within_check(status="failed", waiver_refused="no"),
                  _value_check(status="failed", problem="value is +inf", via="FCP-X")):
        assert CheckResult.from_json(check.to_json()) == check
    old = CheckResult.from_json({"id": "old", "status": "passed"})  # the record of an older archive
    assert (old.id, old.status, old.comparison, old.passed, old.problem) == ("old", "passed", None, False, None)


def test_the_check_line_and_the_as_run_record():
    assert _value_check().text() == "steps.a.rate = 0.5 deg/s, limit between [0, 1] deg/s, margin 0.5 deg/s"
    assert _within_check().text() == "MODE == ON after 4 s, limit 30 s"
    assert _value_check(problem="value is NaN").text() == "steps.a.rate: value is NaN (limit between 0 and 1 deg/s)"
    data = _within_check(status="passed").asrun_data()
    assert list(data) == ["id", "expression", "status", "worst", "comparison", "limit", "unit", "margin",
                          "counted_from", "value", "reference"]
    assert data["reference"] == TimePoint(100.0, OBT).to_json()
    assert "counted_from" not in _value_check(status="passed").asrun_data()
