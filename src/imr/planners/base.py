"""The one interface every task planner implements: scene + instruction -> task plan.

A planner returns H = (O, A, Q) already validated against the scene, and what it
understood as goals (`imr.goals`), so that a user sees the meaning before the
operations. A plan with no allocations is "flexible": the exact solver then chooses the
robots among those able to do each operation (the symbolic planner works this way).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from imr.goals.models import GoalSpec
from imr.plan.models import TaskPlan
from imr.scene.models import Scene


@dataclass(frozen=True)
class PlanResult:
    planner: str
    plan: TaskPlan
    flexible: bool = False  # allocations left to the solver
    notes: tuple[str, ...] = field(default_factory=tuple)  # what the planner wants said
    attempts: int = 1  # model answers used (1 for planners without a model)
    goals: GoalSpec | None = None  # what the planner understood, as goals


class Planner(Protocol):
    name: str

    def plan(self, scene: Scene, instruction: str) -> PlanResult: ...
