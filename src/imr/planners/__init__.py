"""Task planners by name: `imr` (the paper's LLM planner), `symbolic` (offline, no
model) and `auto` (imr when an LLM is configured, otherwise symbolic)."""

from __future__ import annotations

from imr.errors import UnknownNameError
from imr.llm import LLM
from imr.planners.base import Planner, PlanResult

PLANNERS = ("auto", "imr", "symbolic")


def get_planner(name: str, llm: LLM | None = None) -> Planner:
    """The planner `name`; `auto` picks `imr` when `llm` is given, else `symbolic`."""
    if name not in PLANNERS:
        raise UnknownNameError("planner", name, PLANNERS)
    if name == "auto":
        name = "imr" if llm is not None else "symbolic"
    if name == "imr":
        from imr.errors import ModelError
        from imr.planners.imr import ImrPlanner

        if llm is None:
            raise ModelError("the imr planner needs a model: pass --model or set IMR_LLM_MODEL")
        return ImrPlanner(llm)
    from imr.planners.symbolic import SymbolicPlanner

    return SymbolicPlanner()


__all__ = ["PLANNERS", "PlanResult", "Planner", "get_planner"]
