"""Motion skills: `convert_to_robot`, `motion_plan`, `move_by_path`."""

from __future__ import annotations

from typing import Any

from imr.simulator.values import HOME, HOME_PLACE, Path, Place, RobotPoint, ScenePoint, Target
from imr.simulator.world import SkillError, World
from imr.skills.common import must_reach, robot_arg, typed_arg


def convert_to_robot(world: World, robot: Any, point: Any) -> RobotPoint:
    """Express a machine's named point in the robot's frame."""
    skill = "convert_to_robot"
    r, _ = robot_arg(world, skill, robot)
    p = typed_arg(skill, "point", point, ScenePoint, "machine['Points'][name]")
    world.record(skill, r.id, f"{p.name} of {p.machine!r}")
    return RobotPoint(r.id, p.machine, p.name)


def _destination(skill: str, robot: str, target: Any) -> Place:
    if isinstance(target, str) and target == HOME:
        return HOME_PLACE
    if isinstance(target, RobotPoint):
        if target.robot != robot:
            raise SkillError(skill, f"the point was converted for {target.robot!r}, not {robot!r}")
        return Place(target.machine, target.name)
    if isinstance(target, Target) and target.kind == "boundary":
        raise SkillError(skill, "a boundary is not a target: use compute_trajectory first")
    if isinstance(target, Target):
        if target.robot is not None and target.robot != robot:
            raise SkillError(
                skill, f"the {target.place} was computed for {target.robot!r}, not {robot!r}"
            )
        return target.place
    raise SkillError(
        skill,
        "target must be 'home', a point from convert_to_robot, or a picking point, "
        f"trajectory, seam, edge or assembly pose; got {type(target).__name__}",
    )


def motion_plan(world: World, robot: Any, target: Any) -> Path:
    """Plan a path for the robot from where it is now to `target`."""
    skill = "motion_plan"
    r, state = robot_arg(world, skill, robot)
    dest = _destination(skill, r.id, target)
    if dest.machine is not None:
        must_reach(skill, r, dest.machine)
    world.record(skill, r.id, f"from {state.place} to {dest}")
    return Path(r.id, state.place, dest, world.next_serial())


def move_by_path(world: World, robot: Any, path: Any) -> None:
    """Follow a planned path. The robot must still be where the path was planned from."""
    skill = "move_by_path"
    r, state = robot_arg(world, skill, robot)
    p = typed_arg(skill, "path", path, Path, "motion_plan")
    if p.robot != r.id:
        raise SkillError(skill, f"the path was planned for {p.robot!r}, not {r.id!r}")
    if p.origin != state.place:
        raise SkillError(skill, f"the path starts at {p.origin} but {r.id!r} is at {state.place}")
    state.place = p.target
    world.record(skill, r.id, f"to {p.target}")
