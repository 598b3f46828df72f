"""`imr schedule`, `imr graph`, `imr jssp`: solving disjunctive graphs."""

from __future__ import annotations

import json
import math
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from imr import examples
from imr.cli.core import EXIT_NO_SCHEDULE, app, err, friendly, out
from imr.errors import UserError
from imr.graph import DisjunctiveGraph, build_graph, unallocate
from imr.graph.export import graph_to_dot, graph_to_json, schedule_graph_to_dot, schedule_rows
from imr.graph.jobshop import load_jssp
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.plan import load_plan
from imr.report.tables import operations_table, schedule_view, summary_line
from imr.scene import Scene, load_scene
from imr.solvers import SOLVERS, SolveResult, SolverOptions, solve

SolverName = StrEnum("SolverName", {name: name for name in SOLVERS})  # type: ignore[misc]

SceneArg = Annotated[Path | None, typer.Argument(help="Scene JSON file.", show_default=False)]
PlanArg = Annotated[Path | None, typer.Argument(help="Plan JSON file.", show_default=False)]
ExampleOpt = Annotated[
    str | None, typer.Option(help="Use a bundled example instead of SCENE and PLAN.")
]
#: `imr run`'s: an example gives the scene and the instruction.
RunExampleOpt = Annotated[
    str | None,
    typer.Option(help="Use a bundled example (its scene and instruction) instead of SCENE and "
                 "INSTRUCTION."),
]  # fmt: skip
SolverOpt = Annotated[SolverName, typer.Option(help="Scheduler.")]


def finite_seconds(value: float) -> float:
    """A time limit: a finite number of seconds above 0."""
    if not math.isfinite(value) or value <= 0:
        raise typer.BadParameter(f"{value} is not a time limit; give seconds above 0, e.g. 10")
    return value


TimeOpt = Annotated[
    float, typer.Option(help="Time limit in seconds (cpsat).", callback=finite_seconds)
]
WorkersOpt = Annotated[int, typer.Option(help="Search workers (cpsat), 1 to 64.", min=1, max=64)]
FlexOpt = Annotated[bool, typer.Option(help="Let the solver choose every allocation.")]


def load_inputs(
    scene: Path | None, plan: Path | None, example: str | None, flexible: bool
) -> tuple[Scene, DisjunctiveGraph]:
    """The scene and its graph G, from files or from a bundled example."""
    if example is not None:
        scene, plan = (
            examples.example_file(example, "scene.json"),
            examples.example_file(example, "plan.json"),
        )
    if scene is None or plan is None:
        raise UserError("give SCENE and PLAN files, or --example NAME (see `imr examples`)")
    loaded = load_scene(scene)
    graph = build_graph(loaded, load_plan(plan, loaded, flexible=flexible))
    return loaded, unallocate(graph) if flexible else graph


def solved(
    graph: DisjunctiveGraph, solver: str, time_limit: float, workers: int
) -> tuple[SolveResult, ScheduleGraph]:
    result = solve(graph, solver, SolverOptions(time_limit=time_limit, workers=workers))
    if result.schedule is None:
        err.print(f"no schedule: {result.status.value}: {result.message}", markup=False)
        raise typer.Exit(EXIT_NO_SCHEDULE)
    return result, orient(graph, result.schedule)


@app.command()
@friendly
def schedule(
    scene: SceneArg = None,
    plan: PlanArg = None,
    example: ExampleOpt = None,
    solver: SolverOpt = SolverName["fifo"],
    flexible: FlexOpt = False,
    time_limit: TimeOpt = 10.0,
    workers: WorkersOpt = 2,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of tables.")] = False,
    gantt: Annotated[Path | None, typer.Option(help="Write a Gantt chart (PNG/SVG/PDF).")] = None,
    wide: Annotated[
        bool, typer.Option(help="Print the full table by robot and step, however many steps.")
    ] = False,
) -> None:
    """Schedule a task plan in a scene and print the checked schedule."""
    if gantt is not None:
        from imr.report.gantt import check_format

        check_format(gantt)
    _, graph = load_inputs(scene, plan, example, flexible)
    result, f = solved(graph, solver.value, time_limit, workers)
    if gantt is not None:
        from imr.report.gantt import write_gantt  # matplotlib is slow to import

        write_gantt(f.graph, f.schedule, gantt)
    if as_json:
        doc = result.to_json() | {
            "graph": graph.name,
            "allocation": f.schedule.allocation,
            "schedule": schedule_rows(f),
        }
        out.print_json(json.dumps(doc))
        return
    out.print(schedule_view(f, out.size.width or 80, wide))
    out.print(operations_table(f))
    out.print(summary_line(result, graph.time_unit))
    if gantt is not None:
        out.print(f"Gantt chart written to {gantt}")


class GraphFormat(StrEnum):
    json = "json"
    dot = "dot"


@app.command()
@friendly
def graph(
    scene: SceneArg = None,
    plan: PlanArg = None,
    example: ExampleOpt = None,
    fmt: Annotated[GraphFormat, typer.Option("--format", help="json or dot.")] = GraphFormat.json,
    solve_with: Annotated[
        SolverName | None, typer.Option("--solve", help="Also solve and export F.")
    ] = None,
    flexible: FlexOpt = False,
    time_limit: TimeOpt = 10.0,
) -> None:
    """Export the disjunctive graph G (or, with --solve, the schedule graph F)."""
    _, g = load_inputs(scene, plan, example, flexible)
    f = solved(g, solve_with.value, time_limit, 2)[1] if solve_with is not None else None
    if fmt is GraphFormat.dot:
        typer.echo(schedule_graph_to_dot(f) if f is not None else graph_to_dot(g), nl=False)
    else:
        typer.echo(json.dumps(graph_to_json(g, f), indent=2))


@app.command()
@friendly
def jssp(
    file: Annotated[Path, typer.Argument(help="Job-shop instance in the standard text format.")],
    solver: SolverOpt = SolverName["cpsat"],
    time_limit: TimeOpt = 10.0,
    workers: WorkersOpt = 2,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Solve a classic job-shop instance; print makespan, status, bound and time."""
    g = load_jssp(file)
    result = solve(g, solver.value, SolverOptions(time_limit=time_limit, workers=workers))
    doc = {
        "instance": g.name,
        "jobs": len({n.workpiece for n in g.nodes}),
        "operations": len(g.nodes),
        "solver": result.solver,
        "status": result.status.value,
        "makespan": result.makespan,
        "lower_bound": result.lower_bound,
        "wall_time": round(result.wall_time, 3),
    }
    if as_json:
        typer.echo(json.dumps(doc))
    else:
        out.print(" ".join(f"{k}={v}" for k, v in doc.items()))
    if result.schedule is None:
        raise typer.Exit(EXIT_NO_SCHEDULE)
