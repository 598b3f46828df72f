"""fault.json, checked before a resume trusts it: its shape against a model, and every id
it names against the run's scene. A hand-edited or corrupted run folder is refused with
one line per problem, located in the file (`state.workpieces.W9: ...`), never a KeyError
half-way through the resume."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from imr.errors import InputError, Problem
from imr.execution.result import FaultRecord
from imr.jsonio import parse_model
from imr.scene.models import Scene
from imr.scene.vocabulary import ProcessState
from imr.simulator.faults import DROPPED

ROBOT = "robot:"


class RunFolderError(InputError):
    """A stopped run's folder (fault.json and its scene) cannot be resumed as it is."""

    kind = "run folder"


class _Record(BaseModel):
    model_config = ConfigDict(extra="allow")


class RobotAtStop(_Record):
    place: str | None = None
    holding: str | None = None
    devices_on: list[str] = Field(default_factory=list)
    machine: str | None = None
    spot: str | None = None
    gripper: str | None = None


class WorkpieceAtStop(_Record):
    location: str
    states: list[ProcessState] = Field(default_factory=list)


class CellAtStop(_Record):
    robots: dict[str, RobotAtStop]
    workpieces: dict[str, WorkpieceAtStop]


class FaultFile(_Record):
    policy: str
    fault: FaultRecord
    completed: list[str] = Field(default_factory=list)
    interrupted: str = ""
    skipped: list[str] = Field(default_factory=list)
    state: CellAtStop


def check_fault_file(data: Any, scene: Scene, source: str) -> dict[str, Any]:
    """The record as a plain dict once its shape and every id in it fit `scene`."""
    record = parse_model(FaultFile, data, source, RunFolderError)
    problems = list(_id_problems(record, scene))
    if problems:
        raise RunFolderError(source, problems)
    return record.model_dump(mode="json")  # with every default the resume reads filled in


def _id_problems(record: FaultFile, scene: Scene) -> list[Problem]:
    out = []
    parts, machines, robots = scene.workpieces_by_id, scene.machines_by_id, scene.robots_by_id
    for wid, at in record.state.workpieces.items():
        where = f"state.workpieces.{wid}"
        if wid not in parts:
            out.append(Problem(where, f"the scene has no workpiece {wid!r}"))
        place = at.location
        held_by = place[len(ROBOT) :] if place.startswith(ROBOT) else None
        if held_by is not None and held_by not in robots:
            out.append(Problem(f"{where}.location", f"the scene has no robot {held_by!r}"))
        elif held_by is not None:
            holder = record.state.robots.get(held_by)
            if holder is None or holder.holding != wid:
                out.append(Problem(f"{where}.location",
                                   f"says {held_by!r} holds {wid}, but that robot's record "
                                   "holds something else"))  # fmt: skip
        elif held_by is None and place != DROPPED and place not in machines:
            out.append(Problem(f"{where}.location", f"the scene has no machine {place!r}"))
    out += [
        Problem("state.workpieces", f"workpiece {w!r} of the scene is missing")
        for w in parts
        if w not in record.state.workpieces
    ]
    for rid, robot in record.state.robots.items():
        where = f"state.robots.{rid}"
        if rid not in robots:
            out.append(Problem(where, f"the scene has no robot {rid!r}"))
        if robot.holding is not None and robot.holding not in parts:
            out.append(Problem(f"{where}.holding", f"the scene has no workpiece {robot.holding!r}"))
        elif robot.holding is not None:
            held = record.state.workpieces.get(robot.holding)
            if held is not None and held.location != f"{ROBOT}{rid}":
                says = f"holds {robot.holding}, whose record puts it elsewhere"
                out.append(Problem(f"{where}.holding", says))
        if robot.machine is not None and robot.machine not in machines:
            out.append(Problem(f"{where}.machine", f"the scene has no machine {robot.machine!r}"))
    out += [
        Problem("state.robots", f"robot {r!r} of the scene is missing")
        for r in robots
        if r not in record.state.robots
    ]
    if record.fault.robot is not None and record.fault.robot not in robots:
        out.append(Problem("fault.robot", f"the scene has no robot {record.fault.robot!r}"))
    return out
