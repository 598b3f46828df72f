"""Task plans H = (O, A, Q): operations, allocations and per-workpiece precedence."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from imr.errors import PlanError
from imr.jsonio import parse_model, read_json
from imr.plan.capability import capable_robots, why_robot_cannot
from imr.plan.models import Allocation, Operation, Precedence, TaskPlan
from imr.plan.validate import check_plan
from imr.scene.models import Scene


def parse_plan(
    data: Any, scene: Scene, source: str = "plan", *, flexible: bool = False
) -> TaskPlan:
    """Validate decoded JSON as a plan for `scene`; raise `PlanError` with every problem."""
    plan = parse_model(TaskPlan, data, source, PlanError)
    problems = check_plan(scene, plan, flexible=flexible)
    if problems:
        raise PlanError(source, problems)
    return plan


def load_plan(path: str | Path, scene: Scene, *, flexible: bool = False) -> TaskPlan:
    """Load a plan JSON file and validate it against `scene`."""
    path = Path(path)
    return parse_plan(read_json(path, PlanError), scene, str(path), flexible=flexible)


__all__ = [
    "Allocation",
    "Operation",
    "Precedence",
    "TaskPlan",
    "capable_robots",
    "check_plan",
    "load_plan",
    "parse_plan",
    "why_robot_cannot",
]
