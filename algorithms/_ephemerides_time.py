"""UTC to TDB for the ephemerides (RO-MMT-TN-2180 §5.2.2.1), part of :mod:`fcp.algorithms.ephemerides`
(import from there): TAI - UTC from ERFA's leap-second table, through the one UTC parser of fcp
(:mod:`fcp.algorithms.timescales`), and TDB seconds since J2000 of UTC dates.
"""
from __future__ import annotations

import datetime as _dt
from collections.abc import Iterable

import numpy as np

from fcp.algorithms import timescales
from fcp.algorithms.errors import AlgorithmInputError


_DAY_S = 86400.0
_TT_MINUS_TAI_S = 32.184
_J2000_ORDINAL = _dt.date(2000, 1, 1).toordinal()


# --------------------------------------------------------------------------------------------
# Time
# --------------------------------------------------------------------------------------------

def _utc_date(value, name: str) -> timescales.UtcDate:
    """The UTC date of an ISO string or an aware datetime, by the program's one UTC parser."""
    try:
        if isinstance(value, _dt.datetime):
            return timescales.from_datetime(value)
        return timescales.parse_utc(value)
    except timescales.UtcError as exc:
        raise AlgorithmInputError(f"{name}: {exc}") from None


def _tai_minus_utc(date: timescales.UtcDate, name: str) -> float:
    try:
        return timescales.tai_minus_utc_s(date)
    except timescales.UtcError as exc:
        raise AlgorithmInputError(f"{name}: {exc}; give TDB seconds directly") from None


def _as_list(values) -> tuple[list, bool]:
    if isinstance(values, (str, _dt.datetime)):
        return [values], True
    if isinstance(values, np.ndarray):
        return list(values.ravel()), values.ndim == 0
    if isinstance(values, Iterable):
        return list(values), False
    return [values], True


def tai_minus_utc_s(utc):
    """TAI - UTC (s) from the maintained leap-second table (fcp.algorithms.timescales: ERFA's
    ``dat`` updated with the IERS file of astropy-iers-data; a date beyond the table's validity
    gives a notice).

    The value is that of the UTC *date*, so ``2016-12-31T23:59:59Z`` and ``2016-12-31T23:59:60Z``
    give 36 s and ``2017-01-01T00:00:00Z`` gives 37 s.

    Parameters
    ----------
    utc : str, datetime or sequence of them
        ISO 8601 UTC (``...Z``) strings or timezone-aware datetimes.

    Returns
    -------
    int for one value, ndarray of int, shape (N,), for a sequence.
    """
    items, scalar = _as_list(utc)
    out = [int(_tai_minus_utc(_utc_date(v, "utc"), "utc")) for v in items]
    return out[0] if scalar else np.array(out, dtype=int)


def utc_to_tdb_seconds(iso_utc_strings_or_datetimes):
    """TDB seconds since J2000 (2000-01-01T12:00:00 TDB) of UTC times.

    ``TT = UTC + (TAI - UTC) + 32.184 s`` with TAI - UTC from the maintained leap-second table
    (:func:`tai_minus_utc_s`), then ``TDB = TT + 0.001657 s * sin(g)``, with
    ``g = 357.53 deg + 0.98560028 deg/day * d`` the Earth's mean anomaly and d the TT days from
    J2000 (Explanatory Supplement to the Astronomical Almanac; USNO Circular 179 eq. 2.6 without
    its 22 us term).  The neglected periodic terms reach 50 us (against ERFA's full series ``dtdb``
    over 1995-2035, tests/algorithms/test_oem_trajectory.py; "~30 us" was said here before); the Earth moves
    at 30 km/s, so they shift positions by < 1.5 m: irrelevant for km-level ephemerides.  A date beyond the
    validity of the leap-second table keeps its last TAI - UTC and gives a notice
    (fcp.algorithms.timescales): a leap second announced since would shift it by 1 s.

    Parameters
    ----------
    iso_utc_strings_or_datetimes : str, datetime, or sequence of them
        ISO 8601 UTC with a trailing ``Z`` (``2020-01-05T07:48:00Z``, fractional seconds and
        ``23:59:60`` on a leap-second day allowed) or timezone-aware datetimes.  Naive datetimes
        are refused: UTC is never assumed silently.

    Returns
    -------
    float for one value, ndarray, shape (N,), s, for a sequence.

    Raises
    ------
    AlgorithmInputError
        On a malformed time, a naive datetime or a date before 1972-01-01.
    """
    items, scalar = _as_list(iso_utc_strings_or_datetimes)
    name = "utc"
    tt = np.empty(len(items))
    for k, value in enumerate(items):
        date = _utc_date(value, name)
        dat = _tai_minus_utc(date, name)
        tt[k] = ((date.ordinal - _J2000_ORDINAL) * _DAY_S - 43200.0 + date.seconds_of_day) + dat + _TT_MINUS_TAI_S
    tdb = timescales.tt_to_tdb_seconds(tt)
    return float(tdb[0]) if scalar else tdb
