"""The atomic skill library that every statement of an execution function calls.

Names and argument order follow the paper's figure (`convert_to_robot(robot, point)`,
`motion_plan(robot, target)`, `move_by_path(robot, path)`, `control_device(robot, device,
'on'|'off', machine)`, `detect_object(image, workpiece_name)`, `compute_picking(robot,
workpiece)`, ...). Each is implemented against the symbolic `World`; `bind` gives a
program the versions bound to one world. docs/skills.md documents every skill.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

from imr.simulator.faults import DROPPED, FaultKind
from imr.simulator.world import FaultError, World
from imr.skills.devices import control_device
from imr.skills.motion import convert_to_robot, motion_plan, move_by_path
from imr.skills.perception import (
    compute_assembly_pose,
    compute_picking,
    compute_trajectory,
    detect_bevel_edge,
    detect_boundary,
    detect_object,
    detect_weld_seam,
    taught_path,
    taught_point,
)
from imr.skills.processing import bevel_along_edge, insert_part, polish_along, weld_along_seam

SKILLS: dict[str, Callable[..., Any]] = {
    f.__name__: f
    for f in (
        convert_to_robot,
        motion_plan,
        move_by_path,
        control_device,
        detect_object,
        compute_picking,
        detect_boundary,
        compute_trajectory,
        polish_along,
        detect_weld_seam,
        weld_along_seam,
        detect_bevel_edge,
        bevel_along_edge,
        compute_assembly_pose,
        insert_part,
        taught_point,
        taught_path,
    )
}


def bind(world: World) -> dict[str, Callable[..., Any]]:
    """Every skill with its world argument filled in, keyed by name. When the world has
    faults to inject, each call first asks whether it fails."""

    def bound(name: str, skill: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(skill)
        def call(*args: Any, **kwargs: Any) -> Any:
            if world.injector is not None:
                _maybe_fail(world, name)
            return skill(world, *args, **kwargs)

        return call

    return {name: bound(name, skill) for name, skill in SKILLS.items()}


def _maybe_fail(world: World, skill: str) -> None:
    """Raise the injected fault of this call, if any, leaving the cell as it would be."""
    robot = world.operation_robot
    state = world.robots.get(robot) if robot is not None else None
    holding = state.holding if state is not None else None
    assert world.injector is not None
    kind = world.injector.fault_for(world.operation, skill, holding is not None)
    if kind is None:
        return
    if kind is FaultKind.DROPPED and state is not None and holding is not None:
        world.workpieces[holding].location = DROPPED
        state.holding, state.gripper = None, None
        message = f"{robot!r} dropped {holding} while moving: it is out of the cell"
    elif kind is FaultKind.NOT_FOUND:
        message = "the camera found nothing where the part should be"
    elif kind is FaultKind.DEVICE_ERROR:
        message = "the device did not respond"
    else:
        message = f"{robot!r} was stopped by its operator"
    world.record(skill, robot, f"FAULT {kind.value}: {message}")
    raise FaultError(kind.value, skill, message)


#: One line per skill for prompts: the call as programs write it, and what it does.
SKILL_SUMMARIES: dict[str, str] = {
    "convert_to_robot": "convert_to_robot(robot, point) -> a machine point (machine['Points'][name]) in the robot's frame",
    "motion_plan": "motion_plan(robot, target) -> a path from where the robot is to target ('home', a converted point, a picking point, trajectory, seam, edge or assembly pose)",
    "move_by_path": "move_by_path(robot, path): follow a planned path",
    "control_device": "control_device(robot, device, 'on'|'off', machine): device is 'camera' (on: returns an image of machine; handheld camera only from the machine's Photo_Point, else the mounted camera), 'magnetic_gripper' or 'vacuum_gripper' (on: grasp at a picking point; off: place on machine at its Place_Point), or a tool: 'polishing_tool', 'welding_gun', 'beveling_tool', 'screwdriver', 'assembly_tool'",
    "detect_object": "detect_object(image, workpiece_name) -> the workpiece located in the image",
    "compute_picking": "compute_picking(robot, workpiece) -> the picking point of a detected workpiece",
    "detect_boundary": "detect_boundary(image, workpiece_name) -> the boundary of a workpiece to polish",
    "compute_trajectory": "compute_trajectory(robot, boundary) -> a polishing trajectory (move to it before polishing)",
    "polish_along": "polish_along(robot, trajectory): polish (polishing tool on, robot at the trajectory)",
    "detect_weld_seam": "detect_weld_seam(image, workpiece_name) -> the weld seam (move to it before welding)",
    "weld_along_seam": "weld_along_seam(robot, seam): weld (welding gun on, robot at the seam)",
    "detect_bevel_edge": "detect_bevel_edge(image, workpiece_name) -> the edge to bevel (move to it first)",
    "bevel_along_edge": "bevel_along_edge(robot, edge): bevel (beveling tool on, robot at the edge)",
    "compute_assembly_pose": "compute_assembly_pose(robot, workpiece) -> where a detected part goes on its base (move to it first)",
    "insert_part": "insert_part(robot, pose): insert the part (screwdriver or assembly tool on, robot at the pose)",
    "taught_point": "taught_point(robot, machine, workpiece_name) -> the taught picking point of a workpiece in a fixed nest (machines with taught_pick; no camera)",
    "taught_path": "taught_path(robot, machine, workpiece_name, process) -> the taught trajectory, seam, edge or assembly pose of process on machine (machines with that process in taught_paths; no camera; move to it first)",
}

assert set(SKILL_SUMMARIES) == set(SKILLS), "every skill needs a summary for prompts"

__all__ = ["SKILLS", "SKILL_SUMMARIES", "bind"]
