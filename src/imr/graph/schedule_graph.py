"""The schedule graph F: G with every disjunctive edge oriented by a schedule.

F is what the paper calls the solution of the disjunctive graph; it must be acyclic.
It is kept sparse, so that it stays linear in the number of operations: on each robot,
exclusive machine and zone only the arc from each operation to the next one (the others
follow by transitivity), and on a machine of finite capacity k, **capacity arcs** that
chain the stays of its k places: the transport that takes a workpiece away from a place
points to the transport that brings the next one into that place. With them, "start
each operation once everything before it in F has finished" reproduces a feasible
schedule, which is how the executor runs programs. `ScheduleGraph.oriented_edges` gives
every edge of G oriented, for drawings of small graphs.
"""

from __future__ import annotations

import heapq
import itertools
from collections import deque
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

from imr.errors import InternalError
from imr.graph.build import allocate
from imr.graph.model import SOURCE, TERMINAL, Arc, ArcKind, DisjunctiveGraph
from imr.graph.schedules import Schedule, Slot

if TYPE_CHECKING:
    import networkx as nx


@dataclass(frozen=True)
class ScheduleGraph:
    graph: DisjunctiveGraph  # with the schedule's allocation, so D_R matches it
    schedule: Schedule
    arcs: tuple[Arc, ...]  # C, each resource's sequence, capacity arcs; tail before head

    @cached_property
    def digraph(self) -> nx.DiGraph:
        import networkx as nx

        g = nx.DiGraph()
        g.add_nodes_from([SOURCE, *(n.id for n in self.graph.nodes), TERMINAL])
        for arc in self.arcs:
            g.add_edge(arc.tail, arc.head, kind=arc.kind.value)
        return g

    @cached_property
    def _before(self) -> dict[str, list[str]]:
        """Operation id -> its F-predecessors (S and T left out), in arc order."""
        before: dict[str, list[str]] = {n.id: [] for n in self.graph.nodes}
        for arc in self.arcs:
            if arc.head in before and arc.tail in before and arc.tail not in before[arc.head]:
                before[arc.head].append(arc.tail)
        return before

    def operation_predecessors(self, op: str) -> list[str]:
        return list(self._before[op])

    def waits_for(self) -> dict[str, str | None]:
        """For each operation, the F-predecessor whose end let it start (None if none did)."""
        slots = self.schedule.by_op
        out: dict[str, str | None] = {}
        for node in self.graph.nodes:
            start = slots[node.id].start
            tight = [p for p in self._before[node.id] if slots[p].end == start]
            tight.sort(key=lambda p: self.graph.by_id[p].index)
            out[node.id] = tight[0] if tight else None
        return out

    def earliest_starts(self) -> dict[str, int]:
        """Start each operation as soon as all its F-predecessors have finished."""
        return _earliest(self.graph, self.schedule, self._before)

    def oriented_edges(self) -> Iterator[Arc]:
        """Every disjunctive edge of G, pointing from the operation that goes first: the
        full orientation the paper draws (quadratic; for drawings of small graphs)."""
        slots = self.schedule.by_op
        g = self.graph
        for edge in (*g.machine_edges, *g.robot_edges, *g.zone_edges):
            a, b = slots[edge.tail], slots[edge.head]
            first, second = (edge.tail, edge.head) if a.start <= b.start else (edge.head, edge.tail)
            yield Arc(first, second, edge.kind, edge.resource)


def _earliest(
    graph: DisjunctiveGraph, schedule: Schedule, before: dict[str, list[str]]
) -> dict[str, int]:
    slots = schedule.by_op
    durations = {n.id: n.duration_on(slots[n.id].robot) for n in graph.nodes}
    start: dict[str, int] = {}
    for op in _topological(before):
        start[op] = max((start[p] + durations[p] for p in before[op]), default=0)
    return start


def _topological(before: dict[str, list[str]]) -> list[str]:
    """Kahn's order of the operations; a cycle is an internal fault, named."""
    after: dict[str, list[str]] = {op: [] for op in before}
    waiting = {op: len(preds) for op, preds in before.items()}
    for op, preds in before.items():
        for p in preds:
            after[p].append(op)
    ready = deque(op for op, n in waiting.items() if n == 0)
    order: list[str] = []
    while ready:
        op = ready.popleft()
        order.append(op)
        for nxt in after[op]:
            waiting[nxt] -= 1
            if waiting[nxt] == 0:
                ready.append(nxt)
    if len(order) < len(before):
        stuck = sorted(op for op, n in waiting.items() if n > 0)
        raise InternalError(f"schedule graph F has a cycle through {', '.join(stuck[:6])}")
    return order


def _sequence_arcs(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[Arc]:
    """On each robot, exclusive machine and zone: each operation -> the next one."""
    slots = schedule.by_op
    index = {n.id: n.index for n in graph.nodes}
    for (kind, resource), ops in _groups(graph).items():
        ordered = sorted(ops, key=lambda op: (slots[op].start, slots[op].end, index[op]))
        for first, second in itertools.pairwise(ordered):
            yield Arc(first, second, kind, resource)


def _capacity_arcs(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[Arc]:
    """Each machine of capacity k as k places used one stay after another: a stay takes
    the free place whose last stay ended latest (so the arc is the one that let it in).
    Sorting and a heap keep it n log n in the stays."""
    slots = schedule.by_op
    for machine, cap in graph.resources.capacity.items():
        stays = sorted(
            graph.stays_on(machine),
            key=lambda s: (-1, 0) if s.enter is None else (slots[s.enter].start, 1),
        )
        free: list[tuple[float, str | None]] = [(-1.0, None)] * cap  # ascending end times
        busy: list[tuple[float, int, str | None]] = []  # heap of (end, tiebreak, leave)
        for k, stay in enumerate(stays):
            begins = -1.0 if stay.enter is None else slots[stay.enter].start
            while busy and busy[0][0] <= begins:
                end, _, leave = heapq.heappop(busy)
                free.append((end, leave))
            # No free place: the schedule overfills the machine (a hand-made one; the
            # checker refuses it). F gets no arc, so the executor meets the overflow.
            _, last = free.pop() if free else (0.0, None)
            if last is not None and stay.enter is not None:
                yield Arc(last, stay.enter, ArcKind.CAPACITY, machine)
            ends = float("inf") if stay.leave is None else slots[stay.leave].end
            heapq.heappush(busy, (ends, k, stay.leave))


def _decisions(allocated: DisjunctiveGraph, schedule: Schedule) -> tuple[Arc, ...]:
    return (
        *allocated.conjunctive,
        *_sequence_arcs(allocated, schedule),
        *_capacity_arcs(allocated, schedule),
    )


def orient(graph: DisjunctiveGraph, schedule: Schedule) -> ScheduleGraph:
    """Build F from G and a schedule: each resource's operations in the schedule's order.
    F's schedule is the schedule's left shift (`left_shift`): the same decisions, each
    operation as early as they allow; for the solvers' schedules that is the schedule."""
    allocated = allocate(graph, schedule.allocation)
    arcs = _decisions(allocated, schedule)
    f = ScheduleGraph(allocated, schedule, arcs)
    start = f.earliest_starts()
    if any(start[s.op] != s.start for s in schedule.slots):
        f = ScheduleGraph(allocated, _shifted(schedule, start), arcs)
    return f


def left_shift(graph: DisjunctiveGraph, schedule: Schedule) -> Schedule:
    """The same decisions (F), each operation as early as they allow.

    Exact solvers may leave idle steps that change nothing. No start moves later, so the
    makespan never grows; and the decisions of F still hold (each resource's order, each
    place's stays one after another), so every constraint still holds.
    """
    allocated = allocate(graph, schedule.allocation)
    f = ScheduleGraph(allocated, schedule, _decisions(allocated, schedule))
    return _shifted(schedule, f.earliest_starts())


def _shifted(schedule: Schedule, start: dict[str, int]) -> Schedule:
    return Schedule.of(
        [Slot(s.op, start[s.op], start[s.op] + s.end - s.start, s.robot) for s in schedule.slots]
    )


def _groups(graph: DisjunctiveGraph) -> dict[tuple[ArcKind, str], list[str]]:
    """The operations that share a robot, an exclusive machine, or a zone."""
    groups: dict[tuple[ArcKind, str], list[str]] = {}
    exclusive = graph.resources.exclusive_machines
    for n in graph.nodes:
        if n.robot is not None:
            groups.setdefault((ArcKind.ROBOT, n.robot), []).append(n.id)
        if n.processing_machine in exclusive:
            groups.setdefault((ArcKind.MACHINE, n.machine_1), []).append(n.id)
        for zone in graph.zones_of(n):
            groups.setdefault((ArcKind.ZONE, zone), []).append(n.id)
    return groups
