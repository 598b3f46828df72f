"""Reach: inverse kinematics for every point a robot must visit on each machine.

For each armed robot, every machine of the cell is tried, so the answer says both whether
the workspace list holds (each listed machine's points reachable) and which machines the
arm could reach that the list leaves out: a workspace can be checked against geometry or
derived from it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

from imr.scene.models import Scene
from imr.sim3d.cell import Arm, Cell
from imr.sim3d.geometry import Target, Vec, points_to_reach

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
            "line": self.line(),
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
    fix: str = ""  # the smallest base move, checked with IK, that reaches the workspace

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
        lines += [f"  {self.fix}"] if self.fix else []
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
            "fix": self.fix,
        }


def _beyond(arm: Arm, target: Target) -> str | None:
    """The reason a point is beyond the data sheet's reach; None when it is within reach
    (or the reach is not known). What to move is worked out per machine (`find_fix`)."""
    model = arm.model
    if model.reach is None:
        return None
    limit = model.reach + model.tool_length
    distance = _from_shoulder(arm, target)
    if distance <= limit:
        return None
    digits = 2 if round(distance, 2) > round(limit, 2) else 3  # never "0.90 beyond 0.90"
    with_tool = f" (with the tool, {limit:.{digits}f} m)" if model.tool_length else ""
    return (
        f"{distance:.{digits}f} m from its shoulder, beyond the {model.title}'s reach of "
        f"{model.reach:.2f} m{with_tool}"
    )


def _reason(cell: Cell, arm: Arm, target: Target) -> str | None:
    """Why the arm cannot reach `target`; None when it can."""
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
        f"no pose with the tool down comes closer than {found.error * 100:.1f} cm; the point "
        f"is {where}"
    )


def _far_beyond(arm: Arm, target: Target, base: Vec | None = None) -> bool:
    """The target is further from the shoulder (of an arm standing at `base`, else where
    it stands) than the data sheet's reach, the tool and `FAR`."""
    model = arm.model
    if model.reach is None:
        return False
    return _from_shoulder(arm, target, base) > model.reach + model.tool_length + FAR


def _from_shoulder(arm: Arm, target: Target, base: Vec | None = None) -> float:
    """Metres from the arm's shoulder (standing at `base`, else where it stands)."""
    x, y, z = base or arm.base
    return math.dist((x, y, z + arm.model.shoulder), target.xyz)


STEP = 0.025  # metres between the base positions tried
TRIES = 16  # so up to 40 cm each way
DIRECTIONS = 16  # around the base, besides towards each machine and their middle
SEARCH_SECONDS = 4.0  # per robot: past it, the search says it found nothing nearby


MAX_CHECKS = 5


def _reaches_there(scene: Scene, robot_id: str, base: Vec, targets: list[Target]) -> bool:
    """Whether the robot, standing at `base` in a cell of its own, reaches every target."""
    data = scene.model_dump(mode="json")
    for robot in data["robots"]:
        if robot["id"] == robot_id:
            robot["position"] = [base[0], base[1]]
            robot["arm"]["height"] = base[2]
    with Cell(type(scene).model_validate(data)) as there:
        arm = there.arms[robot_id]
        return all(there.solve(arm, t).reached for t in targets)


def _moves(cell: Cell, arm: Arm, machines: list[str]) -> list[tuple[float, Vec, str]]:
    """Base positions to try, nearest first, in steps of 2.5 cm: towards each machine of the
    workspace and towards their middle, in 16 directions around, up and down."""
    x, y, z = arm.base
    ways: dict[str, tuple[float, float]] = {}
    centres = [cell.boxes[m].centre for m in machines]
    middle = (sum(c[0] for c in centres) / len(centres), sum(c[1] for c in centres) / len(centres))
    for name, (cx, cy) in [*zip(machines, centres, strict=True), ("the middle of them", middle)]:
        length = math.hypot(cx - x, cy - y)
        if length > 0:
            ways[f"towards {name}"] = ((cx - x) / length, (cy - y) / length)
    for k in range(DIRECTIONS):
        angle = 2 * math.pi * k / DIRECTIONS
        ways[f"along x {math.cos(angle):+.2f}, y {math.sin(angle):+.2f}"] = (
            math.cos(angle),
            math.sin(angle),
        )
    moves = []
    for k in range(1, TRIES + 1):
        d = k * STEP
        far = f"{round(d * 100, 1):g} cm"
        for way, (ux, uy) in ways.items():
            nx, ny = x + ux * d, y + uy * d
            moves.append((d, (nx, ny, z), f"put the base at ({nx:.3f}, {ny:.3f}), {far} {way}"))
        moves.append((d, (x, y, z + d), f"raise the base to {z + d:.3f} m (by {far})"))
        if z - d >= 0:
            moves.append((d, (x, y, z - d), f"lower the base to {z - d:.3f} m (by {far})"))
    return moves


def find_fix(cell: Cell, arm: Arm, machines: list[str], missed: list[Target]) -> str:
    """The smallest move of the base from which IK reaches every point of every machine
    in `machines` (the missed ones are tried first), or why there is none within 40 cm."""
    robot = cell.scene.robots_by_id[arm.robot]
    everything = list(missed) + [
        t
        for m in machines
        for t in points_to_reach(robot, cell.scene.machines_by_id[m], cell.boxes[m])
        if t not in missed
    ]
    names = ", ".join(machines)
    checks, started = 0, time.perf_counter()
    for _, base, advice in _moves(cell, arm, machines):
        if any(_far_beyond(arm, t, base) for t in everything):
            continue  # hopeless from there: no IK needed to tell
        if time.perf_counter() - started > SEARCH_SECONDS:
            return (
                f"no base found nearby, in {SEARCH_SECONDS:g} s of trying, reaches every "
                f"point of {names}: change the workspace or move machines"
            )
        with cell.standing_at(arm, base):
            if not all(cell.solve(arm, t, rounds=4, restarts=0).reached for t in everything):
                continue
        checks += 1  # IK depends on where it starts: check in a cell built as validate does
        if _reaches_there(cell.scene, arm.robot, base, everything):
            return f"to reach every point of {names}: {advice} (checked with IK)"
        if checks == MAX_CHECKS:
            break
    return (
        f"no base within {round(TRIES * STEP * 100):g} cm of this one, nor higher or "
        f"lower, reaches every point of {names}: change the workspace or move machines"
    )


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

        placed = [m for m in robot.workspace if m in cell.boxes]
        fix = find_fix(cell, arm, placed, [p.point for p in problems]) if problems else ""
        answers.append(
            RobotReach(
                robot.id,
                arm.model.title,
                tuple(robot.workspace),
                tuple(reaches),
                tuple(problems),
                fix,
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
