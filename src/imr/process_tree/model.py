"""The operation process tree T of Section IV-B, as a strict model and a JSON format.

Each node has a unique index, a type (an operation type, or "general" when shared by
several), a functional description, a machine-checkable condition and a snippet of skill
calls. `start` lists the nodes a path may begin with; a node's `next` lists where the path
may go on, and a node with no `next` ends the path. A path is chosen per operation by
following, at each step, the one child whose type fits the operation and whose condition
holds. `contract` names the parameters each operation type's execution function gets.
"""

from __future__ import annotations

from functools import cached_property
from typing import Literal

from pydantic import Field, field_validator

from imr.scene.models import Strict
from imr.scene.vocabulary import OperationType

GENERAL = "general"
NodeType = Literal["general", "transport", "polish", "weld", "bevel", "assemble"]

DEFAULT_CONTRACT: dict[str, list[str]] = {
    "transport": ["workpiece_name", "machine_1", "machine_2", "robot"],
    "polish": ["workpiece_name", "machine_1", "robot"],
    "weld": ["workpiece_name", "machine_1", "robot"],
    "bevel": ["workpiece_name", "machine_1", "robot"],
    "assemble": ["workpiece_name", "machine_1", "robot"],
}


class TreeNode(Strict):
    index: int = Field(ge=1)
    type: NodeType
    description: str = Field(min_length=1)
    condition: str = "always"
    snippet: str
    next: list[int] = Field(default_factory=list)

    @field_validator("snippet", mode="before")
    @classmethod
    def _lines(cls, value: object) -> object:
        """Snippets may be written as a list of lines, which reads better in JSON."""
        return "\n".join(value) if isinstance(value, list) else value

    def fits(self, op_type: str) -> bool:
        return self.type in (GENERAL, op_type)


class ProcessTree(Strict):
    name: str = ""
    description: str = ""
    contract: dict[OperationType, list[str]] = Field(
        default_factory=lambda: {OperationType(k): v for k, v in DEFAULT_CONTRACT.items()}
    )
    start: list[int] = Field(min_length=1)
    nodes: list[TreeNode] = Field(min_length=1)

    @cached_property
    def by_index(self) -> dict[int, TreeNode]:
        return {n.index: n for n in self.nodes}

    def parameters(self, op_type: str) -> list[str]:
        return self.contract.get(OperationType(op_type), DEFAULT_CONTRACT[op_type])
