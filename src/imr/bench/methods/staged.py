"""What the baselines and ablations share: asking one LLM stage for JSON, turning an
execution order or a dependency graph written by the model into a schedule, judging that
schedule with the independent checker, and generating and running the program in it.

An order is a list of steps, each a set of operations run in parallel; a step starts when
every operation of the step before has finished, so an operation of step k starts at the
sum of the longest durations of steps 1..k-1. A dependency graph is scheduled as given:
each operation starts as soon as all its dependencies have finished. Either schedule goes
through `imr.graph.checker.check_schedule` like any solver's, with the plan it belongs to; an
infeasible one scores SE = 0 and the first broken constraint is `details["violation"]`.
The program is then still generated and run, in the simulator, in that schedule's order
(the schedule graph F, which `orient` builds from any schedule), unless F has a cycle or
the schedule leaves operations out, which the record then says.

Methods that never write a per-workpiece sequence Q (SMART-LLM, LaMMA-P, LiP-LLM) get
their Q from their own timing: each workpiece's operations in the order they start (ties:
their order in O). A Q that walks a workpiece through machines it is not on makes the
plan, and so the schedule, infeasible.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import networkx as nx
from pydantic import BaseModel, Field, ValidationError

from imr.bench.methods.base import MethodRun
from imr.errors import ImrError, InternalError, ModelError
from imr.execution import ExecutionResult, execute
from imr.graph import build_graph
from imr.graph.checker import check_schedule
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.graph.schedules import Schedule, Slot
from imr.jsonio import problems_from_validation
from imr.llm import LLM, Message, ParseError, extract_json
from imr.llm.prompts import render_prompt
from imr.plan.models import Allocation, Operation, Precedence, TaskPlan
from imr.plan.validate import check_plan
from imr.process_tree import default_tree
from imr.program_examples import load_examples
from imr.programs.checking import simulation_checker
from imr.programs.generators import GenerationInputs, generate
from imr.programs.llm_generator import PROMPTS as PROGRAM_PROMPTS
from imr.programs.llm_generator import _examples_text, generate_with_llm
from imr.scene.models import Id, Scene, Strict
from imr.scene.vocabulary import REQUIRED_DEVICES
from imr.skills import SKILL_SUMMARIES, SKILLS

PROMPTS = "imr.bench.methods"
A = TypeVar("A", bound=BaseModel)


class StageError(ImrError):
    """A stage's answer could not be used; the message starts with the stage's name."""

    def __init__(self, stage: str, message: str) -> None:
        super().__init__(f"{stage}: {message}")
        self.stage = stage


# --- answers --------------------------------------------------------------------------


class Dependency(Strict):
    operation: Id
    after: list[Id] = Field(
        default_factory=list, description="Operations that must finish before it starts."
    )


class OrderAnswer(Strict):
    reasoning: str = Field(default="", description="Step-by-step reasoning, written first.")
    order: list[list[Id]] = Field(
        min_length=1,
        description="Steps in execution order; each lists the operations run in parallel.",
    )


class DependencyAnswer(Strict):
    reasoning: str = Field(default="", description="Step-by-step reasoning, written first.")
    dependencies: list[Dependency] = Field(description="One entry per operation.")


def require_llm(llm: LLM | None, method: str) -> LLM:
    if llm is None:
        raise ModelError(f"method {method!r} needs a model: pass --model or set IMR_LLM_MODEL")
    return llm


def messages(system: str, user: str) -> list[Message]:
    return [{"role": "system", "content": system}, {"role": "user", "content": user}]


def ask(llm: LLM, stage: str, prompt: list[Message], answer: type[A]) -> A:
    """One call; the answer parsed into `answer`, or `StageError` saying why it is unusable
    (these baselines get no repair rounds, as in their papers)."""
    try:
        text = llm.complete(prompt, schema=answer.model_json_schema(), stage=stage).text
    except ImrError as exc:  # the endpoint failed, or --offline found no cached answer
        raise StageError(stage, str(exc)) from None
    try:
        data = extract_json(text)
    except ParseError as exc:
        raise StageError(stage, str(exc)) from None
    try:
        return answer.model_validate(data)
    except ValidationError as exc:
        problems = problems_from_validation(exc, answer)
        shown = "; ".join(str(p) for p in problems[:3])
        raise StageError(stage, f"the answer does not have the asked form: {shown}") from None


# --- rendering the inputs of a prompt --------------------------------------------------


def device_rules() -> str:
    return "\n".join(
        f"   - {kind.value}: {' or '.join(sorted(d.value for d in devices))}"
        for kind, devices in REQUIRED_DEVICES.items()
    )


def scene_json(scene: Scene) -> str:
    return scene.model_dump_json()


def cell_json(scene: Scene) -> str:
    """Machines and workpieces only (no robots, no free-text description)."""
    return scene.model_dump_json(include={"name", "machines", "workpieces"})


def robots_json(scene: Scene) -> str:
    return json.dumps([r.model_dump(mode="json", exclude={"position"}) for r in scene.robots])


def operation_data(operations: Iterable[Operation]) -> list[dict[str, Any]]:
    return [op.model_dump(mode="json", exclude_defaults=True) for op in operations]


def allocation_data(allocations: Iterable[Allocation]) -> list[dict[str, Any]]:
    return [a.model_dump(mode="json") for a in allocations]


def plan_json(plan: TaskPlan) -> str:
    return json.dumps(
        {
            "operations": operation_data(plan.operations),
            "allocations": allocation_data(plan.allocations),
            "precedence": [p.model_dump(mode="json") for p in plan.precedence],
        }
    )


def pending(what: str) -> str:
    """What `imr bench prompt` shows where a later stage's prompt takes an earlier answer."""
    return f"[filled in at run time: {what}]"


@dataclass(frozen=True)
class StagePrompt:
    """The first prompt of one stage, as `imr bench prompt` prints it."""

    stage: str
    messages: list[Message]
    depends_on: str | None = None  # the earlier stage whose answer it takes, if any


def program_prompt(generator: str, scene: Scene, depends_on: str = "plan") -> StagePrompt:
    """The first prompt of imr's LLM program generator ("llm": tree T; "llm-examples": the
    examples E), with the operation listing (from the plan) as a placeholder."""
    skills = "\n".join(f"- {SKILL_SUMMARIES[name]}" for name in SKILLS)
    listing = pending("the operations, their robots and the function calls, from the plan")
    if generator == "llm":
        user = render_prompt(
            PROGRAM_PROMPTS, "with_tree", tree=default_tree().model_dump_json(),
            scene=scene.model_dump_json(), operations=listing,
        )  # fmt: skip
    else:
        user = render_prompt(
            PROGRAM_PROMPTS, "with_examples", examples=_examples_text(load_examples()),
            scene=scene.model_dump_json(), operations=listing,
        )  # fmt: skip
    system = render_prompt(PROGRAM_PROMPTS, "system", skills=skills)
    return StagePrompt("program", messages(system, user), depends_on)


# --- from an order or a dependency graph to a schedule ----------------------------------


def order_schedule(plan: TaskPlan, order: Sequence[Sequence[str]]) -> Schedule:
    """Each step starts when the longest operation of the step before has finished. Every
    listed id gets a slot, unknown or repeated ones too: the checker reports those."""
    ops, robots = plan.operations_by_id, plan.robot_of
    slots: list[Slot] = []
    t = 0
    for step in order:
        longest = 0
        for oid in step:
            duration = ops[oid].duration if oid in ops else 1
            slots.append(Slot(oid, t, t + duration, robots.get(oid)))
            longest = max(longest, duration)
        t += longest
    return Schedule(tuple(slots))


def order_starts(order: Sequence[Sequence[str]]) -> dict[str, int]:
    """The step each operation is first listed in (its start, for Q)."""
    starts: dict[str, int] = {}
    for k, step in enumerate(order):
        for oid in step:
            starts.setdefault(oid, k)
    return starts


def dependency_map(
    stage: str, operations: Sequence[Operation], dependencies: Iterable[Dependency]
) -> dict[str, list[str]]:
    """Operation id -> the ids it waits for; unknown ids are the answer's fault."""
    known = {op.id for op in operations}
    after: dict[str, list[str]] = {op.id: [] for op in operations}
    for dep in dependencies:
        for oid in (dep.operation, *dep.after):
            if oid not in known:
                raise StageError(stage, f"the dependencies name {oid!r}, which is no operation")
        after[dep.operation] += [p for p in dep.after if p not in after[dep.operation]]
    return after


def dependency_cycle(after: Mapping[str, Sequence[str]]) -> str | None:
    """'O1 -> O2 -> O1' when the dependency graph has a cycle, else None."""
    g = nx.DiGraph()
    g.add_nodes_from(after)
    g.add_edges_from((p, o) for o, preds in after.items() for p in preds)
    if nx.is_directed_acyclic_graph(g):
        return None
    cycle = [str(u) for u, _ in nx.find_cycle(g)]
    return " -> ".join([*cycle, cycle[0]])


def dependency_schedule(plan: TaskPlan, after: Mapping[str, Sequence[str]]) -> Schedule:
    """As soon as possible: each operation starts when its last dependency has finished.
    `after` must be acyclic (see `dependency_cycle`)."""
    ops, robots = plan.operations_by_id, plan.robot_of
    g = nx.DiGraph()
    g.add_nodes_from(op.id for op in plan.operations)
    g.add_edges_from((p, o) for o, preds in after.items() for p in preds)
    start: dict[str, int] = {}
    for oid in nx.topological_sort(g):
        start[oid] = max((start[p] + ops[p].duration for p in g.predecessors(oid)), default=0)
    return Schedule.of(
        [Slot(op.id, start[op.id], start[op.id] + op.duration, robots.get(op.id))
         for op in plan.operations]
    )  # fmt: skip


def precedence_by_start(
    operations: Sequence[Operation], starts: Mapping[str, int]
) -> list[Precedence]:
    """Q from a method's own timing: per workpiece (in order of first appearance in O), its
    operations by start, ties broken by their order in O; unscheduled ones last."""
    index = {op.id: i for i, op in enumerate(operations)}
    late = max(starts.values(), default=0) + 1
    chains: dict[str, list[str]] = {}
    for op in operations:
        chains.setdefault(op.workpiece, []).append(op.id)
    return [
        Precedence(
            workpiece=wp, operations=sorted(ids, key=lambda o: (starts.get(o, late), index[o]))
        )
        for wp, ids in chains.items()
    ]


def with_timing(
    operations: Sequence[Operation], allocations: Sequence[Allocation], starts: Mapping[str, int]
) -> TaskPlan:
    """A plan whose Q comes from `starts` (for methods that write no Q)."""
    return TaskPlan(
        operations=list(operations),
        allocations=list(allocations),
        precedence=precedence_by_start(operations, starts),
    )


# --- judging a schedule and running its program -----------------------------------------


def _coverage_complete(plan: TaskPlan, schedule: Schedule) -> bool:
    counts = Counter(s.op for s in schedule.slots)
    ids = {op.id for op in plan.operations}
    return set(counts) == ids and all(c == 1 for c in counts.values())


def follow(
    run: MethodRun,
    scene: Scene,
    plan: TaskPlan,
    schedule: Schedule,
    llm: LLM,
    generator: str,
    repair_rounds: int = 2,
) -> MethodRun:
    """Judge `schedule` for `plan` with the checker, then generate the program with imr's
    `generator` and run it in the schedule's order. Fills `run` and returns it."""
    run.plan, run.allocation, run.makespan = plan, dict(plan.robot_of), schedule.makespan
    run.details["schedule"] = schedule.to_json()
    problems = check_plan(scene, plan)
    invalid = [p for p in problems if not p.path.startswith("precedence")]
    if invalid:  # unknown ids, unreachable machines, missing devices, unallocated operations
        run.details["violation"] = str(invalid[0])
        run.failure = f"plan: {invalid[0]}"
        return run
    graph = build_graph(scene, plan)
    violations = [str(p) for p in problems] + check_schedule(graph, schedule)
    run.feasible = not violations
    if violations:
        run.details["violation"], run.details["violations"] = violations[0], len(violations)
    if not _coverage_complete(plan, schedule):
        run.failure = f"schedule: {violations[0]}, so the program cannot run in this order"
        return run
    try:
        f = orient(graph, schedule)
    except InternalError as exc:  # F has a cycle: no order to run the program in
        run.details["cycle"] = str(exc)
        run.failure = f"schedule: {violations[0]}; {exc}, so the program cannot run in it"
        return run
    results: dict[str, ExecutionResult] = {}
    try:
        source = _generate(generator, scene, plan, f, llm, repair_rounds, results)
    except ImrError as exc:
        note = "" if run.feasible else f" (in an infeasible schedule: {violations[0]})"
        run.failure = f"program: {exc}{note}"
        return run
    run.execution = results.get(source) or execute(scene, f, source)
    if run.execution.error is not None:
        run.failure = f"execute: {run.execution.error.sentence()}"
    return run


def _generate(
    generator: str,
    scene: Scene,
    plan: TaskPlan,
    f: ScheduleGraph,
    llm: LLM,
    repair_rounds: int,
    results: dict[str, ExecutionResult],
) -> str:
    """imr's LLM program generator ("llm": tree T, "llm-examples": examples E), checked in
    the simulator exactly as `imr.programs.checking.simulation_checker` does, keeping each
    run's result so that the accepted program need not run twice."""
    if generator not in ("llm", "llm-examples"):
        return generate(generator, GenerationInputs(scene, plan, f, None, llm, repair_rounds))[1]
    check = simulation_checker(scene, plan, f, results)

    with_tree = generator == "llm"
    report = generate_with_llm(
        llm, scene, plan, f.schedule.allocation, check,
        tree=default_tree() if with_tree else None,
        examples=() if with_tree else load_examples(),
        repair_rounds=repair_rounds,
    )  # fmt: skip
    if report.source is None:
        raise ModelError(report.summary())
    return report.source
