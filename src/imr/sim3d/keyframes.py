"""Keyframes: the cell rendered at chosen instants, each robot labelled with what it does
and the parts drawn where they are (pictures only), like the paper's keyframe figure;
the first instant of each contact too, its two bodies in red. PyBullet's TinyRenderer
draws on the CPU (no display); Pillow (which matplotlib brings) adds the labels and writes
the PNG."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from imr.errors import UserError
from imr.sim3d.cell import Arm, Cell
from imr.sim3d.collisions import Contact
from imr.sim3d.geometry import Vec
from imr.sim3d.motion import Motion, Timeline

WIDTH, HEIGHT = 800, 520
MAX_KEYFRAMES = 12
FOV = 45.0  # degrees, vertical
YAW, PITCH = -20.0, -50.0  # degrees: from -y, a little from the left, and well above
CAPTION_LINE, CAPTION_PAD = 17, 10  # pixels: the strip under the picture, a line a robot


MAX_EVERY = 200  # keyframes --every may ask for
MAX_CONTACT_FRAMES = 6
HIGHLIGHT = (0.9, 0.1, 0.1, 1.0)
HIGHLIGHT_TEXT = "#c00000"


@dataclass(frozen=True)
class Keyframe:
    """One rendered instant: its time, file, what each robot was doing, and the contact
    it shows (its line), if it was drawn for one."""

    time: float
    path: Path
    doing: dict[str, str]
    contact: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "time": round(self.time, 3),
            "file": self.path.name,
            "doing": self.doing,
            "contact": self.contact,
        }


@dataclass(frozen=True)
class Shot:
    """An instant to draw, and the contact to show in red there."""

    time: float
    contact: Contact | None = None


def instants(
    timeline: Timeline,
    every: float | None = None,
    contacts: Sequence[Contact] = (),
    limit: int = MAX_KEYFRAMES,
) -> list[Shot]:
    """When to draw: the first instant of each contact (at most 6), and every `every` time
    units, or else each distinct operation start (a third into its window, when the arm is
    at its first point), at most `limit`, spread evenly."""
    ends = [m.times[-1] for ms in timeline.motions.values() for m in ms]
    horizon = max(ends, default=0.0)
    if every is not None:
        if every <= 0:
            raise UserError(f"--every must be more than 0, not {every:g}")
        count = int(horizon / every + 1e-9) + 1
        if count > MAX_EVERY:
            raise UserError(
                f"--every {every:g} would draw {count} keyframes over "
                f"{horizon:g}; at most {MAX_EVERY}: give a larger --every"
            )
        chosen = [i * every for i in range(count)]
    else:
        first: dict[float, float] = {}
        for ms in timeline.motions.values():
            for m in ms:
                start, length = m.times[0], m.times[-1] - m.times[0]
                first[start] = min(first.get(start, math.inf), length)
        chosen = [s + d / 3 for s, d in sorted(first.items())]
        if len(chosen) > limit:
            step = (len(chosen) - 1) / (limit - 1)
            chosen = [chosen[round(i * step)] for i in range(limit)]
    shots = [Shot(t) for t in chosen] + [Shot(c.worst, c) for c in contacts[:MAX_CONTACT_FRAMES]]
    return sorted(shots, key=lambda s: (s.time, s.contact is not None))


def _camera(cell: Cell) -> tuple[list[float], list[float]]:
    """A fixed view, as the 2D drawing: from the -y side and above, +x to the right, far
    enough that every machine and every arm (a metre above its base) fits the picture."""
    corners: list[Vec] = []
    for b in cell.boxes.values():
        for dx in (-0.5, 0.5):
            for dy in (-0.5, 0.5):
                x, y = b.centre[0] + dx * b.size[0], b.centre[1] + dy * b.size[1]
                corners += [(x, y, 0.0), (x, y, b.top)]
    for a in cell.arms.values():
        corners += [
            (a.base[0] + dx, a.base[1] + dy, z)
            for dx in (-0.3, 0.3)
            for dy in (-0.3, 0.3)
            for z in (0.0, a.base[2] + 1.0)
        ]
    low = [min(c[k] for c in corners) for k in range(3)]
    high = [max(c[k] for c in corners) for k in range(3)]
    centre = [(lo + hi) / 2 for lo, hi in zip(low, high, strict=True)]
    distance = 0.4 * math.dist(low, high)  # too near: it steps back until all fits
    pb = cell.pb
    projection = list(pb.computeProjectionMatrixFOV(FOV, WIDTH / HEIGHT, 0.05, 50))
    for _ in range(60):  # step back until every corner is inside the picture
        view = list(pb.computeViewMatrixFromYawPitchRoll(centre, distance, YAW, PITCH, 0, 2))
        pixels = [_pixel(c, view, projection) for c in corners]
        if all(8 <= x <= WIDTH - 8 and 8 <= y <= HEIGHT - 8 for x, y in pixels):
            break
        distance *= 1.08
    return view, projection


def _pixel(
    point: tuple[float, ...], view: list[float], projection: list[float]
) -> tuple[float, float]:
    """Where a world point lands in the image (matrices are column-major, as PyBullet's)."""

    def apply(m: list[float], v: list[float]) -> list[float]:
        return [sum(m[c * 4 + r] * v[c] for c in range(4)) for r in range(4)]

    clip = apply(projection, apply(view, [*point, 1.0]))
    w = clip[3] or 1e-9
    return (clip[0] / w + 1) / 2 * WIDTH, (1 - clip[1] / w) / 2 * HEIGHT


PART_HALF = (0.06, 0.06, 0.01)  # metres: a part drawn as a plate (pictures only)
SPREAD = 0.14  # metres between parts drawn on one point
PART_RGBA = (0.85, 0.2, 0.8, 1.0)  # magenta: no bundled arm has it


def _part_places(timeline: Timeline, t: float, tips: dict[str, Vec]) -> dict[str, Vec]:
    """Where each moved part is at time t: on its pick point until the arm takes it, at
    the tool's tip while carried, on its place point after. Parts no transport moves are
    not drawn (nothing says which place they hold)."""
    moves: dict[str, list[Motion]] = {}
    for ms in timeline.motions.values():
        for m in ms:
            if m.window.machine_2 is not None:
                moves.setdefault(m.window.workpiece, []).append(m)
    where: dict[str, Vec] = {}
    for part, ms in moves.items():
        ms.sort(key=lambda m: m.times[0])
        where[part] = ms[0].targets[1].xyz
        for m in ms:
            if t < m.times[0]:
                break
            if t < m.times[2]:
                where[part] = m.targets[1].xyz  # not picked yet
            elif t < m.times[5] and m.window.robot in tips:
                where[part] = tips[m.window.robot]  # in the gripper
            else:
                where[part] = m.targets[4].xyz
    return where


def _draw_parts(cell: Cell, timeline: Timeline, t: float, bodies: dict[str, int]) -> None:
    pb = cell.pb
    tips = {r: cell.tool_tip(arm)[0] for r, arm in cell.arms.items()}
    seen: dict[tuple[float, ...], int] = {}
    for part, (x, y, z) in _part_places(timeline, t, tips).items():
        spot = (round(x, 3), round(y, 3), round(z, 3))
        k = seen[spot] = seen.get(spot, -1) + 1  # parts on one point: side by side
        x, y = x + SPREAD * (k % 3), y + SPREAD * (k // 3)
        if part not in bodies:
            look = pb.createVisualShape(
                pb.GEOM_BOX, halfExtents=PART_HALF, rgbaColor=PART_RGBA, physicsClientId=cell.client
            )
            bodies[part] = pb.createMultiBody(0, -1, look, physicsClientId=cell.client)
        pb.resetBasePositionAndOrientation(
            bodies[part], (x, y, z - 0.012), (0, 0, 0, 1), physicsClientId=cell.client
        )


def _highlight(cell: Cell, contact: Contact | None) -> list[tuple[int, int, Any]]:
    """Paint the two bodies of a contact red; returns what to paint back."""
    if contact is None:
        return []
    bodies = [cell.arms[contact.robot].body]
    bodies.append(
        cell.machine_bodies[contact.other] if contact.machine else cell.arms[contact.other].body
    )
    saved = []
    for body in bodies:
        for shape in cell.pb.getVisualShapeData(body, physicsClientId=cell.client):
            saved.append((body, shape[1], shape[7]))
            cell.pb.changeVisualShape(
                body, shape[1], rgbaColor=HIGHLIGHT, physicsClientId=cell.client
            )
    return saved


def _restore(cell: Cell, saved: list[tuple[int, int, Any]]) -> None:
    for body, link, rgba in saved:
        cell.pb.changeVisualShape(body, link, rgbaColor=rgba, physicsClientId=cell.client)


def _top(cell: Cell, arm: Arm) -> Vec:
    """The arm's highest link: where its label is seen, over whatever stands in front."""
    pb, highest = cell.pb, arm.base
    for link in range(pb.getNumJoints(arm.body, physicsClientId=cell.client)):
        where = pb.getLinkState(arm.body, link, physicsClientId=cell.client)[4]
        if where[2] > highest[2]:
            highest = (float(where[0]), float(where[1]), float(where[2]))
    return highest


def render(
    cell: Cell, timeline: Timeline, shots: Sequence[Shot], folder: Path, seconds: bool
) -> list[Keyframe]:
    """Draw each instant to folder/keyframe_NN.png and return what was drawn."""
    import numpy as np
    from PIL import Image, ImageDraw, ImageFont

    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.glob("keyframe_*.png"):
        stale.unlink()
    view, projection = _camera(cell)
    font, bold = ImageFont.load_default(size=13), ImageFont.load_default(size=15)
    strip = CAPTION_PAD + CAPTION_LINE * max(3, len(cell.arms))
    frames = []
    parts: dict[str, int] = {}
    for n, shot in enumerate(shots, 1):
        t = shot.time
        timeline.move_to(t)
        _draw_parts(cell, timeline, t, parts)
        painted = _highlight(cell, shot.contact)
        _, _, rgba, _, _ = cell.pb.getCameraImage(
            WIDTH,
            HEIGHT,
            view,
            projection,
            renderer=cell.pb.ER_TINY_RENDERER,
            lightDirection=[0.6, -0.4, 1.0],
            physicsClientId=cell.client,
        )
        _restore(cell, painted)
        pixels = np.reshape(np.asarray(rgba, dtype=np.uint8), (HEIGHT, WIDTH, 4))[:, :, :3]
        image = Image.new("RGB", (WIDTH, HEIGHT + strip), "white")
        image.paste(Image.fromarray(pixels), (0, 0))
        draw = ImageDraw.Draw(image)
        for machine, box in cell.boxes.items():
            x, y = _pixel((*box.centre, box.top), view, projection)
            _label(draw, (x, y - 8), machine, font, "#ffffffb0")
        doing = {}
        for robot, arm in cell.arms.items():
            motion = timeline.doing(robot, t)
            doing[robot] = motion.window.label() if motion else "at home"
            x, y = _pixel(_top(cell, arm), view, projection)
            _label(draw, (x, y - 12), robot, font, "#fff3b0")
        when = f"t = {t:.1f} s" if seconds else f"step {t:.2f}"
        draw.text((8, 6), when, fill="black", font=bold)
        line = shot.contact.line(seconds) if shot.contact else ""
        if shot.contact is not None:
            verb = "collide" if shot.contact.kind == "collision" else "are too close"
            what = f"{shot.contact.robot} and {shot.contact.other} {verb} (in red)"
            draw.text((8, 26), what, fill=HIGHLIGHT_TEXT, font=bold)
        for k, (robot, what) in enumerate(doing.items()):
            draw.text(
                (8, HEIGHT + 4 + CAPTION_LINE * k), f"{robot}: {what}", fill="#222", font=font
            )
        path = folder / f"keyframe_{n:02d}.png"
        image.save(path, optimize=False)
        frames.append(Keyframe(t, path, doing, line))
    return frames


def _label(draw: Any, at: tuple[float, float], text: str, font: Any, fill: str) -> None:
    """A boxed label centred on `at`, kept inside the picture."""
    left, top, right, bottom = draw.textbbox((0, 0), text, font=font)
    w, h = right - left + 8, bottom - top + 6
    x = min(max(at[0] - w / 2, 2), WIDTH - w - 2)
    y = min(max(at[1] - h / 2, 2), HEIGHT - h - 2)
    draw.rounded_rectangle((x, y, x + w, y + h), radius=4, fill=fill, outline="#666")
    draw.text((x + 4 - left, y + 3 - top), text, fill="black", font=font)
