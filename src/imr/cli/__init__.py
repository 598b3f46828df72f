"""The `imr` command line: thin wrappers over the library.

Commands are registered by importing their modules, and importing all of them costs
seconds (OR-Tools, the OpenAI client, matplotlib, the bench). So `imr.cli.app` loads them
on first use, and `main()` loads only the modules of the command it was given: an editor
that validates a scene on every save does not wait for the solver to load. `imr --help`
loads none, nor typer: it is printed as plain text from `COMMANDS`, an index of every
command with its module and its one-line help. tests/cli/test_startup.py checks the index
against the registered commands (typer renders the same help from both, character for
character). Add a command to its module and a line here.
"""

from __future__ import annotations

import importlib
import itertools
import sys
from typing import Any, NamedTuple

TITLE = "Industrial multi-robot task planning, scheduling and program generation."
#: How the typer app is made, here so that the real app and the help index agree.
APP_SETTINGS: dict[str, Any] = {
    "name": "imr",
    "help": TITLE,
    "no_args_is_help": True,
    "add_completion": False,
    "pretty_exceptions_enable": False,
}


class Entry(NamedTuple):
    modules: tuple[str, ...]  # the modules under imr.cli that register it
    summary: str  # its line in `imr --help`
    group: bool = False  # a group of subcommands (`imr bench ...`)


#: Every command, in the order `imr --help` lists them.
COMMANDS: dict[str, Entry] = {
    "schedule": Entry(
        ("scheduling",), "Schedule a task plan in a scene and print the checked schedule."
    ),
    "graph": Entry(
        ("scheduling",), "Export the disjunctive graph G (or, with --solve, the schedule graph F)."
    ),
    "jssp": Entry(
        ("scheduling",),
        "Solve a classic job-shop instance; print makespan, status, bound and time.",
    ),
    "execute": Entry(
        ("execution",),
        "Run PROGRAM for PLAN in SCENE (in the sandbox); print the outcome and final status.",
    ),
    "validate": Entry(
        ("inputs",),
        "Check a scene (and optionally a plan or goals); print one line per problem.",
    ),
    "schema": Entry(("inputs",), "Print the JSON Schema of scene, plan or goals files."),
    "examples": Entry(
        ("inputs",), "List the bundled example cells (use them with --example NAME)."
    ),
    "program": Entry(
        ("program",),
        "Generate the program P for a plan, run it in the simulator, report the outcome.",
    ),
    "report": Entry(
        ("report",),
        "Rebuild the self-contained HTML report (and its PNG figures) of a run or a benchmark.",
    ),
    "run": Entry(
        ("run",),
        "Plan, schedule, generate the program, run it in the simulator and check the result.",
    ),
    "check3d": Entry(
        ("sim3d",),
        "Check a run in 3D: arm reach, collisions along its schedule, keyframes (sim3d extra).",
    ),
    "serve": Entry(
        ("serve",), "Serve the web app: load a cell, check what was understood, watch it run."
    ),
    "resume": Entry(
        ("resume",),
        "Finish a run that stopped on a fault: plan and run what remains of its goals.",
    ),
    "bench": Entry(
        ("bench", "bench_prompt"), "IMR-Bench: run methods, list and show tasks.", group=True
    ),
    "llm": Entry(("llm",), "Local models: an OpenAI-compatible server on this machine.", True),
    "tree": Entry(("tree",), "Validate, show and synthesize operation process trees.", True),
}
#: Every module that registers commands, in the order that lists them as `COMMANDS` does.
COMMAND_MODULES = tuple(dict.fromkeys(m for entry in COMMANDS.values() for m in entry.modules))


def load_commands(modules: tuple[str, ...] = COMMAND_MODULES) -> None:
    for name in modules:
        importlib.import_module(f"imr.cli.{name}")


def __getattr__(name: str) -> Any:
    if name == "app":  # the whole command line, every command registered
        load_commands()
        from imr.cli.core import app

        return app
    raise AttributeError(f"module 'imr.cli' has no attribute {name!r}")


def index_app() -> Any:
    """An app with every command's name and summary and no code behind them: enough to
    print `imr --help` without importing any command module."""
    import typer

    index = typer.Typer(**APP_SETTINGS)
    index.callback()(_never_run)
    for name, entry in COMMANDS.items():
        if entry.group:
            index.add_typer(typer.Typer(help=entry.summary), name=name)
        else:
            index.command(name, help=entry.summary)(_never_run)
    return index


def _never_run() -> None:  # pragma: no cover - the index only prints help
    raise RuntimeError("the command index has no commands to run")


def index_text() -> str:
    """`imr --help` as plain text, with nothing imported to draw it."""
    width = max(len(name) for name in COMMANDS)
    lines = [
        "Usage: imr [OPTIONS] COMMAND [ARGS]...",
        "",
        f"  {TITLE}",
        "",
        "Options:",
        "  --help  Show this message and exit.",
        "",
        "Commands:",
        *(f"  {name:<{width}}  {entry.summary}" for name, entry in COMMANDS.items()),
        "",
        "Run `imr COMMAND --help` for a command's arguments and options.",
    ]
    return "\n".join(lines) + "\n"


#: Options that name a file or folder: an empty value would silently mean "here".
PATH_OPTIONS = frozenset(
    ("--out", "-o", "--dot", "--gantt", "--cache", "--goals", "--plan", "--tree", "--model-file")
)


def _empty_path(args: list[str]) -> str | None:
    for option, value in itertools.pairwise(args):
        if option in PATH_OPTIONS and not value.strip():
            return option
    for arg in args:
        name, eq, value = arg.partition("=")
        if eq and name in PATH_OPTIONS and not value.strip():
            return name
    return None


def main() -> None:
    args = sys.argv[1:]
    empty = _empty_path(args)
    if empty is not None:
        sys.stderr.write(f"error: {empty} is empty: give a path (or leave the option out)\n")
        raise SystemExit(2)
    if args in ([], ["--help"]):
        sys.stdout.write(index_text())
        raise SystemExit(0 if args else 2)  # as click does: no command is a usage error
    try:
        if args[0] == "run" and "--help" not in args:  # its sandbox loads while imr does
            from imr.sandbox import prestart

            prestart()
        entry = COMMANDS.get(args[0])
        load_commands(entry.modules if entry is not None else COMMAND_MODULES)
        from imr.cli.core import app

        app()
    except KeyboardInterrupt:  # while loading (a command's own Ctrl-C is handled in it)
        sys.stderr.write("interrupted\n")
        raise SystemExit(130) from None
    except OSError as exc:  # printing help or a listing to a full disk or a closed pipe
        from imr.files import describe

        sys.stderr.write(f"error: cannot write the output: {describe(exc, '')}\n")
        raise SystemExit(1) from None


__all__ = [
    "COMMANDS",
    "COMMAND_MODULES",
    "TITLE",
    "Entry",
    "app",
    "index_app",
    "index_text",
    "load_commands",
    "main",
]
