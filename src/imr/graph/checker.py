"""The independent schedule checker.

It shares no code with the solvers: it re-derives workpiece sequences from the conjunctive
arcs and machine occupancy from the operations themselves (not from the graph's
precomputed stays), then checks durations, allocation, precedence, robot exclusivity,
machine exclusivity and machine capacity. Every solver result passes through it.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from collections.abc import Iterable

from imr.graph.model import SOURCE, TERMINAL, DisjunctiveGraph
from imr.graph.schedules import Schedule, Slot

FOREVER = float("inf")


def _coverage(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[str]:
    known = {n.id for n in graph.nodes}
    counts: dict[str, int] = defaultdict(int)
    for slot in schedule.slots:
        counts[slot.op] += 1
        if slot.op not in known:
            yield f"{slot.op} is scheduled but is not an operation of the plan"
    for n in graph.nodes:
        if counts[n.id] == 0:
            yield f"{n.id} is not scheduled"
        elif counts[n.id] > 1:
            yield f"{n.id} is scheduled {counts[n.id]} times"


def _durations_and_robots(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[str]:
    for n in graph.nodes:
        slot = schedule.by_op.get(n.id)
        if slot is None:
            continue
        if slot.start < 0:
            yield f"{n.id} starts at {slot.start}, before time 0"
        duration = n.duration_on(slot.robot)
        if slot.end - slot.start != duration:
            yield f"{n.id} lasts {slot.end - slot.start} steps but its duration is {duration}"
        if n.robot is not None and slot.robot != n.robot:
            yield f"{n.id} runs on {slot.robot} but is allocated to {n.robot}"
        elif n.robot is None and n.candidates and slot.robot not in n.candidates:
            yield f"{n.id} runs on {slot.robot}, which cannot do it (can: {list(n.candidates)})"
        elif n.robot is None and not n.candidates and slot.robot is not None:
            yield f"{n.id} runs on {slot.robot} but needs no robot"


def _precedence(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[str]:
    slots = schedule.by_op
    for arc in graph.conjunctive:
        if arc.tail == SOURCE or arc.head == TERMINAL:
            continue
        a, b = slots.get(arc.tail), slots.get(arc.head)
        if a is not None and b is not None and a.end > b.start:
            yield (
                f"{arc.head} starts at {b.start} before its predecessor {arc.tail} ends at {a.end}"
            )


def _no_overlap(label: str, slots: list[Slot]) -> Iterable[str]:
    ordered = sorted(slots, key=lambda s: (s.start, s.end))
    for a, b in itertools.pairwise(ordered):
        if b.start < a.end:
            yield f"{label}: {a.op} [{a.start},{a.end}) overlaps {b.op} [{b.start},{b.end})"


def _exclusivity(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[str]:
    per_robot: dict[str, list[Slot]] = defaultdict(list)
    per_machine: dict[str, list[Slot]] = defaultdict(list)
    exclusive = graph.resources.exclusive_machines
    for n in graph.nodes:
        slot = schedule.by_op.get(n.id)
        if slot is None:
            continue
        if slot.robot is not None:
            per_robot[slot.robot].append(slot)
        if n.type != "transport" and n.machine_1 in exclusive:
            per_machine[n.machine_1].append(slot)
    for robot, slots in per_robot.items():
        yield from _no_overlap(f"robot {robot}", slots)
    for machine, slots in per_machine.items():
        yield from _no_overlap(f"machine {machine}", slots)


def _chains(graph: DisjunctiveGraph) -> dict[str, list[str]]:
    """Each workpiece's own operations in order (arcs to other workpieces are not
    followed), all in one pass over C."""
    wp_of = {n.id: n.workpiece for n in graph.nodes}
    nxt: dict[str, str] = {}
    firsts: dict[str, str] = {}
    for a in graph.conjunctive:
        if a.tail == SOURCE and a.head in wp_of:
            firsts.setdefault(wp_of[a.head], a.head)
        elif a.tail in wp_of and wp_of.get(a.head, wp_of[a.tail]) == wp_of[a.tail]:
            nxt[a.tail] = a.head
    out: dict[str, list[str]] = {}
    for workpiece, first in firsts.items():
        chain: list[str] = []
        seen: set[str] = set()
        cur = first
        while cur != TERMINAL and cur not in seen:
            chain.append(cur)
            seen.add(cur)
            cur = nxt.get(cur, TERMINAL)
        out[workpiece] = chain
    return out


def _occupancy(
    graph: DisjunctiveGraph, schedule: Schedule
) -> dict[str, list[tuple[float, float, str]]]:
    """Machine -> (from, until, workpiece) intervals during which the workpiece takes a place."""
    nodes = graph.by_id
    out: dict[str, list[tuple[float, float, str]]] = defaultdict(list)
    chains = _chains(graph)
    for workpiece, machine in graph.resources.initial_location.items():
        since: float = 0
        for oid in chains.get(workpiece, ()):
            node, slot = nodes[oid], schedule.by_op.get(oid)
            if node.type != "transport" or slot is None or node.machine_2 is None:
                continue
            out[machine].append((since, slot.end, workpiece))
            machine, since = node.machine_2, slot.start
        out[machine].append((since, FOREVER, workpiece))
    return out


def _capacity(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[str]:
    for machine, intervals in _occupancy(graph, schedule).items():
        cap = graph.resources.capacity.get(machine)
        if cap is None:
            continue
        # A place freed at time t can be taken at time t: process leaves (-1) before arrivals.
        events = [(s, 1, w) for s, _, w in intervals] + [(e, -1, w) for _, e, w in intervals]
        events.sort(key=lambda ev: (ev[0], ev[1]))
        load, held = 0, set[str]()
        for time, delta, workpiece in events:
            load += delta
            held = held | {workpiece} if delta > 0 else held - {workpiece}
            if load > cap:
                yield (
                    f"machine {machine} holds {load} workpieces at step {int(time)} "
                    f"({', '.join(sorted(held))}) but its capacity is {cap}"
                )
                break


def _zones(graph: DisjunctiveGraph, schedule: Schedule) -> Iterable[str]:
    """At most one robot in an interference zone at a time: an operation is in every zone
    that holds its machine, or either end of its transport, for its whole duration."""
    for zone, machines in graph.resources.zones.items():
        inside = [
            schedule.by_op[n.id]
            for n in graph.nodes
            if n.id in schedule.by_op and (n.machine_1 in machines or n.machine_2 in machines)
        ]
        ordered = sorted(inside, key=lambda s: (s.start, s.end))
        for i, a in enumerate(ordered):
            for b in ordered[i + 1 :]:
                if b.start >= a.end:
                    break
                if a.robot != b.robot:
                    yield (
                        f"zone {zone}: {a.robot} ({a.op} [{a.start},{a.end})) and {b.robot} "
                        f"({b.op} [{b.start},{b.end})) are in it at once"
                    )


def check_schedule(graph: DisjunctiveGraph, schedule: Schedule) -> list[str]:
    """Every violated constraint, as a sentence; empty means the schedule is feasible."""
    problems = list(_coverage(graph, schedule))
    problems += _durations_and_robots(graph, schedule)
    problems += _precedence(graph, schedule)
    problems += _exclusivity(graph, schedule)
    problems += _capacity(graph, schedule)
    problems += _zones(graph, schedule)
    return problems
