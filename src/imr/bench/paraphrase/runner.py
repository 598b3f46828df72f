"""Run a planner over a paraphrase batch: one scored record per task, never a crash.

Only the planner runs (instruction -> plan): what is measured is understanding. That a
valid plan then schedules, generates and executes is what the end-to-end property
tests hold for every valid cell.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from typing import Any

from pydantic import BaseModel

from imr.bench.paraphrase.dataset import ParaphraseBatch, ParaphraseTask
from imr.bench.paraphrase.grade import Outcome, end_state_problems
from imr.errors import ImrError, InputError, UserError
from imr.goals.compile import compile_goals
from imr.goals.understood import one_line
from imr.llm import LLM
from imr.planners import get_planner
from imr.scene.models import Scene


class ParaphraseRecord(BaseModel):
    batch: str
    task: str
    style: str
    method: str
    outcome: Outcome
    reason: str = ""  # the refusal's lines, or how the plan misses the goals
    understood: str = ""  # what the planner said it understood
    readings: int = 0  # readings proposed with a refusal
    right_reading: int = 0  # the first of them that reaches the goals exactly (1-based; 0: none)
    seconds: float = 0.0


def _reason(exc: ImrError) -> str:
    if isinstance(exc, InputError):
        return " | ".join(exc.lines())
    return str(exc)


def _first_right(scene: Scene, task: ParaphraseTask, readings: tuple[Any, ...]) -> int:
    """Which reading (1-based) reaches the authored goals exactly; 0 when none does."""
    for n, reading in enumerate(readings, 1):
        try:
            plan = compile_goals(scene, reading.goals).plan
        except ImrError:
            continue
        if not end_state_problems(scene, task.goals, plan):
            return n
    return 0


def grade_task(
    batch: ParaphraseBatch, task: ParaphraseTask, method: str, llm: LLM | None
) -> ParaphraseRecord:
    scene = batch.scene_of(task)
    record = ParaphraseRecord(batch=batch.name, task=task.id, style=task.style, method=method,
                              outcome=Outcome.ERROR)  # fmt: skip
    start = time.perf_counter()
    try:
        result = get_planner(method, llm).plan(scene, task.instruction)
    except UserError as exc:
        record.outcome, record.reason = Outcome.REFUSED, _reason(exc)
        readings = getattr(exc, "readings", ())
        record.readings = len(readings)
        record.right_reading = _first_right(scene, task, readings)
    except ImrError as exc:  # the model misbehaved, or imr has a bug: not a refusal
        record.reason = f"{type(exc).__name__}: {_reason(exc)}"
    except Exception as exc:  # a crash is a scored row, not a stopped run
        record.reason = f"crash: {type(exc).__name__}: {exc}"
    else:
        problems = end_state_problems(scene, task.goals, result.plan)
        record.outcome = Outcome.WRONG if problems else Outcome.SUCCESS
        record.reason = "; ".join(problems)
        record.understood = one_line(scene, result.goals) if result.goals else ""
    record.seconds = round(time.perf_counter() - start, 3)
    return record


def run_paraphrase(
    batch: ParaphraseBatch,
    methods: list[str],
    llm: LLM | None = None,
    on_record: Callable[[ParaphraseRecord], None] | None = None,
    tasks: list[ParaphraseTask] | None = None,
) -> list[ParaphraseRecord]:
    records = []
    for method in methods:
        for task in tasks if tasks is not None else batch.tasks:
            record = grade_task(batch, task, method, llm)
            records.append(record)
            if on_record is not None:
                on_record(record)
    return records


#: For the refused: reading 1 reaches the goals, another reading does, or none does.
READING_KEYS = ("reading_1_right", "some_reading_right", "no_reading_right")


def summarize(records: list[ParaphraseRecord]) -> dict[str, dict[str, int]]:
    """Counts per `method/batch`: tasks and each outcome."""
    table: dict[str, dict[str, int]] = {}
    for r in records:
        row = table.setdefault(
            f"{r.method}/{r.batch}",
            {"tasks": 0, **dict.fromkeys(Outcome, 0), **dict.fromkeys(READING_KEYS, 0)},
        )
        row["tasks"] += 1
        row[r.outcome] += 1
        if r.outcome is Outcome.REFUSED:
            row["reading_1_right" if r.right_reading == 1 else
                "some_reading_right" if r.right_reading else "no_reading_right"] += 1  # fmt: skip
    return table


def by_style(records: list[ParaphraseRecord]) -> dict[str, Counter[str]]:
    styles: dict[str, Counter[str]] = {}
    for r in records:
        styles.setdefault(r.style, Counter())[r.outcome] += 1
    return styles
