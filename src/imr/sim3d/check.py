"""The whole 3D check of a schedule: reach, then collisions along it, then keyframes.

`check_cell` works on a scene and schedule rows (schedule.json's); `check_run` on the
folder of `imr run --out`, where it also writes check3d.json and keyframes/*.png for the
report.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from imr.errors import UserError
from imr.files import write_text
from imr.scene import load_scene
from imr.scene.models import Scene
from imr.sim3d.cell import Cell
from imr.sim3d.collisions import MARGIN, Contact, find_contacts
from imr.sim3d.geometry import armed_robots
from imr.sim3d.keyframes import Keyframe, instants, render
from imr.sim3d.motion import Timeline, plan_motions, windows
from imr.sim3d.reach import RobotReach, check_reach, unplaced

RESULT = "check3d.json"
KEYFRAMES = "keyframes"


@dataclass
class Check3D:
    """What the 3D check found; `ok` when every point is reached and nothing touches."""

    reach: list[RobotReach]
    unplaced: list[str]
    contacts: list[Contact]
    seconds: bool
    margin: float
    samples: int
    keyframes: list[Keyframe] = field(default_factory=list)
    wall_time: float = 0.0

    @property
    def ok(self) -> bool:
        return not self.contacts and not self.unplaced and all(r.ok for r in self.reach)

    def lines(self) -> list[str]:
        """The reach of each robot, then one line per contact, then the verdict."""
        lines = [line for r in self.reach for line in r.lines()]
        lines += [f"error: {u}" for u in self.unplaced]
        lines += [c.line(self.seconds) for c in self.contacts]
        zones = [
            z
            for z in dict.fromkeys(json.dumps(c.suggested_zone()) for c in self.contacts if c.zone)
        ]
        lines += [f'suggested zone: {z}  (add it to the scene\'s "zones")' for z in zones]
        unreached = sum(len(r.problems) for r in self.reach)
        verdict = "passed" if self.ok else "FAILED"
        lines.append(
            f"3D check {verdict}: {unreached} unreachable point(s), {len(self.contacts)} "
            f"contact(s) closer than {self.margin * 100:.0f} cm at {self.samples} sampled "
            f"instants ({self.wall_time:.1f} s)"
        )
        return lines

    def to_json(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "margin_m": self.margin,
            "seconds": self.seconds,
            "samples": self.samples,
            "wall_time": round(self.wall_time, 3),
            "reach": [r.to_json() for r in self.reach],
            "unplaced": self.unplaced,
            "contacts": [c.to_json() for c in self.contacts],
            "contact_lines": [c.line(self.seconds) for c in self.contacts],
            "keyframes": [k.to_json() for k in self.keyframes],
        }


def check_cell(
    scene: Scene,
    rows: Sequence[Mapping[str, Any]],
    seconds: bool,
    margin: float = MARGIN,
    keyframes_to: Path | None = None,
    every: float | None = None,
) -> Check3D:
    """Reach and collisions of `scene` run along `rows`; keyframes into `keyframes_to`."""
    if not armed_robots(scene):
        raise UserError(
            "no robot names an arm model, so there is nothing to check in 3D: give a robot "
            '"arm": {"model": "kuka_iiwa", "height": 0.0, "yaw": 0} (docs/sim3d.md)'
        )
    started = time.perf_counter()
    with Cell(scene) as cell:
        reach = check_reach(cell)
        timeline = Timeline(cell, plan_motions(cell, windows(rows)))
        times = timeline.sample_times()
        contacts = find_contacts(cell, timeline, times, margin)
        frames = []
        if keyframes_to is not None:
            frames = render(cell, timeline, instants(timeline, every), keyframes_to, seconds)
        result = Check3D(reach, unplaced(cell), contacts, seconds, margin, len(times), frames)
    result.wall_time = time.perf_counter() - started
    return result


def check_run(
    run_dir: Path, margin: float = MARGIN, every: float | None = None, draw: bool = True
) -> Check3D:
    """The 3D check of a run folder (`imr run --out`): writes check3d.json and, with
    `draw`, keyframes/keyframe_NN.png."""
    run_dir = Path(run_dir)
    for name in ("scene.json", "schedule.json"):
        if not (run_dir / name).is_file():
            raise UserError(
                f"{run_dir} has no {name}: give the --out folder of a run that was scheduled"
            )
    scene = load_scene(run_dir / "scene.json")
    try:
        rows = json.loads((run_dir / "schedule.json").read_text())["schedule"]
        summary = json.loads((run_dir / "summary.json").read_text())
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise UserError(f"{run_dir}: schedule.json or summary.json is unreadable ({exc})") from None
    seconds = summary.get("time_unit") == "s"
    result = check_cell(scene, rows, seconds, margin, run_dir / KEYFRAMES if draw else None, every)
    write_text(run_dir / RESULT, json.dumps(result.to_json(), indent=2, ensure_ascii=False) + "\n")
    return result
