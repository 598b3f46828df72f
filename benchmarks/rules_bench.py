"""FIFO and the dispatching rules side by side: generated lines, job shops, flexible shops.

Why: the rules exist to give FIFO company (and CP-SAT a better start), so each one's worth
is its makespan beside FIFO's on the same graphs. Lines have no known optimum, so they are
measured against the proved lower bound of `imr.solvers.bounds`; the classic instances
against their known optima. Every schedule passes the checker (through `solve`). Run from
the repository root:

    .venv/bin/python -m benchmarks.rules_bench [--seeds 5] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from benchmarks.common import HERE, RESULTS, machine_info, md_table, measured_on, write_outputs
from imr.examples.generate import line_with_operations
from imr.graph.build import build_graph, unallocate
from imr.graph.jobshop import load_fjsp, load_jssp
from imr.graph.model import DisjunctiveGraph
from imr.solvers import SolverOptions, solve
from imr.solvers.bounds import lower_bound

RULES = ("fifo", "mwkr", "mopnr", "spt", "dispatch")
SIZES = ((100, 8), (300, 12), (1000, 24))


def measure(graph: DisjunctiveGraph, reference: int) -> dict[str, Any]:
    """Each rule's makespan, its gap to `reference` and its time (fastest of 3)."""
    row: dict[str, Any] = {"operations": len(graph.nodes), "reference": reference}
    for rule in RULES:
        results = [solve(graph, rule, SolverOptions()) for _ in range(3)]
        best = min(results, key=lambda r: r.wall_time)
        span = best.makespan
        row[rule] = {
            "makespan": span,
            "gap": None if span is None else span / reference - 1,
            "ms": round(1000 * best.wall_time, 2),
        }
    return row


def lines(seeds: int) -> list[dict[str, Any]]:
    rows = []
    for target, stations in SIZES:
        for seed in range(seeds):
            scene, plan = line_with_operations(target, stations, seed=seed)
            fixed = build_graph(scene, plan)
            for mode, graph in (("fixed", fixed), ("flexible", unallocate(fixed))):
                row = measure(graph, lower_bound(graph))
                rows.append({"set": f"line ~{target}", "case": f"seed {seed} {mode}", **row})
    return rows


def shops() -> list[dict[str, Any]]:
    rows = []
    optima = json.loads((HERE / "data" / "jssp" / "optima.json").read_text(encoding="utf-8"))
    for name, optimum in optima.items():
        graph = load_jssp(HERE / "data" / "jssp" / f"{name}.txt")
        rows.append({"set": "jssp", "case": name, **measure(graph, optimum)})
    bks = json.loads((HERE / "data" / "fjsp" / "bks.json").read_text(encoding="utf-8"))
    for entry in bks:
        path = HERE / "data" / "fjsp" / f"{entry['instance']}.txt"
        if path.exists():
            row = measure(load_fjsp(path), entry["upper_bound"])
            rows.append({"set": "fjsp", "case": entry["instance"], **row})
    return rows


def summary(rows: list[dict[str, Any]]) -> list[list[str]]:
    """Per set: each rule's mean gap, and how often it was (one of) the shortest."""
    table = []
    for name in dict.fromkeys(r["set"] for r in rows):
        group = [r for r in rows if r["set"] == name]
        cells = [name, str(len(group))]
        for rule in RULES:
            gaps = [r[rule]["gap"] for r in group if r[rule]["gap"] is not None]
            wins = sum(
                r[rule]["makespan"] == min(r[x]["makespan"] or 10**9 for x in RULES[:-1])
                for r in group
            )
            mean_gap = f"{100 * statistics.fmean(gaps):.1f} %" if gaps else "-"
            cells.append(f"{mean_gap} ({wins})")
        table.append(cells)
    return table


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="seeds 0..N-1 per line size")
    parser.add_argument("--out", type=Path, default=RESULTS / "rules.json")
    args = parser.parse_args(argv)
    meta = machine_info()
    began = time.perf_counter()
    rows = lines(args.seeds) + shops()
    meta["elapsed_s"] = round(time.perf_counter() - began, 1)
    header = ["set", "cases", *[f"{rule}: mean gap (best)" for rule in RULES]]
    markdown = "\n\n".join(
        [
            "# FIFO and the dispatching rules",
            measured_on(meta),
            "Gap: makespan / reference - 1, the reference being the proved lower bound on "
            "the lines and the known optimum (best known for FJSP) on the classic "
            "instances. In brackets: the cases where the rule's makespan is the shortest "
            "of FIFO, mwkr, mopnr and spt (ties count for each); `dispatch` is the best of "
            "them, so it always is.",
            md_table(header, summary(rows)),
        ]
    )
    write_outputs(args.out, {"benchmark": "rules", "machine": meta, "rows": rows}, markdown + "\n")
    print(md_table(header, summary(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
