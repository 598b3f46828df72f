"""Keyframes: the cell rendered at chosen instants, each robot labelled with what it does,
like the paper's keyframe figure. PyBullet's TinyRenderer draws on the CPU (no display);
Pillow (which matplotlib brings) adds the labels and writes the PNG."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from imr.sim3d.cell import Cell
from imr.sim3d.motion import Timeline

WIDTH, HEIGHT = 640, 420
MAX_KEYFRAMES = 12
FOV = 45.0  # degrees, vertical
CAPTION = 0.16  # of the height: the strip under the picture that says what each robot does


@dataclass(frozen=True)
class Keyframe:
    """One rendered instant: its time, file, and what each robot was doing."""

    time: float
    path: Path
    doing: dict[str, str]

    def to_json(self) -> dict[str, Any]:
        return {"time": round(self.time, 3), "file": self.path.name, "doing": self.doing}


def instants(
    timeline: Timeline, every: float | None = None, limit: int = MAX_KEYFRAMES
) -> list[float]:
    """When to draw: every `every` time units, or at each distinct operation start (a
    third into its window, when the arm is at its first point), at most `limit`, spread
    evenly."""
    ends = [m.times[-1] for ms in timeline.motions.values() for m in ms]
    horizon = max(ends, default=0.0)
    if every is not None and every > 0:
        chosen = [i * every for i in range(int(horizon / every) + 1)]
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
    return chosen


def _camera(cell: Cell) -> tuple[list[float], list[float]]:
    """A view from above and a little to the side, on the side where most arms stand, far
    enough for the whole cell (machines and arms a metre up) to fit the picture."""
    boxes = [(*b.centre, b.top) for b in cell.boxes.values()]
    bases = [a.base for a in cell.arms.values()]
    points = boxes + bases + [(x, y, z + 0.9) for x, y, z in bases]
    lows = [(*b.centre, 0.0) for b in cell.boxes.values()]
    every = points + lows
    low = [min(p[k] for p in every) for k in range(3)]
    high = [max(p[k] for p in every) for k in range(3)]
    centre = [(lo + hi) / 2 for lo, hi in zip(low, high, strict=True)]
    radius = max(0.5, math.dist(low, high) / 2)
    behind = sum(1 if b[1] > centre[1] else -1 for b in bases)
    yaw = 160.0 if behind > 0 else -20.0  # yaw 0: the camera at -y, looking along +y
    distance = radius / math.sin(math.radians(FOV / 2)) * 0.8
    pb = cell.pb
    view = pb.computeViewMatrixFromYawPitchRoll(centre, distance, yaw, -35, 0, 2)
    projection = pb.computeProjectionMatrixFOV(FOV, WIDTH / HEIGHT, 0.05, 30)
    return list(view), list(projection)


def _pixel(
    point: tuple[float, ...], view: list[float], projection: list[float]
) -> tuple[float, float]:
    """Where a world point lands in the image (matrices are column-major, as PyBullet's)."""

    def apply(m: list[float], v: list[float]) -> list[float]:
        return [sum(m[c * 4 + r] * v[c] for c in range(4)) for r in range(4)]

    clip = apply(projection, apply(view, [*point, 1.0]))
    w = clip[3] or 1e-9
    return (clip[0] / w + 1) / 2 * WIDTH, (1 - clip[1] / w) / 2 * HEIGHT


def render(
    cell: Cell, timeline: Timeline, times: list[float], folder: Path, seconds: bool
) -> list[Keyframe]:
    """Draw each instant to folder/keyframe_NN.png and return what was drawn."""
    import numpy as np
    from PIL import Image, ImageDraw, ImageFont

    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.glob("keyframe_*.png"):
        stale.unlink()
    view, projection = _camera(cell)
    font, bold = ImageFont.load_default(size=11), ImageFont.load_default(size=13)
    strip = round(HEIGHT * CAPTION / (1 - CAPTION))
    frames = []
    for n, t in enumerate(times, 1):
        timeline.move_to(t)
        _, _, rgba, _, _ = cell.pb.getCameraImage(
            WIDTH,
            HEIGHT,
            view,
            projection,
            renderer=cell.pb.ER_TINY_RENDERER,
            lightDirection=[0.6, -0.4, 1.0],
            physicsClientId=cell.client,
        )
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
            x, y = _pixel(
                (arm.base[0], arm.base[1], max(arm.base[2] - 0.05, 0.0)), view, projection
            )
            _label(draw, (x, y + 8), robot, font, "#fff3b0")
        when = f"t = {t:.1f} s" if seconds else f"step {t:.2f}"
        draw.text((8, 6), when, fill="black", font=bold)
        for k, (robot, what) in enumerate(doing.items()):
            draw.text((8, HEIGHT + 4 + 14 * k), f"{robot}: {what}", fill="#222", font=font)
        path = folder / f"keyframe_{n:02d}.png"
        image.save(path, optimize=False)
        frames.append(Keyframe(t, path, doing))
    return frames


def _label(draw: Any, at: tuple[float, float], text: str, font: Any, fill: str) -> None:
    """A boxed label centred on `at`, kept inside the picture."""
    left, top, right, bottom = draw.textbbox((0, 0), text, font=font)
    w, h = right - left + 8, bottom - top + 6
    x = min(max(at[0] - w / 2, 2), WIDTH - w - 2)
    y = min(max(at[1] - h / 2, 2), HEIGHT - h - 2)
    draw.rounded_rectangle((x, y, x + w, y + h), radius=4, fill=fill, outline="#666")
    draw.text((x + 4 - left, y + 3 - top), text, fill="black", font=font)
