"""The schedule as rich tables: one row per robot and one column per step, as in the
paper's execution panel ("O1 | O4 | Wait O3 | O7 | Finish"), when that fits the console;
one row per robot listing its operations with their steps when it does not. No cell is
ever cut short with "…": columns fold, so a thousand-operation schedule stays readable."""

from __future__ import annotations

from rich.markup import escape
from rich.table import Table

from imr.graph.schedule_graph import ScheduleGraph
from imr.graph.schedules import FINISH, WAIT, Cell, Slot, robot_timeline
from imr.solvers.base import SolveResult

# Each column costs its padding (one space either side) and one border; the table one
# more border: rich's default box with edges.
_COLUMN_EXTRA = 3
_TABLE_EXTRA = 1


def timeline_table(f: ScheduleGraph, max_steps: int | None = 40) -> Table:
    """One row per robot, one column per step (the first `max_steps`; None: all)."""
    rows = _step_cells(f)
    makespan = f.schedule.makespan
    steps = makespan if max_steps is None else min(makespan, max_steps)
    table = Table(title="Execution by robot", show_lines=False)
    table.add_column("robot", style="bold", overflow="fold")
    for t in range(steps):
        table.add_column(str(t + 1), justify="center", overflow="fold")
    if makespan > steps:
        table.add_column("...")
    for robot, cells in rows.items():
        table.add_row(escape(robot), *(_markup(cell, label) for cell, label in cells[:steps]))
    return table


def _step_cells(f: ScheduleGraph) -> dict[str, list[tuple[Cell, str]]]:
    """Each robot's cells with their plain labels; "Finish" once, then blank, so the
    panel reads as the paper's."""
    rows: dict[str, list[tuple[Cell, str]]] = {}
    for robot, cells in robot_timeline(f.schedule, f.waits_for()).items():
        first_finish = next((i for i, c in enumerate(cells) if c.kind == FINISH), len(cells))
        rows[robot] = [(c, "" if i > first_finish else c.label()) for i, c in enumerate(cells)]
    return rows


def _markup(cell: Cell, label: str) -> str:
    if not label:
        return ""
    label = escape(label)  # ids are the user's text, never rich markup
    if cell.kind == FINISH:
        return f"[green]{label}[/]"
    return f"[dim]{label}[/]" if cell.kind == WAIT else f"[cyan]{label}[/]"


def step_table_width(f: ScheduleGraph) -> int:
    """The columns the full step table takes when no cell wraps: each step as wide as its
    longest label (or its number), plus the robot column; rich sizes columns the same way."""
    rows = _step_cells(f)
    widths = [len(str(t + 1)) for t in range(f.schedule.makespan)]
    for cells in rows.values():
        widths = [max(w, len(label)) for w, (_, label) in zip(widths, cells, strict=True)]
    robot_w = max(len(r) for r in [*rows, "robot"])
    return sum(w + _COLUMN_EXTRA for w in [robot_w, *widths]) + _TABLE_EXTRA


def schedule_view(f: ScheduleGraph, width: int, wide: bool = False) -> Table:
    """The step table when it fits `width` columns (or `wide`: all of it, at its own width,
    for a pipe or a scrolling terminal); otherwise the per-robot table, which always fits."""
    if f.graph.time_unit == "s" and not wide:  # a column per second would say nothing
        return robot_operations_table(f)
    needed = step_table_width(f)
    if needed <= width or wide:
        table = timeline_table(f, max_steps=None)
        if needed > width:
            table.width = needed  # rich would squeeze the columns to the console instead
        return table
    return robot_operations_table(f)


def robot_operations_table(f: ScheduleGraph) -> Table:
    """One row per robot: its operations in order as "O4@2-3" (runs in steps 2 to 3,
    numbered from 1 like the step table's columns; "O1@1" for one step), and how busy it
    is. An item has no space in it, so wrapping never parts an operation from its steps."""
    makespan = f.schedule.makespan
    seconds = f.graph.time_unit == "s"
    title = (
        "Execution by robot (operation@start-end, in seconds)"
        if seconds
        else "Execution by robot (operation@step or @first-last step)"
    )
    table = Table(title=title)
    table.add_column("robot", style="bold", overflow="fold")
    table.add_column("operations", overflow="fold")
    table.add_column("busy", justify="right", overflow="fold")
    for robot, slots in _slots_by_robot(f).items():
        busy = sum(s.end - s.start for s in slots)
        share = f"{100 * busy // makespan}%" if makespan else "-"
        when = _seconds if seconds else _steps
        items = ", ".join(f"[cyan]{escape(s.op)}[/]@{when(s)}" for s in slots)
        table.add_row(escape(robot), items, f"{busy}/{makespan} {share}")
    return table


def _seconds(slot: Slot) -> str:
    """The slot from its start to its end, in seconds from 0: "12-30"."""
    return f"{slot.start}-{slot.end}"


def _steps(slot: Slot) -> str:
    """The slot's steps numbered from 1, last included: "5" for one step, "2-3" for more."""
    first, last = slot.start + 1, slot.end
    return str(first) if first >= last else f"{first}-{last}"


def _slots_by_robot(f: ScheduleGraph) -> dict[str, list[Slot]]:
    """Slots per robot in start order, robots in the step table's order; operations that
    need no robot last, so that every operation is listed."""
    rows: dict[str, list[Slot]] = {}
    for slot in sorted(f.schedule.slots, key=lambda s: (s.start, s.op)):
        rows.setdefault(slot.robot or "", []).append(slot)
    ordered = {robot: rows[robot] for robot in sorted(rows) if robot}
    if "" in rows:
        ordered["(no robot)"] = rows[""]
    return ordered


def operations_table(f: ScheduleGraph) -> Table:
    table = Table(title="Operations")
    # Short columns never wrap; names fold onto a second line rather than lose letters.
    for col in ("op", "type"):
        table.add_column(col, no_wrap=True)
    for col in ("workpiece", "machine 1", "machine 2", "robot"):
        table.add_column(col, overflow="fold")
    for col in ("start", "end"):
        table.add_column(col, no_wrap=True, justify="right")
    for slot in f.schedule.slots:
        n = f.graph.by_id[slot.op]
        cells = (n.id, n.type, n.workpiece, n.machine_1, n.machine_2 or "", slot.robot or "")
        table.add_row(*map(escape, cells), str(slot.start), str(slot.end))
    return table


def summary_line(result: SolveResult, unit: str = "step") -> str:
    """The result in one line; in a timed cell (`unit` "s") the makespan is the cycle time."""
    bound = "" if result.lower_bound is None else f", lower bound {result.lower_bound}"
    span = f"cycle time {result.makespan} s" if unit == "s" else f"makespan {result.makespan} steps"
    return f"{span} ({result.status.value}{bound}) by {result.solver} in {result.wall_time:.3f} s"
