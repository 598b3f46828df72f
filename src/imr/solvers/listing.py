"""Event-driven list scheduling: the engine under FIFO and the dispatching rules.

Time advances from event to event. At each step the operations whose predecessors have
all finished wait in a queue ordered by a priority, and each starts as soon as its robot
is free, its exclusive machine is free and (for a transport) its destination has room.
The rules differ only in the priority and in which free candidate robot they take, so
they share this loop and stay deterministic.
"""

from __future__ import annotations

import bisect
import heapq
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from imr.graph.model import DisjunctiveGraph, Node
from imr.graph.schedules import Schedule, Slot
from imr.solvers.base import SolveResult, SolveStatus
from imr.solvers.bounds import lower_bound

# (node, step it became ready) -> sort key; smaller starts first.
Priority = Callable[[Node, int], tuple[float, ...]]


class State:
    """Resources over time while a list scheduler runs."""

    def __init__(self, graph: DisjunctiveGraph, balance: bool = False) -> None:
        self.graph = graph
        self.balance = balance
        self.slots: dict[str, Slot] = {}
        self.robot_free: dict[str, int] = defaultdict(int)
        self.robot_work: dict[str, int] = defaultdict(int)
        self.machine_free: dict[str, int] = defaultdict(int)
        self.zone_free: dict[str, int] = defaultdict(int)  # interference zones
        # Places on machines of finite capacity: stays entered so far, and the steps at
        # which the scheduled ones end (sorted).
        self.entered: dict[str, int] = defaultdict(int)
        self.leaving: dict[str, list[int]] = defaultdict(list)
        self.enters: dict[str, list[str]] = defaultdict(list)
        self.leaves: dict[str, list[str]] = defaultdict(list)
        for stay in graph.stays:
            if stay.machine not in graph.resources.capacity:
                continue
            if stay.enter is None:
                self.entered[stay.machine] += 1
            else:
                self.enters[stay.enter].append(stay.machine)
            if stay.leave is not None:
                self.leaves[stay.leave].append(stay.machine)

    def load(self, machine: str, t: int) -> int:
        """Workpieces holding a place on `machine` at step t."""
        return self.entered[machine] - bisect.bisect_right(self.leaving[machine], t)

    def robot_for(self, node: Node, t: int) -> str | bool | None:
        """The robot that can start `node` at t; None if it needs none; False if none free.

        Among free candidates the first is taken, or with `balance` the one that would
        finish first, ties going to the one with the least work so far."""
        if node.robot is not None:
            return node.robot if self.robot_free[node.robot] <= t else False
        if not node.candidates:
            return None
        free = [r for r in node.candidates if self.robot_free[r] <= t]
        if not free:
            return False
        if not self.balance:
            return free[0]
        return min(free, key=lambda r: (node.duration_on(r), self.robot_work[r]))

    def try_start(self, node: Node, t: int) -> bool:
        robot = self.robot_for(node, t)
        if robot is False:
            return False
        machine = node.processing_machine
        exclusive = machine in self.graph.resources.exclusive_machines
        if exclusive and machine is not None and self.machine_free[machine] > t:
            return False
        zones = self.graph.zones_of(node)
        if any(self.zone_free[z] > t for z in zones):
            return False
        dest = node.machine_2
        cap = self.graph.resources.capacity.get(dest) if dest is not None else None
        if dest is not None and cap is not None and self.load(dest, t) >= cap:
            return False
        who = robot if isinstance(robot, str) else None
        end = t + node.duration_on(who)
        self.slots[node.id] = Slot(node.id, t, end, who)
        if who is not None:
            self.robot_free[who] = end
            self.robot_work[who] += end - t
        if exclusive and machine is not None:
            self.machine_free[machine] = end
        for zone in zones:
            self.zone_free[zone] = end
        for place in self.enters[node.id]:
            self.entered[place] += 1
        for place in self.leaves[node.id]:
            bisect.insort(self.leaving[place], end)
        return True


@dataclass(frozen=True)
class Outcome:
    """A list schedule, or where it got stuck."""

    schedule: Schedule | None
    message: str = ""


def list_schedule(graph: DisjunctiveGraph, priority: Priority, balance: bool = False) -> Outcome:
    """Schedule every operation of `graph` greedily, in `priority` order at each event.

    Whether an operation can start at t depends only on what it needs (its robot or
    candidates, its machine, zones and destination), and starting operations only makes
    resources busier within one event. So the ready operations are kept in groups of the
    same needs, each in priority order: at each event the groups are tried head first, in
    the order of their heads, and a group whose head cannot start is passed over whole.
    That starts exactly what trying every ready operation in priority order would, at a
    cost that grows with the number of groups, not with the thousand parts waiting."""
    state = State(graph, balance)
    preds = graph.predecessors
    waiting = {n.id: len(preds[n.id]) for n in graph.nodes}
    successors: dict[str, list[str]] = defaultdict(list)
    for oid, ps in preds.items():
        for p in ps:
            successors[p].append(oid)
    by_id = graph.by_id
    needs = {n.id: _needs(graph, n) for n in graph.nodes}
    groups: dict[tuple[object, ...], list[tuple[Any, str]]] = defaultdict(list)

    def ready(node: Node, t: int) -> None:
        heapq.heappush(groups[needs[node.id]], (priority(node, t), node.id))

    for n in graph.nodes:
        if waiting[n.id] == 0:
            ready(n, 0)
    ending: dict[int, list[str]] = defaultdict(list)
    t = 0
    while len(state.slots) < len(graph.nodes):
        heads = [(g[0], k) for k, g in groups.items() if g]
        heapq.heapify(heads)
        while heads:
            entry, key = heapq.heappop(heads)
            if not state.try_start(by_id[entry[1]], t):
                continue  # nothing with these needs starts now
            group = groups[key]
            heapq.heappop(group)
            ending[state.slots[entry[1]].end].append(entry[1])
            if group:
                heapq.heappush(heads, (group[0], key))
        future = [e for e in ending if e > t]
        if not future:
            queued = sorted(e for g in groups.values() for e in g)
            stuck = ", ".join(e[1] for e in queued) or "none"
            return Outcome(None, f"stuck at step {t}: no resource will free up for {stuck}")
        t = min(future)
        for done in ending.pop(t):
            for succ in successors[done]:
                waiting[succ] -= 1
                if waiting[succ] == 0:
                    ready(by_id[succ], t)
    return Outcome(Schedule.of(state.slots))


def _needs(graph: DisjunctiveGraph, node: Node) -> tuple[object, ...]:
    """What decides whether `node` can start at a given moment (see `list_schedule`)."""
    return (node.robot, node.candidates, node.processing_machine, graph.zones_of(node),
            node.machine_2)  # fmt: skip


def as_result(
    name: str, graph: DisjunctiveGraph, outcome: Outcome, began: float, bound: int | None = None
) -> SolveResult:
    """A list schedule as a solver result, with the cheap bound for its gap (`bound`, if
    the caller has it already)."""
    bound = lower_bound(graph) if bound is None else bound
    elapsed = time.perf_counter() - began
    if outcome.schedule is None:
        message = f"{name.upper()} is {outcome.message}"
        return SolveResult(name, SolveStatus.UNKNOWN, None, bound, elapsed, message)
    optimal = outcome.schedule.makespan == bound
    status = SolveStatus.OPTIMAL if optimal else SolveStatus.FEASIBLE
    return SolveResult(name, status, outcome.schedule, bound, elapsed)
