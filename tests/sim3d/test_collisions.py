"""Two arms that the schedule makes meet are flagged, with both operations named; the zone
the check suggests keeps them apart, and then the cell passes."""

from __future__ import annotations

import json
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from imr.api import plan_task, schedule
from imr.graph.export import schedule_rows
from imr.scene import parse_scene
from imr.sim3d.check import check_cell
from tests.conftest import DATA

pytestmark = pytest.mark.sim3d
INSTRUCTION = "Move A1 and B1 to the buffer"


def _rows(data: dict[str, Any]) -> tuple[Any, list[dict[str, Any]]]:
    scene = parse_scene(data)
    plan = plan_task(scene, INSTRUCTION).plan
    _, f = schedule(scene, plan)
    return scene, schedule_rows(f)


def test_two_arms_placing_at_once_collide_and_the_suggested_zone_separates_them() -> None:
    data = json.loads((DATA / "sim3d" / "two_arms.json").read_text())
    scene, rows = _rows(data)
    assert {r["start"] for r in rows} == {0}  # both transports at once
    result = check_cell(scene, rows, seconds=False)
    assert not result.ok
    (contact,) = result.contacts
    assert {contact.robot, contact.other} == {"Left arm", "Right arm"}
    assert {contact.operation, contact.other_operation} == {r["operation"] for r in rows}
    line = contact.line(False)
    assert line.startswith("collision at step 0.")
    assert "transport A1 Left pallet -> Buffer" in line and "transport B1" in line
    zone = contact.suggested_zone()
    assert zone == {"id": "zone Buffer", "machines": ["Buffer"]}

    data["zones"] = [zone]
    scene, rows = _rows(data)
    assert sorted(r["start"] for r in rows) == [0, 1]  # the zone takes them one at a time
    again = check_cell(scene, rows, seconds=False)
    assert again.ok, again.lines()
    assert again.lines()[-1].startswith("3D check passed: 0 unreachable point(s), 0 contact(s)")


def test_an_arm_sweeping_through_another_machine_is_named() -> None:
    data = json.loads((DATA / "sim3d" / "two_arms.json").read_text())
    data["machines"].append(
        {"id": "Crate", "kind": "bin", "position": [-0.28, -0.25], "size": [0.2, 0.2, 1.3]}
    )
    scene, rows = _rows(data)
    result = check_cell(scene, [r for r in rows if r["robot"] == "Left arm"], seconds=False)
    hits = [c for c in result.contacts if c.machine]
    assert hits and all(c.other == "Crate" and c.robot == "Left arm" for c in hits)
    assert "and machine Crate" in hits[0].line(False)


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    gap=st.floats(0.2, 0.7),
    buffer_y=st.floats(-0.15, 0.15),
    height=st.sampled_from([0.3, 0.4, 0.5]),
    model=st.sampled_from(["kuka_iiwa", "panda"]),
)
def test_on_random_two_arm_cells_every_suggested_zone_keeps_its_operations_apart(
    gap: float, buffer_y: float, height: float, model: str
) -> None:
    """Each contact names operations that run at its time; adding the zones the check
    suggests, the two operations of each such contact never overlap again."""
    data = json.loads((DATA / "sim3d" / "two_arms.json").read_text())
    for robot, x in zip(data["robots"], (-gap, gap), strict=True):
        robot["position"] = [x, 0.0]
        robot["arm"].update(model=model, height=height)
    data["machines"][2]["position"] = [0.0, buffer_y]
    data["machines"][2]["points"]["Place_Point"] = [0.0, buffer_y, 0.62]
    scene, rows = _rows(data)
    windows = {r["operation"]: (r["start"], r["end"]) for r in rows}
    result = check_cell(scene, rows, seconds=False)
    for c in result.contacts:
        for op in (c.operation, c.other_operation):
            if op is not None:
                assert windows[op][0] <= c.time <= windows[op][1]
    pairs = [(c.operation, c.other_operation) for c in result.contacts if c.zone]
    if not pairs:
        return
    data["zones"] = [c.suggested_zone() for c in result.contacts if c.zone]
    data["zones"] = list({z["id"]: z for z in data["zones"]}.values())
    _, again = _rows(data)
    windows = {r["operation"]: (r["start"], r["end"]) for r in again}
    for a, b in pairs:
        assert a is not None and b is not None
        (s1, e1), (s2, e2) = windows[a], windows[b]
        assert e1 <= s2 or e2 <= s1, (a, b, windows)
