"""TM as CCSDS space packets (engine/tm/packets.py) and packet-structured CSV, with the fine datation of
RO-MMT-TN-2180 §15 (engine/tm/datation.py): packets written here with struct per CCSDS 133.0-B (not with
the library fcp reads them with) and read back through fcp, in process and as `fcp run`.

The truth: the calibration pass TM of FCP-AC0600 simulated at 8 Hz.  Packet n of YAC00001 holds
the eight rate samples of 1 Hz cycle n (TIME_DP^n = the date of the first), the 1 Hz parameters
recopied at the 8th cycle, and a header dated TIME_DP^(n+1).COARSE + timer B + jitter (§15.1).
Read with the fine datation, the rates come back at their true dates; dated by the header they
could not even be read (eight samples at one date)."""
from __future__ import annotations

import json
import re
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fcp.algorithms import gyro_simulator
from fcp.algorithms.datation import acquisition_minus_header, header_difference_bounds
from fcp.errors import TelemetryError
from fcp.language.mission import load_mission
from fcp.tm.packets import LivePackets, read_tm_file
from fcp.tm.telemetry import Telemetry, write_tm_csv
from fcp.tm.csv_reader import read_tm_csv
from fcp.language.timebase import OBT, TimePoint

from tests.conftest import AC0600, AC0600_TCS, H_RW_INIT, REPO

FCP = str(Path(sys.executable).with_name("fcp"))
ROSETTA = load_mission((REPO / "procedures" / "rosetta").resolve())
APID = 961  # YAC00001 in procedures/rosetta/packets.yaml
PHASE_CODES = {"SHM_EPP": 0, "SHM_WOLP": 1, "GSEP": 2, "WOLP": 3, "WDP": 4, "GSP": 5, "FPAP": 6}
JITTER_S = 0.0123  # the TM building delay of every packet here (< 50 ms)
TIMER_B_S = 0.125  # packets built in the 2nd 8 Hz cycle of the next 1 Hz cycle, as in the seed's table
PACKET_BYTES = 6 + 10 + 6 + 3 * 8 * 8 + 2 + 6


def _cuc(t: float) -> tuple[int, int]:
    coarse = int(np.floor(t))
    return coarse, int(round((t - coarse) * 65536))


def ccsds_packet(apid: int, count: int, body: bytes, version: int = 0, kind: int = 0, secondary: int = 1,
                 flags: int = 0b11) -> bytes:
    """A space packet per CCSDS 133.0-B-2 §4.1: the 6-byte primary header (version 3 bits, type,
    secondary header flag, APID 11 bits; sequence flags 2 bits, count 14 bits; data length - 1)."""
    word0 = (version << 13) | (kind << 12) | (secondary << 11) | apid
    word1 = (flags << 14) | (count % 2**14)
    return struct.pack(">HHH", word0, word1, len(body) - 1) + body


def yac00001(count: int, header_obt: float, time_dp: float, rates, phase: str, rcs: str, h_rw, apid: int = APID) -> bytes:
    """User data as procedures/rosetta/packets.yaml lays it out."""
    body = struct.pack(">BBBB", 0x10, 3, 25, 0) + struct.pack(">IH", *_cuc(header_obt))
    body += struct.pack(">IH", *_cuc(time_dp))
    for axis in rates:
        body += struct.pack(">8d", *axis)
    body += struct.pack(">BB", PHASE_CODES[phase], 1 if rcs == "ON" else 0)
    body += struct.pack(">3h", *[int(round(h * 1000)) for h in h_rw])
    return ccsds_packet(apid, count, body)


def pass_channels(seed: int = 3) -> dict:
    before = gyro_simulator.simulate_pre_pass_tm(H_RW_INIT, t_end=1190.0 - 0.125, duration=30.0, seed=seed)
    during = gyro_simulator.simulate_calibration_tm("out_of_plane", H_RW_INIT, (0.82, 0.0, -0.82), seed=seed + 1)
    merged = {k: np.concatenate([before[k], during[k]]) for k in during}
    merged["h_rw"] = np.column_stack([merged["h_rw_a"], merged["h_rw_b"], merged["h_rw_c"]])
    merged["h_rw"] = np.round(merged["h_rw"] * 1000) * 0.001  # the packets' 1 mN.m.s counts, as fcp scales them
    return merged


def packets_of(ch: dict, skip: tuple[int, ...] = ()) -> tuple[bytes, dict]:
    """Packets of the 8 Hz channels (every full 1 Hz cycle) and the truth they hold: the rates at
    their acquisition dates, the 1 Hz parameters at their header dates."""
    n = ch["obt"].size // 8
    out, count = [], 0
    truth = {"header": [], "time_dp": [], "sample_t": [], "phase": [], "rcs": [], "h_rw": [], "rates": []}
    for p in range(n):
        i = slice(8 * p, 8 * p + 8)
        time_dp = float(ch["obt"][8 * p])
        header = np.floor(time_dp + 1.0) + TIMER_B_S + JITTER_S
        rates = [ch[c][i] for c in ("rate_x", "rate_y", "rate_z")]
        last = 8 * p + 7  # the 1 Hz parameters are recopied at the end of the 8th cycle
        packet = yac00001(count, header, time_dp, rates, str(ch["aocms_phase"][last]), str(ch["rcs_orb"][last]), ch["h_rw"][last])
        count += 1
        if p in skip:
            continue
        out.append(packet)
        truth["header"].append(_cuc(header)[0] + _cuc(header)[1] / 65536)
        truth["time_dp"].append(time_dp)
        truth["sample_t"].append(ch["obt"][i])
        truth["phase"].append(str(ch["aocms_phase"][last]))
        truth["rcs"].append(str(ch["rcs_orb"][last]))
        truth["h_rw"].append(ch["h_rw"][last])
        truth["rates"].append(np.column_stack(rates))
    return b"".join(out), {k: np.array(v) if k not in ("phase", "rcs") else v for k, v in truth.items()}


def truth_csv(path: Path, truth: dict) -> Path:
    """The same TM as a plain CSV at the true dates: rates at their acquisition dates, the 1 Hz
    parameters at their packet header dates (what the fine datation must give)."""
    t_rates = truth["sample_t"].ravel()
    rates = truth["rates"].reshape(-1, 3)
    t = np.concatenate([t_rates, truth["header"]])
    order = np.argsort(t, kind="stable")
    n_r = t_rates.size
    cols = {}
    for j, m in enumerate(("NACW0P00", "NACW0P01", "NACW0P02")):
        cols[m] = np.concatenate([rates[:, j], np.full(len(truth["header"]), np.nan)])[order]
    for j, m in enumerate(("NACW0G06", "NACW0G0I", "NACW0G0U")):
        cols[m] = np.concatenate([np.full(n_r, np.nan), truth["h_rw"][:, j]])[order]
    for m, key in (("AOCMS_PHASE", "phase"), ("RCS_ORB_STATUS", "rcs")):
        cols[m] = np.concatenate([np.full(n_r, "", dtype=object), np.array(truth[key], dtype=object)])[order]
    write_tm_csv(path, OBT, t[order], cols)
    # write_tm_csv writes NaN as 'nan': here the cell is "not sampled", i.e. empty
    text = path.read_text().replace(",nan", ",")
    path.write_text(text)
    return path


def tc_history_csv(path: Path, ch: dict) -> Path:
    """The ground's TC history (not in the AOCMS packets): the pass TCs, one per second."""
    start = 1190.0
    rows = ["obt,TCH_RELEASED,TC_ACCEPTED"]
    for k, tc in enumerate(AC0600_TCS):
        rows.append(f"{start + k!r},{tc},")
        rows.append(f"{start + k + 0.25!r},,{tc}")
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.fixture(scope="module")
def channels():
    return pass_channels()


def _read(tmp_path: Path, data: bytes, name: str = "pass.bin"):
    path = tmp_path / name
    path.write_bytes(data)
    return read_tm_file(path, ROSETTA, name)


# -- reading packets back ------------------------------------------------------------------------
def test_packets_read_back_with_each_rate_sample_at_its_acquisition_date(tmp_path, channels):
    data, truth = packets_of(channels)
    tm_file = _read(tmp_path, data)
    tm = Telemetry([tm_file])
    rate = tm_file.columns["NACW0P01"]
    assert np.array_equal(tm_file.times[rate.present], truth["sample_t"].ravel())  # TIME_DP + (k-1) 0.125 s
    assert np.array_equal(rate.values[rate.present], truth["rates"][:, :, 1].ravel())
    phase = tm.snapshot("AOCMS_PHASE", "first")
    assert phase.time.seconds == truth["header"][0] and phase.value == truth["phase"][0] and phase.line == 1
    assert tm_file.columns["NACW0G0U"].values[tm_file.columns["NACW0G0U"].present].tolist() == pytest.approx(truth["h_rw"][:, 2].tolist(), abs=1e-12)
    # an 8 Hz window across many packets: every sample, no gap, no duplicate date
    window = tm.window("NACW0P02", TimePoint(1200.0, OBT), 100.0, 8.0)
    assert window.times.size == 801 and np.allclose(np.diff(window.times), 0.125, atol=1e-9, rtol=0)
    assert (window.first_line, window.last_line) == (41, 141)  # packets (from 1) of 1200.0 s and 1300.0 s
    assert tm_file.provenance()["fine_datation"]["dated_per_sample"] == ["NACW0P00", "NACW0P01", "NACW0P02"]
    # the header is not the acquisition date: sample 8 is (k-9)*0.125 + PRECISION^(n+1) - timer B - jitter
    # from it (here PRECISION = 0.875 s: 0.61 s after the header), within the bounds of §15.1
    difference = truth["sample_t"][:, -1] - truth["header"]
    expected = acquisition_minus_header(8, (truth["time_dp"] + 1.0) % 1.0, TIMER_B_S, JITTER_S)
    assert difference == pytest.approx(expected, abs=2**-16)
    low, high = header_difference_bounds(8)
    assert np.all((low <= difference) & (difference < high))


def test_packets_and_packet_structured_csv_read_the_same(tmp_path, channels):
    data, truth = packets_of(channels)
    from_packets = _read(tmp_path, data)
    rows = ["obt,NAWD0500,NAWD0501," + ",".join(f"NACW0P0{a}[{k}]" for a in range(3) for k in range(1, 9))
            + ",AOCMS_PHASE,NACW0G06,NACW0G0I,NACW0G0U"]
    for p in range(len(truth["header"])):
        c, f = _cuc(truth["time_dp"][p])
        rates = truth["rates"][p]
        rows.append(",".join([repr(float(truth["header"][p])), str(c), str(f)]
                             + [repr(float(rates[k, a])) for a in range(3) for k in range(8)]
                             + [truth["phase"][p]] + [repr(float(h)) for h in truth["h_rw"][p]]))
    csv_path = tmp_path / "pass.csv"
    csv_path.write_text("\n".join(rows) + "\n")
    from_csv = read_tm_csv(csv_path, ROSETTA.tm, "pass.csv")
    assert np.array_equal(from_csv.times, from_packets.times)
    for m in ("NACW0P00", "NACW0P01", "NACW0P02", "NACW0G06", "AOCMS_PHASE"):
        a, b = from_csv.columns[m], from_packets.columns[m]
        assert np.array_equal(a.present, b.present), m
        assert [repr(v) for v in a.values[a.present]] == [repr(v) for v in b.values[b.present]], m
    assert from_csv.lines[from_csv.columns["NACW0P00"].present][:9].tolist() == [2] * 8 + [3]


@pytest.mark.slow
def test_fcp_run_on_packets_gives_what_the_truth_dated_csv_gives(tmp_path, channels):
    """The round trip through the real CLI: `fcp run FCP-AC0600 --tm pass.bin --tm tch.csv` (the
    packets and the ground's TC history) estimates what the run on the same TM at its true dates
    estimates, to the last bit."""
    data, truth = packets_of(channels)
    (tmp_path / "pass.bin").write_bytes(data)
    truth_csv(tmp_path / "truth.csv", truth)
    tc_history_csv(tmp_path / "tch.csv", channels)
    env = {"FCP_ARCHIVE": str(tmp_path / "archive.sqlite"), "PATH": "/usr/bin:/bin"}
    reports = {}
    for name, tm in (("packets", "pass.bin"), ("truth", "truth.csv")):
        done = subprocess.run([FCP, "run", "--allow-unapproved", str(AC0600), "--param", "mode=out_of_plane",
                               "--tm", tm, "--tm", "tch.csv", "--out", name], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout + done.stderr
        assert "ccsdspy" not in done.stderr  # the library's own log lines stay out of an operator's terminal
        reports[name] = json.loads((tmp_path / name / "report.json").read_text())
    packets, csv = reports["packets"], reports["truth"]
    for step in ("freq", "damping"):
        a = next(s for s in packets["steps"] if s["id"] == step)["outputs"]
        b = next(s for s in csv["steps"] if s["id"] == step)["outputs"]
        assert a == b, step
    window, same = packets["telemetry"]["items"]["rate"], csv["telemetry"]["items"]["rate"]
    assert window["file"] == "pass.bin" and same["file"] == "truth.csv"
    assert (window["start"], window["end"], window["samples"]) == (same["start"], same["end"], same["samples"])
    # the window starts 10 s after the WOL entry seen in its packet (header date), between two
    # samples: its first sample is on the 8 Hz grid of the acquisition dates, not of the headers
    assert window["samples"] == 800
    assert (window["start"]["seconds"] - truth["time_dp"][0]) % 0.125 == pytest.approx(0.0, abs=1e-9)
    assert window["lines"] == [int(np.searchsorted(truth["time_dp"], window["start"]["seconds"], side="right")),
                               int(np.searchsorted(truth["time_dp"], window["end"]["seconds"], side="right"))]


# -- bad packet files: one message with the packet and its byte offset, no partial output -----------
def test_truncated_packet(tmp_path, channels):
    data, _ = packets_of(channels)
    cut = data[:3 * PACKET_BYTES + 100]
    with pytest.raises(TelemetryError) as info:
        _read(tmp_path, cut)
    assert str(info.value) == (f"pass.bin: packet 4 (byte offset {3 * PACKET_BYTES}), APID 961 (YAC00001) is truncated: its header "
                               f"says {PACKET_BYTES} bytes, the file ends after 100 (the file was cut: export it again)")
    with pytest.raises(TelemetryError) as info:
        _read(tmp_path, data[:2 * PACKET_BYTES + 4])
    assert str(info.value) == (f"pass.bin: packet 3 (byte offset {2 * PACKET_BYTES}) is truncated: 4 byte(s) left, fewer than the 6 "
                               "of a CCSDS primary header (the file was cut: export it again)")


def test_wrong_apid_and_bad_length(tmp_path, channels):
    data, _ = packets_of(channels)
    stray = yac00001(7, 1200.135, 1199.0, [[0.0] * 8] * 3, "GSEP", "ON", (0, 0, 0), apid=1000)
    with pytest.raises(TelemetryError) as info:
        _read(tmp_path, data[:2 * PACKET_BYTES] + stray + data[2 * PACKET_BYTES:])
    assert str(info.value) == (f"pass.bin: packet 3 (byte offset {2 * PACKET_BYTES}): APID 1000 has no layout in packets.yaml "
                               "(known: 961 (YAC00001), 962 (TC_ACCEPTANCE), 2000 (TC_HISTORY)): wrong APID, or a packet the mission database does not describe yet")
    short = ccsds_packet(APID, 2, b"\x00" * 40)
    with pytest.raises(TelemetryError) as info:
        _read(tmp_path, data[:PACKET_BYTES] + short + data[PACKET_BYTES:])
    assert str(info.value) == (f"pass.bin: packet 2 (byte offset {PACKET_BYTES}), APID 961 (YAC00001): bad length, the packet "
                               f"length field says 46 bytes, the layout is {PACKET_BYTES} bytes")
    telecommand = ccsds_packet(APID, 2, b"\x00" * (PACKET_BYTES - 6), kind=1)
    with pytest.raises(TelemetryError, match=re.escape("pass.bin: packet 1 (byte offset 0): APID 961 is a telecommand packet (type 1), not TM")):
        _read(tmp_path, telecommand + data)
    with pytest.raises(TelemetryError, match=re.escape("pass.bin: packet 1 (byte offset 0): CCSDS version 3, expected 0")):
        _read(tmp_path, b"\x60" + data[1:])


@pytest.mark.slow
def test_a_bad_packet_file_leaves_no_run_folder(tmp_path, channels):
    data, _ = packets_of(channels)
    (tmp_path / "pass.bin").write_bytes(data[:-10])
    tc_history_csv(tmp_path / "tch.csv", channels)
    done = subprocess.run([FCP, "dry-run", str(AC0600), "--param", "mode=out_of_plane",
                           "--tm", "pass.bin", "--tm", "tch.csv", "--out", "run"], cwd=tmp_path,
                          env={"FCP_ARCHIVE": str(tmp_path / "a.sqlite"), "PATH": "/usr/bin:/bin"},
                          capture_output=True, text=True, timeout=300)
    n = len(data) // PACKET_BYTES
    assert done.returncode == 1
    assert done.stderr.strip() == (f"pass.bin: packet {n} (byte offset {(n - 1) * PACKET_BYTES}), APID 961 (YAC00001) is truncated: "
                                   f"its header says {PACKET_BYTES} bytes, the file ends after {PACKET_BYTES - 10} (the file was cut: export it again)")
    assert not (tmp_path / "run").exists()


def test_sequence_count_gaps_are_tm_gaps_named_with_their_packet(tmp_path, channels):
    data, truth = packets_of(channels, skip=(50, 51))
    tm_file = _read(tmp_path, data)
    assert tm_file.sequence_gaps == ((51, 50 * PACKET_BYTES, 961, 49, 52),)
    assert tm_file.provenance()["sequence_gaps"] == [{"packet": 51, "byte_offset": 50 * PACKET_BYTES, "apid": 961,
                                                      "count_before": 49, "count": 52}]
    tm = Telemetry([tm_file])
    tm.window("NACW0P02", TimePoint(1160.0, OBT), 40.0, 8.0)  # before the gap: fine
    with pytest.raises(TelemetryError) as info:
        tm.window("NACW0P02", TimePoint(1200.0, OBT), 20.0, 8.0)
    assert str(info.value) == (
        f"pass.bin: packet 51 (byte offset {50 * PACKET_BYTES}): NACW0P02 window OBT 1200.000 s + 20 s: gap of 2.125 s after "
        "OBT 1209.750 s (expected a sample every 0.125 s at 8 Hz): the TM has missing samples (sequence count of APID 961 "
        f"jumps from 49 to 52 at packet 51 (byte offset {50 * PACKET_BYTES}): 2 packet(s) lost)")


def test_packet_csv_errors_name_line_and_column(tmp_path):
    header = "obt,NAWD0500,NAWD0501," + ",".join(f"NACW0P00[{k}]" for k in range(1, 9))
    row = "1.135,0,10810," + ",".join(["1e-4"] * 8)
    path = tmp_path / "p.csv"
    path.write_text(header.replace(",NACW0P00[8]", "") + "\n" + row[:row.rindex(",")] + "\n")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(path, ROSETTA.tm, "p.csv")
    assert str(info.value) == ("p.csv:1:23: NACW0P00 has 8 samples per packet: the columns NACW0P00[8] are missing "
                               "(give NACW0P00[1] .. NACW0P00[8])")
    path.write_text(header.replace("NAWD0501,", "") + "\n" + row.replace(",10810", "") + "\n")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(path, ROSETTA.tm, "p.csv")
    assert str(info.value) == ("p.csv:1:14: sample columns (NACW0P00) are dated from TIME_DP.CURRENT_FINE_OBT: the column "
                               "NAWD0501 (TIME_DP.CURRENT_FINE_OBT.PRECISION) is missing (seed 000 §15.1)")
    path.write_text(header + "\n" + row.replace(",10810", ",70000") + "\n")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(path, ROSETTA.tm, "p.csv")
    assert str(info.value) == "p.csv:2: NAWD0501 at OBT 1.135 s is 70000: expected counts of 2^-16 s, 0..65535"
    path.write_text(header + "\n" + row + "\n" + row.replace("1.135,", "2.135,") + "\n")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(path, ROSETTA.tm, "p.csv")
    assert str(info.value) == ("p.csv:3: NACW0P00: the samples of the packet at OBT 2.135 s (TIME_DP 0.164948 s) are not after "
                               "those of line 2 (TIME_DP 0.164948 s): TIME_DP.CURRENT_FINE_OBT must advance by about 1 s per packet")
    path.write_text(header + "\n" + row.replace("1.135,0,10810", "1.135,,") + "\n")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(path, ROSETTA.tm, "p.csv")
    assert str(info.value) == ("p.csv:2: the packet at OBT 1.135 s has samples of NACW0P00 but no NAWD0500: its samples cannot be "
                               "dated (seed 000 §15)")


def test_a_live_packet_file_is_read_packet_by_packet(tmp_path, channels):
    data, truth = packets_of(channels)
    path = tmp_path / "live.bin"
    live = LivePackets(path, ROSETTA, "live.bin")
    assert live.poll() is None  # not there yet
    path.write_bytes(data[:PACKET_BYTES * 3 + 17])  # three packets and the start of a fourth
    tm = live.poll()
    assert tm.files[0].columns["NACW0P00"].present.sum() == 24
    with open(path, "ab") as handle:
        handle.write(data[PACKET_BYTES * 3 + 17:PACKET_BYTES * 5])
    tm = live.poll()
    assert tm.files[0].columns["NACW0P00"].present.sum() == 40
    assert tm.snapshot("AOCMS_PHASE").time.seconds == truth["header"][4]
    path.write_bytes(data[:PACKET_BYTES])
    with pytest.raises(TelemetryError, match="the TM packet file was truncated while being followed"):
        live.poll()


def _mission_copy(tmp_path: Path, edit_packets=None, edit_tm=None) -> Path:
    import shutil

    folder = tmp_path / "rosetta"
    shutil.copytree(REPO / "procedures" / "rosetta", folder)
    for name, edit in (("packets.yaml", edit_packets), ("tm.yaml", edit_tm)):
        if edit:
            path = folder / name
            path.write_text(edit(path.read_text()))
    return folder


def test_packet_layout_mistakes_are_reported_with_file_and_line(tmp_path):
    from fcp.errors import InvalidInput

    def edit(text):
        text = text.replace("{mnemonic: NACW0P01, type: float, bits: 64, samples: 8}", "{mnemonic: NACW0P01, type: float, bits: 64}")
        text = text.replace("mnemonic: NACW0G0U, type: int, bits: 16", "mnemonic: NACW0G0X, type: int, bits: 16")
        return text.replace("{mnemonic: NAWD0501, type: uint, bits: 16}", "{mnemonic: NAWD0501, type: float, bits: 16}")

    folder = _mission_copy(tmp_path, edit_packets=edit)
    with pytest.raises(InvalidInput) as info:
        load_mission(folder)
    text = (folder / "packets.yaml").read_text().splitlines()

    def at(key: str, what: str) -> str:  # line:col of ``what`` on the line of field ``key``
        i = next(i for i, t in enumerate(text) if f"mnemonic: {key}" in t)
        return f"{i + 1}:{text[i].index(what) + 1}"

    assert [str(p) for p in info.value.problems] == [
        f"{folder}/packets.yaml:{at('NAWD0501', '16}')}: an IEEE 754 float field has 32 or 64 bits, found 16",
        f"{folder}/packets.yaml:{at('NACW0P01', '{')}: YAC00001: NACW0P01 has 1 sample(s) here but samples_per_packet: 8 in tm.yaml",
        f"{folder}/packets.yaml:{at('NACW0G0X', 'NACW0G0X')}: YAC00001: NACW0G0X is not a mnemonic of tm.yaml",
    ]


def test_tm_database_datation_declarations_are_checked(tmp_path):
    from fcp.errors import InvalidInput

    folder = _mission_copy(tmp_path, edit_tm=lambda t: t.replace("    datation: time_dp_precision\n", ""))
    (folder / "packets.yaml").unlink()
    with pytest.raises(InvalidInput) as info:
        load_mission(folder)
    assert [p.message for p in info.value.problems] == [
        "NACW0P00: its samples are dated from TIME_DP.CURRENT_FINE_OBT, but no mnemonic has datation: time_dp_precision "
        "(seed 000 §15: NAWD0500 and NAWD0501)"]


@pytest.mark.slow
def test_replay_writes_packets_that_execute_follows_live(tmp_path):
    """fcp replay --out live.bin writes the dry run's simulated TM as YAC00001 packets, each when
    its header date has come; fcp execute --tm-live live.bin follows the growing packet file and
    judges every verifier on it (the TC history and the acceptance reports travel as packets of
    their own, TC_HISTORY and TC_ACCEPTANCE)."""
    from tests.operations.test_execute import events, replay_and_execute

    live = tmp_path / "live.bin"
    result, replay_err = replay_and_execute(tmp_path, live)
    assert "not replayed" not in replay_err  # the TC history and acceptance reports are packets too
    assert result.returncode == 0, result.stdout + result.stderr
    assert re.search(r"RELEASED ZAC20035 at OBT 1190\.000 s \(TC history TCH_RELEASED, \S*live\.bin:\d+\)", result.stdout)
    log = events(tmp_path / "a.sqlite", 1)
    assert [e["data"]["outcome"] for e in log if e["kind"] == "verifier"] == ["passed"] * 5
    assert next(e for e in log if e["kind"] == "verify" and e["step"] == "wol_entered")["data"]["status"] == "passed"
    # what was written is whole packets, read back with each rate sample at its acquisition date
    tm_file = read_tm_file(live, ROSETTA, "live.bin")
    rate = tm_file.columns["NACW0P00"]
    assert np.allclose(np.diff(tm_file.times[rate.present]), 0.125, atol=1e-9, rtol=0)
    assert tm_file.sequence_gaps == ()


def test_packet_structured_csv_reads_the_same_with_and_without_pyarrow_and_in_any_chunks(tmp_path, monkeypatch, channels):
    """The reader's rules hold for the sample columns: pyarrow's fast path takes the chunks and
    gives the table the numpy paths give; chunks cut anywhere read as one; empty cells are not
    samples."""
    pytest.importorskip("pyarrow")
    import fcp.tm.csv_reader as telemetry

    from tests.tm.test_telemetry import _table, _through

    monkeypatch.chdir(tmp_path)
    _, truth = packets_of(channels)
    rows = ["obt,NAWD0500,NAWD0501," + ",".join(f"NACW0P00[{k}]" for k in range(1, 9)) + ",AOCMS_PHASE,NACW0G06"]
    for p in range(len(truth["header"])):
        c, f = _cuc(truth["time_dp"][p])
        samples = [repr(float(v)) for v in truth["rates"][p][:, 0]]
        if p == 7:
            samples[3] = ""  # one sample not in the packet: not sampled, never a NaN
        rows.append(",".join([repr(float(truth["header"][p])), str(c), str(f), *samples, truth["phase"][p],
                              "" if p % 2 else repr(float(truth["h_rw"][p][0]))]))
    text = "\n".join(rows) + "\n"
    with_arrow, taken = _through(monkeypatch, "tm.csv", text, arrow=True)
    without, _ = _through(monkeypatch, "tm.csv", text, arrow=False)
    assert taken and with_arrow == without
    tm_file = read_tm_csv(Path("tm.csv"), ROSETTA.tm)
    rate = tm_file.columns["NACW0P00"]
    assert rate.present.sum() == 8 * len(truth["header"]) - 1
    assert tm_file.times[rate.present][7 * 8 + 2] == truth["sample_t"][7][2] and tm_file.times[rate.present][7 * 8 + 3] == truth["sample_t"][7][4]
    with pytest.raises(TelemetryError) as info:  # a window over the missing sample names its packet's line
        Telemetry([tm_file]).window("NACW0P00", TimePoint(truth["time_dp"][5], OBT), 5.0, 8.0)
    assert str(info.value).startswith("tm.csv:9: NACW0P00 window OBT ")
    assert "gap of 0.250 s" in str(info.value)
    monkeypatch.setattr(telemetry, "_CHUNK_BYTES", 97)
    assert _table(read_tm_csv(Path("tm.csv"), ROSETTA.tm)) == _table(tm_file)


@pytest.mark.slow
def test_galileo_packets_replay_the_simulated_tm_exactly():
    """Galileo's layouts (per-sample housekeeping packets, no fine datation): the dry run's
    simulated TM written as packets by fcp replay's encoder and read back is the same table."""
    from fcp.tm.packets import decode_packets, load_layouts
    from fcp.operations.replay import _as_packets, simulated_tm
    from fcp.tm.csv_reader import parse_tm_csv

    galileo = load_mission((REPO / "procedures" / "galileo-foc").resolve())
    tm = simulated_tm("FCP-GA0201", ["t_start=1000", "simulated_scenario=one_wing_stowed"])
    as_csv = parse_tm_csv((tm.header + tm.body).decode(), galileo.tm, "simulated")
    packets = _as_packets("FCP-GA0201", tm)
    assert "TC_HISTORY (APID 2000) not replayed: the TM has no TCH_RELEASED" in packets.notes
    back = decode_packets(packets.body, load_layouts(galileo.folder, galileo.tm), galileo.tm, "g.bin")
    assert np.array_equal(back.times, as_csv.times) and back.record == "packet"
    for m, column in as_csv.columns.items():
        assert np.array_equal(back.columns[m].values, column.values) and np.array_equal(back.columns[m].present, column.present), m


def test_field_encodings_round_trip_and_out_of_range_raw_values_are_refused():
    """Signed counts with scale and offset, enum codes and ASCII, through fcp's encoder and
    ccsdspy's decoder; a value that does not fit its field is an error naming it."""
    from fcp.tm.packets import Field, Layout, decode_packets, encode_packet

    header = (Field("obt_coarse", "uint", 32, role="obt_coarse"), Field("obt_fine", "uint", 16, role="obt_fine"))
    layout = Layout("TEST", 961, header, (Field("NACW0G06", "int", 12, scale=0.002, offset=1.0),
                                          Field("AOCMS_PHASE", "uint", 4, values={0: "GSEP", 9: "WOLP"}),
                                          Field("TC_ACCEPTED", "str", 64)), "per_sample")
    values = [(-3.094, "WOLP", "ZAC20188"), (5.094, "GSEP", "ZAC1")]
    data = b"".join(encode_packet(layout, k, {"obt_coarse": 100 + k, "obt_fine": 32768}, dict(zip(("NACW0G06", "AOCMS_PHASE", "TC_ACCEPTED"), v)))
                    for k, v in enumerate(values))
    tm_file = decode_packets(data, {961: layout}, ROSETTA.tm, "t.bin")
    assert tm_file.times.tolist() == [100.5, 101.5]
    assert tm_file.columns["NACW0G06"].values.tolist() == pytest.approx([-3.094, 5.094], abs=1e-12)
    assert tm_file.columns["AOCMS_PHASE"].values.tolist() == ["WOLP", "GSEP"]
    assert tm_file.columns["TC_ACCEPTED"].values.tolist() == ["ZAC20188", "ZAC1"]
    with pytest.raises(ValueError, match=re.escape("NACW0G06 = 6.0 is raw 2500, outside the 12-bit int range -2048..2047")):
        encode_packet(layout, 0, {}, {"NACW0G06": 6.0, "AOCMS_PHASE": "GSEP", "TC_ACCEPTED": "X"})
