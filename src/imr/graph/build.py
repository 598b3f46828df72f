"""Building G from a scene and a validated plan, one explicit step at a time:

1. `nodes`: one vertex per operation, with its robot (A) and candidate robots;
2. `conjunctive_arcs`: C from the per-workpiece sequences Q, plus S and T;
3. `machine_edges`: D_M between processing operations on the same exclusive machine;
4. `robot_edges`: D_R between operations allocated to the same robot;
5. `stays`: when each workpiece occupies each machine, for the capacity constraint.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from itertools import pairwise

from imr.graph.model import (
    SOURCE,
    TERMINAL,
    Arc,
    ArcKind,
    Disjunctions,
    DisjunctiveGraph,
    Node,
    Resources,
    Stay,
    touched_zones,
)
from imr.graph.timing import durations
from imr.plan.capability import capable_robots
from imr.plan.models import TaskPlan
from imr.scene.models import Scene


def nodes(scene: Scene, plan: TaskPlan) -> tuple[Node, ...]:
    """The vertices, with durations from the scene when it is timed (`imr.graph.timing`) and
    the plan does not give its own."""
    robot_of = plan.robot_of
    found = []
    for i, op in enumerate(plan.operations):
        candidates = tuple(capable_robots(scene, op))
        duration = op.duration
        own = tuple((r, op.durations[r]) for r in candidates if r in op.durations)
        if scene.timed and "duration" not in op.model_fields_set:
            duration, own = durations(scene, op, candidates)
        found.append(
            Node(
                id=op.id,
                index=i,
                type=op.type.value,
                workpiece=op.workpiece,
                duration=duration,
                machine_1=op.machine_1,
                machine_2=op.machine_2,
                robot=robot_of.get(op.id),
                candidates=candidates,
                durations=own,
            )
        )
    return tuple(found)


def zone_edges(all_nodes: Iterable[Node], zones: Mapping[str, frozenset[str]]) -> Disjunctions:
    """D_Z: between every two operations that reach into the same interference zone."""
    by_zone: dict[str, list[Node]] = defaultdict(list)
    for n in all_nodes:
        for zone in touched_zones(n, zones):
            by_zone[zone].append(n)
    return _pairwise_by(by_zone, ArcKind.ZONE)


def conjunctive_arcs(chains: Iterable[Sequence[str]]) -> tuple[Arc, ...]:
    """S -> first, each consecutive pair, last -> T, for every workpiece's chain."""
    arcs: list[Arc] = []
    for chain in chains:
        if not chain:
            continue
        path = [SOURCE, *chain, TERMINAL]
        arcs += [Arc(a, b, ArcKind.CONJUNCTIVE) for a, b in pairwise(path)]
    return tuple(arcs)


def _pairwise_by(group: Mapping[str, list[Node]], kind: ArcKind) -> Disjunctions:
    """Every two members of a group, kept as the groups (see `Disjunctions`)."""
    return Disjunctions(
        kind,
        tuple(
            (resource, tuple(n.id for n in sorted(members, key=lambda n: n.index)))
            for resource, members in group.items()
        ),
    )


def machine_edges(all_nodes: Iterable[Node], exclusive: frozenset[str]) -> Disjunctions:
    by_machine: dict[str, list[Node]] = defaultdict(list)
    for n in all_nodes:
        if n.processing_machine in exclusive:
            by_machine[n.machine_1].append(n)
    return _pairwise_by(by_machine, ArcKind.MACHINE)


def robot_edges(all_nodes: Iterable[Node]) -> Disjunctions:
    by_robot: dict[str, list[Node]] = defaultdict(list)
    for n in all_nodes:
        if n.robot is not None:
            by_robot[n.robot].append(n)
    return _pairwise_by(by_robot, ArcKind.ROBOT)


def stays(
    chains: Mapping[str, Sequence[str]],
    by_id: Mapping[str, Node],
    initial_location: Mapping[str, str],
) -> tuple[Stay, ...]:
    """Follow each workpiece from where it starts through its transports.

    Workpieces that no operation moves still occupy their machine for the whole schedule.
    """
    out: list[Stay] = []
    for workpiece, where in initial_location.items():
        here, enter = where, None
        for oid in chains.get(workpiece, ()):
            node = by_id[oid]
            if node.is_transport and node.machine_2 is not None:
                out.append(Stay(workpiece, here, enter, oid))
                here, enter = node.machine_2, oid
        out.append(Stay(workpiece, here, enter, None))
    return tuple(out)


def partner_arcs(
    scene: Scene, chains: Mapping[str, Sequence[str]], by_id: Mapping[str, Node]
) -> tuple[Arc, ...]:
    """Arcs across workpieces: assembling a part onto its base, or welding a part to its
    mate (the scene's `assemble_onto`), needs the other part on that machine. The transport
    that brings it there must end before, and the one that takes it away must start after.
    """
    arcs: list[Arc] = []
    for node in by_id.values():
        partner = scene.workpieces_by_id[node.workpiece].assemble_onto
        if partner is None or node.type not in ("assemble", "weld"):
            continue
        here = scene.initial_location.get(partner)
        arrive: str | None = None
        for oid in chains.get(partner, ()):
            other = by_id[oid]
            if other.is_transport and here == node.machine_1:
                arcs.append(Arc(node.id, oid, ArcKind.CONJUNCTIVE, f"partner {partner}"))
                break  # it leaves after the operation; later visits are not this one
            if other.is_transport and other.machine_2 == node.machine_1:
                arrive = oid
            if other.is_transport:
                here = other.machine_2
        if arrive is not None:
            arcs.append(Arc(arrive, node.id, ArcKind.CONJUNCTIVE, f"partner {partner}"))
    return tuple(arcs)


def build_graph(scene: Scene, plan: TaskPlan) -> DisjunctiveGraph:
    """G for a plan that `imr.plan.check_plan` accepted."""
    vertices = nodes(scene, plan)
    chains = {p.workpiece: list(p.operations) for p in plan.precedence}
    by_id = {n.id: n for n in vertices}
    resources = Resources(
        exclusive_machines=frozenset(m.id for m in scene.machines if m.exclusive),
        capacity={m.id: m.capacity for m in scene.machines if m.capacity is not None},
        initial_location=dict(scene.initial_location),
        zones={z.id: frozenset(z.machines) for z in scene.zones},
    )
    return DisjunctiveGraph(
        nodes=vertices,
        conjunctive=conjunctive_arcs(chains.values()) + partner_arcs(scene, chains, by_id),
        machine_edges=machine_edges(vertices, resources.exclusive_machines),
        robot_edges=robot_edges(vertices),
        resources=resources,
        stays=stays(chains, by_id, resources.initial_location),
        name=scene.name,
        zone_edges=zone_edges(vertices, resources.zones),
        time_unit="s" if scene.timed or plan.time_unit == "s" else "step",
    )


def timed_plan(plan: TaskPlan, graph: DisjunctiveGraph) -> TaskPlan:
    """The plan with the durations G gave its operations written in, and their unit, so
    that a saved plan schedules to the same cycle time as the run that wrote it."""
    by_id = {n.id: n for n in graph.nodes}
    operations = [
        op.model_copy(
            update={"duration": by_id[op.id].duration, "durations": dict(by_id[op.id].durations)}
        )
        if op.id in by_id
        else op
        for op in plan.operations
    ]
    return plan.model_copy(update={"operations": operations, "time_unit": graph.time_unit})


def allocate(graph: DisjunctiveGraph, allocation: Mapping[str, str]) -> DisjunctiveGraph:
    """The same graph with robots fixed by `allocation`, and D_R rebuilt to match."""
    vertices = tuple(replace(n, robot=allocation.get(n.id, n.robot)) for n in graph.nodes)
    return replace(graph, nodes=vertices, robot_edges=robot_edges(vertices))


def unallocate(graph: DisjunctiveGraph) -> DisjunctiveGraph:
    """The same graph with every robot left for a flexible solver to choose."""
    vertices = tuple(replace(n, robot=None) for n in graph.nodes)
    return replace(graph, nodes=vertices, robot_edges=())
