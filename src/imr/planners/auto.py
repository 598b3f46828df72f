"""`auto`: the symbolic planner first, the goal planner when it refuses and a model is
configured.

Why this order: the symbolic planner is exact where it understands (its router has never
made a wrong plan), instant, free and the same every time, and it refuses what it cannot
place rather than guess. What it refuses goes to a model, asked only for the goals (the
small half a model can get right), whose answer the same router compiles and checks.
The paper's `imr` planner, which asks the model for the whole plan, is not in the chain:
it is where models fail (machines the scene lacks, transports left out), and it stays
available by name for fidelity and the bench.
"""

from __future__ import annotations

from imr.errors import InstructionError, ModelError
from imr.llm import LLM
from imr.planners.base import PlanResult
from imr.planners.goal import GoalPlanner
from imr.planners.symbolic import SymbolicPlanner
from imr.scene.models import Scene


class AutoPlanner:
    name = "auto"

    def __init__(self, llm: LLM | None, repair_rounds: int = 2) -> None:
        self.llm = llm
        self.repair_rounds = repair_rounds

    def plan(self, scene: Scene, instruction: str) -> PlanResult:
        try:
            return SymbolicPlanner().plan(scene, instruction)
        except InstructionError as refused:
            if self.llm is None:
                raise
            reason = str(refused)
        try:
            result = GoalPlanner(self.llm, self.repair_rounds).plan(scene, instruction)
        except ModelError as exc:
            raise ModelError(f"the symbolic planner refused ({reason}), and {exc}") from None
        note = f"the symbolic planner refused ({reason}); the model was asked for the goals"
        return PlanResult(
            result.planner,
            result.plan,
            result.flexible,
            (note, *result.notes),
            result.attempts,
            result.goals,
        )
