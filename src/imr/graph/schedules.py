"""A schedule: when each operation runs and on which robot, plus the per-robot timeline
of the paper's execution panel ("O1, O4, Wait O3, O7, Finish")."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any


@dataclass(frozen=True)
class Slot:
    """Operation `op` runs in steps [start, end) on `robot` (None when no robot is involved)."""

    op: str
    start: int
    end: int
    robot: str | None


@dataclass(frozen=True)
class Schedule:
    slots: tuple[Slot, ...]

    @classmethod
    def of(cls, slots: Mapping[str, Slot] | list[Slot]) -> Schedule:
        values = list(slots.values()) if isinstance(slots, Mapping) else list(slots)
        return cls(tuple(sorted(values, key=lambda s: (s.start, s.robot or "", s.op))))

    @cached_property
    def by_op(self) -> dict[str, Slot]:
        return {s.op: s for s in self.slots}

    @property
    def makespan(self) -> int:
        return max((s.end for s in self.slots), default=0)

    @property
    def allocation(self) -> dict[str, str]:
        return {s.op: s.robot for s in self.slots if s.robot is not None}

    def to_json(self) -> list[dict[str, Any]]:
        return [
            {"operation": s.op, "start": s.start, "end": s.end, "robot": s.robot}
            for s in self.slots
        ]


WAIT = "wait"
FINISH = "finish"


@dataclass(frozen=True)
class Cell:
    """What a robot does in one step: runs `op`, waits (for `op`, when known), or is done."""

    kind: str  # "run", WAIT or FINISH
    op: str | None = None

    def label(self) -> str:
        if self.kind == "run":
            return str(self.op)
        if self.kind == WAIT:
            return f"Wait {self.op}" if self.op else "Wait"
        return "Finish"


def robot_timeline(
    schedule: Schedule, waits_for: Mapping[str, str | None]
) -> dict[str, list[Cell]]:
    """One cell per step and robot, as in the paper's execution panel.

    `waits_for` names, for each operation, the operation whose end let it start (from the
    schedule graph F); an idle robot shows "Wait X" for its next operation's X.
    """
    horizon = schedule.makespan
    rows: dict[str, list[Cell]] = {}
    robots = sorted({s.robot for s in schedule.slots if s.robot is not None})
    for robot in robots:
        mine = sorted((s for s in schedule.slots if s.robot == robot), key=lambda s: s.start)
        row: list[Cell] = []
        for t in range(horizon):
            running = next((s for s in mine if s.start <= t < s.end), None)
            upcoming = next((s for s in mine if s.start > t), None)
            if running is not None:
                row.append(Cell("run", running.op))
            elif upcoming is not None:
                row.append(Cell(WAIT, waits_for.get(upcoming.op)))
            else:
                row.append(Cell(FINISH))
        rows[robot] = row
    return rows
