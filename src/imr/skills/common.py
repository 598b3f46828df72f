"""Argument checks shared by every skill, each failing with a `SkillError` that says how."""

from __future__ import annotations

from typing import Any, TypeVar

from imr.scene.models import Machine, Robot
from imr.simulator.world import MachineData, RobotState, SkillError, World

T = TypeVar("T")


def robot_arg(world: World, skill: str, robot: Any) -> tuple[Robot, RobotState]:
    """The robot named `robot`, which must be the one the running operation is allocated to."""
    if not isinstance(robot, str) or robot not in world.scene.robots_by_id:
        names = ", ".join(repr(r) for r in world.scene.robots_by_id)
        raise SkillError(skill, f"{robot!r} is not a robot of the scene (robots: {names})")
    if world.operation is None:
        raise SkillError(skill, "skills run only inside an operation's function call")
    if world.operation_robot is not None and robot != world.operation_robot:
        raise SkillError(
            skill,
            f"operation {world.operation} is allocated to {world.operation_robot!r}, "
            f"but the program uses {robot!r}",
        )
    return world.scene.robots_by_id[robot], world.robots[robot]


def machine_arg(world: World, skill: str, machine: Any) -> Machine:
    """A machine given as its scene data (`machine_1`) or by name."""
    mid = machine.id if isinstance(machine, MachineData) else machine
    if not isinstance(mid, str) or mid not in world.scene.machines_by_id:
        raise SkillError(skill, f"{machine!r} is not a machine of the scene")
    return world.scene.machines_by_id[mid]


def typed_arg(skill: str, name: str, value: Any, kind: type[T], made_by: str) -> T:
    if not isinstance(value, kind):
        raise SkillError(
            skill, f"argument {name} must be the result of {made_by}, got {type(value).__name__}"
        )
    return value


def must_reach(skill: str, robot: Robot, machine: str) -> None:
    if not robot.reaches(machine):
        reach = ", ".join(repr(m) for m in robot.workspace) or "nothing"
        raise SkillError(skill, f"{robot.id!r} cannot reach {machine!r} (its workspace: {reach})")


def workpiece_on(world: World, skill: str, workpiece: str, machine: str) -> None:
    """The workpiece must still lie on `machine` (not moved, not held since it was seen)."""
    where = world.workpieces[workpiece].location
    if where != machine:
        now = f"held by {where[6:]!r}" if where.startswith("robot:") else f"on {where!r}"
        raise SkillError(skill, f"{workpiece} is no longer on {machine!r}; it is {now}")
