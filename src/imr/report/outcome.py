"""The report's verdict and its Outcome section: executable or not, the first error in
plain words, goal states reached and missed, timings, LLM calls and tokens."""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from imr.execution.result import ExecutionError
from imr.report.htmlkit import esc, facts, missing, section, table
from imr.report.load import RunFiles

#: Above this many goal states, the reached ones are folded away (the missed stay shown).
FOLD_GOALS = 40

STAGE_WORDS = {
    "plan": "planning (the instruction could not be turned into a valid plan)",
    "graph": "building the disjunctive graph",
    "schedule": "scheduling",
    "program": "program generation",
    "execute": "running the program",
}
KIND_WORDS = {
    "static": "the program was rejected before running (a construct outside the allowed subset)",
    "structure": "the program's function calls do not match the plan's operations",
    "skill": "a robot skill's precondition did not hold",
    "conflict": "operations collided in a way the schedule should have excluded",
    "runtime": "the program raised a Python error",
    "limit": "the program ran past a time, memory or recursion limit",
    "sandbox": "the sandbox process failed",
}


def span_words(summary: dict[str, Any]) -> str:
    """The makespan in the run's unit: steps, or in a timed cell the cycle time in seconds."""
    if summary.get("time_unit") == "s":
        return f"cycle time {summary.get('makespan')} s"
    return f"makespan {summary.get('makespan')} steps"


def first_error(files: RunFiles) -> str | None:
    """The first thing that went wrong, in plain words (None when nothing did)."""
    s = files.summary
    if s.get("error"):
        stage = str(s.get("failed_stage") or "?")
        return f"The run stopped at {STAGE_WORDS.get(stage, stage)}: {s['error']}"
    raw = (files.status or {}).get("error")
    if raw:
        try:
            e = ExecutionError.model_validate(raw)
        except ValidationError:
            return f"The program failed: {raw}"
        where = [
            f"in step {e.step}" if e.step else "",
            f"in operation {e.operation}" if e.operation else "",
            f"on {e.robot}" if e.robot else "",
            f"at program line {e.line}" if e.line else "",
            f"in skill {e.skill}" if e.skill else "",
        ]
        place = " ".join(w for w in where if w)
        return (
            f"The program failed {place}: {KIND_WORDS.get(e.kind.value, e.kind.value)}. {e.message}"
        )
    missed = s.get("missed") or (files.status or {}).get("missed")
    if missed:
        return f"The program ran but did not reach: {'; '.join(map(str, missed))}."
    return None


def succeeded(files: RunFiles) -> bool:
    return bool(files.summary.get("ok"))


def banner(files: RunFiles) -> str:
    s = files.summary
    goal, reached = s.get("goal") or [], s.get("reached") or []
    if succeeded(files):
        text = f"✔ Executable; goal reached {len(reached)}/{len(goal)}; {span_words(s)}"
    elif s:
        text = "✘ " + (first_error(files) or "The run did not succeed.")
    else:
        text = "? No summary.json: the run's outcome is unknown."
    problems = "".join(f"<li>{esc(p)}</li>" for p in files.problems)
    extra = f'<ul class="problems">{problems}</ul>' if problems else ""
    verdict = "good" if succeeded(files) else "bad"
    return f'<div id="verdict" class="{verdict}">{esc(text)}</div>{extra}'


def _readings(readings: list[dict[str, object]]) -> str:
    """An unsure instruction's readings, as `imr run` printed them, with their files."""
    if not readings:
        return ""
    items = []
    for n, r in enumerate(readings, 1):
        unused = r.get("unused") or []
        note = (
            f" (not used: {', '.join(map(str, unused))})"
            if isinstance(unused, list) and unused
            else ""
        )
        items.append(
            f"<li>{esc(str(r.get('wording', '')))}{esc(note)} "
            f"<code>readings/{n}.goals.json</code></li>"
        )
    return (
        "<h3>Did you mean</h3><p>The instruction could be read more than one way; none of "
        "these ran. Run one with <code>imr run SCENE --goals readings/N.goals.json</code>.</p>"
        f'<ol class="readings">{"".join(items)}</ol>'
    )


def outcome_section(files: RunFiles) -> str:
    s, status = files.summary, files.status or {}
    if not s and not status:
        return section("outcome", "Outcome", missing("No summary.json or status.json."))
    ran = "trace" if files.trace is not None else ""
    executable = "yes" if s.get("executable") or status.get("executable") else "no"
    rows = [
        ("executable", executable),
        ("program ran", "yes" if ran else "no"),
        ("first error", first_error(files) or "none"),
        (
            "makespan",
            f"{span_words(s)} ({s.get('schedule_status')})"
            if s.get("makespan") is not None
            else "no schedule",
        ),
    ]
    parts = [facts(rows), _readings(s.get("readings") or [])]
    goal = [str(g) for g in s.get("goal") or status.get("goal") or []]
    reached = set(map(str, s.get("reached") or status.get("reached") or []))
    marks = [(("✔ reached" if g in reached else "✘ missed"), g) for g in goal]
    parts.append(f"<h3>Goal states ({len(reached)}/{len(goal)} reached)</h3>")
    missed = [m for m in marks if m[0] != "✔ reached"]
    if len(marks) > FOLD_GOALS:  # a large cell: what was missed in view, the rest folded
        if missed:
            parts.append(table(("", "goal state"), missed, "goal"))
        rest = [m for m in marks if m[0] == "✔ reached"]
        parts.append(
            f"<details><summary>{len(rest)} goal states reached (show them)</summary>"
            f"{table(('', 'goal state'), rest, 'goal-reached')}</details>"
        )
    else:
        parts.append(
            table(("", "goal state"), marks, "goal") if marks else missing("No goal: no plan.")
        )
    side = [f for f in status.get("status") or [] if f not in set(goal)]
    if side:
        parts.append(
            "<h3>Other changes (side effects)</h3><ul>"
            + "".join(f"<li>{esc(f)}</li>" for f in side)
            + "</ul>"
        )
    timings = s.get("timings_s") or {}
    parts.append("<h3>Timings</h3>")
    total = [("total", f"{sum(timings.values()):.3f}")] if timings else []
    parts.append(
        table(("stage", "seconds"), [*((k, f"{v:.3f}") for k, v in timings.items()), *total])
        if timings
        else missing("No timings.")
    )
    parts.append("<h3>LLM calls and tokens</h3>" + _usage(s.get("llm_usage") or {}))
    return section("outcome", "Outcome", "\n".join(parts))


def _usage(usage: dict[str, Any]) -> str:
    if not usage:
        return missing("No LLM calls (no model was configured: the offline paths ran).")
    keys = ("calls", "prompt_tokens", "completion_tokens", "cached")
    rows = [[stage, *(u.get(k, 0) for k in keys)] for stage, u in usage.items()]
    rows.append(["total", *(sum(int(u.get(k, 0)) for u in usage.values()) for k in keys)])
    return table(("stage", "calls", "prompt tokens", "completion tokens", "cached"), rows, "usage")
