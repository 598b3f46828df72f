"""Places on machines that hold several parts, and the arms' motions along the schedule."""

from __future__ import annotations

import json

import pytest

from imr.errors import UserError
from imr.scene import load_scene
from imr.sim3d.cell import Cell
from imr.sim3d.motion import Timeline, Window, places, plan_motions, windows
from tests.conftest import DATA

TWO_ARMS = DATA / "sim3d" / "two_arms.json"


def _window(
    op: str, part: str, m1: str, m2: str | None, robot: str, start: float, end: float
) -> Window:
    return Window(op, "transport" if m2 else "polish", part, m1, m2, robot, start, end)


def test_parts_at_once_on_a_machine_take_different_places_and_free_them() -> None:
    scene = load_scene(TWO_ARMS)
    schedule = [
        _window("O1", "A1", "Left pallet", "Buffer", "Left arm", 0, 1),
        _window("O2", "B1", "Right pallet", "Buffer", "Right arm", 0, 1),
        _window("O3", "A1", "Buffer", "Right pallet", "Right arm", 1, 2),
        _window("O4", "A1", "Right pallet", "Buffer", "Right arm", 2, 3),
    ]
    place = places(scene, schedule)
    assert {place[("O1", "Buffer")], place[("O2", "Buffer")]} == {0, 1}
    assert place[("O3", "Buffer")] == place[("O1", "Buffer")]  # A1 is picked where it was put
    assert place[("O4", "Buffer")] == place[("O1", "Buffer")]  # its place was freed at 2


def test_a_part_arriving_when_the_machine_is_full_takes_the_place_that_frees_first() -> None:
    scene = load_scene(TWO_ARMS)
    schedule = [
        _window("O1", "A1", "Left pallet", "Buffer", "Left arm", 0, 1),
        _window("O2", "B1", "Right pallet", "Buffer", "Right arm", 1, 2),
        _window("O3", "B1", "Buffer", "Right pallet", "Right arm", 3, 5),
        _window("O4", "C1", "Left pallet", "Buffer", "Left arm", 4, 6),
    ]
    place = places(scene, schedule)
    assert place[("O1", "Buffer")] != place[("O2", "Buffer")]
    assert place[("O4", "Buffer")] == place[("O2", "Buffer")]  # not onto A1, still there


def test_a_malformed_schedule_row_is_named() -> None:
    good = {"operation": "O1", "start": 0, "end": 1}
    assert windows([good])[0].end == 1.0
    for row, says in (
        ({"operation": "O1", "end": 1}, "'start' and 'end' must be numbers"),
        ({"operation": "O1", "start": "a", "end": 1}, "must be numbers"),
        ({"operation": "O1", "start": 0, "end": "NaN"}, "must be finite"),
        ({"operation": "O1", "start": 2, "end": 1}, "end not before start"),
        (1, "a row needs an 'operation' id"),
    ):
        with pytest.raises(UserError, match=rf"schedule\[1\]: .*{says}"):
            windows([good, row])


@pytest.mark.sim3d
def test_an_arm_rests_at_home_outside_its_operations_and_moves_inside() -> None:
    scene = load_scene(TWO_ARMS)
    schedule = [_window("O1", "A1", "Left pallet", "Buffer", "Left arm", 1, 2)]
    with Cell(scene) as cell:
        timeline = Timeline(cell, plan_motions(cell, schedule))
        home = tuple(cell.arms["Left arm"].home)
        assert timeline.pose("Left arm", 0.5) == home
        assert timeline.pose("Left arm", 2.5) == home
        assert timeline.doing("Left arm", 1.5) is not None
        assert timeline.pose("Left arm", 1.5) != home
        assert timeline.pose("Right arm", 1.5) == tuple(cell.arms["Right arm"].home)
        instant = Timeline(
            cell,
            plan_motions(cell, [_window("O9", "A1", "Left pallet", "Buffer", "Left arm", 3, 3)]),
        )
        assert instant.pose("Left arm", 3) == home  # a window of no length moves nothing
        times = timeline.sample_times()
        assert times[0] == 0.0 and 1.0 in times and 2.0 in times
        json.dumps(times)  # plain floats
