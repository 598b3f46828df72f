"""Keyframes: the cell rendered at chosen instants, each robot labelled with what it does,
like the paper's keyframe figure. PyBullet's TinyRenderer draws on the CPU (no display);
matplotlib adds the labels and writes the PNG."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from imr.sim3d.cell import Cell
from imr.sim3d.motion import Timeline

WIDTH, HEIGHT = 640, 420
MAX_KEYFRAMES = 12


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
    """A view from above, on the robots' side of the machines, a little to the side."""
    boxes = [(*b.centre, b.top) for b in cell.boxes.values()]
    bases = [a.base for a in cell.arms.values()]
    points = boxes + bases
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    centre = [(min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2, 0.5]
    extent = max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
    behind = sum(1 if b[1] > centre[1] else -1 for b in bases)
    yaw = 160.0 if behind > 0 else -20.0  # yaw 0: the camera at -y, looking along +y
    pb = cell.pb
    view = pb.computeViewMatrixFromYawPitchRoll(centre, 0.9 * extent + 0.9, yaw, -42, 0, 2)
    projection = pb.computeProjectionMatrixFOV(50, WIDTH / HEIGHT, 0.05, 20)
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
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.glob("keyframe_*.png"):
        stale.unlink()
    view, projection = _camera(cell)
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
        image = np.reshape(np.asarray(rgba, dtype=np.uint8), (HEIGHT, WIDTH, 4))[:, :, :3]
        doing = {}
        fig = plt.figure(figsize=(WIDTH / 100, HEIGHT / 100), dpi=100)
        ax = fig.add_axes((0, 0, 1, 1))
        ax.imshow(image)
        ax.set_axis_off()
        for robot, arm in cell.arms.items():
            motion = timeline.doing(robot, t)
            doing[robot] = motion.window.label() if motion else "at home"
            x, y = _pixel((arm.base[0], arm.base[1], arm.base[2] + 0.95), view, projection)
            ax.text(
                x,
                y,
                f"{robot}\n{doing[robot]}",
                ha="center",
                va="bottom",
                fontsize=7,
                bbox={"boxstyle": "round", "fc": "white", "alpha": 0.85, "lw": 0.4},
            )
        for machine, box in cell.boxes.items():
            x, y = _pixel((*box.centre, 0.0), view, projection)
            ax.text(x, y, machine, ha="center", va="top", fontsize=7, color="#333")
        when = f"t = {t:.1f} s" if seconds else f"step {t:.2f}"
        ax.text(
            8,
            8,
            when,
            ha="left",
            va="top",
            fontsize=9,
            weight="bold",
            bbox={"fc": "white", "alpha": 0.85, "lw": 0},
        )
        path = folder / f"keyframe_{n:02d}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        frames.append(Keyframe(t, path, doing))
    return frames
