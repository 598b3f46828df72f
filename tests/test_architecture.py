"""The import rule of docs/architecture.md: no import runs up the layers of
`tests/architecture.py`, none closes a loop, and the page shows the layers as they are."""

from __future__ import annotations

from pathlib import Path

from tests.architecture import (
    DOC,
    LAYERS,
    MOVED,
    PACKAGE,
    ROOT,
    generated,
    imports,
    layer_of,
    loops,
    upward,
)


def test_no_import_runs_up_the_layers_or_closes_a_loop() -> None:
    edges = imports()
    assert edges, "found no imports at all: the check is looking in the wrong place"
    assert upward(edges) == []
    assert loops(edges) == []


def test_every_part_of_the_package_has_its_layer() -> None:
    modules = {p.stem for p in PACKAGE.glob("*.py") if p.stem != "__init__"} - set(MOVED)
    packages = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    parts = modules | packages | {"imr"}
    assert parts - set(layer_of()) == set()
    listed = [part for layer in LAYERS for part in layer.parts]
    assert len(listed) == len(set(listed)), "a part is in two layers"


def _probe(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "imr"
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


def test_the_check_catches_a_deliberate_upward_import_and_a_loop(tmp_path: Path) -> None:
    """The check above could pass by seeing nothing: a probe package with one import from
    the model up to the pipeline (inside a function, as lazy imports are) and one loop."""
    root = _probe(
        tmp_path,
        {
            "__init__.py": "",
            "pipeline.py": "def run() -> None: ...\n",
            "scene/__init__.py": "",
            "scene/models.py": "def f() -> None:\n    from imr.pipeline import run\n",
            "graph/__init__.py": "from imr.solvers import solve\n",
            "solvers/__init__.py": "from imr.graph import build\n",
            "plan/__init__.py": (
                "from typing import TYPE_CHECKING\n"
                "if TYPE_CHECKING:\n    from imr.pipeline import run\n"  # names a type only
            ),
        },
    )
    edges = imports(root)
    found = upward(edges)
    assert any(
        v.startswith("imr.scene.models -> imr.pipeline: model imports from pipeline") for v in found
    ), found
    assert not any("imr.plan" in v for v in found)  # TYPE_CHECKING imports are not counted
    assert [sorted(loop) for loop in loops(edges)] == [["graph", "graph", "solvers"]]


def test_the_architecture_page_shows_the_layers_as_the_code_has_them() -> None:
    """Refresh with `.venv/bin/python -m tests.architecture --write`."""
    assert generated() in DOC.read_text(encoding="utf-8")


#: Tests of the project as a whole, not of one module.
WHOLE_PROJECT = {"architecture", "constraints", "end_to_end", "network_guard"}


def test_the_tests_mirror_the_package() -> None:
    """tests/<part>/ holds the tests of src/imr/<part>/; tests/test_<module>.py those of a
    top-level module (or of the project as a whole)."""
    tests = ROOT / "tests"
    for folder in tests.iterdir():
        if folder.is_dir() and folder.name not in ("data", "__pycache__"):
            assert (PACKAGE / folder.name / "__init__.py").is_file(), f"tests/{folder.name}/"
            assert (folder / "__init__.py").is_file(), f"tests/{folder.name}/__init__.py"
    for path in tests.glob("test_*.py"):
        name = path.stem.removeprefix("test_")
        home = (PACKAGE / f"{name}.py").is_file() and name not in MOVED
        assert home or name in WHOLE_PROJECT, path.name


def test_the_old_paths_of_moved_modules_still_work() -> None:
    """For one release: `imr.checker` and the others re-export their new home's names."""
    import importlib

    for old, home in MOVED.items():
        shim = importlib.import_module(f"imr.{old}")
        new = importlib.import_module(f"imr.{home}.{old}")
        assert shim.__all__, old
        for name in shim.__all__:
            assert getattr(shim, name) is getattr(new, name), f"imr.{old}.{name}"
