"""How FIFO and CP-SAT scale on generated production lines of ~100 and ~1,000 operations.

Why: the job-shop instances say how good the solvers are, not how their cost grows with
the size of a real cell, nor what flexible allocation (the solver picks the robots) costs.
This runs both solvers, with fixed and with flexible allocation, on a few seeds per size,
and times graph construction too. No optimum is known, so gaps are measured against
CP-SAT's proven lower bound. Run from the repository root:

    .venv/bin/python -m benchmarks.scale_bench [--time-limit 10] [--workers 2] [--seeds 3]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

from benchmarks.common import (
    RESULTS,
    machine_info,
    md_table,
    mean,
    measured_on,
    num,
    pct,
    ratio_gap,
    result_record,
    write_outputs,
)
from imr.examples.generate import line_with_operations
from imr.graph.build import build_graph, unallocate
from imr.graph.model import DisjunctiveGraph
from imr.solvers import SolverOptions, solve

MODES = ("fixed", "flexible")


def construct(
    target: int, stations: int, seed: int, timed: bool = False
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Generate the line and build G (fixed) and its unallocated copy, timing each step.
    `timed`: the line has positions, carrier speeds and station times, so every duration
    is in seconds (transports 5-8 s, processes 20-90 s) instead of 1-3 steps."""
    t0 = time.perf_counter()
    scene, plan = line_with_operations(target, stations, seed=seed, timed=timed)
    t1 = time.perf_counter()
    fixed = build_graph(scene, plan)
    t2 = time.perf_counter()
    flexible = unallocate(fixed)
    t3 = time.perf_counter()
    info = {
        "target": target,
        "stations": stations,
        "seed": seed,
        "operations": len(fixed.nodes),
        "robots": len(scene.robots),
        "workpieces": len(scene.workpieces),
        "generate_s": round(t1 - t0, 4),
        "build_graph_s": round(t2 - t1, 4),
        "unallocate_s": round(t3 - t2, 4),
    }
    return info, {"fixed": fixed, "flexible": flexible}


def build_time(info: dict[str, Any], mode: str) -> float:
    extra = info["unallocate_s"] if mode == "flexible" else 0.0
    return round(float(info["build_graph_s"]) + extra, 4)


def run_fifo(graph: DisjunctiveGraph, options: SolverOptions, repeats: int) -> dict[str, Any]:
    """FIFO takes milliseconds, so keep the fastest of a few runs to damp timer noise."""
    results = [solve(graph, "fifo", options) for _ in range(max(repeats, 1))]
    best = min(results, key=lambda r: r.wall_time)
    return result_record(best)


def run_mode(graph: DisjunctiveGraph, options: SolverOptions, repeats: int) -> dict[str, Any]:
    """Both solvers on one graph; gaps against CP-SAT's bound (None if it found none)."""
    fifo = run_fifo(graph, options, repeats)
    cpsat = result_record(solve(graph, "cpsat", options))
    for rec in (fifo, cpsat):  # both against the same, proven bound
        rec["gap_to_cpsat_lb"] = ratio_gap(rec["makespan"], cpsat["lower_bound"])
    return {"fifo": fifo, "cpsat": cpsat}


def progress(info: dict[str, Any], mode: str, run: dict[str, Any]) -> None:
    f, c = run["fifo"], run["cpsat"]
    print(
        f"~{info['target']:<5d} seed {info['seed']} {mode:8s} {info['operations']:4d} ops "
        f"{info['robots']:2d} robots build {1000 * info['build_graph_s']:6.1f} ms | "
        f"fifo {num(f['makespan']):>4s} {1000 * f['wall_time']:7.1f} ms "
        f"gap {pct(f['gap_to_cpsat_lb']):>5s}% | cpsat {num(c['makespan']):>4s} "
        f"{c['status']:8s} lb {num(c['lower_bound']):>4s} {c['wall_time']:6.2f} s "
        f"gap {pct(c['gap_to_cpsat_lb']):>5s}%",
        flush=True,
    )


def summarize(runs: list[dict[str, Any]], target: int, mode: str) -> dict[str, Any]:
    """Means over the seeds of one size and allocation mode."""
    rows = [r for r in runs if r["target"] == target and r["mode"] == mode]
    return {
        "target": target,
        "mode": mode,
        "runs": len(rows),
        "operations": mean([r["operations"] for r in rows]),
        "robots": mean([r["robots"] for r in rows]),
        "build_s": mean([r["build_s"] for r in rows]),
        "fifo_time_s": mean([r["fifo"]["wall_time"] for r in rows]),
        "cpsat_time_s": mean([r["cpsat"]["wall_time"] for r in rows]),
        "cpsat_status": dict(Counter(r["cpsat"]["status"] for r in rows)),
        "fifo_gap": mean([r["fifo"]["gap_to_cpsat_lb"] for r in rows]),
        "cpsat_gap": mean([r["cpsat"]["gap_to_cpsat_lb"] for r in rows]),
    }


def statuses(s: dict[str, Any]) -> str:
    return ", ".join(f"{v}/{s['runs']} {k}" for k, v in sorted(s["cpsat_status"].items()))


def grows(small: float | None, large: float | None, n: float, unit: float, label: str) -> str:
    """'a -> b (r x, exponent k)': k with time ~ size^k between the two sizes."""
    if not small or not large:
        return f"{label}: not measured"
    r = large / small
    k = math.log(r) / math.log(n) if n > 1 else float("nan")
    return f"{label} {small * unit:.1f} -> {large * unit:.1f} ({r:.1f}x, exponent {k:.2f})"


def growth(small: dict[str, Any], large: dict[str, Any], limit: float) -> str:
    """How cost grows from the small to the large size, written from the measured means."""
    n = large["operations"] / small["operations"]
    return "\n".join(
        [
            f"**{small['mode'].capitalize()} allocation**, {small['operations']:.0f} -> "
            f"{large['operations']:.0f} operations ({n:.1f}x):",
            "",
            "- " + grows(small["fifo_time_s"], large["fifo_time_s"], n, 1000, "FIFO time, ms:"),
            "- " + grows(small["build_s"], large["build_s"], n, 1000, "graph construction, ms:"),
            f"- CP-SAT at the {limit:g} s limit: {statuses(small)} at ~{small['target']} ops "
            f"(mean gap {pct(small['cpsat_gap'])} % to its own bound, "
            f"{small['cpsat_time_s']:.2f} s), {statuses(large)} at ~{large['target']} ops "
            f"(mean gap {pct(large['cpsat_gap'])} %, {large['cpsat_time_s']:.2f} s)",
            f"- FIFO's mean gap to CP-SAT's bound: {pct(small['fifo_gap'])} % -> "
            f"{pct(large['fifo_gap'])} %",
        ]
    )


def run_row(r: dict[str, Any]) -> list[str]:
    f, c = r["fifo"], r["cpsat"]
    return [
        *(f"~{r['target']}", str(r["seed"]), r["mode"], str(r["operations"]), str(r["robots"])),
        *(f"{1000 * r['build_s']:.1f}", num(f["makespan"]), f"{1000 * f['wall_time']:.1f}"),
        *(num(c["makespan"]), c["status"], num(c["lower_bound"]), f"{c['wall_time']:.2f}"),
        *(pct(f["gap_to_cpsat_lb"]), pct(c["gap_to_cpsat_lb"])),
    ]


def summary_row(s: dict[str, Any]) -> list[str]:
    return [
        *(f"~{s['target']}", s["mode"], f"{s['operations']:.0f}", f"{s['robots']:.0f}"),
        *(f"{1000 * s['build_s']:.1f}", f"{1000 * s['fifo_time_s']:.1f}"),
        *(f"{s['cpsat_time_s']:.2f}", statuses(s), pct(s["fifo_gap"]), pct(s["cpsat_gap"])),
    ]


def markdown(data: dict[str, Any]) -> str:
    meta, settings = data["machine"], data["settings"]
    header = ["size", "seed", "allocation", "ops", "robots", "build ms", "FIFO makespan"]
    header += ["FIFO ms", "CP-SAT makespan", "status", "CP-SAT bound", "CP-SAT s"]
    header += ["FIFO gap %", "CP-SAT gap %"]
    sums = [summary_row(s) for s in data["summary"]]
    sum_header = ["size", "allocation", "ops", "robots", "build ms", "FIFO ms", "CP-SAT s"]
    sum_header += ["CP-SAT status", "FIFO gap %", "CP-SAT gap %"]
    return (
        "\n\n".join(
            [
                "# Scale benchmark: generated production lines"
                + (" timed in seconds" if settings.get("timed") else ""),
                f"CP-SAT time limit {settings['time_limit']:g} s, {settings['workers']} workers; "
                f"FIFO time is the fastest of {settings['fifo_repeats']} runs. "
                f"{measured_on(meta)} Gap = makespan / CP-SAT lower bound - 1. Build = "
                "`build_graph` (plus `unallocate` for flexible). CP-SAT time includes "
                "building its model, the FIFO warm start and the left shift.",
                "## How cost grows with size",
                *data["growth"],
                "## Means per size and allocation",
                md_table(sum_header, sums),
                "## Every run",
                md_table(header, [run_row(r) for r in data["runs"]]),
            ]
        )
        + "\n"
    )


def parse_size(text: str) -> tuple[int, int]:
    target, _, stations = text.partition(":")
    return int(target), int(stations)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0] if __doc__ else None)
    p.add_argument("--time-limit", type=float, default=10.0, help="CP-SAT seconds per run")
    p.add_argument("--workers", type=int, default=2, help="CP-SAT search workers")
    p.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 per size")
    p.add_argument(
        "--sizes",
        nargs="+",
        type=parse_size,
        default=[(100, 8), (1000, 24)],
        metavar="OPS:STATIONS",
        help="target operations and stations per size",
    )
    p.add_argument("--fifo-repeats", type=int, default=5, help="FIFO runs, fastest kept")
    p.add_argument("--timed", action="store_true", help="durations in seconds from the layout")
    p.add_argument("--out", type=Path, default=RESULTS / "scale.json", help="JSON output")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    machine, began = machine_info(), time.perf_counter()
    options = SolverOptions(time_limit=args.time_limit, workers=args.workers)
    runs = []
    for target, stations in args.sizes:
        for seed in range(args.seeds):
            info, graphs = construct(target, stations, seed, args.timed)
            for mode in MODES:
                run = run_mode(graphs[mode], options, args.fifo_repeats)
                progress(info, mode, run)
                runs.append({**info, "mode": mode, "build_s": build_time(info, mode), **run})
    targets = [t for t, _ in args.sizes]
    summary = [summarize(runs, t, m) for t in targets for m in MODES]
    pairs = [(min(targets), max(targets))] if len(set(targets)) > 1 else []
    by_key = {(s["target"], s["mode"]): s for s in summary}
    growth_lines = [
        growth(by_key[a, m], by_key[b, m], args.time_limit) for a, b in pairs for m in MODES
    ]
    data: dict[str, Any] = {
        "benchmark": "scale",
        "machine": machine | {"elapsed_s": round(time.perf_counter() - began, 1)},
        "settings": vars(args) | {"out": str(args.out)},
        "growth": growth_lines,
        "summary": summary,
        "runs": runs,
    }
    write_outputs(args.out, data, markdown(data))
    print("\n".join(growth_lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
