"""Durations in seconds from the scene: process times of machines, and transport times
from the layout and the robots' speeds.

A scene without times (no `process_times`, no robot `speed`) keeps the paper's unit
steps: every operation lasts its plan's duration (1 by default), and nothing here runs. A
timed scene gives every operation a duration in whole seconds (rounded up, at least 1),
unless the plan gives one itself:

- a process: the machine's time for that process (for the workpiece's type if it has
  one, else for any type), else 1 s;
- a transport by robot r from m1 to m2: r's handling time to pick, the straight-line
  distance between the two machines' positions over r's speed, and r's handling time to
  place. A robot without a speed takes only its handling times (at least 1 s). Each
  capable robot gets its own duration, so a solver that chooses robots sees that a
  faster one finishes sooner.
"""

from __future__ import annotations

import math

from imr.errors import Problem, SceneError
from imr.plan.models import Operation
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType

#: The longest an operation may last (seconds or steps): sums of a thousand of them still
#: fit the solvers' 64-bit integers with room to spare.
MAX_DURATION = 10**9


def seconds(value: float) -> int:
    """Whole seconds, rounded up, at least 1 (solvers work in integers)."""
    if not value <= MAX_DURATION:  # also NaN
        raise SceneError(
            "scene",
            [Problem("", f"an operation would last {value:.3g} s, more than {MAX_DURATION} s: "
                         "check the machines' positions, the robots' speeds and the process "
                         "times")],
        )  # fmt: skip
    return max(1, math.ceil(value - 1e-9))


def process_seconds(scene: Scene, op: Operation) -> int:
    machine = scene.machines_by_id[op.machine_1]
    kind = scene.workpieces_by_id[op.workpiece].type
    by_type = machine.process_times_by_type.get(kind, {})
    value = by_type.get(op.type, machine.process_times.get(op.type))
    return 1 if value is None else seconds(value)


def transport_seconds(scene: Scene, robot: str, op: Operation) -> int:
    r = scene.robots_by_id[robot]
    travel = 0.0
    if r.speed is not None and op.machine_2 is not None:
        a = scene.machines_by_id[op.machine_1].position
        b = scene.machines_by_id[op.machine_2].position
        if a is not None and b is not None:
            travel = math.dist(a, b) / r.speed
    return seconds(2 * r.handling_time + travel)


def durations(
    scene: Scene, op: Operation, candidates: tuple[str, ...]
) -> tuple[int, tuple[tuple[str, int], ...]]:
    """(shortest duration, each candidate's own where they differ) of `op` in seconds."""
    if op.type is not OperationType.TRANSPORT:
        return process_seconds(scene, op), ()
    own = tuple((r, transport_seconds(scene, r, op)) for r in candidates)
    if not own:
        return seconds(0), ()
    shortest = min(d for _, d in own)
    if all(d == shortest for _, d in own):
        return shortest, ()
    return shortest, own
