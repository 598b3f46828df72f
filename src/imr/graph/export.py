"""G and F as JSON and as Graphviz DOT (paper style: one row per workpiece, conjunctive arcs
solid, machine and robot disjunctive edges dotted in two colours, oriented in F)."""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import asdict
from typing import Any

from imr.graph.model import SOURCE, TERMINAL, Arc, ArcKind, DisjunctiveGraph, Node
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


def graph_to_json(graph: DisjunctiveGraph, f: ScheduleGraph | None = None) -> dict[str, Any]:
    """G (and F when given) as one JSON document."""
    doc: dict[str, Any] = {
        "name": graph.name,
        "source": SOURCE,
        "terminal": TERMINAL,
        "vertices": [_vertex(n) for n in graph.nodes],
        "conjunctive": [_arc_json(a) for a in graph.conjunctive],
        "machine_disjunctive": [_arc_json(a) for a in graph.machine_edges],
        "robot_disjunctive": [_arc_json(a) for a in graph.robot_edges],
        "capacity": dict(graph.resources.capacity),
        "exclusive_machines": sorted(graph.resources.exclusive_machines),
    }
    if graph.zone_edges or graph.resources.zones:  # only where the scene has zones
        doc["zone_disjunctive"] = [_arc_json(a) for a in graph.zone_edges]
        doc["zones"] = {z: sorted(m) for z, m in graph.resources.zones.items()}
    if graph.time_unit != "step":
        doc["time_unit"] = graph.time_unit
    if f is not None:
        doc["schedule_graph"] = [_arc_json(a) for a in f.arcs]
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
    """G: disjunctive edges undirected."""
    arcs = (*graph.conjunctive, *graph.machine_edges, *graph.robot_edges, *graph.zone_edges)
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
