"""How a scene becomes a 3D cell, without PyBullet: base poses, machine boxes, the places
of a machine that holds several parts, and the points each operation visits.

Positions are the scene's (x, y) in metres; points are world (x, y, z) in metres, with
optional (rx, ry, rz) tool angles in degrees. The floor is z = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from imr.errors import Problem, SceneError
from imr.scene.models import Machine, Robot, Scene
from imr.scene.vocabulary import Device, OperationType

SQUARE = 0.4  # metres: a machine's default footprint side
PLACE_PITCH = 0.3  # metres between the places of a machine that holds several parts
GAP = 0.02  # metres between a machine's top and its lowest point (by default)
APPROACH = 0.15  # metres above a work point where a motion approaches and retreats
DOWN = (180.0, 0.0, 0.0)  # tool angles (degrees) of a tool pointing straight down

Vec = tuple[float, float, float]


@dataclass(frozen=True)
class Target:
    """A point to visit: where, with which tool angles (degrees), and its name."""

    name: str
    xyz: Vec
    angles: Vec = DOWN

    def above(self, height: float = APPROACH) -> Target:
        x, y, z = self.xyz
        return Target(f"above {self.name}", (x, y, z + height), self.angles)


@dataclass(frozen=True)
class Box:
    """A machine as a box standing on the floor: centre (x, y), size (length, width, height)."""

    machine: str
    centre: tuple[float, float]
    size: Vec

    @property
    def top(self) -> float:
        return self.size[2]


def base_pose(robot: Robot) -> tuple[Vec, float]:
    """Where the arm's base stands: (x, y, height) and yaw in degrees."""
    assert robot.arm is not None and robot.position is not None  # checked by the scene
    x, y = robot.position
    return (float(x), float(y), robot.arm.height), robot.arm.yaw


def _places(machine: Machine) -> int:
    """How many places are drawn: the capacity when finite and > 1, else one."""
    return machine.capacity if machine.capacity and machine.capacity > 1 else 1


def _centre(machine: Machine) -> tuple[float, float] | None:
    if machine.position is not None:
        return float(machine.position[0]), float(machine.position[1])
    if machine.points:
        xs = [p[0] for p in machine.points.values()]
        ys = [p[1] for p in machine.points.values()]
        return sum(xs) / len(xs), sum(ys) / len(ys)
    return None


def machine_box(machine: Machine, where: str = "") -> Box:
    """The machine's box: its `size`, or the default one under its lowest point."""
    centre = _centre(machine)
    if centre is None:
        raise SceneError(
            "scene",
            [Problem(where or machine.id, "the 3D cell needs a machine's 'position' or points")],
        )
    if machine.size is not None:
        return Box(machine.id, centre, tuple(machine.size))  # type: ignore[arg-type]
    lowest = min((p[2] for p in machine.points.values()), default=0.5 + GAP)
    length = max(SQUARE, PLACE_PITCH * _places(machine))
    return Box(machine.id, centre, (length, SQUARE, max(lowest - GAP, GAP)))


def _point(name: str, values: tuple[float, ...]) -> Target:
    angles = (values[3], values[4], values[5]) if len(values) == 6 else DOWN
    return Target(name, (values[0], values[1], values[2]), angles)


def _work_point(machine: Machine, box: Box, op_type: OperationType | None) -> Target:
    """The point a machine is worked at: one named for the process, else a place or pick
    point, else the middle of the box's top, 2 cm above it."""
    names = {name.lower(): name for name in machine.points}
    wanted = [op_type.value] if op_type and op_type is not OperationType.TRANSPORT else []
    for key in (*wanted, "place", "pick"):
        for low, name in names.items():
            if key in low:
                return _point(f"{machine.id}.{name}", machine.points[name])
    x, y = box.centre
    return Target(f"{machine.id} top", (x, y, box.top + GAP))


def work_point(
    machine: Machine, box: Box, op_type: OperationType | None = None, place: int = 0
) -> Target:
    """The point an operation visits on `machine` for the part at `place` (0-based): the
    machine's work point, moved along the box's longer side to that place when the machine
    holds several parts (places evenly spread, the first at the lower x or y)."""
    base = _work_point(machine, box, op_type)
    count = _places(machine)
    if count == 1:
        return base
    along_x = box.size[0] >= box.size[1]
    pitch = (box.size[0] if along_x else box.size[1]) / count
    shift = (place % count - (count - 1) / 2) * pitch
    x, y, z = base.xyz
    moved = (x + shift, y, z) if along_x else (x, y + shift, z)
    return Target(f"{base.name} (place {place % count + 1})", moved, base.angles)


def _is_work_name(name: str) -> bool:
    low = name.lower()
    return "place" in low or "pick" in low


def _visits(robot: Robot, machine: Machine, name: str) -> bool:
    """A photo point is the robot's only when its own camera takes the picture there."""
    if "photo" not in name.lower():
        return True
    return robot.carries(Device.HANDHELD_CAMERA) and not machine.mounted_camera


def points_to_reach(robot: Robot, machine: Machine, box: Box) -> list[Target]:
    """Every point `robot` must reach to work this machine: its named points (a photo point
    only if the robot's own camera takes the picture), each place's work point, and the
    approach above each."""
    several = _places(machine) > 1  # then the named work point is not itself a place
    targets = [
        _point(f"{machine.id}.{n}", v)
        for n, v in machine.points.items()
        if _visits(robot, machine, n) and not (several and _is_work_name(n))
    ]
    types: list[OperationType | None] = [
        t for t in machine.operations if t is not OperationType.TRANSPORT
    ]
    types = types or [None]
    for op_type in types:
        for place in range(_places(machine)):
            point = work_point(machine, box, op_type, place)
            targets += [point, point.above()]
    unique: dict[Vec, Target] = {}
    for t in targets:
        unique.setdefault(tuple(round(c, 4) for c in t.xyz), t)  # type: ignore[arg-type]
    return list(unique.values())


def armed_robots(scene: Scene) -> list[Robot]:
    return [r for r in scene.robots if r.arm is not None]


def distance(a: Vec, b: Vec) -> float:
    return math.dist(a, b)
