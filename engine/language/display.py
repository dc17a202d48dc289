"""How fcp writes a value of a run for people: numbers to 6 significant digits, dates, booleans,
long arrays shortened. One form for the checklists, the check lines and the terminal."""
from __future__ import annotations

import numpy as np


def format_value(value, digits: int = 6) -> str:
    """Compact human form of a report value (numbers to 6 significant digits)."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.{digits}g}"
    if isinstance(value, dict) and "base" in value and "seconds" in value:
        return value.get("utc") or f"OBT {value['seconds']:.3f} s"
    if isinstance(value, (list, tuple, np.ndarray)):
        items = list(value)
        if len(items) > 8:
            return "[" + ", ".join(format_value(v, digits) for v in items[:3]) + f", ... ({len(items)} values)]"
        return "[" + ", ".join(format_value(v, digits) for v in items) + "]"
    return str(value)
