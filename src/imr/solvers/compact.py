"""Left-shifting a schedule without changing any decision it made.

Exact solvers may leave idle gaps that change nothing (a robot starts later than it
could). Keeping every ordering the schedule chose (F's oriented edges, plus "this
workpiece entered after that one left" on machines of finite capacity), each operation is
moved to the earliest step those orderings allow. No start moves later, so the makespan
never grows, and every constraint still holds because no overlap is created.
"""

from __future__ import annotations

import itertools
from collections import defaultdict

import networkx as nx

from imr.graph.model import SOURCE, TERMINAL, DisjunctiveGraph
from imr.schedule import Schedule, Slot


def _orderings(graph: DisjunctiveGraph, schedule: Schedule) -> nx.DiGraph:
    slots = schedule.by_op
    order = nx.DiGraph()
    order.add_nodes_from(slots)
    for arc in graph.conjunctive:
        if arc.tail != SOURCE and arc.head != TERMINAL:
            order.add_edge(arc.tail, arc.head)
    groups: dict[tuple[str, str], list[str]] = defaultdict(list)
    exclusive = graph.resources.exclusive_machines
    for n in graph.nodes:
        robot = slots[n.id].robot
        if robot is not None:
            groups["robot", robot].append(n.id)
        if n.processing_machine in exclusive:
            groups["machine", n.machine_1].append(n.id)
    for members in groups.values():
        members.sort(key=lambda o: slots[o].start)
        order.add_edges_from(itertools.pairwise(members))
    for machine in graph.resources.capacity:
        stays = graph.stays_on(machine)
        for leaving in (s.leave for s in stays if s.leave is not None):
            for entering in (s.enter for s in stays if s.enter is not None):
                if entering != leaving and slots[leaving].end <= slots[entering].start:
                    order.add_edge(leaving, entering)
    return order


def left_shift(graph: DisjunctiveGraph, schedule: Schedule) -> Schedule:
    order = _orderings(graph, schedule)
    slots = schedule.by_op
    start: dict[str, int] = {}
    for op in nx.topological_sort(order):
        start[op] = max(
            (start[p] + (slots[p].end - slots[p].start) for p in order.predecessors(op)), default=0
        )
    return Schedule.of(
        [Slot(op, start[op], start[op] + s.end - s.start, s.robot) for op, s in slots.items()]
    )
