"""`imr bench`: run methods over IMR-Bench; `imr bench list` and `imr bench show TASK`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from imr.bench import Tier, load_dataset
from imr.bench.html import build_bench_report
from imr.bench.methods import METHODS
from imr.bench.report import (
    METRICS,
    PAPER_TABLE_I,
    PAPER_TABLE_II,
    TIERS,
    markdown_table,
    sr_chart,
    summarize,
    usage_table,
)
from imr.bench.runner import TaskRecord, run_bench
from imr.cli.core import EXIT_INTERRUPTED, app, err, friendly, out
from imr.cli.llm_options import BaseUrlOpt, CacheOpt, ModelOpt, NoCacheOpt, OfflineOpt, llm_config
from imr.errors import UserError
from imr.files import folder, read_text, write_text
from imr.llm import OpenAIBackend

bench_app = typer.Typer(
    help="IMR-Bench: run methods, list and show tasks.", invoke_without_command=True
)
app.add_typer(bench_app, name="bench")

#: The rows of the paper's Table II, in its order: w/ order, w/ dependency, w/o T, ours.
ABLATIONS = ("imr-order", "imr-dependency", "imr-no-tree", "imr")


def _summary_table(records: list[TaskRecord]) -> Table:
    """Means per method and tier (the Markdown in --out has the paper's wide layout)."""
    table = Table(title="IMR-Bench")
    for col in ("method", "tier", "tasks", "OC", "SE", "Exe", "GCR", "SR"):
        table.add_column(col, justify="left" if col in ("method", "tier") else "right")
    for method, tiers in summarize(records).items():
        for tier in TIERS:
            if tier in tiers:
                values = [f"{tiers[tier][m]:.2f}" for m in METRICS]
                table.add_row(method, tier, str(int(tiers[tier]["tasks"])), *values)
    return table


@bench_app.callback()
@friendly
def bench(
    ctx: typer.Context,
    method: Annotated[
        list[str] | None,
        typer.Option("--method", help=f"Repeatable; one of: {', '.join(METHODS)}."),
    ] = None,
    tier: Annotated[
        str, typer.Option(help="single, simple, complex, all, or paraphrase (planners only).")
    ] = "all",
    batch: Annotated[
        list[str] | None,
        typer.Option("--batch", help="Paraphrase tier: only these batches (repeatable)."),
    ] = None,
    quiet: Annotated[
        bool, typer.Option("--quiet", help="Paraphrase tier: do not list the refusals.")
    ] = False,
    task: Annotated[
        list[str] | None, typer.Option("--task", help="Only these task ids (repeatable).")
    ] = None,
    jobs: Annotated[int, typer.Option(help="Tasks run in parallel.")] = 2,
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="Write records, tables and chart here.")
    ] = None,
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    cache: CacheOpt = None,
    offline: OfflineOpt = False,
    no_cache: NoCacheOpt = False,
    generator: Annotated[
        str | None,
        typer.Option(
            help="Program generator for imr's pipeline methods (imr, imr-cpsat): llm, tree...",
            show_default=False,
        ),
    ] = None,
    ablations: Annotated[
        bool, typer.Option("--ablations", help=f"Run {', '.join(ABLATIONS)}: Table II.")
    ] = False,
) -> None:
    """Run methods over the benchmark (default: symbolic on every task)."""
    if ctx.invoked_subcommand is not None:
        return
    if tier == "paraphrase":
        from imr.cli.bench_paraphrase import bench_paraphrase

        config = llm_config(model, base_url, cache, offline, no_cache)
        llm = OpenAIBackend(config) if config.configured else None
        bench_paraphrase(batch, method or ["symbolic"], llm, task, out_dir, quiet)
        return
    dataset = load_dataset()
    if tier not in ("all", *TIERS):
        raise UserError(
            f"unknown tier {tier!r}; choose one of: all, {', '.join(TIERS)}, paraphrase"
        )
    tasks = (
        [dataset.task(t) for t in task]
        if task
        else dataset.tier(None if tier == "all" else Tier(tier))
    )
    extra = [m for m in method or [] if not ablations or m not in ABLATIONS]
    methods = [*ABLATIONS, *extra] if ablations else method or ["symbolic"]
    paper = PAPER_TABLE_II if ablations else PAPER_TABLE_I
    config = llm_config(model, base_url, cache, offline, no_cache)
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
    )
    done = _earlier_records(out_dir)
    total = len(tasks) * len(methods)
    if done:
        err.print(f"continuing {out_dir}: {len(done)} records there are kept (remove the "
                  "folder to start over)", markup=False)  # fmt: skip
    log = _RecordLog(out_dir, done)
    with Progress(*columns, console=err, transient=not err.is_terminal) as bar:
        progress = bar.add_task("benchmark", total=total, completed=len(done))

        def on_record(r: TaskRecord) -> None:
            log.add(r)
            bar.update(progress, advance=1, description=f"{r.method} {r.task}")

        try:
            records = run_bench(dataset, methods, tasks, config if config.configured else None,
                                jobs, on_record,
                                runs_dir=out_dir / "runs" if out_dir is not None else None,
                                generator=generator, done=done)  # fmt: skip
        except KeyboardInterrupt:
            where = f", records in {out_dir} (the same --out goes on)" if out_dir else ""
            err.print(f"interrupted: {log.count} of {total} tasks done{where}", markup=False)
            raise typer.Exit(EXIT_INTERRUPTED) from None
    out.print(_summary_table(records))
    failed = [r for r in records if r.sr < 1]
    for r in failed[:20]:
        out.print(f"  {r.method} {r.task}: {r.reason}", markup=False)
    if len(failed) > 20:
        out.print(f"  ... and {len(failed) - 20} more (see records.jsonl)")
    notes = [f"Our rows: model {config.model}."] if config.configured else []
    if generator is not None:
        notes.append(f"Programs of imr's pipeline methods by the {generator} generator.")
    note = " ".join(notes)
    if config.configured:
        out.print("\n" + usage_table(records), markup=False)
    if len(methods) > 1:  # Table I (or II with --ablations), the paper's figures beside ours
        out.print("\n" + markdown_table(records, paper, note), markup=False)
    if out_dir is not None:
        out_dir = folder(out_dir)
        write_text(out_dir / "records.jsonl", "".join(r.model_dump_json() + "\n" for r in records))
        write_text(out_dir / "summary.json", json.dumps(summarize(records), indent=2) + "\n")
        table = markdown_table(records, paper, note)
        write_text(out_dir / "table.md", table + "\n" + usage_table(records))
        sr_chart(records, out_dir / "sr.png")
        build_bench_report(out_dir, paper, "II" if ablations else "I")
        files = "records.jsonl, summary.json, table.md, sr.png, report.html"
        out.print(f"wrote {files} and each task's run files (runs/) to {out_dir}")


def _earlier_records(out_dir: Path | None) -> list[TaskRecord]:
    """The records an earlier, interrupted run wrote to the same folder, to go on from."""
    path = out_dir / "records.jsonl" if out_dir is not None else None
    if path is None or not path.is_file():
        return []
    found = []
    for n, line in enumerate(read_text(path, "records file").splitlines(), 1):
        if line.strip():
            try:
                found.append(TaskRecord.model_validate_json(line))
            except ValueError:
                raise UserError(f"{path}: line {n} is not a task record; remove the folder "
                                "to start over") from None  # fmt: skip
    return found


class _RecordLog:
    """records.jsonl, appended to as each task finishes, so an interrupt loses none."""

    def __init__(self, out_dir: Path | None, done: list[TaskRecord]) -> None:
        self.count = len(done)
        self.path = folder(out_dir) / "records.jsonl" if out_dir is not None else None

    def add(self, record: TaskRecord) -> None:
        self.count += 1
        if self.path is not None:
            with self.path.open("a", encoding="utf-8") as f:
                f.write(record.model_dump_json() + "\n")


@bench_app.command("list")
@friendly
def list_tasks(
    tier: Annotated[str, typer.Option(help="single, simple, complex or all.")] = "all",
) -> None:
    """List the tasks: id, tier, scene, operations, optimal makespan, instruction."""
    if tier == "paraphrase":
        raise UserError(
            "imr bench list shows IMR-Bench's tasks; the paraphrase tier's run with "
            "imr bench --tier paraphrase"
        )
    if tier not in ("all", *TIERS):
        raise UserError(f"unknown tier {tier!r}; choose one of: all, {', '.join(TIERS)}")
    dataset = load_dataset()
    table = Table(title=f"IMR-Bench: {len(dataset.tasks)} tasks, {len(dataset.scenes)} scenes")
    for col in ("task", "tier", "scene", "ops", "TS", "instruction"):
        table.add_column(col)
    for t in dataset.tier(None if tier == "all" else Tier(tier)):
        gt = t.ground_truth
        table.add_row(
            t.id, t.tier.value, t.scene, str(len(gt.operations)), str(gt.makespan), t.instruction
        )
    out.print(table)


@bench_app.command("show")
@friendly
def show_task(task_id: Annotated[str, typer.Argument(help="Task id, e.g. single-01.")]) -> None:
    """Show one task: its scene, instruction and ground truth."""
    dataset = load_dataset()
    task = dataset.task(task_id)
    scene = dataset.scene_of(task)
    out.print(f"[bold]{task.id}[/] ({task.tier.value}), scene {task.scene}: {scene.name}")
    out.print(f"instruction: {task.instruction}", markup=False)
    robots = ", ".join(f"{r.id} ({', '.join(d.value for d in r.devices)})" for r in scene.robots)
    out.print(f"robots: {robots}", markup=False)
    out.print(f"machines: {', '.join(m.id for m in scene.machines)}", markup=False)
    gt = task.ground_truth
    robot_of = {a.operation: a.robot for a in gt.allocations}
    for op in gt.operations:
        where = op.machine_1 if op.machine_2 is None else f"{op.machine_1} -> {op.machine_2}"
        out.print(
            f"  {op.id}: {op.type.value} {op.workpiece} {where} by {robot_of[op.id]}", markup=False
        )
    out.print(f"optimal makespan: {gt.makespan}; goal: {'; '.join(gt.status)}", markup=False)
