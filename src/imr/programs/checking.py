"""The checker the pipeline gives the LLM generator: run the program in the simulator (in
the sandbox) and compare what it did with what the plan promises."""

from __future__ import annotations

from imr.execution import ExecutionResult, execute
from imr.graph.schedule_graph import ScheduleGraph
from imr.plan.effects import plan_effects
from imr.plan.models import TaskPlan
from imr.programs.llm_generator import Checker
from imr.scene.models import Scene


def simulation_checker(
    scene: Scene,
    plan: TaskPlan,
    f: ScheduleGraph,
    results: dict[str, ExecutionResult] | None = None,
) -> Checker:
    """`results`, when given, keeps each run by program source, so that the accepted
    program's run can be reused instead of run again."""
    promised = set(plan_effects(scene, plan))

    def check(source: str) -> str | None:
        result = execute(scene, f, source)
        if results is not None:
            results[source] = result
        if result.error is not None:
            return f"Running it in the simulator failed: {result.error.sentence()}"
        missing = sorted(promised - set(result.status))
        if missing:
            return (
                "It ran, but did not do everything the plan asks: missing "
                + "; ".join(missing)
                + f" (it achieved: {'; '.join(result.status) or 'nothing'})."
            )
        return None

    return check
