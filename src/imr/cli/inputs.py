"""`imr validate`, `imr schema`, `imr examples`: checking and describing inputs."""

from __future__ import annotations

import json
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from imr import examples
from imr.cli.core import EXIT_INPUT, app, err, friendly, out
from imr.errors import UserError
from imr.goals import compile_goals, goals_schema, load_goals
from imr.plan import TaskPlan, load_plan
from imr.plan.warnings import scene_warnings
from imr.scene import Scene, load_scene
from imr.sim3d.reach import validate_lines


class SchemaName(StrEnum):
    scene = "scene"
    plan = "plan"
    goals = "goals"


@app.command()
@friendly
def validate(
    scene: Annotated[Path, typer.Argument(help="Scene JSON file.")],
    plan: Annotated[Path | None, typer.Option(help="Also validate this plan against it.")] = None,
    flexible: Annotated[bool, typer.Option(help="Allow operations without a robot.")] = False,
    goals: Annotated[
        Path | None, typer.Option(help="Also check these goals: can this cell reach them?")
    ] = None,
    strict: Annotated[
        bool, typer.Option(help="Treat warnings (what no plan could use) as errors: exit 1.")
    ] = False,
) -> None:
    """Check a scene (and optionally a plan or goals); print one line per problem.

    A robot, machine or part that no plan could use is a warning (an error with --strict).
    """
    loaded = load_scene(scene)
    reach, reached = validate_lines(loaded)  # the arms' reach: a scene that fails it is not ok
    if reached:
        out.print(
            f"ok: {scene}: {len(loaded.robots)} robots, {len(loaded.machines)} machines, "
            f"{len(loaded.workpieces)} workpieces"
        )
    warned = scene_warnings(loaded)
    for problem in warned:
        err.print(f"warning: {scene}: {problem}", markup=False, soft_wrap=True)
    for line in reach:
        (out if reached else err).print(line, markup=False, soft_wrap=True)
    if plan is not None:
        h = load_plan(plan, loaded, flexible=flexible)
        out.print(f"ok: {plan}: {len(h.operations)} operations, {len(h.allocations)} allocations")
    if goals is not None:
        spec = load_goals(goals)
        compiled = compile_goals(loaded, spec, str(goals))
        out.print(
            f"ok: {goals}: {len(spec.goals)} goals, reached by {len(compiled.plan.operations)} operations"
        )
    if not reached:
        err.print(f"error: {scene}: an arm cannot reach a point of its workspace (above)",
                  markup=False)  # fmt: skip
        raise typer.Exit(EXIT_INPUT)
    if strict and warned:
        err.print(f"error: {len(warned)} warning(s) and --strict", markup=False)
        raise typer.Exit(EXIT_INPUT)


@app.command()
@friendly
def schema(
    which: Annotated[SchemaName, typer.Argument(help="scene, plan or goals")],
    scene: Annotated[
        Path | None,
        typer.Option(help="For goals: restrict ids to this scene's workpieces and machines."),
    ] = None,
) -> None:
    """Print the JSON Schema of scene, plan or goals files."""
    if which is SchemaName.goals:
        loaded = load_scene(scene) if scene is not None else None
        out.print_json(json.dumps(goals_schema(loaded)))
        return
    if scene is not None:
        raise UserError("--scene goes with `imr schema goals` only")
    model = Scene if which is SchemaName.scene else TaskPlan
    out.print_json(json.dumps(model.model_json_schema()))


@app.command("examples")
def list_examples() -> None:
    """List the bundled example cells (use them with --example NAME)."""
    for name in examples.names():
        text = examples.example_file(name, "instruction.txt").read_text().strip()
        out.print(f"{name}: {text}")
