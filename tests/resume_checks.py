"""One fault, the stop and the resume, checked: shared by tests/test_resume.py and
benchmarks/soak_faults.py so the property and the soak hold the same standard."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from imr.errors import UserError
from imr.goals import GoalSpec
from imr.pipeline import RunOptions, RunResult, run
from imr.resume import original_goal_problems, resume_from
from imr.scene import Scene
from imr.scene.vocabulary import OperationType
from imr.simulator.faults import DROPPED, PERCEPTION, PROCESSING, FaultAt, FaultKind, FaultPlan

FAST = RunOptions(time_limit=5.0, workers=1)


def fault_points(result: RunResult, kind: FaultKind | None) -> list[tuple[str, str, int]]:
    """The skill calls of a clean run where `kind` can strike, as (operation, skill,
    occurrence): a camera's, a carrying move's, a device's, or any call."""
    seen: Counter[tuple[str, str]] = Counter()
    holding: set[str] = set()
    points = []
    for entry in result.execution.trace if result.execution else []:
        if entry.operation is None:
            continue
        seen[entry.operation, entry.skill] += 1
        carrying = entry.operation in holding
        if " grasps " in entry.detail:
            holding.add(entry.operation)
        if " places " in entry.detail:
            holding.discard(entry.operation)
        fits = {
            None: True,
            FaultKind.ROBOT_STOPPED: True,
            FaultKind.NOT_FOUND: entry.skill in PERCEPTION,
            FaultKind.DROPPED: entry.skill == "move_by_path" and carrying,
            FaultKind.DEVICE_ERROR: entry.skill == "control_device" or entry.skill in PROCESSING,
        }[kind]
        if fits:
            points.append((entry.operation, entry.skill, seen[entry.operation, entry.skill]))
    return points


@dataclass
class Outcome:
    """How one fault and its resume ended."""

    kind: str = ""  # the fault that struck
    lost: set[str] = field(default_factory=set)
    unreachable: int = 0  # goals said to be out of reach
    put_downs: int = 0
    nothing_left: bool = False
    refused: str = ""  # a resume refused in one line
    problems: list[str] = field(default_factory=list)


def fault_and_resume(
    scene: Scene, goals: GoalSpec, at: FaultAt, policy: str, outcome: Outcome | None = None
) -> list[str]:
    """Run with the fault, resume, and say what is wrong: the fault did not strike, the
    resume failed, the original goal does not hold, a workpiece is unaccounted for, a
    process ran twice on a workpiece. Empty when all is well."""
    outcome = outcome or Outcome()
    options = RunOptions(goals=goals, faults=FaultPlan((at,)), on_fault=policy,
                         time_limit=FAST.time_limit, workers=FAST.workers)  # fmt: skip
    first = run(scene, "", options)
    stop = first.stop
    if stop is None:
        return [f"the fault {at} did not strike ({first.error})"]
    outcome.kind = stop.fault.kind
    everyone = {w.id for w in scene.workpieces}
    lost = {w for w, s in stop.state["workpieces"].items() if s["location"] == DROPPED}
    outcome.lost = lost
    problems = []
    if set(stop.state["workpieces"]) != everyone:
        problems.append("the stop record misses workpieces")
    try:
        resumed = resume_from(scene, goals, stop.model_dump(), FAST)
    except UserError as exc:  # said in one line: a held part with nowhere to go
        outcome.refused = str(exc)
        return problems if "no machine it reaches has room" in str(exc) else [str(exc)]
    outcome.unreachable = len(resumed.point.unreachable)
    outcome.put_downs = len(resumed.point.put_downs)
    outcome.nothing_left = resumed.run is None
    if resumed.execution.error is not None:
        problems.append(f"the resumed run failed: {resumed.execution.error.sentence()}")
    if resumed.run is not None and not resumed.run.ok:
        problems.append(
            f"the resumed run did not finish: {resumed.run.error or resumed.run.missed}"
        )
    final = resumed.final_workpieces
    if set(final) | lost != everyone:
        problems.append(f"unaccounted for: {sorted(everyone - set(final) - lost)}")
    needing = [g for g in goals.goals if g.workpiece in lost or g.onto in lost]
    if len(resumed.point.unreachable) != len(needing):
        problems.append("the goals out of reach are not all said")
    problems += original_goal_problems(goals, final, lost)
    processed: Counter[tuple[str, str]] = Counter()
    if first.planned is not None:
        ops = first.planned.plan.operations_by_id
        for oid in stop.completed:
            if ops[oid].type is not OperationType.TRANSPORT:
                processed[ops[oid].workpiece, ops[oid].type.value] += 1
    if resumed.run is not None and resumed.run.planned is not None:
        for o in resumed.run.planned.plan.operations:
            if o.type is not OperationType.TRANSPORT:
                processed[o.workpiece, o.type.value] += 1
    twice = [f"{w} {t} {n} times" for (w, t), n in processed.items() if n > 1]
    return problems + twice
