"""The paper's First-In-First-Out heuristic (Section IV-A).

Time advances from event to event. At each step the operations whose predecessors have
all finished queue up in the order they became ready, ties broken by their position in O,
and each starts as soon as its robot is free, its exclusive machine is free and (for a
transport) its destination has room. With flexible allocation an operation takes the
first of its candidate robots that is free. Deterministic by construction.
"""

from __future__ import annotations

import time
from collections import defaultdict

from imr.graph.model import DisjunctiveGraph, Node, Stay
from imr.schedules import Schedule, Slot
from imr.solvers.base import SolveResult, SolverOptions, SolveStatus
from imr.solvers.bounds import lower_bound


class _State:
    """Resources over time while the heuristic runs."""

    def __init__(self, graph: DisjunctiveGraph) -> None:
        self.graph = graph
        self.slots: dict[str, Slot] = {}
        self.robot_free: dict[str, int] = defaultdict(int)
        self.machine_free: dict[str, int] = defaultdict(int)
        self.stays: dict[str, list[Stay]] = defaultdict(list)
        for stay in graph.stays:
            if stay.machine in graph.resources.capacity:
                self.stays[stay.machine].append(stay)

    def load(self, machine: str, t: int) -> int:
        """Workpieces holding a place on `machine` at step t."""
        count = 0
        for stay in self.stays[machine]:
            entered = stay.enter is None or stay.enter in self.slots
            left = stay.leave is not None and stay.leave in self.slots
            if entered and not (left and self.slots[stay.leave or ""].end <= t):
                count += 1
        return count

    def robot_for(self, node: Node, t: int) -> str | bool | None:
        """The robot that can start `node` at t; None if it needs none; False if none free."""
        if node.robot is not None:
            return node.robot if self.robot_free[node.robot] <= t else False
        if not node.candidates:
            return None
        return next((r for r in node.candidates if self.robot_free[r] <= t), False)

    def try_start(self, node: Node, t: int) -> bool:
        robot = self.robot_for(node, t)
        if robot is False:
            return False
        machine = node.processing_machine
        exclusive = machine in self.graph.resources.exclusive_machines
        if exclusive and machine is not None and self.machine_free[machine] > t:
            return False
        dest = node.machine_2
        cap = self.graph.resources.capacity.get(dest) if dest is not None else None
        if dest is not None and cap is not None and self.load(dest, t) >= cap:
            return False
        end = t + node.duration
        self.slots[node.id] = Slot(node.id, t, end, robot if isinstance(robot, str) else None)
        if isinstance(robot, str):
            self.robot_free[robot] = end
        if exclusive and machine is not None:
            self.machine_free[machine] = end
        return True


class FifoSolver:
    name = "fifo"

    def solve(self, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult:
        began = time.perf_counter()
        state = _State(graph)
        preds = graph.predecessors
        waiting = {n.id: len(preds[n.id]) for n in graph.nodes}
        successors: dict[str, list[str]] = defaultdict(list)
        for oid, ps in preds.items():
            for p in ps:
                successors[p].append(oid)
        queue: list[tuple[int, int, str]] = [
            (0, n.index, n.id) for n in graph.nodes if waiting[n.id] == 0
        ]
        ending: dict[int, list[str]] = defaultdict(list)
        t = 0
        while len(state.slots) < len(graph.nodes):
            queue.sort()
            for entry in list(queue):
                if state.try_start(graph.by_id[entry[2]], t):
                    queue.remove(entry)
                    ending[state.slots[entry[2]].end].append(entry[2])
            future = [e for e in ending if e > t]
            if not future:
                stuck = ", ".join(e[2] for e in sorted(queue)) or "none"
                return SolveResult(
                    self.name,
                    SolveStatus.UNKNOWN,
                    None,
                    lower_bound(graph),
                    time.perf_counter() - began,
                    f"FIFO is stuck at step {t}: no resource will free up for {stuck}",
                )
            t = min(future)
            for done in ending.pop(t):
                for succ in successors[done]:
                    waiting[succ] -= 1
                    if waiting[succ] == 0:
                        queue.append((t, graph.by_id[succ].index, succ))
        schedule = Schedule.of(state.slots)
        bound = lower_bound(graph)
        status = SolveStatus.OPTIMAL if schedule.makespan == bound else SolveStatus.FEASIBLE
        return SolveResult(self.name, status, schedule, bound, time.perf_counter() - began)
