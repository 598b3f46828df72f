"""A saved plan schedules to the same cycle time as the run that wrote it: plan.json
carries each operation's duration (per robot for transports) and the time unit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, given, settings
from typer.testing import CliRunner

from imr.cli import app
from imr.errors import ImrError
from imr.goals import parse_goals
from imr.graph import build_graph
from imr.graph.build import timed_plan
from imr.pipeline import plan_from_goals
from imr.plan.models import TaskPlan
from imr.report.run_files import plan_json
from imr.scene import Scene
from imr.solvers import SolverOptions, solve
from tests.conftest import ROOT
from tests.strategies import timed_cells

EXAMPLES = ROOT / "src" / "imr" / "examples"


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(timed_cells())
def test_a_timed_plan_saved_and_read_back_schedules_to_the_same_cycle_time(
    case: tuple[Scene, dict[str, Any]],
) -> None:
    scene, goals = case
    try:
        planned = plan_from_goals(scene, parse_goals(goals))
    except ImrError:
        return  # goals this cell cannot reach: nothing to save
    graph = build_graph(scene, planned.plan)
    first = solve(graph, "fifo", SolverOptions(time_limit=5))
    saved = json.loads(json.dumps(plan_json(timed_plan(planned.plan, graph))))
    again = build_graph(scene, TaskPlan.model_validate(saved))
    second = solve(again, "fifo", SolverOptions(time_limit=5))
    assert again.time_unit == graph.time_unit == "s"
    assert [n.duration for n in again.nodes] == [n.duration for n in graph.nodes]
    assert [n.durations for n in again.nodes] == [n.durations for n in graph.nodes]
    assert second.makespan == first.makespan


def test_imr_schedule_on_each_timed_examples_saved_plan_prints_the_runs_cycle_time(
    tmp_path: Path,
) -> None:
    runner = CliRunner()
    for example in ("timed-cell", "polishing-timed"):
        out = tmp_path / example
        ran = runner.invoke(app, ["run", "--example", example, "--solver", "cpsat", "--out",
                                  str(out)])  # fmt: skip
        assert ran.exit_code == 0, ran.output
        cycle = next(line for line in ran.stdout.splitlines() if "cycle time" in line)
        seconds = cycle.split("cycle time ", 1)[1].split(" s", 1)[0]
        scene = EXAMPLES / example / "scene.json"
        again = runner.invoke(app, ["schedule", str(scene), str(out / "plan.json"), "--solver",
                                    "cpsat"])  # fmt: skip
        assert again.exit_code == 0, again.output
        assert f"cycle time {seconds} s" in again.stdout, (cycle, again.stdout)


def test_a_unit_step_plan_json_looks_as_before(tmp_path: Path) -> None:
    out = tmp_path / "run"
    ran = CliRunner().invoke(app, ["run", "--example", "polishing", "--out", str(out)])
    assert ran.exit_code == 0, ran.output
    saved = json.loads((out / "plan.json").read_text())
    assert "time_unit" not in saved
    assert all(op["duration"] == 1 and "durations" not in op for op in saved["operations"])
