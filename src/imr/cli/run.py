"""`imr run`: the main job, scene + instruction in, checked plan, program and execution out."""

from __future__ import annotations

import shlex
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape
from rich.progress import Progress, SpinnerColumn, TaskID, TextColumn, TimeElapsedColumn
from rich.table import Table

from imr import examples
from imr.cli.core import (
    EXIT_INPUT,
    EXIT_INTERNAL,
    EXIT_NO_SCHEDULE,
    EXIT_STOPPED,
    app,
    err,
    friendly,
    out,
)
from imr.cli.fault_options import (
    FailOpt,
    FailRateOpt,
    FailSeedOpt,
    OnFaultOpt,
    check_policy,
    fault_plan,
    print_stop,
)
from imr.cli.llm_options import BaseUrlOpt, CacheOpt, ModelOpt, NoCacheOpt, OfflineOpt, llm_config
from imr.cli.scheduling import RunExampleOpt, SolverName, SolverOpt, finite_seconds
from imr.errors import InputError, InternalError, UserError
from imr.files import folder
from imr.goals import describe, load_goals
from imr.llm import OpenAIBackend
from imr.pipeline import NoScheduleError, RunOptions, RunResult, run
from imr.planners import PLANNERS
from imr.process_tree import load_tree
from imr.programs.generators import GENERATORS
from imr.report.tables import schedule_view
from imr.scene import load_scene

OFFLINE_NOTE = (
    " (the offline default; with an LLM configured, --model or IMR_LLM_MODEL, what it cannot"
    " read goes to the goal planner)"
)


def _plan_table(result: RunResult) -> Table:
    name = result.planned.planner if result.planned else "?"
    table = Table(title="Plan (from the goals)" if name == "goals" else f"Plan ({name} planner)")
    for col in ("operation", "type", "workpiece", "machine 1", "machine 2", "robot"):
        table.add_column(col)
    plan = result.final_plan
    robots = {a.operation: a.robot for a in plan.allocations} if plan else {}
    for op in plan.operations if plan else []:
        cells = (op.id, op.type.value, op.workpiece, op.machine_1, op.machine_2 or "",
                 robots.get(op.id, ""))  # fmt: skip
        table.add_row(*map(escape, cells))  # ids are the user's text, never rich markup
    return table


def _outcome(result: RunResult) -> None:
    s = result.summary()
    if result.planned is not None and result.planned.planner == "goals":
        out.print(f"planner: none (goals from {result.options.goals_source})")
    elif result.planned is not None:
        offline = "" if result.options.llm or result.planned.planner != "symbolic" else OFFLINE_NOTE
        out.print(f"planner: {result.planned.planner}{offline}")
    if result.planned is not None:
        for note in result.planned.notes:
            out.print(f"  note: {note}")
    if result.solved is not None and result.solved.schedule is not None:
        how = f"{s['schedule_status']}, {result.options.solver}"
        if s.get("cycle_time_s") is not None:
            out.print(f"schedule: cycle time {s['cycle_time_s']} s ({how})")
        else:
            out.print(f"schedule: makespan {s['makespan']} steps ({how})")
        if result.schedule_note:
            out.print(f"  note: {result.schedule_note}", markup=False)
    if result.execution is not None:
        out.print(f"executable: {'yes' if result.execution.executable else 'no'}")
        missed = f"; missed: {'; '.join(result.missed)}" if result.missed else ""
        out.print(f"goal reached: {len(result.reached)}/{len(result.goal)}{missed}")
    timings = ", ".join(f"{k} {v:.2f} s" for k, v in result.timings.items())
    out.print(f"timings: {timings}")
    if result.options.llm is not None:
        usage = result.options.llm.usage.to_json()
        calls = sum(u["calls"] for u in usage.values())
        tokens = sum(u["prompt_tokens"] + u["completion_tokens"] for u in usage.values())
        cached = sum(u["cached"] for u in usage.values())
        out.print(f"LLM: {calls} calls, {tokens} tokens, {cached} cached")


def _understood(result: RunResult) -> None:
    """What was understood, before the plan: a misreading shows here, not in transports."""
    if result.understood is None:
        return
    given = result.planned is not None and result.planned.planner == "goals"
    out.print("goals (given):" if given else "understood:")
    for line in describe(result.scene, result.understood):
        out.print(f"  {line}", markup=False)


def _readings(readings: tuple[Any, ...], scene: Path | None, out_dir: Path | None) -> None:
    """'did you mean:' with the readings numbered, and how to run one."""
    err.print("did you mean:", markup=False)
    for n, reading in enumerate(readings, 1):
        unused = f"  (not used: {', '.join(reading.unused)})" if reading.unused else ""
        err.print(f"  {n}. {reading.wording}{unused}", markup=False)
    if out_dir is not None:
        err.print(
            f"run one: imr run {shlex.quote(str(scene or 'SCENE'))} --goals "
            f"{shlex.quote(str(out_dir / 'readings' / '1.goals.json'))}",
            markup=False,
        )
    else:
        err.print("add --out DIR to save them as goals files that --goals runs", markup=False)


def _fail(result: RunResult, scene: Path | None = None, out_dir: Path | None = None) -> None:
    error = result.error
    if error is not None:
        lines = error.lines() if isinstance(error, InputError) else [str(error)]
        for line in lines:
            err.print(f"error: {result.failed_stage}: {line}", markup=False)
        readings = getattr(error, "readings", ())
        if readings:
            _readings(readings, scene, out_dir)
        else:
            for hint in getattr(error, "hints", ()):  # how to reword a refused instruction
                err.print(f"hint: {hint}", markup=False)
        code = EXIT_INPUT
        if isinstance(error, NoScheduleError):
            code = EXIT_NO_SCHEDULE
        elif isinstance(error, InternalError):
            code = EXIT_INTERNAL
        raise typer.Exit(code)
    if result.execution is not None and result.execution.error is not None:
        err.print(f"error: program: {result.execution.error.sentence()}", markup=False)
        raise typer.Exit(EXIT_INPUT)
    if result.missed:
        err.print(f"error: the program did not reach: {'; '.join(result.missed)}", markup=False)
        raise typer.Exit(EXIT_INPUT)


@app.command("run")
@friendly
def run_command(
    scene: Annotated[
        Path | None, typer.Argument(help="Scene JSON file.", show_default=False)
    ] = None,
    instruction: Annotated[
        str | None, typer.Argument(help="What to do, in plain words.", show_default=False)
    ] = None,
    example: RunExampleOpt = None,
    goals: Annotated[
        Path | None,
        typer.Option(
            help="Plan from this goals JSON instead of an instruction (see `imr schema goals`)."
        ),
    ] = None,
    planner: Annotated[str, typer.Option(help=f"One of: {', '.join(PLANNERS)}.")] = "auto",
    solver: SolverOpt = SolverName["fifo"],
    generator: Annotated[str, typer.Option(help=f"One of: {', '.join(GENERATORS)}.")] = "tree",
    tree: Annotated[Path | None, typer.Option(help="Process tree JSON (default: bundled).")] = None,
    time_limit: Annotated[
        float, typer.Option(help="Solver time limit in seconds.", callback=finite_seconds)
    ] = 10.0,
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="Write the run's files here.")
    ] = None,
    png: Annotated[
        bool,
        typer.Option(
            "--png",
            help="With --out, also draw the figures as PNG (gantt.png, cell.png, graph_G.png, "
            "graph_F.png; report.html has them all as SVG). Adds about a second.",
        ),
    ] = False,
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    cache: CacheOpt = None,
    offline: OfflineOpt = False,
    no_cache: NoCacheOpt = False,
    wide: Annotated[
        bool, typer.Option(help="Print the full table by robot and step, however many steps.")
    ] = False,
    fail: FailOpt = None,
    fail_rate: FailRateOpt = 0.0,
    fail_seed: FailSeedOpt = 0,
    on_fault: OnFaultOpt = "continue",
    sim3d: Annotated[
        bool,
        typer.Option(
            "--sim3d",
            help="Also check the schedule in 3D with the robots' arm models: reach, collisions, "
            "keyframes with --out (the sim3d extra; see `imr check3d`).",
        ),
    ] = False,
) -> None:
    """Plan, schedule, generate the program, run it in the simulator and check the result."""
    if goals is not None and instruction:
        raise UserError("give an instruction or --goals, not both")
    if example is not None:
        scene = scene or examples.example_file(example, "scene.json")
        if goals is None and not instruction:
            instruction = examples.example_file(example, "instruction.txt").read_text().strip()
    if scene is None or (not instruction and goals is None):
        raise UserError('give SCENE and "INSTRUCTION", or --example NAME (see `imr examples`)')
    loaded = load_scene(scene)
    spec = load_goals(goals) if goals is not None else None
    config = llm_config(model, base_url, cache, offline, no_cache)
    options = RunOptions(
        planner=planner, solver=solver.value, generator=generator, time_limit=time_limit,
        llm=OpenAIBackend(config) if config.configured else None,
        tree=load_tree(tree) if tree else None, goals=spec, goals_source=str(goals),
        faults=fault_plan(fail, fail_rate, fail_seed), on_fault=check_policy(on_fault),
    )  # fmt: skip
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                  console=err, transient=not err.is_terminal) as bar:  # fmt: skip
        tasks: dict[str, TaskID] = {}

        def progress(stage: str, event: str) -> None:
            if event == "start":
                tasks[stage] = bar.add_task(stage, total=1)
            else:
                bar.update(tasks[stage], completed=1)

        try:
            result = run(loaded, instruction or "", options, progress)
        except KeyboardInterrupt:
            if out_dir is not None:
                from imr.report.run_files import mark_incomplete

                mark_incomplete(folder(out_dir), "planning, scheduling or running")
            raise
    _understood(result)
    if result.planned is not None:
        out.print(_plan_table(result))
    if result.f is not None:
        out.print(schedule_view(result.f, out.size.width or 80, wide))
    _outcome(result)
    if out_dir is not None:
        from imr.report.run_files import write_run

        written = write_run(result, out_dir, figures=png)
        out.print(f"wrote {len(written)} files to {out_dir}")
    if result.stop is not None:
        print_stop(result.stop, len(result.graph.nodes) if result.graph else 0, out_dir)
        raise typer.Exit(EXIT_STOPPED)
    checked = _check3d(result, out_dir) if sim3d else True
    _fail(result, scene, out_dir)
    if not checked:
        raise typer.Exit(EXIT_INPUT)


def _check3d(result: RunResult, out_dir: Path | None) -> bool:
    """`--sim3d`: the 3D check of the run's schedule; whether it passed."""
    from imr.cli.sim3d import check_result

    if result.f is None:
        err.print("3D check: skipped, the run has no schedule", markup=False)
        return True
    return check_result(result, out_dir)
