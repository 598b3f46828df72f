"""What a valid scene cannot do, found before any instruction: robots that can pick or
process nowhere, machines no robot can serve, parts that can be neither moved nor
processed. The same capability (`imr.plan.capability`) that plan validation, routing and
allocation use, asked of every operation the scene allows; so `imr validate` warns of
what `imr run` would refuse at plan time, in the same words.
"""

from __future__ import annotations

from collections.abc import Iterator

from imr.errors import Problem
from imr.plan.capability import why_robot_cannot
from imr.plan.models import Operation
from imr.scene.models import Scene
from imr.scene.vocabulary import REQUIRED_DEVICES, OperationType

T = OperationType.TRANSPORT


def _moves(scene: Scene, machine: str, workpiece: str) -> Iterator[Operation]:
    for other in scene.machines:
        if other.id != machine and other.hosts(T):
            yield Operation(id="probe", type=T, workpiece=workpiece, machine_1=machine,
                            machine_2=other.id)  # fmt: skip


def _processes(scene: Scene, machine: str, workpiece: str) -> Iterator[Operation]:
    for op in scene.machines_by_id[machine].operations:
        if op is not T:
            yield Operation(id="probe", type=op, workpiece=workpiece, machine_1=machine)


def _possible(scene: Scene, workpiece: str) -> list[Operation]:
    """Every operation the scene allows, on every machine, for a workpiece like this one."""
    return [
        op
        for m in scene.machines
        for op in (*_moves(scene, m.id, workpiece), *_processes(scene, m.id, workpiece))
    ]


def scene_warnings(scene: Scene) -> list[Problem]:
    """One problem per robot, machine or workpiece that can take no part in any plan."""
    sample = scene.workpieces[0].id if scene.workpieces else "a part"
    possible = _possible(scene, sample)
    out = [*_idle_robots(scene, possible), *_unserved_machines(scene, possible)]
    out += _stuck_parts(scene)
    return out


def _idle_robots(scene: Scene, possible: list[Operation]) -> Iterator[Problem]:
    for i, robot in enumerate(scene.robots):
        mine = [op for op in possible if REQUIRED_DEVICES[op.type] & set(robot.devices)]
        if mine and all(why_robot_cannot(robot, op, scene) for op in mine):
            doing = "pick" if all(op.type is T for op in mine) else "work"
            only = scene.model_copy(update={"robots": [robot]})
            yield Problem(f"robots[{i}]", f"{robot.id!r} can {doing} nowhere: {_why(only, mine)}")


def _unserved_machines(scene: Scene, possible: list[Operation]) -> Iterator[Problem]:
    for i, machine in enumerate(scene.machines):
        for kind in machine.operations:
            ops = [op for op in possible if op.type is kind and op.machine_1 == machine.id]
            if kind is T:
                ops += [op for op in possible if op.type is T and op.machine_2 == machine.id]
            if ops and not any(
                why_robot_cannot(r, op, scene) is None for op in ops for r in scene.robots
            ):
                what = "serve" if kind is T else kind.value
                yield Problem(
                    f"machines[{i}]",
                    f"no robot can {what} at {machine.id!r}: " + _why(scene, ops),
                )


def _stuck_parts(scene: Scene) -> Iterator[Problem]:
    for i, wp in enumerate(scene.workpieces):
        at = scene.initial_location.get(wp.id)
        if at is None:
            continue
        ops = [*_moves(scene, at, wp.id), *_processes(scene, at, wp.id)]
        if ops and not any(
            why_robot_cannot(r, op, scene) is None for op in ops for r in scene.robots
        ):
            yield Problem(
                f"workpieces[{i}]",
                f"{wp.id} on {at!r} can be neither moved nor processed: " + _why(scene, ops),
            )


def _why(scene: Scene, ops: list[Operation]) -> str:
    """The reason closest to working: a robot that reaches and carries the right device
    but cannot locate the part says more than one that cannot reach."""
    reasons = [
        r for op in ops for robot in scene.robots if (r := why_robot_cannot(robot, op, scene))
    ]
    for hint in ("cannot locate", "carries no"):
        close = [r for r in reasons if hint in r]
        if close:
            return close[0]
    return reasons[0] if reasons else "no robot"
