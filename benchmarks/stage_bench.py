"""Every stage of the whole pipeline, timed in one process, on cells from 3 to 1,000 parts.

Why: the solvers' own cost is measured by `scale_bench.py`; this measures everything
around them, the way `imr run` does it (plan, graph, schedule, program, sandboxed
execution, the goal bookkeeping after the run, the run's files and report), so that a
stage that grows faster than the cell shows up as a fitted exponent. Two kinds of cell:

- **polishing**: the bundled polishing cell with N parts on the pallet, planned by the
  symbolic planner from its own instruction ("Polish all workpieces and place them on
  the conveyor belt.");
- **line**: a generated 3-station line with N parts (`imr.examples.generate.generate_line`),
  planned through goals (each part's processes on its stations, then its destination), as
  `imr run --goals` does.

Run from the repository root (a few minutes at the defaults):

    .venv/bin/python -m benchmarks.stage_bench [--parts 3 10 30 100 300 1000] [--out FILE]

The exponent of a stage is the slope of log(time) against log(operations), fitted over
the sizes from `--fit-from` operations up (300 by default, the issue's goal being no
stage above 1.3 there).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks.common import RESULTS, machine_info, md_table, measured_on, write_outputs
from imr import examples
from imr.examples.generate import LineSpec, generate_line
from imr.examples.generate import polishing_cell as grown_polishing_cell
from imr.goals import GoalSpec
from imr.pipeline import RunOptions, RunResult, run
from imr.report.run_files import write_run
from imr.scene.models import Scene

KINDS = ("polishing", "line")
#: The pipeline's own stages, then what `imr run` does with the result.
STAGES = ("plan", "check", "graph", "schedule", "program", "execute", "outcome", "files")


def polishing_cell(parts: int) -> tuple[Scene, str]:
    """The bundled polishing cell with `parts` steel plates on its pallet, and its own
    instruction."""
    instruction = examples.example_file("polishing", "instruction.txt").read_text().strip()
    return grown_polishing_cell(parts), instruction


def line_cell(parts: int, seed: int = 0) -> tuple[Scene, GoalSpec]:
    """A generated 3-station line, and goals that ask for what its generated plan does."""
    scene, plan = generate_line(LineSpec(workpieces=parts, stations=3, seed=seed))
    by_id = {op.id: op for op in plan.operations}
    goals = []
    for chain in plan.precedence:
        ops = [by_id[o] for o in chain.operations]
        processes = [{"type": op.type.value, "machine": op.machine_1} for op in ops
                     if op.type.value != "transport"]  # fmt: skip
        last = [op.machine_2 for op in ops if op.machine_2 is not None][-1]
        goals.append({"workpiece": chain.workpiece, "processes": processes, "destination": last})
    return scene, GoalSpec.model_validate({"goals": goals})


def measure(kind: str, parts: int, png: bool = False) -> dict[str, Any]:
    """One whole run of one cell, every stage's seconds (None where it did not get there);
    `png`: the run's files include the PNG figures, as with `imr run --png`."""
    if kind == "polishing":
        scene, instruction = polishing_cell(parts)
        options = RunOptions(planner="symbolic")
    else:
        scene, goals = line_cell(parts)
        instruction, options = "", RunOptions(goals=goals)
    began = time.perf_counter()
    result = run(scene, instruction, options)
    timings: dict[str, float | None] = {s: result.timings.get(s) for s in STAGES}
    t0 = time.perf_counter()
    summary = result.summary()
    timings["outcome"] = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        write_run(result, Path(out), figures=png)
        timings["files"] = time.perf_counter() - t0
    return {
        "kind": kind,
        "parts": parts,
        "operations": summary["operations"],
        "ok": result.ok,
        "error": _error(result),
        "failed_stage": result.failed_stage,
        "makespan": summary["makespan"],
        "seconds": {k: None if v is None else round(v, 4) for k, v in timings.items()},
        "total_s": round(time.perf_counter() - began, 3),
    }


def _error(result: RunResult) -> str | None:
    """Why the run failed: its stage's error, or the execution's (a refused program)."""
    if result.error is not None:
        return str(result.error)[:200]
    failure = result.execution.error if result.execution is not None else None
    return None if failure is None else failure.message[:200]


def exponent(rows: list[dict[str, Any]], stage: str, fit_from: int) -> float | None:
    """Least-squares slope of log(seconds) on log(operations), over the sizes from
    `fit_from` operations up where the stage ran (None with fewer than two such sizes)."""
    points = [
        (math.log(r["operations"]), math.log(max(r["seconds"][stage], 1e-6)))
        for r in rows
        if r["operations"] >= fit_from and r["seconds"].get(stage) is not None
    ]
    if len(points) < 2:
        return None
    mx = sum(x for x, _ in points) / len(points)
    my = sum(y for _, y in points) / len(points)
    sxx = sum((x - mx) ** 2 for x, _ in points)
    if sxx == 0:
        return None
    return round(sum((x - mx) * (y - my) for x, y in points) / sxx, 2)


def _why(row: dict[str, Any]) -> str:
    return str(row["failed_stage"] or row.get("error") or "not reached")


def markdown(doc: dict[str, Any]) -> str:
    lines = [f"# Stage-by-stage scaling ({doc['label']})", "", measured_on(doc["meta"]), ""]
    for kind in doc["kinds"]:
        rows = [r for r in doc["rows"] if r["kind"] == kind]
        head = ["parts", "operations", "ok", *STAGES, "total s"]
        body = [
            [
                str(r["parts"]),
                str(r["operations"]),
                "yes" if r["ok"] else f"no ({r['failed_stage']})",
            ]
            + ["-" if r["seconds"][s] is None else f"{r['seconds'][s]:.3f}" for s in STAGES]
            + [f"{r['total_s']:.2f}"]
            for r in rows
        ]
        fits = doc["exponents"][kind]
        body.append(
            [f"exponent (from {doc['fit_from']} ops)", "", ""]
            + ["-" if fits[s] is None else f"{fits[s]:.2f}" for s in STAGES]
            + ["-" if fits["total"] is None else f"{fits['total']:.2f}"]
        )
        lines += [f"## {kind}", "", md_table(head, body), ""]
    return "\n".join(lines)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0] if __doc__ else None)
    p.add_argument("--parts", type=int, nargs="+", default=[3, 10, 30, 100, 300, 1000])
    p.add_argument("--kinds", nargs="+", choices=KINDS, default=list(KINDS))
    p.add_argument("--fit-from", type=int, default=300, help="fit exponents from N operations")
    p.add_argument("--label", default="now", help="what this run measures, for the page")
    p.add_argument("--png", action="store_true", help="files: also the PNG figures (--png)")
    p.add_argument("--out", type=Path, default=RESULTS / "stages.json", help="JSON output")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    meta = machine_info()
    began = time.perf_counter()
    rows = []
    for kind in args.kinds:
        for parts in args.parts:
            row = measure(kind, parts, args.png)
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    exponents = {}
    for kind in args.kinds:
        mine = [r for r in rows if r["kind"] == kind]
        fits: dict[str, float | None] = {s: exponent(mine, s, args.fit_from) for s in STAGES}
        for r in mine:
            r["seconds"]["total"] = r["total_s"]
        fits["total"] = exponent(mine, "total", args.fit_from)
        exponents[kind] = fits
    meta["elapsed_s"] = round(time.perf_counter() - began, 1)
    doc = {"label": args.label, "meta": meta, "kinds": args.kinds, "fit_from": args.fit_from,
           "rows": rows, "exponents": exponents}  # fmt: skip
    write_outputs(args.out, doc, markdown(doc))
    print(markdown(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
