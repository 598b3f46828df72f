"""Goals -> a task plan, with no model: the same router the symbolic planner uses derives
every transport, intermediate machine and join from the scene.

The order of routing matters where workpieces meet: a base's own processes are routed
before the parts joined onto it (so that it is polished before the bracket is welded on,
and then brought to the welding table), and every destination after every process (a
workpiece ends where its goal says, after whatever other goals did with it). Robots are
left to the solver (flexible allocation), as in the symbolic planner.

Every goal that cannot be reached in the cell is reported at its place in the spec with
the router's reason; a plan is returned only when the spec holds in full, and is checked
against the spec before it is.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from imr.errors import GoalsError, InstructionError, InternalError, Problem
from imr.goals.check import goal_problems
from imr.goals.intents import Intent
from imr.goals.models import GoalSpec, WorkpieceGoal
from imr.goals.paths import why_nobody
from imr.goals.route import Router, Routes
from imr.plan.capability import capable_robots
from imr.plan.effects import plan_effects
from imr.plan.models import Operation, Precedence, TaskPlan
from imr.plan.validate import check_plan
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType

T = OperationType.TRANSPORT


@dataclass(frozen=True)
class Compiled:
    plan: TaskPlan
    notes: tuple[str, ...]


def compile_goals(scene: Scene, spec: GoalSpec, source: str = "goals") -> Compiled:
    """The plan that makes every goal of `spec` true; `GoalsError` lists what cannot be."""
    problems = goal_problems(scene, spec)
    if problems:
        raise GoalsError(source, problems)
    routes = _route(scene, spec, source)
    if not any(routes.steps.values()):
        done = "; ".join(routes.notes) or "every goal already holds"
        raise GoalsError(source, [Problem("goals", f"nothing to do: {done}")])
    plan = plan_from_routes(scene, routes)
    position = {g.workpiece: i for i, g in enumerate(spec.goals)}
    for op, why in unable(scene, plan):
        at = f"goals[{position[op.workpiece]}]" if op.workpiece in position else "goals"
        problems.append(Problem(at, f"no robot can do {describe_operation(op)}: {why}"))
    if problems:
        raise GoalsError(source, problems)
    _verify(scene, spec, plan)
    return Compiled(plan, tuple(dict.fromkeys(routes.notes)))


def _route(scene: Scene, spec: GoalSpec, source: str) -> Routes:
    """Every goal through the router; each goal that fails is reported once, at its place,
    and the others are still routed, so that all the problems show at once."""
    router = Router(scene, fixed=frozenset(g.workpiece for g in spec.goals if g.stays))
    problems: list[Problem] = []
    failed: set[int] = set()
    for index, intent in _intents(scene, spec):
        if index in failed:
            continue
        try:
            router.step(intent)
        except InstructionError as exc:
            failed.add(index)
            problems.append(Problem(f"goals[{index}]", str(exc)))
    if problems:
        raise GoalsError(source, problems)
    try:
        return router.finish()
    except InstructionError as exc:
        raise GoalsError(source, [Problem("goals", str(exc))]) from None


def _intents(scene: Scene, spec: GoalSpec) -> list[tuple[int, Intent]]:
    """Processes (bases before the parts joined onto them), then destinations."""
    ordered = sorted(enumerate(spec.goals), key=lambda ig: _depth(scene, ig[1].workpiece))
    out = [(i, intent) for i, goal in ordered for intent in _processes(goal)]
    for i, goal in enumerate(spec.goals):
        if goal.destination is not None:
            where = f"the goal of {goal.workpiece}"
            move = Intent(T, [goal.workpiece], where, "put", [goal.destination], one=True)
            out.append((i, move))
    return out


def _processes(goal: WorkpieceGoal) -> list[Intent]:
    where = f"the goal of {goal.workpiece}"
    partners = [goal.onto] if goal.onto else []
    return [
        Intent(
            p.type,
            [goal.workpiece],
            where,
            p.type.value,
            machines=[p.machine] if p.machine else [],
            partners=partners if p.type in (OperationType.WELD, OperationType.ASSEMBLE) else [],
        )
        for p in goal.processes
    ]


def _depth(scene: Scene, wp: str) -> int:
    """How many bases down `wp` sits (0 for a workpiece joined onto nothing)."""
    wps, d = scene.workpieces_by_id, 0
    while (up := wps[wp].assemble_onto) is not None and d < len(wps):
        wp, d = up, d + 1
    return d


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

    groups: dict[str, list[str]] = defaultdict(list)
    for w in scene.workpieces:
        if routes.steps[w.id]:
            groups[root(w.id)].append(w.id)
    ordered = sorted(groups.values(), key=lambda g: min(seen.get(w, late) for w in g))
    return [
        w
        for group in ordered
        for w in sorted(group, key=lambda w: (_depth(scene, w), seen.get(w, late)))
    ]


def plan_from_routes(scene: Scene, routes: Routes) -> TaskPlan:
    """The routed steps as O and Q, numbered O1, O2, ... workpiece by workpiece."""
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


def unable(scene: Scene, plan: TaskPlan) -> list[tuple[Operation, str]]:
    """The operations no robot of the scene can do, each with the robots' reasons."""
    return [(op, why_nobody(scene, op)) for op in plan.operations if not capable_robots(scene, op)]


def describe_operation(op: Operation) -> str:
    if op.machine_2 is not None:
        return f"the transport of {op.workpiece} from {op.machine_1} to {op.machine_2}"
    return f"the {op.type.value} of {op.workpiece} on {op.machine_1}"


def _verify(scene: Scene, spec: GoalSpec, plan: TaskPlan) -> None:
    """The plan must be valid and make every goal true; anything else is a bug here."""
    wrong = [str(p) for p in check_plan(scene, plan, flexible=True)]
    facts = set(plan_effects(scene, plan))
    ops = plan.operations_by_id
    chains: dict[str, list[str]] = {}
    for q in plan.precedence:
        chains.setdefault(q.workpiece, []).extend(q.operations)
    for goal in spec.goals:
        wp = scene.workpieces_by_id[goal.workpiece]
        mine = [ops[o] for o in chains.get(wp.id, ())]
        for p in goal.processes:
            done = (
                RESULT_STATE[p.type] in wp.states or f"{wp.id} is {RESULT_STATE[p.type]}" in facts
            )
            if not done:
                wrong.append(f"{wp.id} does not get {p.type.value}")
            on = any(o.type is p.type and o.machine_1 == p.machine for o in mine)
            if p.machine and not on and RESULT_STATE[p.type] not in wp.states:
                wrong.append(f"{wp.id}'s {p.type.value} is not on {p.machine}")
        moves = [o.machine_2 for o in mine if o.type is T]
        end = moves[-1] if moves else scene.initial_location.get(wp.id)
        if goal.destination and end != goal.destination:
            wrong.append(f"{wp.id} ends on {end}, not on {goal.destination}")
        if goal.stays and any(o.type is T for o in mine):
            wrong.append(f"{wp.id} is moved although it must stay")
    if wrong:
        raise InternalError(
            "the goal compiler made a plan that misses its goals: " + "; ".join(wrong)
        )
