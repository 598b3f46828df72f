"""Reach: inverse kinematics for every point a robot must visit on each machine.

For each armed robot, every machine of the cell is tried, so the answer says both whether
the workspace list holds (each listed machine's points reachable) and which machines the
arm could reach that the list leaves out: a workspace can be checked against geometry or
derived from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from imr.scene.models import Scene
from imr.sim3d.cell import Arm, Cell
from imr.sim3d.geometry import Target, points_to_reach

FAR = 0.1  # metres beyond the data sheet's reach where IK is not even tried


@dataclass(frozen=True)
class Unreachable:
    """A point of a machine a robot's arm cannot put its tool on, and why."""

    robot: str
    machine: str
    point: Target
    distance: float  # metres from the arm's base
    reason: str

    def line(self) -> str:
        x, y, z = self.point.xyz
        return (
            f"{self.robot} cannot reach {self.point.name} at ({x:.2f}, {y:.2f}, {z:.2f}): "
            f"{self.reason}"
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "robot": self.robot,
            "machine": self.machine,
            "point": self.point.name,
            "xyz": list(self.point.xyz),
            "distance_m": round(self.distance, 3),
            "reason": self.reason,
        }


@dataclass(frozen=True)
class RobotReach:
    """What one armed robot reaches, against what its workspace lists."""

    robot: str
    model: str
    listed: tuple[str, ...]
    reaches: tuple[str, ...]  # machines all of whose points it reaches
    problems: tuple[Unreachable, ...]  # points of listed machines it cannot reach

    @property
    def extra(self) -> tuple[str, ...]:
        """Machines it reaches that its workspace does not list."""
        return tuple(m for m in self.reaches if m not in self.listed)

    @property
    def ok(self) -> bool:
        return not self.problems

    def lines(self) -> list[str]:
        really = ", ".join(self.reaches) or "no machine"
        head = f"{self.robot} ({self.model}) really reaches: {really}"
        lines = [head] + [f"  {p.line()}" for p in self.problems]
        if self.extra:
            lines.append(
                f"  it also reaches {', '.join(self.extra)}, which its workspace does not list"
            )
        return lines

    def to_json(self) -> dict[str, Any]:
        return {
            "robot": self.robot,
            "model": self.model,
            "workspace": list(self.listed),
            "reaches": list(self.reaches),
            "unreachable": [p.to_json() for p in self.problems],
        }


def _beyond(arm: Arm, target: Target) -> str | None:
    """The reason a point is beyond the data sheet's reach, with how far to move the base;
    None when it is within reach (or the reach is not known)."""
    model = arm.model
    if model.reach is None:
        return None
    limit = model.reach + model.tool_length
    x, y, z = target.xyz
    out = math.hypot(x - arm.base[0], y - arm.base[1])
    up = z - (arm.base[2] + model.shoulder)
    distance = math.hypot(out, up)
    if distance <= limit:
        return None
    with_tool = f" (with the tool, {limit:.2f} m)" if model.tool_length else ""
    head = (
        f"{distance:.2f} m from its shoulder, beyond the {model.title}'s reach of "
        f"{model.reach:.2f} m{with_tool}"
    )
    if abs(up) < limit:
        closer = out - math.sqrt(limit**2 - up**2) + 0.05
        return (
            f"{head}: move the base at least {closer:.2f} m towards it, or leave the "
            "machine out of the workspace"
        )
    way = "raise" if up > 0 else "lower"
    return f"{head}: {way} the base by at least {abs(up) - limit + 0.05:.2f} m"


def _reason(cell: Cell, arm: Arm, target: Target) -> str | None:
    """Why the arm cannot reach `target`, and what would help; None when it can."""
    beyond = _beyond(arm, target)
    if beyond is not None and _far_beyond(arm, target):
        return beyond  # IK could not get there anyway
    found = cell.solve(arm, target)
    if found.reached:
        return None
    if beyond is not None:
        return beyond
    out = math.hypot(target.xyz[0] - arm.base[0], target.xyz[1] - arm.base[1])
    where = f"{out:.2f} m out from the base and {target.xyz[2] - arm.base[2]:+.2f} m above it"
    if found.error <= 0.005:
        return (
            f"reachable only with the tool tilted {found.angle:.0f} degrees from the direction "
            f"asked (straight down unless the point gives rx, ry, rz); it is {where}"
        )
    return (
        f"the nearest pose the arm finds leaves the tool {found.error * 100:.1f} cm away; it "
        f"is {where}: a point close to the base or far above or below it is out of a "
        "tool-down pose, so move the base or change its height"
    )


def _far_beyond(arm: Arm, target: Target) -> bool:
    model = arm.model
    assert model.reach is not None
    shoulder = (arm.base[0], arm.base[1], arm.base[2] + model.shoulder)
    return math.dist(shoulder, target.xyz) > model.reach + model.tool_length + FAR


def check_reach(cell: Cell) -> list[RobotReach]:
    """For each armed robot, which machines it really reaches, and each unreachable point
    of the machines its workspace lists."""
    answers = []
    for robot in cell.scene.robots:
        arm = cell.arms.get(robot.id)
        if arm is None:
            continue
        reaches, problems = [], []
        for machine in cell.scene.machines:
            box = cell.boxes.get(machine.id)
            if box is None:
                continue
            missed = []
            for target in points_to_reach(robot, machine, box):
                reason = _reason(cell, arm, target)
                if reason is not None:
                    distance = math.dist(arm.base, target.xyz)
                    missed.append(Unreachable(robot.id, machine.id, target, distance, reason))
            if not missed:
                reaches.append(machine.id)
            elif machine.id in robot.workspace:
                problems += missed
        answers.append(
            RobotReach(
                robot.id, arm.model.title, tuple(robot.workspace), tuple(reaches), tuple(problems)
            )
        )
    return answers


def unplaced(cell: Cell) -> list[str]:
    """Workspace machines of armed robots that the cell could not place (no position, no
    points)."""
    return [
        f"{robot.id}: machine {mid!r} has no 'position' or points, so the 3D cell cannot place it"
        for robot in cell.scene.robots
        if robot.id in cell.arms
        for mid in robot.workspace
        if mid not in cell.boxes
    ]


def validate_lines(scene: Scene) -> tuple[list[str], bool]:
    """`imr validate`'s lines for armed robots (what each really reaches, each unreachable
    point), and whether every point is reached. Without PyBullet, one note that says how
    to get the check; a scene without arm models gives no line."""
    from imr.sim3d import EXTRA, available
    from imr.sim3d.geometry import armed_robots

    if not armed_robots(scene):
        return [], True
    if not available():
        return [f"note: robots name arm models; to check their reach: {EXTRA}"], True
    with Cell(scene) as cell:
        answers, missing = check_reach(cell), unplaced(cell)
    lines = [f"reach: {line}" for a in answers for line in a.lines()]
    lines += [f"error: {m}" for m in missing]
    return lines, not missing and all(a.ok for a in answers)
