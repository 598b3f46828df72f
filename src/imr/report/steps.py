"""The report's sections about the execution: the step slider over the cell's state, and
the highlighted program with its process-tree paths."""

from __future__ import annotations

from typing import Any

from imr.report.htmlkit import esc, missing, script_json, section, slug
from imr.report.load import RunFiles
from imr.report.outcome import first_error
from imr.report.program_view import program_html, tree_paths_html
from imr.report.states import StepState, source_of
from imr.report.svg_cell import CellDrawing

#: The slider stops at most this many times; a longer run is sampled evenly (its first and
#: last state and a failure always among them), so the report stays small.
MAX_FRAMES = 400
#: Above this many workpieces a frame's panel lists only those that changed or are being
#: worked on (the first frame lists them all).
PANEL_ROWS = 40


def state_section(files: RunFiles, drawing: CellDrawing | None, states: list[StepState]) -> str:
    if drawing is None or not states:
        return section("state", "Step by step", missing("No scene.json: no states to show."))
    ops, allocation = files.operations, files.allocation
    frames: list[dict[str, Any]] = []
    shown = _sampled(_at_events(files, states))
    moves = drawing.moves
    index = {id(s): k for k, s in enumerate(states)}
    previous = -1
    error = first_error(files)
    for n, (i, s) in enumerate(shown):
        k = index[id(s)]
        markers: dict[str, list[Any]] = {}
        for j in range(previous + 1, k + 1):  # what moved since the frame before
            markers.update(moves[j])
        previous = k
        frames.append(
            {
                "t": s.step,
                "i": i,
                "label": _time_label(s, n, len(shown) - 1)
                if files.seconds
                else _step_label(s, len(states) - 1),
                # the first frame places every disc, the others only those that moved
                "markers": markers,
                "hold": {slug(r): (f"holds {h}" if h else "") for r, h in s.holding.items()},
                "lines": drawing.activity(s, ops, allocation),
                "panel": _panel(s, ops, allocation, error if s.failed else None, n == 0),
            }
        )
    last = len(frames) - 1
    unit = "event" if files.seconds else "step"
    controls = (
        f'<div class="controls"><button type="button" id="step-prev">◀</button>'
        f'<input type="range" id="step-slider" min="0" max="{last}" value="0" step="1">'
        f'<button type="button" id="step-next">▶</button> <span id="step-label">'
        f"{esc(frames[0]['label'])}</span></div>"
    )
    return section(
        "state",
        "Step by step",
        "\n".join(
            [
                f'<p class="muted">The cell after each {unit}, from {esc(source_of(files))}. '
                "Drag the slider (or use the arrow keys). A filled disc is a processed workpiece; "
                f"lines show the robots at work in the {unit}.</p>",
                controls,
                '<div class="state-view"><div class="figure">'
                f"{drawing.svg(states[0], 'state-cell')}</div>"
                f'<div id="state-panel">{frames[0]["panel"]}</div></div>',
                script_json("state-data", frames),
            ]
        ),
    )


def _at_events(files: RunFiles, states: list[StepState]) -> list[tuple[int, StepState]]:
    """The states the slider stops at, with their place in the run's timeline: every
    step, or in seconds each event (an operation starts or ends), and any later state
    the trace reaches (a failure past the plan)."""
    if not files.seconds:
        return list(enumerate(states))
    times = set(files.events) | {s.step for s in states if s.failed}
    times.add(states[-1].step)
    return list(enumerate(s for s in states if s.step in times))


def _sampled(shown: list[tuple[int, StepState]]) -> list[tuple[int, StepState]]:
    if len(shown) <= MAX_FRAMES:
        return shown
    every = len(shown) / (MAX_FRAMES - 1)
    keep = {round(k * every) for k in range(MAX_FRAMES - 1)} | {len(shown) - 1}
    keep |= {k for k, (_, s) in enumerate(shown) if s.failed}
    return [shown[k] for k in sorted(keep) if k < len(shown)]


def _time_label(s: StepState, n: int, last: int) -> str:
    note = (
        " — the program failed here"
        if s.failed
        else (" — not reached: the program stopped earlier" if not s.reached else "")
    )
    return f"At {s.step} s (event {n} of {last}){note}"


def _step_label(s: StepState, last: int) -> str:
    if s.step == 0:
        return f"Start (step 0 of {last})"
    note = (
        " — the program failed in this step"
        if s.failed
        else (" — not reached: the program stopped earlier" if not s.reached else "")
    )
    return f"After step {s.step} of {last}{note}"


def _panel(
    s: StepState,
    ops: dict[str, dict[str, Any]],
    allocation: dict[str, str],
    error: str | None,
    first: bool = True,
) -> str:
    def where(w: str) -> str:
        loc = s.location.get(w, "")
        return f"held by {loc[6:]}" if loc.startswith("robot:") else (loc or "?")

    running = ", ".join(
        f"{o} ({ops.get(o, {}).get('type', '?')} {ops.get(o, {}).get('workpiece', '')},"
        f" {allocation.get(o, 'no robot')})"
        for o in s.running
    )
    listed = list(s.states)
    if len(listed) > PANEL_ROWS and not first:  # the others are as in the frame before
        busy = {str(ops.get(o, {}).get("workpiece")) for o in s.running}
        listed = [w for w in listed if w in s.changed or w in busy]
    wp_rows = "".join(
        f'<tr><td>{esc(w)}</td><td class="loc" data-wp="{esc(w)}">{esc(where(w))}</td>'
        f'<td class="done" data-wp="{esc(w)}">{esc(", ".join(s.states[w]) or "—")}</td></tr>'
        for w in listed
    )
    if len(listed) < len(s.states):
        wp_rows += (f'<tr><td colspan="3" class="muted">{len(s.states) - len(listed)} other '
                    "workpieces as before</td></tr>")  # fmt: skip
    robot_rows = "".join(
        f'<tr><td>{esc(r)}</td><td class="holds" data-robot="{esc(r)}">'
        f"{esc(h or 'nothing')}</td></tr>"
        for r, h in s.holding.items()
    )
    events = "".join(f"<li>{esc(e)}</li>" for e in s.events[:40])
    failure = f'<p class="error-note">✘ {esc(error)}</p>' if error else ""
    return (
        f"{failure}<p><b>Running now:</b> {esc(running or 'nothing')}</p>"
        f"<table><thead><tr><th>workpiece</th><th>where</th><th>processed</th></tr></thead>"
        f"<tbody>{wp_rows}</tbody></table>"
        f"<table><thead><tr><th>robot</th><th>holds</th></tr></thead><tbody>{robot_rows}"
        f"</tbody></table>" + (f'<ul class="events">{events}</ul>' if events else "")
    )


def program_section(files: RunFiles) -> str:
    if files.program is None:
        return section(
            "program",
            "Program",
            missing("No program.py: the run stopped before the program was generated."),
        )
    error = (files.status or {}).get("error") or {}
    line = error.get("line") if isinstance(error, dict) else None
    ran = {int(e["line"]) for e in files.trace or [] if isinstance(e.get("line"), int)}
    note = (
        f'<p class="error-note">The program failed at <a href="#L{line}">line {line}</a>.</p>'
        if isinstance(line, int)
        else ""
    )
    return section(
        "program",
        "Program",
        "\n".join(
            [
                '<p class="muted">Execution functions P_E link to their path in the process tree; '
                "wrappers P_W and function calls P_C link to what they call. Lines the simulation "
                "ran are marked in the margin.</p>",
                note,
                program_html(files.program, line if isinstance(line, int) else None, ran),
                "<h3>Paths in the process tree</h3>",
                tree_paths_html(files.program, files.tree),
            ]
        ),
    )
