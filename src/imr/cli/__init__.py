"""The `imr` command line: thin wrappers over the library."""

from __future__ import annotations

from imr.cli import execution, inputs, program, run, scheduling, tree  # noqa: F401 (registers commands)
from imr.cli.app import app


def main() -> None:
    app()


__all__ = ["app", "main"]
