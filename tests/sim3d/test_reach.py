"""Reach by inverse kinematics on PyBullet's arm models (the sim3d extra)."""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from imr.errors import SceneError
from imr.scene.models import Scene
from imr.sim3d.arms import BUNDLED
from imr.sim3d.cell import Cell
from imr.sim3d.geometry import Target
from imr.sim3d.reach import check_reach, validate_lines

pytestmark = pytest.mark.sim3d


def _cell_scene(model: str, machine_at: tuple[float, float, float] = (0.5, 0.0, 0.5)) -> Scene:
    x, y, z = machine_at
    return Scene.model_validate(
        {
            "robots": [
                {
                    "id": "R",
                    "workspace": ["Table"],
                    "position": [0.0, 0.0],
                    "arm": {"model": model, "height": 0.3, "yaw": 0},
                }
            ],
            "machines": [
                {
                    "id": "Table",
                    "kind": "other",
                    "position": [x, y],
                    "points": {"Place_Point": [x, y, z]},
                }
            ],
        }
    )


@pytest.fixture(scope="module", params=sorted(BUNDLED))
def cell(request: pytest.FixtureRequest) -> Iterator[Cell]:
    with Cell(_cell_scene(request.param)) as made:
        yield made


def test_a_point_inside_the_reach_is_reached_with_the_tool_down(cell: Cell) -> None:
    arm = cell.arms["R"]
    found = cell.solve(arm, Target("p", (0.45, 0.1, 0.45)))
    assert found.reached, found
    cell.set(arm, found.q)
    tip, axis = cell.tool_tip(arm)
    assert math.dist(tip, (0.45, 0.1, 0.45)) < 0.005
    assert axis[2] < -0.99  # pointing down
    cell.set(arm, arm.home)


def test_a_point_outside_the_reach_is_refused_with_the_distance(cell: Cell) -> None:
    arm = cell.arms["R"]
    assert not cell.solve(arm, Target("far", (1.6, 0.0, 0.5))).reached


@settings(max_examples=15, deadline=None)
@given(bearing=st.floats(-math.pi, math.pi), extra=st.floats(0.1, 1.0), z=st.floats(-0.2, 1.2))
def test_no_point_beyond_the_data_sheet_reach_is_ever_reached(
    cell: Cell, bearing: float, extra: float, z: float
) -> None:
    arm = cell.arms["R"]
    assert arm.model.reach is not None
    radius = arm.model.reach + arm.model.tool_length + 0.36 + extra  # past the shoulder too
    point = (radius * math.cos(bearing), radius * math.sin(bearing), arm.base[2] + z)
    assert not cell.solve(arm, Target("far", point)).reached


def test_reach_lists_unreachable_points_with_distance_and_reason() -> None:
    with Cell(_cell_scene("xarm6", (1.5, 0.0, 0.5))) as far:
        (answer,) = check_reach(far)
    assert answer.reaches == () and not answer.ok
    lines = answer.lines()
    assert lines[0] == "R (UFactory xArm 6) really reaches: no machine"
    assert "R cannot reach Table.Place_Point at (1.50, 0.00, 0.50)" in lines[1]
    assert lines[1].endswith(
        "1.50 m from its shoulder, beyond the UFactory xArm 6's reach of 0.70 m (with the "
        "tool, 0.80 m)"
    )
    assert lines[-1] == (
        "  no base within 40 cm of this one, nor higher or lower, reaches every point of "
        "Table: change the workspace or move machines"
    )


def test_the_base_move_it_suggests_is_enough_when_followed() -> None:
    with Cell(_cell_scene("xarm6", (0.95, 0.0, 0.5))) as short:
        (answer,) = check_reach(short)
    assert not answer.ok
    found = re.search(
        r"put the base at \((-?[\d.]+), (-?[\d.]+)\), ([\d.]+) cm towards Table "
        r"\(checked with IK\)",
        answer.fix,
    )
    assert found, answer.fix
    moved = _cell_scene("xarm6", (0.95, 0.0, 0.5)).model_dump(mode="json")
    moved["robots"][0]["position"] = [float(found[1]), float(found[2])]
    with Cell(Scene.model_validate(moved)) as there:
        (again,) = check_reach(there)
    assert again.ok and again.reaches == ("Table",)
    assert 5 <= float(found[3]) <= 40


def test_reach_says_what_the_workspace_leaves_out() -> None:
    scene = _cell_scene("panda").model_copy(deep=True)
    data = scene.model_dump(mode="json")
    data["robots"][0]["workspace"] = []
    lines, ok = validate_lines(Scene.model_validate(data))
    assert ok
    assert lines == [
        "reach: R (Franka Panda) really reaches: Table",
        "reach:   it also reaches Table, which its workspace does not list",
    ]


def test_an_arm_from_a_urdf_path_reaches_with_its_last_link() -> None:
    import pybullet_data

    urdf = f"{pybullet_data.getDataPath()}/kuka_iiwa/model.urdf"
    with Cell(_cell_scene(urdf, (0.5, 0.0, 0.5))) as near:
        arm = near.arms["R"]
        assert arm.model.reach is None and arm.model.tool_length == 0.0
        assert arm.tool == 6  # the last link
        (answer,) = check_reach(near)
        assert answer.reaches == ("Table",)
        assert not near.solve(arm, Target("far", (2.0, 0.0, 0.5))).reached
    with Cell(_cell_scene(urdf, (2.0, 0.0, 0.5))) as far:
        (answer,) = check_reach(far)
    assert answer.problems[0].reason.startswith("no pose with the tool down comes closer than")
    assert "the point is 2.00 m out from the base and +0.20 m above it" in (
        answer.problems[0].reason
    )


def test_a_point_far_above_the_base_is_measured_from_the_shoulder() -> None:
    with Cell(_cell_scene("panda", (0.05, 0.0, 2.5))) as high:
        (answer,) = check_reach(high)
    assert (
        answer.problems[0].reason
        == "1.87 m from its shoulder, beyond the Franka Panda's reach of 0.85 m"
    )
    assert answer.fix.startswith("no base within 40 cm of this one, nor higher or lower")


def test_the_base_is_turned_by_its_yaw_and_the_tool_hangs_past_the_flange() -> None:
    import pybullet as pb

    data = _cell_scene("kuka_iiwa").model_dump(mode="json")
    data["robots"][0]["arm"]["yaw"] = 90
    with Cell(Scene.model_validate(data)) as turned:
        arm = turned.arms["R"]
        _, orientation = pb.getBasePositionAndOrientation(arm.body, physicsClientId=turned.client)
        assert pb.getEulerFromQuaternion(orientation)[2] == pytest.approx(math.pi / 2)
        turned.set(arm, arm.home)
        tip, axis = turned.tool_tip(arm)
        assert tip == pytest.approx((0.0, 0.15, 0.3 + 0.6), abs=0.005)  # ahead is +y now
        frame = pb.getLinkState(
            arm.body, arm.tool, computeForwardKinematics=True, physicsClientId=turned.client
        )
        matrix = pb.getMatrixFromQuaternion(frame[5])
        along_z = (matrix[2], matrix[5], matrix[8])
        expected = [p + 0.10 * a for p, a in zip(frame[4], along_z, strict=True)]
        assert tip == pytest.approx(expected)
        assert axis == pytest.approx((0.0, 0.0, -1.0), abs=0.01)


def test_an_arm_file_that_does_not_load_is_a_scene_error(tmp_path: Path) -> None:
    broken = tmp_path / "broken.urdf"
    broken.write_text("this is not a robot")
    still = tmp_path / "still.urdf"
    still.write_text(
        '<robot name="post"><link name="base"><visual><geometry><box size="0.1 '
        '0.1 0.5"/></geometry></visual></link></robot>'
    )
    with pytest.raises(SceneError, match=r"robots\[0\]\.arm\.model: cannot load the arm"):
        Cell(_cell_scene(str(broken)))
    with pytest.raises(SceneError, match="has no joints that move"):
        Cell(_cell_scene(str(still)))
