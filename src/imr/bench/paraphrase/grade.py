"""Grading a plan against authored goals by what it does to each workpiece.

Deliberately independent of the planners and of `imr.goals`: it walks the plan's
operations per workpiece (in the plan's precedence) and compares the resulting end
state with the goals, strictly. A plan passes only if every goal holds and nothing
else happens: a workpiece the goals leave out is neither processed nor moved (except a
base brought to where a part is joined onto it), one without a destination ends where
its last process happened, and one that `stays` is never moved.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from imr.goals.models import GoalSpec, WorkpieceGoal
from imr.plan.models import TaskPlan
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType

T = OperationType.TRANSPORT
JOINS = (OperationType.WELD, OperationType.ASSEMBLE)


class Outcome(StrEnum):
    SUCCESS = "success"  # a plan that does exactly what the goals say
    REFUSED = "refused"  # a plain refusal: the user rewords
    WRONG = "wrong"  # a plan that does something else: the failure that scraps parts
    ERROR = "error"  # the planner crashed: a bug in imr


@dataclass(frozen=True)
class Walk:
    """What a plan does to one workpiece: its processes (type, machine) in order, its
    moves, and where it ends."""

    processes: list[tuple[OperationType, str]]
    moves: int
    end: str


def walk(scene: Scene, plan: TaskPlan, wp: str) -> Walk:
    end = scene.initial_location.get(wp, "?")
    processes: list[tuple[OperationType, str]] = []
    moves = 0
    for op in plan.operations_of(wp):
        if op.type is T:
            moves += 1
            end = op.machine_2 or end
        else:
            processes.append((op.type, op.machine_1))
    return Walk(processes, moves, end)


def _goal_problems(
    scene: Scene, goal: WorkpieceGoal, got: Walk, joined_at: frozenset[str] = frozenset()
) -> list[str]:
    """`joined_at`: machines where parts are joined onto this workpiece. A base with no
    destination may end there: another goal sends it."""
    wp = goal.workpiece
    had = set(scene.workpieces_by_id[wp].states)
    wanted = [p for p in goal.processes if RESULT_STATE[p.type] not in had]  # done already
    problems = []
    kinds = [k for k, _ in got.processes]
    if kinds != [p.type for p in wanted]:
        want = ", ".join(p.type.value for p in wanted) or "nothing"
        problems.append(f"{wp}: receives {_list(kinds)}, the goal is {want}")
    else:
        for p, (_, machine) in zip(wanted, got.processes, strict=False):
            if p.machine and p.machine != machine:
                problems.append(f"{wp}: {p.type.value} on {machine!r}, the goal says {p.machine!r}")
    if goal.stays and got.moves:
        problems.append(f"{wp}: moved {got.moves} time(s), the goal says it stays")
    if goal.destination and got.end != goal.destination:
        problems.append(f"{wp}: ends on {got.end!r}, the goal is {goal.destination!r}")
    ended_elsewhere = got.end != got.processes[-1][1] if got.processes else False
    if not goal.destination and ended_elsewhere and got.end not in joined_at:
        problems.append(
            f"{wp}: moved on to {got.end!r} after its last process; the goal gives no destination"
        )
    return problems


def _list(kinds: list[OperationType]) -> str:
    return ", ".join(k.value for k in kinds) or "nothing"


def end_state_problems(scene: Scene, spec: GoalSpec, plan: TaskPlan) -> list[str]:
    """Every way `plan` misses `spec` (one line each); empty when it does exactly that."""
    problems: list[str] = []
    goals = {g.workpiece: g for g in spec.goals if not g.empty or g.stays}
    bases = {
        scene.workpieces_by_id[g.workpiece].assemble_onto
        for g in spec.goals
        if any(p.type in JOINS for p in g.processes)
    }
    joined_at: dict[str, set[str]] = {}
    for op in plan.operations:
        base = scene.workpieces_by_id[op.workpiece].assemble_onto
        if op.type in JOINS and base is not None:
            joined_at.setdefault(base, set()).add(op.machine_1)
    for w in scene.workpieces:
        got = walk(scene, plan, w.id)
        goal = goals.get(w.id)
        if goal is not None:
            problems += _goal_problems(scene, goal, got, frozenset(joined_at.get(w.id, ())))
        elif got.processes:
            problems.append(f"{w.id}: receives {_list([k for k, _ in got.processes])}, not asked")
        elif got.moves and w.id not in bases:
            problems.append(f"{w.id}: moved to {got.end!r}, not asked")
    return problems
