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

from imr.errors import ImrError, UserError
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
    #: the schedule's length now, and with the suggested zones (None: not worked out)
    makespan: float | None = None
    zoned_makespan: float | None = None

    def zones(self) -> list[dict[str, Any]]:
        """The suggested zones, each once."""
        unique = {json.dumps(c.suggested_zone()): c.suggested_zone() for c in self.contacts}
        return [z for z in unique.values() if z is not None]

    def zone_lines(self) -> list[str]:
        """One line per suggested zone, with what it costs when that was worked out."""
        cost = ""
        if self.makespan is not None and self.zoned_makespan is not None:
            unit = "s" if self.seconds else "steps"
            cost = (
                f"; with it the same plan takes {self.zoned_makespan:g} {unit} instead of "
                f"{self.makespan:g}"
            )
        return [
            f'suggested zone: {json.dumps(z)}  (add it to the scene\'s "zones"{cost})'
            for z in self.zones()
        ]

    @property
    def ok(self) -> bool:
        return not self.contacts and not self.unplaced and all(r.ok for r in self.reach)

    def lines(self) -> list[str]:
        """The reach of each robot, then one line per contact, then the verdict."""
        lines = [line for r in self.reach for line in r.lines()]
        lines += [f"error: {u}" for u in self.unplaced]
        lines += [c.line(self.seconds) for c in self.contacts]
        lines += self.zone_lines()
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
            "suggested_zones": self.zones(),
            "makespan": self.makespan,
            "zoned_makespan": self.zoned_makespan,
            "unplaced": self.unplaced,
            "contacts": [c.to_json() for c in self.contacts],
            "contact_lines": [c.line(self.seconds) for c in self.contacts],
            "zone_lines": self.zone_lines(),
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
    schedule = windows(rows)  # a malformed row is named before anything is built
    started = time.perf_counter()
    with Cell(scene) as cell:
        reach = check_reach(cell)
        timeline = Timeline(cell, plan_motions(cell, schedule))
        times = timeline.sample_times()
        contacts = find_contacts(cell, timeline, times, margin)
        frames = []
        if keyframes_to is not None:
            shots = instants(timeline, every, contacts)
            frames = render(cell, timeline, shots, keyframes_to, seconds)
        result = Check3D(reach, unplaced(cell), contacts, seconds, margin, len(times), frames)
    result.wall_time = time.perf_counter() - started
    return result


def zoned_makespan(
    run_dir: Path, scene: Scene, zones: list[dict[str, Any]], summary: dict[str, Any]
) -> float | None:
    """How long the run's plan takes with the suggested zones added, with the run's solver
    (a few seconds at most); None when it cannot be scheduled so."""
    from imr.graph import build_graph
    from imr.plan import load_plan
    from imr.solvers import SolverOptions, solve

    data = scene.model_dump(mode="json")
    taken = {z["id"] for z in data.get("zones") or []}
    data["zones"] = (data.get("zones") or []) + [z for z in zones if z["id"] not in taken]
    zoned = type(scene).model_validate(data)
    solver = str(summary.get("solver") or "fifo")
    try:
        plan = load_plan(run_dir / "plan.json", zoned)
        solved = solve(build_graph(zoned, plan), solver, SolverOptions(time_limit=5.0))
    except ImrError:
        return None
    return None if solved.schedule is None else float(solved.schedule.makespan)


def check_run(
    run_dir: Path, margin: float = MARGIN, every: float | None = None, draw: bool = True
) -> Check3D:
    """The 3D check of a run folder (`imr run --out`): writes check3d.json and, with
    `draw`, keyframes/keyframe_NN.png."""
    run_dir = Path(run_dir)
    if not run_dir.exists():
        raise UserError(f"{run_dir} does not exist: give the --out folder of a run")
    if not run_dir.is_dir():
        raise UserError(f"{run_dir} is a file, not a folder: give the --out folder of a run")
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
    if not isinstance(rows, list) or not isinstance(summary, dict):
        raise UserError(
            f"{run_dir}: schedule.json needs a 'schedule' list and summary.json an "
            "object (write them again with imr run --out)"
        )
    seconds = summary.get("time_unit") == "s"
    if not draw:  # pictures of an earlier check would contradict this one
        for stale in (run_dir / KEYFRAMES).glob("keyframe_*.png"):
            stale.unlink()
    result = check_cell(scene, rows, seconds, margin, run_dir / KEYFRAMES if draw else None, every)
    if result.zones() and (run_dir / "plan.json").is_file():
        result.makespan = max((float(r["end"]) for r in rows), default=0.0)
        result.zoned_makespan = zoned_makespan(run_dir, scene, result.zones(), summary)
    write_text(run_dir / RESULT, json.dumps(result.to_json(), indent=2, ensure_ascii=False) + "\n")
    return result
