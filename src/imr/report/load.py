"""A run directory read back for the report: every file optional, every unreadable one
noted, nothing fatal. The report is built from these files only, so `imr report DIR`
rebuilds it from what `imr run --out DIR` left, even for a run that stopped early."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from imr.graph.model import Arc, ArcKind, DisjunctiveGraph, Node, Resources
from imr.graph.schedule_graph import ScheduleGraph
from imr.graph.schedules import Cell, Schedule, Slot, robot_timeline
from imr.scene.models import Scene

RUN_FILES = (
    "summary.json",
    "instruction.txt",
    "scene.json",
    "plan.json",
    "graph.json",
    "schedule.json",
    "program.py",
    "trace.json",
    "status.json",
    "tree.json",
)


@dataclass
class RunFiles:
    root: Path
    summary: dict[str, Any] = field(default_factory=dict)
    instruction: str | None = None
    scene: Scene | None = None
    plan: dict[str, Any] | None = None
    graph: dict[str, Any] | None = None
    schedule: dict[str, Any] | None = None
    program: str | None = None
    trace: list[dict[str, Any]] | None = None
    status: dict[str, Any] | None = None
    tree: dict[str, Any] | None = None
    problems: list[str] = field(default_factory=list)  # files that could not be read

    @property
    def rows(self) -> list[dict[str, Any]]:
        """schedule.json's rows: operation, type, workpiece, machines, robot, start, end."""
        rows = (self.schedule or {}).get("schedule") or []
        return [
            r
            for r in rows
            if isinstance(r, dict)
            and "operation" in r
            and isinstance(r.get("start"), int)
            and isinstance(r.get("end"), int)
        ]

    @property
    def slots(self) -> list[Slot]:
        return [
            Slot(str(r["operation"]), int(r["start"]), int(r["end"]), r.get("robot"))
            for r in self.rows
        ]

    @property
    def makespan(self) -> int:
        return max((s.end for s in self.slots), default=0)

    @property
    def seconds(self) -> bool:
        """A timed run: its schedule is in seconds, not unit steps."""
        unit = self.summary.get("time_unit") or (self.graph or {}).get("time_unit")
        return unit == "s"

    @property
    def events(self) -> list[int]:
        """The times at which an operation starts or ends, from 0 to the makespan: where
        the report's timeline and step slider stop in a timed run (every step otherwise)."""
        if not self.seconds:
            return list(range(self.makespan + 1))
        return sorted({0, *(s.start for s in self.slots), *(s.end for s in self.slots)})

    @property
    def operations(self) -> dict[str, dict[str, Any]]:
        """Operation id -> its fields (plan.json first, else the graph's vertices)."""
        ops = (self.plan or {}).get("operations") or (self.graph or {}).get("vertices") or []
        return {str(o["id"]): o for o in ops if isinstance(o, dict) and "id" in o}

    @property
    def allocation(self) -> dict[str, str]:
        robots = {s.op: s.robot for s in self.slots if s.robot is not None}
        if robots:
            return robots
        allocations = (self.plan or {}).get("allocations") or []
        return {str(a["operation"]): str(a["robot"]) for a in allocations}

    @property
    def precedence(self) -> list[tuple[str, list[str]]]:
        entries = (self.plan or {}).get("precedence") or []
        return [(str(p["workpiece"]), [str(o) for o in p["operations"]]) for p in entries]

    def schedule_graph(self) -> ScheduleGraph | None:
        """F rebuilt from graph.json and schedule.json (enough for `waits_for`)."""
        if self.graph is None or "schedule_graph" not in self.graph or not self.slots:
            return None
        try:
            allocation = self.allocation
            nodes = tuple(
                Node(
                    id=str(v["id"]),
                    index=int(v["index"]),
                    type=str(v["type"]),
                    workpiece=str(v["workpiece"]),
                    duration=int(v["duration"]),
                    machine_1=str(v["machine_1"]),
                    machine_2=v.get("machine_2"),
                    robot=allocation.get(str(v["id"]), v.get("robot")),
                    candidates=tuple(v.get("candidates") or ()),
                )
                for v in self.graph["vertices"]
            )
            arcs = tuple(arc_of(a) for a in self.graph["schedule_graph"])
            graph = DisjunctiveGraph(nodes, arcs_of(self.graph, "conjunctive"), (), (), Resources())
            return ScheduleGraph(graph, Schedule.of(self.slots), arcs)
        except (KeyError, TypeError, ValueError) as exc:
            self.problems.append(f"graph.json: cannot rebuild F ({type(exc).__name__}: {exc})")
            return None

    def timeline(self) -> dict[str, list[Cell]] | None:
        """The paper's execution panel by robot (`imr.graph.schedules.robot_timeline`)."""
        if not self.slots:
            return None
        f = self.schedule_graph()
        waits: dict[str, str | None] = {}
        if f is not None:
            try:
                waits = f.waits_for()
            except KeyError as exc:
                self.problems.append(f"graph.json and schedule.json disagree on {exc}")
        return robot_timeline(Schedule.of(self.slots), waits)


def arc_of(doc: dict[str, Any]) -> Arc:
    return Arc(str(doc["from"]), str(doc["to"]), ArcKind(doc["kind"]), doc.get("resource"))


def arcs_of(graph: dict[str, Any], key: str) -> tuple[Arc, ...]:
    return tuple(arc_of(a) for a in graph.get(key) or ())


def read_run(root: Path) -> RunFiles:
    files = RunFiles(root)

    def text(name: str) -> str | None:
        path = root / name
        if not path.is_file():
            return None
        try:
            return path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            files.problems.append(f"{name}: cannot be read ({exc})")
            return None

    def doc(name: str, kind: type) -> Any:
        raw = text(name)
        if raw is None:
            return None
        try:
            value = json.loads(raw)
        except (ValueError, RecursionError) as exc:  # bad JSON, huge numbers, deep nesting
            files.problems.append(f"{name}: not usable JSON ({exc})")
            return None
        if not isinstance(value, kind):
            files.problems.append(f"{name}: expected a JSON {kind.__name__}")
            return None
        return value

    files.summary = doc("summary.json", dict) or {}
    instruction = text("instruction.txt")
    files.instruction = instruction.strip() if instruction is not None else None
    scene = doc("scene.json", dict)
    if scene is not None:
        try:
            files.scene = Scene.model_validate(scene)
        except ValidationError as exc:
            files.problems.append(f"scene.json: not a valid scene ({exc.error_count()} errors)")
    files.plan = doc("plan.json", dict)
    files.graph = doc("graph.json", dict)
    files.schedule = doc("schedule.json", dict)
    files.program = text("program.py")
    files.trace = doc("trace.json", list)
    files.status = doc("status.json", dict)
    files.tree = doc("tree.json", dict)
    return files
