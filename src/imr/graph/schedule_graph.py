"""The schedule graph F: G with every disjunctive edge oriented by a schedule.

F is what the paper calls the solution of the disjunctive graph; it must be acyclic.
Beyond the paper, F also carries **capacity arcs**: on a machine of finite capacity, a
transport that takes a workpiece away points to each transport that brings one in after
it has finished. With them, "start each operation once everything before it in F has
finished" reproduces a feasible schedule, which is how the executor runs programs.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property

import networkx as nx

from imr.errors import InternalError
from imr.graph.build import allocate
from imr.graph.model import SOURCE, TERMINAL, Arc, ArcKind, DisjunctiveGraph
from imr.schedules import Schedule, Slot


@dataclass(frozen=True)
class ScheduleGraph:
    graph: DisjunctiveGraph  # with the schedule's allocation, so D_R matches it
    schedule: Schedule
    arcs: tuple[Arc, ...]  # C, oriented D_M and D_R, capacity arcs; tail before head

    @cached_property
    def digraph(self) -> nx.DiGraph:
        g = nx.DiGraph()
        g.add_nodes_from([SOURCE, *(n.id for n in self.graph.nodes), TERMINAL])
        for arc in self.arcs:
            g.add_edge(arc.tail, arc.head, kind=arc.kind.value)
        return g

    def operation_predecessors(self, op: str) -> list[str]:
        return [p for p in self.digraph.predecessors(op) if p != SOURCE]

    def waits_for(self) -> dict[str, str | None]:
        """For each operation, the F-predecessor whose end let it start (None if none did)."""
        slots = self.schedule.by_op
        out: dict[str, str | None] = {}
        for node in self.graph.nodes:
            start = slots[node.id].start
            tight = [p for p in self.operation_predecessors(node.id) if slots[p].end == start]
            tight.sort(key=lambda p: self.graph.by_id[p].index)
            out[node.id] = tight[0] if tight else None
        return out

    def earliest_starts(self) -> dict[str, int]:
        """Start each operation as soon as all its F-predecessors have finished."""
        slots = self.schedule.by_op
        durations = {n.id: n.duration_on(slots[n.id].robot) for n in self.graph.nodes}
        start: dict[str, int] = {}
        for op in nx.topological_sort(self.digraph):
            if op in durations:
                preds = self.operation_predecessors(op)
                start[op] = max((start[p] + durations[p] for p in preds), default=0)
        return start


def _oriented(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[Arc]:
    slots = schedule.by_op
    for edge in (*graph.machine_edges, *graph.robot_edges, *graph.zone_edges):
        a, b = slots[edge.tail], slots[edge.head]
        first, second = (edge.tail, edge.head) if a.start <= b.start else (edge.head, edge.tail)
        yield Arc(first, second, edge.kind, edge.resource)


def _capacity_arcs(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[Arc]:
    slots = schedule.by_op
    for machine in graph.resources.capacity:
        stays = graph.stays_on(machine)
        leaving = [s.leave for s in stays if s.leave is not None]
        entering = [s.enter for s in stays if s.enter is not None]
        for out in leaving:
            for into in entering:
                if out != into and slots[out].end <= slots[into].start:
                    yield Arc(out, into, ArcKind.CAPACITY, machine)


def orient(graph: DisjunctiveGraph, schedule: Schedule) -> ScheduleGraph:
    """Build F from G and a schedule: each edge points from the earlier operation."""
    allocated = allocate(graph, schedule.allocation)
    arcs = (
        *allocated.conjunctive,
        *_oriented(allocated, schedule),
        *_capacity_arcs(allocated, schedule),
    )
    f = ScheduleGraph(allocated, schedule, arcs)
    if not nx.is_directed_acyclic_graph(f.digraph):
        cycle = " -> ".join(str(u) for u, _ in nx.find_cycle(f.digraph))
        raise InternalError(f"schedule graph F has a cycle: {cycle}")
    return f


def left_shift(graph: DisjunctiveGraph, schedule: Schedule) -> Schedule:
    """The same decisions (F), each operation as early as they allow.

    Exact solvers may leave idle steps that change nothing. No start moves later, so the
    makespan never grows; and no two intervals that were apart come to overlap, so every
    constraint still holds. It computes what `orient(...).earliest_starts()` would, but
    keeps only each operation's neighbour on its robot and machine (the rest of F's arcs
    on a resource follow from those), so it stays fast on thousands of operations.
    """
    allocated = allocate(graph, schedule.allocation)
    slots = schedule.by_op
    after: dict[str, set[str]] = {n.id: set() for n in allocated.nodes}
    for arc in (*allocated.conjunctive, *_capacity_arcs(allocated, schedule)):
        if arc.tail in after and arc.head in after:
            after[arc.head].add(arc.tail)
    for ops in _sequences(allocated):
        ordered = sorted(ops, key=lambda op: (slots[op].start, slots[op].end))
        for first, second in itertools.pairwise(ordered):
            after[second].add(first)
    start: dict[str, int] = {}
    for op in sorted(after, key=lambda op: (slots[op].start, slots[op].end)):
        start[op] = max((start[p] + slots[p].end - slots[p].start for p in after[op]), default=0)
    return Schedule.of(
        [Slot(s.op, start[s.op], start[s.op] + s.end - s.start, s.robot) for s in schedule.slots]
    )


def _sequences(graph: DisjunctiveGraph) -> Iterable[list[str]]:
    """The operations that share a robot, and those that share an exclusive machine."""
    groups: dict[tuple[str, str], list[str]] = {}
    exclusive = graph.resources.exclusive_machines
    for n in graph.nodes:
        if n.robot is not None:
            groups.setdefault(("robot", n.robot), []).append(n.id)
        if n.processing_machine in exclusive:
            groups.setdefault(("machine", n.machine_1), []).append(n.id)
        for zone in graph.zones_of(n):
            groups.setdefault(("zone", zone), []).append(n.id)
    return groups.values()
