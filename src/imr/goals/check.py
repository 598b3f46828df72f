"""A goal spec against its scene, before any routing: every id exists, every machine can
host what is asked of it, and the goals of one workpiece agree with each other and with
the scene. Each problem is located (`goals[1].processes[0].machine`) and says what would
be right, so that a person or a model can correct it from the message alone."""

from __future__ import annotations

from collections.abc import Iterator

from imr.errors import Problem
from imr.goals.models import GoalSpec, WorkpieceGoal
from imr.goals.text import listing, names
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType

T = OperationType.TRANSPORT


def goal_problems(scene: Scene, spec: GoalSpec) -> list[Problem]:
    """Everything wrong with `spec` in `scene` that shows without routing."""
    problems: list[Problem] = []
    first: dict[str, int] = {}
    for i, goal in enumerate(spec.goals):
        at = f"goals[{i}]"
        if goal.workpiece not in scene.workpieces_by_id:
            have = listing(list(scene.workpieces_by_id))
            problems.append(
                Problem(
                    f"{at}.workpiece", f"unknown workpiece {goal.workpiece!r}; the scene has {have}"
                )
            )
            continue
        if goal.workpiece in first:
            problems.append(
                Problem(
                    f"{at}.workpiece",
                    f"{goal.workpiece} already has goals at goals[{first[goal.workpiece]}]; give "
                    "each workpiece one entry",
                )
            )
            continue
        first[goal.workpiece] = i
        problems += list(_one(scene, goal, at))
    return problems


def _one(scene: Scene, goal: WorkpieceGoal, at: str) -> Iterator[Problem]:
    machines = scene.machines_by_id
    wp = scene.workpieces_by_id[goal.workpiece]
    here = scene.initial_location.get(wp.id, "?")
    for j, process in enumerate(goal.processes):
        hosts = [m.id for m in scene.machines if m.hosts(process.type)]
        where = f"{at}.processes[{j}]"
        if not hosts:
            yield Problem(f"{where}.type", f"no machine of the scene hosts {process.type.value}")
        elif process.machine is not None and process.machine not in machines:
            yield Problem(
                f"{where}.machine",
                f"unknown machine {process.machine!r}; machines that host "
                f"{process.type.value}: {names(hosts)}",
            )
        elif process.machine is not None and process.machine not in hosts:
            yield Problem(
                f"{where}.machine",
                f"{process.machine!r} does not host {process.type.value}; machines that do: "
                f"{names(hosts)}",
            )
        elif goal.stays and here not in hosts:
            yield Problem(
                where,
                f"{wp.id} must stay on {here!r}, which does not host {process.type.value}; "
                "drop 'stays' or the process",
            )
        yield from _join(scene, goal, process.type, where)
    if goal.destination is not None:
        if goal.destination not in machines:
            yield Problem(
                f"{at}.destination",
                f"unknown machine {goal.destination!r}; the scene has {listing(list(machines))}",
            )
        elif not machines[goal.destination].hosts(T):
            takers = [m.id for m in scene.machines if m.hosts(T)]
            yield Problem(
                f"{at}.destination",
                f"{goal.destination!r} takes no transports, so nothing can be put there; "
                f"machines that do: {listing(takers)}",
            )
        elif goal.stays and goal.destination != here:
            yield Problem(
                f"{at}.destination",
                f"{wp.id} must stay on {here!r} ('stays'), so it cannot end on "
                f"{goal.destination!r}; drop one of the two",
            )
    if goal.onto is not None and goal.onto != wp.assemble_onto:
        scene_says = (
            f"the scene puts it onto {wp.assemble_onto!r}"
            if wp.assemble_onto
            else "the scene gives it no assemble_onto"
        )
        yield Problem(f"{at}.onto", f"{wp.id} cannot go onto {goal.onto!r}: {scene_says}")


def _join(scene: Scene, goal: WorkpieceGoal, op: OperationType, where: str) -> Iterator[Problem]:
    """Assembling needs a base; a base is assembled by giving the process to its parts."""
    wp = scene.workpieces_by_id[goal.workpiece]
    if op is not OperationType.ASSEMBLE or wp.assemble_onto is not None:
        return
    parts = [w.id for w in scene.workpieces if w.assemble_onto == wp.id]
    if parts:
        yield Problem(
            f"{where}.type",
            f"{wp.id} is a base, not assembled onto anything; give 'assemble' to the parts "
            f"that go onto it: {listing(parts)}",
        )
    else:
        yield Problem(
            f"{where}.type",
            f"{wp.id} has no assemble_onto in the scene, so there is nothing to assemble it onto",
        )
