"""Scenes: the industrial cell a task runs in (robots, machines, workpieces)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from imr.errors import SceneError
from imr.jsonio import parse_model, read_json
from imr.scene.checks import check_scene
from imr.scene.models import Machine, Robot, Scene, Workpiece


def parse_scene(data: Any, source: str = "scene") -> Scene:
    """Validate decoded JSON as a scene, shapes first, then every cross-reference."""
    scene = parse_model(Scene, data, source, SceneError)
    problems = check_scene(scene)
    if problems:
        raise SceneError(source, problems)
    return scene


def load_scene(path: str | Path) -> Scene:
    """Load and fully validate a scene JSON file."""
    path = Path(path)
    return parse_scene(read_json(path, SceneError), str(path))


__all__ = ["Machine", "Robot", "Scene", "Workpiece", "check_scene", "load_scene", "parse_scene"]
