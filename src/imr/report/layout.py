"""Where things go in the report's drawings, shared by the inline SVG and the PNG figures.

The cell: positions from the scene where given, an automatic layout otherwise (machines in
a row, each robot above the machines of its workspace). The graphs, in the paper's style:
source S on the left, terminal T on the right, one row per workpiece (the first at the
bottom), each workpiece's operations left to right in their order.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from imr.scene.models import Scene

XY = tuple[float, float]

ROBOT_COLOURS = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#bcbd22",
    "#7f7f7f",
)
WORKPIECE_COLOURS = (
    "#4e79a7",
    "#f28e2b",
    "#59a14f",
    "#e15759",
    "#76b7b2",
    "#edc948",
    "#b07aa1",
    "#ff9da7",
    "#9c755f",
    "#bab0ac",
)
ARC_COLOURS = {
    "conjunctive": "#2e7d32",
    "machine": "#e65100",
    "robot": "#1565c0",
    "capacity": "#6a1b9a",
    "partner": "#00838f",
}
NODE_FILL, NODE_STROKE = "#e8f5e9", "#2e7d32"
ROW_LABELS = 44.0  # room on the left of G and F for the workpieces' names


def colour(palette: Sequence[str], i: int) -> str:
    return palette[i % len(palette)]


@dataclass(frozen=True)
class CellLayout:
    """Positions in scene units (y up), and which of them imr chose itself."""

    machines: dict[str, XY]
    robots: dict[str, XY]
    automatic: tuple[str, ...]  # ids placed by the automatic layout

    def points(self) -> list[XY]:
        return [*self.machines.values(), *self.robots.values()]


def cell_layout(scene: Scene) -> CellLayout:
    machines: dict[str, XY] = {m.id: m.position for m in scene.machines if m.position}
    auto: list[str] = []
    placed = list(machines.values())
    row_y = min((y for _, y in placed), default=0.0) - (1.5 if placed else 0.0)
    x0 = min((x for x, _ in placed), default=0.0)
    for m in scene.machines:
        if m.id not in machines:
            machines[m.id] = (x0 + 2.0 * sum(1 for a in auto if a in scene.machines_by_id), row_y)
            auto.append(m.id)
    robots: dict[str, XY] = {r.id: r.position for r in scene.robots if r.position}
    top = max((y for _, y in machines.values()), default=0.0) + 1.5
    for i, r in enumerate(scene.robots):
        if r.id in robots:
            continue
        reach = [machines[m] for m in r.workspace if m in machines]
        x = sum(p[0] for p in reach) / len(reach) if reach else 2.0 * i
        while any(math.dist((x, top), p) < 0.9 for p in robots.values()):
            x += 1.0
        robots[r.id] = (x, top)
        auto.append(r.id)
    return CellLayout(machines, robots, tuple(auto))


@dataclass(frozen=True)
class Frame:
    """Scene units to pixels (y down), with room around everything."""

    scale: float
    x0: float
    y1: float
    margin: float
    width: float
    height: float

    def px(self, p: XY) -> XY:
        return (
            self.margin + (p[0] - self.x0) * self.scale,
            self.margin + (self.y1 - p[1]) * self.scale,
        )


def frame(points: Sequence[XY], margin: float = 90.0, max_width: float = 1100.0) -> Frame:
    if not points:
        return Frame(1.0, 0.0, 0.0, margin, 2 * margin, 2 * margin)
    gaps = [math.dist(a, b) for i, a in enumerate(points) for b in points[i + 1 :]]
    gaps = [g for g in gaps if g > 1e-9]
    scale = min(260.0, max(60.0, 150.0 / min(gaps))) if gaps else 150.0
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    span_x, span_y = max(xs) - min(xs), max(ys) - min(ys)
    if span_x * scale > max_width:
        scale = max(20.0, max_width / span_x)
    return Frame(
        scale, min(xs), max(ys), margin, span_x * scale + 2 * margin, span_y * scale + 2 * margin
    )


def convex_hull(points: Iterable[XY]) -> list[XY]:
    """Andrew's monotone chain; fewer than three distinct points come back as they are."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def cross(o: XY, a: XY, b: XY) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[XY] = []
    upper: list[XY] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


# -- graphs ----------------------------------------------------------------------------


@dataclass(frozen=True)
class GraphLayout:
    pos: dict[str, XY]  # pixels, S and T included
    rows: tuple[str, ...]  # workpieces, first at the bottom
    width: float
    height: float
    radius: float = 19.0
    dy: float = 78.0

    def row_y(self, i: int) -> float:
        return self.height - 40.0 - i * self.dy


def is_partner(arc: dict[str, Any]) -> bool:
    return str(arc.get("resource") or "").startswith("partner")


#: G and F are drawn up to this many operations: beyond, one row per workpiece and one
#: column per operation stop being legible, and drawing every edge would cost more than
#: the rest of the report (graph.json still holds them).
MAX_DRAWN_OPERATIONS = 150


def too_large_to_draw(doc: dict[str, Any]) -> str | None:
    """Why G and F are not drawn, or None when they are."""
    n = len(doc.get("vertices") or [])
    if n <= MAX_DRAWN_OPERATIONS:
        return None
    return (f"{n} operations are too many to draw legibly (drawn up to "
            f"{MAX_DRAWN_OPERATIONS}); graph.json holds G and F")  # fmt: skip


def drawn_arcs(doc: dict[str, Any], which: str) -> list[dict[str, Any]]:
    """The arcs a drawing of G or F shows: for G, C and every disjunctive edge; for F, C,
    the capacity arcs and every disjunctive edge oriented (the paper's picture; imr's F
    keeps only each resource's next operation, which implies the rest)."""
    if which == "G":
        keys = ("conjunctive", "machine_disjunctive", "robot_disjunctive")
        return [a for k in keys for a in doc.get(k) or []]
    sparse = list(doc.get("schedule_graph") or [])
    full = doc.get("schedule_graph_oriented")
    if full is None:
        return sparse
    kept = [a for a in sparse if a.get("kind") in ("conjunctive", "capacity")]
    return kept + list(full)


def graph_layout(doc: dict[str, Any], dx: float = 92.0, dy: float = 78.0) -> GraphLayout:
    """Columns by position in the workpiece's own order (C without partner arcs)."""
    source, terminal = str(doc.get("source", "S")), str(doc.get("terminal", "T"))
    vertices = [v for v in doc.get("vertices") or [] if isinstance(v, dict)]
    rows = tuple(dict.fromkeys(str(v["workpiece"]) for v in vertices))
    ids = {str(v["id"]) for v in vertices}
    preds: dict[str, list[str]] = {i: [] for i in ids}
    for arc in doc.get("conjunctive") or []:
        tail, head = str(arc["from"]), str(arc["to"])
        if tail in ids and head in ids and not is_partner(arc):
            preds[head].append(tail)
    column = _columns(preds)
    last = max(column.values(), default=0) + 1
    margin, left = 40.0, 40.0 + ROW_LABELS
    height = 2 * margin + max(len(rows) - 1, 0) * dy
    pos: dict[str, XY] = {}
    for v in vertices:
        row = rows.index(str(v["workpiece"]))
        pos[str(v["id"])] = (left + column[str(v["id"])] * dx, height - margin - row * dy)
    pos[source] = (left, height / 2)
    pos[terminal] = (left + last * dx, height / 2)
    return GraphLayout(pos, rows, left + margin + last * dx, height, dy=dy)


def _columns(preds: dict[str, list[str]]) -> dict[str, int]:
    """1 + the longest chain of predecessors, in topological order (any cycle is cut)."""
    column: dict[str, int] = {}
    waiting = {v: len(set(p)) for v, p in preds.items()}
    after: dict[str, set[str]] = {v: set() for v in preds}
    for v, ps in preds.items():
        for p in ps:
            after[p].add(v)
    ready = [v for v, n in waiting.items() if n == 0]
    while ready or len(column) < len(preds):
        if not ready:  # a cycle: take the first vertex left, as if its missing preds were done
            ready = [next(v for v in preds if v not in column)]
        v = ready.pop()
        column[v] = 1 + max((column[p] for p in preds[v] if p in column), default=0)
        for w in after[v]:
            waiting[w] -= 1
            if waiting[w] == 0 and w not in column:
                ready.append(w)
    return column


def bend(a: XY, b: XY, layout: GraphLayout, side: float, least: float = 0.12) -> float:
    """How far an edge a-b bows out: a little always (so that G's two kinds of edge between
    the same operations stay apart), more where the straight line would cross a vertex."""
    crossing = any(
        _near_segment(p, a, b, layout.radius * 1.3) for p in layout.pos.values() if p not in (a, b)
    )
    return side * (0.28 if crossing else least) * math.dist(a, b)


def _near_segment(p: XY, a: XY, b: XY, r: float) -> bool:
    ax, ay = b[0] - a[0], b[1] - a[1]
    length = ax * ax + ay * ay
    if length == 0:
        return False
    t = ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / length
    if not 0.05 < t < 0.95:
        return False
    return math.dist(p, (a[0] + t * ax, a[1] + t * ay)) < r


def curve(a: XY, b: XY, offset: float, radius: float) -> tuple[XY, XY, XY]:
    """A quadratic curve from circle a to circle b bowed by `offset`: start, control, end,
    with the ends on the circles' rims."""
    mx, my = (a[0] + b[0]) / 2, (a[1] + b[1]) / 2
    length = math.dist(a, b) or 1.0
    nx, ny = -(b[1] - a[1]) / length, (b[0] - a[0]) / length
    c = (mx + nx * offset, my + ny * offset)
    return _towards(a, c, radius), c, _towards(b, c, radius)


def _towards(p: XY, q: XY, r: float) -> XY:
    d = math.dist(p, q) or 1.0
    return (p[0] + (q[0] - p[0]) * r / d, p[1] + (q[1] - p[1]) * r / d)
