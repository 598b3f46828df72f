"""Cells without cameras: taught pick points and taught paths in the scene, the process
tree's branches and skills for them, and one notion of what a robot can do, shared by
plan validation, routing and both solvers' choice of robots."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from imr.errors import BranchError, InstructionError
from imr.graph import build_graph
from imr.plan import TaskPlan, capable_robots, why_robot_cannot
from imr.plan.models import Operation
from imr.planners.symbolic import SymbolicPlanner
from imr.process_tree import default_tree
from imr.process_tree.conditions import Context
from imr.process_tree.select import choose_branch
from imr.scene import Scene, check_scene
from imr.scene.vocabulary import REQUIRED_DEVICES, Device, OperationType
from imr.simulator.world import SkillError, World
from imr.skills.perception import taught_path, taught_point
from imr.solvers import SolverOptions, solve

DEVICES = [d.value for d in Device]


def cell(robots: list[dict[str, Any]], **machine: Any) -> Scene:
    """A pallet (with W1), a table hosting every process, and a belt."""
    return Scene.model_validate(
        {
            "robots": robots,
            "machines": [
                {"id": "Pallet", "kind": "pallet", "workpieces": ["W1"], **machine},
                {
                    "id": "Table",
                    "kind": "other",
                    "operations": ["transport", "polish", "weld", "bevel", "assemble"],
                    "capacity": 2,
                    **machine,
                },
                {"id": "Belt", "kind": "conveyor_belt"},
            ],
            "workpieces": [
                {"id": "W1", "type": "plate", "assemble_onto": "W2"},
                {"id": "W2", "type": "base", "location": "Table"},
            ],
        }
    )


ALL = ["Pallet", "Table", "Belt"]


@settings(max_examples=300, deadline=None)
@given(
    devices=st.lists(st.sampled_from(DEVICES), unique=True),
    mounted=st.booleans(),
    taught_pick=st.booleans(),
    taught=st.lists(st.sampled_from(["polish", "weld", "bevel", "assemble"]), unique=True),
    kind=st.sampled_from(list(OperationType)),
)
def test_a_robot_is_capable_exactly_when_a_branch_of_the_tree_fits(
    devices: list[str], mounted: bool, taught_pick: bool, taught: list[str], kind: OperationType
) -> None:
    """The one notion of capability agrees with the process tree, for every combination
    of devices, cameras and taught points, given a device the operation needs (the tree
    says how an operation is done; the device says whether it can be)."""
    devices = sorted({*devices, min(d.value for d in REQUIRED_DEVICES[kind])})
    scene = cell([{"id": "R", "devices": devices, "workspace": ALL}],
                 mounted_camera=mounted, taught_pick=taught_pick)  # fmt: skip
    data = scene.model_dump(mode="json")
    data["machines"][1]["taught_paths"] = taught
    scene = Scene.model_validate(data)
    m1 = "Pallet" if kind is OperationType.TRANSPORT else "Table"
    op = Operation(id="O1", type=kind, workpiece="W1", machine_1=m1,
                   machine_2="Belt" if kind is OperationType.TRANSPORT else None)  # fmt: skip
    robot = scene.robots[0]
    ctx = Context(robot, scene.machines_by_id[m1], scene.machines_by_id.get(op.machine_2 or ""),
                  scene.workpieces_by_id["W1"])  # fmt: skip
    try:
        choose_branch(default_tree(), kind.value, ctx, "O1")
        fits = True
    except BranchError:
        fits = False
    assert (why_robot_cannot(robot, op, scene) is None) == fits


def two_loaders() -> Scene:
    """R1 has a gripper and a handheld camera, R2 only a gripper; both reach everything;
    nothing is mounted or taught, so only R1 can locate parts."""
    return cell(
        [
            {"id": "R1", "devices": ["vacuum_gripper", "handheld_camera"], "workspace": ALL},
            {"id": "R2", "devices": ["vacuum_gripper"], "workspace": ALL},
        ]
    )


@pytest.mark.parametrize("solver", ["fifo", "cpsat"])
def test_flexible_allocation_avoids_a_robot_that_cannot_see(solver: str) -> None:
    scene = two_loaders()
    legs = [("Pallet", "Belt"), ("Belt", "Pallet")]
    moves = [
        {"id": f"O{i}", "type": "transport", "workpiece": "W1", "machine_1": a, "machine_2": b}
        for i, (a, b) in enumerate(legs, start=1)
    ]
    plan = TaskPlan.model_validate(
        {"operations": moves, "precedence": [{"workpiece": "W1", "operations": ["O1", "O2"]}]}
    )
    assert capable_robots(scene, plan.operations[0]) == ["R1"]
    result = solve(build_graph(scene, plan), solver, SolverOptions(time_limit=5, workers=1))
    assert result.schedule is not None
    assert set(result.schedule.allocation.values()) == {"R1"}
    why = why_robot_cannot(scene.robots_by_id["R2"], plan.operations[0], scene)
    assert why == (
        "'R2' cannot locate W1 on 'Pallet': it carries no handheld_camera, and 'Pallet' has no "
        "mounted camera and no taught pick points (taught_pick); add one of them"
    )


def test_a_cell_where_nobody_can_see_the_part_is_refused_at_plan_time() -> None:
    scene = cell([{"id": "R2", "devices": ["vacuum_gripper"], "workspace": ALL}])
    with pytest.raises(InstructionError) as caught:
        SymbolicPlanner().plan(scene, "Put W1 on the belt.")
    assert str(caught.value) == (
        "no robot can bring 'W1' from 'Pallet' to 'Belt': 'R2' cannot locate W1 on 'Pallet': it "
        "carries no handheld_camera, and 'Pallet' has no mounted camera and no taught pick "
        "points (taught_pick); add one of them, and no chain of machines linked by such robots "
        "connects them"
    )


def test_taught_pick_points_make_the_same_cell_work() -> None:
    scene = cell([{"id": "R2", "devices": ["vacuum_gripper"], "workspace": ALL}],
                 taught_pick=True)  # fmt: skip
    planned = SymbolicPlanner().plan(scene, "Put W1 on the belt.")
    assert [(o.machine_1, o.machine_2) for o in planned.plan.operations] == [("Pallet", "Belt")]


def running(world: World) -> World:
    world.operation, world.operation_robot = "O1", "R"
    return world


def test_taught_skills_check_the_scene_at_their_line() -> None:
    scene = cell([{"id": "R", "devices": ["vacuum_gripper", "polishing_tool"],
                   "workspace": ALL}])  # fmt: skip
    world = running(World(scene))
    with pytest.raises(SkillError, match=r"'Pallet' has no taught pick points"):
        taught_point(world, "R", "Pallet", "W1")
    with pytest.raises(SkillError, match=r"'Table' has no taught polish path \(taught: none\)"):
        taught_path(world, "R", "Table", "W2", "polish")
    taught = cell([{"id": "R", "devices": ["vacuum_gripper"], "workspace": ALL}], taught_pick=True)
    world = running(World(taught))
    assert taught_point(world, "R", "Pallet", "W1").place.spot == "pick:W1"
    with pytest.raises(SkillError, match=r"W2 is no longer on 'Pallet'; it is on 'Table'"):
        taught_point(world, "R", "Pallet", "W2")


def test_a_taught_path_must_be_for_a_hosted_process() -> None:
    data = cell([{"id": "R", "devices": ["vacuum_gripper"], "workspace": ALL}]).model_dump(
        mode="json"
    )
    data["machines"][0]["taught_paths"] = ["polish", "transport"]
    problems = [str(p) for p in check_scene(Scene.model_validate(data))]
    assert problems == [
        "machines[0].taught_paths[0]: 'Pallet' does not host polish; add it to operations",
        "machines[0].taught_paths[1]: transport has no taught path; use taught_pick for picking",
    ]


def test_every_required_device_is_still_required() -> None:
    """Seeing the part is in addition to the device, never instead of it."""
    scene = cell([{"id": "R", "devices": ["handheld_camera"], "workspace": ALL}], taught_pick=True)
    for kind in OperationType:
        m1 = "Pallet" if kind is OperationType.TRANSPORT else "Table"
        op = Operation(id="O1", type=kind, workpiece="W1", machine_1=m1,
                       machine_2="Belt" if kind is OperationType.TRANSPORT else None)  # fmt: skip
        why = why_robot_cannot(scene.robots[0], op, scene)
        assert why is not None and "carries no" in why
        assert all(d.value in why for d in REQUIRED_DEVICES[kind])
