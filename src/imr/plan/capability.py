"""What a robot can do: the one answer that plan validation, the planners' routing, the
solvers' choice of robots, the prompts' rules and the repair messages all share.

A robot can do an operation when it reaches every machine the operation touches, carries
a device the operation type needs, and can locate the workpiece at machine 1: with its
handheld camera, with the camera mounted over the machine, or, without a camera, at the
machine's taught pick points (transport) or along a path taught there for the process.
These are exactly the branches of the bundled process tree (a test checks that every
capable robot has a branch that fits, and no other has), so a plan accepted here never
fails later for want of a way to do an operation.
"""

from __future__ import annotations

from imr.plan.models import Operation
from imr.scene.models import Machine, Robot, Scene
from imr.scene.vocabulary import REQUIRED_DEVICES, Device, OperationType


def why_robot_cannot(robot: Robot, op: Operation, scene: Scene) -> str | None:
    """Why `robot` cannot do `op` in `scene`, in the user's words, or None when it can."""
    for mid in op.machines:
        if not robot.reaches(mid):
            reach = ", ".join(repr(m) for m in robot.workspace) or "nothing"
            return f"{robot.id!r} cannot reach {mid!r} (its workspace: {reach})"
    needed = REQUIRED_DEVICES[op.type]
    if not needed.intersection(robot.devices):
        names = " or ".join(sorted(d.value for d in needed))
        return f"{robot.id!r} carries no {names}, which {op.type.value} needs"
    machine = scene.machines_by_id.get(op.machine_1)
    if machine is None:
        return None  # an unknown machine is reported where the plan names it
    return why_blind(robot, op, machine)


def why_blind(robot: Robot, op: Operation, machine: Machine) -> str | None:
    """Why `robot` cannot locate `op`'s workpiece on `machine`, or None when it can."""
    if robot.carries(Device.HANDHELD_CAMERA) or machine.mounted_camera:
        return None
    if op.type is OperationType.TRANSPORT:
        if machine.taught_pick:
            return None
        missing, field = "no taught pick points", "taught_pick"
    else:
        if op.type in machine.taught_paths:
            return None
        missing, field = f"no taught {op.type.value} path", f"{op.type.value} in taught_paths"
    return (
        f"{robot.id!r} cannot locate {op.workpiece} on {machine.id!r}: it carries no "
        f"handheld_camera, and {machine.id!r} has no mounted camera and {missing} ({field}); "
        "add one of them"
    )


def capable_robots(scene: Scene, op: Operation) -> list[str]:
    """Ids of the robots that can do `op`, in scene order."""
    return [r.id for r in scene.robots if why_robot_cannot(r, op, scene) is None]
