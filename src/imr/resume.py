"""Resume after a fault: the state the cell stopped in becomes the start, the original
goals stay, and only what remains is planned, scheduled, generated and run.

A stopped run (`imr run ... --fail O4:detect_object`) records where every workpiece is,
with which process states, and what each robot holds (`fault.json`). From it:

- a part left in a gripper is **put down first**, by the robot that holds it: on the
  machine its tool is at if it reaches it and there is room, else on the interrupted
  transport's source, else its destination, else any machine of its workspace with room;
- a part that was **dropped** is out of the cell: the goals that need it are said, one
  line each, to be out of reach, and the rest still runs;
- every other part starts where it is, with the states it has, so a completed operation
  is never redone (its effect is in the state) and an interrupted one is planned again
  (a transport whose part never left, a process that did not happen).

The scene for planning is the cell after the put-downs; the simulator starts from the
recorded state itself and does the put-downs before the first operation.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from imr.errors import UserError
from imr.execution.fault_record import RunFolderError, check_fault_file
from imr.execution.result import ExecutionResult, FaultRecord
from imr.goals import GoalSpec
from imr.goals.models import WorkpieceGoal
from imr.jsonio import read_json
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType, ProcessState
from imr.simulator.faults import DROPPED

if TYPE_CHECKING:
    from imr.pipeline import RunOptions, RunResult

FAULT_FILE = "fault.json"


@dataclass(frozen=True)
class PutDown:
    """A part a robot still holds, and where it puts it down before anything else."""

    robot: str
    workpiece: str
    machine: str
    gripper: str

    def to_json(self) -> dict[str, str]:
        return {
            "robot": self.robot,
            "workpiece": self.workpiece,
            "machine": self.machine,
            "gripper": self.gripper,
        }


@dataclass(frozen=True)
class ResumePoint:
    scene: Scene  # the cell after the put-downs: where planning starts
    state: dict[str, Any]  # the recorded state the simulator starts from
    put_downs: tuple[PutDown, ...]
    lost: tuple[str, ...]  # parts out of the cell
    goals: GoalSpec | None  # the original goals that can still be reached (None: none)
    unreachable: tuple[str, ...]  # one line per goal out of reach
    notes: tuple[str, ...] = field(default=())

    def to_json(self) -> dict[str, Any]:
        return {
            "put_downs": [p.to_json() for p in self.put_downs],
            "lost": list(self.lost),
            "unreachable": list(self.unreachable),
            "notes": list(self.notes),
        }


def load_stopped_run(run_dir: Path) -> tuple[Scene, GoalSpec, dict[str, Any]]:
    """The scene, goals and fault record of a run that stopped on a fault."""
    from imr.goals import load_goals
    from imr.scene import load_scene

    if not run_dir.is_dir():
        raise UserError(f"{run_dir}: not a run directory (give the --out of `imr run`)")
    record_path = run_dir / FAULT_FILE
    if not record_path.exists():
        raise UserError(f"{run_dir}: the run did not stop on a fault ({FAULT_FILE} is missing)")
    goals_path = run_dir / "goals.json"
    if not goals_path.exists():
        raise UserError(
            f"{run_dir}: the run has no goals.json, and a resume keeps the original goals; "
            "plan the run from goals or with a planner that states them (the default)"
        )
    scene = load_scene(run_dir / "scene.json")
    goals = load_goals(goals_path)
    data = read_json(record_path, RunFolderError)
    record = check_fault_file(data, scene, str(record_path))
    return scene, goals, record


def resume_point(scene: Scene, goals: GoalSpec, record: dict[str, Any]) -> ResumePoint:
    """Where to start again (see the module)."""
    state = record["state"]
    places = {wid: s["location"] for wid, s in state["workpieces"].items()}
    lost = tuple(w for w, where in places.items() if where == DROPPED)
    put_downs = tuple(_put_downs(scene, state, record, places))
    for p in put_downs:
        places[p.workpiece] = p.machine
    kept, unreachable = _reachable_goals(goals, set(lost), record)
    resumed = _scene_at(scene, state, places, set(lost))
    notes = tuple(
        f"{p.workpiece} was in the {p.gripper} of {p.robot}: put down on {p.machine} first"
        for p in put_downs
    )
    return ResumePoint(resumed, state, put_downs, lost, kept, unreachable, notes)


def _put_downs(
    scene: Scene, state: dict[str, Any], record: dict[str, Any], places: dict[str, str]
) -> list[PutDown]:
    found = []
    interrupted = (record.get("fault") or {}).get("operation_data") or {}
    load = {m.id: 0 for m in scene.machines}
    for where in places.values():
        if where in load:
            load[where] += 1
    for rid, robot in state["robots"].items():
        part = robot.get("holding")
        if not part:
            continue
        at = robot.get("machine")
        choices = [at, interrupted.get("machine_1"), interrupted.get("machine_2")]
        choices += scene.robots_by_id[rid].workspace
        machine = next((m for m in choices if m and _room(scene, rid, m, load)), None)
        if machine is None:
            raise UserError(
                f"{part} is in the gripper of {rid}, and no machine it reaches has room to "
                "put it down: clear a place in its workspace and resume again"
            )
        load[machine] += 1
        found.append(PutDown(rid, part, machine, robot.get("gripper") or "magnetic_gripper"))
    return found


def _room(scene: Scene, robot: str, machine: str, load: dict[str, int]) -> bool:
    m = scene.machines_by_id.get(machine)
    if m is None or machine not in scene.robots_by_id[robot].workspace:
        return False
    if OperationType.TRANSPORT not in m.operations:
        return False
    return m.capacity is None or load[machine] < m.capacity


def _reachable_goals(
    goals: GoalSpec, lost: set[str], record: dict[str, Any]
) -> tuple[GoalSpec | None, tuple[str, ...]]:
    fault = record.get("fault") or {}
    how = f"during {fault.get('operation')} ({fault.get('skill')})" if fault else ""
    kept: list[WorkpieceGoal] = []
    unreachable: list[str] = []
    for goal in goals.goals:
        gone = [w for w in (goal.workpiece, goal.onto) if w in lost]
        if gone:
            unreachable.append(
                f"{goal.workpiece}: out of reach, {gone[0]} was dropped {how} and is out "
                "of the cell"
            )
        else:
            kept.append(goal)
    return (GoalSpec(goals=kept) if kept else None), tuple(unreachable)


def _scene_at(scene: Scene, state: dict[str, Any], places: dict[str, str], lost: set[str]) -> Scene:
    """The scene with every part where it is now and with the states it has."""
    workpieces = []
    for w in scene.workpieces:
        if w.id in lost:
            continue
        states = [ProcessState(s) for s in state["workpieces"][w.id]["states"]]
        onto = None if w.assemble_onto in lost else w.assemble_onto
        workpieces.append(
            w.model_copy(update={"location": None, "states": states, "assemble_onto": onto})
        )
    machines = [
        m.model_copy(update={"workpieces": [w for w, at in places.items() if at == m.id]})
        for m in scene.machines
    ]
    data = scene.model_dump(mode="json")
    data["machines"] = [m.model_dump(mode="json") for m in machines]
    data["workpieces"] = [w.model_dump(mode="json") for w in workpieces]
    return Scene.model_validate(data)


@dataclass
class ResumeResult:
    """A resume: what it found, the run of what remained (None when nothing did), and the
    final state either way."""

    point: ResumePoint
    original_goals: GoalSpec
    record: dict[str, Any]  # the stopped run's fault record
    run: RunResult | None
    execution: ExecutionResult  # the resumed run's, or the put-downs' alone

    @property
    def final_workpieces(self) -> dict[str, Any]:
        return dict(self.execution.final_state.get("workpieces", {}))

    def summary(self) -> dict[str, Any]:
        fault = FaultRecord.model_validate(self.record["fault"])
        return self.point.to_json() | {
            "previous_fault": fault.sentence(),
            "previous_completed": self.record.get("completed", []),
            "previous_interrupted": self.record.get("interrupted"),
            "previous_skipped": self.record.get("skipped", []),
            "nothing_left": self.run is None,
            "original_goal_unmet": original_goal_problems(
                self.original_goals, self.final_workpieces, set(self.point.lost)
            ),
        }


def resume(run_dir: Path, options: RunOptions) -> ResumeResult:
    """Plan, schedule, generate and run what remains of a stopped run (see the module)."""
    scene, goals, record = load_stopped_run(run_dir)
    return resume_from(scene, goals, record, options, str(run_dir))


def resume_from(
    scene: Scene, goals: GoalSpec, record: dict[str, Any], options: RunOptions, origin: str = ""
) -> ResumeResult:
    """`resume` on a scene, its goals and the stopped run's record (`StopRecord` data)."""
    from imr.execution import execute
    from imr.pipeline import run

    point = resume_point(scene, goals, record)
    start = {"state": point.state, "put_downs": [p.to_json() for p in point.put_downs]}
    if point.goals is None or not _left_to_do(point.scene, point.goals):
        alone = execute(point.scene, None, "", None, None, "continue", start)
        return ResumeResult(point, goals, record, None, alone)
    info = point.to_json() | {"from": origin}
    source = f"{origin}/goals.json" if origin else "the stopped run's goals"
    opts = replace(options, goals=point.goals, goals_source=source, start=start, resumed=info)
    result = run(point.scene, "", opts)
    empty = ExecutionResult(executable=False)
    return ResumeResult(point, goals, record, result, result.execution or empty)


def _left_to_do(scene: Scene, goals: GoalSpec) -> bool:
    from imr.errors import GoalsError
    from imr.goals import compile_goals

    try:
        compile_goals(scene, goals)
    except GoalsError as exc:
        if any("nothing to do" in p.message for p in exc.problems):
            return False
    return True


def original_goal_problems(
    goals: GoalSpec, workpieces: dict[str, Any], lost: set[str]
) -> list[str]:
    """The original goals that the final state does not satisfy (lost parts aside)."""
    unmet = []
    for goal in goals.goals:
        if goal.workpiece in lost or goal.onto in lost:
            continue
        now = workpieces.get(goal.workpiece)
        if now is None:
            unmet.append(f"{goal.workpiece}: not in the final state")
            continue
        if goal.destination and now["location"] != goal.destination:
            unmet.append(f"{goal.workpiece}: on {now['location']}, not {goal.destination}")
        for p in goal.processes:
            if RESULT_STATE[p.type] not in now["states"]:
                unmet.append(f"{goal.workpiece}: not {RESULT_STATE[p.type]}")
    return unmet
