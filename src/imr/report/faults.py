"""The report's section on faults: the fault that stopped this run, the safe stop and the
state it left (fault.json), and, for a resumed run, what it resumed from and how
(resume.json). Together with the plan section below it, one page shows the fault, the
stop and the resumed plan."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from imr.report.htmlkit import esc, facts, section, table


def _read(path: Path) -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):  # unreadable, not text, not JSON
        return None
    return data if isinstance(data, dict) else None


def has_fault_section(root: Path) -> bool:
    return (root / "fault.json").exists() or (root / "resume.json").exists()


def fault_section(root: Path) -> str:
    parts: list[str] = []
    resumed = _read(root / "resume.json")
    if resumed is not None:
        parts.append("<h3>Resumed after a fault</h3>" + _resumed(resumed))
    stop = _read(root / "fault.json")
    if stop is not None:
        parts.append("<h3>This run stopped on a fault</h3>" + _stop(stop))
    return section("faults", "Fault and resume", "\n".join(parts))


def _resumed(r: dict[str, Any]) -> str:
    unmet = r.get("original_goal_unmet") or []
    rows = [
        ("the fault", r.get("previous_fault", "?")),
        ("completed before it", ", ".join(r.get("previous_completed") or []) or "none"),
        ("interrupted", r.get("previous_interrupted") or "none"),
        ("not started then", ", ".join(r.get("previous_skipped") or []) or "none"),
        ("put down first", "; ".join(r.get("notes") or []) or "nothing was left in a gripper"),
        ("out of reach", "; ".join(r.get("unreachable") or []) or "nothing"),
        ("original goal", "reached" if not unmet else "not reached: " + "; ".join(unmet)),
    ]
    if r.get("nothing_left"):
        rows.append(("resumed plan", "none needed: every reachable goal already held"))
    else:
        rows.append(("resumed plan", "the Plan section below: only what remained"))
    return facts(rows)


def _stop(s: dict[str, Any]) -> str:
    fault = s.get("fault") or {}
    rows = [
        ("fault", f"{fault.get('kind', '?')} in {fault.get('operation')} "
                  f"({fault.get('skill')}, {fault.get('robot')}) at step {fault.get('step')}"),
        ("what happened", fault.get("message", "")),
        ("policy", "independent operations ran on" if s.get("policy") == "continue"
                   else "nothing more was started"),
        ("completed", ", ".join(s.get("completed") or []) or "none"),
        ("interrupted", s.get("interrupted") or "none"),
        ("not started", ", ".join(s.get("skipped") or []) or "none"),
    ]  # fmt: skip
    state = s.get("state") or {}
    parts = [facts(rows), "<h4>Where everything is</h4>"]
    wps = [
        (wid, w.get("location", "?"), ", ".join(w.get("states") or []) or "-")
        for wid, w in (state.get("workpieces") or {}).items()
    ]
    parts.append(table(("workpiece", "where", "states"), wps))
    robots = [
        (
            rid,
            r.get("place", "?"),
            r.get("holding") or "-",
            ", ".join(r.get("devices_on") or []) or "-",
        )
        for rid, r in (state.get("robots") or {}).items()
    ]
    parts.append(table(("robot", "at", "holds", "devices on"), robots))
    parts.append(f"<p>Finish the job with <code>imr resume {esc(root_hint())}</code>.</p>")
    return "\n".join(parts)


def root_hint() -> str:
    return "RUN_DIR --out NEW_DIR"
