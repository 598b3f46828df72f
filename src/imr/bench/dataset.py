"""IMR-Bench as typed data: scenes, and tasks with hand-written ground truth.

Layout (package data): `data/scenes/<scene id>.json` (a scene), `data/tasks/<task id>.json`
(a `BenchTask`). The loader validates everything: each scene, each ground-truth plan
against its scene, the tier limits, and that no two tasks are the same.

Ground truth is authored, never computed by the code it grades. Where two robots are truly
interchangeable for an operation, its allocation lists the `alternatives`; OC then counts
the generated robot as matching if it is the given robot or one of them (the best match).
"""

from __future__ import annotations

from enum import StrEnum
from functools import cached_property
from importlib import resources
from pathlib import Path

from pydantic import Field

from imr.errors import InputError, Problem
from imr.jsonio import parse_model, read_json
from imr.plan.models import Allocation, Operation, Precedence, TaskPlan
from imr.plan.validate import check_plan
from imr.scene import Scene, parse_scene
from imr.scene.models import Id, Strict


class DatasetError(InputError):
    kind = "benchmark dataset"


class Tier(StrEnum):
    SINGLE = "single"
    SIMPLE = "simple"
    COMPLEX = "complex"


#: (most robots used, most operations) per tier, as in Section V.
TIER_LIMITS = {Tier.SINGLE: (1, 5), Tier.SIMPLE: (3, 10), Tier.COMPLEX: (7, 24)}


class GTAllocation(Strict):
    operation: Id
    robot: Id
    alternatives: list[Id] = Field(
        default_factory=list, description="Other robots accepted as equally right."
    )


class GroundTruth(Strict):
    operations: list[Operation] = Field(min_length=1, description="O_GT")
    allocations: list[GTAllocation] = Field(description="A_GT")
    precedence: list[Precedence] = Field(description="Q_GT")
    makespan: int = Field(ge=1, description="TS(F_GT), the optimal makespan in steps")
    status: list[str] = Field(min_length=1, description="Status(P_GT), e.g. 'W1 is polished'")

    @cached_property
    def operations_by_id(self) -> dict[str, Operation]:
        return {op.id: op for op in self.operations}

    @cached_property
    def plan(self) -> TaskPlan:
        return TaskPlan(
            operations=self.operations,
            allocations=[
                Allocation(operation=a.operation, robot=a.robot) for a in self.allocations
            ],
            precedence=self.precedence,
        )


class BenchTask(Strict):
    id: Id
    tier: Tier
    scene: Id
    instruction: str = Field(min_length=1)
    ground_truth: GroundTruth
    notes: str = ""


class Dataset:
    def __init__(self, scenes: dict[str, Scene], tasks: list[BenchTask]) -> None:
        self.scenes = scenes
        self.tasks = tasks

    def task(self, task_id: str) -> BenchTask:
        for t in self.tasks:
            if t.id == task_id:
                return t
        from imr.errors import UnknownNameError

        raise UnknownNameError("benchmark task", task_id, [t.id for t in self.tasks])

    def scene_of(self, task: BenchTask) -> Scene:
        return self.scenes[task.scene]

    def tier(self, tier: Tier | None) -> list[BenchTask]:
        return [t for t in self.tasks if tier is None or t.tier is tier]


def data_dir() -> Path:
    return Path(str(resources.files("imr.bench") / "data"))


def _task_problems(task: BenchTask, scene: Scene) -> list[Problem]:
    gt = task.ground_truth
    problems = [Problem(f"ground_truth.{p.path}", p.message) for p in check_plan(scene, gt.plan)]
    for i, a in enumerate(gt.allocations):
        for alt in a.alternatives:
            if alt not in scene.robots_by_id:
                problems.append(
                    Problem(f"ground_truth.allocations[{i}].alternatives", f"unknown robot {alt!r}")
                )
    max_robots, max_ops = TIER_LIMITS[task.tier]
    robots = {a.robot for a in gt.allocations}
    if len(robots) > max_robots:
        problems.append(
            Problem(
                "tier",
                f"{task.tier.value} tasks use at most {max_robots} robots, this one {len(robots)}",
            )
        )
    if len(gt.operations) > max_ops:
        problems.append(
            Problem(
                "tier",
                f"{task.tier.value} tasks have at most {max_ops} operations, "
                f"this one {len(gt.operations)}",
            )
        )
    return problems


def load_dataset(root: Path | None = None) -> Dataset:
    """Load and validate every scene and task; `DatasetError` lists every problem."""
    root = root or data_dir()
    scenes: dict[str, Scene] = {}
    problems: list[Problem] = []
    for path in sorted((root / "scenes").glob("*.json")):
        try:
            scenes[path.stem] = parse_scene(read_json(path, DatasetError), str(path))
        except InputError as exc:
            problems += [Problem(f"{path.name}: {p.path}", p.message) for p in exc.problems]
    tasks: list[BenchTask] = []
    for path in sorted((root / "tasks").glob("*.json")):
        try:
            task = parse_model(BenchTask, read_json(path, DatasetError), str(path), DatasetError)
        except InputError as exc:
            problems += [Problem(f"{path.name}: {p.path}", p.message) for p in exc.problems]
            continue
        if task.id != path.stem:
            problems.append(
                Problem(f"{path.name}: id", f"must match the file name ({path.stem!r})")
            )
        if task.scene not in scenes:
            problems.append(Problem(f"{path.name}: scene", f"unknown scene {task.scene!r}"))
            continue
        problems += [
            Problem(f"{path.name}: {p.path}", p.message)
            for p in _task_problems(task, scenes[task.scene])
        ]
        tasks.append(task)
    seen: dict[tuple[str, str], str] = {}
    for t in tasks:
        key = (t.scene, " ".join(t.instruction.lower().split()))
        if key in seen:
            problems.append(Problem(f"{t.id}.json", f"same scene and instruction as {seen[key]}"))
        seen.setdefault(key, t.id)
    if problems:
        raise DatasetError(str(root), problems)
    return Dataset(scenes, tasks)
