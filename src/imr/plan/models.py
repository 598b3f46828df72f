"""The task plan H = (O, A, Q) of Section III-B.

Allocations and precedences are lists of small objects rather than JSON maps so that the
same schema works as a structured-output target for language models.
"""

from __future__ import annotations

from functools import cached_property
from typing import Annotated, Literal

from pydantic import Field, model_validator

from imr.scene.models import Id, Strict
from imr.scene.vocabulary import OperationType


class Operation(Strict):
    """One operation O: a type, a workpiece, machine 1 and (transport only) machine 2."""

    id: Id
    type: OperationType
    workpiece: Id
    machine_1: Id = Field(description="Where it happens; for transport, where it picks from.")
    machine_2: Id | None = Field(
        default=None, description="Transport only: where the workpiece is placed."
    )
    duration: int = Field(
        default=1,
        ge=1,
        le=10**9,
        description="Duration in the plan's time unit (steps, or seconds for a timed cell); "
        "left out, a timed scene gives it.",
    )
    durations: dict[Id, Annotated[int, Field(ge=1, le=10**9)]] = Field(
        default_factory=dict,
        description="Transports: each capable robot's own duration where they differ "
        "(a faster robot finishes sooner); `duration` is then the shortest.",
    )

    @model_validator(mode="after")
    def _machine_2_only_for_transport(self) -> Operation:
        if self.type is OperationType.TRANSPORT and self.machine_2 is None:
            raise ValueError("a transport needs machine_2 (where it places the workpiece)")
        if self.type is not OperationType.TRANSPORT and self.machine_2 is not None:
            raise ValueError(f"machine_2 is for transports only, not {self.type.value}")
        if self.machine_2 is not None and self.machine_2 == self.machine_1:
            raise ValueError("a transport must go to another machine (machine_2 == machine_1)")
        return self

    @property
    def machines(self) -> tuple[str, ...]:
        """Every machine the operation touches."""
        return (self.machine_1,) if self.machine_2 is None else (self.machine_1, self.machine_2)


class Allocation(Strict):
    """{O, R}: operation `operation` is done by robot `robot`."""

    operation: Id
    robot: Id


class Precedence(Strict):
    """{W, [O_j, O_k, ...]}: the order in which workpiece `workpiece` is processed."""

    workpiece: Id
    operations: list[Id] = Field(min_length=1)


class TaskPlan(Strict):
    """H = (O, A, Q). Operation order in O breaks FIFO ties."""

    operations: list[Operation] = Field(min_length=1)
    allocations: list[Allocation] = Field(default_factory=list)
    precedence: list[Precedence] = Field(default_factory=list)
    time_unit: Literal["step", "s"] = Field(
        default="step", description="What the durations count: unit steps or seconds."
    )

    @cached_property
    def operations_by_id(self) -> dict[str, Operation]:
        return {op.id: op for op in self.operations}

    def operations_of(self, workpiece: str) -> list[Operation]:
        """The operations of `workpiece` in its precedence (in plan order if it has none)."""
        by_id = self.operations_by_id
        for entry in self.precedence:
            if entry.workpiece == workpiece:
                return [by_id[o] for o in entry.operations if o in by_id]
        return [op for op in self.operations if op.workpiece == workpiece]

    @cached_property
    def robot_of(self) -> dict[str, str]:
        """Operation id -> allocated robot id."""
        return {a.operation: a.robot for a in self.allocations}
