"""Bundled example cells, each a folder with scene.json, plan.json and instruction.txt."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from imr.errors import UnknownNameError


def names() -> list[str]:
    root = resources.files(__name__)
    return sorted(p.name for p in root.iterdir() if p.is_dir() and (p / "scene.json").is_file())


def example_file(name: str, filename: str) -> Path:
    """Path of `filename` in the bundled example `name`."""
    if name not in names():
        raise UnknownNameError("example", name, names())
    return Path(str(resources.files(__name__) / name / filename))
