"""Judging TC verifiers against TM during an execution: each stage's condition in its window,
counted from the release (fcp.language.verifiers defines and parses them; fcp.tm.tc_history finds
the releases in recorded TM).

Windows are judged on TM time (the OBT of the samples), never on the wall clock.
"""
from __future__ import annotations

import numpy as np

from fcp.errors import TelemetryError
from fcp.language.timebase import TimePoint
from fcp.language.verifiers import COMPARISONS, Outcome, Verifier
from fcp.tm.tc_history import tm_head
from fcp.tm.telemetry import Telemetry


def judge(verifier: Verifier, tm: Telemetry, release: TimePoint, final: bool) -> dict:
    """The outcome of ``verifier`` on ``tm`` for a release at ``release`` (TM time).

    ``final``: the TM will not grow (a recorded file), so a window the TM does not reach is
    *unverified* instead of *pending*."""
    open_s, close_s = release.seconds + verifier.start_s, release.seconds + verifier.stop_s
    result = {"stage": verifier.stage, "condition": verifier.condition, "release": release.to_json(),
              "window": [TimePoint(open_s, release.base).to_json(), TimePoint(close_s, release.base).to_json()]}
    try:
        tm_file, rows = tm._series(verifier.mnemonic)
    except TelemetryError:
        rows = None
    if rows is None or rows.size == 0:
        head = tm_head(tm)
        covered = head is not None and head.seconds >= close_s
        outcome = Outcome.TIMEOUT if covered else (Outcome.UNVERIFIED if final else Outcome.PENDING)
        return {**result, "outcome": outcome.value, "note": f"{verifier.mnemonic} has no sample in the TM"}
    times = tm._sample_times(verifier.mnemonic)
    inside = rows[(times >= open_s - 1e-6) & (times <= close_s + 1e-6)]
    column = tm_file.columns[verifier.mnemonic]
    values = column.values[inside]
    test = COMPARISONS[verifier.op][0]
    if values.dtype.kind == "f":
        ok = ~np.isnan(values) & np.asarray(test(values, float(verifier.value)), dtype=bool)
    else:
        ok = np.asarray([bool(test(str(v), str(verifier.value))) for v in values], dtype=bool)
    if ok.any():
        row = int(inside[int(np.argmax(ok))])
        seen = TimePoint(float(tm_file.times[row]), tm_file.base)
        return {**result, "outcome": Outcome.PASSED.value, "seen": seen.to_json(),
                "after_release_s": round(seen.seconds - release.seconds, 6),
                "file": tm_file.path, "line": int(tm_file.lines[row])}
    # the TM reached (its latest row, any mnemonic): a sparse mnemonic (a report per TC) that
    # has no sample in a window the TM covers did not come
    last = tm_head(tm).seconds
    if last >= close_s - 1e-6:
        outcome = Outcome.TIMEOUT
    else:
        outcome = Outcome.UNVERIFIED if final else Outcome.PENDING
    out = {**result, "outcome": outcome.value, "tm_until": TimePoint(last, tm_file.base).to_json()}
    if outcome is Outcome.UNVERIFIED:
        out["note"] = (f"the TM ends at {TimePoint(last, tm_file.base)}, before the window closes at "
                       f"{TimePoint(close_s, tm_file.base)}")
    return out
