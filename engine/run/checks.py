"""Check results as the operator reads them: one line of value, limit and margin."""
from __future__ import annotations


def check_text(check: dict) -> str:
    from fcp.run.artefacts import format_value

    unit = f" {check['unit']}" if check.get("unit") and check["unit"] != "1" else ""
    if check.get("problem"):  # NaN or inf: no worst value nor margin to show
        limit = check["limit"]
        shown = " and ".join(format_value(x) for x in limit) if isinstance(limit, list) else format_value(limit)
        return f"{check['expression']}: {check['problem']} (limit {check['comparison']} {shown}{unit})"
    if check["comparison"] == "within":
        if check["value"] is None:
            return f"{check['expression']} never seen"
        return f"{check['expression']} after {format_value(check['value'])} s, limit {format_value(check['limit'])} s"
    text = f"{check['expression']} = {format_value(check['worst'])}{unit}, limit {check['comparison']} {format_value(check['limit'])}{unit}"
    if check.get("margin") is not None:
        text += f", margin {format_value(check['margin'])}{unit}"
    return text
