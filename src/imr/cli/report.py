"""`imr report DIR`: rebuild DIR/report.html from the files of a run (`imr run --out DIR`)
or of a benchmark (`imr bench --out DIR`, recognised by its records.jsonl)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from imr.cli.core import app, friendly, out
from imr.errors import UserError


@app.command("report")
@friendly
def report_command(
    run_dir: Annotated[
        Path, typer.Argument(help="A directory written by `imr run --out` or `imr bench --out`.")
    ],
) -> None:
    """Rebuild the self-contained HTML report (and its PNG figures) of a run or a benchmark."""
    if not run_dir.is_dir():
        raise UserError(f"{run_dir} is not a directory (give the --out directory of a run)")
    if (run_dir / "records.jsonl").is_file():
        from imr.bench.html import build_bench_report

        path = build_bench_report(run_dir)
    elif (run_dir / "summary.json").is_file() or (run_dir / "scene.json").is_file():
        from imr.report.html import build_report

        path = build_report(run_dir)
    else:
        raise UserError(
            f"{run_dir} has neither summary.json nor scene.json (a run) nor records.jsonl "
            "(a benchmark)"
        )
    out.print(f"wrote {path}", markup=False)
