"""The pipeline's stages as plain functions, for use from Python (see `imr.__init__`)."""

from __future__ import annotations

from typing import Any

from imr.errors import InstructionError
from imr.execution import ExecutionResult
from imr.execution import execute as _execute
from imr.goals import GoalSpec
from imr.graph import build_graph
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.llm import LLM
from imr.pipeline import NoScheduleError, RunOptions, RunResult, plan_from_goals
from imr.pipeline import run as _run
from imr.plan.models import TaskPlan
from imr.planners import PlanResult, get_planner
from imr.planners.readings import Reading
from imr.planners.symbolic import SymbolicPlanner
from imr.process_tree import ProcessTree
from imr.programs.generators import GenerationInputs, generate
from imr.scene.models import Scene
from imr.solvers import SolveResult, SolverOptions, solve


def plan_task(
    scene: Scene, instruction: str, planner: str = "auto", llm: LLM | None = None
) -> PlanResult:
    """H = (O, A, Q) for an instruction, validated against the scene, and the goals the
    planner understood (`PlanResult.goals`)."""
    return get_planner(planner, llm).plan(scene, instruction)


def readings(scene: Scene, instruction: str) -> list[Reading]:
    """What an instruction may mean, to confirm before planning: empty when the offline
    planner is sure of it; otherwise up to three readings, best first, each a GoalSpec
    the cell can do (`plan_goals` plans the one picked). A request the cell cannot do at
    all raises its reason (`InstructionError`) instead."""
    try:
        SymbolicPlanner().plan(scene, instruction)
    except InstructionError as exc:
        if not exc.readings:
            raise
        return list(exc.readings)
    return []


def plan_goals(scene: Scene, goals: GoalSpec) -> PlanResult:
    """The plan that reaches `goals` (see `imr.goals`), with no planner and no model."""
    return plan_from_goals(scene, goals)


def schedule(
    scene: Scene, plan: TaskPlan, solver: str = "fifo", time_limit: float = 10.0, workers: int = 2
) -> tuple[SolveResult, ScheduleGraph]:
    """The checked schedule and the schedule graph F (robots chosen if the plan has none)."""
    graph = build_graph(scene, plan)
    result = solve(graph, solver, SolverOptions(time_limit, workers))
    if result.schedule is None:
        raise NoScheduleError(f"no schedule ({result.status.value}): {result.message}")
    return result, orient(graph, result.schedule)


def generate_program(
    scene: Scene,
    plan: TaskPlan,
    f: ScheduleGraph,
    generator: str = "tree",
    llm: LLM | None = None,
    tree: ProcessTree | None = None,
) -> str:
    """The program P for the plan, as Python source."""
    return generate(generator, GenerationInputs(scene, plan, f, tree, llm))[1]


def execute(scene: Scene, f: ScheduleGraph, program: str) -> ExecutionResult:
    """Run the program in the simulated cell (in the sandbox), in F's order."""
    return _execute(scene, f, program)


def run(scene: Scene, instruction: str, **options: Any) -> RunResult:
    """Every stage at once; options as in `imr.pipeline.RunOptions`."""
    return _run(scene, instruction, RunOptions(**options))
