"""The registry names every algorithm "module:function" (imported on first use) and reads its ports
from an index generated from the declarations on the functions (fcp.algorithms.ports): the index
must be exactly what the declarations give, and the declarations must match the functions."""
from __future__ import annotations

import dataclasses
import importlib
import inspect
import json
import subprocess
import sys

import pytest

from fcp.algorithms import ports
from fcp.language import registry
from fcp.language.registry import ALGORITHMS, SIMULATORS

ENTRIES = {**ALGORITHMS, **SIMULATORS}


@pytest.mark.parametrize("name", sorted(ENTRIES))
def test_declared_inputs_match_the_function_signature(name):
    entry = ENTRIES[name]
    parameters = inspect.signature(entry.function).parameters
    assert set(entry.inputs) <= set(parameters), set(entry.inputs) - set(parameters)
    with_default = {n for n in entry.inputs if parameters[n].default is not inspect.Parameter.empty}
    assert set(entry.optional) == with_default
    assert entry.required_inputs() == [n for n in entry.inputs if n not in with_default]


def test_reading_the_registry_imports_no_algorithm_module():
    # the engine's time base is built on the one UTC parser of fcp (algorithms/timescales.py, plain
    # Python): that module is the only one allowed, and it must not bring ERFA or scipy along
    probe = ("import sys; from fcp.language.registry import ALGORITHMS; "
             "[a.required_inputs() for a in ALGORITHMS.values()]; "
             "print(sorted(m for m in sys.modules if m.startswith('fcp.algorithms.')), "
             "[m for m in ('erfa', 'scipy', 'matplotlib') if m in sys.modules])")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "['fcp.algorithms.timescales'] []"


def test_the_index_is_exactly_what_the_declarations_give():
    # regenerate with: python -m fcp.language.registry
    assert registry.INDEX.read_text(encoding="utf-8") == registry.index_text(registry.index_from_declarations())


def test_the_index_is_json_in_the_catalogue_order():
    index = json.loads(registry.INDEX.read_text(encoding="utf-8"))
    assert list(index) == ["algorithms", "simulators"]
    assert list(index["algorithms"]) == list(registry.ALGORITHM_FUNCTIONS.values())
    assert list(index["simulators"]) == list(registry.SIMULATOR_FUNCTIONS.values())
    assert list(ALGORITHMS) == list(registry.ALGORITHM_FUNCTIONS) and list(SIMULATORS) == list(registry.SIMULATOR_FUNCTIONS)


def _fields(port) -> tuple:
    return tuple(getattr(port, f.name) for f in dataclasses.fields(port))


def test_the_engine_port_has_the_fields_of_the_declared_port():
    assert [f.name for f in dataclasses.fields(registry.Port)] == [f.name for f in dataclasses.fields(ports.Port)]


@pytest.mark.parametrize("name", sorted(ENTRIES))
def test_each_entry_is_the_declaration_on_its_function(name):
    entry = ENTRIES[name]
    declaration = ports.declaration_of(entry.function)
    assert declaration is not None, f"{entry.target} has no @declare"
    assert (entry.summary, entry.reference, entry.optional) == (declaration.summary, declaration.reference,
                                                                 declaration.optional)
    for what in ("inputs", "outputs", "channels"):
        assert {k: _fields(p) for k, p in getattr(entry, what).items()} == \
            {k: _fields(p) for k, p in getattr(declaration, what).items()}, what
        assert list(getattr(entry, what)) == list(getattr(declaration, what)), what
    assert entry.result_fields == declaration.result_fields and entry.extract == declaration.extract
    assert set(declaration.result_fields) | set(declaration.extract) <= set(declaration.outputs)
    if name in SIMULATORS:
        assert declaration.outputs == ports.TM_OUTPUT and declaration.channels
    else:
        assert not declaration.channels


def test_every_declared_function_is_catalogued():
    catalogued = {id(entry.function) for entry in ENTRIES.values()}
    modules = {entry.function.__module__ for entry in ENTRIES.values()}
    for module in sorted(modules):
        for name, function in vars(importlib.import_module(module)).items():
            if inspect.isfunction(function) and ports.declaration_of(function) is not None:
                assert id(function) in catalogued, f"{module}.{name} is declared but not in the catalogue"


def test_declare_returns_the_function_itself_with_its_signature():
    def f(a, b=2):
        """doc"""
        return a + b

    signature = inspect.signature(f)
    declared = ports.declare(summary="s", reference="r", inputs={"a": ports.Port("1", (), "a"), "b": ports.Port("1", (), "b")},
                             outputs={"c": ports.Port("1", (), "c")})(f)
    assert declared is f and inspect.signature(declared) == signature and declared(1) == 3
    assert ports.declaration_of(f).optional == ("b",)


def test_declare_refuses_ports_the_function_does_not_have():
    def f(a):
        return a

    with pytest.raises(TypeError, match=r"declared inputs \['x'\] are not parameters"):
        ports.declare(summary="s", reference="r", inputs={"x": ports.Port("1", (), "x")}, outputs={})(f)
    with pytest.raises(TypeError, match=r"\['y'\] are read from the result but not declared outputs"):
        ports.declare(summary="s", reference="r", inputs={}, outputs={"c": ports.Port("1", (), "c")},
                      extract={"y": len})(f)


def test_the_algorithms_import_nothing_of_the_engine_to_declare():
    # the declarations are metadata of fcp.algorithms: ports.py imports only the standard library
    probe = "import sys, fcp.algorithms.ports; print(sorted(m for m in sys.modules if m.startswith('fcp')))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "['fcp', 'fcp.algorithms', 'fcp.algorithms.ports']"


def test_the_check_command_tells_an_index_up_to_date():
    done = subprocess.run([sys.executable, "-m", "fcp.language.registry", "--check"], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.strip().endswith("up to date"), done.stdout + done.stderr
