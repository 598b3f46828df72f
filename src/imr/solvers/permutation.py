"""Permutation schedules: workpieces scheduled whole, one after another in a given order.

Why: the line search (`imr.solvers.linesearch`) turns workpiece orders into schedules,
and the list scheduler (`imr.solvers.listing`) takes 10-30 ms for that on a line of
1,000 operations, so only a few hundred orders fit in a few seconds. Here each
workpiece in turn gets every one of its operations at the earliest time the workpieces
before it leave free, its operations in chain order: an operation starts once its
predecessors have ended, in a gap of its robot's (and exclusive machine's, and zones')
busy time, and a transport once its destination has room. Each machine of finite
capacity takes its workpieces in the order (a later one never enters before an earlier
one), so the earlier stays there all began before, their load can only fall, and room
at the start of the transport in is room for the whole stay. A workpiece waits on its
station until the next one has room: that is the blocking of the line. Nothing later
in the order can move what is scheduled, so the schedule is feasible by construction,
and the schedule of the first k workpieces depends only on them, which lets a search
that changes the order from place k on start again from a copy of the state after k
(`Decoder.add` on `_State.copy`).

It is the classic decoder of flow-shop searches with blocking (NEH, iterated greedy).
It applies where every predecessor of an operation belongs to the same workpiece
(`Decoder.of` returns None otherwise); with one candidate robot or many, the one that
would end first is taken, ties to the least loaded so far.
"""

from __future__ import annotations

import bisect
from collections import defaultdict
from dataclasses import dataclass

from imr.graph.model import DisjunctiveGraph
from imr.graph.schedules import Schedule, Slot
from imr.solvers.bounds import operation_order


@dataclass
class _Op:
    id: str
    preds: tuple[int, ...]
    options: tuple[tuple[int, int], ...]  # (robot index or -1, duration)
    robots: tuple[str | None, ...]
    held: tuple[int, ...]  # the other unary resources: exclusive machine, zones
    enters: tuple[int, ...]  # capacity machines whose stay this operation begins
    leaves: tuple[int, ...]  # capacity machines whose stay it ends


@dataclass
class _State:
    """Resources after some workpieces: busy intervals (sorted starts and ends) per robot,
    exclusive machine and zone; per capacity machine the last entry, the sorted ends
    of the stays so far and how many are open (entered, not yet left)."""

    starts: list[list[int]]
    ends: list[list[int]]
    last_entry: list[int]
    stay_ends: list[list[int]]
    open: list[int]
    work: list[int]
    slots: list[tuple[int, int, int]] | None = None  # (op, start, option) if recorded
    makespan: int = 0
    flow: int = 0  # the sum of the workpieces' ends: shorter breaks makespan ties

    def copy(self) -> _State:
        return _State(
            [s[:] for s in self.starts],
            [e[:] for e in self.ends],
            self.last_entry[:],
            [e[:] for e in self.stay_ends],
            self.open[:],
            self.work[:],
            None if self.slots is None else self.slots[:],
            self.makespan,
            self.flow,
        )


def _gap(starts: list[int], ends: list[int], t: int, d: int) -> int:
    """The earliest t' >= t at which [t', t' + d) misses every busy interval."""
    i = bisect.bisect_right(ends, t)
    while i < len(starts) and starts[i] < t + d:
        t = max(t, ends[i])
        i += 1
    return t


def _occupy(starts: list[int], ends: list[int], s: int, e: int) -> None:
    i = bisect.bisect_left(starts, s)
    starts.insert(i, s)
    ends.insert(i, e)


class Decoder:
    """Permutation schedules of one graph (see the module)."""

    def __init__(self, graph: DisjunctiveGraph, chains: dict[str, list[int]], ops: list[_Op]):
        self.graph = graph
        self.chains = chains
        self.ops = ops
        self.robot_names: list[str] = []
        self.n_resources = 0
        self.n_machines = 0
        self.capacity: list[int] = []
        self.initial_open: list[int] = []

    @classmethod
    def of(cls, graph: DisjunctiveGraph) -> Decoder | None:
        """The decoder of `graph`, or None where an operation follows one of another
        workpiece (the order alone would not decide what is scheduled first)."""
        by_id = graph.by_id
        preds = graph.predecessors
        order = operation_order(graph)
        if len(order) != len(graph.nodes):
            return None
        index = {oid: i for i, oid in enumerate(order)}
        resources: dict[tuple[str, str], int] = {}

        def resource(kind: str, name: str) -> int:
            return resources.setdefault((kind, name), len(resources))

        capacity = graph.resources.capacity
        places: dict[str, int] = {m: i for i, m in enumerate(capacity)}
        enters: dict[str, list[int]] = defaultdict(list)
        leaves: dict[str, list[int]] = defaultdict(list)
        initial_open = [0] * len(places)
        for stay in graph.stays:
            if stay.machine not in places:
                continue
            if stay.enter is None:
                initial_open[places[stay.machine]] += 1
            else:
                enters[stay.enter].append(places[stay.machine])
            if stay.leave is not None:
                leaves[stay.leave].append(places[stay.machine])
        exclusive = graph.resources.exclusive_machines
        ops: list[_Op] = []
        chains: dict[str, list[int]] = defaultdict(list)
        for oid in order:
            node = by_id[oid]
            if any(by_id[p].workpiece != node.workpiece for p in preds[oid]):
                return None
            if node.robot is not None:
                robots: tuple[str | None, ...] = (node.robot,)
            elif node.candidates:
                robots = node.candidates
            else:
                robots = (None,)
            options = tuple(
                (-1 if r is None else resource("robot", r), node.duration_on(r)) for r in robots
            )
            machine = node.processing_machine
            ops.append(
                _Op(
                    oid,
                    tuple(index[p] for p in preds[oid]),
                    options,
                    robots,
                    (
                        (resource("machine", machine),)
                        if machine is not None and machine in exclusive
                        else ()
                    )
                    + tuple(resource("zone", z) for z in graph.zones_of(node)),
                    tuple(enters[oid]),
                    tuple(leaves[oid]),
                )
            )
            chains[node.workpiece].append(len(ops) - 1)
        decoder = cls(graph, dict(chains), ops)
        decoder.n_resources = len(resources)
        decoder.capacity = [capacity[m] for m in places]
        decoder.initial_open = initial_open
        return decoder

    def empty(self, record: bool = False) -> _State:
        """The state before any workpiece; `record`: keep the slots, for `schedule`."""
        n, m = self.n_resources, len(self.capacity)
        return _State(
            [[] for _ in range(n)],
            [[] for _ in range(n)],
            [0] * m,
            [[] for _ in range(m)],
            self.initial_open[:],
            [0] * n,
            [] if record else None,
        )

    def add(self, state: _State, workpiece: str) -> bool:
        """Schedule `workpiece` after what `state` holds (False: it can never start)."""
        starts, ends, work = state.starts, state.ends, state.work
        capacity, last_entry, stay_ends, open_ = (
            self.capacity,
            state.last_entry,
            state.stay_ends,
            state.open,
        )
        end: dict[int, int] = {}  # predecessors are the workpiece's own (see `of`)
        last = 0
        for i in self.chains.get(workpiece, ()):
            op = self.ops[i]
            t = 0
            for p in op.preds:
                if end[p] > t:
                    t = end[p]
            for place in op.enters:
                if last_entry[place] > t:
                    t = last_entry[place]
                free = capacity[place] - open_[place]
                if free <= 0:
                    return False
                stays = stay_ends[place]
                if len(stays) >= free and stays[-free] > t:
                    t = stays[-free]
            held = op.held
            best_end, best_work, s, k = -1, 0, 0, 0
            for option, (r, d) in enumerate(op.options):
                at = t
                while True:
                    before = at
                    if r >= 0:
                        at = _gap(starts[r], ends[r], at, d)
                    for h in held:
                        at = _gap(starts[h], ends[h], at, d)
                    if at == before:
                        break
                w = work[r] if r >= 0 else 0
                if best_end < 0 or at + d < best_end or (at + d == best_end and w < best_work):
                    best_end, best_work, s, k = at + d, w, at, option
            finish = best_end
            r = op.options[k][0]
            if r >= 0:
                _occupy(starts[r], ends[r], s, finish)
                work[r] += finish - s
            for h in held:
                _occupy(starts[h], ends[h], s, finish)
            for place in op.enters:
                last_entry[place] = s
                open_[place] += 1
            for place in op.leaves:
                open_[place] -= 1
                bisect.insort(stay_ends[place], finish)
            end[i] = finish
            if finish > last:
                last = finish
            if state.slots is not None:
                state.slots.append((i, s, k))
        if last > state.makespan:
            state.makespan = last
        state.flow += last
        return True

    @staticmethod
    def key(state: _State) -> tuple[int, int]:
        """What a search minimizes: the makespan, then the sum of the workpieces' ends
        (both only grow as workpieces are added)."""
        return (state.makespan, state.flow)

    def run(self, order: list[str], record: bool = False) -> _State | None:
        """The state after every workpiece of `order` (None: one can never start)."""
        state = self.empty(record)
        for w in order:
            if not self.add(state, w):
                return None
        return state

    def schedule(self, state: _State) -> Schedule:
        """The schedule of a state made with `record`."""
        assert state.slots is not None, "the state was made without record=True"
        slots = []
        for i, s, k in state.slots:
            op = self.ops[i]
            slots.append(Slot(op.id, s, s + op.options[k][1], op.robots[k]))
        return Schedule.of(slots)
