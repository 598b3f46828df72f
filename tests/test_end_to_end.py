"""The whole pipeline on random valid cells and random goals: the goal is reached and
nothing else changes, or the goals are refused at plan time in one line; never an error
at a later stage, never a traceback."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings

from imr.errors import GoalsError
from imr.goals import parse_goals
from imr.pipeline import RunOptions, run
from imr.plan.effects import plan_effects
from imr.scene import Scene
from tests.conftest import DATA
from tests.strategies import random_cells


@settings(
    max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(random_cells())
def test_random_goals_run_to_the_end_or_are_refused_when_planning(
    case: tuple[Scene, dict[str, Any]],
) -> None:
    scene, data = case
    goals = parse_goals(data)
    for solver in ("fifo", "cpsat"):
        result = run(scene, "", RunOptions(solver=solver, goals=goals, time_limit=5, workers=1))
        if result.error is not None:
            assert result.failed_stage == "plan", (result.failed_stage, str(result.error))
            assert isinstance(result.error, GoalsError)
            assert all(p.path.startswith("goals") for p in result.error.problems)
            return
        assert result.execution is not None and result.execution.executable, result.execution
        assert result.planned is not None
        expected = set(plan_effects(scene, result.planned.plan))
        assert set(result.execution.status) == expected  # the goal, and nothing else
        assert not result.missed


REGRESSIONS = sorted((DATA / "e2e").glob("*.json"))


@pytest.mark.parametrize("path", REGRESSIONS, ids=lambda p: p.stem)
def test_cases_the_soak_found_stay_fixed(path: Path) -> None:
    """Each file: a scene and goals that once failed late, and how they must end now
    (`refused`: that one line at plan time; otherwise the goal reached)."""
    case = json.loads(path.read_text())
    scene = Scene.model_validate(case["scene"])
    result = run(scene, "", RunOptions(solver="cpsat", goals=parse_goals(case["goals"])))
    if "refused" in case:
        assert result.failed_stage == "plan" and isinstance(result.error, GoalsError)
        assert [str(p) for p in result.error.problems] == [case["refused"]]
    else:
        assert result.ok, result.error
