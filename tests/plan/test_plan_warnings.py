"""`imr validate` warns of what no plan could use: the validator knows what run knows."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from typer.testing import CliRunner

from imr.cli import app
from imr.errors import ImrError
from imr.goals import compile_goals, parse_goals
from imr.plan.warnings import scene_warnings
from imr.scene import Scene, load_scene
from imr.scene.vocabulary import OperationType
from tests.conftest import ROOT
from tests.strategies import random_cells

BLIND = ROOT / "tests" / "data" / "planner" / "blind_loader.json"
GOOD = [
    *sorted((ROOT / "src" / "imr" / "examples").glob("*/scene.json")),
    *sorted((ROOT / "src" / "imr" / "bench" / "data" / "scenes").glob("*.json")),
]


def test_a_blind_loader_is_a_warning_with_exit_0_and_an_error_with_strict() -> None:
    runner = CliRunner()
    plain = runner.invoke(app, ["validate", str(BLIND)])
    assert plain.exit_code == 0, plain.output
    assert "warning:" in plain.stderr and "'Loader' can pick nowhere" in plain.stderr
    assert "taught_pick" in plain.stderr  # the planner's own words: what to add
    strict = runner.invoke(app, ["validate", str(BLIND), "--strict"])
    assert strict.exit_code == 1
    assert "--strict" in strict.stderr


def test_the_planner_refuses_the_same_cell_for_the_same_reason() -> None:
    result = CliRunner().invoke(app, ["run", str(BLIND), "Polish H1 and put it on the belt"])
    assert result.exit_code == 1
    assert "'Loader' cannot locate H1 on 'Tray'" in result.stderr


@pytest.mark.parametrize("path", GOOD, ids=[f"{p.parent.name}/{p.name}" for p in GOOD])
def test_the_bundled_and_bench_cells_have_no_warnings(path: Path) -> None:
    assert scene_warnings(load_scene(path)) == []


@settings(max_examples=80, deadline=None, suppress_health_check=list(HealthCheck))
@given(random_cells())
def test_a_part_warned_as_stuck_cannot_be_sent_anywhere(case: tuple[Scene, dict[str, Any]]) -> None:
    scene, _ = case
    stuck = [p.message.split(" ", 1)[0] for p in scene_warnings(scene) if "neither" in p.message]
    for wp in stuck:
        here = scene.initial_location[wp]
        for m in scene.machines:
            if m.id == here or not m.hosts(OperationType.TRANSPORT):
                continue
            with pytest.raises(ImrError):
                compile_goals(
                    scene, parse_goals({"goals": [{"workpiece": wp, "destination": m.id}]})
                )
