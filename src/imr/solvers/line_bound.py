"""The bottleneck of a line, and a lower bound that counts blocking around it.

Why: on the generated lines the proved bound of `imr.solvers.bounds` is set by one
one-place machine (capacity 1) that most workpieces pass through: its earliest head,
plus every stay on it at its shortest (transport in, process, transport out), plus its
least tail. The search (`imr.solvers.linesearch`) orders workpieces starting from that
machine, and this module also tightens the bound there by what one-place neighbours
force on consecutive stays.

Blocking. Let k and j be consecutive stays on a one-place machine M (k leaves, then j
enters), and let both workpieces go next to the same one-place machine N. k enters N
when its transport out of M starts, and N holds one workpiece, so j's transport out of
M cannot start before k's stay on N is over: at least k's stay on N at its shortest
(transport in, process, transport out of N). Measured at the ends of the stays on M:

    E_j >= E_k + max(span_j, stayN_k - out_k + out_j)

where span is a stay's shortest length and out the length of its transport out; so
j's stay costs M at least c(k, j) after k's (span_j when they go to different places).
For the stays in their order on M, the intervals [E_j - in(j), E_j], with in(j) the
least c(k, j) over every other k, do not overlap, start no earlier than the head of j's
stay minus (in(j) - span_j) and are followed by j's tail: a one-machine schedule with
those heads, lengths and tails, so Jackson's preemptive bound on them bounds the
makespan (`imr.solvers.bounds.jackson_preemptive`). Where no pair is forced,
in(j) = span_j and it is the bound of `imr.solvers.bounds` again.
"""

from __future__ import annotations

from dataclasses import dataclass

from imr.graph.model import DisjunctiveGraph, Node
from imr.solvers.bounds import _span, _successors, heads, jackson_preemptive, tails


@dataclass(frozen=True)
class Bottleneck:
    """The one-place machine with the strongest one-machine bound, and each of its
    workpieces' earliest start there (the head of its transport in)."""

    machine: str
    bound: int
    heads: dict[str, int]


def bottleneck(graph: DisjunctiveGraph) -> Bottleneck | None:
    """The capacity-1 machine whose stays give the largest Jackson bound (None if the
    graph has no such machine with stays)."""
    before, after = heads(graph), tails(graph)
    succ = _successors(graph)
    best: Bottleneck | None = None
    for machine, capacity in graph.resources.capacity.items():
        stays = _closed(graph, machine)
        if capacity != 1 or not stays:
            continue
        jobs = [(before[e], _span(graph, succ, e, leave), after[leave]) for _, e, leave in stays]
        value = jackson_preemptive(jobs)
        if best is None or value > best.bound:
            best = Bottleneck(machine, value, {w: before[e] for w, e, _ in stays})
    return best


def _closed(graph: DisjunctiveGraph, machine: str) -> list[tuple[str, str, str]]:
    """(workpiece, enter, leave) of the machine's stays, or [] if one of them begins or
    ends outside the plan (the bound then leaves the machine to `imr.solvers.bounds`)."""
    out = []
    for s in graph.stays_on(machine):
        if s.enter is None or s.leave is None:
            return []
        out.append((s.workpiece, s.enter, s.leave))
    return out


def _longest(node: Node) -> int:
    return max([node.duration, *(d for _, d in node.durations)])


def blocking_bound(graph: DisjunctiveGraph) -> int:
    """The bound of the module over every one-place machine (0 if there is none)."""
    before, after = heads(graph), tails(graph)
    succ, by_id = _successors(graph), graph.by_id
    capacity = graph.resources.capacity
    # Where each transport takes its workpiece (a one-place machine), and the shortest
    # stay there.
    onward: dict[str, tuple[str, int]] = {}
    for s in graph.stays:
        if s.enter is not None and s.leave is not None and capacity.get(s.machine) == 1:
            onward[s.enter] = (s.machine, _span(graph, succ, s.enter, s.leave))
    best = 0
    for machine, cap in capacity.items():
        stays = _closed(graph, machine)
        if cap != 1 or not stays:
            continue
        span = {leave: _span(graph, succ, e, leave) for _, e, leave in stays}
        jobs = []
        for _, enter, leave in stays:
            cost = span[leave]
            others = [k for _, _, k in stays if k != leave]
            if others and leave in onward:
                cost = min(_after(k, leave, onward, span, by_id) for k in others)
            jobs.append((before[enter] - (cost - span[leave]), cost, after[leave]))
        # A lowered head may fall below 0, where Jackson's schedule would start anyway:
        # shift every head by the same amount (the bound shifts with them) and back.
        shift = max(0, -min(r for r, _, _ in jobs))
        shifted = [(r + shift, p, q) for r, p, q in jobs]
        best = max(best, jackson_preemptive(shifted) - shift)
    return best


def _after(
    k: str, j: str, onward: dict[str, tuple[str, int]], span: dict[str, int], by_id: dict[str, Node]
) -> int:
    """c(k, j) of the module: what j's stay costs the machine right after k's (k and j
    are the transports that end the two stays)."""
    if k in onward and onward[k][0] == onward[j][0]:
        return max(span[j], onward[k][1] - _longest(by_id[k]) + by_id[j].duration)
    return span[j]
