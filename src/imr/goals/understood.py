"""What a plan means, as goals, and goals in a line a person reads at a glance.

Every planner states what it understood as a `GoalSpec`: the goal planner answers in it,
the symbolic planner and the paper's `imr` planner have theirs read off their plan here.
Read off a plan, the spec lists every workpiece of the scene: what it receives (a
process's machine only where `pinned` says the instruction chose it; all of them when
`pinned` is None), where it ends if it is moved there after its last process, and
`stays` if it is not moved at all. Compiling
that spec again gives a plan with the same end state (a property the tests check).
"""

from __future__ import annotations

from collections.abc import Collection

from imr.goals.models import GoalSpec, ProcessGoal, WorkpieceGoal
from imr.plan.models import Operation, TaskPlan
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType

T = OperationType.TRANSPORT
_JOINS = (OperationType.WELD, OperationType.ASSEMBLE)


def goals_from_plan(
    scene: Scene, plan: TaskPlan, pinned: Collection[tuple[OperationType, str]] | None = None
) -> GoalSpec:
    """The goals `plan` reaches; `pinned` holds the (process, machine) pairs to name."""
    return GoalSpec(
        goals=[_goal(scene, w.id, plan.operations_of(w.id), pinned) for w in scene.workpieces]
    )


def _goal(
    scene: Scene,
    wp: str,
    mine: list[Operation],
    pinned: Collection[tuple[OperationType, str]] | None,
) -> WorkpieceGoal:
    processes: list[ProcessGoal] = []
    for op in mine:
        if op.type is T or any(p.type is op.type for p in processes):
            continue
        named = pinned is None or (op.type, op.machine_1) in pinned
        processes.append(ProcessGoal(type=op.type, machine=op.machine_1 if named else None))
    moves = [op for op in mine if op.type is T]
    base = scene.workpieces_by_id[wp].assemble_onto
    onto = base if base and any(p.type in _JOINS for p in processes) else None
    ends_processed = bool(mine) and mine[-1].type is not T  # where its last process left it
    return WorkpieceGoal(
        workpiece=wp,
        processes=processes,
        destination=moves[-1].machine_2 if moves and not ends_processed else None,
        stays=not moves,
        onto=onto,
    )


def describe(scene: Scene, spec: GoalSpec) -> list[str]:
    """One line per workpiece with a goal ("W1: polish, then Conveyor belt"); workpieces
    that only stay are grouped by where they are ("W2, W3: stay on Pallet A")."""
    lines: list[str] = []
    staying: dict[str, list[str]] = {}
    for goal in spec.goals:
        here = scene.initial_location.get(goal.workpiece, "?")
        if goal.stays and not goal.processes:
            staying.setdefault(here, []).append(goal.workpiece)
            continue
        lines.append(f"{goal.workpiece}: {_what(goal, here)}")
    for here, wps in staying.items():
        verb = "stays" if len(wps) == 1 else "stay"
        lines.append(f"{', '.join(wps)}: {verb} on {here}")
    return lines


def _what(goal: WorkpieceGoal, here: str) -> str:
    steps = []
    for p in goal.processes:
        text = p.type.value
        if p.type in _JOINS and goal.onto:
            text += f" onto {goal.onto}"
        if p.machine:
            text += f" on {p.machine}"
        steps.append(text)
    if goal.stays:
        steps[-1] += f" (stays on {here})"
    if goal.destination:
        steps.append(f"then {goal.destination}" if steps else f"to {goal.destination}")
    return ", ".join(steps) if steps else "no goal"


def one_line(scene: Scene, spec: GoalSpec) -> str:
    return "; ".join(describe(scene, spec))
