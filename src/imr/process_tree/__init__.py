"""The operation process tree T (Section IV-B): model, loader, validation, branch choice."""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

from imr.errors import TreeError
from imr.jsonio import parse_model, read_json
from imr.process_tree.conditions import Context
from imr.process_tree.model import GENERAL, ProcessTree, TreeNode
from imr.process_tree.select import choose_branch
from imr.process_tree.validate import check_tree, paths


def parse_tree(data: Any, source: str = "tree") -> ProcessTree:
    tree = parse_model(ProcessTree, data, source, TreeError)
    problems = check_tree(tree)
    if problems:
        raise TreeError(source, problems)
    return tree


def load_tree(path: str | Path) -> ProcessTree:
    path = Path(path)
    return parse_tree(read_json(path, TreeError), str(path))


def default_tree_path() -> Path:
    return Path(str(resources.files(__name__) / "default_tree.json"))


@cache
def default_tree() -> ProcessTree:
    """The bundled tree, read once per process (it is frozen). It is not re-checked
    here: tests/process_tree/test_process_tree.py checks it, and the check costs more than a small
    run's planning."""
    return parse_model(ProcessTree, read_json(default_tree_path(), TreeError), "tree", TreeError)


__all__ = [
    "GENERAL",
    "Context",
    "ProcessTree",
    "TreeNode",
    "check_tree",
    "choose_branch",
    "default_tree",
    "default_tree_path",
    "load_tree",
    "parse_tree",
    "paths",
]
