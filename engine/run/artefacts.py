"""The run folder: TC stack, checklist, report and plots, written atomically.

Everything is rendered into a partial sibling folder which is committed into place at the end
(engine/run/run_commit.py: the order of the writes, the archive record, signals, leftovers of killed
runs), so that an interrupted or failed run never leaves a partial output folder, nor anything
holding a TC stack, behind.
"""
from __future__ import annotations

import os
import shutil
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
from jinja2 import (Environment, FileSystemBytecodeCache, FileSystemLoader, StrictUndefined,
                    select_autoescape)
from markupsafe import Markup

from fcp.language.checks import CheckResult
from fcp.language.display import format_value
from fcp.language.procedure_model import Procedure
from fcp.language.steps import kind_of
from fcp.run import canonical
from fcp.resources import data_dir
from fcp.run.run_commit import UNCOMMITTED, commit_run_folder
from fcp.run.run_report import RunResult

DRY_RUN_BANNER = "DRY RUN - NOT FOR UPLINK"


class _TemplateCache(FileSystemBytecodeCache):
    """Compiled templates kept between runs, where the user's cache folder is writable.

    Compiling the stack, checklist and report templates costs more than rendering them (~80 ms of
    every run, issue 7).  Jinja keys each entry by the template's name and the checksum of its
    source, so an edited template is compiled again; an unwritable cache only costs the compile.
    """

    def dump_bytecode(self, bucket) -> None:
        try:
            super().dump_bytecode(bucket)
        except OSError:
            pass  # a full or read-only cache folder: the run does not depend on the cache


def _template_cache() -> _TemplateCache | None:
    """``$FCP_CACHE_DIR`` or the platform's user cache folder (platformdirs), ``templates/``."""
    if os.environ.get("FCP_CACHE_DIR") == "":
        return None  # FCP_CACHE_DIR= (empty): no cache
    import platformdirs

    root = Path(os.environ.get("FCP_CACHE_DIR") or platformdirs.user_cache_path("fcp", appauthor=False))
    folder = root / "templates"
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    except OSError:
        return None
    return _TemplateCache(str(folder))


def _environment() -> Environment:
    env = Environment(loader=FileSystemLoader(str(data_dir("templates"))), undefined=StrictUndefined,
                      autoescape=select_autoescape(["html", "html.j2"]), trim_blocks=True, lstrip_blocks=True,
                      keep_trailing_newline=True, bytecode_cache=_template_cache())
    env.filters["fmt"] = format_value
    env.filters["css_string"] = css_string
    return env


def css_string(text: str) -> Markup:
    """``text`` as a quoted CSS string, safe inside <style> (where HTML escapes are not decoded)."""
    escaped = "".join(c if c.isalnum() or c in " .,:;-_()[]/#+=@" else f"\\{ord(c):06x}" for c in str(text))
    return Markup(f'"{escaped}"')


class _Checklist:
    """What a step kind's checklist contribution may ask (fcp.language.steps.base.ChecklistContext)."""

    def __init__(self, procedure: Procedure):
        self.procedure = procedure

    def release_label(self, step_id: str) -> str:
        step = next((s for s in self.procedure.steps if s.id == step_id), None)
        return kind_of(step).release_label(step, self.procedure.mission) if step is not None else f"step {step_id}"


def checklist_model(result: RunResult) -> dict:
    """What the checklist shows, from the procedure and the report.

    Both checklists (Markdown and HTML) render this one model, so that they carry the same items;
    tests/run/test_checklist_browser.py checks that every item of checklist.md is in checklist.html.
    Each step's item is what every item has, what its kind adds (fcp.language.steps) and its check
    (a CheckResult, read back from the report as the other readers of checks do).
    """
    p = result.procedure
    raw = p.raw
    report = result.report
    records = {r["id"]: r for r in report["steps"]}
    contingencies = {c["id"]: c for c in raw.get("contingencies", [])}
    context = _Checklist(p)
    phases = []
    for phase in p.phases:
        steps = []
        for step in p.steps:
            if step.phase != phase:
                continue
            record = records.get(step.id, {"status": "not run"})
            item = {"number": step.number, "id": step.id, "kind": step.kind, "title": step.title,
                    "status": record.get("status", "not run"), "go_no_go": step.spec.get("go_no_go"),
                    "remarks": step.spec.get("remarks"), "contingency": _contingency(step.spec.get("contingency"), contingencies),
                    "why": step.spec.get("why"), "recomputed": record.get("recomputed", False), "critical": None}
            item.update(kind_of(step).checklist(step, record, context))
            if "check" in record:
                item["check"] = CheckResult.from_json(record["check"])
            steps.append(item)
        phases.append({"name": phase, "steps": steps})
    warnings = [c for c in map(CheckResult.from_json, report["checks"]) if c.status == "failed" and c.severity == "warn"]
    return {
        "procedure": report["procedure"], "raw": raw, "dry_run": report["dry_run"], "banner": DRY_RUN_BANNER,
        "status": report["status"], "stopped_by": report["stopped_by"], "phases": phases,
        "header": _header(raw), "contingencies": list(contingencies.values()),
        "critical_tcs": _critical_tcs(phases),
        "parameters": report["parameters"], "warnings": warnings, "waivers": report["waivers"],
        "time_scale_warnings": report.get("time_scale_warnings", []),
        "stack_sha256": report["tc_stack_sha256"], "plots": report["plots"],
        "telemetry": report["telemetry"], "operator": report["operator"],
        "storage_key": _storage_key(report),
        "approval": _approval(report["approval"]),
    }


UNAPPROVED_BANNER = "UNAPPROVED PROCEDURE — run with --allow-unapproved (see Approval below)"


def _approval(record: dict) -> dict:
    """The approval state for the header of both checklists (engine/run/approvals.py)."""
    from fcp.run.approvals import describe

    return {"state": record["state"], "text": describe(record), "banner": UNAPPROVED_BANNER}


def _header(raw: dict) -> dict:
    """The header rows of an FCP (author, applicability, duration, references), '-' where absent."""
    applicability = raw.get("applicability", {})
    duration = raw.get("duration")
    return {"author": raw.get("author") or "-",
            "modes": ", ".join(applicability.get("modes", [])) or "-",
            "phases": ", ".join(applicability.get("phases", [])) or "-",
            "duration": f"{format_value(duration['value'])} {duration['unit']}" if duration else "-",
            "references": list(raw.get("references", []))}


def _contingency(crp_id: str | None, declared: dict) -> dict | None:
    """A step's contingency with the title and trigger its CRP declares (only the id if undeclared)."""
    if crp_id is None:
        return None
    crp = declared.get(crp_id, {})
    return {"id": crp_id, "title": crp.get("title"), "when": crp.get("when")}


def _critical_tcs(phases: list[dict]) -> list[dict]:
    """Every critical TC of the checklist, sub-procedures included, in checklist order."""
    found = []
    for phase in phases:
        for s in phase["steps"]:
            if s["critical"]:
                found.append({"number": str(s["number"]), "id": s["tc"]["id"], "command": s["tc"]["command"], "reason": s["critical"]})
            for i, sub in enumerate(s.get("substeps", []), start=1):
                if sub.get("critical"):
                    found.append({"number": f"{s['number']}.{i}", "id": sub["tc"]["id"], "command": sub["tc"]["command"],
                                  "reason": sub["critical"]})
    return found


def _storage_key(report: dict) -> str:
    """Where the HTML checklist keeps its ticks and initials in the browser's localStorage.

    Keyed by the TC stack hash, so that the ticks of one stack never show on another (every
    checklist opened from file:// shares one storage origin), with run/dry-run spelled out. A
    stopped run has no stack: its key is the SHA-256 of its report (same inputs, same report).
    """
    kind = "dry-run" if report["dry_run"] else "run"
    if report["tc_stack_sha256"]:
        return f"fcp-checklist/{kind}/stack/{report['tc_stack_sha256']}"
    return f"fcp-checklist/{kind}/stopped/{canonical.sha256(report)}"


def _plot(plot: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    figure = Figure(figsize=(8, 4.5), dpi=100)
    axes = figure.add_subplot(1, 1, 1)
    y = np.asarray(plot["y"])
    # long series drawn as their min/max envelope per pixel column: same picture, extremes exact
    from fcp.tm.decimation import decimate_line

    if plot.get("z") is not None:
        _image(figure, axes, plot)
    elif y.ndim == 2:
        labels = plot.get("labels") or [f"[{i}]" for i in range(y.shape[1])]
        for column, label in zip(y.T, labels):
            axes.plot(*decimate_line(plot["x"], column, xlim=plot.get("xlim")), linewidth=1.0, label=label)
        axes.legend(loc="best", fontsize=8)
    else:
        axes.plot(*decimate_line(plot["x"], y, xlim=plot.get("xlim")), linewidth=1.0)
    markers = plot.get("markers")
    if markers is not None:
        for x in np.atleast_1d(markers):
            axes.axvline(float(x), color="tab:red", linestyle="--", linewidth=0.8)
            axes.annotate(f"{float(x):.4g}", (float(x), 1.0), xycoords=("data", "axes fraction"),
                          textcoords="offset points", xytext=(3, -12), color="tab:red", fontsize=8)
    if plot.get("xlim"):
        axes.set_xlim(*plot["xlim"])
    axes.set_title(plot["title"])
    axes.set_xlabel(plot["xlabel"])
    axes.set_ylabel(plot["ylabel"])
    axes.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, format="png", metadata={"Software": None})


def _image(figure, axes, plot: dict) -> None:
    """An image plot: z (len(x), len(y)) over the x and y axes, with optional marked points."""
    x, y, z = np.asarray(plot["x"]), np.asarray(plot["y"]), np.asarray(plot["z"])
    mesh = axes.pcolormesh(x, y, z.T, shading="nearest", cmap="viridis")
    figure.colorbar(mesh, ax=axes, label=plot.get("zlabel", ""))
    if plot.get("points") is not None:
        px, py = (np.atleast_1d(np.asarray(v, dtype=float)) for v in plot["points"])
        axes.scatter(px, py, marker="x", color="tab:red", s=40, linewidths=1.5)
        for k, (a, b) in enumerate(zip(px, py)):
            axes.annotate(str(k + 1), (a, b), textcoords="offset points", xytext=(4, 4), color="tab:red", fontsize=8)


def default_output_dir(result: RunResult, root: Path) -> Path:
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    tag = "DRYRUN-" if result.report["dry_run"] else ""
    suffix = result.stack["sha256"][:8] if result.stack else "stopped"
    return root / f"{result.procedure.id}-{tag}{stamp}-{suffix}"


def render_run_folder(result: RunResult, folder: Path) -> None:
    """Write every artefact of ``result`` into ``folder`` (the partial folder of run_commit), the TC
    stack last and under its uncommitted names: a folder cut short never holds a tc_stack.json."""
    env = _environment()
    model = checklist_model(result)
    _write_text(folder / "report.json", canonical.dumps(result.report))
    _write_text(folder / "checklist.md", env.get_template("checklist.md.j2").render(m=model))
    _write_text(folder / "checklist.html", env.get_template("checklist.html.j2").render(m=model))
    if result.plots:
        (folder / "plots").mkdir()
        for plot in result.plots:
            _plot(plot, folder / "plots" / f"{plot['id']}.png")
    for phase, path in result.simulated_tm.items():
        shutil.copyfile(path, folder / Path(path).name)
    if result.stack is not None:
        _write_text(folder / UNCOMMITTED["tc_stack.txt"], env.get_template("tc_stack.txt.j2").render(stack=result.stack, m=model))
        _write_text(folder / UNCOMMITTED["tc_stack.json"], canonical.dumps(result.stack))


def _write_text(path: Path, text: str) -> None:
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(text)


def write_run_folder(result: RunResult, out: Path, archive=None, started_utc: str | None = None,
                     ended_utc: str | None = None) -> tuple[Path, int | None]:
    """Render every artefact into ``out`` (which must not exist) and commit it atomically, recording
    the run in ``archive`` as it goes (engine/run/run_commit.py); returns (folder, run number or None)."""
    return commit_run_folder(Path(out), lambda folder: render_run_folder(result, folder), archive,
                             result.report, started_utc, ended_utc)
