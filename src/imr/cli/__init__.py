"""The `imr` command line: thin wrappers over the library.

Commands are registered by importing their modules, and importing all of them costs
seconds (OR-Tools, the OpenAI client, matplotlib, the bench). So `imr.cli.app` loads them
on first use, and `main()` loads only the module of a light command (`validate`,
`schema`, `examples`): an editor that validates a scene on every save does not wait for
the solver to load. tests/test_startup.py checks which modules each path imports.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any

from imr.cli.core import app as _app

#: Every module that registers commands.
COMMAND_MODULES = (
    "bench",
    "bench_prompt",
    "execution",
    "inputs",
    "llm",
    "program",
    "report",
    "run",
    "scheduling",
    "tree",
)
#: Commands whose module is all they need, by name.
LIGHT_COMMANDS = {"validate": "inputs", "schema": "inputs", "examples": "inputs"}


def load_commands(modules: tuple[str, ...] = COMMAND_MODULES) -> None:
    for name in modules:
        importlib.import_module(f"imr.cli.{name}")


def __getattr__(name: str) -> Any:
    if name == "app":  # the whole command line, every command registered
        load_commands()
        return _app
    raise AttributeError(f"module 'imr.cli' has no attribute {name!r}")


def main() -> None:
    command = sys.argv[1] if len(sys.argv) > 1 else ""
    load_commands((LIGHT_COMMANDS[command],) if command in LIGHT_COMMANDS else COMMAND_MODULES)
    _app()


__all__ = ["COMMAND_MODULES", "LIGHT_COMMANDS", "app", "load_commands", "main"]
