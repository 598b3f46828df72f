"""`control_device(robot, device, 'on'|'off', machine)`: cameras, grippers and tools.

- A camera switched on takes a photograph of `machine` and returns the image. `'camera'`
  uses the robot's handheld camera when the robot stands at the machine's photo point,
  else the camera mounted over the machine; `'handheld_camera'` and `'mounted_camera'`
  ask for one explicitly.
- A gripper switched on grasps the workpiece whose picking point the robot is at;
  switched off, it places what it holds on `machine`, at the machine's place point.
- Processing tools (polishing tool, welding gun, beveling tool, screwdriver, assembly
  tool) are switched on before, and off after, the processing skills that need them.
"""

from __future__ import annotations

from typing import Any

from imr.scene.models import Machine, Robot
from imr.scene.vocabulary import Device, OperationType
from imr.simulator.values import Image, Place
from imr.simulator.world import RobotState, SkillError, World
from imr.skills.common import machine_arg, must_reach, robot_arg, workpiece_on

CAMERAS = ("camera", "handheld_camera", "mounted_camera")
GRIPPERS = (Device.MAGNETIC_GRIPPER.value, Device.VACUUM_GRIPPER.value)
TOOLS = tuple(
    d.value for d in Device if d.value not in GRIPPERS and d is not Device.HANDHELD_CAMERA
)
SKILL = "control_device"


def _photograph(
    world: World, robot: Robot, state: RobotState, device: str, machine: Machine
) -> Image:
    at_photo_point = state.place == Place(machine.id, "Photo_Point")
    handheld = robot.carries(Device.HANDHELD_CAMERA)
    if device == "handheld_camera" or (device == "camera" and handheld and at_photo_point):
        if not handheld:
            raise SkillError(SKILL, f"{robot.id!r} carries no handheld camera")
        if not at_photo_point:
            raise SkillError(
                SKILL,
                f"a handheld camera photographs {machine.id!r} only from its Photo_Point; "
                f"{robot.id!r} is at {state.place}",
            )
        camera = "handheld"
    else:
        if not machine.mounted_camera:
            hint = (
                f"; {robot.id!r} has a handheld camera but is at {state.place}, not at "
                f"the Photo_Point of {machine.id!r}"
                if handheld and not at_photo_point
                else ""
            )
            raise SkillError(SKILL, f"{machine.id!r} has no mounted camera{hint}")
        must_reach(SKILL, robot, machine.id)
        camera = "mounted"
    image = Image(machine.id, camera, frozenset(world.contents(machine.id)), world.next_serial())
    shown = ", ".join(sorted(image.workpieces)) or "no workpiece"
    world.record(SKILL, robot.id, f"{camera} camera photographs {machine.id!r}: {shown}")
    return image


def _grasp(world: World, robot: Robot, state: RobotState, device: str, machine: Machine) -> None:
    if state.holding is not None:
        raise SkillError(
            SKILL, f"the {state.gripper} of {robot.id!r} already holds {state.holding}"
        )
    spot = state.place.spot
    if state.place.machine is None or not spot.startswith("pick:"):
        raise SkillError(
            SKILL,
            f"{robot.id!r} is at {state.place}, not at a picking point "
            "(compute_picking, motion_plan and move_by_path first)",
        )
    workpiece = spot.removeprefix("pick:")
    if state.place.machine != machine.id:
        raise SkillError(
            SKILL, f"the picking point is on {state.place.machine!r}, not {machine.id!r}"
        )
    workpiece_on(world, SKILL, workpiece, machine.id)
    state.holding, state.gripper = workpiece, device
    world.workpieces[workpiece].location = f"robot:{robot.id}"
    world.record(SKILL, robot.id, f"{device} grasps {workpiece} on {machine.id!r}")


def _release(world: World, robot: Robot, state: RobotState, device: str, machine: Machine) -> None:
    if state.holding is None or state.gripper != device:
        other = f" (its {state.gripper} holds {state.holding})" if state.holding else ""
        raise SkillError(SKILL, f"the {device} of {robot.id!r} holds nothing to release{other}")
    if state.place != Place(machine.id, "Place_Point"):
        raise SkillError(
            SKILL,
            f"{robot.id!r} must be at the Place_Point of {machine.id!r} to place; "
            f"it is at {state.place}",
        )
    if not machine.hosts(OperationType.TRANSPORT):
        raise SkillError(SKILL, f"workpieces cannot be placed on {machine.id!r}")
    if world.is_full(machine.id):
        held = ", ".join(world.contents(machine.id))
        raise SkillError(SKILL, f"{machine.id!r} is full (capacity {machine.capacity}: {held})")
    workpiece, state.holding, state.gripper = state.holding, None, None
    world.workpieces[workpiece].location = machine.id
    world.record(SKILL, robot.id, f"{device} places {workpiece} on {machine.id!r}")


def control_device(world: World, robot: Any, device: Any, state: Any, machine: Any) -> Image | None:
    r, rstate = robot_arg(world, SKILL, robot)
    valid = (*CAMERAS, *GRIPPERS, *TOOLS)
    if device not in valid:
        raise SkillError(SKILL, f"unknown device {device!r} (devices: {', '.join(valid)})")
    if state not in ("on", "off"):
        raise SkillError(SKILL, f"state must be 'on' or 'off', not {state!r}")
    m = machine_arg(world, SKILL, machine)
    if device in CAMERAS:
        return _photograph(world, r, rstate, device, m) if state == "on" else None
    if not r.carries(Device(device)):
        carried = ", ".join(d.value for d in r.devices) or "nothing"
        raise SkillError(SKILL, f"{r.id!r} does not carry a {device} (it carries: {carried})")
    if device in GRIPPERS:
        (_grasp if state == "on" else _release)(world, r, rstate, device, m)
        return None
    if state == "on":
        rstate.devices_on.add(device)
    else:
        rstate.devices_on.discard(device)
    world.record(SKILL, r.id, f"{device} {state}")
    return None
