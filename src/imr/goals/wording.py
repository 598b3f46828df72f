"""Goals back into plain words that the offline planner reads: a wording to offer when an
instruction is refused ("a wording that works: ..."), and a check that the two agree (the
tests plan every wording of random goals and grade the plan against the goals).

One sentence per workpiece, in the words of the symbolic planner's grammar:
"Bevel G1, then weld it onto F1 on Welding table, then move it to Conveyor belt."
"""

from __future__ import annotations

from imr.goals.models import GoalSpec, WorkpieceGoal
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType

_JOINS = (OperationType.WELD, OperationType.ASSEMBLE)


def _names(wps: list[str]) -> str:
    return wps[0] if len(wps) == 1 else ", ".join(wps[:-1]) + " and " + wps[-1]


def _step(goal: WorkpieceGoal, index: int, name: str) -> str:
    process = goal.processes[index]
    text = f"{process.type.value} {name}"
    if process.type in _JOINS and goal.onto:
        text += f" onto {goal.onto}"
    if process.machine:
        text += f" on {process.machine}"
    return text


def sentence(goal: WorkpieceGoal, wps: list[str] | None = None) -> str:
    """The goal of one workpiece (or of `wps`, which share it) as a sentence, "" if none."""
    names = _names(wps or [goal.workpiece])
    them = "them" if wps and len(wps) > 1 else "it"
    steps = [_step(goal, i, names if i == 0 else them) for i in range(len(goal.processes))]
    if goal.destination:
        steps.append(f"move {them if steps else names} to {goal.destination}")
    if not steps:
        return (
            f"Leave {names} where {them} {'are' if them == 'them' else 'is'}." if goal.stays else ""
        )
    text = ", then ".join(steps)
    if goal.stays:
        text += f". Leave {names} where {them} {'are' if them == 'them' else 'is'}"
    return text[0].upper() + text[1:] + "."


def wording(scene: Scene, spec: GoalSpec) -> str:
    """The goals as sentences the symbolic planner reads, one per group of workpieces with
    the same goal, bases before their parts (a base's own processes come first, as the
    router does them)."""
    bases = {scene.workpieces_by_id[g.workpiece].assemble_onto for g in spec.goals}
    ordered = sorted(spec.goals, key=lambda g: g.workpiece not in bases)
    groups: dict[str, tuple[WorkpieceGoal, list[str]]] = {}
    for g in ordered:
        key = g.model_dump_json(exclude={"workpiece"})
        key += "|base" if g.workpiece in bases else ""
        groups.setdefault(key, (g, []))[1].append(g.workpiece)
    return " ".join(s for g, wps in groups.values() if (s := sentence(g, wps)))
