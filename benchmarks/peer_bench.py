"""imr's CP-SAT beside PyJobShop on classic (JSSP) and flexible (FJSP) job shops.

Why: a peer built on the same engine (PyJobShop's OR-Tools CP-SAT model) shows whether
imr's own model, with its heuristic hint and checker, gives up anything on the classic
instances. Each instance is loaded once into imr's graph (`load_jssp` / `load_fjsp`); the
PyJobShop model is built from that same graph, and the two solvers run one after the
other, with the same time limit, worker count and seed, alternating which goes first.
PyJobShop's schedules are also passed through imr's checker. Run from the repository root:

    .venv/bin/python -m benchmarks.peer_bench [--time-limit 10] [--workers 2]
        [--set jssp fjsp] [--instances ft06 mk01 ...] [--out FILE]

Needs the `bench` extra (`pip install -e '.[bench]'`). Exits 1 if a result contradicts a
known bound or PyJobShop's schedule fails imr's checker.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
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
    write_outputs,
)
from imr.graph.checker import check_schedule
from imr.graph.jobshop import load_fjsp, load_jssp, parse_jssp
from imr.graph.model import SOURCE, TERMINAL, DisjunctiveGraph
from imr.graph.schedules import Schedule, Slot
from imr.solvers import SolverOptions, SolveStatus, solve

JSSP_DATA = HERE / "data" / "jssp"
FJSP_DATA = HERE / "data" / "fjsp"
SETS = ("jssp", "fjsp")
SOLVERS = ("imr", "pyjobshop")
INSTALL_HINT = "pyjobshop is not installed: pip install -e '.[bench]'"
FJSP_FAMILIES = ("mk", "kacem", "fattahi")  # the order of the tables


# ---------------------------------------------------------------- instances and bounds


@dataclass(frozen=True)
class Reference:
    """What is known of an instance's optimal makespan: lower <= optimum <= upper."""

    lower: int
    upper: int
    size: str

    @property
    def closed(self) -> bool:
        return self.lower == self.upper

    def label(self) -> str:
        return str(self.upper) if self.closed else f"{self.lower}-{self.upper}"


def _natural(name: str) -> tuple[int, int, str]:
    match = re.fullmatch(r"([a-z]+)(\d+)", name)
    family, number = (match.group(1), int(match.group(2))) if match else (name, 0)
    rank = FJSP_FAMILIES.index(family) if family in FJSP_FAMILIES else len(FJSP_FAMILIES)
    return rank, number, name


def jssp_references() -> dict[str, Reference]:
    """The 42 classic instances, all closed (optimum from `data/jssp/optima.json`)."""
    optima: dict[str, int] = json.loads((JSSP_DATA / "optima.json").read_text(encoding="utf-8"))
    return {
        name: Reference(opt, opt, size_of(JSSP_DATA / f"{name}.txt"))
        for name, opt in optima.items()
    }


def size_of(path: Path) -> str:
    """`jobs x machines` from the file's header (bks.json's size is wrong for kacem1)."""
    return "x".join(path.read_text(encoding="utf-8").split()[:2])


def fjsp_references() -> dict[str, Reference]:
    """The carried FJSP instances with their best-known bounds from `data/fjsp/bks.json`."""
    bks = {e["instance"]: e for e in json.loads((FJSP_DATA / "bks.json").read_text("utf-8"))}
    names = sorted((p.stem for p in FJSP_DATA.glob("*.txt")), key=_natural)
    return {
        n: Reference(
            int(bks[n]["lower_bound"]),
            int(bks[n]["upper_bound"]),
            size_of(FJSP_DATA / f"{n}.txt"),
        )
        for n in names
    }


REFERENCES: dict[str, Callable[[], dict[str, Reference]]] = {
    "jssp": jssp_references,
    "fjsp": fjsp_references,
}


def load_graph(problem_set: str, name: str) -> DisjunctiveGraph:
    if problem_set == "jssp":
        return load_jssp(JSSP_DATA / f"{name}.txt")
    return load_fjsp(FJSP_DATA / f"{name}.txt")


# ---------------------------------------------------------------- the PyJobShop model


@dataclass(frozen=True)
class PeerModel:
    """A PyJobShop model of a job-shop graph. Task i is `graph.nodes[i]`; mode m is
    `modes[m]` = (operation id, the imr robot it stands for, or None on a fixed machine)."""

    model: Any  # pyjobshop.Model
    modes: tuple[tuple[str, str | None], ...]


def pyjobshop_model(graph: DisjunctiveGraph) -> PeerModel:
    """The same problem in PyJobShop: one job per workpiece, one task per operation, chained
    by end-before-start constraints along C, one machine per resource, makespan objective.

    A JSSP operation (no robot, an exclusive machine) gets one mode on its machine; an
    FJSP operation (robot to choose among `candidates`) gets one mode per candidate, with
    that candidate's own duration. Other graphs (fixed robots, capacities, transports) are
    not job shops and are refused with ValueError.
    """
    from pyjobshop import Model  # lazy: the rest of this module works without it

    if graph.robot_edges or graph.stays or graph.resources.capacity:
        raise ValueError(f"{graph.name}: not a job shop (robot edges, stays or capacities)")
    exclusive = graph.resources.exclusive_machines
    model = Model()
    names = {*exclusive, *(r for n in graph.nodes for r in n.candidates)}
    machines = {m: model.add_machine(name=m) for m in sorted(names, key=_machine_key)}
    jobs = {w: model.add_job(name=w) for w in dict.fromkeys(n.workpiece for n in graph.nodes)}
    tasks = {}
    modes: list[tuple[str, str | None]] = []
    for n in graph.nodes:
        task = model.add_task(jobs[n.workpiece], name=n.id)
        tasks[n.id] = task
        if n.robot is None and n.candidates:
            for robot in n.candidates:
                model.add_mode(task, machines[robot], n.duration_on(robot))
                modes.append((n.id, robot))
        elif n.robot is None and n.processing_machine in exclusive:
            model.add_mode(task, machines[n.machine_1], n.duration)
            modes.append((n.id, None))
        else:
            raise ValueError(f"{graph.name}: operation {n.id} is neither JSSP nor FJSP")
    for arc in graph.conjunctive:
        if arc.tail != SOURCE and arc.head != TERMINAL:
            model.add_end_before_start(tasks[arc.tail], tasks[arc.head])
    model.set_objective(weight_makespan=1)
    return PeerModel(model, tuple(modes))


def _machine_key(name: str) -> tuple[int, str]:
    digits = name.lstrip("M")
    return (int(digits), name) if digits.isdigit() else (sys.maxsize, name)


def peer_schedule(peer: PeerModel, solution: Any) -> Schedule:
    """PyJobShop's solution as an imr schedule, so imr's checker can judge it."""
    slots = []
    for scheduled in solution.tasks:
        op, robot = peer.modes[scheduled.mode]
        slots.append(Slot(op, int(scheduled.start), int(scheduled.end), robot))
    return Schedule.of(slots)


# ---------------------------------------------------------------- running both


def run_imr(graph: DisjunctiveGraph, options: SolverOptions) -> dict[str, Any]:
    """imr's CP-SAT; the wall time is measured around `solve` (model, heuristic hint, check)."""
    began = time.perf_counter()
    result = solve(graph, "cpsat", options)
    wall = time.perf_counter() - began
    return {
        "status": result.status.value,
        "makespan": result.makespan,
        "lower_bound": result.lower_bound,
        "wall_time": round(wall, 4),
        "message": result.message,
    }


_PEER_STATUS = {
    "Optimal": SolveStatus.OPTIMAL,
    "Feasible": SolveStatus.FEASIBLE,
    "Infeasible": SolveStatus.INFEASIBLE,
}


def run_pyjobshop(graph: DisjunctiveGraph, options: SolverOptions) -> dict[str, Any]:
    """PyJobShop with OR-Tools; the wall time covers building its model and solving. Its
    schedule is then checked by imr's checker (outside the timing)."""
    began = time.perf_counter()
    peer = pyjobshop_model(graph)
    result = peer.model.solve(
        solver="ortools",
        time_limit=options.time_limit,
        display=False,
        num_workers=options.workers,
        random_seed=options.seed,
    )
    wall = time.perf_counter() - began
    status = _PEER_STATUS.get(result.status.value, SolveStatus.UNKNOWN)
    found = status in (SolveStatus.OPTIMAL, SolveStatus.FEASIBLE)
    violations: list[str] = []
    makespan = None
    if found:
        schedule = peer_schedule(peer, result.best)
        violations = check_schedule(graph, schedule)
        makespan = schedule.makespan
        if makespan != round(result.objective):
            violations.append(f"objective {result.objective} but makespan {makespan}")
    return {
        "status": status.value,
        "makespan": makespan,
        "lower_bound": math.ceil(result.lower_bound - 1e-6) if found else None,
        "wall_time": round(wall, 4),
        "solver_runtime": round(result.runtime, 4),
        "peer_status": result.status.value,
        "violations": violations[:5],
    }


RUNNERS: dict[str, Callable[[DisjunctiveGraph, SolverOptions], dict[str, Any]]] = {
    "imr": run_imr,
    "pyjobshop": run_pyjobshop,
}


def contradictions(rec: dict[str, Any], ref: Reference) -> list[str]:
    """What in one solver's result cannot be true if the reference bounds are."""
    out = []
    if rec["makespan"] is not None and rec["makespan"] < ref.lower:
        out.append(f"makespan {rec['makespan']} below the known lower bound {ref.lower}")
    if rec["lower_bound"] is not None and rec["lower_bound"] > ref.upper:
        out.append(f"bound {rec['lower_bound']} above the best known makespan {ref.upper}")
    if rec["status"] == SolveStatus.OPTIMAL and (rec["makespan"] or 0) > ref.upper:
        out.append(f"'optimal' at {rec['makespan']}, above the best known {ref.upper}")
    return out + list(rec.get("violations", []))


def run_instance(
    problem_set: str, name: str, ref: Reference, options: SolverOptions, imr_first: bool
) -> dict[str, Any]:
    """Both solvers on one instance, in the given order, each compared with the reference."""
    graph = load_graph(problem_set, name)
    order = SOLVERS if imr_first else SOLVERS[::-1]
    row: dict[str, Any] = {
        "set": problem_set,
        "instance": name,
        "size": ref.size,
        "operations": len(graph.nodes),
        "best_known": {"lower": ref.lower, "upper": ref.upper, "closed": ref.closed},
        "first": order[0],
    }
    for solver in order:
        rec = RUNNERS[solver](graph, options)
        rec["gap"] = ratio_gap(rec["makespan"], ref.upper)  # to the optimum, or to the UB
        rec["contradictions"] = contradictions(rec, ref)
        row[solver] = rec
    row["ratio"] = makespan_ratio(row)
    return row


def makespan_ratio(row: dict[str, Any]) -> float | None:
    a, b = row["imr"]["makespan"], row["pyjobshop"]["makespan"]
    return None if a is None or not b else a / b


def warm_up(options: SolverOptions) -> None:
    """One tiny solve with each, untimed, so neither pays OR-Tools' first-call costs."""
    tiny = parse_jssp("2 2\n0 3 1 2\n1 2 0 4\n", name="warm-up")
    quick = SolverOptions(time_limit=1, workers=options.workers, seed=options.seed)
    for runner in RUNNERS.values():
        runner(tiny, quick)


# ---------------------------------------------------------------- summaries and pages


def better(row: dict[str, Any]) -> str | None:
    """Which solver found the shorter makespan (no schedule counts as infinitely long)."""
    a, b = (row[s]["makespan"] for s in SOLVERS)
    a, b = (math.inf if v is None else v for v in (a, b))
    return None if a == b else ("imr" if a < b else "pyjobshop")


def summarize(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per set: mean and geometric-mean ratio imr / PyJobShop, each solver's mean gap,
    proofs, wins, schedules and total time."""
    ratios = [r["ratio"] for r in rows if r["ratio"] is not None]
    out: dict[str, Any] = {
        "instances": len(rows),
        "compared": len(ratios),
        "mean_ratio": mean(ratios),
        "geomean_ratio": statistics.geometric_mean(ratios) if ratios else None,
        "ties": sum(1 for r in rows if better(r) is None),
    }
    for solver in SOLVERS:
        recs = [r[solver] for r in rows]
        out[solver] = {
            "mean_gap": mean([rec["gap"] for rec in recs]),
            "proven_optimal": sum(1 for rec in recs if rec["status"] == SolveStatus.OPTIMAL),
            "at_best_known": sum(
                1 for r in rows if r[solver]["makespan"] == r["best_known"]["upper"]
            ),
            "no_schedule": sum(1 for rec in recs if rec["makespan"] is None),
            "better_on": [r["instance"] for r in rows if better(r) == solver],
            "total_time": round(sum(rec["wall_time"] for rec in recs), 2),
        }
    out["inconsistent"] = [
        r["instance"] for r in rows if any(r[s]["contradictions"] for s in SOLVERS)
    ]
    return out


def ratio_text(value: float | None) -> str:
    return "-" if value is None else f"{value:.4f}"


def table_row(r: dict[str, Any]) -> list[str]:
    cells = [r["instance"], r["size"], str(r["operations"])]
    ref = r["best_known"]
    known = Reference(ref["lower"], ref["upper"], r["size"])
    cells.append(known.label() + ("" if known.closed else " (open)"))
    cells.append(r["first"])
    for solver in SOLVERS:
        rec = r[solver]
        cells += [num(rec["makespan"]), rec["status"], pct(rec["gap"], 2)]
        cells.append(f"{rec['wall_time']:.2f}")
    cells.append(ratio_text(r["ratio"]))
    if any(r[s]["contradictions"] for s in SOLVERS):
        cells[-1] += " **INCONSISTENT**"
    return cells


HEADER = ["instance", "size", "ops", "best known", "first"]
HEADER += ["imr", "imr status", "imr gap %", "imr s"]
HEADER += ["PyJobShop", "PyJobShop status", "PyJobShop gap %", "PyJobShop s", "ratio"]

TITLES = {
    "jssp": "Classic job shop (ft06, ft10, la01-la40)",
    "fjsp": "Flexible job shop (mk01-mk15, kacem1-4, fattahi1-20)",
}


def summary_text(s: dict[str, Any]) -> str:
    i, p = s["imr"], s["pyjobshop"]
    return (
        f"**Summary ({s['instances']} instances).** Ratio imr / PyJobShop makespan: mean "
        f"{ratio_text(s['mean_ratio'])}, geometric mean {ratio_text(s['geomean_ratio'])} "
        f"(over {s['compared']} with both schedules). Mean gap to the best known: imr "
        f"{pct(i['mean_gap'], 2)} %, PyJobShop {pct(p['mean_gap'], 2)} %. Proved optimal: "
        f"imr {i['proven_optimal']}, PyJobShop {p['proven_optimal']}. At the best known: imr "
        f"{i['at_best_known']}, PyJobShop {p['at_best_known']}. Shorter makespan: imr on "
        f"{len(i['better_on'])} ({', '.join(i['better_on']) or 'none'}), PyJobShop on "
        f"{len(p['better_on'])} ({', '.join(p['better_on']) or 'none'}), equal on "
        f"{s['ties']}. Total time: imr {i['total_time']:.1f} s, PyJobShop "
        f"{p['total_time']:.1f} s."
        + (f" **Inconsistent:** {', '.join(s['inconsistent'])}." if s["inconsistent"] else "")
    )


def markdown(data: dict[str, Any]) -> str:
    meta, settings = data["machine"], data["settings"]
    parts = [
        "# imr's CP-SAT beside PyJobShop",
        f"Both with a time limit of {settings['time_limit']:g} s, {settings['workers']} "
        f"workers and seed {settings['seed']}, run one after the other on each instance, "
        f"alternating which goes first. {measured_on(meta)} "
        "Times are wall times around each call: for imr, `solve(graph, 'cpsat')` (its CP-SAT "
        "model, heuristic hint (the best of FIFO and the dispatching rules) and checker; "
        "its time limit covers all of that); for PyJobShop, "
        "building its model from the same graph and solving (its time limit is CP-SAT's "
        "alone). Gap = makespan / best known - 1 (the optimum on closed instances, the upper "
        "bound on open ones). Ratio = imr makespan / PyJobShop makespan (< 1: imr shorter). "
        "PyJobShop's schedules pass imr's checker unless flagged.",
    ]
    for problem_set in data["sets"]:
        rows = [r for r in data["instances"] if r["set"] == problem_set]
        parts += [
            f"## {TITLES[problem_set]}",
            summary_text(data["summary"][problem_set]),
            md_table(HEADER, [table_row(r) for r in rows]),
        ]
    parts.append(
        "Instances: ScheduleOpt/benchmarks, CC BY-SA 4.0 (see `data/jssp/README.md` and "
        "`data/fjsp/README.md`)."
    )
    return "\n\n".join(parts) + "\n"


# ---------------------------------------------------------------- the command


def progress(i: int, total: int, row: dict[str, Any]) -> None:
    cells = []
    for solver in SOLVERS:
        rec = row[solver]
        cells.append(
            f"{solver} {num(rec['makespan']):>5s} {rec['status']:8s} "
            f"gap {pct(rec['gap'], 2):>6s}% {rec['wall_time']:6.2f}s"
        )
    flag = "  INCONSISTENT" if any(row[s]["contradictions"] for s in SOLVERS) else ""
    ref = row["best_known"]
    known = Reference(ref["lower"], ref["upper"], row["size"]).label()
    print(
        f"[{i:2d}/{total}] {row['instance']:9s} {row['size']:>6s} best {known:>7s} | "
        + " | ".join(cells)
        + f" | ratio {ratio_text(row['ratio'])}{flag}",
        flush=True,
    )


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0] if __doc__ else None)
    p.add_argument("--time-limit", type=float, default=10.0, help="seconds per instance, each")
    p.add_argument("--workers", type=int, default=2, help="CP-SAT search workers, each")
    p.add_argument("--seed", type=int, default=0, help="CP-SAT random seed, each")
    p.add_argument("--set", nargs="+", choices=SETS, default=list(SETS), dest="sets")
    p.add_argument("--instances", nargs="+", help="instance names (default: all of each set)")
    p.add_argument("--out", type=Path, default=RESULTS / "peer.json", help="JSON output")
    return p.parse_args(argv)


def select(sets: list[str], names: list[str] | None) -> list[tuple[str, str, Reference]] | str:
    """(set, instance, reference) to run, or the error line for unknown names."""
    known = {s: REFERENCES[s]() for s in sets}
    if not names:
        return [(s, n, ref) for s in sets for n, ref in known[s].items()]
    unknown = [n for n in names if not any(n in known[s] for s in sets)]
    if unknown:
        listed = ", ".join(n for s in sets for n in known[s])
        return f"unknown instances: {', '.join(unknown)} (known in {'/'.join(sets)}: {listed})"
    return [(s, n, known[s][n]) for s in sets for n in names if n in known[s]]


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        import pyjobshop  # noqa: F401
    except ImportError:
        print(INSTALL_HINT, file=sys.stderr)
        return 2
    machine, began = machine_info(), time.perf_counter()
    chosen = select(args.sets, args.instances)
    if isinstance(chosen, str):
        print(chosen, file=sys.stderr)
        return 2
    options = SolverOptions(time_limit=args.time_limit, workers=args.workers, seed=args.seed)
    warm_up(options)
    rows = []
    for i, (problem_set, name, ref) in enumerate(chosen):
        rows.append(run_instance(problem_set, name, ref, options, imr_first=i % 2 == 0))
        progress(i + 1, len(chosen), rows[-1])
    sets = [s for s in args.sets if any(r["set"] == s for r in rows)]
    data: dict[str, Any] = {
        "benchmark": "peer",
        "machine": machine | {"elapsed_s": round(time.perf_counter() - began, 1)},
        "settings": {"time_limit": args.time_limit, "workers": args.workers, "seed": args.seed},
        "sets": sets,
        "summary": {s: summarize([r for r in rows if r["set"] == s]) for s in sets},
        "instances": rows,
    }
    write_outputs(args.out, data, markdown(data))
    for s in sets:
        summary = data["summary"][s]
        print(
            f"{s}: ratio imr/PyJobShop mean {ratio_text(summary['mean_ratio'])}, "
            f"geomean {ratio_text(summary['geomean_ratio'])}; proved optimal imr "
            f"{summary['imr']['proven_optimal']}, PyJobShop "
            f"{summary['pyjobshop']['proven_optimal']} of {summary['instances']}"
        )
    bad = [n for s in sets for n in data["summary"][s]["inconsistent"]]
    if bad:
        print(f"FAIL: results contradict known bounds or imr's checker on {', '.join(bad)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
