"""The TC history in TM: where each TC of a stack was released (its identifier's sample in the TC
history mnemonic, ``tc_history: true`` in tm.yaml), and the TM time an execution has reached.
"""
from __future__ import annotations

from fcp.errors import Problem, TelemetryError
from fcp.language.timebase import TimePoint
from fcp.tm.telemetry import Telemetry


def tm_head(tm: Telemetry) -> TimePoint | None:
    """The time of the latest TM sample (the TM time an execution has reached)."""
    last = [float(f.times[-1]) for f in tm.files if f.times.size]
    return TimePoint(max(last), tm.base) if last else None


def releases_in_tm(tm: Telemetry, history_mnemonic: str, ids: list[str]) -> list[dict | None]:
    """Where each TC of ``ids`` (the stack's identifiers, in release order) is released in the TC
    history of ``tm``: the first sample of its identifier after the previous TC's release; samples
    of the same identifier that follow before the next TC's are retries, and the last of them is
    the release whose effect is verified.  None for a TC the history does not show."""
    try:
        tm_file, rows = tm._series(history_mnemonic)
    except TelemetryError:
        return [None] * len(ids)
    values = [str(v) for v in tm_file.columns[history_mnemonic].values[rows]]
    out: list[dict | None] = []
    k = 0
    for index, tc_id in enumerate(ids):
        j = next((i for i in range(k, len(values)) if values[i] == tc_id), None)
        if j is None:
            out.append(None)
            continue
        following = ids[index + 1] if index + 1 < len(ids) else None
        while following != tc_id and j + 1 < len(values) and values[j + 1] == tc_id:
            j += 1
        row = int(rows[j])
        out.append({"time": TimePoint(float(tm_file.times[row]), tm_file.base), "file": tm_file.path,
                    "line": int(tm_file.lines[row])})
        k = j + 1
    return out


def history_problem(display: str, message: str) -> TelemetryError:
    return TelemetryError(Problem(display, None, None, message))
