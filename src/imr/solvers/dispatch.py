"""Classic dispatching rules beside the paper's FIFO, on the same list-scheduling engine.

FIFO starts whatever became ready first; on long lines that lets short, early work crowd
out the workpieces with the most still to do, which then finish late. The rules here
order the ready operations differently (ties go to the one ready first, then to its
position in O) and take the free candidate robot that finishes soonest:

- `mwkr`, most work remaining: the longest chain of work still ahead of the operation's
  workpiece, itself included (the critical-path rule);
- `mopnr`, most operations remaining: the same, counted in operations;
- `spt`, shortest processing time first;
- `dispatch`: every rule above and FIFO, keeping the shortest schedule.

All are deterministic and take milliseconds on a thousand operations; CP-SAT starts from
the best of them. On large models it first spends part of its time on `sample_mwkr`:
MWKR again and again with each workpiece's remaining work shifted by a random amount, a
cheap way out of the one order that the deterministic rule is stuck with.
"""

from __future__ import annotations

import random
import time
from collections import defaultdict
from collections.abc import Callable
from enum import StrEnum

from imr.graph.model import DisjunctiveGraph, Node
from imr.solvers.base import SolveResult, SolverOptions
from imr.solvers.bounds import lower_bound, operation_order
from imr.solvers.fifo import first_in
from imr.solvers.listing import Outcome, Priority, as_result, list_schedule


class Rule(StrEnum):
    MWKR = "mwkr"
    MOPNR = "mopnr"
    SPT = "spt"


def _ahead(graph: DisjunctiveGraph, weight: Callable[[Node], int]) -> dict[str, int]:
    """Per operation: the heaviest chain from it to the end, itself included."""
    successors: dict[str, list[str]] = defaultdict(list)
    for oid, preds in graph.predecessors.items():
        for p in preds:
            successors[p].append(oid)
    memo: dict[str, int] = {}
    by_id = graph.by_id
    for oid in reversed(operation_order(graph)):
        after = max((memo[s] for s in successors[oid]), default=0)
        memo[oid] = weight(by_id[oid]) + after
    return memo


def priority(graph: DisjunctiveGraph, rule: Rule) -> Priority:
    """The sort key of `rule` on `graph` (smaller starts first)."""
    if rule is Rule.SPT:
        return lambda node, ready: (node.duration, ready, node.index)
    weight: Callable[[Node], int] = (lambda n: n.duration) if rule is Rule.MWKR else (lambda n: 1)
    ahead = _ahead(graph, weight)
    return lambda node, ready: (-ahead[node.id], ready, node.index)


def run_rule(graph: DisjunctiveGraph, rule: Rule) -> Outcome:
    return list_schedule(graph, priority(graph, rule), balance=True)


class DispatchSolver:
    """One dispatching rule as a solver."""

    def __init__(self, rule: Rule) -> None:
        self.rule = rule
        self.name = rule.value

    def solve(self, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult:
        began = time.perf_counter()
        return as_result(self.name, graph, run_rule(graph, self.rule), began)


class BestRuleSolver:
    """Every rule and FIFO; the shortest schedule wins (ties to the earlier rule)."""

    name = "dispatch"

    def solve(self, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult:
        began = time.perf_counter()
        best = best_heuristic(graph, options)
        return SolveResult(
            self.name,
            best.status,
            best.schedule,
            best.lower_bound,
            time.perf_counter() - began,
            best.message if best.schedule is None else f"best rule: {best.solver}",
        )


def best_heuristic(
    graph: DisjunctiveGraph, options: SolverOptions, bound: int | None = None
) -> SolveResult:
    """The shortest schedule among FIFO and the rules (FIFO's result if all are stuck);
    `bound`: the lower bound, when the caller has computed it already."""
    began = time.perf_counter()
    bound = lower_bound(graph) if bound is None else bound
    results = [as_result("fifo", graph, list_schedule(graph, first_in), began, bound)]
    for rule in Rule:
        results.append(as_result(rule.value, graph, run_rule(graph, rule), began, bound))
    found = [r for r in results if r.schedule is not None]
    if not found:
        return results[0]
    return min(found, key=lambda r: r.makespan or 0)


#: Random shifts of a workpiece's remaining work, as shares of the mean chain of work.
NOISE = (0.15, 0.3, 0.45)


def sample_mwkr(graph: DisjunctiveGraph, until: float, seed: int = 0) -> Outcome:
    """The shortest of randomized MWKR schedules drawn until `until` (perf_counter)."""
    ahead = _ahead(graph, lambda n: n.duration)
    heads = [ahead[n.id] for n in graph.nodes if not graph.predecessors[n.id]]
    scale = sum(heads) / max(len(heads), 1)
    workpieces = sorted({n.workpiece for n in graph.nodes})
    rng = random.Random(seed)
    best = Outcome(None, "no sample was drawn")
    draw = 0
    while time.perf_counter() < until:
        noise = NOISE[draw % len(NOISE)] * scale
        shift = {w: rng.random() * noise for w in workpieces}
        draw += 1
        outcome = list_schedule(graph, _shifted(ahead, shift), balance=True)
        if outcome.schedule is not None and (
            best.schedule is None or outcome.schedule.makespan < best.schedule.makespan
        ):
            best = outcome
    return best


def _shifted(ahead: dict[str, int], shift: dict[str, float]) -> Priority:
    return lambda node, ready: (-(ahead[node.id] + shift[node.workpiece]), ready, node.index)
