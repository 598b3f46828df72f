"""Keyframes: the cell rendered on the CPU at chosen instants, labelled."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from imr.errors import UserError
from imr.scene import load_scene
from imr.sim3d.cell import Cell
from imr.sim3d.collisions import Contact
from imr.sim3d.keyframes import CAPTION_LINE, CAPTION_PAD, HEIGHT, WIDTH, Shot, instants, render
from imr.sim3d.motion import Timeline, Window, plan_motions
from tests.conftest import DATA

pytestmark = pytest.mark.sim3d


def _timeline(cell: Cell) -> Timeline:
    schedule = [
        Window("O1", "transport", "A1", "Left pallet", "Buffer", "Left arm", 0, 1),
        Window("O2", "transport", "B1", "Right pallet", "Buffer", "Right arm", 1, 2),
    ]
    return Timeline(cell, plan_motions(cell, schedule))


def test_instants_are_each_operation_start_or_every_n_and_each_contact() -> None:
    with Cell(load_scene(DATA / "sim3d" / "two_arms.json")) as cell:
        timeline = _timeline(cell)
        assert [s.time for s in instants(timeline)] == pytest.approx([1 / 3, 1 + 1 / 3])
        assert [s.time for s in instants(timeline, every=0.5)] == [0.0, 0.5, 1.0, 1.5, 2.0]
        assert len(instants(timeline, every=0.02)) == 101  # --every is not thinned
        with pytest.raises(UserError, match="would draw 2001 keyframes"):
            instants(timeline, every=0.001)
        with pytest.raises(UserError, match="--every must be more than 0"):
            instants(timeline, every=0)
        touch = Contact(0.7, "Left arm", "O1", "Right arm", None, False, -0.01, (0, 0, 1))
        shots = instants(timeline, contacts=[touch])
        assert [(s.time, s.contact) for s in shots][1] == (0.7, touch)


def test_a_contact_frame_paints_both_bodies_red_and_then_back(tmp_path: Path) -> None:
    from PIL import Image

    with Cell(load_scene(DATA / "sim3d" / "two_arms.json")) as cell:
        timeline = _timeline(cell)
        touch = Contact(0.4, "Left arm", "O1", "Right arm", None, False, -0.01, (0, 0, 1))
        red, plain = render(cell, timeline, [Shot(0.4, touch), Shot(0.4)], tmp_path, seconds=False)
    assert red.contact.startswith("collision at step 0.40: Left arm") and plain.contact == ""

    def reds(path: Path) -> int:
        import numpy as np

        rgb = np.asarray(Image.open(path).convert("RGB"), dtype=int)
        red = (rgb[..., 0] > 180) & (rgb[..., 1] < 60) & (rgb[..., 2] < 60)
        return int(red.sum())

    assert reds(red.path) > 2000  # two arms in red
    assert reds(plain.path) < reds(red.path) / 10  # and their colours back afterwards


def test_a_keyframe_shows_the_cell_and_says_what_each_robot_does(tmp_path: Path) -> None:
    import matplotlib.image

    with Cell(load_scene(DATA / "sim3d" / "two_arms.json")) as cell:
        (frame,) = render(cell, _timeline(cell), [Shot(0.4)], tmp_path, seconds=False)
    assert frame.path == tmp_path / "keyframe_01.png"
    assert frame.doing == {
        "Left arm": "O1 transport A1 Left pallet -> Buffer",
        "Right arm": "at home",
    }
    pixels = matplotlib.image.imread(frame.path)[..., :3]
    assert pixels.shape[:2] == (HEIGHT + CAPTION_PAD + 3 * CAPTION_LINE, WIDTH)  # 2 arms: 3 lines
    picture = pixels[: HEIGHT - 20]
    colours = {tuple(round(float(c), 1) for c in px) for px in picture.reshape(-1, 3)[::37]}
    assert len(colours) > 20  # arms, machines, shading: not a blank or one-colour image
    assert float(picture.std()) > 0.05
    json.dumps(frame.to_json())
