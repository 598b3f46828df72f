"""The cell's state after each step, for the report's step slider: where each workpiece
is, what each robot holds, what has been processed.

From trace.json when the program ran (its grasps, places and processing skills, in the
order they happened), otherwise from the schedule and the plan's effects (each transport
moves its workpiece when it ends, each processing operation adds its state).
"""

from __future__ import annotations

import re
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

from imr.graph.schedules import Slot
from imr.report.load import RunFiles
from imr.scene.vocabulary import RESULT_STATE, OperationType, ProcessState

ROBOT = "robot:"
_QUOTED = r"""(?:'(?P<sq>(?:[^'\\]|\\.)*)'|"(?P<dq>(?:[^"\\]|\\.)*)")"""
_GRASP = re.compile(rf"^\S+ grasps (?P<wp>.+?) on {_QUOTED}$")
_PLACE = re.compile(rf"^\S+ places (?P<wp>.+?) on {_QUOTED}$")
_STATES = "|".join(s.value for s in ProcessState)
_DONE = re.compile(rf"^(?P<wp>.+?) (?P<state>{_STATES}) on {_QUOTED}$")
PROCESSING_SKILLS = frozenset(
    {"polish_along", "weld_along_seam", "bevel_along_edge", "insert_part"}
)


@dataclass
class StepState:
    step: int  # 0: the start; k: after step k
    location: dict[str, str]  # workpiece -> machine id, or "robot:<id>" while held
    states: dict[str, list[str]]  # workpiece -> process states, in the order gained
    holding: dict[str, str | None]  # robot -> workpiece
    running: list[str] = field(default_factory=list)  # operations that ran in this step
    events: list[str] = field(default_factory=list)  # what happened, in words
    reached: bool = True  # False where the program stopped before this step ended
    failed: bool = False  # the program failed in this step
    changed: set[str] = field(default_factory=set)  # workpieces moved or processed in it

    def copy(self, step: int) -> StepState:
        """The next state: the maps are copied flat (their lists are replaced, never
        changed in place), so a step costs little even with a thousand workpieces."""
        return StepState(step, dict(self.location), dict(self.states), dict(self.holding))


def _machine(m: re.Match[str]) -> str:
    return m.group("sq") if m.group("sq") is not None else m.group("dq")


def _apply(state: StepState, entry: dict[str, Any]) -> None:
    skill, detail = str(entry.get("skill", "")), str(entry.get("detail", ""))
    robot = entry.get("robot")
    if skill == "control_device" and (m := _GRASP.match(detail)):
        wp = m.group("wp")
        if wp in state.location:
            state.location[wp] = f"{ROBOT}{robot}"
            state.changed.add(wp)
            if robot in state.holding:
                state.holding[str(robot)] = wp
    elif skill == "control_device" and (m := _PLACE.match(detail)):
        wp = m.group("wp")
        if wp in state.location:
            state.location[wp] = _machine(m)
            state.changed.add(wp)
            for r, held in state.holding.items():
                if held == wp:
                    state.holding[r] = None
    elif skill in PROCESSING_SKILLS and (m := _DONE.match(detail)):
        wp = m.group("wp")
        if wp in state.states and m.group("state") not in state.states[wp]:
            state.states[wp] = [*state.states[wp], m.group("state")]
            state.changed.add(wp)


def _event(entry: dict[str, Any]) -> str:
    who = " · ".join(str(entry[k]) for k in ("robot", "operation") if entry.get(k))
    return f"{who}: {entry.get('skill')}: {entry.get('detail')}"


def _initial(files: RunFiles) -> StepState:
    assert files.scene is not None
    scene = files.scene
    return StepState(
        0,
        {w.id: scene.initial_location.get(w.id, "") for w in scene.workpieces},
        {w.id: [s.value for s in w.states] for w in scene.workpieces},
        {r.id: None for r in scene.robots},
    )


_INTERESTING = frozenset({"control_device", *PROCESSING_SKILLS})


def step_states(files: RunFiles) -> list[StepState]:
    """One state per step boundary, from the start (step 0) to the last step; in a timed
    run, one per instant where something happens (the rest would repeat the one before)."""
    if files.scene is None:
        return []
    slots = files.slots
    trace = files.trace
    error = (files.status or {}).get("error") or {}
    fail_step = error.get("step") if isinstance(error, dict) else None
    last_traced = max((int(e.get("step", 0)) for e in trace or []), default=0)
    horizon = max(files.makespan, last_traced)
    if fail_step is None and error and trace is not None:
        fail_step = max(last_traced, 1)
    entries: dict[int, list[dict[str, Any]]] = defaultdict(list)
    for e in trace or []:
        entries[int(e.get("step", 0))].append(e)
    starting: dict[int, list[str]] = defaultdict(list)
    ending: dict[int, list[Slot]] = defaultdict(list)
    for slot in slots:
        starting[slot.start].append(slot.op)
        ending[slot.end].append(slot)
    order = {s.op: i for i, s in enumerate(slots)}
    current = _initial(files)
    out = [current]
    ops = files.operations
    running: set[str] = set()
    previous = 0
    for k in _instants(files, horizon, entries, fail_step):
        current = current.copy(k)
        for t in range(previous, k):  # running in step k: started by k - 1, ends after it
            running |= set(starting.get(t, ()))
            running -= {s.op for s in ending.get(t, ())}
        current.running = sorted(running, key=lambda op: order[op])
        for t in range(previous + 1, k + 1):
            if trace is not None:
                for entry in entries.get(t, ()):
                    _apply(current, entry)
                    if entry.get("skill") in _INTERESTING:
                        current.events.append(_event(entry))
            else:
                for slot in ending.get(t, ()):
                    _effect(current, ops.get(slot.op) or {})
        if isinstance(fail_step, int):
            current.failed = k == fail_step
            current.reached = k < fail_step
        out.append(current)
        previous = k
    return out


def _instants(
    files: RunFiles, horizon: int, entries: dict[int, list[dict[str, Any]]], fail: object
) -> list[int]:
    """Every step of a unit-step run; in a timed run, the events, the traced instants,
    the failure and the end."""
    if not files.seconds:
        return list(range(1, horizon + 1))
    times = {*files.events, *entries, horizon} | ({fail} if isinstance(fail, int) else set())
    return sorted(t for t in times if isinstance(t, int) and 1 <= t <= horizon)


def _effect(state: StepState, op: dict[str, Any]) -> None:
    wp, kind = str(op.get("workpiece")), str(op.get("type"))
    if wp not in state.location:
        return
    if kind == OperationType.TRANSPORT.value and op.get("machine_2"):
        state.location[wp] = str(op["machine_2"])
        state.changed.add(wp)
        state.events.append(f"{op.get('id')}: {wp} to {op['machine_2']}")
        return
    try:
        gained = RESULT_STATE[OperationType(kind)].value
    except (ValueError, KeyError):
        return
    if gained not in state.states[wp]:
        state.states[wp] = [*state.states[wp], gained]
        state.changed.add(wp)
    state.events.append(f"{op.get('id')}: {wp} {gained}")


def source_of(files: RunFiles) -> str:
    if files.trace is not None:
        return "the simulated execution (trace.json)"
    return "the schedule and the plan's effects (the program did not run)"
