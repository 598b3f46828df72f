"""The host side of execution: check the program, hand scene, operations and program to
a sandbox process, and read back its `ExecutionResult` (`imr.execution` re-exports it)."""

from __future__ import annotations

import time
from typing import Any

from pydantic import ValidationError

from imr.errors import UserError
from imr.execution.result import (
    ErrorKind,
    ExecutionError,
    ExecutionResult,
)
from imr.graph.schedule_graph import ScheduleGraph
from imr.sandbox import Limits, Warm, check_program, run_job
from imr.scene.models import Scene
from imr.simulator.faults import FaultPlan
from imr.skills import SKILLS

#: What the executor does after a fault (see `execute`).
ON_FAULT = ("continue", "stop")


def _operations(f: ScheduleGraph) -> list[dict[str, Any]]:
    start = f.earliest_starts()
    robots = f.schedule.allocation
    return [
        {
            "id": n.id,
            "index": n.index,
            "type": n.type,
            "workpiece": n.workpiece,
            "machine_1": n.machine_1,
            "machine_2": n.machine_2,
            "robot": robots.get(n.id) or n.robot or "",
            "start": start[n.id],
            "end": start[n.id] + n.duration_on(robots.get(n.id) or n.robot),
            "after": f.operation_predecessors(n.id),
        }
        for n in f.graph.nodes
    ]


def execute(
    scene: Scene,
    f: ScheduleGraph | None,
    program: str,
    limits: Limits | None = None,
    faults: FaultPlan | None = None,
    on_fault: str = "continue",
    start: dict[str, Any] | None = None,
    warm: Warm | None = None,
) -> ExecutionResult:
    """Run `program` for the operations of F in `scene`; never raises for program faults.

    `faults`: skill calls to fail on purpose; `on_fault`: after a fault, let operations
    that do not depend on it run on ("continue") or start nothing more ("stop"); `start`:
    the recorded state to start from and the parts to put down first (a resume); `warm`:
    a sandbox process started ahead (`imr.sandbox.Warm`). F may be None when nothing is
    left to run but the put-downs."""
    began = time.perf_counter()
    operations = 0 if f is None else len(f.graph.nodes)
    violations = check_program(program, SKILLS, operations)
    if violations:
        first = violations[0]
        error = ExecutionError(kind=ErrorKind.STATIC, line=first.line, message=first.message)
        return ExecutionResult(executable=False, error=error, wall_time=time.perf_counter() - began)
    if on_fault not in ON_FAULT:
        raise UserError(f"on-fault policy {on_fault!r}: choose one of {', '.join(ON_FAULT)}")
    job: dict[str, Any] = {
        "scene": scene.model_dump(mode="json"),
        "operations": [] if f is None else _operations(f),
        "program": program,
    }
    if faults is not None and faults.active:
        job |= {"faults": faults.to_json(), "on_fault": on_fault}
    if start:
        job["start"] = start
    raw = run_job(job, limits or Limits.for_plan(operations), warm)
    try:
        result = ExecutionResult.model_validate(raw)
    except ValidationError as exc:
        message = f"the sandbox returned a malformed result ({exc.error_count()} problems)"
        result = ExecutionResult(
            executable=False, error=ExecutionError(kind=ErrorKind.SANDBOX, message=message)
        )
    return result.model_copy(update={"wall_time": time.perf_counter() - began})
