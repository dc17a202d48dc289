"""The golden TC stacks do not depend on the CPU: every case of tests/dry_run_cases.yaml gives the
same tc_stack.json bytes with numpy's and OpenBLAS's kernels for this CPU and with other ones.

Two ``fcp test --update`` processes write every stack: one as the machine is, one with numpy's
runtime dispatch limited to its baseline (``NPY_DISABLE_CPU_FEATURES`` naming every dispatched
target: the AVX-512 groups and AVX2/FMA3 on x86-64, so that an AVX2 machine takes other code paths
too) and OpenBLAS forced to another core type (``OPENBLAS_CORETYPE``: other GEMM/GEMV kernels,
with or without FMA, other accumulation orders). Both processes report which kernels they got,
so the test fails, rather than passes vacuously, if the emulation did not take effect. Before
the stacks were quantised to their encodings (engine/language/quantise.py) this test failed on 17 of
the 41 stacks.
"""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import REPO

PROBE = r"""
import ctypes, glob, json, os
import numpy, scipy
try:
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
except ImportError:  # numpy 1.x
    from numpy.core._multiarray_umath import __cpu_dispatch__, __cpu_features__
cores = set()  # the kernels of numpy's and scipy's OpenBLAS (scipy-openblas wheels)
for package in (numpy, scipy):
    for lib in glob.glob(os.path.dirname(package.__file__) + ".libs/*openblas*"):
        handle = ctypes.CDLL(lib)
        for symbol in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename", "openblas_get_corename"):
            if hasattr(handle, symbol):
                getattr(handle, symbol).restype = ctypes.c_char_p
                cores.add(getattr(handle, symbol)().decode())
                break
print(json.dumps({"dispatch": list(__cpu_dispatch__), "cores": sorted(cores),
                  "enabled": sorted(f for f in __cpu_dispatch__ if __cpu_features__.get(f))}))
"""


def _probe(env: dict) -> dict:
    result = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, timeout=120, check=False)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.splitlines()[-1])


def _other_core(cores: list[str]) -> str:
    """An OpenBLAS core type this CPU runs whose kernels differ from the one it picks itself."""
    if platform.machine() in ("aarch64", "arm64"):
        return "ARMV8" if "ARMV8" not in cores else "NEOVERSEN1"
    return "Sandybridge" if "Sandybridge" not in cores else "Haswell"


def _stacks(env: dict, folder: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "fcp", "test", str(REPO / "tests" / "dry_run_cases.yaml"),
                             "--golden", str(folder), "--update"], env=env, cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.slow
def test_golden_stacks_are_the_same_with_other_cpu_kernels(tmp_path):
    native = {k: v for k, v in os.environ.items() if k not in ("NPY_DISABLE_CPU_FEATURES", "OPENBLAS_CORETYPE")}
    here = _probe(native)
    if not here["cores"]:
        pytest.skip("this numpy/scipy has no OpenBLAS whose core type can be read and forced")
    emulated = {**native, "NPY_DISABLE_CPU_FEATURES": " ".join(here["dispatch"]),
                "OPENBLAS_CORETYPE": _other_core(here["cores"])}
    there = _probe(emulated)
    assert there["enabled"] == [], f"numpy still dispatches {there['enabled']} with NPY_DISABLE_CPU_FEATURES"
    assert set(there["cores"]).isdisjoint(here["cores"]), f"OpenBLAS kept its kernels: {here['cores']} vs {there['cores']}"
    runs = {"native": _stacks(native, tmp_path / "native"), "emulated": _stacks(emulated, tmp_path / "emulated")}
    for name, process in runs.items():
        stdout, stderr = process.communicate(timeout=1800)
        assert process.returncode == 0, f"{name}: {stdout}\n{stderr}"
    golden = sorted(p.name for p in (REPO / "tests" / "golden").glob("*.tc_stack.json"))
    assert sorted(p.name for p in (tmp_path / "native").iterdir()) == golden
    differ = [name for name in golden
              if (tmp_path / "native" / name).read_bytes() != (tmp_path / "emulated" / name).read_bytes()]
    assert not differ, (f"{len(differ)} of {len(golden)} stacks differ with numpy's baseline kernels and OpenBLAS "
                        f"{emulated['OPENBLAS_CORETYPE']} instead of {here['cores']} (SIMD {here['enabled']}): {differ}")
    changed = [name for name in golden
               if (tmp_path / "native" / name).read_bytes() != (REPO / "tests" / "golden" / name).read_bytes()]
    assert not changed, f"stacks of this machine differ from tests/golden: {changed}"
