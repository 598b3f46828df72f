"""CP-SAT on the ~1,000-operation lines: the line search (now) against the plain search.

Why: issue 28 asks how close CP-SAT gets to the proved bound on large lines within
10 s. `solve(graph, "cpsat")` now spends part of its time on the workpiece-order search
of `imr.solvers.linesearch` before CP-SAT's LNS; `CpSatSolver(plain=True)` is the code
path before it (randomized MWKR, then LNS). Both get the same time limit and workers on
the same graphs, and which one runs first alternates per seed so that both see the
same load. Gaps are to the best proved bound either reports. Run from the repository
root:

    .venv/bin/python -m benchmarks.line_bench [--time-limit 10] [--workers 2] [--seeds 5]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from benchmarks.common import (
    RESULTS,
    machine_info,
    md_table,
    measured_on,
    num,
    pct,
    ratio_gap,
    result_record,
    write_outputs,
)
from imr.examples.generate import line_with_operations
from imr.graph.build import build_graph, unallocate
from imr.graph.checker import check_schedule
from imr.graph.model import DisjunctiveGraph
from imr.solvers import SolveResult, SolverOptions, solve
from imr.solvers.cpsat import CpSatSolver

MODES = ("fixed", "flexible")
METHODS = ("line", "plain")


def run_method(method: str, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult:
    if method == "line":
        return solve(graph, "cpsat", options)
    result = CpSatSolver(plain=True).solve(graph, options)
    if result.schedule is not None:
        assert not check_schedule(graph, result.schedule), "plain CP-SAT schedule fails the checker"
    return result


def run_seed(args: argparse.Namespace, seed: int) -> list[dict[str, Any]]:
    scene, plan = line_with_operations(args.target, args.stations, seed=seed)
    fixed = build_graph(scene, plan)
    graphs = {"fixed": fixed, "flexible": unallocate(fixed)}
    options = SolverOptions(time_limit=args.time_limit, workers=args.workers, seed=seed)
    order = METHODS if seed % 2 == 0 else METHODS[::-1]
    rows = []
    for mode in MODES:
        got = {m: result_record(run_method(m, graphs[mode], options)) for m in order}
        bound = max(r["lower_bound"] or 0 for r in got.values()) or None
        for rec in got.values():
            rec["gap"] = ratio_gap(rec["makespan"], bound)
        row = {"seed": seed, "mode": mode, "operations": len(fixed.nodes), "bound": bound}
        row |= {"first": order[0], **got}
        rows.append(row)
        line, plain = got["line"], got["plain"]
        print(
            f"seed {seed} {mode:8s} bound {bound} | line {line['makespan']} "
            f"({pct(line['gap'])} %, {line['wall_time']:.2f} s) | plain {plain['makespan']} "
            f"({pct(plain['gap'])} %, {plain['wall_time']:.2f} s)",
            flush=True,
        )
    return rows


def spread(values: list[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def summarize(runs: list[dict[str, Any]], mode: str) -> dict[str, Any]:
    rows = [r for r in runs if r["mode"] == mode]
    out: dict[str, Any] = {"mode": mode, "runs": len(rows)}
    out["bound"] = spread([r["bound"] for r in rows])
    for m in METHODS:
        out[m] = {
            "makespan": spread([r[m]["makespan"] for r in rows]),
            "gap": spread([r[m]["gap"] for r in rows]),
            "wall_time": spread([r[m]["wall_time"] for r in rows]),
        }
    return out


def markdown(data: dict[str, Any]) -> str:
    meta, settings = data["machine"], data["settings"]
    header = ["seed", "allocation", "ops", "proved bound", "first"]
    header += ["line makespan", "line gap %", "line s", "plain makespan", "plain gap %", "plain s"]
    rows = [
        [
            *(str(r["seed"]), r["mode"], str(r["operations"]), num(r["bound"]), r["first"]),
            *(num(r["line"]["makespan"]), pct(r["line"]["gap"]), f"{r['line']['wall_time']:.2f}"),
            num(r["plain"]["makespan"]),
            pct(r["plain"]["gap"]),
            f"{r['plain']['wall_time']:.2f}",
        ]
        for r in data["runs"]
    ]

    def fmt(s: dict[str, float], percent: bool = False, spec: str = "g") -> str:
        def f(v: float) -> str:
            return pct(v) if percent else format(v, spec)

        return f"{f(s['median'])} ({f(s['min'])}-{f(s['max'])})"

    sum_header = ["allocation", "runs", "proved bound", "line makespan", "line gap %"]
    sum_header += ["plain makespan", "plain gap %", "line s", "plain s"]
    sums = [
        [
            *(s["mode"], str(s["runs"]), fmt(s["bound"])),
            *(fmt(s["line"]["makespan"]), fmt(s["line"]["gap"], True)),
            *(fmt(s["plain"]["makespan"]), fmt(s["plain"]["gap"], True)),
            *(fmt(s["line"]["wall_time"], spec=".2f"), fmt(s["plain"]["wall_time"], spec=".2f")),
        ]
        for s in data["summary"]
    ]
    return (
        "\n\n".join(
            [
                "# Large lines: CP-SAT with the line search against plain CP-SAT",
                f"Lines of ~{settings['target']} operations on {settings['stations']} "
                f"stations, seeds 0-{settings['seeds'] - 1}; time limit "
                f"{settings['time_limit']:g} s and {settings['workers']} workers for both "
                f"(the limit covers the whole call). {measured_on(meta)} Gap = makespan / "
                "proved bound - 1, the bound being the best either method proves. "
                "`line` is `solve(graph, 'cpsat')`, `plain` is `CpSatSolver(plain=True)` "
                "(the code path before the line search); `first` says which ran first.",
                "## Median (min-max) over the seeds",
                md_table(sum_header, sums),
                "## Every run",
                md_table(header, rows),
            ]
        )
        + "\n"
    )


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0] if __doc__ else None)
    p.add_argument("--time-limit", type=float, default=10.0, help="seconds per solve")
    p.add_argument("--workers", type=int, default=2, help="CP-SAT search workers")
    p.add_argument("--seeds", type=int, default=5, help="seeds 0..N-1")
    p.add_argument("--target", type=int, default=1000, help="operations per line, about")
    p.add_argument("--stations", type=int, default=24, help="stations per line")
    p.add_argument("--out", type=Path, default=RESULTS / "line-10.json", help="JSON output")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    machine, began = machine_info(), time.perf_counter()
    runs = [row for seed in range(args.seeds) for row in run_seed(args, seed)]
    data: dict[str, Any] = {
        "benchmark": "line",
        "machine": machine | {"elapsed_s": round(time.perf_counter() - began, 1)},
        "settings": vars(args) | {"out": str(args.out)},
        "summary": [summarize(runs, m) for m in MODES],
        "runs": runs,
    }
    write_outputs(args.out, data, markdown(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())
