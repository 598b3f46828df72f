"""The whole job, stage by stage: plan -> graph -> schedule -> program -> execution ->
check. Each stage is one small function; `run` strings them together, times them, and
reports progress through a callback so the CLI can show it."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager, suppress
from dataclasses import dataclass, field, replace
from typing import Any

from imr.errors import GoalsError, ImrError, InstructionError, Problem, UserError
from imr.execution import ExecutionResult, StopRecord, execute
from imr.goals import GoalSpec, compile_goals, describe
from imr.graph import DisjunctiveGraph, build_graph
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.llm import LLM
from imr.plan.effects import plan_effects
from imr.plan.models import Allocation, TaskPlan
from imr.planners import PlanResult, get_planner
from imr.process_tree import ProcessTree
from imr.programs.generators import GenerationInputs, generate
from imr.sandbox import Warm, spare
from imr.scene.models import Scene
from imr.simulator.faults import FaultPlan
from imr.solvers import SolveResult, SolverOptions, SolveStatus, solve

STAGES = ("plan", "graph", "schedule", "program", "execute")


class NoScheduleError(ImrError):
    """The solver found no schedule for the plan (proven infeasible, or none in time)."""


@dataclass
class RunOptions:
    planner: str = "auto"
    solver: str = "fifo"
    generator: str = "tree"
    time_limit: float = 10.0
    workers: int = 2
    llm: LLM | None = None
    tree: ProcessTree | None = None
    repair_rounds: int = 2
    goals: GoalSpec | None = None  # plan from these goals instead of an instruction
    goals_source: str = "goals"  # where they came from, for messages
    fallback: bool = True  # a heuristic that gets stuck hands over to CP-SAT (not in the bench)
    faults: FaultPlan | None = None  # skill calls the simulator fails on purpose
    on_fault: str = "continue"  # after a fault: run independent operations on, or "stop"
    start: dict[str, Any] | None = None  # a resume: the recorded state and the put-downs
    resumed: dict[str, Any] | None = None  # a resume: what it found (for the summary)


@dataclass
class RunResult:
    scene: Scene
    instruction: str  # empty when the run was given goals instead
    options: RunOptions
    planned: PlanResult | None = None
    graph: DisjunctiveGraph | None = None
    solved: SolveResult | None = None
    f: ScheduleGraph | None = None
    program: str | None = None
    execution: ExecutionResult | None = None
    timings: dict[str, float] = field(default_factory=dict)
    schedule_note: str | None = None  # e.g. that FIFO got stuck and CP-SAT took over
    error: ImrError | None = None  # why the run stopped early, if it did
    failed_stage: str | None = None

    @property
    def understood(self) -> GoalSpec | None:
        """What the planner understood (or the goals given), as goals."""
        return None if self.planned is None else self.planned.goals

    @property
    def goal(self) -> list[str]:
        return list(self._outcome()[0])

    @property
    def reached(self) -> list[str]:
        return list(self._outcome()[1])

    @property
    def missed(self) -> list[str]:
        return list(self._outcome()[2])

    def _outcome(self) -> tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]:
        """Goal, reached and missed, computed once per plan and execution (the goal
        follows the plan's effects, which cost a pass over the plan)."""
        key = (self.planned, self.execution)  # compared by identity: they are replaced, not changed
        cached = self.__dict__.get("_outcome_cache")
        if cached is not None and cached[0][0] is key[0] and cached[0][1] is key[1]:
            return cached[1]  # type: ignore[no-any-return]
        goal = () if self.planned is None else tuple(plan_effects(self.scene, self.planned.plan))
        status = set(self.execution.status) if self.execution else set()
        reached = tuple(g for g in goal if g in status)
        missed = tuple(g for g in goal if g not in status)
        self.__dict__["_outcome_cache"] = (key, (goal, reached, missed))
        return goal, reached, missed

    @property
    def stop(self) -> StopRecord | None:
        """The safe stop, when a fault struck during execution."""
        return None if self.execution is None else self.execution.stop

    @property
    def ok(self) -> bool:
        return self.error is None and bool(
            self.execution and self.execution.executable and not self.missed and not self.stop
        )

    @property
    def final_plan(self) -> TaskPlan | None:
        """The plan with the allocation the schedule used (flexible plans get theirs here)."""
        if self.planned is None or self.f is None:
            return None if self.planned is None else self.planned.plan
        allocation = self.f.schedule.allocation
        return self.planned.plan.model_copy(
            update={
                "allocations": [
                    Allocation(operation=op.id, robot=allocation[op.id])
                    for op in self.planned.plan.operations
                ]
            }
        )

    def summary(self) -> dict[str, Any]:
        usage = self.options.llm.usage.to_json() if self.options.llm is not None else {}
        return {
            "instruction": self.instruction,
            "scene": self.scene.name,
            "planner": self.planned.planner if self.planned else None,
            "planner_notes": list(self.planned.notes) if self.planned else [],
            "understood": describe(self.scene, self.understood) if self.understood else [],
            "solver": self.options.solver,
            "generator": self.options.generator,
            "operations": len(self.planned.plan.operations) if self.planned else 0,
            "makespan": self.solved.makespan if self.solved else None,
            "time_unit": self.graph.time_unit if self.graph else "step",
            "cycle_time_s": self.solved.makespan
            if self.solved and self.graph and self.graph.time_unit == "s"
            else None,
            "schedule_status": self.solved.status.value if self.solved else None,
            "schedule_note": self.schedule_note,
            "executable": bool(self.execution and self.execution.executable),
            "goal": self.goal,
            "reached": self.reached,
            "missed": self.missed,
            "ok": self.ok,
            "failed_stage": self.failed_stage,
            "error": None if self.error is None else str(self.error),
            "hints": list(getattr(self.error, "hints", ())),
            "readings": [r.to_json() for r in getattr(self.error, "readings", ())],
            "timings_s": {k: round(v, 4) for k, v in self.timings.items()},
            "llm_usage": usage,
            "stop": None if self.stop is None else _stop_summary(self.stop),
            "resumed": self.options.resumed,
        }


def _check_faults_name_operations(faults: FaultPlan | None, plan: TaskPlan) -> None:
    """A fault on an operation the plan does not have could never fire: refuse it."""
    ops = [op.id for op in plan.operations]
    for fault in faults.at if faults is not None else ():
        if fault.operation not in ops:
            shown = ", ".join(ops[:12]) + (" ..." if len(ops) > 12 else "")
            raise UserError(f"--fail {fault}: the plan has no operation {fault.operation!r} "
                            f"(its operations: {shown})")  # fmt: skip


def _stop_summary(stop: StopRecord) -> dict[str, Any]:
    return {
        "fault": stop.fault.sentence(),
        "policy": stop.policy,
        "completed": stop.completed,
        "interrupted": stop.interrupted,
        "skipped": stop.skipped,
    }


Progress = Callable[[str, str], None]  # (stage, "start" | "done")


@contextmanager
def _stage(
    result: RunResult, name: str, progress: Progress | None, part_of: str | None = None
) -> Iterator[None]:
    """Time stage `name`; `part_of`: the stage a failure is reported in (the check that
    a plan fits the machines is timed apart but belongs to planning)."""
    if progress:
        progress(name, "start")
    began = time.perf_counter()
    try:
        yield
    except ImrError as exc:
        result.error, result.failed_stage = exc, part_of or name
        raise
    finally:
        result.timings[name] = time.perf_counter() - began
        if progress:
            progress(name, "done")


def plan_from_goals(scene: Scene, goals: GoalSpec, source: str = "goals") -> PlanResult:
    """The plan stage for goals given directly: compiled, no planner, no model."""
    compiled = compile_goals(scene, goals, source)
    return PlanResult("goals", compiled.plan, flexible=True, notes=compiled.notes, goals=goals)


def run(
    scene: Scene,
    instruction: str,
    options: RunOptions | None = None,
    progress: Progress | None = None,
) -> RunResult:
    """Run every stage. A stage that fails leaves its error in `result.error` (and the
    stages before it their results), so that what was done can still be written out."""
    result = RunResult(scene, instruction, options or RunOptions())
    # The sandbox process starts now and loads its modules on the other core while the
    # run plans and schedules; a run that stops early closes it unused.
    with spare() as warm, suppress(ImrError):  # errors are recorded in result.error
        _run_stages(result, progress, warm)
    return result


def _check_schedulable(
    scene: Scene, plan: TaskPlan, opts: RunOptions
) -> tuple[DisjunctiveGraph, dict[str, SolveResult]]:
    """A plan the planner routed is accepted only if some order of its operations fits
    the machines' capacities: parts that must pass through one-place machines can block
    each other in every order, which no per-workpiece check sees. Any schedule proves
    the plan can be done, so FIFO and the dispatching rules answer first (milliseconds);
    only when all of them get stuck does CP-SAT decide it (a plan it cannot decide in
    2 s goes on). Returns G and the heuristics' results, which the graph and schedule
    stages reuse (both are deterministic), so nothing is built or solved twice."""
    graph = build_graph(scene, plan)
    tried: dict[str, SolveResult] = {}
    for heuristic in ("fifo", "dispatch"):
        tried[heuristic] = solve(graph, heuristic)
        if tried[heuristic].schedule is not None:
            return graph, tried
    verdict = solve(graph, "cpsat", SolverOptions(2.0, 1))
    if verdict.status is not SolveStatus.INFEASIBLE:
        return graph, tried
    tight = [m.id for m in scene.machines if m.capacity is not None
             and any(op.machine_2 == m.id for op in plan.operations)]  # fmt: skip
    where = ", ".join(f"'{m}'" for m in tight) or "the machines"
    message = (
        f"no order of the plan's operations fits the machines: the parts would block each "
        f"other on {where}, whatever the order; give some of them another place to end, or a "
        "machine more room"
    )
    if opts.goals is not None:
        raise GoalsError(opts.goals_source, [Problem("goals", message)])
    raise InstructionError(message)


def _schedule(
    graph: DisjunctiveGraph, opts: RunOptions, tried: dict[str, SolveResult] | None = None
) -> tuple[SolveResult, str | None]:
    """The chosen solver's schedule (`tried`: results the check already has). A heuristic
    can get stuck on a plan that has a schedule (FIFO moves a part into the one place
    another part must pass through); then, with `fallback`, CP-SAT searches, and either
    finds one or proves there is none."""
    limits = SolverOptions(opts.time_limit, opts.workers)
    known = (tried or {}).get(opts.solver)
    solved = known if known is not None else solve(graph, opts.solver, limits)
    if solved.schedule is not None or solved.status is not SolveStatus.UNKNOWN:
        return solved, None
    if not opts.fallback or opts.solver == "cpsat":
        return solved, None
    exact = solve(graph, "cpsat", limits)
    if exact.schedule is None:
        return exact, None
    return exact, f"{opts.solver} got stuck ({solved.message}); CP-SAT found this schedule"


def _run_stages(result: RunResult, progress: Progress | None, warm: Warm | None = None) -> None:
    scene, instruction, opts = result.scene, result.instruction, result.options
    with _stage(result, "plan", progress):
        if opts.goals is not None:
            result.planned = plan_from_goals(scene, opts.goals, opts.goals_source)
        else:
            planner = get_planner(opts.planner, opts.llm, opts.repair_rounds)
            result.planned = planner.plan(scene, instruction)
    checked: tuple[DisjunctiveGraph, dict[str, SolveResult]] | None = None
    if result.planned.flexible:
        with _stage(result, "check", None, part_of="plan"):
            checked = _check_schedulable(scene, result.planned.plan, opts)
    with _stage(result, "graph", progress):
        result.graph = checked[0] if checked else build_graph(scene, result.planned.plan)
    with _stage(result, "schedule", progress):
        tried = checked[1] if checked else None
        result.solved, result.schedule_note = _schedule(result.graph, opts, tried)
        if result.solved.schedule is None:
            raise NoScheduleError(
                f"no schedule for the plan ({result.solved.status.value}): {result.solved.message}"
            )
        result.f = orient(result.graph, result.solved.schedule)
        if result.f.schedule is not result.solved.schedule:  # F started something earlier
            result.solved = replace(result.solved, schedule=result.f.schedule)
    with _stage(result, "program", progress):
        inputs = GenerationInputs(
            scene, result.planned.plan, result.f, opts.tree, opts.llm, opts.repair_rounds
        )
        result.program = generate(opts.generator, inputs)[1]
    with _stage(result, "execute", progress):
        _check_faults_name_operations(opts.faults, result.planned.plan)
        result.execution = execute(
            scene, result.f, result.program, None, opts.faults, opts.on_fault, opts.start, warm
        )
        if opts.faults is not None and opts.faults.at and result.execution.stop is None:
            asked = ", ".join(str(f) for f in opts.faults.at)
            raise UserError(
                f"--fail {asked}: no such call happened in the run (the operation makes no "
                "such call, or fewer of them); see the program's calls in program.py"
            )
