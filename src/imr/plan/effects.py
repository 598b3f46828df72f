"""What a plan promises: the workpiece state changes its operations imply.

Written as Status facts (`W1 at Conveyor belt`, `W1 is polished`), so that a program's
simulated Status can be checked against the plan it was generated for.
"""

from __future__ import annotations

from imr.plan.models import TaskPlan
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType


def plan_effects(scene: Scene, plan: TaskPlan) -> list[str]:
    ops = plan.operations_by_id
    facts: list[str] = []
    for entry in plan.precedence:
        start = scene.initial_location.get(entry.workpiece)
        where = start
        before = {s.value for s in scene.workpieces_by_id[entry.workpiece].states}
        gained: set[str] = set()
        for oid in entry.operations:
            op = ops[oid]
            if op.type is OperationType.TRANSPORT:
                where = op.machine_2
            else:
                gained.add(RESULT_STATE[op.type].value)
        if where != start:
            facts.append(f"{entry.workpiece} at {where}")
        facts += [f"{entry.workpiece} is {s}" for s in sorted(gained - before)]
    return sorted(facts)
