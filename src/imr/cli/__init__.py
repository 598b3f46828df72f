"""The `imr` command line: thin wrappers over the library."""

from __future__ import annotations

from imr.cli import (  # noqa: F401 (registers the commands)
    bench,
    bench_prompt,
    execution,
    inputs,
    llm,
    program,
    report,
    run,
    scheduling,
    tree,
)
from imr.cli.app import app


def main() -> None:
    app()


__all__ = ["app", "main"]
