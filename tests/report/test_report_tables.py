"""The schedule on the terminal: the paper's table by robot and step while it fits, one row
per robot with each operation's steps when it does not (never a cell cut to "O…"), and
the whole step table with `--wide`."""

from __future__ import annotations

import io
import re

import pytest
from rich.console import Console
from rich.table import Table
from typer.testing import CliRunner

from imr.cli import app
from imr.examples import example_file
from imr.examples.generate import line_with_operations
from imr.graph import build_graph
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.plan import TaskPlan, load_plan
from imr.report.tables import operations_table, schedule_view, step_table_width
from imr.scene import Scene, load_scene
from imr.solvers import solve

WIDTH = 80


def scheduled(scene: Scene, plan: TaskPlan) -> ScheduleGraph:
    graph = build_graph(scene, plan)
    result = solve(graph, "fifo")
    assert result.schedule is not None
    return orient(graph, result.schedule)


@pytest.fixture(scope="module")
def polishing() -> ScheduleGraph:
    scene = load_scene(example_file("polishing", "scene.json"))
    return scheduled(scene, load_plan(example_file("polishing", "plan.json"), scene))


@pytest.fixture(scope="module")
def line() -> ScheduleGraph:
    """About 300 operations over 80 steps: far too many columns for 80 characters."""
    return scheduled(*line_with_operations(300, 12, seed=0))


def rendered(table: Table, width: int = WIDTH, crop: bool = True) -> str:
    console = Console(width=width, record=True, file=io.StringIO())
    console.print(table, crop=crop)
    return console.export_text()


def test_a_schedule_that_fits_keeps_the_papers_step_table(polishing: ScheduleGraph) -> None:
    assert step_table_width(polishing) <= WIDTH
    view = schedule_view(polishing, WIDTH)
    text = rendered(view)
    assert view.title == "Execution by robot"
    assert len(view.columns) == 1 + polishing.schedule.makespan
    assert "Wait O3" in text and "Finish" in text and "…" not in text
    assert [c.header for c in view.columns[1:]] == ["1", "2", "3", "4", "5", "6"]


def test_a_long_schedule_is_listed_per_robot_within_the_width(line: ScheduleGraph) -> None:
    assert step_table_width(line) > WIDTH
    text = rendered(schedule_view(line, WIDTH))
    assert max(len(row) for row in text.splitlines()) <= WIDTH
    assert "…" not in text
    assert "Wait" not in text  # not the step table squeezed
    items = set(re.findall(r"(O\d+)@(\d+)(?:-(\d+))?", text))
    shown = {(op, int(first), int(last or first)) for op, first, last in items}
    expected = {(s.op, s.start + 1, s.end) for s in line.schedule.slots}
    assert shown == expected


def test_the_per_robot_form_says_how_busy_each_robot_is(line: ScheduleGraph) -> None:
    text = rendered(schedule_view(line, WIDTH))
    makespan = line.schedule.makespan
    for robot in {s.robot for s in line.schedule.slots if s.robot}:
        busy = sum(s.end - s.start for s in line.schedule.slots if s.robot == robot)
        assert re.search(rf"{re.escape(robot)} .*│ +{busy}/{makespan} ", text), robot


def test_wide_gives_a_column_for_every_step(line: ScheduleGraph) -> None:
    makespan = line.schedule.makespan
    assert makespan > 40  # beyond timeline_table's default cut
    view = schedule_view(line, WIDTH, wide=True)
    assert [c.header for c in view.columns[1:]] == [str(t + 1) for t in range(makespan)]
    text = rendered(view, crop=False)
    header = next(row for row in text.splitlines() if row.startswith("┃ robot "))
    assert re.findall(r"\d+", header) == [str(t + 1) for t in range(makespan)]
    assert len(header) == step_table_width(line)
    assert "…" not in text


def test_the_operations_table_folds_instead_of_cutting(line: ScheduleGraph) -> None:
    text = rendered(operations_table(line), width=40)
    assert "…" not in text
    assert all(re.search(rf"\b{slot.op}\b", text) for slot in line.schedule.slots)


def test_imr_schedule_wide(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", str(WIDTH))
    result = CliRunner().invoke(app, ["schedule", "--example", "polishing", "--wide"])
    assert result.exit_code == 0, result.output
    assert "Wait O3" in result.stdout and "makespan 6 steps" in result.stdout
