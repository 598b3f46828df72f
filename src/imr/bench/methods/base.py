"""The one interface every benchmarked method implements: a task in, what it produced out.

A method never scores itself: it returns the plan, the schedule it would run (with its
makespan and whether the independent checker found it feasible), the program's execution
and, when it stopped early, the stage and the reason. `imr.bench.runner` scores that.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

from imr.bench.dataset import BenchTask
from imr.execution import ExecutionResult
from imr.llm import LLM
from imr.pipeline import RunResult
from imr.plan.models import TaskPlan
from imr.scene.models import Scene


@dataclass
class MethodRun:
    plan: TaskPlan | None = None
    allocation: dict[str, str] = field(default_factory=dict)
    feasible: bool = False
    makespan: int | None = None
    execution: ExecutionResult | None = None
    failure: str | None = None  # "stage: reason" when the method stopped early
    details: dict[str, Any] = field(default_factory=dict)
    result: RunResult | None = None  # the run as far as it got, for its run files and report

    @classmethod
    def from_pipeline(cls, result: RunResult) -> MethodRun:
        """What a run of `imr.pipeline` produced, as far as it got."""
        plan = result.planned.plan if result.planned else None
        run = cls(plan=plan, execution=result.execution, result=result)
        if result.f is not None and result.solved is not None:
            run.allocation = result.f.schedule.allocation
            run.feasible = True  # solve() passed it through the checker
            run.makespan = result.solved.makespan
        elif run.plan is not None:
            run.allocation = {a.operation: a.robot for a in run.plan.allocations}
        if result.error is not None:
            run.failure = f"{result.failed_stage}: {result.error}"
        elif result.execution is not None and result.execution.error is not None:
            run.failure = f"execute: {result.execution.error.sentence()}"
        return run


class BenchMethod(Protocol):
    @property
    def name(self) -> str: ...

    @property
    def uses_llm(self) -> bool: ...

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun: ...
