"""Running robot programs: hand-written correct programs and one broken program per
precondition (tests/data/programs, see its README), plus the engine's behaviour.

Every `execute` starts a sandbox process (about half a second), so all the executions
this module needs are started at once, on a thread pool, by the module-scoped `runs`
fixture; each test then waits only for the result it reads.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from imr import examples
from imr.cli import app
from imr.execution import ErrorKind, ExecutionResult, execute
from imr.graph import DisjunctiveGraph, build_graph
from imr.graph.checker import check_schedule
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.graph.schedules import Schedule, Slot
from imr.plan import TaskPlan, load_plan
from imr.sandbox import check_program
from imr.scene import Scene, load_scene
from imr.scene.vocabulary import OperationType
from imr.skills import SKILLS
from imr.solvers import solve
from tests.conftest import DATA

ROOT = DATA.parent.parent
PROGRAMS = DATA / "programs"
CASES = sorted(p.name for p in PROGRAMS.iterdir() if (p / "scene.json").is_file())
MANIFEST: list[dict[str, Any]] = json.loads((PROGRAMS / "broken" / "cases.json").read_text())
MARKER = "# <- error"


def entry_id(entry: dict[str, Any]) -> str:
    program = Path(entry["program"])
    return program.stem if program.parent.name == "broken" else f"{entry['case']}__hand_schedule"


ENTRIES = {entry_id(e): e for e in MANIFEST}
SCHEDULED = [k for k, e in ENTRIES.items() if "schedule" in e]


# -- running ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    scene: Scene
    plan: TaskPlan
    graph: DisjunctiveGraph


def load_case(case: str) -> Case:
    folder = PROGRAMS / case
    scene = load_scene(folder / "scene.json")
    plan = load_plan(folder / "plan.json", scene)
    return Case(scene, plan, build_graph(scene, plan))


def hand_schedule(entry: dict[str, Any]) -> Schedule:
    return Schedule.of(
        [Slot(s["operation"], s["start"], s["end"], s["robot"]) for s in entry["schedule"]]
    )


def schedule_graph(case: Case, entry: dict[str, Any] | None = None) -> ScheduleGraph:
    """F from the FIFO schedule or, for a manifest entry that has one, from its hand-made
    schedule, less the arc kinds it drops."""
    if entry is None or "schedule" not in entry:
        schedule = solve(case.graph, "fifo").schedule
        assert schedule is not None
        return orient(case.graph, schedule)
    f = orient(case.graph, hand_schedule(entry))
    dropped = set(entry["drop_arcs"])
    return ScheduleGraph(f.graph, f.schedule, tuple(a for a in f.arcs if a.kind not in dropped))


def run_program(case: str, program: Path, entry: dict[str, Any] | None = None) -> ExecutionResult:
    loaded = load_case(case)
    return execute(loaded.scene, schedule_graph(loaded, entry), program.read_text())


def run_example(name: str) -> ExecutionResult:
    scene = load_scene(examples.example_file(name, "scene.json"))
    graph = build_graph(scene, load_plan(examples.example_file(name, "plan.json"), scene))
    schedule = solve(graph, "fifo").schedule
    assert schedule is not None
    source = examples.example_file(name, "program.py").read_text()
    return execute(scene, orient(graph, schedule), source)


ENGINE = {
    "keeps_w1": ("single_robot_polish_bevel", "single_robot_polish_bevel__keeps_w1.py"),
    "looks_only": ("weld_with_mate", "weld_with_mate__looks_only.py"),
    "prints": ("weld_with_mate", "weld_with_mate__prints.py"),
}


@pytest.fixture(scope="module")
def runs() -> Iterator[dict[str, Future[ExecutionResult]]]:
    """Every execution of this module, started at once; keys are `case:NAME`,
    `broken:ID`, `engine:NAME` and `example:NAME`."""
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
        futures: dict[str, Future[ExecutionResult]] = {}
        for case in CASES:
            futures[f"case:{case}"] = pool.submit(run_program, case, PROGRAMS / case / "program.py")
        for key, entry in ENTRIES.items():
            program = PROGRAMS / entry["program"]
            futures[f"broken:{key}"] = pool.submit(run_program, entry["case"], program, entry)
        for key, (case, name) in ENGINE.items():
            futures[f"engine:{key}"] = pool.submit(run_program, case, PROGRAMS / "engine" / name)
        futures["example:polishing"] = pool.submit(run_example, "polishing")
        yield futures
        for future in futures.values():
            future.cancel()


# -- the data themselves ----------------------------------------------------------------------


@pytest.fixture
def cli(monkeypatch: pytest.MonkeyPatch) -> CliRunner:
    monkeypatch.chdir(ROOT)
    return CliRunner()


@pytest.mark.parametrize("case", CASES)
def test_case_scene_and_plan_pass_imr_validate(cli: CliRunner, case: str) -> None:
    folder = f"tests/data/programs/{case}"
    result = cli.invoke(app, ["validate", f"{folder}/scene.json", "--plan", f"{folder}/plan.json"])
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    lines = result.stdout.splitlines()
    assert [line.split(":")[0] for line in lines] == ["ok", "ok"]


def all_programs() -> list[Path]:
    return sorted(PROGRAMS.glob("**/*.py"))


@pytest.mark.parametrize("program", all_programs(), ids=lambda p: str(p.relative_to(PROGRAMS)))
def test_programs_pass_the_static_check_unless_meant_to_fail_it(program: Path) -> None:
    meant = {e["program"] for e in MANIFEST if e["kind"] == "static"}
    violations = check_program(program.read_text(), SKILLS)
    if str(program.relative_to(PROGRAMS)) in meant:
        assert violations
    else:
        assert violations == [], [str(v) for v in violations]


def test_manifest_lists_every_broken_program_once() -> None:
    listed = [e["program"] for e in MANIFEST if e["program"].startswith("broken/")]
    on_disk = sorted(f"broken/{p.name}" for p in (PROGRAMS / "broken").glob("*.py"))
    assert sorted(listed) == on_disk
    assert len(set(listed)) == len(listed)
    for entry in MANIFEST:
        assert entry["case"] in CASES
        assert ErrorKind(entry["kind"]) is not ErrorKind.SKILL or entry["skill"] in SKILLS
        name = Path(entry["program"]).name
        assert "__" not in name or name.startswith(entry["case"] + "__")


def test_the_cases_cover_the_issue(runs: dict[str, Future[ExecutionResult]]) -> None:
    """All five operation types, both grippers, both assembly tools, handheld and mounted
    photographs, a weld onto a mate, one single-robot cell and one multi-robot cell with a
    machine that holds fewer workpieces than pass through it."""
    loaded = {case: load_case(case) for case in CASES}
    types = {op.type for c in loaded.values() for op in c.plan.operations}
    assert types == set(OperationType)
    details = [
        entry.detail
        for case in CASES
        for entry in runs[f"case:{case}"].result().trace
        if entry.skill == "control_device"
    ]
    for device in ("magnetic_gripper", "vacuum_gripper", "screwdriver", "assembly_tool"):
        assert any(d.startswith(device) for d in details), device
    assert any(d.startswith("handheld camera photographs") for d in details)
    assert any(d.startswith("mounted camera photographs") for d in details)
    assert any(
        op.type is OperationType.WELD and c.scene.workpieces_by_id[op.workpiece].assemble_onto
        for c in loaded.values()
        for op in c.plan.operations
    )
    assert any(len(c.scene.robots) == 1 for c in loaded.values())

    def capacity_limited(c: Case) -> bool:
        for m in c.scene.machines:
            arrivals = sum(op.machine_2 == m.id for op in c.plan.operations)
            if m.capacity is not None and arrivals > m.capacity:
                return True
        return False

    assert any(len(c.scene.robots) > 1 and capacity_limited(c) for c in loaded.values())


# -- correct programs -------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES)
def test_correct_program_runs_and_gives_the_expected_status(
    runs: dict[str, Future[ExecutionResult]], case: str
) -> None:
    result = runs[f"case:{case}"].result()
    assert result.error is None, result.error
    assert result.executable
    expected = json.loads((PROGRAMS / case / "expected_status.json").read_text())
    assert sorted(result.status) == sorted(expected)


# -- broken programs --------------------------------------------------------------------------


def expected_line(entry: dict[str, Any], source: str) -> int | None:
    """The manifest's `line_of` text or `line`, else the line marked `# <- error`."""
    lines = source.splitlines()
    if "line_of" in entry:
        found = [i + 1 for i, text in enumerate(lines) if entry["line_of"] in text]
        assert len(found) == 1, f"{entry['line_of']!r} is on lines {found}"
        return found[0]
    if "line" in entry:
        line: int | None = entry["line"]
        return line
    marked = [i + 1 for i, text in enumerate(lines) if MARKER in text]
    assert len(marked) == 1, f"{entry['program']} marks lines {marked}"
    return marked[0]


@pytest.mark.parametrize("key", list(ENTRIES))
def test_broken_program_fails_with_the_expected_error(
    runs: dict[str, Future[ExecutionResult]], key: str
) -> None:
    entry = ENTRIES[key]
    source = (PROGRAMS / entry["program"]).read_text()
    result = runs[f"broken:{key}"].result()
    assert not result.executable
    error = result.error
    assert error is not None, f"it ran; status {result.status}"
    assert (error.kind.value, error.skill, error.operation) == (
        entry["kind"],
        entry["skill"],
        entry["operation"],
    ), error.sentence()
    assert error.line == expected_line(entry, source), error.sentence()
    for part in entry["message_contains"]:
        assert part in error.message
    for part in entry.get("message_not_contains", []):
        assert part not in error.message
    if entry["operation"] is not None and entry["kind"] != "structure":
        plan = load_case(entry["case"]).plan
        assert error.robot == plan.robot_of[entry["operation"]]
        assert error.step is not None and error.step >= 1


@pytest.mark.parametrize("key", SCHEDULED)
def test_hand_made_schedule_is_one_the_checker_rejects(key: str) -> None:
    entry = ENTRIES[key]
    violations = check_schedule(load_case(entry["case"]).graph, hand_schedule(entry))
    assert violations
    assert all(entry["checker_says"] in v for v in violations), violations


# -- the engine -------------------------------------------------------------------------------


def test_trace_of_the_polishing_example_starts_with_robot_1_photographing_the_pallet(
    runs: dict[str, Future[ExecutionResult]],
) -> None:
    result = runs["example:polishing"].result()
    assert result.executable and result.steps == 6
    first = [(e.step, e.operation, e.robot, e.skill, e.line, e.detail) for e in result.trace[:6]]
    assert first == [
        (1, "O1", "Robot 1", "convert_to_robot", 9, "Photo_Point of 'Pallet'"),
        (1, "O1", "Robot 1", "motion_plan", 10, "from home to Photo_Point of 'Pallet'"),
        (1, "O1", "Robot 1", "move_by_path", 11, "to Photo_Point of 'Pallet'"),
        (
            1,
            "O1",
            "Robot 1",
            "control_device",
            12,
            "handheld camera photographs 'Pallet': W1, W2, W3",
        ),
        (1, "O1", "Robot 1", "detect_object", 14, "W1 on 'Pallet'"),
        (1, "O1", "Robot 1", "compute_picking", 16, "picking point of W1 on 'Pallet'"),
    ]
    last = result.trace[-1]
    assert (last.step, last.operation, last.robot, last.skill) == (
        6,
        "O9",
        "Robot 3",
        "move_by_path",
    )


def test_status_of_a_program_that_changes_nothing_is_empty(
    runs: dict[str, Future[ExecutionResult]],
) -> None:
    result = runs["engine:looks_only"].result()
    assert result.executable and result.error is None
    assert result.status == []
    assert [e.skill for e in result.trace].count("control_device") == 4


def test_final_state_shows_where_workpieces_ended(
    runs: dict[str, Future[ExecutionResult]],
) -> None:
    welded = runs["case:weld_with_mate"].result().final_state
    assert welded["workpieces"] == {
        "W1": {"location": "Welding table", "states": ["welded"]},
        "W2": {"location": "Welding table", "states": []},
        "W3": {"location": "Welding jig", "states": ["welded"]},
    }
    assert {r: s["place"] for r, s in welded["robots"].items()} == {
        "Robot 1": "home",
        "Robot 2": "home",
    }
    kept = runs["engine:keeps_w1"].result()
    assert kept.executable
    assert kept.final_state["workpieces"]["W1"] == {
        "location": "robot:Robot 1",
        "states": ["beveled", "polished"],
    }
    assert kept.final_state["workpieces"]["W2"] == {"location": "Pallet", "states": []}
    assert kept.final_state["robots"]["Robot 1"]["holding"] == "W1"


def test_status_says_a_workpiece_left_in_a_gripper_is_held_by_the_robot(
    runs: dict[str, Future[ExecutionResult]],
) -> None:
    # docs/skills.md: the new position is `held by Robot 1` when a program ends with the
    # workpiece still in a gripper (as `W1 at Conveyor belt` says the new position).
    result = runs["engine:keeps_w1"].result()
    assert sorted(result.status) == sorted(
        ["W1 held by Robot 1", "W1 is polished", "W1 is beveled"]
    )


def test_print_output_is_captured_in_operation_order(
    runs: dict[str, Future[ExecutionResult]],
) -> None:
    result = runs["engine:prints"].result()
    assert result.executable
    assert result.output == (
        "Robot 1: Transport W2 on Pallet\n"
        "Robot 2: Weld W3 on Welding jig\n"
        "Robot 1: Transport W1 on Pallet\n"
        "Robot 2: Weld W1 on Welding table\n"
    )
    assert result.status == []


# -- imr execute ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["--example", "polishing"],
        [
            f"tests/data/programs/single_robot_polish_bevel/{n}"
            for n in ("scene.json", "plan.json", "program.py")
        ],
    ],
    ids=["example", "files"],
)
def test_imr_execute_a_good_program_exits_0(cli: CliRunner, args: list[str]) -> None:
    result = cli.invoke(app, ["execute", *args])
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    assert "executable: yes" in result.stdout
    assert "Traceback" not in result.output


@pytest.mark.parametrize(
    "key",
    ["single_robot_polish_bevel__magnetic_gripper_not_carried", "polish_capacity_one__name_error"],
)
def test_imr_execute_a_bad_program_exits_1_with_one_error_line(cli: CliRunner, key: str) -> None:
    entry = ENTRIES[key]
    folder = f"tests/data/programs/{entry['case']}"
    program = f"tests/data/programs/{entry['program']}"
    result = cli.invoke(app, ["execute", f"{folder}/scene.json", f"{folder}/plan.json", program])
    assert result.exit_code == 1
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"error: {program}: {entry['kind']} error (line ")
    assert all(part in lines[0] for part in entry["message_contains"])
    assert "executable: no" in result.stdout
