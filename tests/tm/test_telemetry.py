"""TM CSV files (engine/tm/csv_reader.py, engine/tm/telemetry.py): the header and every cell checked against the Rosetta TM
database, OBT and UTC dating, and snapshots, windows and events read without ever resampling.

Every bad-input test asserts the whole message, ``file:line:col: message`` where the reader knows
the position.  Files are written in a temporary working directory and read by a relative name so
that the messages are the ones an operator sees.
"""
from __future__ import annotations

from pathlib import Path

import os
import numpy as np
import pytest

from fcp.errors import InvalidInput, Problem, TelemetryError
from fcp.language.mission import load_mission
from fcp.tm.telemetry import Telemetry
from fcp.tm.tm_file import TmFile
from fcp.tm.csv_reader import read_tm_csv
from fcp.language.timebase import OBT, UTC, TimePoint, format_utc, parse_utc

REPO = Path(__file__).resolve().parents[2]
TM_DEFS = load_mission((REPO / "procedures" / "rosetta").resolve()).tm

F_TM_HZ = 8.0  # IMP ORB rate storage, RO-MMT-TN-2180 §14.3.1
PERIOD_S = 1.0 / F_TM_HZ
T0_OBT_S = 1000.0
PHASES = ", ".join(load_mission((REPO / "procedures" / "rosetta").resolve()).tm["AOCMS_PHASE"].values)  # as the database lists them


@pytest.fixture(autouse=True)
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def write(name: str, text: str) -> Path:
    path = Path(name)
    path.write_text(text, encoding="utf-8")
    return path


def read(name: str, text: str) -> TmFile:
    return read_tm_csv(write(name, text), TM_DEFS)


def refused(name: str, text: str) -> TelemetryError:
    with pytest.raises(TelemetryError) as info:
        read(name, text)
    return info.value


def obt(seconds: float) -> TimePoint:
    return TimePoint(seconds, OBT)


def rate_file(name: str = "rate.csv", duration_s: float = 200.0, rate_hz: float = F_TM_HZ,
              drop_s: tuple[float, ...] = (), nan_s: tuple[float, ...] = ()) -> TmFile:
    """NACW0P02 sampled at ``rate_hz`` from OBT 1000 s over ``duration_s`` (inclusive): row k
    (time 1000 + k / rate) is on line k + 2 unless rows were dropped before it."""
    n = int(round(duration_s * rate_hz)) + 1
    lines = ["obt,NACW0P02"]
    for k in range(n):
        t = T0_OBT_S + k / rate_hz
        if any(abs(t - d) < 1e-9 for d in drop_s):
            continue
        value = "nan" if any(abs(t - d) < 1e-9 for d in nan_s) else f"{1e-4 * np.sin(0.3 * t):.9e}"
        lines.append(f"{t!r},{value}")
    return read(name, "\n".join(lines) + "\n")


def phase_file(name: str = "tm.csv") -> TmFile:
    """AOCMS_PHASE at 1 Hz: GSEP, WOLP from OBT 1003 s to 1006 s, then GSEP."""
    rows = ["obt,AOCMS_PHASE,NACW0G06"]
    for k in range(10):
        phase = "WOLP" if 3 <= k <= 6 else "GSEP"
        rows.append(f"{T0_OBT_S + k},{phase},{8.74 + 0.1 * k:.2f}")
    return read(name, "\n".join(rows) + "\n")


def test_telemetry_error_is_invalid_input_and_prints_file_line_col():
    error = TelemetryError(Problem("tm.csv", 3, 1, "bad"))
    assert isinstance(error, InvalidInput)
    assert str(error) == "tm.csv:3:1: bad"
    assert error.problems == [Problem("tm.csv", 3, 1, "bad")]


# -- the header ------------------------------------------------------------------------------------
def test_unknown_mnemonics_are_all_reported_with_their_column_and_a_suggestion():
    error = refused("tm.csv", "obt,NACW0G6,NACW0P00,AOCMS_PHASES\n1000,1,2,GSEP\n")
    assert str(error) == (
        "tm.csv:1:5: unknown mnemonic 'NACW0G6': not in the mission TM database (did you mean 'NACW0G06'?)\n"
        "tm.csv:1:22: unknown mnemonic 'AOCMS_PHASES': not in the mission TM database (did you mean 'AOCMS_PHASE'?)")
    assert len(error.problems) == 2


def test_unknown_mnemonic_without_a_close_name_has_no_suggestion():
    error = refused("tm.csv", "obt,TEMPERATURE\n1000,20\n")
    assert str(error) == "tm.csv:1:5: unknown mnemonic 'TEMPERATURE': not in the mission TM database"


def test_duplicated_column_names_both_columns():
    error = refused("tm.csv", "obt,NACW0P00,NACW0G06,NACW0P00\n1000,1,2,3\n")
    assert str(error) == "tm.csv:1:23: column 'NACW0P00' appears twice (columns 2 and 4)"


@pytest.mark.parametrize("first", ["time", "OBT_s", "NACW0P00"])
def test_first_column_must_be_obt_or_utc(first):
    error = refused("tm.csv", f"{first},NACW0P01\n1000,1\n")
    assert str(error) == (
        f"tm.csv:1:1: the first column must be 'obt' (on-board time, s) or 'utc' (ISO 8601, Z), found '{first}'")


@pytest.mark.parametrize("text", ["", "\n\n", " , \n"])
def test_empty_file(text):
    error = refused("tm.csv", text)
    assert str(error) == "tm.csv:1:1: empty TM file: expected a header row 'obt,<mnemonic>,...' or 'utc,<mnemonic>,...'"


@pytest.mark.parametrize("text", ["obt,NACW0P00\n", "obt,NACW0P00\n\n,\n"])
def test_header_only(text):
    error = refused("tm.csv", text)
    assert str(error) == "tm.csv:2:1: the TM file has a header but no samples"


def test_missing_file_and_non_utf8_file():
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("absent.csv"), TM_DEFS)
    assert str(info.value) == "absent.csv: TM file not found"
    Path("latin1.csv").write_bytes("obt,NACW0P00\n1000,1 \xb0\n".encode("latin-1"))
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("latin1.csv"), TM_DEFS)
    assert str(info.value) == "latin1.csv: not UTF-8 text (byte 20): export the TM as UTF-8 CSV"


# -- the rows --------------------------------------------------------------------------------------
def test_wrong_field_count_names_the_line():
    error = refused("tm.csv", "obt,NACW0P00,NACW0P01\n1000,1,2\n1000.125,1\n")
    assert str(error) == "tm.csv:3:1: expected 3 fields as in the header, found 2"


def test_non_numeric_value_names_line_column_and_type():
    error = refused("tm.csv", "obt,NACW0P00,NACW0P01\n1000,1,2\n1000.125,1,fast\n")
    assert str(error) == "tm.csv:3: NACW0P01 (column 3) is float, found 'fast'"


def test_non_numeric_time():
    error = refused("tm.csv", "obt,NACW0P00\n1000,1\nnoon,1\n")
    assert str(error) == "tm.csv:3:1: on-board time must be a number of seconds, found 'noon'"
    error = refused("tm.csv", "obt,NACW0P00\nnan,1\n")
    assert str(error) == "tm.csv:2:1: on-board time must be finite, found 'nan'"


def test_enum_value_not_in_the_list():
    error = refused("tm.csv", "obt,AOCMS_PHASE\n1000,GSEP\n1001,NM\n")
    assert str(error) == f"tm.csv:3: AOCMS_PHASE (column 2) must be one of {PHASES}, found 'NM'"


def test_enum_values_are_case_sensitive_and_never_booleans():
    # YAML 1.1 would read ON as true; the TM CSV keeps the database's strings exactly.
    tm = read("tm.csv", "obt,RCS_ORB_STATUS\n1000,ON\n1001,OFF\n")
    assert list(tm.columns["RCS_ORB_STATUS"].values) == ["ON", "OFF"]
    error = refused("tm.csv", "obt,RCS_ORB_STATUS\n1000,on\n")
    assert str(error) == "tm.csv:2: RCS_ORB_STATUS (column 2) must be one of ON, OFF, found 'on'"


def test_time_going_backwards_names_both_lines():
    error = refused("tm.csv", "obt,NACW0P00\n1000,1\n1002,1\n1001,1\n")
    assert str(error) == (
        "tm.csv:4:1: time goes backwards: OBT 1001.000 s after OBT 1002.000 s at line 3; "
        "TM time must be strictly increasing (sort the file and remove repeated rows)")


def test_duplicated_time_names_both_lines():
    error = refused("tm.csv", "obt,NACW0P00\n1000,1\n1000.125,1\n\n1000.125,1\n")
    assert str(error) == (
        "tm.csv:5:1: time duplicated: OBT 1000.125 s after OBT 1000.125 s at line 3; "
        "TM time must be strictly increasing (sort the file and remove repeated rows)")


def test_empty_cells_are_not_sampled_and_blank_lines_keep_line_numbers():
    tm = read("tm.csv", "obt,NACW0P00,NACW0G06\n1000,1e-5,8.74\n\n1000.125,2e-5,\n1000.25,3e-5,8.75\n")
    assert tm.base == OBT
    assert list(tm.times) == [1000.0, 1000.125, 1000.25]
    assert list(tm.lines) == [2, 4, 5]
    assert list(tm.columns["NACW0G06"].present) == [True, False, True]
    sample = Telemetry([tm]).snapshot("NACW0G06", "latest")
    assert (sample.value, sample.line, sample.time) == (8.75, 5, obt(1000.25))


# -- UTC ---------------------------------------------------------------------------------------------
def test_utc_dates_with_z_are_read_as_continuous_utc_seconds():
    tm = read("utc.csv", "utc,NACW0P00\n2004-03-02T07:17:44.5Z,1\n2004-03-02T07:17:44.625Z,2\n")
    assert tm.base == UTC
    # 2004-03-02T07:17:44.5Z, Rosetta's launch day: POSIX 1078211864.5 s plus the 22 leap seconds
    # inserted since 1972 (TAI - UTC = 32 s in 2004, 10 s in 1972), fcp.algorithms.timescales
    assert tm.times[0] == 1078211864.5 + 22
    assert tm.times[1] - tm.times[0] == pytest.approx(0.125, abs=1e-6)
    sample = Telemetry([tm]).snapshot("NACW0P00", "latest")
    assert str(sample.time) == "2004-03-02T07:17:44.625Z"


def test_utc_date_without_z_is_refused():
    error = refused("utc.csv", "utc,NACW0P00\n2004-03-02T07:17:44.5Z,1\n2004-03-02T07:17:44.625,2\n")
    assert str(error) == (
        "utc.csv:3:1: UTC date '2004-03-02T07:17:44.625' must end with Z (ISO 8601, e.g. 2004-03-02T07:17:44.5Z)")


def test_utc_column_with_an_obt_number_is_refused():
    error = refused("utc.csv", "utc,NACW0P00\n1000.0,1\n")
    assert str(error) == "utc.csv:2:1: UTC date '1000.0' must end with Z (ISO 8601, e.g. 2004-03-02T07:17:44.5Z)"


def test_unparsable_utc_date_is_refused():
    error = refused("utc.csv", "utc,NACW0P00\n2004-13-02T07:17:44Z,1\n")
    assert str(error) == "utc.csv:2:1: '2004-13-02T07:17:44Z' is not an ISO 8601 date: month must be in 1..12 (expected e.g. 2004-03-02T07:17:44.5Z)"


def test_mixing_obt_and_utc_files_in_one_run_is_refused():
    obt_file = read("obt.csv", "obt,NACW0P00\n1000,1\n")
    utc_file = read("utc.csv", "utc,NACW0P01\n2004-03-02T07:17:44.5Z,1\n")
    with pytest.raises(TelemetryError) as info:
        Telemetry([obt_file, utc_file])
    assert str(info.value) == (
        "obt.csv:1:1: the TM files of one run mix OBT and UTC dating: obt.csv (OBT), utc.csv (UTC); "
        "export them with one time base")


# -- snapshots ---------------------------------------------------------------------------------------
def test_snapshot_latest_first_and_at():
    tm = Telemetry([phase_file()])
    latest = tm.snapshot("NACW0G06", "latest")
    first = tm.snapshot("NACW0G06", "first")
    assert (latest.value, latest.time, latest.line) == (9.64, obt(1009.0), 11)
    assert (first.value, first.time, first.line) == (8.74, obt(1000.0), 2)
    # "at": the last sample at or before the date, never an interpolation
    at = tm.snapshot("NACW0G06", "at", obt(1004.6))
    assert (at.value, at.time, at.line) == (9.14, obt(1004.0), 6)
    exact = tm.snapshot("NACW0G06", "at", obt(1005.0))
    assert (exact.value, exact.line) == (9.24, 7)
    assert latest.provenance() == {"tm": "NACW0G06", "file": "tm.csv", "line": 11,
                                   "time": {"base": "obt", "seconds": 1009.0}}


def test_snapshot_before_the_first_sample():
    with pytest.raises(TelemetryError) as info:
        Telemetry([phase_file()]).snapshot("NACW0G06", "at", obt(999.0))
    assert str(info.value) == "tm.csv: NACW0G06: no sample at or before OBT 999.000 s (the file starts at OBT 1000.000 s)"


def test_snapshot_of_a_nan_sample_is_refused():
    tm = Telemetry([read("tm.csv", "obt,NACW0G06\n1000,8.74\n1001,nan\n")])
    assert tm.snapshot("NACW0G06", "first").value == 8.74
    with pytest.raises(TelemetryError) as info:
        tm.snapshot("NACW0G06", "latest")
    assert str(info.value) == "tm.csv:3: NACW0G06 is NaN at OBT 1001.000 s: the sample is invalid"


def test_snapshot_of_a_mnemonic_never_sampled():
    tm = Telemetry([read("tm.csv", "obt,NACW0G06,NACW0G0I\n1000,8.74,\n1001,8.75,\n")])
    with pytest.raises(TelemetryError) as info:
        tm.snapshot("NACW0G0I", "latest")
    assert str(info.value) == "tm.csv: mnemonic NACW0G0I is needed but has no sample in the TM: add it to the TM export"


# -- windows -----------------------------------------------------------------------------------------
def test_window_holds_every_sample_of_start_to_start_plus_duration_inclusive():
    tm = rate_file()
    window = Telemetry([tm]).window("NACW0P02", obt(1010.0), 100.0, F_TM_HZ)
    assert window.times.size == 801  # 100 s at 8 Hz, both ends included
    assert window.times[0] == 1010.0 and window.times[-1] == 1110.0
    assert (window.first_line, window.last_line) == (82, 882)
    assert np.all(np.diff(window.times) == PERIOD_S)
    assert window.values.dtype == np.float64
    assert window.provenance() == {"tm": "NACW0P02", "file": "rate.csv", "lines": [82, 882], "samples": 801,
                                   "start": {"base": "obt", "seconds": 1010.0},
                                   "end": {"base": "obt", "seconds": 1110.0}}


def test_window_start_between_two_samples_takes_the_samples_inside():
    window = Telemetry([rate_file()]).window("NACW0P02", obt(1010.05), 100.0, F_TM_HZ)
    assert window.times.size == 800
    assert window.times[0] == 1010.125 and window.times[-1] == 1110.0


def test_window_with_a_missing_sample_names_the_time_and_line():
    # the sample of OBT 1050 s (line 402) is missing: the next sample moves up to line 402
    tm = rate_file(drop_s=(1050.0,))
    with pytest.raises(TelemetryError) as info:
        Telemetry([tm]).window("NACW0P02", obt(1010.0), 100.0, F_TM_HZ)
    assert str(info.value) == (
        "rate.csv:402: NACW0P02 window OBT 1010.000 s + 100 s: gap of 0.250 s after OBT 1049.875 s "
        "(expected a sample every 0.125 s at 8 Hz): the TM has missing samples")


def test_gap_outside_the_window_does_not_matter():
    window = Telemetry([rate_file(drop_s=(1150.0,))]).window("NACW0P02", obt(1010.0), 100.0, F_TM_HZ)
    assert window.times.size == 801


@pytest.mark.parametrize("rate_hz, every, line", [(10.0, "0.1000 s (10.000 Hz)", 102), (4.0, "0.2500 s (4.000 Hz)", 42),
                                                  (1.0, "1.0000 s (1.000 Hz)", 12)])
def test_window_at_the_wrong_rate_is_refused(rate_hz, every, line):
    tm = rate_file(rate_hz=rate_hz)
    with pytest.raises(TelemetryError) as info:
        Telemetry([tm]).window("NACW0P02", obt(1010.0), 100.0, F_TM_HZ)
    assert str(info.value) == (
        f"rate.csv:{line}: NACW0P02 window OBT 1010.000 s + 100 s: NACW0P02 is sampled every {every} but the "
        "procedure expects 8 Hz; fcp never resamples silently: export the TM at 8 Hz")


@pytest.mark.parametrize("start_s", [1150.0, 900.0])
def test_window_outside_the_file(start_s):
    with pytest.raises(TelemetryError) as info:
        Telemetry([rate_file()]).window("NACW0P02", obt(start_s), 100.0, F_TM_HZ)
    assert str(info.value) == (
        f"rate.csv: NACW0P02 window OBT {start_s:.3f} s + 100 s is outside the file, which holds NACW0P02 "
        "from OBT 1000.000 s to OBT 1200.000 s: record TM covering the window")


def test_nan_in_the_window_names_the_first_and_counts_them():
    tm = rate_file(nan_s=(1020.0, 1030.0))
    with pytest.raises(TelemetryError) as info:
        Telemetry([tm]).window("NACW0P02", obt(1010.0), 100.0, F_TM_HZ)
    assert str(info.value) == "rate.csv:162: NACW0P02 window OBT 1010.000 s + 100 s: NACW0P02 is NaN at OBT 1020.000 s (2 NaN samples)"
    # a NaN outside the window is never used
    assert Telemetry([rate_file(nan_s=(1190.0,))]).window("NACW0P02", obt(1010.0), 100.0, F_TM_HZ).times.size == 801


def test_window_in_utc():
    rows = ["utc,NACW0P02"] + [f"2004-03-02T07:17:{k * PERIOD_S:06.3f}Z,0.0" for k in range(161)]
    tm = read("utc.csv", "\n".join(rows) + "\n")
    window = Telemetry([tm]).window("NACW0P02", TimePoint(parse_utc("2004-03-02T07:17:05Z"), UTC), 10.0, F_TM_HZ)
    assert window.times.size == 81
    assert window.provenance()["end"] == {"base": "utc", "seconds": 1078211835.0 + 22, "utc": "2004-03-02T07:17:15.000Z"}


# -- events ------------------------------------------------------------------------------------------
def test_event_is_the_first_sample_satisfying_the_condition():
    tm = Telemetry([phase_file()])
    entry = tm.event("AOCMS_PHASE", lambda v: v == "WOLP", "WOL entry")
    assert (entry.value, entry.time, entry.line) == ("WOLP", obt(1003.0), 5)
    exit_ = tm.event("AOCMS_PHASE", lambda v: v == "GSEP", "WOL exit", after=entry.time)
    assert (exit_.time, exit_.line) == (obt(1007.0), 9)
    momentum = tm.event("NACW0G06", lambda v: v >= 9.0, "momentum above 9 N.m.s")
    assert (momentum.value, momentum.time) == (9.04, obt(1003.0))


def test_event_never_seen():
    tm = Telemetry([phase_file()])
    with pytest.raises(TelemetryError) as info:
        tm.event("AOCMS_PHASE", lambda v: v == "SHM_EPP", "tm.shm (AOCMS_PHASE == SHM_EPP)")
    assert str(info.value) == "tm.csv: tm.shm (AOCMS_PHASE == SHM_EPP): never seen in the TM"
    with pytest.raises(TelemetryError) as info:
        tm.event("AOCMS_PHASE", lambda v: v == "WOLP", "WOL entry", after=obt(1007.0))
    assert str(info.value) == "tm.csv: WOL entry: never seen in the TM after OBT 1007.000 s"


def test_event_skips_nan_samples():
    tm = Telemetry([read("tm.csv", "obt,NACW0G06\n1000,8.74\n1001,nan\n1002,9.5\n")])
    assert tm.event("NACW0G06", lambda v: ~(v < 9.0), "momentum not below 9").line == 4


# -- time bases ----------------------------------------------------------------------------------------
def test_utc_date_against_obt_tm_is_refused():
    tm = Telemetry([rate_file()])
    utc_start = TimePoint(parse_utc("2004-03-02T07:17:44.5Z"), UTC)
    with pytest.raises(TelemetryError) as info:
        tm.window("NACW0P02", utc_start, 100.0, F_TM_HZ)
    assert str(info.value) == (
        "rate.csv: the start of the NACW0P02 window is an UTC date but the TM is dated in OBT: "
        "give the date in the TM's time base")
    with pytest.raises(TelemetryError) as info:
        tm.snapshot("NACW0P02", "at", utc_start)
    assert str(info.value) == (
        "rate.csv: the snapshot date of NACW0P02 is an UTC date but the TM is dated in OBT: "
        "give the date in the TM's time base")
    with pytest.raises(TelemetryError) as info:
        tm.event("NACW0P02", lambda v: v > 0, "positive rate", after=utc_start)
    assert str(info.value) == (
        "rate.csv: the search start of positive rate is an UTC date but the TM is dated in OBT: "
        "give the date in the TM's time base")


def test_obt_date_against_utc_tm_is_refused():
    tm = Telemetry([read("utc.csv", "utc,NACW0P00\n2004-03-02T07:17:44.5Z,1\n")])
    with pytest.raises(TelemetryError) as info:
        tm.snapshot("NACW0P00", "at", obt(1000.0))
    assert str(info.value) == (
        "utc.csv: the snapshot date of NACW0P00 is an OBT date but the TM is dated in UTC: "
        "give the date in the TM's time base")


# -- the streamed, vectorised reader ----------------------------------------------------------------
def _table(tm: TmFile) -> tuple:
    return (tm.base, tm.times.tolist(), tm.lines.tolist(),
            {m: ([repr(v) for v in c.values.tolist()], c.present.tolist()) for m, c in tm.columns.items()})  # repr: nan == nan


def test_chunks_cut_anywhere_read_like_one_chunk(monkeypatch):
    # rows cut by chunk boundaries (every 7 bytes) must read exactly as the whole file at once,
    # with blank lines, empty cells, CRLF, quotes and spaces (which the csv module reads)
    import fcp.tm.csv_reader as telemetry

    text = ("obt,NACW0P00,AOCMS_PHASE,NACW0G06\r\n"
            "1000,1e-5,GSEP,8.74\r\n\r\n"
            "1000.125,,WOLP,\r\n"
            ",,,\r\n"
            '1000.25,"3e-5", GSEP ,8.75\r\n'
            "1000.375,-4e-5,GSEP,nan\r\n")
    whole = read("whole.csv", text)
    monkeypatch.setattr(telemetry, "_CHUNK_BYTES", 7)
    cut = read("cut.csv", text)
    assert _table(cut) == _table(whole)
    assert whole.lines.tolist() == [2, 4, 6, 7]
    assert whole.columns["AOCMS_PHASE"].values.tolist() == ["GSEP", "WOLP", "GSEP", "GSEP"]
    assert whole.columns["NACW0P00"].present.tolist() == [True, False, True, True]
    assert np.isnan(whole.columns["NACW0G06"].values[3]) and whole.columns["NACW0G06"].present[3]


def test_plain_and_csv_module_paths_read_the_same(monkeypatch):
    # the same rows with a space in one cell go through the csv module instead of numpy
    rows = [f"{1000 + k / 8!r},{1e-5 * k:.6e},{'WOLP' if k % 3 else 'GSEP'},{'' if k % 4 else 8.74}" for k in range(50)]
    plain = read("plain.csv", "obt,NACW0P00,AOCMS_PHASE,NACW0G06\n" + "\n".join(rows) + "\n")
    spaced = read("spaced.csv", "obt,NACW0P00,AOCMS_PHASE,NACW0G06\n" + "\n".join(rows).replace("WOLP", " WOLP") + "\n")
    assert _table(plain) == _table(spaced)


def test_an_error_in_a_later_chunk_names_its_line(monkeypatch):
    import fcp.tm.csv_reader as telemetry

    monkeypatch.setattr(telemetry, "_CHUNK_BYTES", 64)
    rows = ["obt,NACW0P00"] + [f"{1000 + k},{k}" for k in range(40)]
    rows[30] = "1029,fast"
    error = refused("tm.csv", "\n".join(rows) + "\n")
    assert str(error) == "tm.csv:31: NACW0P00 (column 2) is float, found 'fast'"
    rows[30] = "1020,1"
    error = refused("tm.csv", "\n".join(rows) + "\n")
    assert str(error) == (
        "tm.csv:31:1: time goes backwards: OBT 1020.000 s after OBT 1028.000 s at line 30; "
        "TM time must be strictly increasing (sort the file and remove repeated rows)")


# -- file kinds and sizes -----------------------------------------------------------------------------
def test_a_fifo_is_refused_without_blocking():
    import os

    os.mkfifo("pipe.csv")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("pipe.csv"), TM_DEFS)
    assert str(info.value) == "pipe.csv: the TM file is a FIFO (named pipe), not a regular file: give a CSV file"


def test_a_device_and_a_directory_are_refused():
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("/dev/zero"), TM_DEFS)
    assert str(info.value) == "/dev/zero: the TM file is a device, not a regular file: give a CSV file"
    Path("folder.csv").mkdir()
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("folder.csv"), TM_DEFS)
    assert str(info.value) == "folder.csv: the TM file is a directory, not a regular file: give a CSV file"


def test_a_file_over_the_size_bound_is_refused_naming_the_bound_and_how_to_raise_it(monkeypatch):
    size = write("big.csv", "obt,NACW0P00\n" + "".join(f"{1000 + k},1\n" for k in range(600))).stat().st_size
    assert 4 * 1024 < size < 5 * 1024
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("big.csv"), TM_DEFS, max_bytes=1024)
    assert str(info.value) == (
        f"big.csv: the TM file is larger than the 1 KiB bound ({size} bytes): split it, or raise the bound with "
        "--max-tm-size (or FCP_MAX_TM_SIZE) if the machine has the memory (about 2 bytes per byte of CSV)")
    monkeypatch.setenv("FCP_MAX_TM_SIZE", "4K")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("big.csv"), TM_DEFS)
    assert "larger than the 4 KiB bound" in str(info.value)
    monkeypatch.setenv("FCP_MAX_TM_SIZE", "5K")
    assert read_tm_csv(Path("big.csv"), TM_DEFS).times.size == 600
    monkeypatch.setenv("FCP_MAX_TM_SIZE", "lots")
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("big.csv"), TM_DEFS)
    assert str(info.value) == "FCP_MAX_TM_SIZE: FCP_MAX_TM_SIZE 'lots' is not a size: write e.g. 512M, 2G or 1073741824"


def test_a_file_growing_past_the_bound_while_read_is_stopped(monkeypatch):
    # /proc files and files still being written report a size that is not what a read returns
    import fcp.tm.csv_reader as telemetry

    monkeypatch.setattr(telemetry, "_CHUNK_BYTES", 256)
    real_fstat = os.fstat
    monkeypatch.setattr(os, "fstat", lambda fd: os_stat_with_size(real_fstat(fd), 0))
    write("growing.csv", "obt,NACW0P00\n" + "".join(f"{1000 + k},1\n" for k in range(200)))
    with pytest.raises(TelemetryError) as info:
        read_tm_csv(Path("growing.csv"), TM_DEFS, max_bytes=1024)
    assert str(info.value).startswith("growing.csv: the TM file is larger than the 1 KiB bound (more than that)")


def os_stat_with_size(result, size: int):
    import os

    fields = list(result)
    fields[6] = size  # st_size
    return os.stat_result(fields)


def test_dense_rows_read_the_same_through_every_path(monkeypatch):
    # no empty cell: numpy's CSV parser (load_dense) reads the chunk; the same text through the
    # numpy splitter and through the csv module must give the same table
    import fcp.tm.csv_reader as telemetry

    rows = [f"{1000 + k / 8!r},{1e-5 * k:.6e},{'WOLP' if k % 3 else 'GSEP'},{8.74 + k:.3f}" for k in range(50)]
    text = "obt,NACW0P00,AOCMS_PHASE,NACW0G06\n" + "\n".join(rows) + "\n"
    dense = read("dense.csv", text)
    csv_module = read("spaced.csv", text.replace("WOLP", "WOLP "))
    monkeypatch.setattr(telemetry._TmParser, "load_dense", lambda self, data: None)
    split = read("split.csv", text)
    assert _table(dense) == _table(split) == _table(csv_module)


def test_dense_rows_the_c_parser_refuses_are_read_by_the_exact_paths():
    # Python's float reads 1_000; numpy's CSV parser does not: the chunk falls back, same value
    tm = read("tm.csv", "obt,NACW0P00,AOCMS_PHASE\n1000,1_000,GSEP\n1001,2,WOLP\n")
    assert tm.columns["NACW0P00"].values.tolist() == [1000.0, 2.0]
    # an enum value longer than any of the database is not cut to a valid one
    error = refused("tm.csv", "obt,NACW0P00,AOCMS_PHASE\n1000,1,GSEPGSEPGSEP\n")
    assert str(error) == f"tm.csv:2: AOCMS_PHASE (column 3) must be one of {PHASES}, found 'GSEPGSEPGSEP'"
    error = refused("tm.csv", "obt,NACW0P00,AOCMS_PHASE\n1000,1,GSEP\n1001,x,GSEP\n")
    assert str(error) == "tm.csv:3: NACW0P00 (column 2) is float, found 'x'"


@pytest.mark.parametrize("cells, fast", [
    (["2004-03-02T07:17:44Z", "2004-03-02T07:17:44.5Z", "2004-03-02T07:17:44.123456Z", "2004-03-02T07:18:00.1Z",
      "2016-12-31T23:59:59.999999Z", "2017-01-01T00:00:00Z"], True),
    # not the fast form: left to parse_utc one by one (more decimals, an offset, day 30 of February, second 60)
    (["2004-03-02T07:17:44.1234567Z", "2004-03-02T07:17:44+00:00", "2004-02-30T07:17:44Z", "2004-03-02T07:17:60Z",
      "2004-03-02 07:17:44Z", "2004-03-02T07:17:44.Z", "2004-03-02T07:17:4aZ", "x"], False),
])
def test_utc_column_gives_exactly_what_parse_utc_gives(cells, fast):
    from fcp.tm.utc_dates import utc_column

    times, done = utc_column(np.array([c.encode() for c in cells], dtype="S40"))
    assert done.tolist() == [fast] * len(cells)
    for cell, value in zip(cells, times[done]):
        assert value == parse_utc(cell), cell  # exactly, not approximately


def test_a_day_of_utc_tm_reads_the_dates_parse_utc_gives():
    rows = ["utc,NACW0P02"] + [f"{format_utc(1.0e9 + k / 8)},0.0" for k in range(4000)]
    tm = read("utc.csv", "\n".join(rows) + "\n")
    assert tm.times.tolist() == [parse_utc(r.split(",")[0]) for r in rows[1:]]


# -- fuzz: chunk boundaries never change what is read ---------------------------------------------------
from hypothesis import given, strategies as st  # noqa: E402

from tests.cli.test_fuzz import SMALL_OBT_TM, SMALL_UTC_TM, fuzz_settings, mutated_tm  # noqa: E402


def _outcome(name: str, data: str):
    Path(name).write_text(data, encoding="utf-8", newline="")
    try:
        return _table(read_tm_csv(Path(name), TM_DEFS))
    except TelemetryError as exc:
        return str(exc).replace(name, "tm.csv")


@pytest.mark.slow
@fuzz_settings(max_examples=80)
@given(data=st.one_of(mutated_tm(SMALL_OBT_TM), mutated_tm(SMALL_UTC_TM)), chunk=st.integers(1, 300))
def test_mutated_tm_reads_the_same_whatever_the_chunk_size(monkeypatch, data, chunk):
    # the same table or, for a file with one mistake, the same message: with several mistakes
    # in different chunks the first one met is reported, which may differ
    import fcp.tm.csv_reader as telemetry

    whole = _outcome("whole.csv", data)
    with monkeypatch.context() as patch:
        patch.setattr(telemetry, "_CHUNK_BYTES", chunk)
        cut = _outcome("cut.csv", data)
    if isinstance(whole, tuple) or isinstance(cut, tuple):
        assert cut == whole


def test_event_on_an_enum_never_matches_an_empty_cell():
    # enum events are tested on the distinct words of the column: the empty word (not sampled)
    # must not satisfy a "!=" condition
    tm = Telemetry([read("tm.csv", "obt,AOCMS_PHASE,NACW0G06\n1000,GSEP,1\n1001,,2\n1002,GSEP,3\n1003,WOLP,4\n")])
    event = tm.event("AOCMS_PHASE", lambda v: v != "GSEP", "leaving GSEP")
    assert (event.value, event.line) == ("WOLP", 5)
    after = tm.event("AOCMS_PHASE", lambda v: v == "GSEP", "GSEP again", after=obt(1000.5))
    assert after.line == 4


# -- pyarrow.csv for plain chunks: the same table and the same messages as the numpy paths ----------
def _through(monkeypatch, name: str, text: str, arrow: bool, min_bytes: int = 0):
    """The outcome of reading ``text`` with pyarrow offered every chunk (``arrow``) or without
    pyarrow at all (as where it is not installed), and whether pyarrow's table was taken."""
    import fcp.tm.csv_chunks as chunks
    import fcp.tm.csv_reader as telemetry

    taken = []
    real = telemetry._TmParser.load_arrow
    with monkeypatch.context() as patch:
        if arrow:
            patch.setattr(telemetry, "_ARROW_MIN_BYTES", min_bytes)
            patch.setattr(telemetry._TmParser, "load_arrow",
                          lambda self, data: taken.append(real(self, data)) or taken[-1])
        else:
            patch.setattr(chunks, "_ARROW", [None])
        return _outcome(name, text), any(split is not None for split in taken)


def _utc_rows(n: int, decimals: int = 6) -> list[str]:
    # 8 Hz across a minute boundary and a day boundary, one length of date per file
    return [f"{format_utc(1.0e9 - 3 + k / 8)[:19]}{'.' + f'{(k % 8) * 125000:06d}'[:decimals] if decimals else ''}Z"
            for k in range(n)]


ARROW_CASES = {
    "dense OBT": ("obt,NACW0P00,AOCMS_PHASE,NACW0G06,NACW0P01\n"
                  + "".join(f"{1000 + k / 8!r},{1e-5 * k:.6e},{'WOLP' if k % 3 else 'GSEP'},{8.74 + k:.3f},{k}\n"
                            for k in range(60)), True),
    "empty cells": ("obt,NACW0P00,AOCMS_PHASE,NACW0G06\n"
                    + "".join(f"{1000 + k / 8!r},{'' if k % 4 else 1e-5 * k},{'' if k % 5 else 'WOLP'},{'' if k % 2 else 8.74}\n"
                              for k in range(60)), True),
    # Python's float syntax in every form the alphabet lets through, and the sign of zero
    "number forms": ("obt,NACW0P00,NACW0G06\n1000,-0.0,.5\n1001,5.,1E5\n1002,nan,-inf\n1003,inf,1e400\n"
                     "1004,-NaN,Infinity\n1005,+1.5,1e-400\n1006,0.1000000000000000055511151231257827,00012\n"
                     "1007,2.2250738585072011e-308,4.9e-324\n", True),
    "UTC, microseconds": ("utc,NACW0P02,AOCMS_PHASE\n" + "".join(f"{d},{k * 1e-6!r},GSEP\n" for k, d in enumerate(_utc_rows(40))), True),
    "UTC, milliseconds": ("utc,NACW0P02\n" + "".join(f"{d},0.5\n" for d in _utc_rows(40, 3)), True),
    "UTC, whole seconds": ("utc,NACW0P02\n" + "".join(f"{format_utc(1.0e9 + k)[:19]}Z,0.5\n" for k in range(40)), True),
    # the ground's TC history (free text, a TC identifier at each release, empty elsewhere)
    "TC history": ("obt,NACW0P00,TCH_RELEASED,AOCMS_PHASE\n"
                   + "".join(f"{1000 + k / 8!r},{1e-5 * k:.6e},{'ZAC2018' + str(k % 9) if k % 8 == 0 else ''},GSEP\n"
                             for k in range(60)), True),
    "TC history, a number column with letters": ("obt,NACW0P00,TCH_RELEASED\n1000,1,ZAC20188\n1001,ZAC,\n", False),
    "TC history, infinity in a number column": ("obt,NACW0P00,TCH_RELEASED\n1000,Infinity,ZAC20188\n1001,-inf,\n", True),
    "TC history with a space": ("obt,NACW0P00,TCH_RELEASED\n1000,1,ZAC 20188\n1001,2,\n", False),
    # not plain or not in the alphabet: the numpy paths read the chunk
    "UTC, several lengths": ("utc,NACW0P02\n2001-09-09T01:46:40Z\n2001-09-09T01:46:40.5Z\n".replace("Z\n", "Z,1\n"), False),
    "blank line": ("obt,NACW0P00\n1000,1\n\n1001,2\n", False),
    "row of commas": ("obt,NACW0P00,NACW0G06\n1000,1,2\n,,\n1001,2,3\n", False),
    "underscore": ("obt,NACW0P00\n1000,1_000\n1001,2\n", False),
    "NaN time": ("obt,NACW0P00\n1000,1\nNaN,2\n", False),
    "nan(payload)": ("obt,NACW0P00\n1000,nan(1)\n", False),
    "CRLF": ("obt,NACW0P00\r\n1000,1\r\n1001,2\r\n", False),
    # errors: the exact paths read the chunk and give their message
    "wrong field count": ("obt,NACW0P00,NACW0G06\n1000,1,2\n1001,2\n", False),
    "not a number": ("obt,NACW0P00,AOCMS_PHASE\n1000,1,GSEP\n1001,1e,GSEP\n", False),
    "text in a number column": ("obt,NACW0P00,AOCMS_PHASE\n1000,1,GSEP\n1001,GSEP,GSEP\n", False),
    # errors found after the parse, by the code every path shares
    "enum value not in the list": ("obt,NACW0P00,AOCMS_PHASE\n1000,1,GSEP\n1001,2,GSEPP\n", True),
    "time backwards": ("obt,NACW0P00\n1000,1\n1002,1\n1001,1\n", True),
    "UTC date going backwards": ("utc,NACW0P02\n2004-03-02T07:17:44.000Z,1\n2004-03-02T07:17:43.875Z,1\n", True),
    "UTC day 30 of February": ("utc,NACW0P02\n2004-02-30T07:17:44.000Z,1\n", True),
    "UTC second 60": ("utc,NACW0P02\n2016-12-31T23:59:59.500Z,1\n2016-12-31T23:59:60.500Z,1\n2017-01-01T00:00:00.500Z,1\n", True),
}


@pytest.mark.parametrize("case", list(ARROW_CASES))
def test_pyarrow_and_the_numpy_paths_read_the_same_table_or_message(monkeypatch, case):
    pytest.importorskip("pyarrow")
    text, arrow_expected = ARROW_CASES[case]
    with_arrow, taken = _through(monkeypatch, "tm.csv", text, arrow=True)
    without, _ = _through(monkeypatch, "tm.csv", text, arrow=False)
    assert with_arrow == without
    assert taken == bool(arrow_expected), "pyarrow's table taken" if taken else "pyarrow's table not taken"
    if isinstance(without, tuple):  # the values are Python's float of the cells, exactly
        rows = [line.split(",") for line in text.splitlines()[1:] if line.strip(",\r")]
        header = text.splitlines()[0].split(",")
        for j, mnemonic in enumerate(header[1:], start=1):
            if TM_DEFS[mnemonic].type == "float":
                assert without[3][mnemonic][0] == [repr(float(r[j])) if r[j] else "nan" for r in rows], mnemonic


def test_a_file_of_several_chunks_reads_the_same_with_and_without_pyarrow(monkeypatch):
    # chunks of the size pyarrow is offered, and a last one too small for it
    pytest.importorskip("pyarrow")
    import fcp.tm.csv_reader as telemetry

    monkeypatch.setattr(telemetry, "_CHUNK_BYTES", 4096)
    text = "obt,NACW0P00,AOCMS_PHASE,NACW0G06\n" + "".join(
        f"{1000 + k / 8!r},{1e-5 * (k % 17 - 8):.6e},{'WOLP' if k % 300 < 20 else 'GSEP'},{'' if k % 8 else 8.74 + k / 1000}\n"
        for k in range(2000))
    with_arrow, taken = _through(monkeypatch, "arrow.csv", text, arrow=True, min_bytes=2048)
    without, _ = _through(monkeypatch, "numpy.csv", text, arrow=False)
    assert taken and with_arrow == without


@fuzz_settings(max_examples=60)
@given(data=st.one_of(mutated_tm(SMALL_OBT_TM), mutated_tm(SMALL_UTC_TM)))
def test_mutated_tm_reads_the_same_with_and_without_pyarrow(monkeypatch, data):
    pytest.importorskip("pyarrow")
    with_arrow, _ = _through(monkeypatch, "arrow.csv", data, arrow=True)
    without, _ = _through(monkeypatch, "numpy.csv", data, arrow=False)
    assert with_arrow == without


@pytest.mark.parametrize("decimals", [0, 1, 2, 3, 4, 5, 6])
def test_utc_dates_of_one_length_give_exactly_what_parse_utc_gives(decimals):
    from fcp.tm.utc_dates import utc_column

    cells = _utc_rows(50, decimals)
    cells[7] = cells[7][:17] + "60" + cells[7][19:]  # second 60: parse_utc says whether it exists
    cells[9] = cells[9][:18] + "x" + cells[9][19:]
    cells[11] = "2004-02-30" + cells[11][10:]
    times, done = utc_column(np.array([c.encode() for c in cells]))
    assert np.flatnonzero(~done).tolist() == [7, 9, 11]
    for cell, value in zip(np.array(cells)[done], times[done]):
        assert value == parse_utc(cell), cell  # exactly, not approximately
