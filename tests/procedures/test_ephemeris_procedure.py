"""FCP-AC0172: Earth/Sun->S/C positions (DE421) -> segments -> TC(172,97), checked by decoding the
uploaded words and comparing the directions they give with the positions at every sample."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fcp.algorithms import ephemerides
from fcp.algorithms.chebyshev import Segment, evaluate_segment
from fcp.algorithms.mil1750a import decode1750

from tests.conftest import REPO

AC0172 = REPO / "procedures" / "rosetta" / "FCP-AC0172.yaml"
BASE = ["--param", "start_utc=2004-06-01T00:00:00Z", "--param", "obt_at_start=8000000", "--param", "t_upload=7990000"]
ELEMENTS = dict(a_km=2.0e8, e=0.25, i_rad=math.radians(0.5), raan_rad=math.radians(40.0), argp_rad=math.radians(60.0),
                mean_anomaly_rad=math.radians(10.0), epoch_utc="2004-03-02T07:17:44Z")


def _segments(stack: dict) -> list[Segment]:
    (tc,) = stack["commands"]
    assert tc["service"] == {"type": 172, "subtype": 97}
    p = {x["name"]: x for x in tc["parameters"]}
    out = []
    for i in range(p["nb_segments"]["value"]):
        degree = int(p["deg_earth"]["value"][i])
        assert degree == p["deg_sun"]["value"][i]
        names = [f"coeff_{b}_to_sc_pos_{a}" for b in ("earth", "sun") for a in "xyz"]
        coefficients = np.array([[decode1750(w) for w in p[n]["raw"][i][: degree + 1]] for n in names])
        out.append(Segment(float(p["segment_start_time"]["raw"][i]), float(p["segment_end_time"]["raw"][i]),
                           degree, coefficients, {}))
    return out


def _worst_direction_errors(segments, arc, obt0):
    times = obt0 + arc.offsets
    worst = np.zeros(2)
    for seg in segments:
        inside = (times >= seg.start) & (times <= seg.end)
        fitted = evaluate_segment(seg, times[inside])
        for k, cols in enumerate((slice(0, 3), slice(3, 6))):
            a, b = fitted[:, cols], arc.values[inside][:, cols]
            cos = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
            worst[k] = max(worst[k], float(np.max(np.arccos(np.clip(cos, -1, 1)))))
    return worst


@pytest.mark.parametrize("days", [14, 120])
def test_uploaded_ephemerides_meet_the_direction_thresholds(invoke, tmp_path, days):
    result = invoke("dry-run", AC0172, "--param", "source=keplerian", "--param", f"duration={days}", *BASE, "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    segments = _segments(json.loads((tmp_path / "run" / "tc_stack.json").read_text()))
    assert segments[0].start == 8000000.0 and segments[-1].end == 8000000.0 + days * 86400
    assert all(a.end == b.start for a, b in zip(segments, segments[1:]))
    arc = ephemerides.keplerian_arc(**ELEMENTS, start_utc="2004-06-01T00:00:00Z", duration_s=days * 86400.0, step_s=3600.0)
    assert np.all(_worst_direction_errors(segments, arc, 8000000.0) <= math.radians(0.01))
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    accuracy = {c["id"]: c for c in report["checks"]}
    assert accuracy["earth_direction_accuracy"]["limit"] == 0.01 and accuracy["sun_direction_accuracy"]["status"] == "passed"


def test_trajectory_file_gives_the_same_upload(invoke, tmp_path):
    arc = ephemerides.keplerian_arc(**ELEMENTS, start_utc="2004-06-01T00:00:00Z", duration_s=14 * 86400.0, step_s=3600.0)
    sc = ephemerides.keplerian_positions(ephemerides.KeplerianElements(
        ELEMENTS["a_km"], ELEMENTS["e"], ELEMENTS["i_rad"], ELEMENTS["raan_rad"], ELEMENTS["argp_rad"],
        ELEMENTS["mean_anomaly_rad"], ephemerides.utc_to_tdb_seconds(ELEMENTS["epoch_utc"])), arc.tdb_s)
    path = tmp_path / "trajectory.csv"
    path.write_text("tdb_s,x_km,y_km,z_km\n" + "".join(f"{float(t)!r},{float(x)!r},{float(y)!r},{float(z)!r}\n" for t, (x, y, z) in zip(arc.tdb_s, sc)))
    from_file = invoke("dry-run", AC0172, "--param", "source=file", "--param", f"trajectory_file={path}", *BASE, "--out", tmp_path / "f")
    assert from_file.exit_code == 0, from_file.output
    keplerian = invoke("dry-run", AC0172, "--param", "source=keplerian", *BASE, "--out", tmp_path / "k")
    assert keplerian.exit_code == 0
    commands = [json.loads((tmp_path / f / "tc_stack.json").read_text())["commands"] for f in ("f", "k")]
    assert commands[0] == commands[1]


def test_trajectory_file_off_the_grid_is_refused(invoke, tmp_path):
    path = tmp_path / "trajectory.csv"
    path.write_text("utc,x_km,y_km,z_km\n2004-06-01T00:00:00Z,1.5e8,0,0\n2004-06-01T00:30:00Z,1.5e8,1e5,0\n")
    result = invoke("dry-run", AC0172, "--param", "source=file", "--param", f"trajectory_file={path}", *BASE, "--out", tmp_path / "run")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert "no position at the arc date 3600 s after 2004-06-01T00:00:00.000Z" in result.output
    assert "fcp does not interpolate trajectory CSV files" in result.output
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("duration_days, step_s, samples, coarsest_step_s, longest_s", [
    ("1e6", "1", "86400000001", 144001, "599999"),          # 614 PiB before the bound (exit 70)
    ("3652.5", "60", "5259601", 526, "3.59999e+07"),   # 10 years at 60 s: 40 s and 4.2 GB before
])
def test_arc_sample_count_is_bounded_before_allocating(invoke, tmp_path, duration_days, step_s, samples, coarsest_step_s, longest_s):
    result = invoke("dry-run", AC0172, "--param", "source=keplerian", "--param", f"duration={duration_days}",
                    "--param", f"step={step_s}", *BASE, "--out", tmp_path / "run")
    assert result.exit_code == 1
    duration_s = float(duration_days) * 86400
    assert result.output == (
        f"{AC0172}:86: step 'keplerian' (ephemerides.keplerian_arc): the arc of {duration_s:g} s at {step_s} s gives "
        f"{samples} samples, more than the 600000 an arc may hold (a year at 60 s is 525601): coarsen the step to "
        f"at least {coarsest_step_s} s or shorten the arc to at most {longest_s} s\n")
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("kind", ["fifo", "device"])
def test_trajectory_file_that_is_not_a_regular_file_is_refused(invoke, tmp_path, kind):
    import os

    if kind == "fifo":
        path = tmp_path / "trajectory.csv"
        os.mkfifo(path)
        what = "a FIFO (named pipe)"
    else:
        path, what = "/dev/zero", "a device or special file"
    result = invoke("dry-run", AC0172, "--param", "source=file", "--param", f"trajectory_file={path}", *BASE, "--out", tmp_path / "run")
    assert result.exit_code == 1
    assert result.output == (
        f"{AC0172}:101: step 'file' (ephemerides.trajectory_arc): {path}: expected a regular trajectory file (CSV or CCSDS OEM), "
        f"got {what} (give the path of the file)\n")
