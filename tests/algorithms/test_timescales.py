"""One UTC parser for the whole program, leap seconds from a maintained table, and a visible
warning for a date beyond the table's validity (fcp.algorithms.timescales)."""
from __future__ import annotations

import json
import warnings

import erfa
import pytest

from fcp.algorithms import ephemerides as eph
from fcp.algorithms import timescales
from fcp.tm.csv_reader import read_tm_csv
from fcp.language.timebase import TimeBaseError, format_utc, parse_utc

from tests.conftest import REPO

AC0172 = REPO / "procedures" / "rosetta" / "FCP-AC0172.yaml"
SECOND = 1.0


def test_the_leap_second_of_2016_parses_and_counts():
    before, leap, after = (parse_utc(t) for t in ("2016-12-31T23:59:59Z", "2016-12-31T23:59:60Z", "2017-01-01T00:00:00Z"))
    assert after - before == 2.0 * SECOND
    assert leap - before == 1.0 * SECOND and after - leap == 1.0 * SECOND


def test_engine_and_ephemerides_agree_across_a_leap_second():
    texts = ["2016-12-31T23:59:59.25Z", "2016-12-31T23:59:60.5Z", "2017-01-01T00:00:00.75Z"]
    engine = [parse_utc(t) for t in texts]
    tdb = eph.utc_to_tdb_seconds(texts)
    for k in (1, 2):
        assert engine[k] - engine[0] == pytest.approx(tdb[k] - tdb[0], abs=1e-6 * SECOND)


def test_second_60_only_on_a_leap_second_day():
    with pytest.raises(TimeBaseError) as error:
        parse_utc("2020-12-31T23:59:60Z")
    assert str(error.value) == ("'2020-12-31T23:59:60Z' is not a valid UTC time of day (seconds = 60 exist only in "
                                "the last minute of a leap-second day, such as 2016-12-31T23:59:60Z)")


def test_format_is_the_inverse_of_parse_across_the_leap_second():
    for text in ("2016-12-31T23:59:59.000Z", "2016-12-31T23:59:60.000Z", "2016-12-31T23:59:60.500Z",
                 "2017-01-01T00:00:00.000Z", "2004-03-02T07:17:44.500Z", "1972-01-01T00:00:00.000Z"):
        assert format_utc(parse_utc(text)) == text


def test_tai_minus_utc_is_37_s_in_2020_as_erfa_says():
    assert timescales.tai_minus_utc_s(timescales.parse_utc("2020-06-01T00:00:00Z")) == 37.0
    assert eph.tai_minus_utc_s("2020-06-01T00:00:00Z") == 37
    assert erfa.dat(2020, 6, 1, 0.0) == 37.0
    # and continuous UTC seconds count the 27 leap seconds since 1972
    assert parse_utc("2020-06-01T00:00:00Z") == 1590969600.0 + 27


def test_the_table_is_the_iers_file_with_its_expiry():
    table = timescales.leap_second_table()
    assert table.values[0] == 10.0 and table.values[-1] == 37.0
    assert table.expires > erfa.leap_seconds.expires.date()  # the IERS file knows more than ERFA's built-in table
    assert table.source.startswith("IERS Leap_Second.dat of astropy-iers-data ")


def test_a_date_in_2040_gives_a_notice_not_a_python_warning():
    table = timescales.leap_second_table()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # neither ERFA's 'dubious year' nor ours escapes the collector
        with timescales.collect_notices() as notices:
            before = parse_utc("2039-12-31T23:59:59Z")
            assert parse_utc("2040-01-01T00:00:00Z") - before == 1.0 * SECOND
    assert notices == [
        f"UTC dates from {table.expires.isoformat()} on (first: 2039-12-31T23:59:59Z) lie beyond the validity of the "
        f"leap-second table ({table.source}): TAI - UTC is taken as 37 s, and a leap second announced since would "
        "make them 1 s off; update the table (pip install -U astropy-iers-data)"]


def test_without_a_collector_the_notice_is_a_warning_for_library_users():
    with pytest.warns(timescales.LeapSecondTableWarning, match=r"^UTC dates from .* \(first: 2040-01-01T00:00:00Z\)"):
        eph.utc_to_tdb_seconds("2040-01-01T00:00:00Z")


@pytest.mark.slow
def test_a_dry_run_in_2040_warns_on_the_terminal_in_the_report_and_the_checklist(invoke, tmp_path):
    result = invoke("dry-run", AC0172, "--param", "source=keplerian", "--param", "start_utc=2040-06-01T00:00:00Z",
                    "--param", "obt_at_start=8000000", "--param", "t_upload=7990000", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    table = timescales.leap_second_table()
    notice = (f"UTC dates from {table.expires.isoformat()} on (first: 2040-06-01T00:00:00Z) lie beyond the validity "
              f"of the leap-second table ({table.source}): TAI - UTC is taken as 37 s, and a leap second announced "
              "since would make them 1 s off; update the table (pip install -U astropy-iers-data)")
    assert f"  WARNING time scales: {notice}\n" in result.output
    assert "1 TCs, 1 warnings)" in result.output
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert report["time_scale_warnings"] == [notice] and report["warnings"] == []
    assert f"- **time scales** — {notice}" in (tmp_path / "run" / "checklist.md").read_text()


@pytest.mark.slow
def test_a_dry_run_within_the_table_has_no_time_scale_warning(invoke, tmp_path):
    result = invoke("dry-run", AC0172, "--param", "source=keplerian", "--param", "start_utc=2004-06-01T00:00:00Z",
                    "--param", "obt_at_start=8000000", "--param", "t_upload=7990000", "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    assert json.loads((tmp_path / "run" / "report.json").read_text())["time_scale_warnings"] == []


def test_utc_tm_sampled_across_the_leap_second_is_regular(tmp_path):
    rows = ["utc,NACW0P00", "2016-12-31T23:59:59.5Z,1", "2016-12-31T23:59:60Z,2", "2016-12-31T23:59:60.5Z,3",
            "2017-01-01T00:00:00Z,4", "2017-01-01T00:00:00.5Z,5"]
    path = tmp_path / "utc.csv"
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")
    tm = read_tm_csv(path, _tm_defs(), "utc.csv")
    assert [b - a for a, b in zip(tm.times[:-1], tm.times[1:])] == [0.5] * 4


def _tm_defs():
    from fcp.language.mission import load_mission
    from fcp.resources import data_dir

    return load_mission(data_dir("procedures") / "rosetta").tm
