"""`imr resume`: finish a run that stopped on a fault, from the state it stopped in."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from imr.cli.core import EXIT_INPUT, EXIT_STOPPED, app, err, friendly, out
from imr.cli.fault_options import (
    FailOpt,
    FailRateOpt,
    FailSeedOpt,
    OnFaultOpt,
    check_policy,
    fault_plan,
    place_words,
    print_stop,
)
from imr.cli.scheduling import SolverName, SolverOpt
from imr.errors import UserError
from imr.files import folder, write_text
from imr.pipeline import RunOptions
from imr.report.tables import schedule_view
from imr.resume import ResumeResult, resume


def _same_place(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve()
    except RuntimeError:  # a loop of symbolic links
        raise UserError(f"{a}: a loop of symbolic links; give a folder") from None


@app.command("resume")
@friendly
def resume_command(
    run_dir: Annotated[Path, typer.Argument(help="The --out directory of the stopped run.")],
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="Write the resumed run's files here.")
    ] = None,
    solver: SolverOpt = SolverName["fifo"],
    fail: FailOpt = None,
    fail_rate: FailRateOpt = 0.0,
    fail_seed: FailSeedOpt = 0,
    on_fault: OnFaultOpt = "continue",
) -> None:
    """Finish a run that stopped on a fault: plan and run what remains of its goals."""
    if out_dir is not None and _same_place(out_dir, run_dir):
        raise UserError(
            f"--out {out_dir} is the stopped run itself: give another folder, so that the "
            "record it resumes from stays as it is"
        )
    options = RunOptions(
        solver=solver.value,
        faults=fault_plan(fail, fail_rate, fail_seed),
        on_fault=check_policy(on_fault),
    )
    result = resume(run_dir, options)
    _report(result)
    if out_dir is not None:
        _write(result, out_dir)
    if result.run is not None and result.run.stop is not None:
        total = len(result.run.graph.nodes) if result.run.graph else 0
        print_stop(result.run.stop, total, out_dir)
        raise typer.Exit(EXIT_STOPPED)
    problems = result.summary()["original_goal_unmet"]
    error = result.execution.error
    if error is not None or problems or (result.run is not None and result.run.error):
        why = (
            error.sentence()
            if error
            else "; ".join(problems) or str(result.run and result.run.error)
        )
        err.print(f"error: the resumed run did not finish the job: {why}", markup=False)
        raise typer.Exit(EXIT_INPUT)


def _report(result: ResumeResult) -> None:
    s = result.summary()
    out.print(f"resuming after: {s['previous_fault']}", markup=False)
    for note in result.point.notes:
        out.print(f"  {note}", markup=False)
    for line in result.point.unreachable:
        out.print(f"  {line}", markup=False)
    if result.run is None:
        out.print("nothing is left to plan: every goal that can be reached already holds")
    else:
        plan = result.run.planned.plan if result.run.planned else None
        count = len(plan.operations) if plan else 0
        out.print(f"resumed plan: {count} operations for what remains")
        if result.run.f is not None:
            out.print(schedule_view(result.run.f, out.size.width or 80))
        if result.run.error is not None:
            err.print(f"error: {result.run.failed_stage}: {result.run.error}", markup=False)
    for wid, w in result.final_workpieces.items():
        out.print(f"  {wid}: {place_words(w['location'])} ({', '.join(w['states']) or '-'})")
    unmet = s["original_goal_unmet"]
    reached = "reached" if not unmet else f"not reached: {'; '.join(unmet)}"
    lost = f" (out of reach: {', '.join(result.point.lost)})" if result.point.lost else ""
    out.print(f"original goal: {reached}{lost}", markup=False)


def _write(result: ResumeResult, out_dir: Path) -> None:
    from imr.report.html import build_report
    from imr.report.run_files import write_run

    out_dir = folder(out_dir)
    write_text(out_dir / "resume.json", json.dumps(result.summary(), indent=2) + "\n")
    if result.run is not None:
        written = write_run(result.run, out_dir)
    else:
        state = {"final_state": result.execution.final_state, "goal": [], "reached": [],
                 "missed": [], "executable": result.execution.executable,
                 "error": None, "status": result.execution.status}  # fmt: skip
        write_text(out_dir / "status.json", json.dumps(state, indent=2) + "\n")
        write_text(out_dir / "scene.json", result.point.scene.model_dump_json(indent=2))
        written = [build_report(out_dir)]
    out.print(f"wrote {len(written) + 1} files to {out_dir}")
