"""Live TM (engine/tm/live_tm.py): a CSV file followed as it grows reads exactly what
read_tm_csv reads of the final file, with the same errors at the poll that sees them, every byte
parsed once, and truncation, replacement and rewriting refused.

Files are written in a temporary working directory and followed by a relative name so that the
messages are the ones an operator sees.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from fcp.tm import live_tm
from fcp.errors import TelemetryError
from fcp.tm.live_tm import LiveTm, RecordedTm, TmWaitTimeout
from fcp.language.mission import load_mission
from fcp.tm.tm_file import TmFile
from fcp.tm.csv_reader import read_tm_csv
from fcp.language.timebase import OBT, TimePoint

REPO = Path(__file__).resolve().parents[2]
TM_DEFS = load_mission((REPO / "procedures" / "rosetta").resolve()).tm


@pytest.fixture(autouse=True)
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def pass_text(rows: int = 60, seed: int = 1) -> str:
    """8 Hz rates, 1 Hz wheel momenta (empty cells between), the AOCMS phase switching."""
    rng = np.random.default_rng(seed)
    lines = ["obt,NACW0P00,NACW0P01,NACW0G06,AOCMS_PHASE"]
    for k in range(rows):
        h = f"{8.74 + 0.01 * k:.3f}" if k % 8 == 0 else ""
        phase = "GSEP" if k < rows // 3 else "WOLP" if k < 2 * rows // 3 else "GSP"
        lines.append(f"{1000 + k / 8!r},{rng.normal(0, 1e-5)!r},{rng.normal(0, 1e-5)!r},{h},{phase}")
    return "\n".join(lines) + "\n"


# texts of every reading path: plain dense rows, empty cells, quotes/spaces/CRLF (csv module), a
# byte order mark, UTC dating, a blank line
TEXTS = {
    "dense": "obt,NACW0P00,AOCMS_PHASE\n" + "".join(f"{1000 + k / 8!r},{k * 1e-6!r},GSEP\n" for k in range(40)),
    "sparse": pass_text(),
    "quoted_crlf": 'obt,"NACW0P00",AOCMS_PHASE\r\n' + "".join(f'{1000 + k}, {k}e-6 ,"WOLP"\r\n' for k in range(20)),
    "bom_utc": "\ufeffutc,NACW0P00\n" + "".join(f"2004-03-02T07:17:{k:02d}.5Z,{k}\n" for k in range(30)),
    "blank_line": "obt,NACW0P00\n1000,1\n\n1001,2\n,\n1002,3\n",
}


def same_tm(a: TmFile, b: TmFile) -> None:
    assert (a.path, a.sha256, a.base) == (b.path, b.sha256, b.base)
    np.testing.assert_array_equal(a.times, b.times)
    np.testing.assert_array_equal(a.lines, b.lines)
    assert list(a.columns) == list(b.columns)
    for name, column in a.columns.items():
        other = b.columns[name]
        np.testing.assert_array_equal(column.present, other.present)
        if column.values.dtype.kind == "f":
            np.testing.assert_array_equal(column.values, other.values)  # NaN where not sampled, on both
        else:
            assert column.values.tolist() == other.values.tolist()
            # the codes into the distinct words follow the order words were first met in a chunk,
            # which depends on how the file was cut: the words they stand for are the same
            assert sorted(column.words.tolist()) == sorted(other.words.tolist())
            assert column.words[column.codes].tolist() == other.words[other.codes].tolist() == other.values.tolist()


def append(path: Path, data: bytes) -> None:
    with open(path, "ab") as handle:
        handle.write(data)


def follow_in_pieces(path: Path, data: bytes, cuts) -> tuple[LiveTm, list]:
    """Write ``data`` in pieces ending at ``cuts`` (byte offsets), polling after each."""
    live = LiveTm(path, TM_DEFS, str(path))
    results = [live.poll()]  # before the file exists
    start = 0
    for cut in [*cuts, len(data)]:
        append(path, data[start:cut])
        start = cut
        results.append(live.poll())
    return live, results


@pytest.mark.parametrize("kind", sorted(TEXTS))
def test_written_byte_by_byte_reads_what_read_tm_csv_reads(kind):
    data = TEXTS[kind].encode("utf-8")
    path = Path(f"{kind}.csv")
    live, results = follow_in_pieces(path, data, range(1, len(data)))
    assert results[0] is None
    same_tm(results[-1].files[0], read_tm_csv(path, TM_DEFS))
    assert live.bytes_parsed == len(data) - data.startswith(b"\xef\xbb\xbf") * 3  # every byte parsed once


def test_rows_appear_only_when_their_line_is_complete():
    data = TEXTS["sparse"].encode()
    path = Path("pass.csv")
    ends = [i + 1 for i, byte in enumerate(data) if byte == 0x0A]
    live = LiveTm(path, TM_DEFS)
    append(path, data[:ends[0] + 5])  # the header and part of the first row
    assert live.poll() is None and live.covered_until is None
    for k in range(1, 6):
        append(path, data[ends[k - 1] + 5:ends[k] + 5])  # row k complete, row k + 1 cut mid-line
        tm = live.poll()
        assert tm.files[0].times.size == k == live.rows
        assert live.covered_until == TimePoint(1000 + (k - 1) / 8, OBT)
        assert tm.snapshot("NACW0P00").line == k + 1


def test_random_pieces_and_telemetry_queries_match_the_recorded_file():
    rng = np.random.default_rng(7)
    data = pass_text(rows=2000, seed=3).encode()
    path = Path("pass.csv")
    cuts = np.sort(rng.choice(np.arange(1, len(data)), size=60, replace=False))
    live, results = follow_in_pieces(path, data, cuts.tolist())
    recorded = RecordedTm(path, TM_DEFS).poll()
    same_tm(results[-1].files[0], recorded.files[0])
    # a Telemetry once returned does not change when later rows are appended
    middle = next(r for r in results[len(results) // 2:] if r is not None)
    n = middle.files[0].times.size
    np.testing.assert_array_equal(middle.files[0].times, recorded.files[0].times[:n])
    wolp = lambda v: v == "WOLP"  # noqa: E731
    assert results[-1].event("AOCMS_PHASE", wolp, "WOLP entry") == recorded.event("AOCMS_PHASE", wolp, "WOLP entry")
    assert results[-1].snapshot("NACW0G06") == recorded.snapshot("NACW0G06")


def test_a_last_line_without_line_feed_is_read_by_the_final_poll():
    path = Path("end.csv")
    path.write_bytes(b"obt,NACW0P00\n1000,1\n1001,2")
    live = LiveTm(path, TM_DEFS)
    assert live.poll().files[0].times.tolist() == [1000.0]
    same_tm(live.poll(final=True).files[0], read_tm_csv(path, TM_DEFS))


def test_time_going_backwards_later_is_reported_with_its_line_at_the_poll_that_sees_it():
    path = Path("pass.csv")
    path.write_text("obt,NACW0P00\n1000,1\n1001,2\n")
    live = LiveTm(path, TM_DEFS)
    assert live.poll().files[0].times.size == 2
    append(path, b"1002,3\n1001.5,4")  # the bad row is not complete yet
    assert live.poll().files[0].times.size == 3
    append(path, b"\n1003,5\n")
    with pytest.raises(TelemetryError) as info:
        live.poll()
    expected = ("pass.csv:5:1: time goes backwards: OBT 1001.500 s after OBT 1002.000 s at line 4; "
                "TM time must be strictly increasing (sort the file and remove repeated rows)")
    assert str(info.value) == expected
    with pytest.raises(TelemetryError) as again:  # the error stays
        live.poll()
    assert str(again.value) == expected
    with pytest.raises(TelemetryError) as recorded:  # the same message as the recorded file gives
        read_tm_csv(path, TM_DEFS)
    assert str(recorded.value) == expected


def test_header_and_cells_are_checked_as_in_recorded_files():
    path = Path("bad.csv")
    path.write_text("obt,NACW0P00,NACW0P0X\n")
    with pytest.raises(TelemetryError) as info:
        LiveTm(path, TM_DEFS).poll()
    assert str(info.value) == str(pytest.raises(TelemetryError, read_tm_csv, path, TM_DEFS).value)
    assert "unknown mnemonic 'NACW0P0X'" in str(info.value)
    path.write_text("obt,AOCMS_PHASE\n1000,GSEP\n")
    live = LiveTm(path, TM_DEFS)
    live.poll()
    append(path, b"1001,WOLF\n")
    with pytest.raises(TelemetryError, match=r"^bad.csv:3: AOCMS_PHASE \(column 2\) must be one of .*found 'WOLF'$"):
        live.poll()


def test_a_header_without_rows_is_no_telemetry_yet():
    path = Path("header.csv")
    path.write_text("obt,NACW0P00\n")
    live = LiveTm(path, TM_DEFS)
    assert live.poll() is None
    append(path, b"1000,1\n")
    assert live.poll().files[0].times.tolist() == [1000.0]


def test_truncation_replacement_removal_and_rewriting_are_errors():
    text = "obt,NACW0P00\n1000,1\n1001,2\n"
    cases = {
        "truncated": lambda p: os.truncate(p, 10),
        "replaced": lambda p: (Path("new.csv").write_text(text + "1002,3\n"), os.replace("new.csv", p)),
        "removed": lambda p: os.remove(p),
        "rewritten": lambda p: p.write_text(text.replace("1001,2", "1001,7") + "1002,3\n"),  # same inode, longer
    }
    messages = {}
    for name, change in cases.items():
        path = Path(f"{name}.csv")
        path.write_text(text)
        live = LiveTm(path, TM_DEFS)
        assert live.poll().files[0].times.size == 2
        change(path)
        with pytest.raises(TelemetryError) as info:
            live.poll()
        messages[name] = str(info.value)
    assert messages == {
        "truncated": "truncated.csv: the TM file was truncated while being followed: 10 bytes now, 27 read before; "
                     "a live TM file must only grow",
        "replaced": "replaced.csv: the TM file was replaced by another file while being followed (27 bytes read): "
                    "a live TM file must only grow; follow the new file from its start",
        "removed": "removed.csv: the TM file was removed while being followed (27 bytes read): "
                   "the TM read so far can no longer be checked against it",
        "rewritten": "rewritten.csv: the TM file was rewritten while being followed (bytes 0 to 27 changed): "
                     "a live TM file must only grow",
    }


def test_a_missing_file_is_waited_for_until_the_timeout():
    clock = {"now": 0.0}
    live = LiveTm("later.csv", TM_DEFS, appear_timeout_s=30, clock=lambda: clock["now"])
    assert live.poll() is None
    clock["now"] = 29.0
    assert live.poll() is None
    Path("later.csv").write_text("obt,NACW0P00\n1000,1\n")
    assert live.poll().files[0].times.size == 1
    late = LiveTm("never.csv", TM_DEFS, appear_timeout_s=30, clock=lambda: clock["now"])
    assert late.poll() is None
    clock["now"] = 60.0
    with pytest.raises(TelemetryError) as info:
        late.poll()
    assert str(info.value) == ("never.csv: TM file not found: waited 31 s for it to appear "
                               "(is the TM export or fcp replay writing it to this path?)")


def test_size_bound_and_non_regular_files():
    path = Path("big.csv")
    path.write_text("obt,NACW0P00\n1000,1\n")
    live = LiveTm(path, TM_DEFS, max_bytes=30)
    live.poll()
    append(path, b"1001,2\n1002,3\n")
    with pytest.raises(TelemetryError, match=r"^big.csv: the TM file is larger than the 30 bytes bound \(34 bytes\)"):
        live.poll()
    os.mkfifo("fifo.csv")
    with pytest.raises(TelemetryError, match=r"^fifo.csv: the TM file is a FIFO \(named pipe\), not a regular file"):
        LiveTm("fifo.csv", TM_DEFS).poll()


def test_wait_until_a_date_or_an_event():
    path = Path("pass.csv")
    data = pass_text(rows=200).encode()
    ends = [i + 1 for i, byte in enumerate(data) if byte == 0x0A]
    written = {"lines": 1}

    def sleep(_seconds):  # the writer adds 10 rows per poll interval
        written["lines"] = min(written["lines"] + 10, len(ends))
        path.write_bytes(data[:ends[written["lines"] - 1]])

    clock = {"now": 0.0}

    def tick():
        clock["now"] += 0.5
        return clock["now"]

    path.write_bytes(data[:ends[0]])
    live = LiveTm(path, TM_DEFS)
    tm = live.wait_until(TimePoint(1005.0, OBT), timeout_s=100, poll_interval_s=1, sleep=sleep, clock=tick)
    assert live.covered_until.seconds >= 1005.0 and tm.files[0].times[-1] == live.covered_until.seconds
    entry = live.wait_until(lambda tm: tm.event("AOCMS_PHASE", lambda v: v == "WOLP", "WOLP entry"),
                            timeout_s=100, sleep=sleep, clock=tick)
    assert (entry.value, entry.time, entry.line) == ("WOLP", TimePoint(1000 + 66 / 8, OBT), 68)
    with pytest.raises(TmWaitTimeout) as info:
        live.wait_until(2000.0, timeout_s=3, sleep=sleep, clock=tick)
    covered = live.covered_until
    assert 1012 < covered.seconds < 2000  # it grew while waiting, and never reached the date
    assert str(info.value) == f"pass.csv: TM up to 2000.0 not met after 3 s: the TM covers until {covered}"
    recorded = RecordedTm(path, TM_DEFS)
    assert recorded.wait_until(1010.0, timeout_s=10).files[0].times[-1] == covered.seconds
    with pytest.raises(TmWaitTimeout, match=f"in recorded TM, which does not grow: the TM covers until {covered}$"):
        recorded.wait_until(2000.0, timeout_s=10)


def test_polls_parse_each_byte_once_however_many_polls(monkeypatch):
    """Incremental: the bytes given to the reader's parser over a hundred polls are the file's
    bytes, once (a re-parse per poll would make it quadratic)."""
    fed = []
    original = live_tm._TmParser.feed
    monkeypatch.setattr(live_tm._TmParser, "feed", lambda self, data, offset: (fed.append(len(data)), original(self, data, offset))[1])
    data = pass_text(rows=3000).encode()
    path = Path("pass.csv")
    follow_in_pieces(path, data, list(range(997, len(data), len(data) // 100)))
    assert sum(fed) == len(data) and len(fed) > 100


def test_the_sampled_rows_given_to_telemetry_are_those_it_finds_itself():
    """The live Telemetry is handed each mnemonic's sampled rows, kept as the file grows; at every
    poll they are what a Telemetry of the same rows finds by scanning the columns."""
    from fcp.tm.telemetry import Telemetry

    # NACW0P00 in every row, NACW0G06 from the first row at 1 Hz, NACW0P02 from row 3 on, with a
    # missing sample at row 50; AOCMS_PHASE missing in rows 10 to 19
    lines = ["obt,NACW0P00,NACW0G06,NACW0P02,AOCMS_PHASE"]
    for k in range(300):
        lines.append(",".join([repr(1000 + k / 8), f"{k}e-6", "8.74" if k % 8 == 0 else "",
                               f"{k}e-7" if k >= 3 and k != 50 else "", "" if 10 <= k < 20 else "GSEP"]))
    text = "\n".join(lines) + "\n"
    data = text.encode()
    rng = np.random.default_rng(2)
    cuts = np.sort(rng.choice(np.arange(1, len(data)), size=40, replace=False)).tolist()
    live, results = follow_in_pieces(Path("sparse.csv"), data, cuts)
    checked = 0
    for tm in results:
        if tm is None:
            continue
        tm_file = tm.files[0]
        scanned = Telemetry([tm_file])
        for mnemonic, column in tm_file.columns.items():
            if not column.present.any():
                continue
            np.testing.assert_array_equal(tm._series(mnemonic)[1], scanned._series(mnemonic)[1])
            np.testing.assert_array_equal(tm._sample_times(mnemonic), scanned._sample_times(mnemonic))
            checked += 1
    assert checked > 100
    assert live._sampled["NACW0P00"] is None  # the shared row numbers
    assert all(live._sampled[m] is not None for m in ("NACW0G06", "NACW0P02", "AOCMS_PHASE"))


def test_gaps_and_nan_in_live_tm_are_the_errors_of_recorded_tm():
    """A window with a missing sample, a NaN snapshot: the same messages, naming the same lines."""
    rows = [f"{1000 + k / 8!r},{'nan' if k == 30 else repr(k * 1e-6)}" for k in range(80) if k != 50]
    data = ("obt,NACW0P02\n" + "\n".join(rows) + "\n").encode()
    path = Path("gap.csv")
    live, results = follow_in_pieces(path, data, list(range(7, len(data), 97)))
    recorded = RecordedTm(path, TM_DEFS).poll()
    for tm in (results[-1], recorded):
        with pytest.raises(TelemetryError) as gap:
            tm.window("NACW0P02", TimePoint(1000.0, OBT), 9.0, 8.0)
        with pytest.raises(TelemetryError) as nan:
            tm.snapshot("NACW0P02", "at", TimePoint(1003.75, OBT))
        # row k is on line k + 2 up to the missing row 50, then on line k + 1: row 51 is on line 52
        assert str(gap.value) == ("gap.csv:52: NACW0P02 window OBT 1000.000 s + 9 s: gap of 0.250 s after OBT 1006.125 s "
                                  "(expected a sample every 0.125 s at 8 Hz): the TM has missing samples")
        assert str(nan.value) == "gap.csv:32: NACW0P02 is NaN at OBT 1003.750 s: the sample is invalid"
