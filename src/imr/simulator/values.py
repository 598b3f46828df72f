"""Values that flow through robot programs: points, paths, images, detections, poses.

They are small frozen records that remember where they came from (which robot, which
machine, which workpiece), so that a skill can tell a picking point computed for one
workpiece from another, or a path planned before the robot moved from a fresh one.
Programs never look inside them; they only pass them from skill to skill.
"""

from __future__ import annotations

from dataclasses import dataclass

HOME = "home"


@dataclass(frozen=True)
class Place:
    """Where a robot's tool is: home, or a spot at a machine (a named point, or the
    approach point of a workpiece computed by a skill, such as `pick:W1`)."""

    machine: str | None
    spot: str

    def __str__(self) -> str:
        if self.machine is None:
            return "home"
        kind, _, workpiece = self.spot.partition(":")
        if workpiece:
            return f"the {_TARGET_WORDS.get(kind, kind)} of {workpiece} on {self.machine!r}"
        return f"{self.spot} of {self.machine!r}"


_TARGET_WORDS = {
    "pick": "picking point",
    "trajectory": "polishing trajectory",
    "seam": "weld seam",
    "edge": "bevel edge",
    "assembly": "assembly pose",
}


HOME_PLACE = Place(None, HOME)


@dataclass(frozen=True)
class ScenePoint:
    """A named point of a machine, in scene coordinates: `machine['Points']['Photo_Point']`."""

    machine: str
    name: str
    xyz: tuple[float, ...]


@dataclass(frozen=True)
class RobotPoint:
    """A scene point expressed in one robot's frame by `convert_to_robot`."""

    robot: str
    machine: str
    name: str


@dataclass(frozen=True)
class Path:
    """A collision-free path planned by `motion_plan` from `origin` to `target`."""

    robot: str
    origin: Place
    target: Place
    serial: int


@dataclass(frozen=True)
class Image:
    """A photograph of a machine: which workpieces it showed, and with which camera."""

    machine: str
    camera: str
    workpieces: frozenset[str]
    serial: int


@dataclass(frozen=True)
class Detection:
    """A workpiece located in an image by `detect_object`."""

    workpiece: str
    machine: str
    image: int


@dataclass(frozen=True)
class Target:
    """A computed target on a workpiece: a picking point, a polishing trajectory, a weld
    seam, a bevel edge or an assembly pose. `kind` tells which; `robot` is whom it is
    for (None for detections of geometry, which any robot may use)."""

    kind: str  # "pick", "trajectory", "seam", "edge", "boundary", "assembly"
    workpiece: str
    machine: str
    robot: str | None = None
    base: str | None = None  # assembly: the part it goes onto

    @property
    def place(self) -> Place:
        return Place(self.machine, f"{self.kind}:{self.workpiece}")
