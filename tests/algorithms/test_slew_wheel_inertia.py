"""slew_profile takes the wheel inertia as the seed gives it (3x3 diagonal, I_W1 = I_W2 = I_W3) or
as a number; the registry port and the validator accept both shapes."""
from __future__ import annotations

import json

import numpy as np
import pytest

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import from_axis_angle, qmul
from fcp.algorithms.slew import slew_profile

from tests.conftest import REPO
from tests.algorithms.test_slew import H_RW_INIT, H_W_MAX, Q_INITIAL, SC_INERTIA, SC_TO_WHEEL, T_W_MAX, WHEEL_INERTIA

Q_FINAL = qmul(Q_INITIAL, from_axis_angle(np.array([0.0, 0.0, 1.0]), np.radians(30.0)))


def _profile(wheel_inertia):
    return slew_profile(Q_INITIAL, Q_FINAL, SC_INERTIA, wheel_inertia, SC_TO_WHEEL, H_W_MAX,
                        H_RW_INIT / WHEEL_INERTIA, T_W_MAX, t_ramp=0.0, dt_s=1.0, dt=1.0)


def test_the_seeds_diagonal_matrix_gives_the_profile_of_the_scalar():
    scalar = _profile(WHEEL_INERTIA)
    matrix = _profile(np.diag([WHEEL_INERTIA] * 3))
    assert matrix.t_slew == scalar.t_slew
    np.testing.assert_array_equal(matrix.wheel_rates, scalar.wheel_rates)
    np.testing.assert_array_equal(matrix.quaternions, scalar.quaternions)


@pytest.mark.parametrize("value,message", [
    (np.diag([0.108, 0.108, 0.11]),
     "wheel_inertia: the wheel inertias differ (I_W1, I_W2, I_W3 = 0.108, 0.108, 0.11 kg.m^2); the slew equations "
     "take I_W1 = I_W2 = I_W3 (seed 000 §4.2.2.2): give one value, or equal diagonal terms"),
    ([[0.108, 0.001, 0], [0, 0.108, 0], [0, 0, 0.108]],
     "wheel_inertia: expected a diagonal matrix diag(I_W, I_W, I_W) (kg.m^2), got off-diagonal terms in "
     "[[0.108, 0.001, 0.0], [0.0, 0.108, 0.0], [0.0, 0.0, 0.108]]"),
    ([0.108, 0.108, 0.108], "wheel_inertia: expected a number or a 3x3 diagonal matrix (kg.m^2), got shape (3,)"),
    (np.diag([-0.1] * 3), "wheel_inertia: expected a positive number (kg.m^2), got -0.1"),
])
def test_other_shapes_and_unequal_terms_are_refused(value, message):
    with pytest.raises(AlgorithmInputError) as caught:
        _profile(value)
    assert str(caught.value) == message


def _ac0040_with_wheel_inertia(tmp_path, binding: str):
    text = (REPO / "procedures" / "rosetta" / "FCP-AC0040.yaml").read_text()
    assert text.count("wheel_inertia: sc.slew.wheel_inertia") == 1
    path = tmp_path / "FCP-AC0040.yaml"
    path.write_text(text.replace("wheel_inertia: sc.slew.wheel_inertia", f"wheel_inertia: {binding}"))
    for name in ("FCP-AC0410.yaml", "FCP-AC0450.yaml"):  # the procedures it calls
        (tmp_path / name).write_text((REPO / "procedures" / "rosetta" / name).read_text())
    return path


GSP_60DEG = ["--param", "guidance_phase=gsp", "--param", "q_initial=1,0,0,0",
             "--param", "q_final=0.8660254037844387,0.15152288168283162,0.25253813613805267,0.40406101782088427",
             "--param", "t_start=100000", "--param", "t_upload=99000", "--param", "sun_direction=0.8,0.6,0",
             "--param", "earth_direction=0.9,0,-0.43589"]


def test_a_procedure_binding_the_seeds_matrix_validates_and_dry_runs_as_with_the_scalar(invoke, tmp_path):
    diagonal = "{value: [[0.108, 0, 0], [0, 0.108, 0], [0, 0, 0.108]], unit: kg.m^2}"
    path = _ac0040_with_wheel_inertia(tmp_path, diagonal)
    validated = invoke("validate", path)
    assert validated.exit_code == 0, validated.output
    ran = invoke("dry-run", path, *GSP_60DEG, "--out", tmp_path / "run")
    assert ran.exit_code == 0, ran.output
    golden = json.loads((REPO / "tests" / "golden" / "FCP-AC0040__gsp_60deg.tc_stack.json").read_text())
    stack = json.loads((tmp_path / "run" / "tc_stack.json").read_text())
    assert stack["commands"] == golden["commands"]


def test_a_binding_of_another_shape_is_a_validation_error(invoke, tmp_path):
    path = _ac0040_with_wheel_inertia(tmp_path, "{value: [0.108, 0.108], unit: kg.m^2}")
    result = invoke("validate", path)
    assert result.exit_code == 1
    assert "input 'wheel_inertia': expected a scalar, found shape (2,)" in result.output
