"""`oracle`: the ground-truth plan through imr's exact solver and deterministic program
generator. It must score 1.0 on every metric; if it does not, the data and the metrics
disagree, which is a bug in one of them."""

from __future__ import annotations

from imr.bench.dataset import BenchTask
from imr.bench.methods.base import MethodRun
from imr.errors import ImrError
from imr.execution import execute
from imr.graph import build_graph
from imr.graph.schedule_graph import orient
from imr.llm import LLM
from imr.pipeline import RunOptions, RunResult
from imr.planners.base import PlanResult
from imr.process_tree import default_tree
from imr.programs import generate_program, render_program
from imr.scene.models import Scene
from imr.solvers import SolverOptions, solve


class OracleMethod:
    name = "oracle"
    uses_llm = False

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        plan = task.ground_truth.plan
        graph = build_graph(scene, plan)
        options = RunOptions(planner="ground truth", solver="cpsat")
        planned = PlanResult("ground truth", plan)
        record = RunResult(scene, task.instruction, options, planned=planned, graph=graph)
        outcome = MethodRun(plan=plan, result=record)
        result = record.solved = solve(graph, "cpsat", SolverOptions(time_limit=30))
        if result.schedule is None:
            outcome.failure = f"schedule: {result.status.value}: {result.message}"
            return outcome
        f = record.f = orient(graph, result.schedule)
        outcome.allocation = f.schedule.allocation
        outcome.feasible, outcome.makespan = True, result.makespan
        outcome.details["schedule_status"] = result.status.value
        try:
            source = render_program(
                generate_program(scene, plan, outcome.allocation, default_tree())
            )
        except ImrError as exc:
            outcome.failure = f"program: {exc}"
            record.error, record.failed_stage = exc, "program"
            return outcome
        record.program = source
        outcome.execution = record.execution = execute(scene, f, source)
        return outcome
