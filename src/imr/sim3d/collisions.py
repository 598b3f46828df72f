"""Contacts along the schedule: arms set to where they are at each sampled time, then every
pair of arms, and every arm with every machine it is not working on, measured against a
margin. Contacts of the same two things during the same two operations are one contact:
when it begins, and when and where the two come closest.

A contact between two working arms comes with the zone that would keep them apart: the
machines both operations work on, or else the machine of each nearest the contact. A zone
is entered by one robot at a time, so the solver can no longer overlap the two operations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from itertools import combinations
from typing import Any

from imr.sim3d.cell import Cell
from imr.sim3d.motion import Motion, Timeline

MARGIN = 0.02  # metres: closer than this is a contact
BASE_RADIUS = 0.5  # metres: room for the base, the shoulder and the links' own thickness


@dataclass(frozen=True)
class Contact:
    """Two things closer than the margin: two arms, or an arm and a machine."""

    time: float  # when they first come closer than the margin
    robot: str
    operation: str | None  # None: the robot rests at home
    other: str  # a robot's or a machine's id
    other_operation: str | None
    machine: bool  # `other` is a machine
    distance: float  # metres, negative when the shapes overlap
    near: tuple[float, float, float]
    zone: tuple[str, ...] = ()  # machines of a zone that would keep the two apart
    what: str = ""
    other_what: str = ""
    closest: float | None = None  # when they come closest (`distance`, at `near`)

    @property
    def kind(self) -> str:
        """ "collision" when the shapes overlap, "too close" when only the margin is broken."""
        return "collision" if self.distance < 0 else "too close"

    @property
    def worst(self) -> float:
        return self.time if self.closest is None else self.closest

    def line(self, seconds: bool) -> str:
        def at_time(t: float) -> str:
            return f"t = {t:.1f} s" if seconds else f"step {t:.2f}"

        when = at_time(self.time)
        if self.worst != self.time:
            when += f" (closest at {at_time(self.worst)})"
        gap = (
            f"overlap by {-self.distance * 100:.1f} cm"
            if self.distance < 0
            else f"come within {self.distance * 100:.1f} cm"
        )
        x, y, z = self.near
        at = f"at ({x:.2f}, {y:.2f}, {z:.2f})"
        mine = self.what or "resting at home"
        if self.machine:
            return (
                f"{self.kind} at {when}: {self.robot} ({mine}) and machine {self.other} {gap} "
                f"{at}; move the robot or the machine apart, or make the machine lower"
            )
        theirs = self.other_what or "resting at home"
        text = (
            f"{self.kind} at {when}: {self.robot} ({mine}) and {self.other} ({theirs}) {gap} {at}"
        )
        if self.zone:
            return f"{text}; a zone of {' + '.join(self.zone)} would keep them apart"
        idle = self.robot if self.operation is None else self.other
        return (
            f"{text}; {idle} is in the way at its home pose: move its base away from that "
            "point, or turn its yaw so that its home pose leans away from it"
        )

    def suggested_zone(self) -> dict[str, Any] | None:
        if not self.zone:
            return None
        return {"id": "zone " + " + ".join(self.zone), "machines": list(self.zone)}

    def to_json(self) -> dict[str, Any]:
        return {
            "time": round(self.time, 3),
            "closest_time": round(self.worst, 3),
            "robot": self.robot,
            "operation": self.operation,
            "other": self.other,
            "other_operation": self.other_operation,
            "other_is_machine": self.machine,
            "distance_m": round(self.distance, 4),
            "near": [round(c, 3) for c in self.near],
            "suggested_zone": self.suggested_zone(),
        }


def _zone(
    cell: Cell, a: Motion | None, b: Motion | None, near: tuple[float, ...]
) -> tuple[str, ...]:
    if a is None or b is None:
        return ()
    shared = [m for m in a.window.machines if m in b.window.machines]
    if shared:
        return tuple(sorted(set(shared)))

    def nearest(motion: Motion) -> str:
        return min(motion.window.machines, key=lambda m: math.dist(cell.boxes[m].centre, near[:2]))

    return tuple(sorted({nearest(a), nearest(b)}))


def _within(cell: Cell, robot: str, margin: float) -> float:
    """How far from its base any part of the arm can be (infinite for an arm of unknown
    reach): what is further away can never touch it."""
    arm = cell.arms[robot]
    if arm.model.reach is None:
        return math.inf
    return arm.model.reach + arm.model.tool_length + BASE_RADIUS + margin


def _box_distance(cell: Cell, machine: str, point: tuple[float, float, float]) -> float:
    box = cell.boxes[machine]
    dx = max(abs(point[0] - box.centre[0]) - box.size[0] / 2, 0.0)
    dy = max(abs(point[1] - box.centre[1]) - box.size[1] / 2, 0.0)
    dz = max(point[2] - box.top, 0.0)
    return math.hypot(dx, dy, dz)


def find_contacts(
    cell: Cell, timeline: Timeline, times: list[float], margin: float = MARGIN
) -> list[Contact]:
    """Every contact at the sampled times, one per two things and two operations.

    Pairs that can never meet (further apart than their arms reach) are not measured, and a
    pair is measured again only when one of its arms moves: two arms resting at home are
    measured once."""
    found: dict[tuple[str, str | None, str, str | None], Contact] = {}
    robots = list(cell.arms)
    pairs = [
        (a, b)
        for a, b in combinations(robots, 2)
        if math.dist(cell.arms[a].base, cell.arms[b].base)
        <= _within(cell, a, margin) + _within(cell, b, margin)
    ]
    near_machines = {
        r: [(m, body) for m, body in cell.machine_bodies.items()
            if _box_distance(cell, m, cell.arms[r].base) <= _within(cell, r, margin)]
        for r in robots
    }  # fmt: skip
    for n, t in enumerate(times):
        timeline.move_to(t)
        doing = {r: timeline.doing(r, t) for r in robots}
        moving = {r for r in robots if doing[r] is not None or n == 0}
        for a, b in pairs:
            if a not in moving and b not in moving:
                continue
            hit = cell.closest(cell.arms[a].body, cell.arms[b].body, margin)
            if hit is not None:
                _keep(found, cell, t, a, doing[a], b, doing[b], False, hit)
        for r in moving:
            current = doing[r]
            working = current.window.machines if current is not None else ()
            for machine, body in near_machines[r]:
                if machine in working:
                    continue  # the arm is meant to touch the machine it works on
                hit = cell.closest(cell.arms[r].body, body, margin)
                if hit is not None:
                    _keep(found, cell, t, r, doing[r], machine, None, True, hit)
    return sorted(found.values(), key=lambda c: (c.time, c.robot, c.other))


def _keep(
    found: dict[Any, Contact],
    cell: Cell,
    t: float,
    robot: str,
    mine: Motion | None,
    other: str,
    theirs: Motion | None,
    machine: bool,
    hit: tuple[float, Any],
) -> None:
    distance, near = hit
    key = (robot, mine.window.op if mine else None, other, theirs.window.op if theirs else None)
    if key in found:
        if distance < found[key].distance:  # closer: keep when and where
            found[key] = replace(found[key], distance=distance, near=tuple(near), closest=t)
        return
    found[key] = Contact(
        t,
        robot,
        key[1],
        other,
        key[3],
        machine,
        distance,
        tuple(near),
        _zone(cell, mine, theirs, near) if not machine else (),
        mine.window.label() if mine else "",
        theirs.window.label() if theirs else "",
    )
