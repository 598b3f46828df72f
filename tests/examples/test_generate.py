"""Generated lines are valid, reproducible and as large as asked."""

from __future__ import annotations

import pytest

from imr.examples.generate import LineSpec, generate_line, line_with_operations
from imr.graph import build_graph
from imr.plan import check_plan
from imr.scene import check_scene
from imr.solvers import solve


@pytest.mark.parametrize("seed", range(5))
def test_lines_are_valid_and_schedulable(seed: int) -> None:
    scene, plan = generate_line(LineSpec(workpieces=4, stations=4, robots_per_station=2, seed=seed))
    assert check_scene(scene) == []
    assert check_plan(scene, plan) == []
    assert solve(build_graph(scene, plan), "fifo").schedule is not None


def test_same_seed_same_line() -> None:
    assert generate_line(LineSpec(seed=3)) == generate_line(LineSpec(seed=3))
    assert generate_line(LineSpec(seed=3)) != generate_line(LineSpec(seed=4))


def test_target_size_is_roughly_met() -> None:
    scene, plan = line_with_operations(1000, stations=24)
    assert 800 <= len(plan.operations) <= 1200
    assert len(scene.robots) <= 50
