"""Each operation of the schedule as a joint-space motion over its time window.

A transport goes home -> above the pick point -> the pick point -> above it -> above the
place point -> the place point -> above it -> home; a process goes home -> above the work
point -> the work point, stays there for 40 % of the window, and back. Joint values are
IK solutions (from the home pose) at those points, linearly interpolated in between, the
way a robot's point-to-point moves go. Outside its operations an arm rests at home.

Times are the schedule's: seconds in a timed cell, unit steps otherwise (each step one
unit, sampled as finely as seconds are).
"""

from __future__ import annotations

import bisect
import math
from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from imr.errors import UserError
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType
from imr.sim3d.cell import Cell
from imr.sim3d.geometry import Target, work_point

TRANSPORT_PROFILE = tuple(i / 7 for i in range(8))
PROCESS_PROFILE = (0.0, 0.15, 0.3, 0.7, 0.85, 1.0)
MAX_STEP = 0.03  # radians the joints turn in all between two sampled instants


@dataclass(frozen=True)
class Window:
    """One operation of the schedule: what it does, on which robot, from start to end."""

    op: str
    type: str
    workpiece: str
    machine_1: str
    machine_2: str | None
    robot: str | None
    start: float
    end: float

    @property
    def machines(self) -> tuple[str, ...]:
        return (self.machine_1,) if self.machine_2 is None else (self.machine_1, self.machine_2)

    def label(self) -> str:
        if self.machine_2 is not None:
            return f"{self.op} {self.type} {self.workpiece} {self.machine_1} -> {self.machine_2}"
        return f"{self.op} {self.type} {self.workpiece} on {self.machine_1}"


def _window(i: int, row: Any) -> Window:
    where = f"schedule.json: schedule[{i}]"
    if not isinstance(row, Mapping) or not isinstance(row.get("operation"), str):
        raise UserError(f"{where}: a row needs an 'operation' id")
    try:
        start, end = float(row["start"]), float(row["end"])
    except (KeyError, TypeError, ValueError):
        raise UserError(f"{where}: 'start' and 'end' must be numbers") from None
    if not (math.isfinite(start) and math.isfinite(end)) or end < start:
        raise UserError(f"{where}: 'start' and 'end' must be finite, end not before start")
    machine_2 = row.get("machine_2")
    return Window(
        row["operation"],
        str(row.get("type") or ""),
        str(row.get("workpiece") or ""),
        str(row.get("machine_1") or ""),
        None if machine_2 is None else str(machine_2),
        None if row.get("robot") is None else str(row["robot"]),
        start,
        end,
    )


def windows(rows: Iterable[Any]) -> list[Window]:
    """schedule.json's rows as windows, in start order; a malformed row is a user error
    that names it."""
    out = [_window(i, r) for i, r in enumerate(rows)]
    return sorted(out, key=lambda w: (w.start, w.op))


def places(scene: Scene, schedule: list[Window]) -> dict[tuple[str, str], int]:
    """(operation, machine) -> the place (0-based) the operation's part has on that machine.

    A part holds a place from the start of the transport that brings it (or from the start,
    if it starts there) to the end of the transport that takes it away; each stay takes the
    lowest place free when it begins, as the schedule's capacity allows.
    """
    stays: list[tuple[float, float, str, str, list[str]]] = []  # begin, end, part, machine, ops
    at: dict[str, tuple[float, str, list[str]]] = {
        w: (0.0, m, []) for w, m in scene.initial_location.items()
    }
    horizon = max((w.end for w in schedule), default=0.0)
    for w in schedule:
        begin, machine, ops = at.get(w.workpiece, (0.0, w.machine_1, []))
        if w.machine_2 is None:
            ops.append(w.op)
            at[w.workpiece] = (begin, machine, ops)
            continue
        stays.append((begin, w.end, w.workpiece, machine, [*ops, w.op]))
        at[w.workpiece] = (w.start, w.machine_2, [w.op])
    for part, (begin, machine, ops) in at.items():
        stays.append((begin, horizon, part, machine, ops))
    free_at: dict[str, list[float]] = defaultdict(list)  # machine -> when each place frees
    answer: dict[tuple[str, str], int] = {}
    for begin, end, _part, machine, ops in sorted(stays, key=lambda s: (s[0], s[2])):
        slots = free_at[machine]
        count = _capacity(scene, machine)
        place = next((i for i, t in enumerate(slots) if t <= begin), len(slots))
        if place == len(slots) and len(slots) >= count:  # over capacity: the first to free
            place = min(range(len(slots)), key=lambda k: slots[k])
        if place == len(slots):
            slots.append(end)
        slots[place] = max(slots[place], end)
        for op in ops:
            answer[(op, machine)] = place
    return answer


def _capacity(scene: Scene, machine: str) -> int:
    found = scene.machines_by_id.get(machine)
    capacity = found.capacity if found is not None else None
    return capacity if capacity else 1_000_000


@dataclass(frozen=True)
class Motion:
    """One operation's keyframes: (time, joint values), the visited points."""

    window: Window
    times: tuple[float, ...]
    poses: tuple[tuple[float, ...], ...]
    targets: tuple[Target, ...]


def _targets(cell: Cell, w: Window, place_of: Mapping[tuple[str, str], int]) -> list[Target]:
    def point(machine_id: str, kind: OperationType | None) -> Target:
        machine = cell.scene.machines_by_id[machine_id]
        return work_point(
            machine, cell.boxes[machine_id], kind, place_of.get((w.op, machine_id), 0)
        )

    if w.machine_2 is not None:
        pick, put = point(w.machine_1, None), point(w.machine_2, None)
        return [pick.above(), pick, pick.above(), put.above(), put, put.above()]
    try:
        kind: OperationType | None = OperationType(w.type)
    except ValueError:
        kind = None
    work = point(w.machine_1, kind)
    return [work.above(), work, work, work.above()]


def plan_motions(cell: Cell, schedule: list[Window]) -> dict[str, list[Motion]]:
    """Robot -> its operations' motions in time order (armed robots only)."""
    place_of = places(cell.scene, schedule)
    motions: dict[str, list[Motion]] = defaultdict(list)
    for w in schedule:
        arm = cell.arms.get(w.robot or "")
        if arm is None or any(m not in cell.boxes for m in w.machines):
            continue
        targets = _targets(cell, w, place_of)
        profile = TRANSPORT_PROFILE if w.machine_2 is not None else PROCESS_PROFILE
        poses = [tuple(arm.home), *(cell.solve(arm, t).q for t in targets), tuple(arm.home)]
        times = tuple(w.start + f * (w.end - w.start) for f in profile)
        motions[arm.robot].append(Motion(w, times, tuple(poses), tuple(targets)))
    return dict(motions)


class Timeline:
    """Where every arm is at any time: its motion's interpolated pose, or home."""

    def __init__(self, cell: Cell, motions: Mapping[str, list[Motion]]) -> None:
        self.cell = cell
        self.motions = {
            robot: sorted(ms, key=lambda m: m.times[0]) for robot, ms in motions.items()
        }
        self._starts = {r: [m.times[0] for m in ms] for r, ms in self.motions.items()}

    def doing(self, robot: str, t: float) -> Motion | None:
        """The motion robot runs at time t (None: it rests at home)."""
        starts = self._starts.get(robot, [])
        i = bisect.bisect_right(starts, t) - 1
        if i >= 0:
            m = self.motions[robot][i]
            if m.times[0] <= t <= m.times[-1]:
                return m
        return None

    def pose(self, robot: str, t: float) -> tuple[float, ...]:
        m = self.doing(robot, t)
        if m is None or m.times[-1] <= m.times[0]:  # resting, or a window of no length
            return tuple(self.cell.arms[robot].home)
        k = max(0, min(bisect.bisect_right(m.times, t) - 1, len(m.times) - 2))
        t0, t1 = m.times[k], m.times[k + 1]
        u = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
        return tuple(a + u * (b - a) for a, b in zip(m.poses[k], m.poses[k + 1], strict=True))

    def move_to(self, t: float) -> None:
        """Set every arm's joints to where it is at time t."""
        for robot, arm in self.cell.arms.items():
            self.cell.set(arm, self.pose(robot, t))

    def sample_times(self, step: float = MAX_STEP) -> list[float]:
        """Times to check: every keyframe, and between two keyframes enough instants that
        the arm's joints turn at most `step` radians in all from one to the next (so no
        point of an arm a metre long moves more than `step` metres between two samples).
        Where an arm holds still, only the keyframes."""
        times = {0.0}
        for ms in self.motions.values():
            for m in ms:
                times.update(m.times)
                for k in range(len(m.times) - 1):
                    t0, t1 = m.times[k], m.times[k + 1]
                    turn = sum(abs(b - a) for a, b in zip(m.poses[k], m.poses[k + 1], strict=True))
                    count = math.ceil(turn / step)
                    times.update(t0 + (t1 - t0) * i / count for i in range(1, count))
        return sorted(times)
