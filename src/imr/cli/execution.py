"""`imr execute`: run a robot program in the simulated cell, in the schedule's order."""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from imr import examples
from imr.cli.core import EXIT_INPUT, app, err, friendly, out
from imr.cli.scheduling import (
    ExampleOpt,
    PlanArg,
    SceneArg,
    SolverName,
    SolverOpt,
    load_inputs,
    solved,
)
from imr.errors import UserError
from imr.execution import ExecutionResult, execute
from imr.files import read_text


def _trace_table(result: ExecutionResult) -> Table:
    table = Table(title="Trace by robot and step")
    for col in ("robot", "step", "operation", "skills"):
        table.add_column(col)
    rows: dict[tuple[str, int, str], list[str]] = defaultdict(list)
    for entry in result.trace:
        rows[entry.robot or "", entry.step, entry.operation or ""].append(entry.skill)
    for (robot, step, op), skills in sorted(rows.items()):
        table.add_row(escape(robot), str(step), escape(op), ", ".join(skills))
    return table


@app.command("execute")
@friendly
def execute_command(
    scene: SceneArg = None,
    plan: PlanArg = None,
    program: Annotated[Path | None, typer.Argument(help="Program file (Python).")] = None,
    example: ExampleOpt = None,
    solver: SolverOpt = SolverName["fifo"],
    as_json: Annotated[bool, typer.Option("--json", help="Print the result as JSON.")] = False,
) -> None:
    """Run PROGRAM for PLAN in SCENE (in the sandbox); print the outcome and final status."""
    if example is not None:
        program = program or examples.example_file(example, "program.py")
    if program is None:
        raise UserError("give SCENE, PLAN and PROGRAM files, or --example NAME")
    try:
        source = read_text(program, "program")
    except OSError as exc:
        raise UserError(f"{program}: cannot read the program ({exc.strerror})") from None
    loaded, graph = load_inputs(scene, plan, example, flexible=False)
    _, f = solved(graph, solver.value, 10.0, 2)
    result = execute(loaded, f, source)
    if as_json:
        out.print_json(json.dumps(result.model_dump(mode="json")))
    else:
        out.print(_trace_table(result))
        out.print(f"executable: {'yes' if result.executable else 'no'} ({result.steps} steps)")
        out.print("status: " + ("; ".join(result.status) or "nothing changed"))
    if result.error is not None:
        err.print(f"error: {program}: {result.error.sentence()}", markup=False)
        raise typer.Exit(EXIT_INPUT)
