"""The process tree: the bundled tree validates; broken trees are rejected with the node
index and the reason; branches are chosen by conditions, never guessed."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest

from imr.cli import app
from imr.errors import BranchError, TreeError
from imr.process_tree import (
    Context,
    check_tree,
    choose_branch,
    default_tree,
    default_tree_path,
    parse_tree,
    paths,
)
from imr.process_tree.conditions import ConditionError, parse_condition
from imr.process_tree.render import tree_to_dot
from imr.scene.models import Machine, Robot, Workpiece

TREE: dict[str, Any] = json.loads(default_tree_path().read_text())


def node(data: dict[str, Any], index: int) -> dict[str, Any]:
    nodes: list[dict[str, Any]] = data["nodes"]
    return next(n for n in nodes if n["index"] == index)


def problems(data: dict[str, Any]) -> list[str]:
    with pytest.raises(TreeError) as info:
        parse_tree(data)
    return [str(p) for p in info.value.problems]


def test_the_bundled_tree_validates_and_covers_every_variant() -> None:
    tree = default_tree()
    assert check_tree(tree) == []  # default_tree() trusts the bundled file: checked here
    # (2 cameras + taught points) x 2 grippers, and x 2 tools for assembly
    assert len(list(paths(tree, "transport"))) == 6
    assert len(list(paths(tree, "assemble"))) == 6
    for kind in ("polish", "weld", "bevel"):
        assert len(list(paths(tree, kind))) == 3  # 2 cameras, or a taught path


def test_a_snippet_with_a_syntax_error_is_rejected_with_its_node() -> None:
    data = copy.deepcopy(TREE)
    node(data, 9)["snippet"] = ["polish_along(robot, trajectory"]
    assert problems(data)[0].startswith("node 9: snippet line 1: syntax error")


def test_a_snippet_that_calls_something_else_than_a_skill_is_rejected() -> None:
    data = copy.deepcopy(TREE)
    node(data, 16)["snippet"] = ["home_path = plan_home(robot)", "move_by_path(robot, home_path)"]
    assert "node 16: snippet line 1: 'plan_home' is not a library skill" in problems(data)


def test_a_snippet_the_sandbox_refuses_is_rejected() -> None:
    data = copy.deepcopy(TREE)
    node(data, 4)["snippet"] = [
        "import os",
        "control_device(robot, 'magnetic_gripper', 'on', machine_1)",
    ]
    assert "node 4: snippet line 1: import is not allowed in robot programs" in problems(data)


def test_an_unreachable_node_is_rejected() -> None:
    data = copy.deepcopy(TREE)
    data["nodes"].append(
        {"index": 99, "type": "general", "description": "Wave.", "snippet": ["x = 1"], "next": []}
    )
    assert "node 99: is unreachable from the start" in problems(data)


def test_a_missing_operation_type_is_rejected() -> None:
    data = copy.deepcopy(TREE)
    bevel = {n["index"] for n in data["nodes"] if n["type"] == "bevel"}
    data["nodes"] = [n for n in data["nodes"] if n["index"] not in bevel]
    data["start"] = [i for i in data["start"] if i not in bevel]
    for n in data["nodes"]:
        n["next"] = [i for i in n["next"] if i not in bevel]
    assert "tree: no complete path for bevel operations" in problems(data)


def test_a_variable_no_earlier_node_defines_is_rejected_with_the_path() -> None:
    data = copy.deepcopy(TREE)
    node(data, 9)["snippet"] = ["polish_along(robot, trajectry)"]
    assert (
        "node 9: uses 'trajectry', which no earlier node defines on the polish path "
        "Start -> 1 -> 8 -> 9 -> 16 -> End"
    ) in problems(data)


def test_references_cycles_conditions_and_duplicates() -> None:
    data = copy.deepcopy(TREE)
    node(data, 16)["next"] = [42]
    assert problems(data) == ["node 16: next refers to node 42, which does not exist"]
    data = copy.deepcopy(TREE)
    node(data, 16)["next"] = [1]
    assert any(p.startswith("tree: has a cycle") for p in problems(data))
    data = copy.deepcopy(TREE)
    node(data, 4)["condition"] = "robot holds magnetic_gripper"
    assert any(p.startswith("node 4: condition: cannot read 'robot holds") for p in problems(data))
    data = copy.deepcopy(TREE)
    data["nodes"].append(copy.deepcopy(node(data, 3)))
    assert problems(data) == ["node 3: duplicate index"]


@pytest.mark.parametrize(
    ("text", "error"),
    [
        ("robot carries laser", "unknown 'laser'"),
        ("machine_3 has mounted_camera", "cannot read"),
        ("not not robot carries screwdriver", "cannot read"),
    ],
)
def test_bad_conditions(text: str, error: str) -> None:
    with pytest.raises(ConditionError, match=error):
        parse_condition(text)


def context(devices: list[str], mounted: bool = True) -> Context:
    robot = Robot(id="R", devices=devices, workspace=["A", "B"])
    return Context(
        robot=robot,
        machine_1=Machine(id="A", kind="polishing_table", mounted_camera=mounted),
        machine_2=Machine(id="B", kind="bin"),
        workpiece=Workpiece(id="W", type="plate"),
    )


@pytest.mark.parametrize(
    ("kind", "devices", "mounted", "expected"),
    [
        ("transport", ["magnetic_gripper"], True, [1, 3, 4, 6, 16]),
        ("transport", ["vacuum_gripper", "handheld_camera"], False, [2, 3, 5, 7, 16]),
        (
            "transport",
            ["vacuum_gripper", "magnetic_gripper", "handheld_camera"],
            True,
            [2, 3, 4, 6, 16],
        ),
        ("polish", ["polishing_tool"], True, [1, 8, 9, 16]),
        ("assemble", ["assembly_tool"], True, [1, 14, 17, 16]),
        ("assemble", ["screwdriver", "assembly_tool", "handheld_camera"], True, [2, 14, 15, 16]),
    ],
)
def test_branches_follow_the_conditions(
    kind: str, devices: list[str], mounted: bool, expected: list[int]
) -> None:
    assert choose_branch(default_tree(), kind, context(devices, mounted), "O1") == expected


def test_no_fitting_branch_names_the_operation_and_the_nodes() -> None:
    with pytest.raises(BranchError) as info:
        choose_branch(
            default_tree(), "transport", context(["magnetic_gripper"], mounted=False), "O7 (x)"
        )
    assert str(info.value) == (
        "no branch of the process tree fits O7 (x): after Start, none of node 1 (not robot "
        "carries handheld_camera and machine_1 has mounted_camera), node 2 (robot carries "
        "handheld_camera), node 18 (not robot carries handheld_camera and not machine_1 has "
        "mounted_camera and machine_1 has taught_pick) holds"
    )


def test_two_fitting_branches_are_an_error_not_a_guess() -> None:
    data = copy.deepcopy(TREE)
    node(data, 1)["condition"] = "machine_1 has mounted_camera"
    tree = parse_tree(data)
    with pytest.raises(BranchError, match="more than one branch fits O2 after Start: node 1"):
        choose_branch(tree, "polish", context(["polishing_tool", "handheld_camera"]), "O2")


def test_cli_validate_show_and_dot(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    runner = CliRunner()
    nodes = len(default_tree().nodes)  # a new branch adds nodes
    assert f"{nodes} nodes" in runner.invoke(app, ["tree", "validate"]).stdout
    dot = tmp_path / "t.dot"
    shown = runner.invoke(app, ["tree", "show", "--snippets", "--dot", str(dot)])
    assert shown.exit_code == 0 and "Node 16" in shown.stdout and "polish_along" in shown.stdout
    assert dot.read_text() == tree_to_dot(default_tree())
    bad = tmp_path / "bad.json"
    data = copy.deepcopy(TREE)
    node(data, 9)["snippet"] = ["polish_along(robot, trajectry)"]
    bad.write_text(json.dumps(data))
    result = runner.invoke(app, ["tree", "validate", str(bad)])
    assert result.exit_code == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"error: {bad}: node 9: uses 'trajectry'")
