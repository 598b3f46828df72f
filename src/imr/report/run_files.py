"""The files a run leaves behind, each loadable on its own: goals.json (what the planner
understood; `imr run --goals` takes it back), plan.json (with the robots the
schedule used), graph.json and graph.dot (G), schedule.json, schedule_graph.dot (F),
program.py, tree.json (the process tree the program was generated with), trace.json,
status.json and summary.json; then report.html (`imr.report.html`) and, when asked, the
PNG figures (gantt.png and the others), built from those files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from imr.files import folder, write_text
from imr.graph.build import timed_plan
from imr.graph.export import graph_to_dot, graph_to_json, schedule_graph_to_dot, schedule_rows
from imr.pipeline import RunResult
from imr.plan.models import TaskPlan
from imr.process_tree import default_tree
from imr.report.html import FIGURES, build_report


def _dump(path: Path, data: Any) -> Path:
    return write_text(path, json.dumps(data, indent=2, ensure_ascii=False) + "\n")


def plan_json(plan: TaskPlan) -> dict[str, Any]:
    """plan.json: per-robot durations only where they differ, the unit only when timed."""
    data = plan.model_dump(mode="json")
    for op in data["operations"]:
        if not op.get("durations"):
            op.pop("durations", None)
    if data.get("time_unit") == "step":
        data.pop("time_unit")
    return data


def write_readings(result: RunResult, out: Path) -> list[Path]:
    """readings/1.goals.json, 2.goals.json, ...: the readings of an unsure instruction,
    each a goals file that `imr run SCENE --goals FILE` runs."""
    readings = getattr(result.error, "readings", ())
    if not readings:
        return []
    place = folder(out / "readings")
    for stale in place.glob("*.goals.json"):
        stale.unlink()
    return [
        _dump(place / f"{n}.goals.json", r.goals.model_dump(mode="json", exclude_defaults=True))
        for n, r in enumerate(readings, 1)
    ]


INCOMPLETE = "INCOMPLETE.txt"


def mark_incomplete(out: Path, when: str) -> None:
    """A file that says the folder is not a whole run, until the run's last file is written
    (an interrupt, a full disk): whoever opens the folder is told, not misled."""
    write_text(
        out / INCOMPLETE,
        f"This run did not finish: it was interrupted while {when}. Its files are partial; "
        "run it again.\n",
    )


def write_run(result: RunResult, out: Path, figures: bool = False) -> list[Path]:
    """Write what the run produced (as far as it got) and return the paths. `figures`:
    also the PNG figures (gantt.png and those of `imr.report.figures`); they need
    matplotlib, whose import alone takes longer than a small run, and report.html has
    them all as SVG."""
    out = folder(out)
    mark_incomplete(out, "the run's files were being written")
    written = [_dump(out / "summary.json", result.summary())]
    write_text(out / "instruction.txt", result.instruction + "\n")
    written.append(_dump(out / "scene.json", result.scene.model_dump(mode="json")))
    if result.understood is not None:
        written.append(_dump(out / "goals.json", result.understood.model_dump(mode="json")))
    written += write_readings(result, out)
    plan = result.final_plan
    if plan is not None:
        if result.graph is not None:
            plan = timed_plan(plan, result.graph)
        written.append(_dump(out / "plan.json", plan_json(plan)))
    if result.graph is not None:
        written.append(_dump(out / "graph.json", graph_to_json(result.graph, result.f)))
        write_text(out / "graph.dot", _graph_dot(result))
        written.append(out / "graph.dot")
    if result.solved is not None and result.f is not None:
        schedule = result.solved.to_json() | {"schedule": schedule_rows(result.f)}
        written.append(_dump(out / "schedule.json", schedule))
        write_text(out / "schedule_graph.dot", schedule_graph_to_dot(result.f))
        written.append(out / "schedule_graph.dot")
    if result.program is not None:
        write_text(out / "program.py", result.program)
        written.append(out / "program.py")
        tree = result.options.tree or default_tree()
        written.append(_dump(out / "tree.json", tree.model_dump(mode="json")))
    if result.execution is not None:
        execution = result.execution.model_dump(mode="json")
        written.append(_dump(out / "trace.json", execution["trace"]))
        status = {"status": execution["status"], "goal": result.goal, "reached": result.reached,
                  "missed": result.missed, "executable": execution["executable"],
                  "error": execution["error"], "final_state": execution["final_state"]}  # fmt: skip
        written.append(_dump(out / "status.json", status))
        if result.execution.stop is not None:  # what `imr resume` starts from
            written.append(_dump(out / "fault.json", execution["stop"]))
    written.append(build_report(out, figures=figures))
    (out / INCOMPLETE).unlink(missing_ok=True)  # the last file is written: the run is whole
    return written + [p for p in map(out.joinpath, FIGURES) if figures and p.exists()]


def _graph_dot(result: RunResult) -> str:
    assert result.graph is not None
    return graph_to_dot(result.graph)
