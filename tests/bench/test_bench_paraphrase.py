"""The paraphrase tier: its loader, its strict grader, the CLI, and WRONG = 0 on every
batch for the symbolic planner (the one number that must never move)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from typer.testing import CliRunner

from imr.bench.dataset import DatasetError
from imr.bench.paraphrase import Outcome, batch_names, end_state_problems, load_batch
from imr.bench.paraphrase.runner import run_paraphrase
from imr.cli import app
from imr.errors import InputError
from imr.goals.compile import compile_goals
from imr.goals.models import GoalSpec
from imr.plan.models import Operation, Precedence, TaskPlan
from imr.planners import PLANNERS
from imr.scene import Scene, parse_scene
from imr.scene.vocabulary import OperationType
from tests.conftest import ROOT
from tests.strategies import random_cells

EXAMPLE = ROOT / "src/imr/examples/polishing/scene.json"


def _scene() -> Scene:
    return Scene.model_validate_json(EXAMPLE.read_text())


Step = tuple[str, str, str, str | None]


def _plan(*ops: Step) -> TaskPlan:
    """Operations (type, workpiece, machine_1, machine_2), chained per workpiece."""
    operations = [
        Operation(id=f"O{i}", type=OperationType(t), workpiece=w, machine_1=m1, machine_2=m2)
        for i, (t, w, m1, m2) in enumerate(ops, 1)
    ]
    chains: dict[str, list[str]] = {}
    for op in operations:
        chains.setdefault(op.workpiece, []).append(op.id)
    return TaskPlan(
        operations=operations,
        precedence=[Precedence(workpiece=w, operations=c) for w, c in chains.items()],
    )


GOAL = GoalSpec.model_validate(
    {"goals": [{"workpiece": "W1", "processes": ["polish"], "destination": "Conveyor belt"}]}
)
RIGHT = (
    ("transport", "W1", "Pallet", "Polishing table 1"),
    ("polish", "W1", "Polishing table 1", None),
    ("transport", "W1", "Polishing table 1", "Conveyor belt"),
)


def test_the_plan_that_does_exactly_the_goal_passes() -> None:
    assert end_state_problems(_scene(), GOAL, _plan(*RIGHT)) == []


@pytest.mark.parametrize(
    ("ops", "why"),
    [
        (RIGHT[:2], "ends on 'Polishing table 1', the goal is 'Conveyor belt'"),
        ((RIGHT[0], RIGHT[2]), "receives nothing, the goal is polish"),
        ((*RIGHT, ("transport", "W2", "Pallet", "Conveyor belt")), "W2: moved to 'Conveyor belt'"),
        (
            (
                *RIGHT,
                ("transport", "W2", "Pallet", "Polishing table 1"),
                ("polish", "W2", "Polishing table 1", None),
            ),
            "W2: receives polish, not asked",
        ),
    ],
)
def test_a_plan_that_does_more_or_less_is_wrong(ops: tuple[Step, ...], why: str) -> None:
    problems = end_state_problems(_scene(), GOAL, _plan(*ops))
    assert any(why in p for p in problems), problems


def test_stays_and_no_destination_are_strict() -> None:
    stays = GoalSpec.model_validate({"goals": [{"workpiece": "W2", "stays": True}, GOAL.goals[0]]})
    moved = _plan(*RIGHT, ("transport", "W2", "Pallet", "Conveyor belt"))
    assert any("the goal says it stays" in p for p in end_state_problems(_scene(), stays, moved))
    polish_only = GoalSpec.model_validate({"goals": [{"workpiece": "W1", "processes": ["polish"]}]})
    problems = end_state_problems(_scene(), polish_only, _plan(*RIGHT))
    assert any("after its last process" in p for p in problems)
    assert end_state_problems(_scene(), polish_only, _plan(*RIGHT[:2])) == []


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_cells())
def test_compiled_goals_pass_the_grader(cell: tuple[Scene, dict[str, Any]]) -> None:
    """The router's plan for a spec reaches it: grader and router agree on random cells."""
    scene, raw = cell
    spec = GoalSpec.model_validate(raw)
    try:
        plan = compile_goals(scene, spec).plan
    except InputError:
        return  # refused: nothing to grade
    assert end_state_problems(scene, spec, plan) == []


def _batch(tmp_path: Path, task: dict[str, Any]) -> Path:
    root = tmp_path / "paraphrase"
    (root / "b" / "tasks").mkdir(parents=True)
    (root / "b" / "scenes").mkdir()
    shutil.copy(EXAMPLE, root / "b" / "scenes" / "cell.json")
    (root / "b" / "tasks" / f"{task['id']}.json").write_text(json.dumps(task))
    return root


def _task(**changes: object) -> dict[str, Any]:
    task = {
        "id": "t-1",
        "scene": "cell",
        "instruction": "Polish W1 and put it on the conveyor belt.",
        "style": "terse imperative",
        "goals": {
            "goals": [{"workpiece": "W1", "processes": ["polish"], "destination": "Conveyor belt"}]
        },
    }
    return {**task, **changes}


def test_a_batch_loads_and_is_graded(tmp_path: Path) -> None:
    batch = load_batch("b", _batch(tmp_path, _task()))
    (record,) = run_paraphrase(batch, ["symbolic"])
    assert record.outcome is Outcome.SUCCESS, record.reason
    assert "W1" in record.understood


def test_a_refusal_is_a_scored_row(tmp_path: Path) -> None:
    batch = load_batch("b", _batch(tmp_path, _task(instruction="Frobnicate the widgets.")))
    (record,) = run_paraphrase(batch, ["symbolic"])
    assert record.outcome is Outcome.REFUSED and record.reason


def test_a_task_the_cell_cannot_reach_is_rejected_at_load(tmp_path: Path) -> None:
    bad = _task(goals={"goals": [{"workpiece": "W1", "processes": ["weld"]}]})
    with pytest.raises(DatasetError) as info:
        load_batch("b", _batch(tmp_path, bad))
    assert "t-1.json: goals[0]" in str(info.value.lines())


def test_every_batch_loads_and_the_symbolic_planner_is_never_wrong() -> None:
    names = batch_names()
    assert names, "the paraphrase batches are package data"
    for name in names:
        batch = load_batch(name)
        assert len(batch.tasks) >= 100, name
        records = run_paraphrase(batch, ["symbolic"])
        bad = [f"{r.task}: {r.outcome.value}: {r.reason}" for r in records
               if r.outcome in (Outcome.WRONG, Outcome.ERROR)]  # fmt: skip
        assert bad == [], bad


def test_cli_runs_the_tier(tmp_path: Path) -> None:
    name = batch_names()[0]
    task = load_batch(name).tasks[0].id
    result = CliRunner().invoke(
        app,
        ["bench", "--tier", "paraphrase", "--batch", name, "--task", task, "--out", str(tmp_path)],
    )
    assert result.exit_code == 0, result.output
    assert "paraphrase tier" in result.output
    record = json.loads((tmp_path / "records.jsonl").read_text().splitlines()[0])
    assert record["task"] == task and record["outcome"] in {o.value for o in Outcome}


def test_cli_names_the_planners_when_a_method_is_not_one() -> None:
    result = CliRunner().invoke(app, ["bench", "--tier", "paraphrase", "--method", "oracle"])
    assert result.exit_code == 1
    assert f"choose from {', '.join(sorted(PLANNERS))}" in result.output  # a new one joins


def test_a_base_sent_on_to_where_its_part_is_joined_passes_the_grader() -> None:
    """A base with a process and no destination goes on to the machine where another goal
    joins a part onto it: that move is asked for, by the other goal."""
    scene = parse_scene({
        "robots": [
            {"id": "R1", "devices": ["magnetic_gripper", "handheld_camera"],
             "workspace": ["Pallet", "Polisher", "Press"]},
            {"id": "R2", "devices": ["polishing_tool", "handheld_camera"],
             "workspace": ["Polisher"]},
            {"id": "R3", "devices": ["screwdriver", "handheld_camera"], "workspace": ["Press"]},
        ],
        "machines": [
            {"id": "Pallet", "kind": "pallet", "operations": ["transport"],
             "workpieces": ["B1", "P1"]},
            {"id": "Polisher", "kind": "polishing_table", "operations": ["transport", "polish"]},
            {"id": "Press", "kind": "other", "operations": ["transport", "assemble"],
             "capacity": 2},
        ],
        "workpieces": [{"id": "B1", "type": "base"},
                       {"id": "P1", "type": "pin", "assemble_onto": "B1"}],
    })  # fmt: skip
    spec = GoalSpec.model_validate(
        {"goals": [{"workpiece": "P1", "processes": ["assemble"]},
                   {"workpiece": "B1", "processes": ["polish"]}]}
    )  # fmt: skip
    plan = compile_goals(scene, spec).plan
    assert any(op.workpiece == "B1" and op.machine_2 == "Press" for op in plan.operations)
    assert end_state_problems(scene, spec, plan) == []
    wrong = plan.model_copy(
        update={"operations": [op for op in plan.operations if op.workpiece == "B1"]}
    )
    assert any("after its last process" in p for p in end_state_problems(scene, spec, wrong))
