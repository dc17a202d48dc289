"""What a run produces, assembled from what its steps did: the TC stack (canonical, hashed), the
report (report.json) and the plots' data, as a :class:`RunResult`; engine/run/artefacts.py writes
them into the run folder."""
from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from fcp.errors import EXIT_HOLD, EXIT_OK, InvalidInput, Problem
from fcp.language.checks import CheckResult
from fcp.language.procedure_model import Procedure
from fcp.run import canonical
from fcp.run import waivers
from fcp.run.run_tm import RunTelemetry

SCHEMA_VERSION = 1


@dataclass
class RunResult:
    procedure: Procedure
    report: dict
    stack: dict | None
    plots: list[dict]
    simulated_tm: dict[str, Path]
    exit_code: int
    stopped_by: CheckResult | None = None
    workdir: Path | None = None

    def cleanup(self) -> None:
        if self.workdir is not None:
            shutil.rmtree(self.workdir, ignore_errors=True)


def plots_data(p: Procedure, step_outputs: dict[str, dict], evaluate: Callable[[Any, str], Any]) -> list[dict]:
    """The data of each plot whose steps produced their outputs."""
    out = []
    for plot in p.plots:
        exprs = p.plot_exprs[plot["id"]]
        needed = {ref.split(".")[1] for ref in p.plot_refs[plot["id"]] if ref.startswith("steps.")}
        if not all(s in step_outputs and step_outputs[s] for s in needed):
            continue
        data = {k: np.asarray(evaluate(v, f"plot '{plot['id']}' {k}"), dtype=float) for k, v in exprs.items()}
        out.append({"id": plot["id"], "title": plot["title"], "x": data["x"], "y": data["y"],
                    "markers": data.get("markers"), "xlabel": plot["x"].get("label", ""),
                    "ylabel": plot["y"].get("label", ""), "labels": plot["y"].get("labels"), "xlim": plot.get("xlim"),
                    "z": data.get("z"), "zlabel": (plot.get("z") or {}).get("label", ""),
                    "points": (data["points_x"], data["points_y"]) if "points_x" in data else None})
    return out


@dataclass
class RunState:
    """What a run was given and what its steps left: parameters, stack, checks, records and TM."""

    dry_run: bool
    operator: str | None
    waivers: dict[str, str]  # check id -> reason
    approval: dict | None  # engine/run/approvals.py: the record of report.json; None: not checked
    params: dict[str, tuple[Any, str]]  # name -> (value, where it came from)
    stack: list[dict]
    checks: list[CheckResult]
    step_records: list[dict]
    tm: RunTelemetry
    workdir: Path


def assemble(p: Procedure, state: RunState, selected: list[str], stopped: CheckResult | None,
             plots: list[dict]) -> RunResult:
    header = {"id": p.id, "title": p.title if hasattr(p, "title") else p.raw["title"], "version": p.version,
              "mission": p.mission.name, "spacecraft": p.mission.spacecraft, "sha256": p.sha256,
              "file": Path(p.display).name}
    stack = None
    if stopped is None:
        stack = tc_stack(p, header, state.dry_run, selected, state.params, state.stack)
    status = "stopped" if stopped else "completed"
    exit_code = EXIT_HOLD if stopped else EXIT_OK
    warnings = [c for c in state.checks if c.status == "failed" and c.severity == "warn"]
    report = {
        "schema": "fcp/report", "schema_version": SCHEMA_VERSION,
        "procedure": header, "dry_run": state.dry_run, "phases": selected, "status": status, "exit_code": exit_code,
        "stopped_by": None if not stopped else {"check": stopped.id, "value": stopped.worst, "limit": stopped.limit,
                                                "unit": stopped.unit, "margin": stopped.margin},
        "operator": state.operator,
        "parameters": {k: {"value": v, "source": src, "unit": str(p.parameters[k].unit)} for k, (v, src) in state.params.items()},
        "telemetry": {"files": [f.provenance() for f in state.tm.files.values()], "items": state.tm.provenance,
                      "simulated": sorted(state.tm.simulated)},
        "spacecraft": _spacecraft_entries(p),
        "steps": [_record_json(r) for r in state.step_records],
        "checks": [c.to_json() for c in state.checks],
        "waivers": waivers.waiver_records(state.waivers, state.operator, state.checks, state.step_records),
        "warnings": [c.id for c in warnings],
        "time_scale_warnings": [],  # filled by Runner.run(), once every date has been read
        "tc_stack_sha256": stack["sha256"] if stack else None,
        "plots": [f"plots/{pl['id']}.png" for pl in plots],
        "approval": state.approval if state.approval is not None else _not_checked(p),
    }
    report = canonical.plain(report, nonfinite="text")  # a NaN check value is shown as "NaN"
    return RunResult(p, report, stack, plots, dict(state.tm.simulated), exit_code, stopped, state.workdir)


def tc_stack(p: Procedure, header: dict, dry_run: bool, selected: list[str], params: dict, commands: list[dict]) -> dict:
    """tc_stack.json: the TCs in order with the parameters they were computed from, and its hash."""
    body = {"procedure": header, "dry_run": dry_run, "phases": selected,
            "parameters": {k: v for k, (v, _) in params.items()}, "commands": commands}
    try:
        body = canonical.plain(body)
        digest = canonical.sha256(body)
    except canonical.NotCanonical as exc:  # checks catch TC values; this is the last guard
        raise InvalidInput(Problem(p.display, None, None, f"cannot write the TC stack: {exc}")) from None
    return {"schema": "fcp/tc_stack", "schema_version": SCHEMA_VERSION, **body, "sha256": digest}


def _spacecraft_entries(p: Procedure) -> dict:
    """The spacecraft database entries the procedure used, with their sources."""
    used_sc = sorted({".".join(ref.split(".")[1:]) for s in p.steps for ref in s.refs if ref.startswith("sc.")}
                     | {".".join(ref.split(".")[1:]) for n in p.telemetry.values() for ref in n.refs if ref.startswith("sc.")})
    sc_entries = {}
    for dotted in used_sc:
        for path, entry in p.mission.sc_entries.items():
            joined = ".".join(path)
            if joined == dotted or joined.startswith(dotted + "."):
                sc_entries[joined] = {"value": entry.value, "unit": str(entry.unit), "source": entry.source,
                                      "representative": entry.representative, "location": entry.location}
    return sc_entries


def _record_json(record: dict) -> dict:
    """A step's record as the report holds it: its check (and those of its sub-steps) as JSON."""
    out = dict(record)
    if isinstance(out.get("check"), CheckResult):
        out["check"] = out["check"].to_json()
    if "substeps" in out:
        out["substeps"] = [_record_json(r) for r in out["substeps"]]
    return out


def _not_checked(procedure: Procedure) -> dict:
    from fcp.run.approvals import not_checked

    return not_checked(procedure)
