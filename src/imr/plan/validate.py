"""Validation of a task plan against its scene, with one located problem per mistake.

These messages are also what a planner sends back to a language model for repair, so each
says what is wrong in terms of the scene and what would be right.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable

from imr.errors import Problem
from imr.plan.capability import capable_robots, why_robot_cannot
from imr.plan.models import Operation, TaskPlan
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType


def _operation_problems(scene: Scene, plan: TaskPlan) -> Iterable[Problem]:
    seen: set[str] = set()
    for i, op in enumerate(plan.operations):
        at = f"operations[{i}]"
        if op.id in seen:
            yield Problem(f"{at}.id", f"duplicate operation id {op.id!r}")
        seen.add(op.id)
        if op.workpiece not in scene.workpieces_by_id:
            yield Problem(f"{at}.workpiece", f"unknown workpiece {op.workpiece!r}")
        for field, mid in (("machine_1", op.machine_1), ("machine_2", op.machine_2)):
            if mid is None:
                continue
            machine = scene.machines_by_id.get(mid)
            if machine is None:
                yield Problem(f"{at}.{field}", f"unknown machine {mid!r}")
            elif not machine.hosts(op.type):
                hosted = ", ".join(o.value for o in machine.operations) or "nothing"
                yield Problem(
                    f"{at}.{field}",
                    f"machine {mid!r} does not host {op.type.value} (it hosts: {hosted})",
                )
        workpiece = scene.workpieces_by_id.get(op.workpiece)
        if op.type is OperationType.ASSEMBLE and workpiece and workpiece.assemble_onto is None:
            yield Problem(
                f"{at}.workpiece",
                f"workpiece {op.workpiece!r} has no assemble_onto part in the scene",
            )


def _allocation_problems(scene: Scene, plan: TaskPlan, flexible: bool) -> Iterable[Problem]:
    ops = plan.operations_by_id
    counts = Counter(a.operation for a in plan.allocations)
    for i, alloc in enumerate(plan.allocations):
        at = f"allocations[{i}]"
        op = ops.get(alloc.operation)
        robot = scene.robots_by_id.get(alloc.robot)
        if op is None:
            yield Problem(f"{at}.operation", f"unknown operation {alloc.operation!r}")
        elif counts[alloc.operation] > 1:
            yield Problem(f"{at}.operation", f"operation {alloc.operation!r} allocated twice")
        if robot is None:
            yield Problem(f"{at}.robot", f"unknown robot {alloc.robot!r}")
        elif op is None or not _resolvable(scene, op):
            continue  # the operation's own problems are reported at the operation
        elif (why := why_robot_cannot(robot, op, scene)) is not None:
            capable = ", ".join(repr(r) for r in capable_robots(scene, op)) or "none"
            yield Problem(at, f"{alloc.operation}: {why}; robots that can: {capable}")
    for i, op in enumerate(plan.operations):
        if not flexible and op.id not in counts:
            capable = ", ".join(repr(r) for r in capable_robots(scene, op)) or "none"
            yield Problem(
                f"operations[{i}]",
                f"operation {op.id!r} is allocated to no robot (robots that can: {capable})",
            )
        elif flexible and _resolvable(scene, op) and not capable_robots(scene, op):
            yield Problem(f"operations[{i}]", f"no robot of the scene can do {op.id!r}")


def _resolvable(scene: Scene, op: Operation) -> bool:
    return all(m in scene.machines_by_id for m in op.machines)


def _precedence_problems(scene: Scene, plan: TaskPlan) -> Iterable[Problem]:
    ops = plan.operations_by_id
    listed: dict[str, str] = {}
    seen_workpieces: set[str] = set()
    for i, entry in enumerate(plan.precedence):
        at = f"precedence[{i}]"
        if entry.workpiece not in scene.workpieces_by_id:
            yield Problem(f"{at}.workpiece", f"unknown workpiece {entry.workpiece!r}")
        if entry.workpiece in seen_workpieces:
            yield Problem(f"{at}.workpiece", f"workpiece {entry.workpiece!r} has two sequences")
        seen_workpieces.add(entry.workpiece)
        for j, oid in enumerate(entry.operations):
            op = ops.get(oid)
            if op is None:
                yield Problem(f"{at}.operations[{j}]", f"unknown operation {oid!r}")
                continue
            if oid in listed:
                yield Problem(
                    f"{at}.operations[{j}]",
                    f"operation {oid!r} is listed again (first in {listed[oid]}): a cycle",
                )
                continue
            listed[oid] = at
            if op.workpiece != entry.workpiece:
                yield Problem(
                    f"{at}.operations[{j}]",
                    f"operation {oid!r} works on {op.workpiece!r}, not {entry.workpiece!r}",
                )
    for i, op in enumerate(plan.operations):
        if op.id not in listed:
            yield Problem(
                f"operations[{i}]",
                f"operation {op.id!r} is in no precedence sequence (add it to {op.workpiece!r})",
            )


def _location_problems(scene: Scene, plan: TaskPlan) -> Iterable[Problem]:
    """Walk each workpiece's sequence: every operation must find it where it says."""
    ops = plan.operations_by_id
    for i, entry in enumerate(plan.precedence):
        where = scene.initial_location.get(entry.workpiece)
        for j, oid in enumerate(entry.operations):
            op = ops.get(oid)
            if op is None or where is None or op.workpiece != entry.workpiece:
                continue
            if op.machine_1 != where:
                verb = "starts" if op.type is OperationType.TRANSPORT else "happens"
                yield Problem(
                    f"precedence[{i}].operations[{j}]",
                    f"{oid} ({op.type.value}) {verb} at {op.machine_1!r} but "
                    f"{entry.workpiece!r} is on {where!r} at that point",
                )
            if op.machine_2 is not None:
                where = op.machine_2


def check_plan(scene: Scene, plan: TaskPlan, *, flexible: bool = False) -> list[Problem]:
    """Every problem of `plan` against `scene`. With `flexible`, allocations may be partial."""
    operations = list(_operation_problems(scene, plan))
    allocations = list(_allocation_problems(scene, plan, flexible))
    order = list(_precedence_problems(scene, plan))
    problems = [*operations, *allocations, *order]
    if not operations and not order:  # where a workpiece is: followed only in a sound plan
        problems += _location_problems(scene, plan)
    return problems
