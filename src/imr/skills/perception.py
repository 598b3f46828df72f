"""Perception and geometry skills: find a workpiece in an image and compute where to act.

`detect_object` -> `compute_picking` for transport; `detect_boundary` ->
`compute_trajectory` for polishing; `detect_weld_seam` for welding; `detect_bevel_edge`
for beveling; `compute_assembly_pose` for assembly. Without a camera: `taught_point` (a
part in a fixed nest) and `taught_path` (a process taught on its fixture).
"""

from __future__ import annotations

import reprlib
from typing import Any

from imr.scene.models import Machine, Robot
from imr.simulator.values import Detection, Image, Target
from imr.simulator.world import SkillError, World
from imr.skills.common import machine_arg, must_reach, robot_arg, typed_arg, workpiece_on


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


#: What a taught path is called for each process, as the processing skills expect it.
_TAUGHT_KIND = {"polish": "trajectory", "weld": "seam", "bevel": "edge", "assemble": "assembly"}


def _taught_on(
    world: World, skill: str, robot: Any, machine: Any, workpiece_name: Any
) -> tuple[Robot, Machine]:
    r, _ = robot_arg(world, skill, robot)
    m = machine_arg(world, skill, machine)
    if not isinstance(workpiece_name, str):
        got = reprlib.repr(workpiece_name)
        raise SkillError(skill, f"workpiece_name must be a workpiece's name (a string), not {got}")
    must_reach(skill, r, m.id)
    workpiece_on(world, skill, workpiece_name, m.id)
    return r, m


def taught_point(world: World, robot: Any, machine: Any, workpiece_name: Any) -> Target:
    """The taught picking point of a workpiece that sits in a fixed nest, no camera needed."""
    skill = "taught_point"
    r, m = _taught_on(world, skill, robot, machine, workpiece_name)
    if not m.taught_pick:
        raise SkillError(
            skill, f"{m.id!r} has no taught pick points (taught_pick is false); use a camera"
        )
    world.record(skill, r.id, f"taught picking point of {workpiece_name} on {m.id!r}")
    return Target("pick", workpiece_name, m.id, robot=r.id)


def taught_path(
    world: World, robot: Any, machine: Any, workpiece_name: Any, process: Any
) -> Target:
    """The taught tool path of a process for a workpiece held in the machine's fixture."""
    skill = "taught_path"
    r, m = _taught_on(world, skill, robot, machine, workpiece_name)
    if process not in _TAUGHT_KIND:
        raise SkillError(
            skill, f"process must be one of {', '.join(_TAUGHT_KIND)}, not {reprlib.repr(process)}"
        )
    if process not in {op.value for op in m.taught_paths}:
        taught = ", ".join(op.value for op in m.taught_paths) or "none"
        raise SkillError(skill, f"{m.id!r} has no taught {process} path (taught: {taught})")
    base = None
    if process == "assemble":
        base = world.scene.workpieces_by_id[workpiece_name].assemble_onto
        if base is None:
            raise SkillError(skill, f"{workpiece_name} is assembled onto nothing in this scene")
    world.record(skill, r.id, f"taught {process} path of {workpiece_name} on {m.id!r}")
    return Target(_TAUGHT_KIND[process], workpiece_name, m.id, robot=r.id, base=base)
