"""Perception and geometry skills: find a workpiece in an image and compute where to act.

`detect_object` -> `compute_picking` for transport; `detect_boundary` ->
`compute_trajectory` for polishing; `detect_weld_seam` for welding; `detect_bevel_edge`
for beveling; `compute_assembly_pose` for assembly.
"""

from __future__ import annotations

import reprlib
from typing import Any

from imr.simulator.values import Detection, Image, Target
from imr.simulator.world import SkillError, World
from imr.skills.common import must_reach, robot_arg, typed_arg, workpiece_on


def _in_image(skill: str, image: Any, workpiece_name: Any) -> Image:
    img = typed_arg(skill, "image", image, Image, "control_device(robot, 'camera', 'on', machine)")
    if not isinstance(workpiece_name, str):
        got = reprlib.repr(workpiece_name)
        raise SkillError(skill, f"workpiece_name must be a workpiece's name (a string), not {got}")
    if workpiece_name not in img.workpieces:
        shown = ", ".join(sorted(img.workpieces)) or "no workpiece"
        raise SkillError(
            skill, f"{workpiece_name!r} is not in the image of {img.machine!r} (it shows {shown})"
        )
    return img


def detect_object(world: World, image: Any, workpiece_name: Any) -> Detection:
    skill = "detect_object"
    img = _in_image(skill, image, workpiece_name)
    world.record(skill, None, f"{workpiece_name} on {img.machine!r}")
    return Detection(workpiece_name, img.machine, img.serial)


def _geometry(world: World, skill: str, kind: str, image: Any, workpiece_name: Any) -> Target:
    img = _in_image(skill, image, workpiece_name)
    world.record(skill, None, f"{kind} of {workpiece_name} on {img.machine!r}")
    return Target(kind, workpiece_name, img.machine)


def detect_boundary(world: World, image: Any, workpiece_name: Any) -> Target:
    return _geometry(world, "detect_boundary", "boundary", image, workpiece_name)


def detect_weld_seam(world: World, image: Any, workpiece_name: Any) -> Target:
    return _geometry(world, "detect_weld_seam", "seam", image, workpiece_name)


def detect_bevel_edge(world: World, image: Any, workpiece_name: Any) -> Target:
    return _geometry(world, "detect_bevel_edge", "edge", image, workpiece_name)


def compute_picking(world: World, robot: Any, workpiece: Any) -> Target:
    skill = "compute_picking"
    r, _ = robot_arg(world, skill, robot)
    d = typed_arg(skill, "workpiece", workpiece, Detection, "detect_object")
    must_reach(skill, r, d.machine)
    workpiece_on(world, skill, d.workpiece, d.machine)
    world.record(skill, r.id, f"picking point of {d.workpiece} on {d.machine!r}")
    return Target("pick", d.workpiece, d.machine, robot=r.id)


def compute_trajectory(world: World, robot: Any, boundary: Any) -> Target:
    skill = "compute_trajectory"
    r, _ = robot_arg(world, skill, robot)
    b = typed_arg(skill, "boundary", boundary, Target, "detect_boundary")
    if b.kind != "boundary":
        raise SkillError(skill, f"argument boundary must come from detect_boundary, not a {b.kind}")
    must_reach(skill, r, b.machine)
    world.record(skill, r.id, f"polishing trajectory of {b.workpiece}")
    return Target("trajectory", b.workpiece, b.machine, robot=r.id)


def compute_assembly_pose(world: World, robot: Any, workpiece: Any) -> Target:
    skill = "compute_assembly_pose"
    r, _ = robot_arg(world, skill, robot)
    d = typed_arg(skill, "workpiece", workpiece, Detection, "detect_object")
    base = world.scene.workpieces_by_id[d.workpiece].assemble_onto
    if base is None:
        raise SkillError(skill, f"{d.workpiece} is assembled onto nothing in this scene")
    must_reach(skill, r, d.machine)
    world.record(skill, r.id, f"pose of {d.workpiece} onto {base}")
    return Target("assembly", d.workpiece, d.machine, robot=r.id, base=base)
