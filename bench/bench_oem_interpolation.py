"""OEM trajectories: fcp's vectorised interpolation vs the ``oem`` reader's own, per date.

Run: ``.venv/bin/python bench/bench_oem_interpolation.py`` (standalone).

It writes an hourly OEM (LAGRANGE 7, 30 days, 721 states) of a Keplerian orbit, reads it once, then
interpolates 2,000 dates with the reader's ``OrbitEphemerisMessage(epoch)`` (the baseline, one
astropy ``Time`` per date) and with ``fcp.algorithms.oem_trajectory.interpolate`` (all dates at
once), and prints the CPU time per date of each and their ratio; then fcp's time for the 525,601
dates of a year at 60 s from an hourly OEM of 368 days.  The positions agree to 1e-6 km.
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fcp.algorithms import oem_trajectory  # noqa: E402
from tests import oem_files  # noqa: E402
from tests.synthetic_orbits import DAY_S, kepler_km, kepler_velocity_km_s, spacecraft_elements  # noqa: E402

ORBIT = spacecraft_elements(1.4e8)


def write(folder: Path, days: int) -> Path:
    epochs = oem_files.calendar("2004-06-01T00:00:00", 3600.0, days * 24 + 1)
    t = oem_files.tdb_seconds(epochs, "TDB")
    states = np.hstack([kepler_km(t, **ORBIT), kepler_velocity_km_s(t, **ORBIT)])
    return oem_files.write(folder / f"{days}.oem", [oem_files.Segment(epochs, states, system="TDB", degree=7)])


def cpu(function) -> tuple[float, object]:
    start = time.process_time()
    out = function()
    return time.process_time() - start, out


def main() -> None:
    import oem
    from astropy.time import Time

    with tempfile.TemporaryDirectory() as folder:
        path = write(Path(folder), 30)
        segment = oem_trajectory.read_oem(path).segments[0]
        library = oem.OrbitEphemerisMessage.open(path)
        dates = np.linspace(segment.tdb_s[0] + 1.0, segment.tdb_s[-1] - 1.0, 2000)
        baseline, theirs = cpu(lambda: np.array(
            [library(Time(2451545.0, x / DAY_S, format="jd", scale="tdb")).position for x in dates]))
        ours_s, ours = cpu(lambda: oem_trajectory.interpolate(segment, dates, str))
        print(f"reader's interpolator: {baseline / dates.size * 1e6:9.1f} us a date (baseline)")
        print(f"fcp's interpolator:    {ours_s / dates.size * 1e6:9.1f} us a date, ratio {ours_s / baseline:.4f}; "
              f"largest difference {np.max(np.abs(ours - theirs)):.1e} km")
        year = oem_trajectory.read_oem(write(Path(folder), 368)).segments[0]
        grid = year.tdb_s[0] + 60.0 * np.arange(525_601)
        seconds, _ = cpu(lambda: oem_trajectory.interpolate(year, grid, str))
        print(f"a year at 60 s (525,601 dates): {seconds:.2f} s CPU; the reader at its pace: "
              f"{baseline / dates.size * grid.size / 3600:.1f} h")


if __name__ == "__main__":
    main()
