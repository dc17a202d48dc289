"""Sensitivity campaigns: one procedure's dry run over a grid / Monte Carlo sample of simulator
settings, tabulating estimate - truth (``fcp campaign SPEC.yaml``, schemas/campaign.schema.json).

Each sample is an ordinary dry run (engine/run/runner.py, the same code as ``fcp dry-run``): the
spec's ``set:`` replaces procedure parameters (``params.NAME``) and inputs of the phases'
simulators (``simulation.PHASE.INPUT``); the simulators that take a ``seed`` get one derived from
the sample's.  After the run, ``bounds:`` (registered algorithms, e.g. a Cramér-Rao bound) and
``compare:`` (estimate and truth expressions) are evaluated with ``steps``, ``params``, ``sc``,
``sim`` (the simulator inputs the sample used, per phase), ``vary`` and ``bounds``.

Reproducibility: sample k (cell ``k // repeats``, repeat ``k % repeats``) has the seed
``SeedSequence(campaign seed).spawn(k + 1)[k]`` (its first 53 bits, JSON-safe), recorded with it;
its random variables and every simulator seed derive from that one number, so ``fcp campaign SPEC
--sample k`` reruns it alone with the same numbers, on any scheduler and any number of workers.

Samples run on Dask (engine/campaign/cluster.py); this module knows nothing of Dask, so that a worker
process imports only what one sample needs.
"""
from __future__ import annotations

import ast
import dataclasses
import itertools
import math
import shutil
import warnings
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from fcp.errors import FcpError, InvalidInput, Problem
from fcp.language.expressions import Compiled, EvaluationError, ExpressionProblem, Namespace, parse
from fcp.language.schema_check import schema_problems
from fcp.language.yaml_source import SourceMap, load_yaml

ROOTS_SET = ("vary", "sc", "sample")
ROOTS_AFTER = ("vary", "sc", "sample", "params", "steps", "sim", "bounds")


@dataclass
class Campaign:
    """A validated campaign spec (load with :func:`load_campaign`)."""

    path: Path
    raw: dict
    smap: SourceMap
    procedure_path: Path
    grid: dict[str, list]
    random: dict[str, tuple[str, list]]
    repeats: int
    seed: int
    params: dict[str, Any]
    sets: dict[str, Any]  # target -> Compiled or literal
    bounds: dict[str, tuple[str, dict[str, Any]]]  # name -> (algorithm, input -> Compiled or literal)
    compare: dict[str, dict]  # name -> {estimate, truth, bound: Compiled | None, error, unit, goal}
    max_failed: int
    waivers: dict[str, str] = field(default_factory=dict)  # check id -> reason, in every sample
    locations: dict[str, str] = field(default_factory=dict)  # "set.<target>" etc. -> file:line:col

    @property
    def name(self) -> str:
        return self.raw["campaign"]

    @cached_property
    def cells(self) -> list[dict[str, Any]]:
        names = list(self.grid)
        return [dict(zip(names, values)) for values in itertools.product(*(self.grid[n] for n in names))]

    @property
    def size(self) -> int:
        # counted, not listed: the bound on the size is checked before any cell is built
        return math.prod(len(v) for v in self.grid.values()) * self.repeats


def sample_seed(campaign_seed: int, index: int) -> int:
    """Seed of sample ``index``: the first 53 bits of SeedSequence(campaign_seed).spawn(index + 1)[index]."""
    child = np.random.SeedSequence(campaign_seed, spawn_key=(index,))  # what spawn() gives as child ``index``
    return int(child.generate_state(1, np.uint64)[0] >> np.uint64(11))


def _seeds_of(seed: int, n: int) -> list[np.random.SeedSequence]:
    """Children of one sample's seed: [random draws, simulator of phase 0, phase 1, ...]."""
    return np.random.SeedSequence(seed).spawn(n)


# --------------------------------------------------------------------------------------- loading
def load_campaign(path: str | Path) -> Campaign:
    """Read, schema-check and statically check a campaign spec; raise InvalidInput with every
    problem at file:line:col (unknown targets, variables, steps, simulator inputs, algorithms)."""
    from fcp.language.procedure_files import resolve_procedure
    from fcp.language.procedure import load_procedure
    from fcp.language.registry import ALGORITHMS, SIMULATORS

    path = Path(path)
    data, smap = load_yaml(path, str(path))
    problems = schema_problems(data, smap, "campaign")
    if problems:
        raise InvalidInput(problems)
    proc_name = data["procedure"]
    relative = path.parent / proc_name
    procedure_path = relative if relative.suffix in (".yaml", ".yml") and relative.exists() else resolve_procedure(proc_name)
    procedure = load_procedure(procedure_path)
    problems = []

    def problem(keys, message):
        problems.append(smap.problem(keys, message))

    grid = {k: list(v) for k, v in (data.get("grid") or {}).items()}
    random = {}
    for name, dist in (data.get("random") or {}).items():
        (kind, args), = dist.items()
        if name in grid:
            problem(("random", name), f"random variable '{name}' is also a grid variable: give it one role")
        if kind in ("uniform", "loguniform") and not args[0] < args[1]:
            problem(("random", name, kind), f"random.{name}: {kind} needs low < high, found {args}")
        if kind == "normal" and not args[1] >= 0:
            problem(("random", name, kind), f"random.{name}: normal needs a standard deviation >= 0, found {args[1]}")
        random[name] = (kind, list(args))
    variables = set(grid) | set(random)
    simulated = {ph: spec for ph, spec in (procedure.simulation or {}).items() if ph != "tm"}
    steps = {s.id: s for s in procedure.steps}
    bound_outputs: dict[str, set] = {}

    def compile_value(value, keys, roots):
        """A literal as is; a string as an expression whose references are checked."""
        if not isinstance(value, str):
            return value
        try:
            tree = parse(value)
        except ExpressionProblem as exc:
            problem(keys, str(exc))
            return None
        for ref in _references(tree):
            message = check_reference(ref, roots)
            if message:
                problem(keys, f"'{value}': {message}")
        return Compiled(value, tree)

    def check_reference(ref: tuple, roots) -> str | None:
        root = ref[0]
        dotted = ".".join(ref)
        if root not in roots:
            if root in ROOTS_AFTER:
                return f"{root}.* is known only after the dry run: set: takes {', '.join(roots)}"
            return None  # a helper (sqrt, pi...) or a name the sandbox refuses at run time
        if len(ref) < 2:
            return None
        if root == "vary" and ref[1] not in variables:
            return f"unknown variable '{dotted}'{_suggest(ref[1], variables)} (grid: or random:)"
        if root == "params" and ref[1] not in procedure.parameters:
            return f"{procedure.id} has no parameter '{ref[1]}'{_suggest(ref[1], procedure.parameters)}"
        if root == "steps":
            if ref[1] not in steps:
                return f"{procedure.id} has no step '{ref[1]}'{_suggest(ref[1], steps)}"
            outputs = steps[ref[1]].outputs
            if len(ref) > 2 and outputs and ref[2] not in outputs:
                return f"step '{ref[1]}' has no output '{ref[2]}'{_suggest(ref[2], outputs)} (outputs: {', '.join(outputs)})"
        if root == "sim":
            if ref[1] not in simulated:
                return f"phase '{ref[1]}' of {procedure.id} has no simulator (simulated phases: {', '.join(simulated) or 'none'})"
            inputs = SIMULATORS[simulated[ref[1]]["simulator"]].inputs
            if len(ref) > 2 and ref[2] not in inputs:
                return f"the simulator of phase '{ref[1]}' has no input '{ref[2]}'{_suggest(ref[2], inputs)}"
        if root == "bounds":
            if ref[1] not in bound_outputs:
                return f"no bound '{ref[1]}'{_suggest(ref[1], bound_outputs)} under bounds:"
            if len(ref) > 2 and ref[2] not in bound_outputs[ref[1]]:
                return f"bound '{ref[1]}' has no output '{ref[2]}' (outputs: {', '.join(sorted(bound_outputs[ref[1]]))})"
        if root == "sample" and ref[1] not in ("index", "seed", "cell", "repeat"):
            return f"sample has index, seed, cell and repeat, not '{ref[1]}'"
        return None

    params = dict(data.get("params") or {})
    for name in params:
        if name not in procedure.parameters:
            problems.append(smap.key_problem(("params",), name, f"params: {procedure.id} has no parameter '{name}'"
                                             f"{_suggest(name, procedure.parameters)}"))
    sets: dict[str, Any] = {}
    for target, value in (data.get("set") or {}).items():
        parts = target.split(".")
        if parts[0] == "params":
            if parts[1] not in procedure.parameters:
                problems.append(smap.key_problem(("set",), target, f"set: {procedure.id} has no parameter '{parts[1]}'"
                                                 f"{_suggest(parts[1], procedure.parameters)}"))
                continue
            if parts[1] in params:
                problems.append(smap.key_problem(("set",), target, f"set: parameter '{parts[1]}' is also fixed under params:"))
        else:
            phase, name = parts[1], parts[2]
            if phase not in simulated:
                problems.append(smap.key_problem(("set",), target, f"set: phase '{phase}' of {procedure.id} has no simulator "
                                                 f"(simulated phases: {', '.join(simulated) or 'none'})"))
                continue
            simulator = SIMULATORS[simulated[phase]["simulator"]]
            if name not in simulator.inputs:
                problems.append(smap.key_problem(("set",), target, f"set: simulator {simulator.name} of phase '{phase}' has no "
                                                 f"input '{name}'{_suggest(name, simulator.inputs)} (inputs: {', '.join(simulator.inputs)})"))
                continue
        sets[target] = compile_value(value, ("set", target), ROOTS_SET)
    bounds: dict[str, tuple[str, dict]] = {}
    for name, spec in (data.get("bounds") or {}).items():
        algorithm = ALGORITHMS.get(spec["compute"])
        if algorithm is None:
            problem(("bounds", name, "compute"), f"bounds.{name}: no algorithm '{spec['compute']}'{_suggest(spec['compute'], ALGORITHMS)}"
                    " (fcp algorithms lists them)")
            continue
        bindings = {}
        for key, value in spec["with"].items():
            if key not in algorithm.inputs:
                problems.append(smap.key_problem(("bounds", name, "with"), key, f"bounds.{name}: {algorithm.name} has no input "
                                                 f"'{key}'{_suggest(key, algorithm.inputs)}"))
                continue
            bindings[key] = compile_value(value, ("bounds", name, "with", key), tuple(r for r in ROOTS_AFTER if r != "bounds"))
        missing = [k for k in algorithm.required_inputs() if k not in spec["with"]]
        if missing:
            problem(("bounds", name, "with"), f"bounds.{name}: {algorithm.name} needs {', '.join(missing)}")
        bounds[name] = (algorithm.name, bindings)
        bound_outputs[name] = set(algorithm.outputs)
    compare = {}
    for name, spec in data["compare"].items():
        entry = {"error": spec.get("error", "difference"), "unit": spec.get("unit", ""), "goal": spec.get("goal") or {}}
        for key in ("estimate", "truth", "bound"):
            if key in spec:
                entry[key] = compile_value(spec[key], ("compare", name, key), ROOTS_AFTER)
            else:
                entry[key] = None
        if entry["goal"] and entry["bound"] is None:
            problem(("compare", name, "goal"), f"compare.{name}: a goal on the spread over the bound needs a bound:")
        compare[name] = entry
    if data.get("waive"):
        from fcp.run import waivers

        try:
            waivers.refuse_inapplicable(procedure, data["waive"])
        except InvalidInput as exc:
            for p in exc.problems:
                problems.append(smap.problem(("waive",), f"waive: {p.message}"))
    if problems:
        raise InvalidInput(sorted(set(problems), key=lambda p: (p.line or 0, p.col or 0, p.message)))
    campaign = Campaign(path, data, smap, procedure_path, grid, random, int(data.get("repeats", 1)), int(data["seed"]),
                        params, sets, bounds, compare, int(data.get("max_failed", 0)), dict(data.get("waive") or {}))
    for target in sets:
        campaign.locations[f"set.{target}"] = str(smap.problem(("set", target), "")).rstrip(": ")
    for name in bounds:
        campaign.locations[f"bounds.{name}"] = str(smap.problem(("bounds", name), "")).rstrip(": ")
    for name in compare:
        campaign.locations[f"compare.{name}"] = str(smap.problem(("compare", name), "")).rstrip(": ")
    if campaign.size > 1_000_000:
        raise InvalidInput(smap.problem(("repeats",), f"the campaign has {campaign.size} samples: at most 1,000,000 "
                                        "(fewer grid values or repeats)"))
    return campaign


def _references(tree) -> list[tuple]:
    """Dotted references (``vary.noise``, ``steps.freq.frequencies``) of a parsed expression."""
    found = []

    def chain(node):
        parts = []
        while True:
            if isinstance(node, ast.Attribute):
                parts.append(node.attr)
                node = node.value
            elif isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Constant) and isinstance(node.slice.value, str):
                parts.append(node.slice.value)
                node = node.value
            else:
                break
        if isinstance(node, ast.Name):
            return (node.id, *reversed(parts))
        return None

    def visit(node):
        if isinstance(node, (ast.Attribute, ast.Subscript)):
            ref = chain(node)
            if ref is not None:
                found.append(ref)
                if isinstance(node, ast.Subscript):
                    visit(node.slice)
                # the chain's own nodes are covered; index expressions below it may hold more references
                inner = node
                while isinstance(inner, (ast.Attribute, ast.Subscript)):
                    if isinstance(inner, ast.Subscript):
                        visit(inner.slice)
                    inner = inner.value
                return
        if isinstance(node, ast.Name):
            found.append((node.id,))
            return
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return found


def _suggest(name: str, options) -> str:
    import difflib

    close = difflib.get_close_matches(name, list(options), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


@lru_cache(maxsize=8)
def _cached(path: str, mtime_ns: int) -> tuple[Campaign, Any]:
    from fcp.language.procedure import load_procedure

    campaign = load_campaign(path)
    return campaign, load_procedure(campaign.procedure_path)


def cached_campaign(path: str | Path) -> tuple[Campaign, Any]:
    """The campaign and its procedure, loaded once per process (a worker runs many samples)."""
    path = Path(path).resolve()
    return _cached(str(path), path.stat().st_mtime_ns)


# --------------------------------------------------------------------------------------- samples
def describe_sample(campaign: Campaign, index: int) -> dict:
    """Index, cell, repeat, seed and the variables of sample ``index`` (before it runs)."""
    if not 0 <= index < campaign.size:
        raise InvalidInput(Problem(str(campaign.path), None, None,
                                   f"no sample {index}: the campaign has samples 0 to {campaign.size - 1}"))
    cell, repeat = divmod(index, campaign.repeats)
    seed = sample_seed(campaign.seed, index)
    values = dict(campaign.cells[cell])
    rng = np.random.default_rng(_seeds_of(seed, 1)[0])
    for name, (kind, args) in campaign.random.items():
        if kind == "uniform":
            values[name] = float(rng.uniform(args[0], args[1]))
        elif kind == "normal":
            values[name] = float(rng.normal(args[0], args[1]))
        elif kind == "loguniform":
            values[name] = float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
        else:
            values[name] = args[int(rng.integers(len(args)))]
    return {"index": index, "cell": cell, "repeat": repeat, "seed": seed, "vary": values}


def run_sample(path: str | Path, index: int) -> dict:
    """Run sample ``index`` of the campaign at ``path``; never raises for the sample's own failure
    (the record says ``status: failed`` with its message), so that one bad sample loses no other."""
    campaign, procedure = cached_campaign(path)
    record = describe_sample(campaign, index)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # as a dry run: recorded, not raised
            record.update(_run(campaign, procedure, record), status="ok", message=None)
    except _SampleFailure as exc:
        record.update(status="failed", message=str(exc), compare={})
    except FcpError as exc:
        record.update(status="failed", message=str(exc), compare={})
    except Exception as exc:  # a bug in an algorithm must not lose the campaign: recorded with its seed
        record.update(status="failed", message=f"internal error {type(exc).__name__}: {exc}", compare={})
    return record


class _SampleFailure(Exception):
    pass


def _run(campaign: Campaign, procedure, sample: dict) -> dict:
    from fcp.run.runner import RunOptions, Runner

    sample_ns = Namespace("sample", {k: sample[k] for k in ("index", "cell", "repeat", "seed")})
    vary = Namespace("vary", sample["vary"])
    simulated = [ph for ph in (procedure.simulation or {}) if ph != "tm"]
    children = _seeds_of(sample["seed"], 1 + len(simulated))
    runner_sc = None
    params = dict(campaign.params)
    bindings = {ph: dict(b) for ph, b in procedure.simulation_bindings.items()}
    # the simulators that take a seed get one from the sample's (unless the spec sets it)
    from fcp.language.registry import SIMULATORS

    for k, phase in enumerate(simulated):
        if "seed" in SIMULATORS[procedure.simulation[phase]["simulator"]].inputs:
            bindings.setdefault(phase, {})["seed"] = int(children[1 + k].generate_state(1, np.uint32)[0])
    for target, value in campaign.sets.items():
        if runner_sc is None:
            runner_sc = _sc_namespace(procedure)
        value = _evaluate(value, {"vary": vary, "sc": runner_sc, "sample": sample_ns}, campaign, f"set.{target}")
        parts = target.split(".")
        if parts[0] == "params":
            params[parts[1]] = value.tolist() if isinstance(value, np.ndarray) else value
        else:
            bindings.setdefault(parts[1], {})[parts[2]] = np.asarray(value) if isinstance(value, list) else value
    run_procedure = dataclasses.replace(procedure, simulation_bindings=bindings)
    runner = Runner(run_procedure, RunOptions(params=params, dry_run=True, waivers=campaign.waivers))
    try:
        result = runner.run()
    except BaseException:
        shutil.rmtree(runner.workdir, ignore_errors=True)
        raise
    result.cleanup()
    if result.stopped_by:
        c = result.stopped_by
        raise _SampleFailure(f"stopped by hold check '{c.id}' ({c.title}): value {c.worst}, "
                             f"limit {c.comparison} {c.limit}")
    sim = Namespace("sim", {ph: Namespace(f"sim.{ph}", {k: runner.evaluate(v, f"simulation {ph} input '{k}'")
                                                        for k, v in b.items()}) for ph, b in bindings.items()})
    context = runner.context()
    context.update(vary=vary, sample=sample_ns, sim=sim)
    bound_values: dict[str, Namespace] = {}
    from fcp.language.registry import ALGORITHMS
    from fcp.algorithms.errors import AlgorithmInputError

    for name, (algorithm_name, inputs) in campaign.bounds.items():
        algorithm = ALGORITHMS[algorithm_name]
        arguments = {k: _evaluate(v, context, campaign, f"bounds.{name}") for k, v in inputs.items()}
        try:
            outputs = algorithm.call(arguments)
        except AlgorithmInputError as exc:
            raise _SampleFailure(f"{campaign.locations[f'bounds.{name}']}: bounds.{name} ({algorithm_name}): {exc}") from None
        bound_values[name] = Namespace(f"bounds.{name}", outputs)
    context["bounds"] = Namespace("bounds", bound_values)
    out = {}
    for name, spec in campaign.compare.items():
        where = f"compare.{name}"
        estimate = _scalar(_evaluate(spec["estimate"], context, campaign, where), campaign, where, "estimate")
        truth = _scalar(_evaluate(spec["truth"], context, campaign, where), campaign, where, "truth")
        error = estimate - truth
        if spec["error"] != "difference":
            if truth == 0:
                raise _SampleFailure(f"{campaign.locations[where]}: {where}: a {spec['error']} error needs a non-zero truth")
            error = error / truth * (100.0 if spec["error"] == "percent" else 1.0)
        bound = None
        if spec["bound"] is not None:
            bound = _scalar(_evaluate(spec["bound"], context, campaign, where), campaign, where, "bound")
        out[name] = {"estimate": estimate, "truth": truth, "error": error, "bound": bound}
    return {"compare": out, "warnings": list(result.report["warnings"])}


def _sc_namespace(procedure) -> Namespace:
    """``sc`` as the runner builds it (for set: expressions, evaluated before the runner exists)."""
    from types import SimpleNamespace

    from fcp.run.runner import Runner

    return Runner._sc_namespace(SimpleNamespace(p=procedure))


def _evaluate(value, context: dict, campaign: Campaign, where: str):
    if isinstance(value, Compiled):
        try:
            return value.evaluate(context)
        except EvaluationError as exc:
            raise _SampleFailure(f"{campaign.locations.get(where, campaign.path)}: {where}: {exc}") from None
    return value


def _scalar(value, campaign: Campaign, where: str, what: str) -> float:
    array = np.asarray(value, dtype=float) if not isinstance(value, str) else None
    if array is None or array.shape != ():
        shape = "a string" if array is None else f"shape {array.shape}"
        raise _SampleFailure(f"{campaign.locations[where]}: {where}: the {what} is {shape}, expected a number: "
                             "index it (e.g. steps.freq.frequencies[0])")
    number = float(array)
    if not math.isfinite(number):
        raise _SampleFailure(f"{campaign.locations[where]}: {where}: the {what} is {number}")
    return number


# --------------------------------------------------------------------------------------- summary
def summarise(campaign: Campaign, records: list[dict]) -> list[dict]:
    """One row per (cell, compare): n, failed, bias, std, rms, max |error|, mean bound, std/bound, goal."""
    rows = []
    cells = campaign.cells
    by_cell: dict[int, list[dict]] = {}
    for record in records:
        by_cell.setdefault(record["cell"], []).append(record)
    for cell, values in enumerate(cells):
        mine = by_cell.get(cell, [])
        ok = [r for r in mine if r["status"] == "ok"]
        for name, spec in campaign.compare.items():
            errors = np.array([r["compare"][name]["error"] for r in ok], dtype=float)
            bounds = [r["compare"][name]["bound"] for r in ok if r["compare"][name]["bound"] is not None]
            n = int(errors.size)
            std = float(np.std(errors, ddof=1)) if n >= 2 else None
            bound = float(np.mean(bounds)) if bounds else None
            ratio = std / bound if std is not None and bound else None
            goal = spec["goal"].get("spread_over_bound_le")
            rows.append({
                "cell": cell, "vary": values, "compare": name, "unit": _error_unit(spec), "n": n,
                "failed": len(mine) - n,
                "bias": float(np.mean(errors)) if n else None, "std": std,
                "rms": float(np.sqrt(np.mean(errors**2))) if n else None,
                "max_abs": float(np.max(np.abs(errors))) if n else None,
                "bound": bound, "std_over_bound": ratio,
                "goal_std_over_bound_le": goal,
                "goal_met": None if goal is None or ratio is None else bool(ratio <= goal),
            })
    return rows


def _error_unit(spec: dict) -> str:
    return {"relative": "1", "percent": "%"}.get(spec["error"], spec["unit"])


def format_table(campaign: Campaign, rows: list[dict]) -> str:
    """The summary as a fixed-width table for the terminal."""
    names = list(campaign.grid)
    header = [*names, "compare", "unit", "n", "failed", "bias", "std", "bound", "std/bound", "goal"]
    lines = []
    for row in rows:
        goal = "" if row["goal_met"] is None else ("met" if row["goal_met"] else "NOT met") + f" (<= {row['goal_std_over_bound_le']:g})"
        lines.append([*(_fmt(row["vary"][n]) for n in names), row["compare"], row["unit"], str(row["n"]), str(row["failed"]),
                      _fmt(row["bias"]), _fmt(row["std"]), _fmt(row["bound"]),
                      "" if row["std_over_bound"] is None else f"{row['std_over_bound']:.2f}", goal])
    widths = [max(len(h), *(len(line[k]) for line in lines)) if lines else len(h) for k, h in enumerate(header)]
    text = ["  ".join(h.ljust(w) for h, w in zip(header, widths)).rstrip(),
            "  ".join("-" * w for w in widths)]
    text += ["  ".join(c.rjust(w) if k >= len(names) + 2 else c.ljust(w) for k, (c, w) in enumerate(zip(line, widths))).rstrip()
             for line in lines]
    return "\n".join(text)


def _fmt(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


def write_outputs(campaign: Campaign, records: list[dict], rows: list[dict], out: Path, versions: dict) -> None:
    """``samples.csv``, ``summary.csv`` and ``campaign.json`` in ``out`` (which must not exist),
    written in a temporary folder beside it and renamed, so the folder appears complete or not at all."""
    import csv
    import json
    import os

    out = Path(out)
    if out.exists():
        raise InvalidInput(Problem(str(out), None, None, "the output folder exists: give a new --out DIR"))
    out.parent.mkdir(parents=True, exist_ok=True)
    partial = out.parent / f".{out.name}.partial-{os.getpid()}"
    shutil.rmtree(partial, ignore_errors=True)
    partial.mkdir()
    try:
        names = list(campaign.grid) + list(campaign.random)
        with open(partial / "samples.csv", "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            columns = [f"{c}_{k}" for c in campaign.compare for k in ("estimate", "truth", "error", "bound")]
            writer.writerow(["index", "cell", "repeat", "seed", *names, "status", *columns, "message"])
            for r in records:
                values = [r["compare"].get(c, {}).get(k) for c in campaign.compare for k in ("estimate", "truth", "error", "bound")]
                writer.writerow([r["index"], r["cell"], r["repeat"], r["seed"], *(_csv(r["vary"][n]) for n in names), r["status"],
                                 *(_csv(v) for v in values), r["message"] or ""])
        with open(partial / "summary.csv", "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            keys = ["n", "failed", "bias", "std", "rms", "max_abs", "bound", "std_over_bound", "goal_std_over_bound_le", "goal_met"]
            writer.writerow(["cell", *campaign.grid, "compare", "unit", *keys])
            for row in rows:
                writer.writerow([row["cell"], *(_csv(row["vary"][n]) for n in campaign.grid), row["compare"], row["unit"],
                                 *(_csv(row[k]) for k in keys)])
        document = {"schema": "fcp/campaign", "schema_version": 1, "campaign": campaign.name,
                    "spec": str(campaign.path), "procedure": str(campaign.procedure_path), "seed": campaign.seed,
                    "repeats": campaign.repeats, "grid": campaign.grid, "samples": records, "summary": rows, "versions": versions}
        (partial / "campaign.json").write_text(json.dumps(document, indent=1, default=_json_default) + "\n", encoding="utf-8")
        os.rename(partial, out)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise


def _csv(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return " ".join(str(_csv(v)) for v in value)
    return value


def _json_default(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON: {type(value).__name__}")
