"""The schedule as a Gantt chart by robot (PNG, SVG or PDF, by file extension)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from imr.errors import UserError
from imr.files import folder, write_with
from imr.graph.model import DisjunctiveGraph
from imr.graph.schedules import Schedule

matplotlib.rcParams["text.parse_math"] = False  # names are text: "$" is a dollar sign


def check_format(path: str | Path) -> None:
    """Fail early, before any solving, when matplotlib cannot write this file type."""
    suffix = Path(path).suffix.lstrip(".").lower()
    supported = sorted(FigureCanvasAgg(Figure()).get_supported_filetypes())
    if suffix not in supported:
        raise UserError(
            f"cannot write a Gantt chart as {suffix or 'a file without extension'!r} "
            f"({path}); use one of: {', '.join(supported)}"
        )


def _row_of(graph: DisjunctiveGraph, schedule: Schedule) -> dict[str, str]:
    """Robot per operation; operations without a robot are drawn on their machine's row."""
    return {s.op: s.robot or graph.by_id[s.op].machine_1 for s in schedule.slots}


def write_gantt(
    graph: DisjunctiveGraph, schedule: Schedule, path: str | Path, title: str = ""
) -> Path:
    path = Path(path)
    rows = _row_of(graph, schedule)
    names = sorted(set(rows.values()))
    workpieces = sorted({n.workpiece for n in graph.nodes})
    colours = colormaps["tab20"]
    height = max(2.0, 0.5 * len(names) + 1.2)
    seconds = graph.time_unit == "s"
    # in seconds one readable page width (a column per second would be metres wide)
    width = 12.0 if seconds else min(40.0, max(6.0, 0.35 * schedule.makespan + 3))
    per_unit = (width - 2.5) * 72 / max(schedule.makespan, 1)  # points per time unit
    fig = Figure(figsize=(width, height))  # not pyplot: the web app draws from threads
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    row_of = {name: i for i, name in enumerate(names)}
    colour_of = {w: colours(i % 20) for i, w in enumerate(workpieces)}
    bars: dict[int, tuple[list[tuple[int, int]], list[Any]]] = {}
    for slot in schedule.slots:  # one call per row: thousands of bars draw in a moment
        y = row_of[rows[slot.op]]
        spans, fills = bars.setdefault(y, ([], []))
        spans.append((slot.start, slot.end - slot.start))
        fills.append(colour_of[graph.by_id[slot.op].workpiece])
    for y, (spans, fills) in bars.items():
        ax.broken_barh(spans, (y - 0.4, 0.8), facecolors=fills, edgecolor="black")
    for slot in schedule.slots:
        y = row_of[rows[slot.op]]
        fits = (slot.end - slot.start) * per_unit >= 5.5 * len(slot.op) + 2
        if len(graph.nodes) <= 200 and fits:
            ax.text((slot.start + slot.end) / 2, y, slot.op, ha="center", va="center", fontsize=8)
    ax.set_yticks(range(len(names)), labels=names)
    ax.invert_yaxis()
    ax.set_xlabel("seconds" if graph.time_unit == "s" else "step")
    ax.set_xlim(0, max(schedule.makespan, 1))
    span = f"cycle time {schedule.makespan} s" if seconds else f"makespan {schedule.makespan}"
    ax.set_title(title or f"{graph.name or 'schedule'}: {span}")
    ax.grid(axis="x", linestyle=":", alpha=0.6)
    fig.tight_layout()
    folder(path.parent)
    write_with(path, lambda to: fig.savefig(to, dpi=120))
    return path
