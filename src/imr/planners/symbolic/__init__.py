"""The symbolic planner: plain imperative English -> a task plan, with no model.

The offline default. It parses the instruction with a closed grammar (`parse`, over the
words of `lexicon` and the names and descriptions of the scene), resolves what each
phrase refers to (`refer`, `resolve`), and derives the operations and per-workpiece
sequences from the scene (`route`). Robots are left to the solver (flexible allocation).
What it cannot place it refuses, naming the words; it never guesses.
"""

from __future__ import annotations

from collections import defaultdict

from imr.errors import InstructionError, InternalError
from imr.plan.models import Operation, Precedence, TaskPlan
from imr.plan.validate import capable_robots, check_plan
from imr.planners.base import PlanResult
from imr.planners.symbolic.lexicon import LLM_HINT
from imr.planners.symbolic.parse import parse
from imr.planners.symbolic.paths import why_nobody
from imr.planners.symbolic.resolve import Resolver
from imr.planners.symbolic.route import Router, Routes
from imr.planners.symbolic.scenewords import SceneWords
from imr.scene.models import Scene


class SymbolicPlanner:
    name = "symbolic"

    def plan(self, scene: Scene, instruction: str) -> PlanResult:
        vocab = SceneWords(scene)
        parsed = parse(instruction, scene, vocab)
        resolver = Resolver(scene, vocab, parsed)
        intents = resolver.intents()
        routes = Router(scene).run(intents)
        if not any(routes.steps.values()):
            done = "; ".join(routes.notes) or "every goal already holds"
            raise InstructionError(f"nothing to do for {instruction.strip()!r}: {done}")
        plan = build_plan(scene, routes)
        for op in plan.operations:
            if not capable_robots(scene, op):
                what = f"{op.type.value} of {op.workpiece} on {op.machine_1}"
                if op.machine_2 is not None:
                    what = f"transport of {op.workpiece} from {op.machine_1} to {op.machine_2}"
                raise InstructionError(
                    f"no robot can do the {what}: {why_nobody(scene, op)}; {LLM_HINT}"
                )
        problems = check_plan(scene, plan, flexible=True)
        if problems:
            raise InternalError(
                "the symbolic planner made an invalid plan: " + "; ".join(map(str, problems))
            )
        notes = [*parsed.notes, *resolver.notes, *routes.notes]
        return PlanResult(self.name, plan, flexible=True, notes=tuple(dict.fromkeys(notes)))


def workpiece_order(scene: Scene, routes: Routes) -> list[str]:
    """Workpieces joined by assemble_onto stay together, the base first; groups in the
    order the plan first touches them."""
    wps = scene.workpieces_by_id
    seen = {w: i for i, w in enumerate(routes.seen)}
    late = len(seen) + len(wps)

    def root(w: str) -> str:
        while (up := wps[w].assemble_onto) is not None and up != w:
            w = up
        return w

    def depth(w: str) -> int:
        d = 0
        while (up := wps[w].assemble_onto) is not None and d < len(wps):
            w, d = up, d + 1
        return d

    groups: dict[str, list[str]] = defaultdict(list)
    for w in scene.workpieces:
        if routes.steps[w.id]:
            groups[root(w.id)].append(w.id)
    ordered = sorted(groups.values(), key=lambda g: min(seen.get(w, late) for w in g))
    return [
        w for group in ordered for w in sorted(group, key=lambda w: (depth(w), seen.get(w, late)))
    ]


def build_plan(scene: Scene, routes: Routes) -> TaskPlan:
    operations: list[Operation] = []
    precedence: list[Precedence] = []
    for wp in workpiece_order(scene, routes):
        ids: list[str] = []
        for step in routes.steps[wp]:
            oid = f"O{len(operations) + 1}"
            operations.append(
                Operation(
                    id=oid,
                    type=step.op,
                    workpiece=wp,
                    machine_1=step.machine_1,
                    machine_2=step.machine_2,
                )
            )
            ids.append(oid)
        precedence.append(Precedence(workpiece=wp, operations=ids))
    return TaskPlan(operations=operations, precedence=precedence)


__all__ = ["SymbolicPlanner"]
