"""procedure steps: another procedure of the mission called with its parameters bound; its TCs
join the caller's stack and its checks the caller's checks (ids prefixed with the call step's id),
its outputs are ``steps.<id>.<output>``."""
from __future__ import annotations

from dataclasses import replace

from fcp.errors import InvalidInput
from fcp.language.checks import CheckResult, Stop
from fcp.language.procedure_model import Step
from fcp.language.steps.base import ChecklistContext, GroundContext, OperatorContext, StepKind, ValidationContext
from fcp.language.typing_rules import suggest


class ProcedureKind(StepKind):
    name = "procedure"
    releases_tcs = True  # a verify after it counts from the release of its last TC

    def validate(self, step: Step, v: ValidationContext) -> None:
        spec, path = step.spec, step.path
        v.unknown_outputs.add(step.id)  # until the sub-procedure is loaded and typed
        name = spec["procedure"]
        target = v.mission.folder / f"{name}.yaml"
        if not target.is_file():
            known = sorted(p.stem for p in v.mission.folder.glob("FCP-*.yaml"))
            v.problem(path + ("procedure",), f"step '{step.id}': no procedure {name} in {v.mission.folder}{suggest(name, known)}")
            return
        if target.resolve() in v.calling:
            chain = " -> ".join(p.stem for p in v.calling + (target.resolve(),))
            v.problem(path + ("procedure",), f"step '{step.id}': {name} calls itself ({chain}): remove the cycle")
            return
        try:
            child = v.load_procedure(target)
        except InvalidInput as exc:
            v.problem(path + ("procedure",), f"step '{step.id}': sub-procedure {name} is invalid (run fcp validate {target}): {exc.problems[0]}")
            return
        if child.mission.name != v.mission.name:
            v.problem(path + ("procedure",), f"step '{step.id}': {name} is a {child.mission.name} procedure, this one is {v.mission.name}")
            return
        v.calls[step.id] = child
        bindings = spec.get("with") or {}
        for key, value in bindings.items():
            if key not in child.parameters:
                v.key_problem(path + ("with",), key, f"step '{step.id}' ({name}): unknown parameter '{key}'{suggest(key, child.parameters)}; parameters are {', '.join(child.parameters) or 'none'}")
                continue
            param = child.parameters[key]
            result = v.binding(value, path + ("with", key), f"step '{step.id}' ({name}) parameter '{key}'")
            if result:
                step.compiled[key] = result[0]
                kind = "number" if param.stype.kind == "number" else param.stype.kind
                v.check_against_port(result[1], param.unit, param.stype.shape or (), kind, path + ("with", key), f"step '{step.id}' ({name}) parameter '{key}'")
        for key, param in child.parameters.items():
            if key not in bindings and param.spec.get("default") is None and param.default_expr is None:
                v.problem(path, f"step '{step.id}' ({name}): missing parameter '{key}' ({param.description.strip()})")
        step.outputs = dict(child.output_types)
        v.unknown_outputs.discard(step.id)

    def run(self, step: Step, ctx: GroundContext, record: dict) -> None:
        """The sub-procedure with its bound parameters on this phase's TM."""
        child = ctx.p.calls[step.id]
        values = {}
        for name in child.parameters:
            if name in step.compiled:
                values[name] = ctx.evaluate(step.compiled[name], f"step '{step.id}' parameter '{name}'")
        sub = ctx.run_subprocedure(step, child, values)
        for entry in sub.stack:
            ctx.stack.append({**entry, "order": len(ctx.stack) + 1, "step": f"{step.id}.{entry['step']}", "via": child.id})
        for check in sub.checks:
            ctx.checks.append(replace(check, id=f"{step.id}.{check.id}", via=child.id))
        for name, info in sub.tm_provenance.items():
            ctx.tm_provenance[f"{step.id}.{name}"] = info
        stopped = sub.stopped
        outputs = {name: sub.evaluate(expr, f"{child.id} output '{name}'") for name, expr in child.outputs.items()} if stopped is None else {}
        ctx.step_outputs[step.id] = outputs
        record.update(status="stopped" if stopped else "done", procedure=child.id, version=child.version,
                      parameters={k: {"value": v, "binding": ctx.source(step.compiled[k])} for k, v in values.items()},
                      outputs={k: {"value": v, "unit": str(child.output_types[k].unit) if child.output_types[k].unit else None}
                               for k, v in outputs.items()},
                      substeps=sub.step_records)
        if stopped is not None:
            raise Stop(replace(stopped, id=f"{step.id}.{stopped.id}"))

    def execute(self, step: Step, ctx: OperatorContext) -> None:
        record = ctx.ground(step)
        child = ctx.p.calls[step.id]
        ctx.line(f"   sub-procedure {child.id}: {len(record.get('substeps', []))} steps computed")
        ctx.go_no_go(step)
        for entry in [e for e in ctx.stack if e["step"].startswith(step.id + ".")]:
            inner = next((s for s in child.steps if s.id == entry["step"].split(".", 1)[1]), None)
            verifiers = list(inner.verifiers.values()) if inner is not None else []
            ctx.show_tc(entry, verifiers)
            ctx.release(step, entry, verifiers)

    def checklist(self, step: Step, record: dict, ctx: ChecklistContext) -> dict:
        return {"call": {"procedure": step.spec["procedure"], "parameters": record.get("parameters", {}),
                         "outputs": record.get("outputs", {})},
                "substeps": [_substep(r) for r in record.get("substeps", [])]}


def _substep(record: dict) -> dict:
    """A step of the sub-procedure, for the checklist (from its report record)."""
    item = {"id": record["id"], "kind": record["kind"], "title": record["title"], "status": record.get("status", "not run")}
    for key in ("tc", "check", "action", "expect", "outputs"):
        if record.get(key) is not None:
            item[key] = CheckResult.from_json(record[key]) if key == "check" else record[key]
    item["critical"] = (item.get("tc") or {}).get("critical", {}).get("reason")
    return item
