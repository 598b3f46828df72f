"""A paraphrase batch as typed data: tasks with an instruction and the authored goals.

Layout (package data): `data/paraphrase/<batch>/tasks/<id>.json` (a `ParaphraseTask`) and
`data/paraphrase/<batch>/scenes/<id>.json` (scenes the batch's authors wrote); a task's
scene is one of those or a scene of IMR-Bench. Loading checks every task's goals
against its scene and that the cell can reach them (`compile_goals`), so a batch never
holds a task that no planner could pass.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pydantic import Field

from imr.bench.dataset import DatasetError, data_dir
from imr.errors import InputError, Problem
from imr.goals.compile import compile_goals
from imr.goals.models import GoalSpec
from imr.jsonio import parse_model, read_json
from imr.scene import Scene, parse_scene
from imr.scene.models import Id, Strict


class ParaphraseTask(Strict):
    id: Id
    scene: Id
    instruction: str = Field(min_length=1)
    style: str = Field(min_length=1, description="How it is written: work order, shift note...")
    goals: GoalSpec = Field(description="The authored end state: what the instruction asks.")
    notes: str = ""


@dataclass(frozen=True)
class ParaphraseBatch:
    name: str
    scenes: dict[str, Scene]
    tasks: list[ParaphraseTask]

    def scene_of(self, task: ParaphraseTask) -> Scene:
        return self.scenes[task.scene]


def paraphrase_dir() -> Path:
    return data_dir() / "paraphrase"


def batch_names(root: Path | None = None) -> list[str]:
    root = root or paraphrase_dir()
    return sorted(p.name for p in root.iterdir() if (p / "tasks").is_dir())


def _scenes(folders: list[Path], problems: list[Problem]) -> dict[str, Scene]:
    scenes: dict[str, Scene] = {}
    for folder in folders:
        for path in sorted(folder.glob("*.json")):
            try:
                scenes[path.stem] = parse_scene(read_json(path, DatasetError), str(path))
            except InputError as exc:
                problems += [Problem(f"{path.name}: {p.path}", p.message) for p in exc.problems]
    return scenes


def _task(path: Path, scenes: dict[str, Scene], problems: list[Problem]) -> ParaphraseTask | None:
    try:
        task = parse_model(ParaphraseTask, read_json(path, DatasetError), str(path), DatasetError)
    except InputError as exc:
        problems += [Problem(f"{path.name}: {p.path}", p.message) for p in exc.problems]
        return None
    if task.id != path.stem:
        problems.append(Problem(f"{path.name}: id", f"must match the file name ({path.stem!r})"))
    if task.scene not in scenes:
        problems.append(Problem(f"{path.name}: scene", f"unknown scene {task.scene!r}"))
        return None
    try:
        compile_goals(scenes[task.scene], task.goals, f"{path.name}: goals")
    except InputError as exc:
        problems += [Problem(f"{path.name}: {p.path}", p.message) for p in exc.problems]
        return None
    return task


def load_batch(name: str, root: Path | None = None) -> ParaphraseBatch:
    """Load and check one batch; `DatasetError` lists every problem."""
    root = root or paraphrase_dir()
    if name not in batch_names(root):
        from imr.errors import UnknownNameError

        raise UnknownNameError("paraphrase batch", name, batch_names(root))
    problems: list[Problem] = []
    scenes = _scenes([data_dir() / "scenes", root / name / "scenes"], problems)
    tasks = [
        t
        for path in sorted((root / name / "tasks").glob("*.json"))
        if (t := _task(path, scenes, problems)) is not None
    ]
    if problems:
        raise DatasetError(str(root / name), problems)
    return ParaphraseBatch(name, scenes, tasks)
