"""FCP-AC0600's dry run shows the seed method's bias honestly: the simulated modes lie off the
0.01 Hz DFT grid (Table 14.2-3 unrounded), and the seed-method comparison (freq_seed, then
damping_seed) uses the seed method's own frequency end to end."""
from __future__ import annotations

import json

import pytest

from fcp.algorithms.gyro_simulator import DEFAULT_CALIBRATION_MODES

from tests.conftest import AC0600

T_CALIB = 100.0  # s: the DFT grid is 1/T_calib = 0.01 Hz (RO-MMT-TN-2180 §14.3.4)
MODE_ROWS = {"out_of_plane": (0, 1), "in_plane": (2,), "torsion": (3,)}  # rows of Table 14.2-3


@pytest.mark.parametrize("mode", sorted(DEFAULT_CALIBRATION_MODES))
def test_simulated_modes_lie_off_the_dft_grid(mode):
    for truth in DEFAULT_CALIBRATION_MODES[mode]:
        bins = truth.frequency_hz * T_CALIB
        assert abs(bins - round(bins)) > 0.02, truth


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    from click.testing import CliRunner

    from fcp.cli.app import cli

    out = {}
    for mode in MODE_ROWS:
        folder = tmp_path_factory.mktemp(mode) / "run"
        result = CliRunner().invoke(cli, ["dry-run", str(AC0600), "--param", f"mode={mode}", "--out", str(folder)])
        assert result.exit_code == 0, result.output
        out[mode] = {s["id"]: s for s in json.loads((folder / "report.json").read_text())["steps"]}
    return out


@pytest.mark.slow
@pytest.mark.parametrize("mode", sorted(MODE_ROWS))
def test_simulated_truths_are_the_predicted_nominal_frequencies(reports, mode):
    predicted = reports[mode]["prediction"]["outputs"]["f_nominal"]["value"]
    truths = [m.frequency_hz for m in DEFAULT_CALIBRATION_MODES[mode]]
    assert truths == pytest.approx([predicted[row] for row in MODE_ROWS[mode]], rel=1e-4)


@pytest.mark.parametrize("mode", sorted(MODE_ROWS))
def test_seed_damping_uses_the_seed_frequency(reports, mode):
    steps = reports[mode]
    f_est = steps["damping_seed"]["inputs"]["f_est"]
    assert f_est["binding"] == "steps.freq_seed.frequencies[0]"
    assert f_est["value"] == steps["freq_seed"]["outputs"]["frequencies"]["value"][0]
    assert steps["damping"]["inputs"]["f_est"]["value"] == steps["freq"]["outputs"]["frequencies"]["value"][0]


def test_dry_run_shows_the_seed_frequency_bias(reports):
    """The seed's peak lies on the grid, a visible fraction of a bin from the off-grid truth; the fit does not."""
    steps = reports["out_of_plane"]
    truth = DEFAULT_CALIBRATION_MODES["out_of_plane"][0].frequency_hz
    seed_f = steps["freq_seed"]["outputs"]["frequencies"]["value"][0]
    fitted = steps["freq"]["outputs"]["frequencies"]["value"][0]
    assert seed_f * T_CALIB == pytest.approx(round(seed_f * T_CALIB), abs=1e-9)  # a DFT bin
    assert abs(seed_f - truth) > 0.2 / T_CALIB
    assert abs(fitted - truth) < 0.01 * abs(seed_f - truth)
