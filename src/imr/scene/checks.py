"""Referential checks of a scene: ids unique, references resolve, placements consistent."""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence

from imr.errors import Problem
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType


def _duplicates(section: str, ids: Sequence[str]) -> Iterable[Problem]:
    seen: set[str] = set()
    for i, ident in enumerate(ids):
        if ident in seen:
            yield Problem(f"{section}[{i}].id", f"duplicate id {ident!r}")
        seen.add(ident)


def _clashing_ids(scene: Scene) -> Iterable[Problem]:
    """Ids must be unique across sections too, so a plan's names are never ambiguous."""
    owner: dict[str, str] = {}  # id -> "section[index]" where it first appears
    sections: tuple[tuple[str, list[str]], ...] = (
        ("robots", [r.id for r in scene.robots]),
        ("machines", [m.id for m in scene.machines]),
        ("workpieces", [w.id for w in scene.workpieces]),
    )
    for section, ids in sections:
        for i, ident in enumerate(ids):
            first = owner.setdefault(ident, f"{section}[{i}]")
            if not first.startswith(f"{section}["):
                yield Problem(f"{section}[{i}].id", f"id {ident!r} is already used by {first}")


def _robot_references(scene: Scene) -> Iterable[Problem]:
    machines = scene.machines_by_id
    for i, robot in enumerate(scene.robots):
        for j, mid in enumerate(robot.workspace):
            if mid not in machines:
                yield Problem(f"robots[{i}].workspace[{j}]", f"unknown machine {mid!r}")
        for mid, count in Counter(robot.workspace).items():
            if count > 1:
                yield Problem(f"robots[{i}].workspace", f"machine {mid!r} listed {count} times")
        for dev, count in Counter(robot.devices).items():
            if count > 1:
                yield Problem(f"robots[{i}].devices", f"device {dev.value!r} listed {count} times")
        if robot.arm is not None and robot.position is None:
            yield Problem(
                f"robots[{i}].arm", "an arm stands at the robot's position: give 'position'"
            )


def _placements(scene: Scene) -> Iterable[Problem]:
    workpieces = scene.workpieces_by_id
    placed: dict[str, list[str]] = defaultdict(list)
    for i, machine in enumerate(scene.machines):
        for j, wid in enumerate(machine.workpieces):
            if wid not in workpieces:
                yield Problem(f"machines[{i}].workpieces[{j}]", f"unknown workpiece {wid!r}")
            if machine.id not in placed[wid]:
                placed[wid].append(machine.id)
        for wid, count in Counter(machine.workpieces).items():
            if count > 1:
                yield Problem(
                    f"machines[{i}].workpieces", f"workpiece {wid!r} listed {count} times"
                )
    machines = scene.machines_by_id
    for i, wp in enumerate(scene.workpieces):
        on = placed.get(wp.id, [])
        if len(on) > 1:
            where = ", ".join(repr(m) for m in on)
            yield Problem(f"workpieces[{i}]", f"{wp.id!r} is placed on several machines: {where}")
        if wp.location is not None and wp.location not in machines:
            yield Problem(f"workpieces[{i}].location", f"unknown machine {wp.location!r}")
        elif wp.location is not None and on and wp.location not in on:
            yield Problem(
                f"workpieces[{i}].location",
                f"says {wp.location!r} but machine {on[0]!r} lists {wp.id!r}",
            )
        elif wp.location is None and not on:
            yield Problem(
                f"workpieces[{i}]",
                f"{wp.id!r} is on no machine (list it in a machine's workpieces or set location)",
            )


def _capacities(scene: Scene) -> Iterable[Problem]:
    load = Counter(scene.initial_location.values())
    for i, machine in enumerate(scene.machines):
        if machine.capacity is not None and load[machine.id] > machine.capacity:
            yield Problem(
                f"machines[{i}].workpieces",
                f"{load[machine.id]} workpieces at the start exceed capacity {machine.capacity}",
            )


def _assembly_references(scene: Scene) -> Iterable[Problem]:
    workpieces = scene.workpieces_by_id
    for i, wp in enumerate(scene.workpieces):
        if wp.assemble_onto is None:
            continue
        if wp.assemble_onto == wp.id:
            yield Problem(f"workpieces[{i}].assemble_onto", "a workpiece cannot go onto itself")
        elif wp.assemble_onto not in workpieces:
            yield Problem(
                f"workpieces[{i}].assemble_onto", f"unknown workpiece {wp.assemble_onto!r}"
            )


def _taught_paths(scene: Scene) -> Iterable[Problem]:
    for i, machine in enumerate(scene.machines):
        for j, op in enumerate(machine.taught_paths):
            where = f"machines[{i}].taught_paths[{j}]"
            if op is OperationType.TRANSPORT:
                yield Problem(where, "transport has no taught path; use taught_pick for picking")
            elif not machine.hosts(op):
                yield Problem(
                    where, f"{machine.id!r} does not host {op.value}; add it to operations"
                )


def _timing(scene: Scene) -> Iterable[Problem]:
    """Times need what they are computed from: a moving robot needs the positions of the
    machines it serves, and a process time belongs to a process the machine hosts."""
    for i, r in enumerate(scene.robots):
        if r.speed is None:
            continue
        for machine in r.workspace:
            m = scene.machines_by_id.get(machine)
            if m is not None and m.position is None:
                yield Problem(
                    f"robots[{i}].speed",
                    f"transport times need positions: machine {machine!r} has no 'position'",
                )
    for i, m in enumerate(scene.machines):
        tables = [("process_times", m.process_times)]
        tables += [(f"process_times_by_type.{t}", v) for t, v in m.process_times_by_type.items()]
        for where, times in tables:
            for op, seconds in times.items():
                if not m.hosts(op):
                    yield Problem(f"machines[{i}].{where}.{op.value}",
                                  f"{m.id!r} does not host {op.value}")  # fmt: skip
                elif seconds <= 0:
                    yield Problem(f"machines[{i}].{where}.{op.value}", "a time must be > 0")


def _zones(scene: Scene) -> Iterable[Problem]:
    yield from _duplicates("zones", [z.id for z in scene.zones])
    for i, z in enumerate(scene.zones):
        for j, machine in enumerate(z.machines):
            if machine not in scene.machines_by_id:
                yield Problem(f"zones[{i}].machines[{j}]", f"unknown machine {machine!r}")


def check_scene(scene: Scene) -> list[Problem]:
    """Every referential problem of `scene`, in document order within each check."""
    problems: list[Problem] = []
    problems += _duplicates("robots", [r.id for r in scene.robots])
    problems += _duplicates("machines", [m.id for m in scene.machines])
    problems += _duplicates("workpieces", [w.id for w in scene.workpieces])
    problems += _clashing_ids(scene)
    problems += _robot_references(scene)
    problems += _placements(scene)
    problems += _capacities(scene)
    problems += _assembly_references(scene)
    problems += _taught_paths(scene)
    problems += _timing(scene)
    problems += _zones(scene)
    return problems
