"""The options that inject faults (`imr run`, `imr resume`) and the lines that report a
safe stop, shared so both commands say it the same way."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from imr.cli.core import out
from imr.execution import ON_FAULT, StopRecord
from imr.simulator.faults import DROPPED, FaultPlan, parse_fault
from imr.skills import SKILLS

FailOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--fail",
        help="Fail a skill call on purpose: OPERATION:SKILL[#N][:KIND], e.g. O4:detect_object "
        "(kinds: not_found, dropped, device_error, robot_stopped). Repeatable.",
    ),
]
FailRateOpt = Annotated[
    float, typer.Option(help="Fail each skill call with this probability (seeded).")
]
FailSeedOpt = Annotated[int, typer.Option(help="Seed of --fail-rate.")]
OnFaultOpt = Annotated[
    str,
    typer.Option(
        help="After a fault: 'continue' runs the operations that do not depend on it, "
        "'stop' starts nothing more."
    ),
]


def fault_plan(fail: list[str] | None, rate: float, seed: int) -> FaultPlan | None:
    plan = FaultPlan(tuple(parse_fault(s, SKILLS) for s in fail or ()), rate, seed)
    return plan if plan.active else None


def check_policy(policy: str) -> str:
    if policy not in ON_FAULT:
        raise typer.BadParameter(f"choose one of: {', '.join(ON_FAULT)}", param_hint="--on-fault")
    return policy


def place_words(location: str) -> str:
    if location.startswith("robot:"):
        return f"in the gripper of {location.removeprefix('robot:')}"
    if location == DROPPED:
        return "dropped, out of the cell"
    return f"on {location}"


def print_stop(stop: StopRecord, total: int, out_dir: Path | None) -> None:
    """The fault, the safe stop and the state it left, in a few lines."""
    out.print(f"fault: {stop.fault.sentence()}", markup=False)
    held = ", ".join(stop.skipped) or "none"
    out.print(
        f"stopped safely ({stop.policy}): {len(stop.completed)} of {total} operations "
        f"completed, {stop.interrupted} interrupted, not started: {held}",
        markup=False,
    )
    for wid, w in stop.state["workpieces"].items():
        states = ", ".join(w["states"]) or "no process yet"
        out.print(f"  {wid}: {place_words(w['location'])} ({states})", markup=False)
    for rid, r in stop.state["robots"].items():
        if r.get("holding"):
            out.print(f"  {rid} holds {r['holding']} in its {r['gripper']}", markup=False)
    if out_dir is not None:
        out.print(f"finish the job with: imr resume {out_dir} --out {out_dir}-resumed")
