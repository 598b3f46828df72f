"""The schedule graph F: G with every disjunctive edge oriented by a schedule.

F is what the paper calls the solution of the disjunctive graph; it must be acyclic.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import networkx as nx

from imr.errors import InternalError
from imr.graph.build import allocate
from imr.graph.model import SOURCE, TERMINAL, Arc, DisjunctiveGraph
from imr.schedule import Schedule


@dataclass(frozen=True)
class ScheduleGraph:
    graph: DisjunctiveGraph  # with the schedule's allocation, so D_R matches it
    schedule: Schedule
    arcs: tuple[Arc, ...]  # C plus every oriented D_M and D_R edge, tail before head

    @cached_property
    def digraph(self) -> nx.DiGraph:
        g = nx.DiGraph()
        g.add_nodes_from([SOURCE, *(n.id for n in self.graph.nodes), TERMINAL])
        for arc in self.arcs:
            g.add_edge(arc.tail, arc.head, kind=arc.kind.value)
        return g

    def waits_for(self) -> dict[str, str | None]:
        """For each operation, the operation whose end let it start, if one did.

        First a direct predecessor in F ending exactly at its start; else, for a transport,
        a transport that freed a place on its destination at that moment.
        """
        slots = self.schedule.by_op
        out: dict[str, str | None] = {}
        for node in self.graph.nodes:
            start = slots[node.id].start
            preds = [
                p
                for p in self.digraph.predecessors(node.id)
                if p in slots and slots[p].end == start
            ]
            if not preds and node.machine_2 in self.graph.resources.capacity:
                preds = [
                    s.leave
                    for s in self.graph.stays_on(node.machine_2 or "")
                    if s.leave is not None and slots[s.leave].end == start
                ]
            preds.sort(key=lambda p: self.graph.by_id[p].index)
            out[node.id] = preds[0] if preds else None
        return out


def orient(graph: DisjunctiveGraph, schedule: Schedule) -> ScheduleGraph:
    """Build F from G and a checked schedule: each edge points from the earlier operation."""
    allocated = allocate(graph, schedule.allocation)
    slots = schedule.by_op
    arcs = list(allocated.conjunctive)
    for edge in (*allocated.machine_edges, *allocated.robot_edges):
        a, b = slots[edge.tail], slots[edge.head]
        first, second = (edge.tail, edge.head) if a.start <= b.start else (edge.head, edge.tail)
        arcs.append(Arc(first, second, edge.kind, edge.resource))
    f = ScheduleGraph(allocated, schedule, tuple(arcs))
    if not nx.is_directed_acyclic_graph(f.digraph):
        cycle = " -> ".join(str(u) for u, _ in nx.find_cycle(f.digraph))
        raise InternalError(f"schedule graph F has a cycle: {cycle}")
    return f
