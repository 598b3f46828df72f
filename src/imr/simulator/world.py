"""The symbolic cell: where robots and workpieces are, what robots hold, which devices
are on, which processes each workpiece has undergone.

Skills (`imr.skills`) read and change it; they raise `SkillError` when a precondition
fails. The executor (`imr.execution`) tells it which operation is running, so that a
skill can refuse to move a robot the operation is not allocated to.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from imr.errors import ImrError
from imr.scene.models import Machine, Scene
from imr.simulator.faults import Injector
from imr.simulator.values import HOME, HOME_PLACE, Place, ScenePoint

#: Standard point names every machine has (a scene may give their coordinates).
STANDARD_POINTS = ("Photo_Point", "Place_Point")


class SkillError(ImrError):
    """A skill's precondition failed: names the skill and the condition."""

    def __init__(self, skill: str, message: str) -> None:
        self.skill, self.message = skill, message
        super().__init__(f"{skill}: {message}")


class FaultError(ImrError):
    """A fault injected on purpose (`imr.simulator.faults`): the skill call failed the way
    a real cell's does, and the cell is left as that kind of fault leaves it."""

    def __init__(self, kind: str, skill: str, message: str) -> None:
        self.kind, self.skill, self.message = kind, skill, message
        super().__init__(f"{skill}: {message}")


class ConflictError(ImrError):
    """Two operations collided at run time in a way the schedule should have excluded."""

    def __init__(self, message: str, skill: str | None = None) -> None:
        self.skill = skill
        super().__init__(message)


@dataclass
class RobotState:
    place: Place = HOME_PLACE
    holding: str | None = None
    gripper: str | None = None  # the gripper that holds it
    devices_on: set[str] = field(default_factory=set)


@dataclass
class WorkpieceState:
    location: str  # a machine id, or "robot:<id>" while held
    states: set[str] = field(default_factory=set)


@dataclass(frozen=True)
class Fact:
    """One element of Status(P): a workpiece's new position or a process it underwent."""

    workpiece: str
    kind: str  # "at" or "is"
    value: str

    def __str__(self) -> str:
        return f"{self.workpiece} {self.kind} {self.value}"


class ReadOnly(Mapping[str, Any]):
    """Scene data as programs see it: readable by key, never writable."""

    what = "scene data"

    def __init__(self, data: dict[str, Any]) -> None:
        self._data = data

    def __getitem__(self, key: str) -> Any:
        if key not in self._data:
            raise KeyError(f"{self.what} has no {key!r} (it has: {', '.join(self._data)})")
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __setitem__(self, key: str, value: Any) -> None:
        raise TypeError("scene data is read-only")


class MachineData(ReadOnly):
    """A machine's scene data: `machine_1['Points']['Photo_Point']`, `machine_1['Name']`."""

    what = "machine data"

    def __init__(self, machine: Machine) -> None:
        points = {name: tuple(xyz) for name, xyz in machine.points.items()}
        for name in STANDARD_POINTS:
            points.setdefault(name, (0.0, 0.0, 0.0))
        named = {n: ScenePoint(machine.id, n, xyz) for n, xyz in points.items()}
        super().__init__(
            {
                "Name": machine.id,
                "Kind": machine.kind.value,
                "Operations": tuple(op.value for op in machine.operations),
                "Mounted_Camera": machine.mounted_camera,
                "Points": ReadOnly(named),
            }
        )
        self.id = machine.id

    def __repr__(self) -> str:
        return f"<machine {self.id!r}>"


class World:
    """The cell's state, built from a scene."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.robots = {r.id: RobotState() for r in scene.robots}
        self.workpieces = {
            w.id: WorkpieceState(scene.initial_location[w.id], {s.value for s in w.states})
            for w in scene.workpieces
        }
        self.machine_data = {m.id: MachineData(m) for m in scene.machines}
        self.initial = self.snapshot()["workpieces"]
        self.busy: dict[str, str] = {}  # exclusive machine -> operation processing on it
        self.operation: str | None = None  # the operation whose program is running
        self.operation_robot: str | None = None
        self.step = 0
        self.serial = 0
        self.trace: list[dict[str, Any]] = []
        self.injector: Injector | None = None  # faults to inject, when asked for

    def start_from(self, state: dict[str, Any]) -> None:
        """Put the cell in a recorded state (`stop_state`), to resume a stopped run."""
        for rid, r in state.get("robots", {}).items():
            robot = self.robots[rid]
            machine = r.get("machine")
            robot.place = Place(machine, r.get("spot") or HOME) if machine else HOME_PLACE
            robot.holding, robot.gripper = r.get("holding"), r.get("gripper")
            robot.devices_on = set(r.get("devices_on", []))
        for wid, w in state.get("workpieces", {}).items():
            if wid in self.workpieces:
                self.workpieces[wid] = WorkpieceState(w["location"], set(w["states"]))

    def stop_state(self) -> dict[str, Any]:
        """Everything a resume needs: every part's place and states, and where each robot
        is, what it holds in which gripper and which devices are on."""
        snapshot = self.snapshot()
        for rid, r in self.robots.items():
            snapshot["robots"][rid].update(
                {"machine": r.place.machine, "spot": r.place.spot, "gripper": r.gripper}
            )
        return snapshot

    def next_serial(self) -> int:
        self.serial += 1
        return self.serial

    def contents(self, machine: str) -> list[str]:
        return sorted(w for w, s in self.workpieces.items() if s.location == machine)

    def is_full(self, machine: str) -> bool:
        cap = self.scene.machines_by_id[machine].capacity
        return cap is not None and len(self.contents(machine)) >= cap

    def snapshot(self) -> dict[str, Any]:
        return {
            "robots": {
                rid: {
                    "place": str(r.place),
                    "holding": r.holding,
                    "devices_on": sorted(r.devices_on),
                }
                for rid, r in self.robots.items()
            },
            "workpieces": {
                wid: {"location": w.location, "states": sorted(w.states)}
                for wid, w in self.workpieces.items()
            },
        }

    def status(self) -> list[Fact]:
        """Status(P): workpiece state changes relative to the initial scene (Section V-A)."""
        facts = []
        for wid, now in self.snapshot()["workpieces"].items():
            before = self.initial[wid]
            if now["location"] != before["location"]:
                where = now["location"]
                where = f"held by {where[6:]}" if where.startswith("robot:") else where
                held = where.startswith("held by ")
                facts.append(Fact(wid, "held by" if held else "at", where.removeprefix("held by ")))
            facts += [Fact(wid, "is", s) for s in now["states"] if s not in before["states"]]
        return sorted(facts, key=lambda f: (f.workpiece, f.kind, f.value))

    # --- context the executor sets and skills use --------------------------------------

    def program_line(self) -> int | None:
        """The line of the running program that called the current skill."""
        import sys

        frame = sys._getframe(1)
        while frame is not None:
            if frame.f_code.co_filename == PROGRAM_FILENAME:
                return frame.f_lineno
            frame = frame.f_back  # type: ignore[assignment]
        return None

    def record(self, skill: str, robot: str | None, detail: str) -> None:
        self.trace.append(
            {
                "step": self.step + 1,
                "operation": self.operation,
                "robot": robot or self.operation_robot,
                "skill": skill,
                "line": self.program_line(),
                "detail": detail,
            }
        )


PROGRAM_FILENAME = "<program>"
