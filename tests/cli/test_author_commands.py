"""Commands for procedure authors: fcp algorithms (with the simulators' channels), fcp params, fcp --help."""
from __future__ import annotations

import inspect

import pytest

from fcp.cli.app import cli
from fcp.language.registry import SIMULATORS

from tests.conftest import REPO

SIMULATOR_ARGUMENTS = {
    "gyro_simulator.pre_pass_tm": {"h_rw_init": [8.74, 11.02, 11.41]},
    "gyro_simulator.pointing_tm": {"q_attitude": [1, 0, 0, 0], "wheel_speeds": [10.0, 20.0, 30.0]},
    "gyro_simulator.calibration_pass_tm": {"mode": "torsion", "h_rw_init": [8.74, 11.02, 11.41],
                                           "delta_h_rw": [0.5, -0.5, 0.2]},
    "thrusters.rcs_orb_tm": {"ctrl_period": 1.0},
}
# Galileo FOC (Lopez Merida et al.), issue 13
_I3 = [[430.0, 0, 0], [0, 380.0, 0], [0, 0, 320.0]]
SIMULATOR_ARGUMENTS.update({
    "leop_simulator.manoeuvre_tm": {"duration": 20.0, "propellant_mass_kg": 40.0, "helium_mass_kg": 0.084366,
                                    "off_modulation": [0.1, 0.1, 0.1, 0.1]},
    "leop_simulator.tank_tm": {"propellant_mass_kg": 40.0, "helium_mass_kg": 0.084366},
    "leop_simulator.deployment_tm": {"rate_initial": [0.01, 0.0, 0.02], "inertia_stowed": _I3, "inertia_one_wing": _I3,
                                     "inertia_deployed": _I3, "duration": 20.0},
    "leop_simulator.sam_tm": {"days": 0.1},
})
# spacecraft inertia calibration (RO-MMT-TN-2180 §13), issue 11
_SC_TO_RW = [[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]]
SIMULATOR_ARGUMENTS.update({
    "inertia_simulator.pre_slew_tm": {"q_attitude": [1, 0, 0, 0], "wheel_speeds": [80.9, 102.0, 105.6],
                                      "sc_to_rw": _SC_TO_RW, "wheel_inertia": 0.108},
    "inertia_simulator.calibration_slew_tm": {
        "times": [0.0, 1.0, 2.0], "quaternions": [[1, 0, 0, 0]] * 3, "rates": [[0.0, 0.0, 0.0]] * 3,
        "t_start": 1000.0, "wheel_speeds": [80.9, 102.0, 105.6], "sc_to_rw": _SC_TO_RW, "wheel_inertia": 0.108,
        "t_before": 1.0, "t_after": 1.0},
})

# STR / CAM misalignments (RO-MMT-TN-2180 §12), issue 11: one hold, no CAM star (empty windows)
_Q1 = [1.0, 0.0, 0.0, 0.0]
SIMULATOR_ARGUMENTS.update({
    "star_simulator.calibration_tm": {"q_cmd": [_Q1], "hold_start": [0.0], "t_start": 0.0, "window_duration": 100.0,
                                      "q_str_a": _Q1, "q_str_b": _Q1, "q_cam_a": _Q1, "q_cam_b": _Q1,
                                      "cam_u_a": [[[0.0] * 3] * 5], "cam_valid_a": [[0.0] * 5],
                                      "cam_u_b": [[[0.0] * 3] * 5], "cam_valid_b": [[0.0] * 5]},
})

@pytest.mark.parametrize("name", sorted(SIMULATORS))
def test_declared_channels_are_the_channels_the_simulator_makes(name):
    simulator = SIMULATORS[name]
    tm = simulator.function(**SIMULATOR_ARGUMENTS[name])
    assert list(simulator.channels) == list(tm)


def test_algorithms_lists_the_simulators_and_their_channels(invoke):
    result = invoke("algorithms")
    assert result.exit_code == 0
    lines = result.output.splitlines()
    start = lines.index("Simulators (simulation: in a procedure; the TM of a dry run), with their channels:")
    listed = lines[start + 1:]
    for name, simulator in SIMULATORS.items():
        row = next(i for i, line in enumerate(listed) if line.startswith(name + " "))
        assert listed[row + 1].strip() == "channels: " + ", ".join(simulator.channels)


def test_algorithms_shows_one_simulator_with_its_channels(invoke):
    result = invoke("algorithms", "gyro_simulator.calibration_pass_tm")
    assert result.exit_code == 0
    assert "Channels (map mnemonics to them under simulation: ... tm:):" in result.output
    assert "  rcs_orb                string     1        RCS ORB status: ON, OFF" in result.output.splitlines()


def test_algorithms_unknown_name_suggests(invoke):
    result = invoke("algorithms", "gyro_simulator.pointing")
    assert result.exit_code == 1
    assert result.output == ("gyro_simulator.pointing: no algorithm or simulator 'gyro_simulator.pointing' "
                             "(did you mean 'gyro_simulator.pointing_tm'?); fcp algorithms lists them\n")


def test_params_lists_types_units_defaults_bounds_and_descriptions(invoke, tmp_path):
    procedure = tmp_path / "FCP-AC9002.yaml"
    procedure.write_text("""\
id: FCP-AC9002
title: Parameters of every kind
version: "2.1"
mission: rosetta
purpose: fcp params test.
parameters:
  angle:
    type: number
    unit: deg
    minimum: 0
    maximum: 180
    default: 10
    description: Slew angle
  axis:
    type: enum
    values: [x, y, z]
    description: Slew axis
  twice:
    type: number
    unit: deg
    default_expr: 2 * params.angle
    description: Twice the angle
phases:
  preparation:
    - manual: Nothing
""")
    result = invoke("params", procedure)
    assert result.exit_code == 0, result.output
    assert result.output.splitlines() == [
        "FCP-AC9002 issue 2.1: parameters (--param NAME=VALUE)",
        "  angle: number in deg; default 10; >= 0 and <= 180",
        "      Slew angle",
        "  axis: enum; required; one of x, y, z",
        "      Slew axis",
        "  twice: number in deg; default = 2 * params.angle",
        "      Twice the angle",
    ]


def test_params_of_a_shipped_procedure_by_id(invoke):
    result = invoke("params", "FCP-AC0600")
    assert result.exit_code == 0
    assert result.output.splitlines()[1] == "  mode: enum; required; one of out_of_plane, in_plane, torsion"


def test_params_of_an_unknown_procedure(invoke):
    result = invoke("params", "FCP-AC9999")
    assert result.exit_code == 1
    assert "no such procedure" in result.output


def test_help_shows_every_command_summary_whole(invoke):
    text = " ".join(invoke("--help").output.split())
    for name, command in cli.commands.items():
        summary = " ".join(inspect.getdoc(command.callback).split("\n\n")[0].split())
        assert f"{name} {summary}" in text, name

# star tracker blinding contingencies (Keil & Herfort), issue 12
SIMULATOR_ARGUMENTS.update({
    "blinding_simulator.slews_tm": {"q_nominal": [1.0, 0, 0, 0], "earth_direction": [0, 0, 1.0],
                                    "sun_direction": [0.6, 0, 0.8], "boresight": [0, 0, 1.0],
                                    "drift": [0.001, 0.0, 0.002], "sas_to_sc": [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]],
                                    "slew_duration": 200.0},
    "blinding_simulator.esm_tm": {"duration": 7200.0},
})
