"""Goals: what must become true of each workpiece, between what is asked and how.

`models` is the goal specification, `schema` its per-scene JSON Schema, `check` its
checks against a scene, `compile` the deterministic way from goals to a task plan (the
router of `route`, over the machine graph of `paths`), `understood` what a plan means as
goals and how goals read in one line.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from imr.errors import GoalsError
from imr.goals.compile import Compiled, compile_goals
from imr.goals.models import GoalSpec, ProcessGoal, WorkpieceGoal
from imr.goals.schema import goals_schema
from imr.goals.understood import describe, goals_from_plan, one_line
from imr.jsonio import parse_model, read_json


def parse_goals(data: Any, source: str = "goals") -> GoalSpec:
    """Decoded JSON -> a GoalSpec; a bare list is read as the list of goals."""
    if isinstance(data, list):
        data = {"goals": data}
    return parse_model(GoalSpec, data, source, GoalsError)


def load_goals(path: Path) -> GoalSpec:
    return parse_goals(read_json(path, GoalsError), str(path))


__all__ = [
    "Compiled",
    "GoalSpec",
    "ProcessGoal",
    "WorkpieceGoal",
    "compile_goals",
    "describe",
    "goals_from_plan",
    "goals_schema",
    "load_goals",
    "one_line",
    "parse_goals",
]
