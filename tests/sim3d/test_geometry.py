"""The scene-to-3D mapping, without PyBullet: base poses, boxes, places, points to reach."""

from __future__ import annotations

import json

import pytest

from imr.errors import SceneError
from imr.scene import parse_scene
from imr.scene.models import Machine, Robot
from imr.sim3d.arms import BUNDLED, arm_model
from imr.sim3d.geometry import (
    APPROACH,
    GAP,
    base_pose,
    machine_box,
    points_to_reach,
    work_point,
)
from tests.conftest import DATA


def _machine(**fields: object) -> Machine:
    return Machine.model_validate({"id": "T", "kind": "other", **fields})


def test_base_pose_is_the_position_at_the_arm_height_and_yaw() -> None:
    robot = Robot.model_validate(
        {"id": "R", "position": [1.0, -2.0], "arm": {"model": "panda", "height": 0.6, "yaw": 90}}
    )
    assert base_pose(robot) == ((1.0, -2.0, 0.6), 90.0)


def test_default_box_stands_under_the_lowest_point() -> None:
    box = machine_box(
        _machine(position=[2.0, 1.0], points={"P": [2.0, 1.0, 0.8], "Q": [2, 1, 1.5]})
    )
    assert box.centre == (2.0, 1.0)
    assert box.size[2] == pytest.approx(0.8 - GAP)


def test_given_size_wins_and_a_machine_without_place_is_refused() -> None:
    assert machine_box(_machine(position=[0, 0], size=[1.0, 0.5, 0.7])).size == (1.0, 0.5, 0.7)
    with pytest.raises(SceneError, match="needs a machine's 'position' or points"):
        machine_box(_machine())


def test_places_spread_along_the_longer_side() -> None:
    along_y = _machine(
        position=[0, 0], capacity=2, size=[0.4, 1.0, 0.7], points={"Place_Point": [0.0, 0.0, 0.72]}
    )
    box = machine_box(along_y)
    first, second = (work_point(along_y, box, None, k).xyz for k in (0, 1))
    assert first == pytest.approx((0.0, -0.25, 0.72))
    assert second == pytest.approx((0.0, 0.25, 0.72))
    assert work_point(along_y, box, None, 2).xyz == first  # places wrap round


def test_a_process_point_named_for_the_process_is_used() -> None:
    table = _machine(
        position=[0, 0],
        operations=["transport", "polish"],
        points={"Place_Point": [0, 0, 0.8], "Polish_Point": [0.1, 0, 0.9]},
    )
    from imr.scene.vocabulary import OperationType

    box = machine_box(table)
    assert work_point(table, box, OperationType.POLISH).xyz == (0.1, 0, 0.9)
    assert work_point(table, box, None).xyz == (0, 0, 0.8)


def test_photo_points_are_the_robot_s_only_with_its_own_camera() -> None:
    pallet = _machine(
        position=[0, 0], points={"Photo_Point": [0, 0, 1.2], "Place_Point": [0, 0, 0.7]}
    )
    with_camera = Robot.model_validate({"id": "A", "devices": ["handheld_camera"]})
    without = Robot.model_validate({"id": "B"})
    box = machine_box(pallet)
    named = {t.name for t in points_to_reach(with_camera, pallet, box)}
    assert "T.Photo_Point" in named and "above T.Place_Point" in named
    assert "T.Photo_Point" not in {t.name for t in points_to_reach(without, pallet, box)}
    above = next(t for t in points_to_reach(without, pallet, box) if t.name.startswith("above"))
    assert above.xyz[2] == pytest.approx(0.7 + APPROACH)


def test_arm_models_bundled_or_a_urdf_file(tmp_path: object) -> None:
    assert set(BUNDLED) == {"kuka_iiwa", "xarm6", "panda"}
    with pytest.raises(SceneError, match=r"unknown arm model .ur5.*kuka_iiwa"):
        arm_model("ur5", "robots[0].arm.model")
    with pytest.raises(SceneError, match="no URDF file"):
        arm_model("missing/arm.urdf")


def test_an_arm_needs_a_position_and_scenes_without_arms_are_unchanged() -> None:
    data = json.loads((DATA / "sim3d" / "two_arms.json").read_text())
    del data["robots"][0]["position"]
    with pytest.raises(
        SceneError, match=r"robots\[0\]\.arm: an arm stands at the robot's position"
    ):
        parse_scene(data)
    plain = json.loads((DATA / "polishing_scene.json").read_text())
    assert all(r.arm is None for r in parse_scene(plain).robots)
