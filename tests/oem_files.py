"""CCSDS OEM files written by hand (KVN, CCSDS 502.0-B-2 §5) for the OEM tests, from the Keplerian
orbits of tests/synthetic_orbits.py or any state arrays.  Dates are calendar texts uniform in the
segment's time system; their TDB is computed with astropy (independent of fcp's timescales)."""
from __future__ import annotations

import datetime as dt
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class Segment:
    epochs: list[str]
    states: np.ndarray  # (N, 6) km, km/s
    center: str = "SUN"
    frame: str = "EME2000"
    system: str = "UTC"
    interpolation: str | None = "LAGRANGE"
    degree: int | None = 7
    useable: tuple[str, str] | None = None
    extra: list[str] = field(default_factory=list)  # more metadata lines


def calendar(start: str, step_s: float, count: int) -> list[str]:
    """``count`` dates ``start + k step_s`` written ``YYYY-MM-DDThh:mm:ss.ffffff`` (calendar
    arithmetic: uniform in any time system that has no leap second inside the span)."""
    origin = dt.datetime.fromisoformat(start)
    return [(origin + dt.timedelta(seconds=k * step_s)).strftime("%Y-%m-%dT%H:%M:%S.%f") for k in range(count)]


def tdb_text(tdb_s: float) -> str:
    """TDB seconds since J2000 written as a TDB calendar date to the nanosecond (exact decimal
    arithmetic on the float's binary value, so that reading it back gives the float to < 1e-8 s)."""
    import decimal

    ns = int((decimal.Decimal(float(tdb_s)) * 10**9).to_integral_value(decimal.ROUND_HALF_EVEN))
    whole, fraction = divmod(ns, 10**9)
    when = dt.datetime(2000, 1, 1, 12) + dt.timedelta(seconds=whole)
    return when.strftime("%Y-%m-%dT%H:%M:%S.") + f"{fraction:09d}"


def tdb_seconds(texts, system: str) -> np.ndarray:
    """TDB seconds since J2000 of dates written in ``system``, by astropy (GPS = TAI - 19 s)."""
    from astropy.time import Time, TimeDelta

    scale = "tai" if system == "GPS" else system.lower()
    times = Time(list(texts), format="isot", scale=scale, precision=9)
    if system == "GPS":
        times = times + TimeDelta(19.0, format="sec")
    j2000 = Time("2000-01-01T12:00:00", scale="tdb")
    return np.asarray((times.tdb - j2000).sec, dtype=float)


def kvn(segments: list[Segment], version: str = "2.0") -> str:
    lines = [f"CCSDS_OEM_VERS = {version}", "CREATION_DATE = 2026-12-15T00:00:00", "ORIGINATOR = FCP TESTS", ""]
    for s in segments:
        lines += ["META_START", "OBJECT_NAME = ROSETTA", "OBJECT_ID = 2004-006A", f"CENTER_NAME = {s.center}",
                  f"REF_FRAME = {s.frame}", f"TIME_SYSTEM = {s.system}", f"START_TIME = {s.epochs[0]}"]
        if s.useable:
            lines += [f"USEABLE_START_TIME = {s.useable[0]}", f"USEABLE_STOP_TIME = {s.useable[1]}"]
        lines += [f"STOP_TIME = {s.epochs[-1]}"]
        if s.interpolation:
            lines += [f"INTERPOLATION = {s.interpolation}", f"INTERPOLATION_DEGREE = {s.degree}"]
        lines += s.extra + ["META_STOP", ""]
        lines += [f"{e} " + " ".join(f"{v:.16e}" for v in row) for e, row in zip(s.epochs, s.states)]
        lines += [""]
    return "\n".join(lines) + "\n"


def write(path: Path, segments: list[Segment], version: str = "2.0") -> Path:
    path.write_text(kvn(segments, version))
    return path


def line_of(path: Path, text: str, occurrence: int = 1) -> int:
    """Number of the line of ``path`` that starts with ``text`` (its ``occurrence``-th)."""
    seen = 0
    for number, line in enumerate(Path(path).read_text().splitlines(), start=1):
        if line.startswith(text):
            seen += 1
            if seen == occurrence:
                return number
    raise AssertionError(f"{text!r} not in {path}")
