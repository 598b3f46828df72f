"""Lower bounds on the makespan, proved by relaxation: no schedule is shorter.

They are cheap (milliseconds on a thousand operations), so every heuristic reports a gap
and CP-SAT states a bound even when its own search has not proved one:

- the longest workpiece chain;
- the busiest robot or exclusive machine, and flexible work shared evenly at best;
- one resource at a time with heads and tails: each operation cannot start before its
  head (the work that must precede it) and leaves its tail (the work that must follow)
  after it ends. Scheduling one resource alone, preemptively, in Jackson's order (most
  tail first among the released) is a relaxation of the whole problem, so its length
  bounds the makespan. A machine of capacity 1 is such a resource for the stays of its
  workpieces, from the start of the transport in to the end of the transport out; a
  machine of capacity k gives the energy bound min head + ceil(stays / k) + min tail.
"""

from __future__ import annotations

import heapq
from collections import defaultdict
from collections.abc import Iterable

from imr.graph.model import DisjunctiveGraph

Job = tuple[int, int, int]  # head, length, tail


def longest_chain(graph: DisjunctiveGraph) -> int:
    """The longest workpiece sequence: no schedule is shorter."""
    first = heads(graph)
    return max((first[n.id] + n.duration for n in graph.nodes), default=0)


def resource_load(graph: DisjunctiveGraph) -> int:
    """The busiest fixed robot or exclusive machine: it does its work one at a time."""
    load: dict[tuple[str, str], int] = defaultdict(int)
    exclusive = graph.resources.exclusive_machines
    for n in graph.nodes:
        if n.robot is not None:
            load["robot", n.robot] += n.duration
        if n.processing_machine in exclusive:
            load["machine", n.machine_1] += n.duration
    free = [n.duration for n in graph.nodes if n.robot is None and n.candidates]
    robots = len(graph.robots)
    if free and robots:  # flexible work shared evenly at best
        fixed = sum(v for (kind, _), v in load.items() if kind == "robot")
        load["robots", "*"] = -(-(fixed + sum(free)) // robots)
    return max(load.values(), default=0)


def heads_and_tails(graph: DisjunctiveGraph) -> int:
    """The strongest one-resource relaxation with heads and tails (see the module)."""
    return _one_resource(graph, heads(graph), tails(graph))


def _one_resource(graph: DisjunctiveGraph, before: dict[str, int], after: dict[str, int]) -> int:
    best = 0
    for jobs in _unary_resources(graph, before, after):
        best = max(best, jackson_preemptive(jobs))
    for jobs, capacity in _shared_machines(graph, before, after):
        energy = -(-sum(p for _, p, _ in jobs) // capacity)
        best = max(best, min(r for r, _, _ in jobs) + energy + min(q for _, _, q in jobs))
    return best


def lower_bound(graph: DisjunctiveGraph) -> int:
    """The best of the bounds above, with heads and tails computed once for all of them."""
    before, after = heads(graph), tails(graph)
    chain = max((before[n.id] + n.duration for n in graph.nodes), default=0)
    return max(chain, resource_load(graph), _one_resource(graph, before, after))


def jackson_preemptive(jobs: list[Job]) -> int:
    """The length of the preemptive one-machine schedule that runs, at every moment, the
    released job with the longest tail: optimal for the relaxation, so a valid bound."""
    pending = sorted(jobs)
    ready: list[tuple[int, int]] = []  # (-tail, remaining)
    t, i, best = 0, 0, 0
    while i < len(pending) or ready:
        if not ready:
            t = max(t, pending[i][0])
        while i < len(pending) and pending[i][0] <= t:
            _, p, q = pending[i]
            heapq.heappush(ready, (-q, p))
            i += 1
        neg_tail, left = heapq.heappop(ready)
        until = pending[i][0] if i < len(pending) else t + left
        run = min(left, until - t)
        t += run
        if run < left:
            heapq.heappush(ready, (neg_tail, left - run))
        else:
            best = max(best, t - neg_tail)
    return best


def _successors(graph: DisjunctiveGraph) -> dict[str, list[str]]:
    succ: dict[str, list[str]] = defaultdict(list)
    for oid, preds in graph.predecessors.items():
        for p in preds:
            succ[p].append(oid)
    return succ


def operation_order(graph: DisjunctiveGraph) -> list[str]:
    """Operations with every predecessor first (a cycle's operations are left out)."""
    preds = graph.predecessors
    waiting = {oid: len(ps) for oid, ps in preds.items()}
    succ = _successors(graph)
    order = [oid for oid, count in waiting.items() if count == 0]
    for oid in order:
        for s in succ[oid]:
            waiting[s] -= 1
            if waiting[s] == 0:
                order.append(s)
    return order


def heads(graph: DisjunctiveGraph) -> dict[str, int]:
    """Earliest start of each operation: the longest chain of work before it."""
    preds, by_id = graph.predecessors, graph.by_id
    found: dict[str, int] = defaultdict(int)
    for oid in operation_order(graph):
        found[oid] = max((found[p] + by_id[p].duration for p in preds[oid]), default=0)
    return found


def tails(graph: DisjunctiveGraph) -> dict[str, int]:
    """The longest chain of work that must follow each operation's end."""
    succ, by_id = _successors(graph), graph.by_id
    found: dict[str, int] = defaultdict(int)
    for oid in reversed(operation_order(graph)):
        found[oid] = max((found[s] + by_id[s].duration for s in succ[oid]), default=0)
    return found


def _unary_resources(
    graph: DisjunctiveGraph, heads: dict[str, int], tails: dict[str, int]
) -> Iterable[list[Job]]:
    """Fixed robots, exclusive machines, interference zones and one-place machines, as
    job lists."""
    groups: dict[tuple[str, str], list[Job]] = defaultdict(list)
    exclusive = graph.resources.exclusive_machines
    for n in graph.nodes:
        job = (heads[n.id], n.duration, tails[n.id])
        if n.robot is not None:
            groups["robot", n.robot].append(job)
        if n.processing_machine in exclusive:
            groups["machine", n.machine_1].append(job)
        for zone in graph.zones_of(n):
            groups["zone", zone].append(job)
    yield from groups.values()
    for jobs, capacity in _stays(graph, heads, tails):
        if capacity == 1:
            yield jobs


def _shared_machines(
    graph: DisjunctiveGraph, heads: dict[str, int], tails: dict[str, int]
) -> Iterable[tuple[list[Job], int]]:
    for jobs, capacity in _stays(graph, heads, tails):
        if capacity > 1 and jobs:
            yield jobs, capacity


def _stays(
    graph: DisjunctiveGraph, heads: dict[str, int], tails: dict[str, int]
) -> Iterable[tuple[list[Job], int]]:
    """Per machine of finite capacity: its workpieces' stays that start and end within
    the plan, each as (head of the transport in, shortest stay, tail after leaving)."""
    succ = _successors(graph)
    for machine, capacity in graph.resources.capacity.items():
        jobs = [
            (heads[s.enter], _span(graph, succ, s.enter, s.leave), tails[s.leave])
            for s in graph.stays_on(machine)
            if s.enter is not None and s.leave is not None
        ]
        if jobs:
            yield jobs, capacity


def _span(graph: DisjunctiveGraph, succ: dict[str, list[str]], first: str, last: str) -> int:
    """The shortest time from `first`'s start to `last`'s end: the longest chain of work
    between them, both included (0 if `last` does not follow `first`: no bound)."""
    by_id = graph.by_id
    longest: dict[str, int] = {first: by_id[first].duration}
    frontier = [first]
    while frontier:
        oid = frontier.pop()
        for s in succ[oid]:
            value = longest[oid] + by_id[s].duration
            if value > longest.get(s, -1):
                longest[s] = value
                frontier.append(s)
    return longest.get(last, 0)
