"""Faults, the safe stop and resume: on the polishing example, and as properties over
random valid cells and goals with a fault at a random skill call. After a resume the
original goal holds, no processing operation has run twice on a workpiece, and every
workpiece is accounted for (in the cell, or dropped and said to be out of reach)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from imr import examples
from imr.cli import app
from imr.errors import UserError
from imr.goals import parse_goals
from imr.pipeline import RunResult, run
from imr.resume import original_goal_problems, resume_from
from imr.scene import Scene, load_scene
from imr.simulator.faults import (
    DROPPED,
    FaultAt,
    FaultKind,
    FaultPlan,
    parse_fault,
)
from imr.skills import SKILLS
from tests.resume_checks import FAST, Outcome, fault_and_resume, fault_points
from tests.strategies import random_cells


@pytest.fixture(scope="module")
def polishing() -> tuple[Scene, str]:  # the scene and its instruction
    scene = load_scene(examples.example_file("polishing", "scene.json"))
    return scene, examples.example_file("polishing", "instruction.txt").read_text()


def faulted(cell: tuple[Scene, str], spec: str, policy: str = "continue") -> RunResult:
    plan = FaultPlan((parse_fault(spec, SKILLS),))
    return run(*cell, replace(FAST, faults=plan, on_fault=policy))


def test_a_fault_spec_names_operation_skill_occurrence_and_kind() -> None:
    assert parse_fault("O4:move_by_path#3:dropped", SKILLS) == FaultAt(
        "O4", "move_by_path", 3, FaultKind.DROPPED
    )
    for bad, why in [
        ("O4", "OPERATION:SKILL"),
        ("O4:fly", "no skill"),
        ("O4:motion_plan:melt", "kind"),
    ]:
        with pytest.raises(UserError, match=why):
            parse_fault(bad, SKILLS)


def test_a_fault_stops_what_depends_on_it_and_records_the_state(
    polishing: tuple[Scene, str],
) -> None:
    result = faulted(polishing, "O5:polish_along")
    stop = result.stop
    assert stop is not None and stop.fault.kind == "device_error"
    assert stop.interrupted == "O5" and "O6" in stop.skipped  # W2's next transport waits
    assert "O7" in stop.completed  # W3's transport does not depend on O5: it ran on
    parts = stop.state["workpieces"]
    assert parts["W2"] == {"location": "Polishing table 1", "states": []}
    assert parts["W1"]["states"] == ["polished"]
    assert not result.ok and result.error is None


def test_the_stop_policy_starts_nothing_more(polishing: tuple[Scene, str]) -> None:
    stop = faulted(polishing, "O5:polish_along", policy="stop").stop
    assert stop is not None and "O7" in stop.skipped and "O7" not in stop.completed


def test_a_part_left_in_a_gripper_is_put_down_first(polishing: tuple[Scene, str]) -> None:
    scene = polishing[0]
    first = faulted(polishing, "O4:move_by_path#3:robot_stopped")
    assert first.stop is not None
    assert first.stop.state["robots"]["Robot 1"]["holding"] == "W2"
    goals = first.understood
    assert goals is not None
    resumed = resume_from(scene, goals, first.stop.model_dump(), FAST)
    assert [p.workpiece for p in resumed.point.put_downs] == ["W2"]
    assert resumed.run is not None
    assert resumed.run.ok, resumed.run.error
    assert resumed.execution.trace[0].operation == "put-down W2"
    assert original_goal_problems(goals, resumed.final_workpieces, set()) == []
    # W1 was finished before the fault: the resumed plan does not touch it again
    assert all(op.workpiece != "W1" for op in resumed.run.planned.plan.operations)  # type: ignore[union-attr]


def test_a_dropped_part_is_out_of_reach_and_the_rest_still_runs(
    polishing: tuple[Scene, str],
) -> None:
    scene = polishing[0]
    first = faulted(polishing, "O4:move_by_path#3")
    assert first.stop is not None and first.stop.fault.kind == "dropped"
    assert first.stop.state["workpieces"]["W2"]["location"] == DROPPED
    goals = first.understood
    assert goals is not None
    resumed = resume_from(scene, goals, first.stop.model_dump(), FAST)
    assert resumed.point.lost == ("W2",)
    assert len(resumed.point.unreachable) == 1 and "W2" in resumed.point.unreachable[0]
    assert resumed.run is not None and resumed.run.ok
    assert original_goal_problems(goals, resumed.final_workpieces, {"W2"}) == []


@settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(
    random_cells(),
    st.integers(0, 10**6),
    st.sampled_from([None, *FaultKind]),
    st.sampled_from(["continue", "stop"]),
)
def test_after_any_fault_resume_reaches_the_goal_without_doing_anything_twice(
    case: tuple[Scene, dict[str, Any]], where: int, kind: FaultKind | None, policy: str
) -> None:
    scene, data = case
    goals = parse_goals(data)
    clean = run(scene, "", replace(FAST, goals=goals))
    assume(clean.error is None)  # refusals are test_end_to_end's
    points = fault_points(clean, kind) or fault_points(clean, None)
    assume(bool(points))
    op, skill, occurrence = points[where % len(points)]
    outcome = Outcome()
    problems = fault_and_resume(scene, goals, FaultAt(op, skill, occurrence, kind), policy, outcome)
    assert problems == [], problems
    if kind is not None and points == fault_points(clean, kind):
        assert outcome.kind == kind.value
    event(f"fault {outcome.kind}, policy {policy}")


def test_the_command_line_stops_then_resumes_the_polishing_example(tmp_path: Path) -> None:
    runner = CliRunner()
    stopped = tmp_path / "stopped"
    first = runner.invoke(
        app, ["run", "--example", "polishing", "--fail", "O4:move_by_path#3:robot_stopped",
              "--out", str(stopped)],
    )  # fmt: skip
    assert first.exit_code == 5, first.output
    assert "fault: robot stopped at step 2, O4" in first.output
    assert "W2: in the gripper of Robot 1" in first.output
    assert (stopped / "fault.json").exists()
    assert "Fault and resume" in (stopped / "report.html").read_text()
    done = tmp_path / "done"
    second = runner.invoke(app, ["resume", str(stopped), "--out", str(done)])
    assert second.exit_code == 0, second.output
    assert "put down on Pallet first" in second.output
    assert "original goal: reached" in second.output
    page = (done / "report.html").read_text()
    assert "Resumed after a fault" in page and "robot stopped at step 2" in page


def test_bad_fault_options_and_a_run_without_a_fault_say_what_to_fix(tmp_path: Path) -> None:
    runner = CliRunner()
    bad = runner.invoke(app, ["run", "--example", "polishing", "--fail", "O4"])
    assert bad.exit_code == 1 and "OPERATION:SKILL" in bad.output
    clean = tmp_path / "clean"
    assert runner.invoke(app, ["run", "--example", "polishing", "--out", str(clean)]).exit_code == 0
    again = runner.invoke(app, ["resume", str(clean)])
    assert again.exit_code == 1 and "did not stop on a fault" in again.output


_JSON = st.recursive(
    st.none() | st.booleans() | st.integers(-3, 3) | st.sampled_from(["", "W9", "Nowhere"]),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner,
                                                                 max_size=3),
    max_leaves=6,
)  # fmt: skip


@pytest.fixture(scope="module")
def stopped_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("stopped")
    result = CliRunner().invoke(
        app, ["run", "--example", "polishing", "--fail", "O4:move_by_path#3:robot_stopped",
              "--out", str(folder)],
    )  # fmt: skip
    assert result.exit_code == 5, result.output
    return folder


def _paths(data: Any, at: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(data, dict):
        return [at, *(p for k, v in data.items() for p in _paths(v, (*at, k)))]
    if isinstance(data, list):
        return [at, *(p for i, v in enumerate(data) for p in _paths(v, (*at, i)))]
    return [at]


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.data())
def test_a_corrupted_run_folder_is_refused_in_words_or_resumed(
    stopped_run: Path, tmp_path_factory: pytest.TempPathFactory, data: st.DataObject
) -> None:
    import json
    import shutil

    record = json.loads((stopped_run / "fault.json").read_text())
    where = data.draw(st.sampled_from(_paths(record)[1:]))
    parent = record
    for key in where[:-1]:
        parent = parent[key]
    if data.draw(st.booleans()) and isinstance(parent, dict):
        del parent[where[-1]]
    else:
        parent[where[-1]] = data.draw(_JSON)
    folder = tmp_path_factory.mktemp("corrupt")
    shutil.copytree(stopped_run, folder, dirs_exist_ok=True)
    (folder / "fault.json").write_text(json.dumps(record))
    result = CliRunner().invoke(app, ["resume", str(folder)])
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        where, result.output, result.exception,
    )  # fmt: skip
    assert result.exit_code in (0, 1, 3, 5), (where, result.output)
