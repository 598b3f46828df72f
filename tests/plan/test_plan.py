"""Plan validation against the polishing scene: tests/data/bad_plans, flexibility, properties.

Each `bad_plans/NAME.json` has a hand-written `NAME.expected` with the lines that
`imr validate tests/data/polishing_scene.json --plan tests/data/bad_plans/NAME.json` prints
on stderr (see tests/data/README.md).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from imr import examples
from imr.errors import PlanError
from imr.examples.generate import LineSpec, generate_line
from imr.plan import TaskPlan, capable_robots, load_plan, parse_plan, why_robot_cannot
from imr.scene import Scene, load_scene
from imr.scene.vocabulary import OperationType
from tests.conftest import DATA

ROOT = DATA.parent.parent
BAD_PLANS = DATA / "bad_plans"
CASES = sorted(p.name for p in BAD_PLANS.glob("*.json"))
SCENE = load_scene(DATA / "polishing_scene.json")
PLAN = json.loads(examples.example_file("polishing", "plan.json").read_text())


def expected_problems(json_file: Path) -> list[str]:
    prefix = f"error: {json_file.relative_to(ROOT).as_posix()}: "
    lines = json_file.with_suffix(".expected").read_text(encoding="utf-8").splitlines()
    assert all(line.startswith(prefix) for line in lines), f"every line starts with {prefix!r}"
    return [line.removeprefix(prefix) for line in lines]


def problems_of(data: Any, scene: Scene = SCENE, *, flexible: bool = False) -> list[str]:
    try:
        parse_plan(data, scene, "p.json", flexible=flexible)
    except PlanError as exc:
        return [str(p) for p in exc.problems]
    return []


# -- the data files ----------------------------------------------------------------------------


def test_there_are_enough_bad_plans() -> None:
    assert len(CASES) >= 12


def test_every_bad_plan_has_an_expected_file_and_vice_versa() -> None:
    assert {p.stem for p in BAD_PLANS.glob("*.json")} == {
        p.stem for p in BAD_PLANS.glob("*.expected")
    }


def test_the_test_scene_is_the_bundled_example() -> None:
    bundled = load_scene(examples.example_file("polishing", "scene.json"))
    assert bundled == SCENE, "bad plans are written against the example; refresh the copy"


@pytest.mark.parametrize("name", CASES)
def test_bad_plan_problems(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    path = Path("tests/data/bad_plans") / name
    expected = expected_problems(ROOT / path)
    assert expected
    with pytest.raises(PlanError) as info:
        load_plan(path, SCENE)
    assert info.value.source == str(path)
    assert [str(p) for p in info.value.problems] == expected


# -- good plans and flexibility ----------------------------------------------------------------


def test_bundled_plan_is_valid() -> None:
    plan = load_plan(examples.example_file("polishing", "plan.json"), SCENE)
    assert [op.id for op in plan.operations] == [f"O{i}" for i in range(1, 10)]
    assert plan.robot_of["O2"] == "Robot 2"
    assert plan.operations_by_id["O3"].machines == ("Polishing table 1", "Conveyor belt")


def unallocated(i: int) -> str:
    """The problem for operations[i] of the example plan when it has no allocation: loads
    (O1, O4, O7) only Robot 1 can do, polishes Robot 2, unloads Robot 3."""
    robot = {0: "Robot 1", 1: "Robot 2", 2: "Robot 3"}[i % 3]
    return (
        f"operations[{i}]: operation 'O{i + 1}' is allocated to no robot "
        f"(robots that can: {robot!r})"
    )


def test_a_plan_without_allocations_needs_flexible() -> None:
    data = {k: v for k, v in PLAN.items() if k != "allocations"}
    assert problems_of(data, flexible=True) == []
    assert problems_of(data) == [unallocated(i) for i in range(9)]
    assert load_plan(BAD_PLANS / "no_allocations.json", SCENE, flexible=True).allocations == []


def test_flexible_plans_may_allocate_some_operations() -> None:
    data = copy.deepcopy(PLAN)
    data["allocations"] = data["allocations"][:4]
    assert problems_of(data, flexible=True) == []
    assert len(problems_of(data)) == 5


def test_flexible_still_checks_the_allocations_given() -> None:
    data = copy.deepcopy(PLAN)
    data["allocations"] = [{"operation": "O2", "robot": "Robot 1"}]
    assert problems_of(data, flexible=True) == [
        "allocations[0]: O2: 'Robot 1' carries no polishing_tool, which polish needs; "
        "robots that can: 'Robot 2'"
    ]


def test_flexible_reports_operations_no_robot_can_do() -> None:
    data = copy.deepcopy(PLAN)
    del data["allocations"]
    # A transport straight from the pallet to the belt: no robot reaches both.
    data["operations"][0]["machine_2"] = "Conveyor belt"
    problems = problems_of(data, flexible=True)
    assert problems[0] == "operations[0]: no robot of the scene can do 'O1'"


def test_capable_robots_and_reasons() -> None:
    plan = TaskPlan.model_validate(PLAN)
    ops = plan.operations_by_id
    assert capable_robots(SCENE, ops["O1"]) == ["Robot 1"]
    assert capable_robots(SCENE, ops["O2"]) == ["Robot 2"]
    assert capable_robots(SCENE, ops["O3"]) == ["Robot 3"]
    robot_1 = SCENE.robots_by_id["Robot 1"]
    assert why_robot_cannot(robot_1, ops["O1"], SCENE) is None
    assert why_robot_cannot(robot_1, ops["O2"], SCENE) == (
        "'Robot 1' carries no polishing_tool, which polish needs"
    )


def test_operation_defaults() -> None:
    plan = TaskPlan.model_validate(PLAN)
    assert {op.duration for op in plan.operations} == {1}
    assert plan.operations_by_id["O2"].machine_2 is None


def test_plan_schema_forbids_additional_properties() -> None:
    schema = TaskPlan.model_json_schema()
    assert schema["additionalProperties"] is False
    for name in ("Operation", "Allocation", "Precedence"):
        assert schema["$defs"][name]["additionalProperties"] is False, name
    assert set(schema["$defs"]["OperationType"]["enum"]) == {t.value for t in OperationType}


# -- properties --------------------------------------------------------------------------------


def _walk(scene: Scene, plan: dict[str, Any]) -> list[str]:
    """Independent oracle: the paths where an operation does not find its workpiece."""
    ops = {op["id"]: op for op in plan["operations"]}
    bad = []
    for i, entry in enumerate(plan["precedence"]):
        where = scene.initial_location[entry["workpiece"]]
        for j, oid in enumerate(entry["operations"]):
            op = ops[oid]
            if op["machine_1"] != where:
                bad.append(f"precedence[{i}].operations[{j}]")
            where = op.get("machine_2") or where
    return bad


@st.composite
def permuted_line(draw: st.DrawFn) -> tuple[Scene, dict[str, Any], bool]:
    spec = LineSpec(
        workpieces=draw(st.integers(1, 4)),
        stations=draw(st.integers(1, 4)),
        seed=draw(st.integers(0, 10_000)),
    )
    scene, plan = generate_line(spec)
    data = plan.model_dump(mode="json")
    identity = True
    for entry in data["precedence"]:
        order = draw(st.permutations(entry["operations"]))
        identity = identity and order == entry["operations"]
        entry["operations"] = order
    return scene, data, identity


@settings(max_examples=80, deadline=None)
@given(case=permuted_line())
def test_reordering_a_sequence_breaks_it_exactly_where_the_workpiece_is_not(
    case: tuple[Scene, dict[str, Any], bool],
) -> None:
    """Each generated workpiece visits every machine at most once, so its order is the only
    one in which every operation finds it; any other order is reported, exactly at the
    operations that do not find it."""
    scene, data, identity = case
    problems = problems_of(data, scene)
    assert (problems == []) == identity
    assert [p.split(":")[0] for p in problems] == _walk(scene, data)
    assert all("at that point" in p for p in problems)


@settings(max_examples=30, deadline=None)
@given(drop=st.sets(st.integers(0, 8), min_size=1))
def test_dropping_allocations_names_each_unallocated_operation(drop: set[int]) -> None:
    data = copy.deepcopy(PLAN)
    data["allocations"] = [a for i, a in enumerate(data["allocations"]) if i not in drop]
    assert problems_of(data) == [unallocated(i) for i in sorted(drop)]
    assert problems_of(data, flexible=True) == []
