"""Goal specs: the model, its checks against a scene, the per-scene schema, compiling
goals into plans (and refusing what a cell cannot do), and what a plan means as goals."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings

from imr.bench.dataset import load_dataset
from imr.errors import GoalsError, ImrError
from imr.examples import example_file
from imr.goals import (
    GoalSpec,
    compile_goals,
    describe,
    goals_from_plan,
    goals_schema,
    parse_goals,
)
from imr.plan.effects import plan_effects
from imr.plan.models import TaskPlan
from imr.plan.validate import check_plan
from imr.planners.symbolic import SymbolicPlanner
from imr.scene import Scene, load_scene
from imr.scene.vocabulary import RESULT_STATE, OperationType
from tests.strategies import goal_cells

POLISHING = load_scene(example_file("polishing", "scene.json"))
DATASET = load_dataset()


def spec(*goals: dict[str, Any]) -> GoalSpec:
    return parse_goals({"goals": list(goals)})


def problems(scene: Scene, *goals: dict[str, Any]) -> list[str]:
    with pytest.raises(GoalsError) as caught:
        compile_goals(scene, spec(*goals))
    return [str(p) for p in caught.value.problems]


def ending(scene: Scene, plan: TaskPlan) -> dict[str, tuple[str | None, set[str]]]:
    """Each workpiece's last machine and its states, by following the plan by hand."""
    out: dict[str, tuple[str | None, set[str]]] = {}
    for w in scene.workpieces:
        where, states = scene.initial_location.get(w.id), {s.value for s in w.states}
        for entry in plan.precedence:
            if entry.workpiece != w.id:
                continue
            for oid in entry.operations:
                op = plan.operations_by_id[oid]
                if op.type is OperationType.TRANSPORT:
                    assert op.machine_1 == where, f"{oid} picks {w.id} where it is not"
                    where = op.machine_2
                else:
                    assert op.machine_1 == where, f"{oid} processes {w.id} where it is not"
                    states.add(RESULT_STATE[op.type].value)
        out[w.id] = (where, states)
    return out


# -- the model ---------------------------------------------------------------------------


def test_processes_may_be_bare_names() -> None:
    goals = spec({"workpiece": "W1", "processes": ["polish"], "destination": "Conveyor belt"})
    assert goals.goals[0].processes[0].type is OperationType.POLISH
    assert goals.goals[0].processes[0].machine is None


@pytest.mark.parametrize(
    ("goal", "message"),
    [
        ({"workpiece": "W1", "processes": ["transport"]}, "transport is not a process"),
        ({"workpiece": "W1", "processes": ["polish", "polish"]}, "polish is listed more than once"),
        ({"workpiece": "W1", "processes": ["polish"], "onto": "W2"}, "'onto' needs a weld"),
        ({"workpiece": "W1", "destination": "Conveyor belt", "colour": "red"}, "unknown field"),
    ],
)
def test_malformed_goals_are_refused_at_their_place(goal: dict[str, Any], message: str) -> None:
    with pytest.raises(GoalsError) as caught:
        parse_goals({"goals": [goal]}, "g.json")
    (line,) = caught.value.lines()
    assert line.startswith("g.json: goals[0]") and message in line


def test_a_bare_list_is_the_list_of_goals() -> None:
    assert parse_goals([{"workpiece": "W1", "stays": True}]).goals[0].stays


# -- checks against the scene ------------------------------------------------------------


@pytest.mark.parametrize(
    ("goal", "expected"),
    [
        (
            {"workpiece": "W9", "destination": "Conveyor belt"},
            "goals[0].workpiece: unknown workpiece 'W9'; the scene has W1, W2, W3",
        ),
        (
            {"workpiece": "W1", "destination": "Belt 2"},
            "goals[0].destination: unknown machine 'Belt 2'",
        ),
        (
            {"workpiece": "W1", "processes": [{"type": "polish", "machine": "Pallet"}]},
            "goals[0].processes[0].machine: 'Pallet' does not host polish; machines that do: "
            "'Polishing table 1'",
        ),
        (
            {"workpiece": "W1", "processes": ["weld"]},
            "goals[0].processes[0].type: no machine of the scene hosts weld",
        ),
        (
            {"workpiece": "W1", "stays": True, "destination": "Conveyor belt"},
            "goals[0].destination: W1 must stay on 'Pallet' ('stays')",
        ),
        (
            {"workpiece": "W1", "stays": True, "processes": ["polish"]},
            "goals[0].processes[0]: W1 must stay on 'Pallet', which does not host polish",
        ),
    ],
)
def test_goals_that_do_not_fit_the_scene_name_the_place(
    goal: dict[str, Any], expected: str
) -> None:
    assert any(p.startswith(expected) for p in problems(POLISHING, goal)), problems(POLISHING, goal)


def test_each_workpiece_has_one_entry() -> None:
    found = problems(POLISHING, {"workpiece": "W1", "stays": True}, {"workpiece": "W1"})
    assert found == [
        "goals[1].workpiece: W1 already has goals at goals[0]; give each workpiece one entry"
    ]


def joining_scene() -> tuple[Scene, str]:
    """A bench scene with a part that the scene mounts onto a base."""
    for scene in DATASET.scenes.values():
        for w in scene.workpieces:
            if w.assemble_onto:
                return scene, w.id
    raise AssertionError("no bench scene has assemble_onto")


def test_onto_must_be_the_scenes_base_and_a_base_is_not_assembled() -> None:
    scene, part = joining_scene()
    base = scene.workpieces_by_id[part].assemble_onto
    other = next(w.id for w in scene.workpieces if w.id not in (part, base))
    process = next(op.value for op in (OperationType.WELD, OperationType.ASSEMBLE)
                   if any(m.hosts(op) for m in scene.machines))  # fmt: skip
    found = problems(scene, {"workpiece": part, "processes": [process], "onto": other})
    assert found == [
        f"goals[0].onto: {part} cannot go onto {other!r}: the scene puts it onto {base!r}"
    ]
    if any(m.hosts(OperationType.ASSEMBLE) for m in scene.machines):
        found = problems(scene, {"workpiece": base, "processes": ["assemble"]})
        assert "give 'assemble' to the parts that go onto it" in found[0]


# -- compiling ---------------------------------------------------------------------------


def test_the_polishing_goals_compile_to_the_papers_nine_operations() -> None:
    goals = [{"workpiece": w, "processes": ["polish"], "destination": "Conveyor belt"}
             for w in ("W1", "W2", "W3")]  # fmt: skip
    compiled = compile_goals(POLISHING, spec(*goals))
    assert len(compiled.plan.operations) == 9
    assert not check_plan(POLISHING, compiled.plan, flexible=True)
    for w in ("W1", "W2", "W3"):
        assert ending(POLISHING, compiled.plan)[w] == ("Conveyor belt", {"polished"})


def test_a_workpiece_that_must_stay_refuses_a_goal_that_moves_it() -> None:
    scene, part = joining_scene()
    base = scene.workpieces_by_id[part].assemble_onto
    assert base is not None
    here = scene.initial_location[base]
    op = next(op for op in (OperationType.WELD, OperationType.ASSEMBLE)
              if any(m.hosts(op) for m in scene.machines))  # fmt: skip
    if scene.machines_by_id[here].hosts(op):
        compiled = compile_goals(
            scene,
            spec({"workpiece": part, "processes": [op.value]}, {"workpiece": base, "stays": True}),
        )
        assert ending(scene, compiled.plan)[base][0] == here
    else:
        found = problems(
            scene, {"workpiece": part, "processes": [op.value]}, {"workpiece": base, "stays": True}
        )
        assert found and found[0].startswith("goals[0]: ") and f"'{base}' must stay" in found[0]


def test_nothing_to_do_is_said_as_such() -> None:
    found = problems(POLISHING, {"workpiece": "W1", "destination": "Pallet"})
    assert found == ["goals: nothing to do: W1 is already on Pallet; no transport"]


def test_a_destination_no_robot_chain_reaches_is_refused_with_the_reason() -> None:
    data = POLISHING.model_dump(mode="json")
    data["machines"].append({"id": "Far bin", "kind": "bin"})
    scene = Scene.model_validate(data)
    found = problems(scene, {"workpiece": "W1", "destination": "Far bin"})
    assert found == [
        "goals[0]: no robot can bring 'W1' from 'Pallet' to 'Far bin': no robot with a gripper "
        "reaches both, and no chain of machines linked by such robots connects them"
    ]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(goal_cells())
def test_random_goals_compile_to_a_plan_that_reaches_them_or_are_refused(
    case: tuple[Scene, dict[str, Any]],
) -> None:
    scene, data = case
    goals = parse_goals(data)
    try:
        compiled = compile_goals(scene, goals)
    except GoalsError as exc:
        assert exc.problems and all(p.path.startswith("goals") for p in exc.problems)
        return
    assert not check_plan(scene, compiled.plan, flexible=True)
    end = ending(scene, compiled.plan)
    for goal in goals.goals:
        where, states = end[goal.workpiece]
        for p in goal.processes:
            assert RESULT_STATE[p.type].value in states
        if goal.destination:
            assert where == goal.destination
        if goal.stays:
            assert where == scene.initial_location[goal.workpiece]


# -- what a plan means -------------------------------------------------------------------


def understood_tasks() -> list[tuple[str, Scene, TaskPlan, GoalSpec]]:
    out = []
    for task in DATASET.tasks:
        scene = DATASET.scene_of(task)
        try:
            planned = SymbolicPlanner().plan(scene, task.instruction)
        except ImrError:
            continue
        assert planned.goals is not None
        out.append((task.id, scene, planned.plan, planned.goals))
    return out


def test_the_symbolic_planners_goals_compile_to_the_same_end_state() -> None:
    cases = understood_tasks()
    assert len(cases) >= 40
    for task, scene, plan, goals in cases:
        again = compile_goals(scene, goals).plan
        assert plan_effects(scene, again) == plan_effects(scene, plan), task


def test_goals_read_off_a_plan_list_every_workpiece() -> None:
    plan = TaskPlan.model_validate_json(example_file("polishing", "plan.json").read_text())
    goals = goals_from_plan(POLISHING, plan)
    assert [g.workpiece for g in goals.goals] == ["W1", "W2", "W3"]
    assert describe(POLISHING, goals) == [
        f"{w}: polish on Polishing table 1, then Conveyor belt" for w in ("W1", "W2", "W3")
    ]


def test_untouched_workpieces_are_said_to_stay_grouped_by_place() -> None:
    goals = SymbolicPlanner().plan(POLISHING, "Polish W1, then put it on the conveyor belt.").goals
    assert goals is not None
    assert describe(POLISHING, goals) == [
        "W1: polish, then Conveyor belt",
        "W2, W3: stay on Pallet",
    ]


# -- the schema --------------------------------------------------------------------------


def test_the_schema_for_a_scene_lists_only_its_ids() -> None:
    schema = goals_schema(POLISHING, for_model=True)
    goal = schema["$defs"]["WorkpieceGoal"]["properties"]
    assert goal["workpiece"]["enum"] == ["W1", "W2", "W3"]
    destinations = next(b for b in goal["destination"]["anyOf"] if b.get("type") == "string")
    assert destinations["enum"] == ["Pallet", "Polishing table 1", "Conveyor belt"]
    process = schema["$defs"]["ProcessGoal"]["properties"]
    assert process["type"]["enum"] == ["polish"]
    machines = next(b for b in process["machine"]["anyOf"] if b.get("type") == "string")
    assert machines["enum"] == ["Polishing table 1"]
    assert goal["onto"]["anyOf"] == [{"type": "null"}]  # nothing is joined in this cell
    assert list(schema["properties"]) == ["reasoning", "goals"]
    assert schema["$defs"]["WorkpieceGoal"]["required"] == list(goal)  # a model decides each
    assert goals_schema(POLISHING)["$defs"]["WorkpieceGoal"]["required"] == ["workpiece"]
    assert "enum" not in str(goals_schema()["$defs"]["WorkpieceGoal"]["properties"]["workpiece"])


def test_a_machine_filled_by_parts_that_never_leave_is_refused_when_planning() -> None:
    """Found by the end-to-end soak: W1 fills the one-place welding table for the whole
    plan, so no schedule can bring W2 there; refused in words, not as 'no schedule'."""
    scene = Scene.model_validate(
        {
            "robots": [
                {
                    "id": "R1",
                    "devices": ["handheld_camera", "magnetic_gripper", "welding_gun"],
                    "workspace": ["Pallet", "Table B"],
                }
            ],
            "machines": [
                {"id": "Pallet", "kind": "pallet", "workpieces": ["W2"]},
                {
                    "id": "Table B",
                    "kind": "welding_table",
                    "operations": ["transport", "weld"],
                    "capacity": 1,
                    "workpieces": ["W1"],
                },
            ],
            "workpieces": [{"id": "W1", "type": "plate"}, {"id": "W2", "type": "plate"}],
        }
    )
    found = problems(scene, {"workpiece": "W2", "processes": ["weld"], "destination": "Pallet"})
    assert found == [
        "goals: 'Table B' holds 1 workpiece, and W1 never leaves it in this plan, so W2 cannot "
        "be brought there; say where W1 goes first, or use another machine"
    ]
    compiled = compile_goals(
        scene,
        spec(
            {"workpiece": "W2", "processes": ["weld"], "destination": "Pallet"},
            {"workpiece": "W1", "destination": "Pallet"},
        ),
    )
    assert ending(scene, compiled.plan)["W2"] == ("Pallet", {"welded"})
