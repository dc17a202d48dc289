"""``fcp test CASES.yaml``: dry-run cases of a procedures folder compared to reviewed golden TC stacks.

What fcp's own test suite does for its shipped procedures (tests/run/test_dry_runs.py calls this
module), as a command for the CI of any procedure repository. CASES.yaml
(schemas/test_cases.schema.json) maps each procedure to named cases, each a set of parameters:

    FCP-AC0600:                      # procedure id (or a path relative to CASES.yaml)
      out_of_plane: {mode: out_of_plane}
      rcs_orb_off: {mode: out_of_plane, rcs_orb_switched_on: "false"}

Each case is dry-run (simulated TM, as ``fcp dry-run --param NAME=VALUE ...``) into a temporary
folder; its tc_stack.json must equal ``GOLDEN/<id>__<case>.tc_stack.json`` byte for byte. A
mismatch shows the unified diff of the two stacks; ``update`` rewrites the goldens (to be
reviewed in the diff of the repository); ``strict`` also fails a case whose run has warnings.
"""
from __future__ import annotations

import difflib
import json
import tempfile
from dataclasses import dataclass
from pathlib import Path

from fcp.errors import FcpError, InvalidInput, Problem

DIFF_LINES = 60  # a mismatch shows at most this many diff lines (the full diff is one `diff` away)
SKIPPED_FOLDERS = {"node_modules", "venv", "__pycache__", "site-packages"}


@dataclass(frozen=True)
class Case:
    procedure: str  # id or path, as written in CASES.yaml
    name: str
    params: dict[str, str]
    line: int | None  # where the case is written in CASES.yaml

    @property
    def label(self) -> str:
        return f"{self.procedure}__{self.name}"


@dataclass
class Outcome:
    case: Case
    status: str  # passed | failed | updated
    message: str = ""
    details: str = ""

    @property
    def failed(self) -> bool:
        return self.status == "failed"


def _cli_value(value) -> str:
    """A case value as it would be written after --param NAME=."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def load_cases(path: Path) -> list[Case]:
    """The cases of a CASES.yaml file, checked against schemas/test_cases.schema.json."""
    from fcp.language.schema_check import schema_problems
    from fcp.language.yaml_source import load_yaml

    data, smap = load_yaml(path)
    problems = schema_problems(data, smap, "test_cases")
    if problems:
        raise InvalidInput(problems, hint="CASES.yaml maps procedure ids to case names to parameters; see schemas/test_cases.schema.json")
    cases = []
    for procedure, named in data.items():
        for name, params in named.items():
            location = smap.key_problem((procedure,), name, "")
            cases.append(Case(str(procedure), str(name), {k: _cli_value(v) for k, v in (params or {}).items()}, location.line))
    return cases


def find_procedure(name: str, base: Path) -> Path:
    """A procedure named in CASES.yaml: a path relative to it, else ``<id>.yaml`` anywhere under its
    folder (hidden folders and virtual environments skipped), else as ``fcp dry-run`` finds an id."""
    from fcp.language.procedure_files import resolve_procedure

    if name.endswith((".yaml", ".yml")):
        return base / name
    for pattern in (f"{name}.yaml", f"{name}.yml"):
        for candidate in sorted(base.rglob(pattern)):
            parts = candidate.relative_to(base).parts[:-1]
            if not any(p.startswith(".") or p in SKIPPED_FOLDERS for p in parts):
                return candidate
    return resolve_procedure(name)


def stack_diff(golden: str, produced: str, golden_name: str) -> str:
    """Unified diff of the golden and the produced TC stack, cut to DIFF_LINES lines."""
    lines = list(difflib.unified_diff(golden.splitlines(), produced.splitlines(),
                                      fromfile=f"{golden_name} (golden)", tofile=f"{golden_name} (this run)", lineterm=""))
    if len(lines) > DIFF_LINES:
        lines = lines[:DIFF_LINES] + [f"... {len(lines) - DIFF_LINES} more diff lines"]
    return "\n".join(lines)


def run_case(case: Case, procedure_path: Path, golden_dir: Path, update: bool, strict: bool) -> Outcome:
    """Dry-run one case and compare its stack with the golden one."""
    from fcp.run import artefacts
    from fcp.language.procedure import load_procedure
    from fcp.run.runner import RunOptions, execute

    try:
        procedure = load_procedure(procedure_path)
        result = execute(procedure, RunOptions(params=dict(case.params), dry_run=True))
        with tempfile.TemporaryDirectory(prefix="fcp-test-") as tmp:
            try:
                folder, _ = artefacts.write_run_folder(result, Path(tmp) / "run")
            finally:
                result.cleanup()
            produced = (folder / "tc_stack.json").read_text(encoding="utf-8") if result.stack is not None else None
            unmarked = [name for name in ("checklist.md", "checklist.html", "tc_stack.txt")
                        if (folder / name).exists() and "DRY RUN" not in (folder / name).read_text(encoding="utf-8")]
    except FcpError as exc:
        return Outcome(case, "failed", "the dry run failed", str(exc))
    if result.stopped_by is not None:
        check = result.stopped_by
        return Outcome(case, "failed", f"stopped by hold check '{check.id}' ({check.title}): no TC stack")
    if produced is None:
        return Outcome(case, "failed", "the dry run wrote no TC stack")
    if unmarked or json.loads(produced).get("dry_run") is not True:
        unmarked = unmarked or ["tc_stack.json"]
        return Outcome(case, "failed", f"{', '.join(unmarked)} of a dry run not marked DRY RUN")
    warnings = result.report["warnings"]
    if strict and warnings:
        return Outcome(case, "failed", f"{len(warnings)} warning(s) with --strict: {', '.join(warnings)}")
    golden = golden_dir / f"{case.label}.tc_stack.json"
    if update:
        if not golden.exists() or golden.read_text(encoding="utf-8") != produced:
            golden_dir.mkdir(parents=True, exist_ok=True)
            golden.write_text(produced, encoding="utf-8")
            return Outcome(case, "updated", f"wrote {golden}")
        return Outcome(case, "passed")
    if not golden.exists():
        return Outcome(case, "failed", f"no golden stack {golden}: review the stack and create it with --update")
    expected = golden.read_text(encoding="utf-8")
    if expected != produced:
        return Outcome(case, "failed", f"TC stack differs from {golden}", stack_diff(expected, produced, golden.name))
    return Outcome(case, "passed", "; ".join(f"warning {w}" for w in warnings))


def run_cases(cases_file: Path, golden_dir: Path | None = None, update: bool = False, strict: bool = False,
              only: list[str] | None = None) -> list[Outcome]:
    """Every case of ``cases_file`` (or those whose label is in ``only``), in file order."""
    cases = load_cases(cases_file)
    base = cases_file.parent
    golden_dir = golden_dir if golden_dir is not None else base / "golden"
    outcomes = []
    for case in cases:
        if only is not None and case.label not in only:
            continue
        try:
            procedure_path = find_procedure(case.procedure, base)
        except InvalidInput:
            outcomes.append(Outcome(case, "failed", f"{cases_file}:{case.line}: no procedure '{case.procedure}' under "
                                    f"{base} (give its id or a path relative to {cases_file.name})"))
            continue
        outcomes.append(run_case(case, procedure_path, golden_dir, update, strict))
    return outcomes


def run_test_command(cases_file: Path, golden_dir: Path | None, update: bool, junit: Path | None, strict: bool) -> int:
    """``fcp test``: print one line per case (and the diff of each mismatch); exit 1 if any failed."""
    import click

    from fcp.errors import EXIT_INVALID_INPUT
    from fcp.run.reporting_formats import write_junit

    if not cases_file.is_file():
        raise InvalidInput(Problem(str(cases_file), None, None, "no such cases file: give the CASES.yaml of the procedures to dry-run"))
    outcomes = run_cases(cases_file, golden_dir, update, strict)
    for outcome in outcomes:
        line = f"{outcome.status.upper():<7} {outcome.case.label}"
        if outcome.message:
            line += f": {outcome.message}"
        click.echo(line, err=outcome.failed)
        if outcome.details:
            click.echo(outcome.details, err=outcome.failed)
    failed = sum(o.failed for o in outcomes)
    click.echo(f"{len(outcomes) - failed} passed, {failed} failed", err=bool(failed))
    if junit is not None:
        try:
            write_junit(junit, "fcp test", [("fcp.test." + o.case.procedure, o.case.name,
                                             o.message if o.failed else None, o.details or o.message) for o in outcomes])
        except OSError as exc:
            raise InvalidInput(Problem(str(junit), None, None, f"cannot write the JUnit report: {exc.strerror}")) from None
    return EXIT_INVALID_INPUT if failed else 0
