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
from imr.process_tree import default_tree
from imr.programs import generate_program, render_program
from imr.scene.models import Scene
from imr.solvers import SolverOptions, solve


class OracleMethod:
    name = "oracle"
    uses_llm = False

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        plan = task.ground_truth.plan
        outcome = MethodRun(plan=plan)
        graph = build_graph(scene, plan)
        result = solve(graph, "cpsat", SolverOptions(time_limit=30))
        if result.schedule is None:
            outcome.failure = f"schedule: {result.status.value}: {result.message}"
            return outcome
        f = orient(graph, result.schedule)
        outcome.allocation = f.schedule.allocation
        outcome.feasible, outcome.makespan = True, result.makespan
        outcome.details["schedule_status"] = result.status.value
        try:
            source = render_program(
                generate_program(scene, plan, outcome.allocation, default_tree())
            )
        except ImrError as exc:
            outcome.failure = f"program: {exc}"
            return outcome
        outcome.execution = execute(scene, f, source)
        return outcome
