"""Keyframes: the cell rendered on the CPU at chosen instants, labelled."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from imr.scene import load_scene
from imr.sim3d.cell import Cell
from imr.sim3d.keyframes import CAPTION, HEIGHT, WIDTH, instants, render
from imr.sim3d.motion import Timeline, Window, plan_motions
from tests.conftest import DATA

pytestmark = pytest.mark.sim3d


def _timeline(cell: Cell) -> Timeline:
    schedule = [
        Window("O1", "transport", "A1", "Left pallet", "Buffer", "Left arm", 0, 1),
        Window("O2", "transport", "B1", "Right pallet", "Buffer", "Right arm", 1, 2),
    ]
    return Timeline(cell, plan_motions(cell, schedule))


def test_instants_are_each_operation_start_or_every_n(tmp_path: Path) -> None:
    with Cell(load_scene(DATA / "sim3d" / "two_arms.json")) as cell:
        timeline = _timeline(cell)
        assert instants(timeline) == pytest.approx([1 / 3, 1 + 1 / 3])
        assert instants(timeline, every=0.5) == [0.0, 0.5, 1.0, 1.5, 2.0]
        assert len(instants(timeline, every=0.01, limit=5)) == 5


def test_a_keyframe_shows_the_cell_and_says_what_each_robot_does(tmp_path: Path) -> None:
    import matplotlib.image

    with Cell(load_scene(DATA / "sim3d" / "two_arms.json")) as cell:
        (frame,) = render(cell, _timeline(cell), [0.4], tmp_path, seconds=False)
    assert frame.path == tmp_path / "keyframe_01.png"
    assert frame.doing == {"Left arm": "O1 transport A1 Left pallet -> Buffer",
                           "Right arm": "at home"}  # fmt: skip
    pixels = matplotlib.image.imread(frame.path)[..., :3]
    assert pixels.shape[:2] == (round(HEIGHT / (1 - CAPTION)), WIDTH)
    picture = pixels[: HEIGHT - 20]
    colours = {tuple(round(float(c), 1) for c in px) for px in picture.reshape(-1, 3)[::37]}
    assert len(colours) > 20  # arms, machines, shading: not a blank or one-colour image
    assert float(picture.std()) > 0.05
    json.dumps(frame.to_json())
