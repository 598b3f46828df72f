"""Programs P: the model renders to a module and parses back; the deterministic generator
builds programs that run (Exe = 1) and do what the plan says (GCR = 1) without a model."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from imr.errors import ProgramFormatError
from imr.examples import example_file
from imr.execution import execute
from imr.graph import build_graph
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.plan import TaskPlan, load_plan
from imr.plan.effects import plan_effects
from imr.process_tree import default_tree
from imr.program_examples import ProgramExample, load_examples
from imr.programs import generate_program, parse_program, render_program
from imr.scene import Scene, load_scene
from imr.solvers import solve
from tests.conftest import DATA, polishing_with


@pytest.fixture(scope="module")
def cell() -> tuple[Scene, TaskPlan, ScheduleGraph]:
    scene = load_scene(example_file("polishing", "scene.json"))
    plan = load_plan(example_file("polishing", "plan.json"), scene)
    graph = build_graph(scene, plan)
    result = solve(graph, "fifo")
    assert result.schedule is not None
    return scene, plan, orient(graph, result.schedule)


def test_the_generated_program_has_the_papers_shape(
    cell: tuple[Scene, TaskPlan, ScheduleGraph],
) -> None:
    scene, plan, f = cell
    program = generate_program(scene, plan, f.schedule.allocation, default_tree())
    # Robot 1 photographs by hand, Robot 3 with the table's camera: two transport branches.
    assert [e.name for e in program.execution_functions] == [
        "transport_1",
        "polish_1",
        "transport_2",
    ]
    assert program.execution_functions[0].path == [2, 3, 4, 6, 16]
    assert [w.target for w in program.wrappers[:3]] == ["transport_1", "polish_1", "transport_2"]
    source = render_program(program)
    assert 'operation1("Transport", "W1", "Pallet", "Polishing table 1", "Robot 1")' in source
    assert 'operation2("Polish", "W1", "Polishing table 1", None, "Robot 2")' in source
    assert "    # Start -> Node 2 -> Node 3 -> Node 4 -> Node 6 -> Node 16 -> End." in source
    assert "    # Node 8. Detect the workpiece boundary" in source


def test_render_then_parse_gives_the_same_program(
    cell: tuple[Scene, TaskPlan, ScheduleGraph],
) -> None:
    scene, plan, f = cell
    program = generate_program(scene, plan, f.schedule.allocation, default_tree())
    assert parse_program(render_program(program)) == program


def test_the_deterministic_program_runs_and_reaches_the_plans_goal(
    cell: tuple[Scene, TaskPlan, ScheduleGraph],
) -> None:
    scene, plan, f = cell
    source = render_program(generate_program(scene, plan, f.schedule.allocation, default_tree()))
    result = execute(scene, f, source)
    assert result.executable, result.error
    assert result.status == plan_effects(scene, plan)
    assert len(result.status) == 6


def test_the_handwritten_example_parses_into_the_same_shape() -> None:
    program = parse_program(example_file("polishing", "program.py").read_text())
    assert len(program.execution_functions) == 3
    assert len(program.wrappers) == len(program.calls) == 9
    assert program.calls[1].machine_2 is None


WRAPPER_DOING_MORE = """\
def t(w, a, b, r):
    pass


def operation1(o, w, a, b, r):
    x = 1
    t(w, a, b, r)


operation1("Transport", "W1", "A", "B", "R")
"""


@pytest.mark.parametrize(
    ("source", "message"),
    [
        ("def f(:\n", "line 1: syntax error"),
        (
            "x = 1\nfor i in range(3):\n    pass\n",
            "line 2: top-level code must be function definitions or calls",
        ),
        (
            'operation1("Transport", "W1")\n',
            "line 1: a function call needs a name and five literal",
        ),
        ('operation1("Transport", "W1", "A", "B", "R")\n', "operation1: is called but not defined"),
        (
            WRAPPER_DOING_MORE,
            "line 5: wrapper 'operation1' must only call one execution function",
        ),
        (
            "def operation1(o, w, a, b, r):\n    nothing(w)\n\n"
            'operation1("Transport", "W1", "A", "B", "R")\n',
            "operation1: calls 'nothing', which is not an execution function",
        ),
    ],
)
def test_malformed_programs_are_reported_with_their_place(source: str, message: str) -> None:
    with pytest.raises(ProgramFormatError) as info:
        parse_program(source)
    assert any(str(p).startswith(message) for p in info.value.problems), info.value.problems


CASES = sorted(p.parent for p in (DATA / "programs").glob("*/expected_status.json"))


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_deterministic_program_reaches_each_cases_expected_status(case: Path) -> None:
    """Exe = 1 and GCR = 1 without any model, for every hand-made case in tests/data: each
    operation type, both cameras, both grippers, both assembly tools."""
    scene = load_scene(case / "scene.json")
    plan = load_plan(case / "plan.json", scene)
    graph = build_graph(scene, plan)
    result = solve(graph, "fifo")
    assert result.schedule is not None
    f = orient(graph, result.schedule)
    source = render_program(generate_program(scene, plan, f.schedule.allocation, default_tree()))
    run = execute(scene, f, source)
    assert run.executable, run.error
    assert sorted(run.status) == sorted(json.loads((case / "expected_status.json").read_text()))


def test_there_are_cases_for_every_operation_type() -> None:
    kinds = set()
    for case in CASES:
        scene = load_scene(case / "scene.json")
        kinds |= {op.type.value for op in load_plan(case / "plan.json", scene).operations}
    assert kinds == {"transport", "polish", "weld", "bevel", "assemble"}


EXAMPLES = load_examples()


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.name for e in EXAMPLES])
def test_the_deterministic_program_reaches_each_program_examples_effects(
    example: ProgramExample,
) -> None:
    graph = build_graph(example.scene, example.plan)
    result = solve(graph, "cpsat")
    assert result.schedule is not None
    f = orient(graph, result.schedule)
    source = render_program(
        generate_program(example.scene, example.plan, f.schedule.allocation, default_tree())
    )
    run = execute(example.scene, f, source)
    assert run.executable, run.error
    assert run.status == plan_effects(example.scene, example.plan)


def test_a_long_plan_gets_the_compact_program_and_it_runs_to_the_goal() -> None:
    """Past COMPACT_FROM operations, one wrapper per execution function and one short
    call per operation: the program grows by a row per operation, and still runs."""
    from imr.programs.deterministic import COMPACT_FROM

    scene, plan = polishing_with(COMPACT_FROM // 3 + 10)
    assert len(plan.operations) > COMPACT_FROM
    schedule = solve(build_graph(scene, plan), "fifo").schedule
    assert schedule is not None
    program = generate_program(scene, plan, schedule.allocation, default_tree())
    assert len(program.wrappers) == len(program.execution_functions)
    assert len(program.calls) == len(plan.operations)
    source = render_program(program)
    small_scene, small_plan = polishing_with(3)
    small_schedule = solve(build_graph(small_scene, small_plan), "fifo").schedule
    assert small_schedule is not None
    small = generate_program(small_scene, small_plan, small_schedule.allocation, default_tree())
    per_call = (len(source) - len(render_program(small))) / (len(plan.operations) - 9)
    assert per_call < 100, per_call
    result = execute(scene, orient(build_graph(scene, plan), schedule), source)
    assert result.executable, result.error
    assert set(plan_effects(scene, plan)) <= set(result.status)
