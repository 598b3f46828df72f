"""What running a program produced, validated on the way back from the sandbox."""

from __future__ import annotations

from enum import StrEnum
from typing import Any

from pydantic import BaseModel, ConfigDict, Field


class ErrorKind(StrEnum):
    STATIC = "static"  # rejected by the static check before running
    STRUCTURE = "structure"  # function calls do not match the plan's operations
    SKILL = "skill"  # a skill's precondition failed
    CONFLICT = "conflict"  # operations collided in a way the schedule should exclude
    RUNTIME = "runtime"  # the program's own Python error
    LIMIT = "limit"  # CPU time, memory, wall clock or recursion limit
    SANDBOX = "sandbox"  # the sandbox process failed for another reason


class ExecutionError(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    kind: ErrorKind
    message: str
    operation: str | None = None
    robot: str | None = None
    step: int | None = None
    skill: str | None = None
    line: int | None = None

    def sentence(self) -> str:
        """One line a person can act on: where, what, why."""
        where = [f"line {self.line}" if self.line else "", self.operation or "", self.skill or ""]
        prefix = ", ".join(w for w in where if w)
        return (
            f"{self.kind.value} error ({prefix}): {self.message}"
            if prefix
            else (f"{self.kind.value} error: {self.message}")
        )


class TraceEntry(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    step: int
    operation: str | None
    robot: str | None
    skill: str
    line: int | None
    detail: str


class FaultRecord(BaseModel):
    """A fault injected on purpose, where it struck."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    kind: str  # imr.simulator.faults.FaultKind
    operation: str
    skill: str
    step: int
    robot: str | None
    message: str
    operation_data: dict[str, Any] = Field(default_factory=dict)

    def sentence(self) -> str:
        return (
            f"{self.kind.replace('_', ' ')} at step {self.step}, {self.operation} "
            f"({self.skill}, {self.robot}): {self.message}"
        )


class StopRecord(BaseModel):
    """The safe stop after a fault: what completed, what was interrupted, what was held
    back, and the exact state of the cell (every part's place and states, every robot's
    place, gripper and devices) for `imr resume`."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    policy: str  # "continue": independent operations ran on; "stop": nothing more started
    fault: FaultRecord
    completed: list[str]
    interrupted: str
    skipped: list[str]
    state: dict[str, Any]


class ExecutionResult(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    executable: bool
    error: ExecutionError | None = None
    steps: int = 0
    trace: list[TraceEntry] = Field(default_factory=list)
    final_state: dict[str, Any] = Field(default_factory=dict)
    status: list[str] = Field(default_factory=list, description="Status(P), e.g. 'W1 is polished'")
    output: str = ""
    wall_time: float = 0.0
    stop: StopRecord | None = None
