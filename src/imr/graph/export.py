"""G and F as JSON and as Graphviz DOT (paper style: one row per workpiece, conjunctive arcs
solid, machine and robot disjunctive edges dotted in two colours, oriented in F)."""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import asdict
from typing import Any

from imr.graph.model import SOURCE, TERMINAL, Arc, ArcKind, Disjunctions, DisjunctiveGraph, Node
from imr.graph.schedule_graph import ScheduleGraph

_STYLE = {
    ArcKind.CONJUNCTIVE: 'color="#2e7d32", style=solid',
    ArcKind.MACHINE: 'color="#e65100", style=dotted',
    ArcKind.ROBOT: 'color="#1565c0", style=dotted',
    ArcKind.CAPACITY: 'color="#6a1b9a", style=dashed',
    ArcKind.ZONE: 'color="#c62828", style=dotted',
}


def _vertex(node: Node) -> dict[str, Any]:
    data = asdict(node) | {"candidates": list(node.candidates)}
    del data["durations"]
    if node.durations:  # per-robot durations, where they differ
        data["durations"] = dict(node.durations)
    return data


def _arc_json(arc: Arc) -> dict[str, Any]:
    return {"from": arc.tail, "to": arc.head, "kind": arc.kind.value, "resource": arc.resource}


#: Disjunctive edges listed one by one in graph.json and graph.dot up to this many; a
#: larger G (a robot with n operations has n (n - 1) / 2 of them) is written as its
#: groups only, which say the same: every two operations of a group share its resource.
MAX_LISTED_EDGES = 20_000


def _groups(edges: Sequence[Arc], graph: DisjunctiveGraph) -> dict[str, list[str]]:
    if isinstance(edges, Disjunctions):
        return {resource: list(members) for resource, members in edges.groups}
    found: dict[str, dict[str, None]] = defaultdict(dict)
    for arc in edges:
        found[str(arc.resource)].update({arc.tail: None, arc.head: None})
    return {r: sorted(m, key=lambda op: graph.by_id[op].index) for r, m in found.items()}


def _listed(graph: DisjunctiveGraph) -> bool:
    edges = (graph.machine_edges, graph.robot_edges, graph.zone_edges)
    return sum(len(e) for e in edges) <= MAX_LISTED_EDGES


def graph_to_json(graph: DisjunctiveGraph, f: ScheduleGraph | None = None) -> dict[str, Any]:
    """G (and F when given) as one JSON document. The disjunctive edges are listed one
    by one while there are at most `MAX_LISTED_EDGES` of them, and always as groups."""
    listed = _listed(graph)
    doc: dict[str, Any] = {
        "name": graph.name,
        "source": SOURCE,
        "terminal": TERMINAL,
        "vertices": [_vertex(n) for n in graph.nodes],
        "conjunctive": [_arc_json(a) for a in graph.conjunctive],
        "machine_groups": _groups(graph.machine_edges, graph),
        "robot_groups": _groups(graph.robot_edges, graph),
        "capacity": dict(graph.resources.capacity),
        "exclusive_machines": sorted(graph.resources.exclusive_machines),
    }
    if listed:
        doc["machine_disjunctive"] = [_arc_json(a) for a in graph.machine_edges]
        doc["robot_disjunctive"] = [_arc_json(a) for a in graph.robot_edges]
    else:
        doc["disjunctive_edges_not_listed"] = sum(
            len(e) for e in (graph.machine_edges, graph.robot_edges, graph.zone_edges)
        )
    if graph.zone_edges or graph.resources.zones:  # only where the scene has zones
        doc["zone_groups"] = _groups(graph.zone_edges, graph)
        if listed:
            doc["zone_disjunctive"] = [_arc_json(a) for a in graph.zone_edges]
        doc["zones"] = {z: sorted(m) for z, m in graph.resources.zones.items()}
    if graph.time_unit != "step":
        doc["time_unit"] = graph.time_unit
    if f is not None:
        doc["schedule_graph"] = [_arc_json(a) for a in f.arcs]
        if listed and _listed(f.graph):  # every edge oriented, for drawings of F
            doc["schedule_graph_oriented"] = [_arc_json(a) for a in f.oriented_edges()]
        doc["schedule"] = f.schedule.to_json()
    return doc


def _rows(graph: DisjunctiveGraph) -> dict[str, list[str]]:
    rows: dict[str, list[str]] = defaultdict(list)
    for n in graph.nodes:
        rows[n.workpiece].append(n.id)
    return rows


def _dot_lines(graph: DisjunctiveGraph, arcs: Iterable[Arc], directed: bool) -> list[str]:
    lines = [
        "digraph G {",
        '  rankdir=LR; node [shape=circle, fontname="Helvetica"];',
        f'  "{SOURCE}" [shape=doublecircle]; "{TERMINAL}" [shape=doublecircle];',
    ]
    for wp, ops in _rows(graph).items():
        members = "; ".join(json.dumps(o) for o in ops)
        lines.append(
            f"  subgraph {json.dumps('cluster_' + wp)} {{ label={json.dumps(wp)}; {members}; }}"
        )
    for arc in arcs:
        style = _STYLE[arc.kind]
        dirs = "" if directed or arc.kind is ArcKind.CONJUNCTIVE else ", dir=none, constraint=false"
        label = f", tooltip={json.dumps(arc.resource)}" if arc.resource else ""
        lines.append(f"  {json.dumps(arc.tail)} -> {json.dumps(arc.head)} [{style}{dirs}{label}];")
    lines.append("}")
    return lines


def graph_to_dot(graph: DisjunctiveGraph) -> str:
    """G: disjunctive edges undirected (C alone when there are too many to list)."""
    arcs: tuple[Arc, ...] = tuple(graph.conjunctive)
    if _listed(graph):
        arcs += (*graph.machine_edges, *graph.robot_edges, *graph.zone_edges)
    return "\n".join(_dot_lines(graph, arcs, directed=False)) + "\n"


def schedule_graph_to_dot(f: ScheduleGraph) -> str:
    """F: every edge oriented."""
    return "\n".join(_dot_lines(f.graph, f.arcs, directed=True)) + "\n"


def schedule_rows(f: ScheduleGraph) -> list[dict[str, Any]]:
    """Every operation with its start, end, robot and machines, in start order."""
    rows = []
    for slot in f.schedule.slots:
        n = f.graph.by_id[slot.op]
        rows.append({"operation": n.id, "type": n.type, "workpiece": n.workpiece,
                     "machine_1": n.machine_1, "machine_2": n.machine_2, "robot": slot.robot,
                     "start": slot.start, "end": slot.end})  # fmt: skip
    return rows
