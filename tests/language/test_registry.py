"""The registry describes every algorithm statically (ports, optional inputs) and names its
function "module:function", imported on first use: the declarations must match the functions."""
from __future__ import annotations

import inspect
import subprocess
import sys

import pytest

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
