"""The schedule as a rich table: one row per robot, one column per step, as in the
paper's execution panel ("O1 | O4 | Wait O3 | O7 | Finish")."""

from __future__ import annotations

from rich.table import Table

from imr.graph.schedule_graph import ScheduleGraph
from imr.schedules import FINISH, WAIT, robot_timeline
from imr.solvers.base import SolveResult


def timeline_table(f: ScheduleGraph, max_steps: int = 40) -> Table:
    rows = robot_timeline(f.schedule, f.waits_for())
    steps = min(f.schedule.makespan, max_steps)
    table = Table(title="Execution by robot", show_lines=False)
    table.add_column("robot", style="bold")
    for t in range(steps):
        table.add_column(str(t + 1), justify="center")
    if f.schedule.makespan > max_steps:
        table.add_column("...")
    for robot, cells in rows.items():
        labels: list[str] = []
        finished = False
        for cell in cells[:steps]:
            if cell.kind == FINISH:
                labels.append("" if finished else "[green]Finish[/]")
                finished = True
            elif cell.kind == WAIT:
                labels.append(f"[dim]{cell.label()}[/]")
            else:
                labels.append(f"[cyan]{cell.label()}[/]")
        table.add_row(robot, *labels)
    return table


def operations_table(f: ScheduleGraph) -> Table:
    table = Table(title="Operations")
    for col in (
        "operation",
        "type",
        "workpiece",
        "machine 1",
        "machine 2",
        "robot",
        "start",
        "end",
    ):
        table.add_column(col)
    for slot in f.schedule.slots:
        n = f.graph.by_id[slot.op]
        table.add_row(
            n.id,
            n.type,
            n.workpiece,
            n.machine_1,
            n.machine_2 or "",
            slot.robot or "",
            str(slot.start),
            str(slot.end),
        )
    return table


def summary_line(result: SolveResult) -> str:
    bound = "" if result.lower_bound is None else f", lower bound {result.lower_bound}"
    return (
        f"makespan {result.makespan} steps ({result.status.value}{bound}) "
        f"by {result.solver} in {result.wall_time:.3f} s"
    )
