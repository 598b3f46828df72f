"""The disjunctive graph G = {V, C, D_M, D_R} of Section III-A, as plain data.

Beyond the paper, G also carries the facts the capacity constraint needs (which
machines hold how many workpieces, and the "stays" of workpieces on machines), so that a
graph alone is a complete scheduling problem for every solver and for the checker.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from functools import cached_property
from itertools import combinations
from typing import overload

SOURCE = "S"
TERMINAL = "T"
TRANSPORT = "transport"


class ArcKind(StrEnum):
    """C, D_M and D_R; and, in F only, capacity arcs (see `imr.graph.schedule_graph`)."""

    CONJUNCTIVE = "conjunctive"
    MACHINE = "machine"
    ROBOT = "robot"
    CAPACITY = "capacity"
    ZONE = "zone"


@dataclass(frozen=True)
class Node:
    """A vertex V: one operation with what it needs.

    `robot` is the allocated robot (None when the solver is to choose, or when the problem
    has no robots, as in classic job-shop instances). `candidates` lists the robots that
    could do it, for flexible allocation. `durations` gives a candidate's own duration
    where it differs from `duration` (the flexible job shop: a slower machine takes
    longer); `duration` is then the shortest, so bounds built on it stay valid.
    """

    id: str
    index: int
    type: str
    workpiece: str
    duration: int
    machine_1: str
    machine_2: str | None = None
    robot: str | None = None
    candidates: tuple[str, ...] = ()
    durations: tuple[tuple[str, int], ...] = ()

    def duration_on(self, robot: str | None) -> int:
        """How long this operation takes when `robot` does it."""
        for candidate, duration in self.durations:
            if candidate == robot:
                return duration
        return self.duration

    @property
    def is_transport(self) -> bool:
        return self.type == TRANSPORT

    @property
    def processing_machine(self) -> str | None:
        """The machine this operation processes on (None for transports)."""
        return None if self.is_transport else self.machine_1


@dataclass(frozen=True)
class Arc:
    """A conjunctive arc tail -> head, or a disjunctive edge {tail, head} on `resource`."""

    tail: str
    head: str
    kind: ArcKind
    resource: str | None = None


@dataclass(frozen=True, eq=False)
class Disjunctions(Sequence[Arc]):
    """A set of disjunctive edges kept as its groups: every two members of a group share
    the group's resource. A robot with n operations has n (n - 1) / 2 edges, so a cell of
    thousands of operations would hold millions of them; the groups are linear, and the
    edges are produced only when something iterates over them (a drawing of a small G)."""

    kind: ArcKind
    groups: tuple[tuple[str, tuple[str, ...]], ...] = ()  # (resource, members by index)

    def __iter__(self) -> Iterator[Arc]:
        for resource, members in self.groups:
            for a, b in combinations(members, 2):
                yield Arc(a, b, self.kind, resource)

    def __len__(self) -> int:
        return sum(len(m) * (len(m) - 1) // 2 for _, m in self.groups)

    def __bool__(self) -> bool:
        return any(len(m) > 1 for _, m in self.groups)

    @overload
    def __getitem__(self, index: int) -> Arc: ...
    @overload
    def __getitem__(self, index: slice) -> Sequence[Arc]: ...
    def __getitem__(self, index: int | slice) -> Arc | Sequence[Arc]:
        return tuple(self)[index]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Sequence) and tuple(self) == tuple(other)

    def __hash__(self) -> int:
        return hash((self.kind, self.groups))


@dataclass(frozen=True)
class Stay:
    """Workpiece `workpiece` occupies `machine` from the start of `enter` (None: from time
    0, it starts there) to the end of `leave` (None: until the end, it stays)."""

    workpiece: str
    machine: str
    enter: str | None
    leave: str | None


@dataclass(frozen=True)
class Resources:
    """What constrains operations besides precedence."""

    exclusive_machines: frozenset[str] = frozenset()
    capacity: Mapping[str, int] = field(default_factory=dict)  # finite capacities only
    initial_location: Mapping[str, str] = field(default_factory=dict)
    zones: Mapping[str, frozenset[str]] = field(default_factory=dict)  # zone -> its machines


@dataclass(frozen=True)
class DisjunctiveGraph:
    """G: vertices (operations, plus the implicit source S and terminal T), conjunctive
    arcs C (with S -> first and last -> T per workpiece), machine edges D_M, robot edges
    D_R, and the capacity facts (resources, stays)."""

    nodes: tuple[Node, ...]
    conjunctive: tuple[Arc, ...]
    machine_edges: Sequence[Arc]  # a `Disjunctions` when built from a plan
    robot_edges: Sequence[Arc]
    resources: Resources
    stays: tuple[Stay, ...] = ()
    name: str = ""
    zone_edges: Sequence[Arc] = ()  # D_Z: operations that reach into one zone
    time_unit: str = "step"  # "s" when the scene gives times (imr.graph.timing)

    def zones_of(self, node: Node) -> tuple[str, ...]:
        if not self.resources.zones:
            return ()
        return touched_zones(node, self.resources.zones)

    @cached_property
    def by_id(self) -> dict[str, Node]:
        return {n.id: n for n in self.nodes}

    @cached_property
    def predecessors(self) -> dict[str, tuple[str, ...]]:
        """Operation id -> ids of the operations it directly follows in C (S excluded)."""
        preds: dict[str, list[str]] = {n.id: [] for n in self.nodes}
        for arc in self.conjunctive:
            if arc.tail != SOURCE and arc.head != TERMINAL:
                preds[arc.head].append(arc.tail)
        return {k: tuple(v) for k, v in preds.items()}

    @property
    def flexible(self) -> bool:
        """True when some operation still has no robot but has candidates."""
        return any(n.robot is None and n.candidates for n in self.nodes)

    @property
    def robots(self) -> tuple[str, ...]:
        seen: dict[str, None] = {}
        for n in self.nodes:
            for r in (n.robot, *n.candidates):
                if r is not None:
                    seen.setdefault(r)
        return tuple(seen)

    @cached_property
    def _stays_by_machine(self) -> dict[str, tuple[Stay, ...]]:
        found: dict[str, list[Stay]] = {}
        for s in self.stays:
            found.setdefault(s.machine, []).append(s)
        return {m: tuple(v) for m, v in found.items()}

    def stays_on(self, machine: str) -> tuple[Stay, ...]:
        return self._stays_by_machine.get(machine, ())

    def total_duration(self) -> int:
        """Every operation one after another, each at its longest: a horizon no schedule
        needs to pass."""
        return sum(max([n.duration, *(d for _, d in n.durations)]) for n in self.nodes)


def touched_zones(node: Node, zones: Mapping[str, frozenset[str]]) -> tuple[str, ...]:
    """The interference zones an operation reaches into: those of its machine, and for a
    transport those of both its ends (held for its whole duration)."""
    machines = {node.machine_1, node.machine_2} - {None}
    return tuple(z for z, members in zones.items() if machines & members)
