"""Shared fixtures: recorded-like TM files made with the project's own simulator."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from fcp.algorithms import gyro_simulator
from fcp.cli.app import cli
from fcp.tm.telemetry import write_tm_csv

REPO = Path(__file__).resolve().parents[1]
AC0600 = REPO / "procedures" / "rosetta" / "FCP-AC0600.yaml"
# mnemonic -> simulator channel, as the procedure's simulation section maps them
AC0600_TM = {"NACW0P00": "rate_x", "NACW0P01": "rate_y", "NACW0P02": "rate_z", "NACW0G06": "h_rw_a",
             "NACW0G0I": "h_rw_b", "NACW0G0U": "h_rw_c", "AOCMS_PHASE": "aocms_phase", "RCS_ORB_STATUS": "rcs_orb"}
H_RW_INIT = (8.74, 11.02, 11.41)  # RO-MMT-TN-2180 §14.5.1, N.m.s


AC0600_TCS = ("ZAC20035", "ZAC20038", "ZAC20041", "ZAC20188")  # the stack's TCs, in release order


def write_channels(path: Path, channels: dict, released: dict | None = None) -> Path:
    """``released``: OBT -> TC identifier, the TC history (TCH_RELEASED) and the acceptance reports
    (TC_ACCEPTED, 0.25 s later) of the releases in the TM."""
    columns = {m: channels[c] for m, c in AC0600_TM.items()}
    if released:
        obt = np.asarray(channels["obt"], dtype=float)
        history = np.full(obt.size, "", dtype=object)
        accepted = np.full(obt.size, "", dtype=object)
        for t, tc_id in released.items():
            history[int(np.searchsorted(obt, t - 1e-9))] = tc_id
            accepted[int(np.searchsorted(obt, t + 0.25 - 1e-9))] = tc_id
        columns.update(TCH_RELEASED=history, TC_ACCEPTED=accepted)
    write_tm_csv(path, "obt", channels["obt"], columns)
    return path


def pass_tm(path: Path, mode: str, delta_h_rw, modes=None, rcs_orb_on=True, seed=3) -> Path:
    """One TM file as recorded around a calibration: the pre-pass then the pass."""
    before = gyro_simulator.simulate_pre_pass_tm(H_RW_INIT, t_end=1190.0 - 0.125, duration=30.0, seed=seed)
    during = gyro_simulator.simulate_calibration_tm(mode, H_RW_INIT, delta_h_rw, modes=modes,
                                                    rcs_orb_on=rcs_orb_on, seed=seed + 1)
    merged = {k: np.concatenate([before[k], during[k]]) for k in during}
    # the TCs released at the pass start, one per second, the WOL trigger 7 s before the WOL entry
    released = {float(during["obt"][0]) + k: tc_id for k, tc_id in enumerate(AC0600_TCS)}
    return write_channels(path, merged, released)


@pytest.fixture
def invoke(tmp_path, monkeypatch):
    """Run the fcp CLI in tmp_path with its own archive; returns the click Result."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("FCP_ARCHIVE", str(tmp_path / "archive.sqlite"))
    runner = CliRunner()

    def run(*args):
        return runner.invoke(cli, [str(a) for a in args], catch_exceptions=False)

    return run


@pytest.fixture
def approve(invoke):
    """Approve procedure files in the test's archive, as the flight control team does before a
    procedure is run: ``fcp run`` refuses a procedure whose exact content is not approved (the
    rules of approval are tested in tests/run/test_approvals.py). Returns the procedure path."""

    def run(path, by="T. Approver"):
        result = invoke("approve", path, "--by", by)
        assert result.exit_code == 0, result.output
        return path

    return run
