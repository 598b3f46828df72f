"""Processing skills: polish along a trajectory, weld along a seam, bevel along an edge,
insert a part at its assembly pose. Each needs its tool switched on, the robot at the
target's start, and the workpiece lying (not held) on a machine that hosts the process."""

from __future__ import annotations

from typing import Any

from imr.scene.vocabulary import RESULT_STATE, Device, OperationType
from imr.simulator.values import Target
from imr.simulator.world import ConflictError, SkillError, World
from imr.skills.common import robot_arg, typed_arg, workpiece_on


def _process(
    world: World,
    skill: str,
    robot: Any,
    target: Any,
    kind: str,
    made_by: str,
    op_type: OperationType,
    tools: tuple[Device, ...],
) -> Target:
    r, state = robot_arg(world, skill, robot)
    t = typed_arg(skill, kind, target, Target, made_by)
    if t.kind != kind:
        raise SkillError(skill, f"the argument must come from {made_by}, not be {t.place}")
    if t.robot is not None and t.robot != r.id:
        raise SkillError(skill, f"the {t.place} was computed for {t.robot!r}, not {r.id!r}")
    if not any(tool.value in state.devices_on for tool in tools):
        names = " or ".join(tool.value for tool in tools)
        raise SkillError(skill, f"the {names} of {r.id!r} is not on")
    if state.place != t.place:
        raise SkillError(skill, f"{r.id!r} is at {state.place}, not at the start of the {kind}")
    workpiece_on(world, skill, t.workpiece, t.machine)
    machine = world.scene.machines_by_id[t.machine]
    if not machine.hosts(op_type):
        raise SkillError(
            skill, f"{t.workpiece} is on {t.machine!r}, which does not host {op_type.value}"
        )
    if machine.exclusive:
        holder = world.busy.get(machine.id)
        if holder is not None and holder != world.operation:
            raise ConflictError(
                f"{machine.id!r} serves one operation at a time but {holder} is still "
                f"processing on it when {world.operation} starts",
                skill=skill,
            )
        if world.operation is not None:
            world.busy[machine.id] = world.operation
    return t


def _part_in_place(world: World, skill: str, part: str, t: Target, role: str) -> None:
    where = world.workpieces[part].location
    if where != t.machine:
        now = f"held by {where[6:]!r}" if where.startswith("robot:") else f"on {where!r}"
        raise SkillError(
            skill, f"{part} ({role} for {t.workpiece}) is not on {t.machine!r} yet; it is {now}"
        )


def _finish(world: World, skill: str, robot: str, t: Target, op_type: OperationType) -> None:
    world.workpieces[t.workpiece].states.add(RESULT_STATE[op_type].value)
    world.record(skill, robot, f"{t.workpiece} {RESULT_STATE[op_type].value} on {t.machine!r}")


def polish_along(world: World, robot: Any, trajectory: Any) -> None:
    skill, op = "polish_along", OperationType.POLISH
    t = _process(
        world,
        skill,
        robot,
        trajectory,
        "trajectory",
        "compute_trajectory",
        op,
        (Device.POLISHING_TOOL,),
    )
    _finish(world, skill, robot, t, op)


def weld_along_seam(world: World, robot: Any, seam: Any) -> None:
    skill, op = "weld_along_seam", OperationType.WELD
    t = _process(world, skill, robot, seam, "seam", "detect_weld_seam", op, (Device.WELDING_GUN,))
    mate = world.scene.workpieces_by_id[t.workpiece].assemble_onto
    if mate is not None:
        _part_in_place(world, skill, mate, t, "the part it is welded to")
    _finish(world, skill, robot, t, op)


def bevel_along_edge(world: World, robot: Any, edge: Any) -> None:
    skill, op = "bevel_along_edge", OperationType.BEVEL
    t = _process(
        world, skill, robot, edge, "edge", "detect_bevel_edge", op, (Device.BEVELING_TOOL,)
    )
    _finish(world, skill, robot, t, op)


def insert_part(world: World, robot: Any, pose: Any) -> None:
    skill, op = "insert_part", OperationType.ASSEMBLE
    tools = (Device.SCREWDRIVER, Device.ASSEMBLY_TOOL)
    t = _process(world, skill, robot, pose, "assembly", "compute_assembly_pose", op, tools)
    if t.base is not None:
        _part_in_place(world, skill, t.base, t, "its base")
    _finish(world, skill, robot, t, op)
