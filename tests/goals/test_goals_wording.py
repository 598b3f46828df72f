"""Goals back into words: every wording of reachable random goals is read by the offline
planner as exactly those goals (graded like the paraphrase tier)."""

from __future__ import annotations

from typing import Any

from hypothesis import HealthCheck, given, settings

from imr.bench.paraphrase import end_state_problems
from imr.errors import InputError
from imr.goals.compile import compile_goals
from imr.goals.models import GoalSpec
from imr.goals.wording import wording
from imr.planners.symbolic import SymbolicPlanner
from imr.scene import Scene
from tests.strategies import random_cells


@settings(
    max_examples=300, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck)
)
@given(random_cells())
def test_the_wording_of_reachable_goals_plans_to_those_goals(
    cell: tuple[Scene, dict[str, Any]],
) -> None:
    scene, raw = cell
    spec = GoalSpec.model_validate(raw)
    try:
        compile_goals(scene, spec)
    except InputError:
        return  # the cell cannot reach them: nothing to word
    text = wording(scene, spec)
    result = SymbolicPlanner().plan(scene, text)
    assert end_state_problems(scene, spec, result.plan) == [], text


def test_workpieces_with_one_goal_share_a_sentence() -> None:
    from imr.scene.models import Scene as S

    scene = S.model_validate(
        {
            "robots": [
                {
                    "id": "R",
                    "devices": ["magnetic_gripper", "polishing_tool"],
                    "workspace": ["P", "T", "B"],
                }
            ],
            "machines": [
                {
                    "id": "P",
                    "kind": "pallet",
                    "operations": ["transport"],
                    "workpieces": ["W1", "W2", "W3"],
                },
                {
                    "id": "T",
                    "kind": "polishing_table",
                    "operations": ["transport", "polish"],
                    "mounted_camera": True,
                },
                {"id": "B", "kind": "conveyor_belt", "operations": ["transport"]},
            ],
            "workpieces": [{"id": w, "type": "plate"} for w in ("W1", "W2", "W3")],
        }
    )
    polished = [{"workpiece": w, "processes": ["polish"], "destination": "B"} for w in ("W1", "W2")]
    spec = GoalSpec.model_validate({"goals": [*polished, {"workpiece": "W3", "stays": True}]})
    assert wording(scene, spec) == "Polish W1 and W2, then move them to B. Leave W3 where it is."
