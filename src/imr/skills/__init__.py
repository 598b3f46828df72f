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

from imr.simulator.world import World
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
    )
}


def bind(world: World) -> dict[str, Callable[..., Any]]:
    """Every skill with its world argument filled in, keyed by name."""

    def bound(skill: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(skill)
        def call(*args: Any, **kwargs: Any) -> Any:
            return skill(world, *args, **kwargs)

        return call

    return {name: bound(skill) for name, skill in SKILLS.items()}


__all__ = ["SKILLS", "bind"]
