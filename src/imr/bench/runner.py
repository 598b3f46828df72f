"""Running methods over tasks and scoring each task: one record per (method, task), with
every metric and, for anything short of success, the reason. A method that crashes is a
scored row (all zeros, with the error), never a crashed benchmark."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from imr.bench.dataset import BenchTask, Dataset
from imr.bench.methods import get_method
from imr.bench.methods.base import MethodRun
from imr.bench.metrics import (
    goal_condition_recall,
    operation_consistency,
    operation_key,
    scheduling_efficiency,
    side_effects,
    success,
)
from imr.errors import ModelError
from imr.llm import LLMConfig, OpenAIBackend
from imr.pipeline import RunResult
from imr.report.run_files import write_run


class TaskRecord(BaseModel):
    model_config = ConfigDict(extra="forbid")

    method: str
    task: str
    tier: str
    oc: float
    se: float
    exe: float
    gcr: float
    sr: float
    makespan: int | None
    gt_makespan: int
    operations: int
    gt_operations: int
    side_effects: list[str] = Field(default_factory=list)
    reason: str | None = None  # why SR < 1 (or why the method stopped)
    llm_calls: int = 0
    llm_cached: int = 0
    tokens: int = 0
    wall_time: float = 0.0
    details: dict[str, Any] = Field(default_factory=dict)
    run_dir: str | None = None  # the task's run files and report, relative to the bench's --out


def _reason(task: BenchTask, run: MethodRun, oc: float, se: float, gcr: float) -> str | None:
    if run.failure:
        return run.failure
    gt = task.ground_truth
    if oc < 1 and run.plan is not None:
        gen = {(operation_key(o), run.allocation.get(o.id)) for o in run.plan.operations}
        truth = {(operation_key(gt.operations_by_id[a.operation]), a.robot) for a in gt.allocations}
        missing, extra = sorted(truth - gen, key=str)[:3], sorted(gen - truth, key=str)[:3]
        return f"OC {oc:.2f}: missing {missing}, extra {extra}"
    if not run.feasible:
        return "schedule infeasible" + (
            f": {run.details['violation']}" if "violation" in run.details else ""
        )
    if se < 1:
        return f"SE {se:.2f}: makespan {run.makespan} where {gt.makespan} is optimal"
    if gcr < 1:
        status = set(run.execution.status) if run.execution else set()
        return f"GCR {gcr:.2f}: missing {sorted(set(gt.status) - status)}"
    return None


def score(
    method: str, task: BenchTask, run: MethodRun, usage: dict[str, Any], wall: float
) -> TaskRecord:
    gt = task.ground_truth
    operations = run.plan.operations if run.plan is not None else []
    oc = operation_consistency(operations, run.allocation, gt)
    se = scheduling_efficiency(oc, run.feasible, run.makespan, gt)
    status = run.execution.status if run.execution is not None else []
    exe = 1.0 if run.execution is not None and run.execution.executable else 0.0
    gcr = goal_condition_recall(status, gt)
    return TaskRecord(
        method=method, task=task.id, tier=task.tier.value, oc=oc, se=se, exe=exe, gcr=gcr,
        sr=success(se, gcr), makespan=run.makespan, gt_makespan=gt.makespan,
        operations=len(operations), gt_operations=len(gt.operations),
        side_effects=side_effects(status, gt), reason=_reason(task, run, oc, se, gcr),
        llm_calls=sum(u["calls"] for u in usage.values()),
        llm_cached=sum(u["cached"] for u in usage.values()),
        tokens=sum(u["prompt_tokens"] + u["completion_tokens"] for u in usage.values()),
        wall_time=round(wall, 3), details=run.details,
    )  # fmt: skip


def run_one(
    method_name: str,
    task: BenchTask,
    dataset: Dataset,
    llm_config: LLMConfig | None,
    runs_dir: Path | None = None,
    generator: str | None = None,
) -> TaskRecord:
    method = get_method(method_name, generator)
    began = time.perf_counter()
    llm = OpenAIBackend(llm_config) if method.uses_llm and llm_config is not None else None
    try:
        run = method.run(task, dataset.scene_of(task), llm)
    except Exception as exc:  # a failing case is a scored row, not a crashed benchmark
        run = MethodRun(failure=f"internal: {type(exc).__name__}: {exc}")
    usage = llm.usage.to_json() if llm is not None else {}
    record = score(method_name, task, run, usage, time.perf_counter() - began)
    if runs_dir is not None and run.result is not None:
        record.run_dir = keep_run(run.result, runs_dir / method_name / task.id, runs_dir.parent)
    return record


_FILES = threading.Lock()  # the run files' Gantt chart is drawn with pyplot, one at a time


def keep_run(result: RunResult, where: Path, root: Path) -> str:
    """Write a task's run files and report to `where`; the path relative to `root`."""
    with _FILES:
        write_run(result, where)
    return where.relative_to(root).as_posix()


def run_bench(
    dataset: Dataset,
    methods: Sequence[str],
    tasks: Sequence[BenchTask],
    llm_config: LLMConfig | None,
    jobs: int = 2,
    on_record: Callable[[TaskRecord], None] | None = None,
    runs_dir: Path | None = None,
    generator: str | None = None,
    done: Sequence[TaskRecord] = (),
) -> list[TaskRecord]:
    """Every method on every task, `jobs` at a time; records in (method, task) order. With
    `runs_dir`, each task's run files and report go to runs_dir/<method>/<task>/;
    `generator` overrides the program generator of imr's pipeline methods; `done` are
    records of an earlier, interrupted run, whose tasks are not run again."""
    for name in methods:
        needs_model = get_method(name, generator).uses_llm
        if needs_model and (llm_config is None or not llm_config.configured):
            raise ModelError(f"method {name!r} needs a model: pass --model or set IMR_LLM_MODEL")
    order = {(m, t.id): i for i, (m, t) in enumerate((m, t) for m in methods for t in tasks)}
    finished = {(r.method, r.task): r for r in done if (r.method, r.task) in order}
    records: list[TaskRecord] = list(finished.values())
    pool = ThreadPoolExecutor(max_workers=max(1, jobs))
    try:
        futures = [
            pool.submit(run_one, m, t, dataset, llm_config, runs_dir, generator)
            for m in methods
            for t in tasks
            if (m, t.id) not in finished  # continued: what a run before finished stays
        ]
        for future in as_completed(futures):
            record = future.result()
            records.append(record)
            if on_record:
                on_record(record)
    except KeyboardInterrupt:
        pool.shutdown(wait=False, cancel_futures=True)  # stop at once; records so far stay
        raise
    pool.shutdown()
    return sorted(records, key=lambda r: order[r.method, r.task])
