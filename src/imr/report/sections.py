"""The report's sections about the plan and its schedule: the cell, the instruction and
plan, G and F, the Gantt chart and the paper's per-robot timeline."""

from __future__ import annotations

import itertools
from typing import Any

from imr.graph.schedules import FINISH, WAIT
from imr.report.htmlkit import esc, facts, missing, section, table
from imr.report.layout import too_large_to_draw
from imr.report.load import RunFiles
from imr.report.outcome import first_error, span_words
from imr.report.svg_cell import CellDrawing
from imr.report.svg_graphs import gantt_svg, graph_svg, legend


def cell_section(files: RunFiles, drawing: CellDrawing | None) -> str:
    if files.scene is None or drawing is None:
        return section("cell", "Cell", missing("No scene.json: the cell cannot be drawn."))
    scene = files.scene
    start = drawing.states[0] if drawing.states else None
    note = (
        f"Positions of {', '.join(drawing.layout.automatic)} chosen automatically (the scene "
        "gives none)."
        if drawing.layout.automatic
        else "Positions from the scene."
    )
    robots = [
        (r.id, ", ".join(d.value for d in r.devices), ", ".join(r.workspace)) for r in scene.robots
    ]
    machines = [
        (
            m.id,
            m.kind.value,
            ", ".join(o.value for o in m.operations),
            "unlimited" if m.capacity is None else m.capacity,
            "yes" if m.exclusive else "no",
            "yes" if m.mounted_camera else "no",
        )
        for m in scene.machines
    ]
    wps = [
        (
            w.id,
            w.type,
            scene.initial_location.get(w.id, "?"),
            ", ".join(s.value for s in w.states),
            w.assemble_onto or "",
        )
        for w in scene.workpieces
    ]
    body = [
        f"<p><b>{esc(scene.name)}</b> {esc(scene.description)}</p>",
        f'<div class="figure">{drawing.svg(start, "cell-svg")}</div>',
        f'<p class="muted">{esc(note)} Each robot\'s reach: the shaded hull and dashed lines '
        "to the machines of its workspace.</p>",
        "<h3>Robots</h3>",
        table(("robot", "devices", "workspace"), robots),
        "<h3>Machines</h3>",
        table(("machine", "kind", "hosts", "capacity", "exclusive", "mounted camera"), machines),
        "<h3>Workpieces</h3>",
        _folded(table(WP_HEADER, wps), len(wps), "workpieces"),
    ]
    return section("cell", "Cell", "\n".join(body))


WP_HEADER = ("workpiece", "type", "starts on", "states", "assembled onto")
#: Tables longer than this many rows are folded (a cell of hundreds of parts).
FOLD_ROWS = 40


def _folded(html: str, rows: int, what: str) -> str:
    if rows <= FOLD_ROWS:
        return html
    return f"<details><summary>{rows} {what} (show them)</summary>{html}</details>"


def plan_section(files: RunFiles) -> str:
    s = files.summary
    said = files.instruction or (
        "(no instruction: planned from goals)"
        if s.get("planner") == "goals"
        else "(no instruction.txt)"
    )
    understood = s.get("understood") or []
    head = [
        f'<blockquote class="instruction">{esc(said)}</blockquote>',
        "<h3>Understood</h3>"
        + (
            '<ul class="understood">' + "".join(f"<li>{esc(u)}</li>" for u in understood) + "</ul>"
            if understood
            else missing("The planner stated no goals.")
        ),
        facts(
            [
                ("planner", s.get("planner") or "?"),
                ("solver", s.get("solver") or "?"),
                ("program generator", s.get("generator") or "?"),
            ]
        ),
    ]
    notes = s.get("planner_notes") or []
    if notes:
        head.append("<ul>" + "".join(f"<li>note: {esc(n)}</li>" for n in notes) + "</ul>")
    if files.plan is None:
        reason = first_error(files) if s.get("failed_stage") == "plan" else None
        head.append(missing("No plan.json." + (f" {reason}" if reason else "")))
        return section("plan", "Instruction and plan", "\n".join(head))
    robot = files.allocation
    ops = [
        (
            o["id"],
            o.get("type"),
            o.get("workpiece"),
            o.get("machine_1"),
            o.get("machine_2") or "",
            robot.get(str(o["id"]), "(solver chooses)"),
            o.get("duration", 1),
        )
        for o in files.operations.values()
    ]
    by_robot: dict[str, list[str]] = {}
    for op, r in robot.items():
        by_robot.setdefault(r, []).append(op)
    head += [
        "<h3>Operations O and allocations A</h3>",
        table(
            ("operation", "type", "workpiece", "machine 1", "machine 2", "robot", "duration"),
            ops,
            "ops",
        ),
        "<h3>Precedence Q</h3><ul>"
        + "".join(f"<li><b>{esc(w)}</b>: {esc(' → '.join(c))}</li>" for w, c in files.precedence)
        + "</ul>",
        "<h3>By robot</h3><ul>"
        + "".join(
            f"<li><b>{esc(r)}</b>: {esc(', '.join(o))}</li>" for r, o in sorted(by_robot.items())
        )
        + "</ul>",
    ]
    return section("plan", "Instruction and plan", "\n".join(head))


def _edges(g: dict[str, Any], kind: str) -> int:
    """How many disjunctive edges of a kind G has, from its groups where they are given."""
    groups = g.get(f"{kind}_groups")
    if isinstance(groups, dict):
        return sum(len(m) * (len(m) - 1) // 2 for m in groups.values() if isinstance(m, list))
    return len(g.get(f"{kind}_disjunctive") or [])


def graphs_section(files: RunFiles) -> str:
    g = files.graph
    if g is None:
        return section(
            "graphs",
            "Graphs G and F",
            missing("No graph.json: the run stopped before the disjunctive graph was built."),
        )
    counts = (
        f"|V| = {len(g.get('vertices') or [])}, |C| = {len(g.get('conjunctive') or [])}, "
        f"|D_M| = {_edges(g, 'machine')}, |D_R| = {_edges(g, 'robot')}"
    )
    if any(v.get("robot") is None for v in g.get("vertices") or []):
        counts += (
            ". The plan leaves robots to the solver (a flexible plan): a robot in brackets is "
            "the only one able to do the operation, and D_R appears once F fixes the robots"
        )
    too_large = too_large_to_draw(g)
    if too_large is not None:
        kinds = [a.get("kind") for a in g.get("schedule_graph") or []]
        f_line = f"F: {len(kinds)} arcs ({kinds.count('capacity')} capacity)"
        if "schedule_graph" not in g:
            f_line = "No schedule graph F: no schedule was found"
        body = f'<p class="muted">{esc(counts)}. {esc(f_line)}. {esc(too_large)}.</p>'
        return section("graphs", "Graphs G and F", body)
    svg_g, note_g = graph_svg(g, "G", files.allocation)
    parts = [
        "<h3>Disjunctive graph G</h3>",
        f'<p class="muted">{esc(counts)}. {esc(note_g)}</p>',
        legend(("conjunctive", "partner", "machine", "robot")),
        f'<div class="figure">{svg_g}</div>',
        "<h3>Schedule graph F</h3>",
    ]
    if "schedule_graph" in g:
        svg_f, note_f = graph_svg(g, "F", files.allocation)
        kinds = [a.get("kind") for a in g["schedule_graph"]]
        parts += [
            f'<p class="muted">{len(kinds)} arcs ({kinds.count("capacity")} capacity): '
            "each robot, machine and place followed to its next operation, which orients "
            f"every disjunctive edge (all drawn). {esc(note_f)}</p>",
            legend(("conjunctive", "partner", "machine", "robot", "capacity")),
            f'<div class="figure">{svg_f}</div>',
        ]
    else:
        parts.append(missing("No schedule graph F: no schedule was found."))
    return section("graphs", "Graphs G and F", "\n".join(parts))


def schedule_section(files: RunFiles) -> str:
    sched = files.schedule
    if sched is None or not files.rows:
        return section("schedule", "Schedule", missing("No schedule.json: no schedule was found."))
    bound = sched.get("lower_bound")
    line = (
        f"{span_words(files.summary).capitalize()} ({sched.get('status')}"
        f"{'' if bound is None else f', lower bound {bound}'}) by the {sched.get('solver')} "
        f"solver in {float(sched.get('wall_time') or 0):.3f} s."
    )
    rows = [
        (
            r["operation"],
            r.get("type"),
            r.get("workpiece"),
            r.get("machine_1"),
            r.get("machine_2") or "",
            r.get("robot") or "",
            r["start"],
            r["end"],
        )
        for r in files.rows
    ]
    return section(
        "schedule",
        "Schedule",
        "\n".join(
            [
                f'<p id="makespan" data-makespan="{esc(sched.get("makespan"))}">{esc(line)}</p>',
                (
                    '<p class="controls" id="gantt-zoom">zoom: '
                    + " ".join(
                        f'<button type="button" data-zoom="{z}">'
                        f"{'fit' if z == 1 else f'&times;{z}'}</button>"
                        for z in (1, 2, 4, 8)
                    )
                    + "</p>"
                    if files.seconds
                    else ""
                )
                + '<div class="figure" id="gantt-box">'
                + gantt_svg(files.rows, files.makespan, files.seconds)
                + "</div>",
                table(
                    (
                        "operation",
                        "type",
                        "workpiece",
                        "machine 1",
                        "machine 2",
                        "robot",
                        "start",
                        "end",
                    ),
                    rows,
                    "ops",
                ),
            ]
        ),
    )


def timeline_section(files: RunFiles) -> str:
    rows = files.timeline()
    if not rows:
        return section("timeline", "Timeline", missing("No schedule: no timeline."))
    events = files.events
    # column k: from event k-1 to event k (in unit steps, step k), as the slider's frame k
    spans = list(itertools.pairwise(events))
    if files.seconds:
        head = "".join(f'<th title="{a} s to {b} s">{a} s</th>' for a, b in spans)
    else:
        head = "".join(f"<th>{b}</th>" for _, b in spans)
    body = []
    for robot, cells in rows.items():
        tds: list[str] = []
        finished = False
        for a, _ in spans:
            cell = cells[min(a, len(cells) - 1)]
            label = "" if cell.kind == FINISH and finished else cell.label()
            finished = finished or cell.kind == FINISH
            kind = {WAIT: "wait", FINISH: "finish"}.get(cell.kind, "run")
            tds.append(f'<td class="{kind}" data-step="{len(tds) + 1}">{esc(label)}</td>')
        body.append(f'<tr data-robot="{esc(robot)}"><th>{esc(robot)}</th>{"".join(tds)}</tr>')
    unit = "s" if files.seconds else "steps"
    use = []
    for robot, cells in rows.items():
        kinds = [c.kind for c in cells]
        busy = sum(1 for k in kinds if k not in (WAIT, FINISH))
        share = f" ({100 * busy // len(kinds)} %)" if kinds else ""
        use.append(
            (robot, f"{busy} {unit}{share}", f"{kinds.count(WAIT)} {unit}",
             f"{kinds.count(FINISH)} {unit}")
        )  # fmt: skip
    utilisation = "<h3>Robot utilisation</h3>" + table(
        ("robot", "busy", "waiting", "idle after its last operation"), use, "utilisation"
    )
    return section(
        "timeline",
        "Timeline",
        utilisation
        + (
            '<p class="muted">What each robot does '
            + (
                "from each event (an operation starts or ends) to the next"
                if files.seconds
                else "in each step"
            )
            + ', as in the paper\'s execution panel: an operation, "Wait X" for the operation '
            "whose end lets its next one start, or Finish.</p>"
            f'<div class="figure"><table class="timeline"><thead><tr><th>robot</th>{head}'
            f"</tr></thead><tbody>{''.join(body)}</tbody></table></div>"
        ),
    )
