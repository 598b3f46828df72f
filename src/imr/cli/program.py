"""`imr program`: generate a robot program for a plan, check it in the simulator."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from imr.cli.core import EXIT_INPUT, app, err, friendly, out
from imr.cli.llm_options import BaseUrlOpt, CacheOpt, ModelOpt, NoCacheOpt, OfflineOpt, backend
from imr.cli.scheduling import (
    ExampleOpt,
    PlanArg,
    SceneArg,
    SolverName,
    SolverOpt,
    load_inputs,
    solved,
)
from imr.examples import example_file
from imr.execution import execute
from imr.files import write_text
from imr.plan import load_plan
from imr.plan.effects import plan_effects
from imr.process_tree import load_tree
from imr.programs.generators import GENERATORS, GenerationInputs, generate

GeneratorName = typer.Option(help=f"One of: {', '.join(GENERATORS)}.")


@app.command("program")
@friendly
def program_command(
    scene: SceneArg = None,
    plan: PlanArg = None,
    example: ExampleOpt = None,
    generator: Annotated[str, GeneratorName] = "tree",
    tree: Annotated[Path | None, typer.Option(help="Process tree JSON (default: bundled).")] = None,
    solver: SolverOpt = SolverName["fifo"],
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="Write the program here.")
    ] = None,
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    cache: CacheOpt = None,
    offline: OfflineOpt = False,
    no_cache: NoCacheOpt = False,
    rounds: Annotated[int, typer.Option(help="LLM repair rounds.")] = 2,
) -> None:
    """Generate the program P for a plan, run it in the simulator, report the outcome."""
    loaded, graph = load_inputs(scene, plan, example, flexible=False)
    plan_path = example_file(example, "plan.json") if example else plan
    assert plan_path is not None  # load_inputs has checked it
    task_plan = load_plan(plan_path, loaded)
    _, f = solved(graph, solver.value, 10.0, 2)
    inputs = GenerationInputs(
        scene=loaded,
        plan=task_plan,
        f=f,
        tree=load_tree(tree) if tree else None,
        llm=backend(model, base_url, cache, offline, no_cache) if generator != "tree" else None,
        repair_rounds=rounds,
    )
    _, source = generate(generator, inputs)
    if output is not None:
        write_text(output, source)
    else:
        out.print(source, markup=False, highlight=False)
    result = execute(loaded, f, source)
    missing = sorted(set(plan_effects(loaded, task_plan)) - set(result.status))
    out.print(
        f"executable: {'yes' if result.executable else 'no'}; status: {'; '.join(result.status)}"
    )
    if result.error is not None:
        err.print(f"error: generated program: {result.error.sentence()}", markup=False)
        raise typer.Exit(EXIT_INPUT)
    if missing:
        err.print(f"error: the program misses {'; '.join(missing)}", markup=False)
        raise typer.Exit(EXIT_INPUT)
