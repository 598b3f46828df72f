"""G, F and the Gantt chart as inline SVG.

G and F follow the paper's figure: S and T, one row per workpiece, conjunctive arcs solid,
machine (D_M) and robot (D_R) disjunctive edges dotted in two colours, undirected in G and
oriented in F; F's capacity arcs are dashed and partner arcs (assembly, welding onto a
mate) dash-dotted, each in its own colour.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from imr.report.htmlkit import esc
from imr.report.layout import (
    ARC_COLOURS,
    NODE_FILL,
    NODE_STROKE,
    WORKPIECE_COLOURS,
    GraphLayout,
    bend,
    colour,
    curve,
    drawn_arcs,
    graph_layout,
    is_partner,
)
from imr.report.svg_cell import short

DASH = {
    "conjunctive": "",
    "partner": "7 3 2 3",
    "machine": "2 4",
    "robot": "2 4",
    "capacity": "8 4",
}
SIDE = {"conjunctive": 1.0, "partner": 1.0, "machine": 1.0, "robot": -1.0, "capacity": -1.0}
LABELS = {
    "conjunctive": "conjunctive arc (C)",
    "machine": "machine edge (D_M)",
    "robot": "robot edge (D_R)",
    "capacity": "capacity arc",
    "partner": "partner arc (assembly / weld onto a mate)",
}
MAX_EDGES = 4000


def style_of(arc: dict[str, Any]) -> str:
    kind = str(arc.get("kind"))
    return "partner" if kind == "conjunctive" and is_partner(arc) else kind


def _markers(prefix: str) -> str:
    return (
        "<defs>"
        + "".join(
            f'<marker id="{prefix}-{k}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" '
            f'markerHeight="7" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" '
            f'fill="{c}"/></marker>'
            for k, c in ARC_COLOURS.items()
        )
        + "</defs>"
    )


def _edge(arc: dict[str, Any], layout: GraphLayout, directed: bool, prefix: str) -> str:
    a, b = layout.pos.get(str(arc["from"])), layout.pos.get(str(arc["to"]))
    if a is None or b is None:
        return ""
    kind = style_of(arc)
    least = 0.0 if kind == "conjunctive" else 0.12
    offset = bend(a, b, layout, SIDE.get(kind, 1.0), least)
    (x1, y1), (cx, cy), (x2, y2) = curve(a, b, offset, layout.radius)
    dash = f' stroke-dasharray="{DASH[kind]}"' if DASH.get(kind) else ""
    head = f' marker-end="url(#{prefix}-{kind})"' if directed or kind == "conjunctive" else ""
    width = "1.8" if kind in ("conjunctive", "partner") else "1.4"
    tip = f"{arc['from']} → {arc['to']}: {LABELS.get(kind, kind)}"
    tip += f" on {arc['resource']}" if arc.get("resource") and kind != "partner" else ""
    return (
        f'<path class="arc arc-{kind}" d="M{x1:.1f},{y1:.1f} Q{cx:.1f},{cy:.1f} '
        f'{x2:.1f},{y2:.1f}" fill="none" stroke="{ARC_COLOURS.get(kind, "#000")}" '
        f'stroke-width="{width}"{dash}{head}><title>{esc(tip)}</title></path>'
    )


def _node(nid: str, xy: tuple[float, float], sub: str, tip: str, terminal: bool, r: float) -> str:
    x, y = xy
    ring = (
        (f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r - 4:.1f}" fill="none" stroke="{NODE_STROKE}"/>')
        if terminal
        else ""
    )
    label = f'<text x="{x:.1f}" y="{y + 11:.1f}" class="g-sub">{esc(sub)}</text>' if sub else ""
    y_id = y + (0.5 if sub else 4.5)
    return (
        f'<g class="vertex" data-vertex="{esc(nid)}"><title>{esc(tip)}</title>'
        f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r:.1f}" fill="{NODE_FILL}" '
        f'stroke="{NODE_STROKE}" stroke-width="2"/>{ring}'
        f'<text x="{x:.1f}" y="{y_id:.1f}" class="g-id">{esc(nid)}</text>{label}</g>'
    )


def graph_svg(doc: dict[str, Any], which: str, allocation: dict[str, str]) -> tuple[str, str]:
    """G (which="G") or F (which="F") as SVG, and a line saying what was left out."""
    layout = graph_layout(doc)
    prefix = f"arrow{which}"
    arcs = drawn_arcs(doc, which)
    note = ""
    solid = [a for a in arcs if a.get("kind") == "conjunctive"]
    dotted = [a for a in arcs if a.get("kind") != "conjunctive"]
    if len(dotted) > MAX_EDGES:
        note = f"{len(dotted)} disjunctive edges are too many to draw; only C is shown."
        dotted = []
    parts = [
        f'<svg id="graph-{which}" class="graph" xmlns="http://www.w3.org/2000/svg" '
        f'viewBox="0 0 {layout.width:.0f} {layout.height:.0f}" width="{layout.width:.0f}" '
        f'height="{layout.height:.0f}" role="img" aria-label="graph {which}">',
        _markers(prefix),
    ]
    for i, wp in enumerate(layout.rows):
        y = layout.row_y(i)
        parts.append(
            f'<text x="4" y="{y + 4:.1f}" class="g-row" '
            f'fill="{colour(WORKPIECE_COLOURS, i)}">{esc(wp)}</text>'
        )
    parts += [_edge(a, layout, which == "F", prefix) for a in (*dotted, *solid)]
    vertices = {str(v["id"]): v for v in doc.get("vertices") or []}
    for nid, xy in layout.pos.items():
        v = vertices.get(nid)
        if v is None:
            tip = "source" if nid == doc.get("source", "S") else "terminal"
            parts.append(_node(nid, xy, "", tip, True, layout.radius))
            continue
        robot = allocation.get(nid) if which == "F" else v.get("robot")
        where = v["machine_1"] + (f" → {v['machine_2']}" if v.get("machine_2") else "")
        choice = ", ".join(v.get("candidates") or []) or "none"
        tip = f"{nid}: {v['type']} {v['workpiece']} ({where}), robot "
        tip += robot or f"to be chosen by the solver among: {choice}"
        sub = short(robot) if robot else ("?" if len(v.get("candidates") or []) != 1 else
                                          f"({short(v['candidates'][0])})")  # fmt: skip
        parts.append(_node(nid, xy, sub, tip, False, layout.radius))
    parts.append("</svg>")
    return "\n".join(parts), note


def legend(kinds: Iterable[str]) -> str:
    items = []
    for k in kinds:
        dash = f' stroke-dasharray="{DASH[k]}"' if DASH.get(k) else ""
        items.append(
            f'<span class="key"><svg width="34" height="10"><line x1="1" y1="5" x2="33" '
            f'y2="5" stroke="{ARC_COLOURS[k]}" stroke-width="2"{dash}/></svg>'
            f"{esc(LABELS[k])}</span>"
        )
    return '<p class="legend">' + " ".join(items) + "</p>"


GANTT_WIDTH = 1100.0  # px: what a report page shows without scrolling


def nice_ticks(span: int, most: int = 12) -> int:
    """A round tick interval (1, 2, 5, 10, 20, 25, 50, ...) giving at most `most` ticks."""
    for unit in (1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000):
        if span / unit <= most:
            return unit
    return max(1, span // most)


def gantt_svg(rows: list[dict[str, Any]], makespan: int, seconds: bool = False) -> str:
    """The schedule by robot (operations without one on their machine's row), a bar per
    operation coloured by workpiece, and a cursor the step slider moves. In seconds it
    fits the page (about 1,100 px) with round ticks; in unit steps each step is a column."""
    lane = {id(r): str(r.get("robot") or r.get("machine_1")) for r in rows}
    names = sorted(set(lane.values()))
    workpieces = list(dict.fromkeys(str(r.get("workpiece")) for r in rows))
    left, top, h = 92.0, 12.0, 30.0
    if seconds:
        step = (GANTT_WIDTH - left - 20) / max(makespan, 1)
        every = nice_ticks(makespan)
    else:
        step = max(26.0, min(64.0, 900.0 / max(makespan, 1)))
        every = max(1, makespan // 30)
    width, height = left + step * max(makespan, 1) + 20, top + h * len(names) + 30
    parts = [
        f'<svg id="gantt" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width:.0f} '
        f'{height:.0f}" width="{width:.0f}" height="{height:.0f}" role="img" '
        'aria-label="Gantt chart">'
    ]
    for i, name in enumerate(names):
        y = top + i * h
        parts.append(
            f'<text x="{left - 8}" y="{y + h / 2 + 4:.1f}" class="gt-lane">{esc(name)}'
            f'</text><line x1="{left}" x2="{width - 20:.0f}" y1="{y + h:.1f}" '
            f'y2="{y + h:.1f}" stroke="#e0e0e0"/>'
        )
    ticks = [*range(0, makespan + 1, every)]
    if seconds and ticks[-1] != makespan:
        if len(ticks) > 1 and makespan - ticks[-1] < 0.6 * every:
            ticks.pop()  # too close to the end to be read beside it
        ticks.append(makespan)  # the axis ends at the cycle time, labelled
    for t in ticks:
        x = left + t * step
        label = f"{t} s" if seconds and t == makespan else str(t)
        parts.append(
            f'<line x1="{x:.1f}" x2="{x:.1f}" y1="{top}" y2="{top + h * len(names):.1f}" '
            f'stroke="#bdbdbd" stroke-dasharray="2 3"/><text x="{x:.1f}" '
            f'y="{height - 10:.1f}" class="gt-tick" data-t="{t}">{label}</text>'
        )
    for r in rows:
        y = top + names.index(lane[id(r)]) * h + 3
        x = left + int(r["start"]) * step
        w = (int(r["end"]) - int(r["start"])) * step
        c = colour(WORKPIECE_COLOURS, workpieces.index(str(r.get("workpiece"))))
        what = f"{r.get('type')} {r.get('workpiece')}"
        span = "s" if seconds else "steps"
        tip = f"{r['operation']}: {what}, {span} {r['start']} to {r['end']}"
        parts.append(
            f'<g class="bar" data-op="{esc(r["operation"])}"><title>{esc(tip)}</title>'
            f'<rect x="{x:.1f}" y="{y:.1f}" width="{w:.1f}" height="{h - 6}" rx="3" '
            f'fill="{c}" fill-opacity="0.85" stroke="#212121"/>'
            + (
                f'<text x="{x + w / 2:.1f}" y="{y + (h - 6) / 2:.1f}" class="gt-op">'
                f"{esc(r['operation'])}</text>"
                if w >= 7 * len(str(r["operation"])) + 4  # a label only where it fits
                else ""
            )
            + "</g>"
        )
    parts.append(
        f'<line id="gantt-cursor" data-left="{left}" data-step="{step}" x1="{left}" '
        f'x2="{left}" y1="{top - 4}" y2="{top + h * len(names) + 4:.1f}" stroke="#c62828" '
        'stroke-width="2.5"/>'
    )
    parts.append("</svg>")
    return "\n".join(parts)
