"""CP-SAT and FIFO on classic job-shop instances with known optima (ft06, ft10, la01-la40).

Why: these instances have proven optimal makespans, so they show whether the exact
solver's model is right (it must prove the small ones at exactly the known optimum) and
how far FIFO and time-limited CP-SAT land from the truth. Run from the repository root:

    .venv/bin/python -m benchmarks.jssp_bench [--time-limit 10] [--workers 2]

Exits 1 if CP-SAT fails to prove ft06 = 55 and la01-la05 optimal.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from benchmarks.common import (
    HERE,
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
from imr.graph.jobshop import load_jssp
from imr.graph.model import DisjunctiveGraph
from imr.solvers import SolverOptions, SolveStatus, solve

DATA = HERE / "data" / "jssp"
CLAIM = ("ft06", "la01", "la02", "la03", "la04", "la05")


def load_optima() -> dict[str, int]:
    optima: dict[str, int] = json.loads((DATA / "optima.json").read_text(encoding="utf-8"))
    return optima


def size_of(graph: DisjunctiveGraph) -> str:
    jobs = len({n.workpiece for n in graph.nodes})
    return f"{jobs}x{len(graph.resources.exclusive_machines)}"


def run_instance(name: str, optimum: int, options: SolverOptions) -> dict[str, Any]:
    """Both solvers on one instance, each compared with the known optimum."""
    graph = load_jssp(DATA / f"{name}.txt")
    row: dict[str, Any] = {"instance": name, "size": size_of(graph), "optimum": optimum}
    for solver in ("cpsat", "fifo"):
        rec = result_record(solve(graph, solver, options))
        rec["gap_to_optimum"] = ratio_gap(rec["makespan"], optimum)
        row[solver] = rec
    row["consistent"] = consistent(row)
    return row


def consistent(row: dict[str, Any]) -> bool:
    """No solver beats the optimum, no bound exceeds it, and 'optimal' means = optimum."""
    opt = row["optimum"]
    for solver in ("cpsat", "fifo"):
        rec = row[solver]
        if rec["makespan"] is not None and rec["makespan"] < opt:
            return False
        if rec["lower_bound"] is not None and rec["lower_bound"] > opt:
            return False
        if rec["status"] == SolveStatus.OPTIMAL and rec["makespan"] != opt:
            return False
    return True


def progress(i: int, total: int, row: dict[str, Any]) -> None:
    c, f = row["cpsat"], row["fifo"]
    print(
        f"[{i:2d}/{total}] {row['instance']:5s} {row['size']:>6s} opt {row['optimum']:5d} | "
        f"cpsat {num(c['makespan']):>5s} {c['status']:8s} lb {num(c['lower_bound']):>5s} "
        f"gap {pct(c['gap_to_optimum']):>5s}% {c['wall_time']:6.2f}s | "
        f"fifo {num(f['makespan']):>5s} gap {pct(f['gap_to_optimum']):>5s}%"
        + ("" if row["consistent"] else "  INCONSISTENT with the known optimum"),
        flush=True,
    )


def check_claim(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """CP-SAT must prove ft06 and la01-la05 optimal at exactly their known optima."""
    by_name = {r["instance"]: r for r in rows}
    checked = [n for n in CLAIM if n in by_name]
    failed = [
        n
        for n in checked
        if by_name[n]["cpsat"]["status"] != SolveStatus.OPTIMAL
        or by_name[n]["cpsat"]["makespan"] != by_name[n]["optimum"]
    ]
    verdict = "SKIP" if not checked else ("FAIL" if failed else "PASS")
    return {"verdict": verdict, "checked": checked, "failed": failed}


def summarize(rows: list[dict[str, Any]]) -> dict[str, Any]:
    proven = [r["instance"] for r in rows if r["cpsat"]["status"] == SolveStatus.OPTIMAL]
    at_opt = [r["instance"] for r in rows if r["cpsat"]["makespan"] == r["optimum"]]
    return {
        "instances": len(rows),
        "cpsat_proven_optimal": len(proven),
        "cpsat_at_known_optimum": len(at_opt),
        "cpsat_mean_gap": mean([r["cpsat"]["gap_to_optimum"] for r in rows]),
        "fifo_mean_gap": mean([r["fifo"]["gap_to_optimum"] for r in rows]),
        "cpsat_total_time": round(sum(r["cpsat"]["wall_time"] for r in rows), 2),
        "inconsistent": [r["instance"] for r in rows if not r["consistent"]],
    }


def failed_note(claim: dict[str, Any]) -> str:
    return f" (failed: {', '.join(claim['failed'])})" if claim["failed"] else ""


def table_row(r: dict[str, Any]) -> list[str]:
    c, f = r["cpsat"], r["fifo"]
    return [
        *(r["instance"], r["size"], str(r["optimum"]), num(c["makespan"]), c["status"]),
        *(num(c["lower_bound"]), pct(c["gap_to_optimum"], 2), f"{c['wall_time']:.2f}"),
        *(num(f["makespan"]), pct(f["gap_to_optimum"], 1)),
    ]


def markdown(data: dict[str, Any]) -> str:
    s, meta, claim = data["summary"], data["machine"], data["claim"]
    header = ["instance", "size", "optimum", "cpsat makespan", "status", "bound"]
    header += ["gap %", "time s", "fifo makespan", "fifo gap %"]
    rows = [table_row(r) for r in data["instances"]]
    settings = data["settings"]
    return (
        "\n\n".join(
            [
                "# JSSP benchmark: CP-SAT and FIFO against known optima",
                f"CP-SAT time limit {settings['time_limit']:g} s, {settings['workers']} workers. "
                f"{measured_on(meta)} Gap = makespan / known optimum - 1.",
                f"**Summary.** CP-SAT proved {s['cpsat_proven_optimal']} of {s['instances']} "
                f"instances optimal (reached the known optimum on {s['cpsat_at_known_optimum']}); "
                f"mean gap CP-SAT {pct(s['cpsat_mean_gap'], 2)} %, "
                f"FIFO {pct(s['fifo_mean_gap'], 1)} %.",
                f"**Claim (CP-SAT proves {', '.join(claim['checked']) or 'none run'} optimal at "
                f"the known optimum):** "
                f"{claim['verdict']}" + failed_note(claim),
                md_table(header, rows),
                "Instances: ScheduleOpt/benchmarks, CC BY-SA 4.0 (see `data/jssp/README.md`).",
            ]
        )
        + "\n"
    )


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0] if __doc__ else None)
    p.add_argument("--time-limit", type=float, default=10.0, help="CP-SAT seconds per instance")
    p.add_argument("--workers", type=int, default=2, help="CP-SAT search workers")
    p.add_argument("--instances", nargs="+", help="instance names (default: all 42)")
    p.add_argument("--out", type=Path, default=RESULTS / "jssp.json", help="JSON output")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    machine, began = machine_info(), time.perf_counter()
    optima = load_optima()
    names = args.instances or list(optima)
    unknown = [n for n in names if n not in optima]
    if unknown:
        print(f"unknown instances: {', '.join(unknown)} (known: {', '.join(optima)})")
        return 2
    options = SolverOptions(time_limit=args.time_limit, workers=args.workers)
    rows = []
    for i, name in enumerate(names, 1):
        rows.append(run_instance(name, optima[name], options))
        progress(i, len(names), rows[-1])
    data: dict[str, Any] = {
        "benchmark": "jssp",
        "machine": machine | {"elapsed_s": round(time.perf_counter() - began, 1)},
        "settings": {"time_limit": args.time_limit, "workers": args.workers},
        "claim": check_claim(rows),
        "summary": summarize(rows),
        "instances": rows,
    }
    write_outputs(args.out, data, markdown(data))
    claim = data["claim"]
    print(
        f"{claim['verdict']}: CP-SAT proves {', '.join(claim['checked']) or '(none run)'} "
        f"optimal at the known optimum" + failed_note(claim)
    )
    if data["summary"]["inconsistent"]:
        print(f"FAIL: results contradict known optima on {data['summary']['inconsistent']}")
    return 1 if claim["verdict"] == "FAIL" or data["summary"]["inconsistent"] else 0


if __name__ == "__main__":
    sys.exit(main())
