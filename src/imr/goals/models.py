"""The goal specification: what must become true of each workpiece, and nothing about how.

A goal says, per workpiece, which processes it must receive (in order, optionally on a
named machine), where it must end, that it must not be moved, and what it is welded or
assembled onto. Transports, intermediate machines, robots and the order across
workpieces are not part of it: `imr.goals.compile` derives them from the scene. This is
the interface between understanding an instruction (a planner, a model, a person writing
goals.json) and carrying it out.

A workpiece left out of the spec has no requirement: it is moved only when another goal
needs it (the base a part is welded onto is brought to the welding table).
"""

from __future__ import annotations

from typing import Any

from pydantic import Field, field_validator, model_validator

from imr.scene.models import Id, Strict
from imr.scene.vocabulary import OperationType


class ProcessGoal(Strict):
    """One process a workpiece must receive: polish, weld, bevel or assemble."""

    type: OperationType = Field(description="polish, weld, bevel or assemble.")
    machine: Id | None = Field(
        default=None,
        description="The machine it must happen on; null lets imr choose a machine that hosts it.",
    )

    @field_validator("type")
    @classmethod
    def _not_transport(cls, value: OperationType) -> OperationType:
        if value is OperationType.TRANSPORT:
            raise ValueError(
                "transport is not a process: say where the workpiece must end with 'destination'"
            )
        return value


class WorkpieceGoal(Strict):
    """What must hold for one workpiece at the end."""

    workpiece: Id = Field(description="The workpiece this goal is about.")
    processes: list[ProcessGoal] = Field(
        default_factory=list, description="Processes it must receive, in this order."
    )
    destination: Id | None = Field(
        default=None,
        description="The machine it must end on; null: wherever its processes leave it.",
    )
    stays: bool = Field(
        default=False,
        description="It must not be moved: processes happen where it is.",
    )
    onto: Id | None = Field(
        default=None,
        description="For weld or assemble: the workpiece it is joined onto (the scene's "
        "assemble_onto).",
    )

    @field_validator("processes", mode="before")
    @classmethod
    def _bare_names(cls, value: Any) -> Any:
        """`"processes": ["polish"]` is short for `[{"type": "polish"}]`."""
        if isinstance(value, list):
            return [{"type": v} if isinstance(v, str) else v for v in value]
        return value

    @model_validator(mode="after")
    def _consistent(self) -> WorkpieceGoal:
        kinds = [p.type for p in self.processes]
        twice = sorted({k.value for k in kinds if kinds.count(k) > 1})
        if twice:
            raise ValueError(f"{', '.join(twice)} is listed more than once; list it once")
        joins = {OperationType.WELD, OperationType.ASSEMBLE}
        if self.onto is not None and not joins.intersection(kinds):
            raise ValueError("'onto' needs a weld or assemble process in 'processes'")
        return self

    @property
    def empty(self) -> bool:
        return not (self.processes or self.destination or self.stays)


class GoalSpec(Strict):
    """The goals of a task: one entry per workpiece that has any."""

    goals: list[WorkpieceGoal] = Field(
        min_length=1, description="One entry per workpiece with a goal."
    )

    def of(self, workpiece: str) -> WorkpieceGoal | None:
        return next((g for g in self.goals if g.workpiece == workpiece), None)

    def changed(self) -> GoalSpec:
        """Only the goals that ask for something (a part left out stays anyway)."""
        kept = [g for g in self.goals if g.processes or g.destination]
        return GoalSpec(goals=kept) if kept else self
