"""The report's drawings as PNG files for papers and slides: gantt.png, cell.png,
graph_G.png and graph_F.png (written by `imr report DIR` and `imr run --png`; the HTML
report has them all as SVG). Same layouts as the inline SVG;
matplotlib's object API only (no pyplot state), so figures can be drawn from any thread."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyBboxPatch, Polygon

from imr.files import write_with
from imr.report.gantt import write_gantt
from imr.report.layout import (
    ARC_COLOURS,
    NODE_FILL,
    NODE_STROKE,
    XY,
    bend,
    convex_hull,
    curve,
    drawn_arcs,
    graph_layout,
    too_large_to_draw,
)
from imr.report.load import RunFiles
from imr.report.svg_cell import HIDDEN, CellDrawing, short
from imr.report.svg_graphs import SIDE, style_of

matplotlib.rcParams["text.parse_math"] = False  # names are text: "$" is a dollar sign

DPI = 150
LINESTYLE = {"conjunctive": "-", "partner": "-.", "machine": ":", "robot": ":", "capacity": "--"}


def _figure(width_px: float, height_px: float) -> tuple[Figure, Any]:
    fig = Figure(figsize=(max(width_px, 200) / 100, max(height_px, 120) / 100))
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, width_px)
    ax.set_ylim(height_px, 0)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig, ax


def cell_png(drawing: CellDrawing, path: Path) -> Path:
    f = drawing.frame
    fig, ax = _figure(f.width, f.height)
    scene = drawing.scene
    for r in scene.robots:
        c, robot = drawing.robot_colour(r.id), drawing.robot_px(r.id)
        reach = [drawing.machine_px(m) for m in r.workspace if m in drawing.layout.machines]
        hull = convex_hull([robot, *reach])
        if len(hull) >= 3:
            ax.add_patch(Polygon(hull, closed=True, facecolor=c, alpha=0.10, edgecolor=c))
        for x, y in reach:
            ax.plot([robot[0], x], [robot[1], y], color=c, linestyle="--", linewidth=1.2)
    for m in scene.machines:
        (x, y), (w, h) = drawing.machine_px(m.id), drawing.box[m.id]
        ax.add_patch(
            FancyBboxPatch(
                (x - w / 2, y - h / 2),
                w,
                h,
                boxstyle="round,pad=0,rounding_size=7",
                facecolor="#f5f5f5",
                edgecolor="#616161",
            )
        )
        ax.text(x, y - h / 2 + 12, m.id, ha="center", va="center", fontsize=7, weight="bold")
        ax.text(
            x,
            y + h / 2 + 10,
            m.kind.value + drawing.crowded(m.id),
            ha="center",
            va="center",
            fontsize=6,
            color="#616161",
        )
    for r in scene.robots:
        x, y = drawing.robot_px(r.id)
        ax.add_patch(Circle((x, y), 17, facecolor=drawing.robot_colour(r.id), edgecolor="#212121"))
        ax.text(x, y, short(r.id), ha="center", va="center", fontsize=7, color="white")
        ax.text(x, y - 25, r.id, ha="center", va="center", fontsize=7)
    if drawing.states:
        start = drawing.states[0]
        for wid, (x, y) in drawing.markers(start).items():
            if (x, y) == HIDDEN:  # beyond what the machine's box draws
                continue
            ax.add_patch(
                Circle(
                    (x, y),
                    8,
                    facecolor=drawing.fill(start, wid),
                    edgecolor=drawing.wp_colour(wid),
                    linewidth=2,
                )
            )
            ax.text(x, y + 17, wid, ha="center", va="center", fontsize=6)
    write_with(path, lambda to: fig.savefig(to, dpi=DPI))
    return path


def graph_png(doc: dict[str, Any], which: str, allocation: dict[str, str], path: Path) -> Path:
    layout = graph_layout(doc)
    fig, ax = _figure(layout.width, layout.height)
    arcs = drawn_arcs(doc, which)
    curves: dict[str, list[list[XY]]] = {}
    heads: dict[str, list[list[XY]]] = {}
    for arc in arcs:
        a, b = layout.pos.get(str(arc["from"])), layout.pos.get(str(arc["to"]))
        if a is None or b is None:
            continue
        kind = style_of(arc)
        offset = bend(a, b, layout, SIDE.get(kind, 1.0), 0.0 if kind == "conjunctive" else 0.12)
        start, control, end = curve(a, b, offset, layout.radius)
        curves.setdefault(kind, []).append(_bezier(start, control, end))
        if which == "F" or kind == "conjunctive":
            heads.setdefault(kind, []).append(_head(control, end))
    # One collection per kind of arc: thousands of edges draw in well under a second.
    for kind, lines in curves.items():
        c = ARC_COLOURS.get(kind, "#000")
        ax.add_collection(LineCollection(lines, colors=c, linewidths=1.1,
                                         linestyles=LINESTYLE.get(kind, "-")))  # fmt: skip
        if kind in heads:
            ax.add_collection(PolyCollection(heads[kind], facecolors=c, edgecolors=c))
    vertices = {str(v["id"]): v for v in doc.get("vertices") or []}
    for nid, (x, y) in layout.pos.items():
        ax.add_patch(
            Circle(
                (x, y),
                layout.radius,
                facecolor=NODE_FILL,
                edgecolor=NODE_STROKE,
                linewidth=1.5,
                zorder=3,
            )
        )
        v = vertices.get(nid)
        robot = (allocation.get(nid) if which == "F" else v.get("robot")) if v else None
        ax.text(x, y - (5 if robot else 0), nid, ha="center", va="center", fontsize=7, zorder=4)
        if robot:
            ax.text(x, y + 8, short(robot), ha="center", va="center", fontsize=5.5, zorder=4)
    for i, wp in enumerate(layout.rows):
        ax.text(4, layout.row_y(i), wp, ha="left", va="center", fontsize=7)
    write_with(path, lambda to: fig.savefig(to, dpi=DPI))
    return path


def _bezier(a: XY, c: XY, b: XY, n: int = 16) -> list[XY]:
    ts = [i / n for i in range(n + 1)]
    return [((1 - t) ** 2 * a[0] + 2 * (1 - t) * t * c[0] + t * t * b[0],
             (1 - t) ** 2 * a[1] + 2 * (1 - t) * t * c[1] + t * t * b[1]) for t in ts]  # fmt: skip


def _head(control: XY, tip: XY, size: float = 8.0) -> list[XY]:
    """An arrowhead at `tip`, pointing along the curve's last tangent (from `control`)."""
    dx, dy = tip[0] - control[0], tip[1] - control[1]
    d = math.hypot(dx, dy) or 1.0
    ux, uy = dx / d, dy / d
    base = (tip[0] - ux * size, tip[1] - uy * size)
    return [tip, (base[0] - uy * size / 2.5, base[1] + ux * size / 2.5),
            (base[0] + uy * size / 2.5, base[1] - ux * size / 2.5)]  # fmt: skip


def write_figures(files: RunFiles, drawing: CellDrawing | None, out: Path) -> list[Path]:
    written = []
    f = files.schedule_graph()
    if f is not None:
        unit = "s" if files.seconds else "step"
        graph = replace(f.graph, name=str(files.summary.get("scene") or ""), time_unit=unit)
        written.append(write_gantt(graph, f.schedule, out / "gantt.png"))
    if drawing is not None:
        written.append(cell_png(drawing, out / "cell.png"))
    drawable = files.graph is not None and too_large_to_draw(files.graph) is None
    if files.graph is not None and files.graph.get("vertices") and drawable:
        written.append(graph_png(files.graph, "G", files.allocation, out / "graph_G.png"))
        if "schedule_graph" in files.graph:
            written.append(graph_png(files.graph, "F", files.allocation, out / "graph_F.png"))
    return written
