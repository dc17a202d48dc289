"""fcp campaign (engine/campaign/design.py, engine/campaign/cluster.py): the FCP-AC0600 CRLB campaign in
small, reproducibility of a sample alone, an existing Dask cluster, a failing sample, the spec's
errors at file:line:col, the progress bar on a real terminal and Ctrl-C."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from fcp.campaign import design as campaigns
from fcp.errors import InvalidInput

from tests.conftest import REPO

FCP = str(Path(sys.executable).with_name("fcp"))
SHIPPED = REPO / "campaigns" / "FCP-AC0600-crlb.yaml"


def small_spec(tmp_path: Path, name: str = "small.yaml", **changes) -> Path:
    """The shipped FCP-AC0600 campaign cut down: 2 cells (on the DFT grid, half a bin off) x 3."""
    spec = yaml.safe_load(SHIPPED.read_text(encoding="utf-8"))
    spec["grid"] = {"noise": [1.0e-5], "amplitude": [5.0e-5], "offset_bins": [0.0, 0.5]}
    spec["repeats"] = 3
    spec.update(changes)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(spec, sort_keys=False), encoding="utf-8")
    return path


def fcp(*args, cwd=None, env=None):
    return subprocess.run([FCP, *map(str, args)], cwd=cwd, capture_output=True, text=True, env=env, timeout=300)


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    """The small campaign in this process (synchronous), through the command's own function."""
    from fcp.campaign.cluster import run_campaign_command

    folder = tmp_path_factory.mktemp("campaign")
    spec = small_spec(folder, grid={"noise": [2.0e-6, 1.0e-5], "amplitude": [5.0e-5], "offset_bins": [0.0, 0.5]})
    out = folder / "out"
    assert run_campaign_command(spec, out, "synchronous", None, None) == 0
    return spec, out, json.loads((out / "campaign.json").read_text(encoding="utf-8"))


@pytest.mark.slow
def test_small_fcp_ac0600_campaign_tabulates_errors_against_the_bound(small_run):
    spec, out, document = small_run
    assert [r["index"] for r in document["samples"]] == list(range(12))
    assert all(r["status"] == "ok" for r in document["samples"])
    # each sample: the seed of SeedSequence(campaign seed).spawn(k + 1)[k], recorded
    assert [r["seed"] for r in document["samples"]] == [campaigns.sample_seed(20261215, k) for k in range(12)]
    for record in document["samples"]:
        truth = (55 + record["vary"]["offset_bins"]) / 100
        f = record["compare"]["frequency"]
        assert f["truth"] == pytest.approx(truth, rel=1e-12)
        assert f["error"] == pytest.approx(f["estimate"] - truth, abs=1e-15)
        # the fit is within a few bounds of the truth (round trip: simulated modes -> estimate)
        assert abs(f["error"]) < 5 * f["bound"]
        assert abs(record["compare"]["damping"]["error"]) < 5 * record["compare"]["damping"]["bound"]
    rows = document["summary"]
    assert len(rows) == 4 * 4  # cells x compares
    by = {(r["vary"]["noise"], r["vary"]["offset_bins"], r["compare"]): r for r in rows}
    for offset in (0.0, 0.5):
        for name in ("frequency", "damping"):
            # the trend: five times the noise, a larger error (and a bound five times larger)
            assert by[(1e-5, offset, name)]["rms"] > by[(2e-6, offset, name)]["rms"]
            assert by[(1e-5, offset, name)]["bound"] == pytest.approx(5 * by[(2e-6, offset, name)]["bound"], rel=1e-9)
    with open(out / "summary.csv", encoding="utf-8") as handle:
        table = list(csv.DictReader(handle))
    assert list(table[0]) == ["cell", "noise", "amplitude", "offset_bins", "compare", "unit", "n", "failed", "bias", "std",
                              "rms", "max_abs", "bound", "std_over_bound", "goal_std_over_bound_le", "goal_met"]
    with open(out / "samples.csv", encoding="utf-8") as handle:
        samples = list(csv.DictReader(handle))
    assert [int(s["seed"]) for s in samples] == [r["seed"] for r in document["samples"]]
    assert float(samples[4]["frequency_error"]) == document["samples"][4]["compare"]["frequency"]["error"]


@pytest.mark.slow
def test_a_sample_rerun_alone_gives_the_same_numbers(tmp_path):
    # both through the fcp command, which runs BLAS single-threaded: the numbers are bit-identical
    # for the same fcp, numpy/BLAS and thread setting (a multi-threaded BLAS changes the last digits)
    spec = small_spec(tmp_path, repeats=1)
    done = fcp("campaign", spec, "--scheduler", "synchronous", "--out", tmp_path / "out")
    assert done.returncode == 0, done.stderr
    document = json.loads((tmp_path / "out" / "campaign.json").read_text(encoding="utf-8"))
    alone = fcp("campaign", spec, "--sample", 1)
    assert alone.returncode == 0, alone.stderr
    assert json.loads(alone.stdout) == document["samples"][1]


@pytest.mark.slow
def test_an_existing_dask_cluster_gives_the_same_numbers(small_run, tmp_path):
    # the cluster's worker is a thread of this process, which computed small_run too (same BLAS)
    distributed = pytest.importorskip("distributed")
    spec, _, document = small_run
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None,
                                  protocol="tcp", host="127.0.0.1") as cluster:
        done = fcp("campaign", spec, "--scheduler", cluster.scheduler_address, "--out", tmp_path / "on-cluster")
    assert done.returncode == 0, done.stderr
    assert "campaign [" not in done.stderr  # no progress bar when stderr is not a terminal
    again = json.loads((tmp_path / "on-cluster" / "campaign.json").read_text(encoding="utf-8"))
    assert again["samples"] == document["samples"]
    assert again["summary"] == document["summary"]
    assert "frequency           Hz" in done.stdout  # the readable table


@pytest.mark.slow
def test_an_unreachable_scheduler_is_one_message(tmp_path):
    spec = small_spec(tmp_path)
    done = fcp("campaign", spec, "--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "1", "--out", tmp_path / "x")
    assert done.returncode == 1
    assert done.stderr.startswith("--scheduler: cannot reach the Dask scheduler at tcp://127.0.0.1:9: ")
    assert not (tmp_path / "x").exists()


def test_a_failing_sample_is_reported_with_its_seed_and_the_others_kept(tmp_path):
    from fcp.campaign.cluster import run_campaign_command

    spec = small_spec(tmp_path, repeats=1)
    data = yaml.safe_load(spec.read_text(encoding="utf-8"))
    # half a bin off, the quantisation step is made negative: that sample's simulator refuses it
    data["set"]["simulation.execution.gyro_lsb"] = "vary.offset_bins * -2e-6"
    spec.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    out = tmp_path / "out"
    assert run_campaign_command(spec, out, "synchronous", None, None) == 1  # max_failed: 0
    document = json.loads((out / "campaign.json").read_text(encoding="utf-8"))
    ok, failed = document["samples"]
    assert ok["status"] == "ok" and ok["compare"]["frequency"]["estimate"] > 0
    assert failed["status"] == "failed"
    assert failed["seed"] == campaigns.sample_seed(20261215, 1)
    assert failed["message"].endswith("simulation of phase 'execution': gyro_lsb: expected a finite value >= 0, got -1e-06")
    rows = {(r["cell"], r["compare"]): r for r in document["summary"]}
    assert rows[(1, "frequency")]["failed"] == 1 and rows[(1, "frequency")]["n"] == 0
    assert rows[(0, "frequency")]["n"] == 1


@pytest.mark.slow
def test_the_command_names_the_failed_sample_and_how_to_rerun_it(tmp_path):
    spec = small_spec(tmp_path, repeats=1)
    data = yaml.safe_load(spec.read_text(encoding="utf-8"))
    data["set"]["simulation.execution.gyro_lsb"] = "vary.offset_bins * -2e-6"
    data["max_failed"] = 1
    spec.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    done = fcp("campaign", spec, "--scheduler", "synchronous", "--out", tmp_path / "out")
    assert done.returncode == 0, done.stderr  # one failure tolerated
    seed = campaigns.sample_seed(20261215, 1)
    assert f"FAILED sample 1 (cell 1, seed {seed}): " in done.stderr
    assert f"rerun one: fcp campaign {spec} --sample 1" in done.stderr
    alone = fcp("campaign", spec, "--sample", 1)
    assert alone.returncode == 1 and json.loads(alone.stdout)["status"] == "failed"


def _bad(tmp_path, text: str) -> str:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InvalidInput) as info:
        campaigns.load_campaign(path)
    return str(info.value).replace(str(path), "bad.yaml")


def test_spec_mistakes_are_located(tmp_path):
    message = _bad(tmp_path, """\
campaign: bad
procedure: FCP-AC0600
params: {mode: torsion, modee: x}
seed: 1
grid:
  noise: [1.0e-6]
set:
  simulation.execution.gyro_arww: 1.0
  simulation.execution.gyro_lsb: vary.nois
  params.rcs_orb_switched_on: steps.freq.frequencies[0]
compare:
  frequency:
    estimate: steps.fre.frequencies[0]
    truth: sim.execution.modess[0][0]
""")
    assert message.splitlines() == [
        "bad.yaml:3:25: params: FCP-AC0600 has no parameter 'modee' (did you mean 'mode'?)",
        "bad.yaml:8:3: set: simulator gyro_simulator.calibration_pass_tm of phase 'execution' has no input 'gyro_arww' "
        "(did you mean 'gyro_arw'?) (inputs: mode, h_rw_init, delta_h_rw, rcs_orb_on, seed, modes, gyro_read_out_noise, "
        "gyro_arw, gyro_lsb)",
        "bad.yaml:9:34: 'vary.nois': unknown variable 'vary.nois' (did you mean 'noise'?) (grid: or random:)",
        "bad.yaml:10:31: 'steps.freq.frequencies[0]': steps.* is known only after the dry run: set: takes vary, sc, sample",
        "bad.yaml:13:15: 'steps.fre.frequencies[0]': FCP-AC0600 has no step 'fre' (did you mean 'freq'?)",
        "bad.yaml:14:12: 'sim.execution.modess[0][0]': the simulator of phase 'execution' has no input 'modess' "
        "(did you mean 'modes'?)",
    ]


def test_schema_mistakes_through_the_command(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("campaign: bad\nprocedure: FCP-AC0600\nseed: -1\ncompare: {}\nrepeat: 3\n", encoding="utf-8")
    done = fcp("campaign", path)
    assert done.returncode == 1
    assert done.stderr.splitlines() == [
        f"{path}:3:7: seed: -1 is less than the minimum of 0",
        f"{path}:4:10: compare: {{}} should be non-empty",
        f"{path}:5:1: unknown key 'repeat' in the document; did you mean 'repeats'?",
    ]


def test_the_shipped_campaign_validates():
    campaign = campaigns.load_campaign(SHIPPED)
    assert campaign.size == 18 * 30
    assert campaigns.describe_sample(campaign, 539)["vary"]["offset_bins"] == 0.5


def test_other_commands_do_not_import_dask():
    probe = ("import sys; sys.argv = ['fcp', 'validate', 'procedures/rosetta/FCP-AC0600.yaml']\n"
             "from fcp.cli.app import main\ntry:\n    main()\nexcept SystemExit:\n    pass\n"
             "print(sorted(m for m in sys.modules if m.split('.')[0] in ('dask', 'distributed')))")
    done = subprocess.run([sys.executable, "-c", probe], cwd=REPO, capture_output=True, text=True)
    assert done.stdout.splitlines()[-1] == "[]"


pexpect = pytest.importorskip("pexpect")


def _spawn(args, cwd):
    env = {**os.environ, "NO_COLOR": "1"}
    return pexpect.spawn(FCP, [str(a) for a in args], cwd=str(cwd), env=env, encoding="utf-8", timeout=120,
                         dimensions=(50, 200))


@pytest.mark.slow
def test_progress_bar_on_a_terminal(tmp_path):
    spec = small_spec(tmp_path, repeats=1)
    child = _spawn(["campaign", spec, "--scheduler", "synchronous", "--out", tmp_path / "out"], tmp_path)
    child.expect_exact("  campaign [" + "." * 30 + "] 0/2 samples")
    child.expect_exact("1/2 samples")
    child.expect_exact("] 2/2 samples")
    child.expect_exact("campaign FCP-AC0600-crlb: 2 samples")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0


@pytest.mark.slow
def test_ctrl_c_cancels_the_local_cluster_cleanly(tmp_path):
    spec = small_spec(tmp_path, repeats=200)
    out = tmp_path / "out"
    child = _spawn(["campaign", spec, "--workers", "1", "--out", out], tmp_path)
    child.expect_exact("1/400 samples")  # the local cluster of worker processes is running samples
    child.sendintr()
    child.expect_exact("fcp: interrupted by SIGINT")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 130
    assert not out.exists() and not any(tmp_path.glob(".out.partial-*"))


_HOLD_SPEC = """\
campaign: hold
procedure: FCP-AC0600
params: {mode: torsion}
seed: 1
grid:
  dh: [2.0, 9.0]
set:
  params.delta_h_sc: "[0, vary.dh, 0]"
compare:
  f:
    estimate: steps.freq.frequencies[0]
    truth: 0.55
"""


@pytest.mark.slow
def test_a_sample_stopped_by_a_hold_check_is_a_failed_sample(tmp_path):
    path = tmp_path / "hold.yaml"
    path.write_text(_HOLD_SPEC, encoding="utf-8")
    record = campaigns.run_sample(path, 1)
    assert record["status"] == "failed"
    assert record["message"] == ("stopped by hold check 'one_offloading_cycle' (Every |delta H_RW| within the one-cycle "
                                 "limit): value 9.0, limit le 2.0")
    assert campaigns.run_sample(path, 0)["status"] == "ok"


def test_waivers_of_the_spec_are_checked_against_the_procedure(tmp_path):
    message = _bad(tmp_path, _HOLD_SPEC + "waive: {one_offloading_cycl: sensitivity beyond the limit}\n")
    assert message == ("bad.yaml:13:8: waive: no check 'one_offloading_cycl' in FCP-AC0600 (did you mean "
                       "'one_offloading_cycle'?); checks that can be waived: one_offloading_cycle, h_ref_in_range, "
                       "wol_entered, wol_exited, rcs_orb_on, f1_in_predicted_range, f2_in_predicted_range, "
                       "damping_order_of_magnitude")


def test_a_campaign_too_large_is_refused_before_anything_is_built(tmp_path):
    values = "[" + ", ".join(str(k) for k in range(1000)) + "]"
    message = _bad(tmp_path, f"""\
campaign: huge
procedure: FCP-AC0600
params: {{mode: torsion}}
seed: 1
repeats: 2
grid:
  a: {values}
  b: {values}
compare:
  f:
    estimate: steps.freq.frequencies[0]
    truth: 0.55
""")
    assert message == "bad.yaml:5:10: the campaign has 2000000 samples: at most 1,000,000 (fewer grid values or repeats)"


# -- RO-MMT-TN-2180 Table 13.4-2 with FCP-AC0044 (issue 11) -----------------------------------------------
INERTIA_SPEC = REPO / "campaigns" / "FCP-AC0044-table-13.4-2.yaml"


@pytest.mark.slow
def test_table_13_4_2_campaign_reproduces_the_seeds_trends(tmp_path):
    """The shipped inertia campaign, 3 samples per run instead of 20: the direction of each trend of
    Table 13.4-2 that the slew simulator models (errors of the FCP-AC0044 estimate against the
    simulated truth)."""
    from fcp.campaign.cluster import run_campaign_command

    spec = yaml.safe_load(INERTIA_SPEC.read_text(encoding="utf-8"))
    spec["repeats"] = 3
    spec["procedure"] = str(REPO / "procedures" / "rosetta" / "FCP-AC0044.yaml")
    path = tmp_path / "inertia.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False), encoding="utf-8")
    assert run_campaign_command(path, tmp_path / "out", "synchronous", None, None) == 0
    document = json.loads((tmp_path / "out" / "campaign.json").read_text(encoding="utf-8"))
    assert all(r["status"] == "ok" for r in document["samples"])
    by = {(r["vary"]["run"], r["compare"]): r for r in document["summary"]}
    j22 = {run: by[(run, "j22")]["rms"] for run in (1, 3, 4, 5, 6)}
    # run 3 (SADE off) better on J22, run 4 (SADE unlimited: level 4/5 oscillations about Y) much worse
    assert j22[3] < j22[1] < j22[4] and j22[4] > 1.0 > j22[1]
    # run 6: a lower slew rate about Y, a larger J22 error
    assert j22[6] > j22[1]
    # run 5: the worst-case gyro configuration (x4 on sigma) widens the spread of the estimate
    # (J22's is set by the arrays' motion about Y, the same in both runs)
    terms = ("j11", "j33", "j12", "j13", "j23")
    assert sum(by[(5, t)]["std"] / by[(1, t)]["std"] for t in terms) / len(terms) > 1.5
    # every run keeps the diagonal within the 3 % requirement except where the seed exceeds it
    for run in (1, 3, 5, 6):
        assert max(by[(run, t)]["max_abs"] for t in ("j11", "j22", "j33")) < 3.0
