"""Operator parameter values that are refused with a message naming the parameter (engine/language/params.py)."""
from __future__ import annotations

import pytest

from tests.conftest import REPO

AC0040 = REPO / "procedures" / "rosetta" / "FCP-AC0040.yaml"
GSP_60DEG = ["guidance_phase=gsp", "q_initial=1,0,0,0",
             "q_final=0.8660254037844387,0.15152288168283162,0.25253813613805267,0.40406101782088427",
             "t_upload=99000", "sun_direction=0.8,0.6,0", "earth_direction=0.9,0,-0.43589"]


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "NaN", "infinity"])
def test_an_obt_parameter_that_is_not_finite_is_a_parameter_error(invoke, tmp_path, value):
    args = [a for p in GSP_60DEG for a in ("--param", p)]
    result = invoke("dry-run", AC0040, *args, "--param", f"t_start={value}", "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == (f"--param: parameter 't_start': expected a finite on-board time in seconds "
                             f"(e.g. 1200.0), found '{value}'\n")
    assert not (tmp_path / "run").exists()
