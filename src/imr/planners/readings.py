"""Readings to confirm: what an instruction may mean when the strict reader cannot settle.

A refusal is honest but a dead end. Where the strict reader refuses, or where it and the
tolerant reader (`imr.planners.tolerant`, built apart) disagree on what a plan must do,
the planner proposes up to three readings instead, ranked. Each is a goal spec that
compiles through the router (so the cell can do it), its wording in plain words, and
what of the instruction it leaves unused. None runs until the user picks one
(`imr run SCENE --goals OUT/readings/N.goals.json`).

Where they come from, in this order of trust: the strict reading itself (when it planned
but the tolerant reader read the words otherwise), the tolerant reader's variants, and
the sentences that the strict reader plans on their own. Ranked by how much of what the
instruction names (parts by id, processes, destinations) a reading uses.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from imr.errors import ImrError
from imr.goals.compile import compile_goals
from imr.goals.models import GoalSpec
from imr.goals.wording import wording
from imr.plan.models import TaskPlan
from imr.planners.tolerant import Evidence, TolerantReader
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType

MAX_READINGS = 3


@dataclass(frozen=True)
class Reading:
    goals: GoalSpec
    wording: str  # the goals back in plain words
    unused: tuple[str, ...]  # what the instruction names that this reading does not use
    source: str  # "strict", "tolerant" or "sentences"

    def to_json(self) -> dict[str, Any]:
        return {
            "wording": self.wording,
            "unused": list(self.unused),
            "source": self.source,
            "goals": self.goals.model_dump(mode="json", exclude_defaults=True),
        }


Outcome = frozenset[tuple[str, tuple[OperationType, ...], str]]


def outcome(scene: Scene, plan: TaskPlan) -> Outcome:
    """What a plan does: per workpiece it touches, its processes in order and where it
    ends. Two readings are the same when their plans do the same."""
    out = set()
    for wp in scene.workpieces_by_id:
        ops = plan.operations_of(wp)
        if not ops:
            continue
        end = scene.initial_location.get(wp, "")
        kinds = []
        for op in ops:
            if op.type is OperationType.TRANSPORT:
                end = op.machine_2 or end
            else:
                kinds.append(op.type)
        out.add((wp, tuple(kinds), end))
    return frozenset(out)


def agrees(scene: Scene, plan: TaskPlan, tolerant: list[GoalSpec]) -> bool:
    """Does the strict plan do what one of the tolerant readings asks?"""
    done = outcome(scene, plan)
    for spec in tolerant:
        try:
            if outcome(scene, compile_goals(scene, spec.changed()).plan) == done:
                return True
        except ImrError:
            continue
    return False


def doubts(scene: Scene, plan: TaskPlan, reader: TolerantReader, text: str) -> list[str]:
    """Where the tolerant reader's evidence contradicts a strict plan (empty: none): a
    part it read as kept out is worked on, a machine named as a destination is not
    used, a process the instruction only forbids is done, or a description that fits
    several machines was settled on one."""
    variants = reader.read(text)
    evidence = reader.evidence
    touched = {op.workpiece for op in plan.operations}
    used = {op.machine_1 for op in plan.operations} | {
        op.machine_2 for op in plan.operations if op.machine_2
    }
    done = {op.type for op in plan.operations if op.type is not OperationType.TRANSPORT}
    out = [f"{w} reads as kept out of the job, but the plan works on it"
           for w in sorted(evidence.kept & touched - evidence.named)]  # fmt: skip
    out += [f"{m} is named as a destination, but the plan does not use it"
            for m in sorted(evidence.dests - used)]  # fmt: skip
    out += [f"the instruction says no {op.value}, but the plan does it"
            for op in sorted(done & evidence.forbidden - evidence.processes, key=str)]  # fmt: skip
    out += _not_done(scene, plan, evidence)
    ends = {frozenset((g.workpiece, g.destination) for g in v.goals) for v in variants}
    if len(ends) > 1 and not agrees(scene, plan, variants):
        out.append("a description fits more than one machine")
    return out


def _not_done(scene: Scene, plan: TaskPlan, evidence: Evidence) -> list[str]:
    """A part named with a process that the plan does not give it ("W4 and W5 are to go
    through beveling", "it only lacks its edge welded")."""
    bases = {w.assemble_onto for w in scene.workpieces if w.assemble_onto}
    out = []
    for wp, ops in sorted(evidence.asked.items()):
        piece = scene.workpieces_by_id[wp]
        got = {op.type for op in plan.operations_of(wp)}
        for op in sorted(ops - got, key=lambda o: o.value):
            joins = {OperationType.WELD, OperationType.ASSEMBLE}
            if op in joins and got & joins:
                continue  # "join R1 to B1 by welding": either join is the join asked
            joined_base = op in joins and wp in bases
            hosted = any(m.hosts(op) for m in scene.machines)
            if joined_base or not hosted or RESULT_STATE[op] in piece.states:
                continue
            if wp in evidence.kept:
                continue
            out.append(f"the instruction asks to {op.value} {wp}, but the plan does not")
    return out


def propose(
    scene: Scene,
    text: str,
    first: list[GoalSpec] | None = None,
    sentences: Callable[[], list[GoalSpec]] | None = None,
) -> list[Reading]:
    """Up to three checked readings: `first` (the strict reading, when there is one), the
    tolerant reader's, and the merged goals of the sentences that plan alone."""
    reader = TolerantReader(scene)
    candidates = [(spec, "strict") for spec in first or []]
    tolerant = reader.read(text)
    parts = sentences() if sentences is not None else []
    if parts and tolerant:  # the sentences the strict reader plans, the rest as tolerated
        candidates.append((_merge(tolerant[0], parts), "sentences and tolerant"))
    candidates += [(spec, "tolerant") for spec in tolerant]
    if parts:
        merged = GoalSpec(goals=[g for spec in parts for g in spec.changed().goals])
        candidates.append((merged, "sentences"))
    seen: list[Outcome] = []
    readings: list[tuple[int, int, Reading]] = []
    for order, (spec, source) in enumerate(candidates):
        spec = spec.changed()
        try:
            plan = compile_goals(scene, spec).plan
        except ImrError:
            continue  # a reading the cell cannot do is no reading
        if outcome(scene, plan) in seen:
            continue
        seen.append(outcome(scene, plan))
        unused = _unused(scene, spec, reader.evidence)
        reading = Reading(spec, wording(scene, spec), unused, source)
        rank = 0 if source == "strict" else len(unused)
        readings.append((rank, order, reading))
    readings.sort(key=lambda r: (r[0], r[1]))
    return [r for _, _, r in readings[:MAX_READINGS]]


def _merge(tolerant: GoalSpec, strict: list[GoalSpec]) -> GoalSpec:
    """The tolerant reading with each workpiece that a strictly read sentence names
    taking that sentence's goal instead."""
    exact = {g.workpiece: g for spec in strict for g in spec.changed().goals}
    goals = [exact.pop(g.workpiece, g) for g in tolerant.goals]
    return GoalSpec(goals=[*goals, *exact.values()])


def _unused(scene: Scene, spec: GoalSpec, evidence: Evidence) -> tuple[str, ...]:
    touched = {g.workpiece for g in spec.goals if g.processes or g.destination}
    processes = {p.type for g in spec.goals for p in g.processes}
    dests = {g.destination for g in spec.goals} | {
        p.machine for g in spec.goals for p in g.processes
    }
    out = [w for w in sorted(evidence.named - evidence.kept) if w not in touched]
    out += [op.value for op in sorted(evidence.processes - processes, key=lambda o: o.value)]
    out += [m for m in sorted(evidence.dests) if m not in dests]
    return tuple(out)
