"""`lip-o`: LiP-LLM (Obata et al.) adapted to the industrial scene format, with imr's
program generation under the process tree, as the IMR-LLM paper runs it (Section V-B).

Stages:

1. decompose (one call, general rules as imr's, no examples): the operations, no robots.
2. dependencies (one call, general rules): for every operation, the operations that must
   finish before it starts: LiP-LLM's dependency graph.
3. allocate (no model): linear programming over that graph with OR-Tools CP-SAT. Each
   operation gets one robot able to do it (its workspace holds every machine the operation
   touches and it carries a device the type needs), each robot does one operation at a
   time, and each operation starts after all its dependencies. The objective is the
   makespan, then earlier starts for operations earlier in O, then robots earlier in the
   scene (so that the answer is unique and a replay is exact). Machines and their
   capacities are not modelled: they are what the dependency graph must express, and an
   incomplete graph shows up as an infeasible schedule.
4. program: imr's tree-guided LLM generator ("llm").

The LP's schedule is what the checker judges; Q comes from its start times.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ortools.sat.python import cp_model
from pydantic import Field

from imr.bench.dataset import BenchTask
from imr.bench.methods.base import MethodRun
from imr.bench.methods.staged import (
    PROMPTS,
    DependencyAnswer,
    StageError,
    StagePrompt,
    ask,
    dependency_cycle,
    dependency_map,
    device_rules,
    follow,
    messages,
    operation_data,
    pending,
    program_prompt,
    require_llm,
    scene_json,
    with_timing,
)
from imr.graph.schedules import Schedule, Slot
from imr.llm import LLM, Message
from imr.llm.prompts import render_prompt
from imr.plan.capability import capable_robots
from imr.plan.models import Allocation, Operation, TaskPlan
from imr.scene.models import Scene, Strict

TIME_LIMIT = 10.0  # seconds for the LP


class Operations(Strict):
    reasoning: str = Field(default="", description="Step-by-step reasoning, written first.")
    operations: list[Operation] = Field(min_length=1)


def decompose_messages(scene: Scene, instruction: str) -> list[Message]:
    return messages(
        render_prompt(PROMPTS, "lip_decompose_system", devices=device_rules()),
        render_prompt(PROMPTS, "lip_decompose_user", scene=scene_json(scene),
                      instruction=instruction),
    )  # fmt: skip


def dependency_messages(scene: Scene, instruction: str, operations: str) -> list[Message]:
    return messages(
        render_prompt(PROMPTS, "lip_dependencies_system"),
        render_prompt(PROMPTS, "lip_dependencies_user", scene=scene_json(scene),
                      instruction=instruction, operations=operations),
    )  # fmt: skip


def allocate_and_schedule(
    scene: Scene, operations: Sequence[Operation], after: Mapping[str, Sequence[str]]
) -> Schedule:
    """The LP of stage 3; `StageError` when no allocation exists."""
    ids = [op.id for op in operations]
    twice = next((oid for oid in ids if ids.count(oid) > 1), None)
    if twice is not None:
        raise StageError("decompose", f"operation id {twice!r} is used twice")
    cycle = dependency_cycle(after)
    if cycle is not None:
        raise StageError("allocate", f"the dependency graph has a cycle: {cycle}")
    rank = {r.id: i for i, r in enumerate(scene.robots)}
    n, horizon = len(operations), sum(op.duration for op in operations)
    m = cp_model.CpModel()
    start, end, choice = {}, {}, {}
    by_robot: dict[str, list[cp_model.IntervalVar]] = defaultdict(list)
    for i, op in enumerate(operations):
        robots = capable_robots(scene, op)
        if not robots:
            raise StageError("allocate", f"no robot of the scene can do {op.id}")
        start[op.id] = m.new_int_var(0, horizon - op.duration, f"start_{i}")
        end[op.id] = start[op.id] + op.duration
        choice[op.id] = {r: m.new_bool_var(f"x_{i}_{r}") for r in robots}
        m.add_exactly_one(choice[op.id].values())
        for r, x in choice[op.id].items():
            by_robot[r].append(
                m.new_optional_fixed_size_interval_var(start[op.id], op.duration, x, f"i_{i}_{r}")
            )
    for intervals in by_robot.values():
        m.add_no_overlap(intervals)
    for oid, preds in after.items():
        for p in preds:
            m.add(end[p] <= start[oid])
    makespan = m.new_int_var(0, horizon, "makespan")
    m.add_max_equality(makespan, list(end.values()))
    robot_term = sum(rank[r] * x for ch in choice.values() for r, x in ch.items())
    robot_weight = n * len(rank) + 1
    start_term = sum((n - i) * start[op.id] for i, op in enumerate(operations))
    start_weight = robot_weight * (n * (n + 1) // 2 * horizon + 1)
    m.minimize(start_weight * makespan + robot_weight * start_term + robot_term)
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = TIME_LIMIT
    solver.parameters.num_workers = 1  # deterministic, so that a cached run replays exactly
    solver.parameters.random_seed = 0
    solver.parameters.catch_sigint_signal = False  # Ctrl-C stays with imr
    code = solver.solve(m)
    if code not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        status = solver.status_name(code)
        raise StageError("allocate", f"the linear program has no solution ({status})")
    slots = []
    for op in operations:
        s = solver.value(start[op.id])
        robot = next(r for r, x in choice[op.id].items() if solver.value(x))
        slots.append(Slot(op.id, s, s + op.duration, robot))
    return Schedule.of(slots)


@dataclass(frozen=True)
class LipO:
    name: str = "lip-o"
    uses_llm: bool = True
    generator: str = "llm"

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        llm = require_llm(llm, self.name)
        run = MethodRun()
        try:
            ops = ask(llm, "decompose", decompose_messages(scene, task.instruction), Operations)
            run.plan = TaskPlan(operations=ops.operations)
            listing = json.dumps(operation_data(ops.operations))
            prompt = dependency_messages(scene, task.instruction, listing)
            answer = ask(llm, "dependencies", prompt, DependencyAnswer)
            after = dependency_map("dependencies", ops.operations, answer.dependencies)
            run.details["dependencies"] = after
            schedule = allocate_and_schedule(scene, ops.operations, after)
        except StageError as exc:
            run.failure = str(exc)
            return run
        slots = schedule.by_op
        allocations = [
            Allocation(operation=op.id, robot=slots[op.id].robot or "") for op in ops.operations
        ]
        starts = {op.id: slots[op.id].start for op in ops.operations}
        plan = with_timing(ops.operations, allocations, starts)
        return follow(run, scene, plan, schedule, llm, self.generator)

    def prompts(self, scene: Scene, instruction: str) -> list[StagePrompt]:
        later = pending("the operations the decompose stage answered")
        return [
            StagePrompt("decompose", decompose_messages(scene, instruction)),
            StagePrompt(
                "dependencies", dependency_messages(scene, instruction, later), "decompose"
            ),
            program_prompt(self.generator, scene, "dependencies"),
        ]
