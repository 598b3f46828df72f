"""Executing a program P in the simulated cell, following the schedule graph F.

`execute` is the only way imr runs a program: it checks the program statically, then
hands scene, operations and program to a sandbox process, which runs the engine
(`imr.execution.engine`) and returns an `ExecutionResult`.
"""

from __future__ import annotations

import time
from typing import Any

from pydantic import ValidationError

from imr.execution.result import ErrorKind, ExecutionError, ExecutionResult, TraceEntry
from imr.graph.schedule_graph import ScheduleGraph
from imr.sandbox import Limits, check_program, run_job
from imr.scene.models import Scene
from imr.skills import SKILLS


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
    scene: Scene, f: ScheduleGraph, program: str, limits: Limits | None = None
) -> ExecutionResult:
    """Run `program` for the operations of F in `scene`; never raises for program faults."""
    began = time.perf_counter()
    violations = check_program(program, SKILLS)
    if violations:
        first = violations[0]
        error = ExecutionError(kind=ErrorKind.STATIC, line=first.line, message=first.message)
        return ExecutionResult(executable=False, error=error, wall_time=time.perf_counter() - began)
    job = {
        "scene": scene.model_dump(mode="json"),
        "operations": _operations(f),
        "program": program,
    }
    raw = run_job(job, limits or Limits())
    try:
        result = ExecutionResult.model_validate(raw)
    except ValidationError as exc:
        message = f"the sandbox returned a malformed result ({exc.error_count()} problems)"
        result = ExecutionResult(
            executable=False, error=ExecutionError(kind=ErrorKind.SANDBOX, message=message)
        )
    return result.model_copy(update={"wall_time": time.perf_counter() - began})


__all__ = ["ErrorKind", "ExecutionError", "ExecutionResult", "Limits", "TraceEntry", "execute"]
