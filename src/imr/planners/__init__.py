"""Task planners by name: `imr` (the paper's LLM planner: the whole plan from a model),
`symbolic` (offline, no model), `goal` (a model asked for the goals only, compiled by
the symbolic planner's router) and `auto` (symbolic, then goal when symbolic refuses
and a model is configured; see `imr.planners.auto` for why)."""

from __future__ import annotations

from imr.errors import ModelError, UnknownNameError
from imr.llm import LLM
from imr.planners.base import Planner, PlanResult

PLANNERS = ("auto", "goal", "imr", "symbolic")


def get_planner(name: str, llm: LLM | None = None, repair_rounds: int = 2) -> Planner:
    """The planner `name`; those that ask a model need `llm`."""
    if name not in PLANNERS:
        raise UnknownNameError("planner", name, PLANNERS)
    if name == "auto":
        from imr.planners.auto import AutoPlanner

        return AutoPlanner(llm, repair_rounds)
    if name == "symbolic":
        from imr.planners.symbolic import SymbolicPlanner

        return SymbolicPlanner()
    if llm is None:
        raise ModelError(f"the {name} planner needs a model: pass --model or set IMR_LLM_MODEL")
    if name == "goal":
        from imr.planners.goal import GoalPlanner

        return GoalPlanner(llm, repair_rounds)
    from imr.planners.imr import ImrPlanner

    return ImrPlanner(llm, repair_rounds)


__all__ = ["PLANNERS", "PlanResult", "Planner", "get_planner"]
