"""The run report: one self-contained HTML file built from the files of a run directory
only (so `imr report DIR` rebuilds it), with the cell, the plan, G and F, the schedule and
the per-robot timeline, a step slider over the cell's state, the highlighted program
linked to its process-tree paths, and the outcome. Sections without data say why.
With `figures`, also writes them as PNG files (gantt.png, cell.png, graph_G.png,
graph_F.png)."""

from __future__ import annotations

from pathlib import Path

from imr.files import write_text
from imr.report.faults import fault_section, has_fault_section
from imr.report.htmlkit import page
from imr.report.keyframes import check3d_section, has_check3d
from imr.report.load import read_run
from imr.report.outcome import banner, outcome_section
from imr.report.sections import (
    cell_section,
    graphs_section,
    plan_section,
    schedule_section,
    timeline_section,
)
from imr.report.states import step_states
from imr.report.steps import program_section, state_section
from imr.report.svg_cell import CellDrawing

FIGURES = ("gantt.png", "cell.png", "graph_G.png", "graph_F.png")
SECTIONS = (
    ("outcome", "Outcome"),
    ("cell", "Cell"),
    ("plan", "Plan"),
    ("graphs", "Graphs G and F"),
    ("schedule", "Schedule"),
    ("timeline", "Timeline"),
    ("state", "Step by step"),
    ("program", "Program"),
)


def build_report(run_dir: Path, figures: bool = True) -> Path:
    """Write run_dir/report.html (and the PNG figures) from the run's files."""
    run_dir = Path(run_dir)
    files = read_run(run_dir)
    states = step_states(files)
    drawing = CellDrawing(files.scene, states) if files.scene is not None else None
    body = [banner(files)]
    nav = list(SECTIONS)
    if has_fault_section(run_dir):
        body.append(fault_section(run_dir))
        nav.insert(0, ("faults", "Fault and resume"))
    body += [
        outcome_section(files),
        cell_section(files, drawing),
        plan_section(files),
        graphs_section(files),
        schedule_section(files),
        timeline_section(files),
        state_section(files, drawing, states),
    ]
    if has_check3d(run_dir):  # the 3D check's keyframes, next to the step slider
        body.append(check3d_section(run_dir))
        nav.insert(nav.index(("state", "Step by step")) + 1, ("check3d", "3D check"))
    body.append(program_section(files))
    if figures:
        from imr.report.figures import write_figures  # matplotlib: only for the PNG files

        write_figures(files, drawing, run_dir)
    title = f"imr run report: {files.summary.get('scene') or run_dir.name}"
    path = run_dir / "report.html"
    write_text(path, page(title, nav, "\n".join(body)))
    return path
