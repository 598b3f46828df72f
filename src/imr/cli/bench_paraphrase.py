"""`imr bench --tier paraphrase`: planners on instructions written without the code in view."""

from __future__ import annotations

import json
from pathlib import Path

from rich.table import Table

from imr.bench.paraphrase import Outcome, batch_names, load_batch, run_paraphrase, summarize
from imr.bench.paraphrase.runner import ParaphraseRecord, by_style
from imr.cli.core import err, out
from imr.errors import UserError
from imr.files import folder, write_text
from imr.llm import LLM
from imr.planners import PLANNERS

COLUMNS = ("tasks", *Outcome)
#: For the refused: reading 1 right, another reading right, no reading right.
READING_COLUMNS = {"reading_1_right": "r1 right", "some_reading_right": "r2-3 right",
                   "no_reading_right": "none right"}  # fmt: skip


def _table(records: list[ParaphraseRecord]) -> Table:
    table = Table(title="IMR-Bench paraphrase tier")
    for col in ("method/batch", *COLUMNS, *READING_COLUMNS.values()):
        table.add_column(col, justify="left" if col == "method/batch" else "right")
    for key, row in summarize(records).items():
        table.add_row(key, *(str(row[c]) for c in (*COLUMNS, *READING_COLUMNS)))
    return table


def _style_table(records: list[ParaphraseRecord]) -> Table:
    table = Table(title="by style")
    for col in ("style", *COLUMNS):
        table.add_column(col, justify="left" if col == "style" else "right")
    for style, counts in sorted(by_style(records).items()):
        total = sum(counts.values())
        table.add_row(style, str(total), *(str(counts[o]) for o in Outcome))
    return table


def bench_paraphrase(
    batches: list[str] | None,
    methods: list[str],
    llm: LLM | None,
    tasks: list[str] | None,
    out_dir: Path | None,
    quiet: bool,
) -> None:
    """Run `methods` (planner names) over the batches; WRONG plans are always listed."""
    unknown = [m for m in methods if m not in PLANNERS]
    if unknown:
        raise UserError(
            f"the paraphrase tier runs planners; unknown {', '.join(unknown)}: "
            f"choose from {', '.join(PLANNERS)}"
        )
    records: list[ParaphraseRecord] = []
    for name in batches or batch_names():
        batch = load_batch(name)
        chosen = [t for t in batch.tasks if not tasks or t.id in tasks]
        with err.status(f"{name}: {len(chosen)} tasks"):
            records += run_paraphrase(batch, methods, llm, tasks=chosen)
    out.print(_table(records))
    out.print(_style_table(records))
    for r in records:
        if r.outcome in (Outcome.WRONG, Outcome.ERROR) or (
            not quiet and r.outcome is Outcome.REFUSED
        ):
            out.print(f"  {r.outcome.value.upper()} {r.method} {r.task}: {r.reason}", markup=False)
    if out_dir is not None:
        out_dir = folder(out_dir)
        write_text(out_dir / "records.jsonl", "".join(r.model_dump_json() + "\n" for r in records))
        write_text(out_dir / "summary.json", json.dumps(summarize(records), indent=2) + "\n")
        out.print(f"wrote records.jsonl and summary.json to {out_dir}")
