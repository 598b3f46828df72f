"""Cheap lower bounds on the makespan, shared by the heuristics so they can report a gap."""

from __future__ import annotations

from collections import defaultdict

from imr.graph.model import DisjunctiveGraph


def longest_chain(graph: DisjunctiveGraph) -> int:
    """The longest workpiece sequence: no schedule is shorter."""
    finish: dict[str, int] = {}
    preds = graph.predecessors
    pending = [n.id for n in graph.nodes]
    durations = {n.id: n.duration for n in graph.nodes}
    while pending:
        rest = []
        for oid in pending:
            if all(p in finish for p in preds[oid]):
                finish[oid] = max((finish[p] for p in preds[oid]), default=0) + durations[oid]
            else:
                rest.append(oid)
        if len(rest) == len(pending):  # a cycle: the plan validator should have caught it
            break
        pending = rest
    return max(finish.values(), default=0)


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


def lower_bound(graph: DisjunctiveGraph) -> int:
    return max(longest_chain(graph), resource_load(graph))
