"""The typer application and the one place where errors become exit codes.

Exit codes: 0 success; 1 bad input (the message says what to fix); 2 bad usage;
3 no schedule exists or none was found; 4 internal error (a bug in imr); 5 the run
stopped safely on a fault (injected with --fail; `imr resume` finishes it).
"""

from __future__ import annotations

import functools
import sqlite3
from collections.abc import Callable
from contextlib import AbstractContextManager, ExitStack
from contextvars import ContextVar
from typing import ParamSpec, TypeVar

import typer
from rich.console import Console

from imr.cli import APP_SETTINGS
from imr.errors import ImrError, InputError, InternalError, UserError
from imr.files import describe

app = typer.Typer(**APP_SETTINGS)


@app.callback()
def _group() -> None:
    """Keeps `imr` a group of commands even when `main()` has registered only one (typer
    would otherwise run that one command for every argument, its name included)."""


out = Console(highlight=False, soft_wrap=True)
err = Console(stderr=True, highlight=False, soft_wrap=True)

EXIT_INPUT, EXIT_NO_SCHEDULE, EXIT_INTERNAL, EXIT_STOPPED = 1, 3, 4, 5
EXIT_INTERRUPTED = 130  # Ctrl-C, as shells report a SIGINT

P = ParamSpec("P")
R = TypeVar("R")
T = TypeVar("T")

_RESOURCES: ContextVar[ExitStack | None] = ContextVar("imr_cli_resources", default=None)


def command_resource(manager: AbstractContextManager[T]) -> T:
    """Enter `manager` for the rest of the running command (a local model's server, say);
    it is left when the command ends, however it ends."""
    stack = _RESOURCES.get()
    if stack is None:
        raise InternalError("command_resource() outside a @friendly command")
    return stack.enter_context(manager)


def _with_resources(command: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
    with ExitStack() as stack:
        token = _RESOURCES.set(stack)
        try:
            return command(*args, **kwargs)
        finally:
            _RESOURCES.reset(token)


def friendly(command: Callable[P, R]) -> Callable[P, R]:
    """Turn imr's errors into one plain line each on stderr and a non-zero exit code."""

    @functools.wraps(command)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        try:
            return _with_resources(command, *args, **kwargs)
        except InputError as exc:
            for line in exc.lines():
                err.print(f"error: {line}", markup=False)
            raise typer.Exit(EXIT_INPUT) from None
        except UserError as exc:
            err.print(f"error: {exc}", markup=False)
            for hint in getattr(exc, "hints", ()):  # how to reword a refused instruction
                err.print(f"hint: {hint}", markup=False)
            raise typer.Exit(EXIT_INPUT) from None
        except InternalError as exc:
            err.print(f"internal error (please report): {exc}", markup=False)
            raise typer.Exit(EXIT_INTERNAL) from None
        except ImrError as exc:
            err.print(f"error: {exc}", markup=False)
            raise typer.Exit(EXIT_INPUT) from None
        except OSError as exc:  # a file the command touched: the path and what to do
            err.print(f"error: {describe(exc)}", markup=False)
            raise typer.Exit(EXIT_INPUT) from None
        except sqlite3.Error as exc:  # the LLM response cache
            err.print(
                f"error: the response cache cannot be used ({exc}); give another --cache file "
                "or --no-cache",
                markup=False,
            )
            raise typer.Exit(EXIT_INPUT) from None
        except KeyboardInterrupt:
            err.print("interrupted", markup=False)
            raise typer.Exit(EXIT_INTERRUPTED) from None

    return wrapper
