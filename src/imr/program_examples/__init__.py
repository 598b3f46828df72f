"""The program examples E: instruction, scene, plan and a hand-written correct program.

They are the input of tree synthesis (`imr.process_tree`) and the prompt of the "w/o T"
ablation (`imr.programs`); both use them, so they sit below both. Bundled ones live here,
one folder per example (`<name>/`); any folder of the same layout works.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from imr.errors import UserError
from imr.plan import TaskPlan, load_plan
from imr.scene import Scene, load_scene


@dataclass(frozen=True)
class ProgramExample:
    name: str
    instruction: str
    scene: Scene
    plan: TaskPlan
    program: str


def bundled_examples_dir() -> Path:
    return Path(str(resources.files(__name__)))


def load_example(folder: Path) -> ProgramExample:
    files = {f: folder / f for f in ("instruction.txt", "scene.json", "plan.json", "program.py")}
    missing = [name for name, path in files.items() if not path.is_file()]
    if missing:
        raise UserError(f"{folder}: a program example needs {', '.join(missing)}")
    scene = load_scene(files["scene.json"])
    return ProgramExample(
        name=folder.name,
        instruction=files["instruction.txt"].read_text(encoding="utf-8").strip(),
        scene=scene,
        plan=load_plan(files["plan.json"], scene),
        program=files["program.py"].read_text(encoding="utf-8"),
    )


def load_examples(directory: Path | None = None) -> list[ProgramExample]:
    """Every example folder under `directory` (default: the bundled E), by name."""
    root = directory or bundled_examples_dir()
    if not root.is_dir():
        raise UserError(f"{root}: not a folder of program examples")
    folders = sorted(p for p in root.iterdir() if p.is_dir() and not p.name.startswith("_"))
    if not folders:
        raise UserError(f"{root}: holds no program example folders")
    return [load_example(f) for f in folders]
