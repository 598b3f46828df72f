"""A program P = (P_C, P_W, P_E) of Section III-B as a model.

P_E: execution functions, each the composed snippets of one branch of the process tree;
P_W: one wrapper per operation, calling the execution function of its branch;
P_C: the function calls, the entry points the executor runs in the schedule's order.
"""

from __future__ import annotations

from pydantic import Field

from imr.scene.models import Strict

#: Wrapper parameters, as in the paper's figure.
WRAPPER_PARAMS = ("operation_type", "workpiece", "machine_1", "machine_2", "robot")
#: How an execution function's parameter is fed from the wrapper's.
FROM_WRAPPER = {"workpiece_name": "workpiece", "workpiece": "workpiece", "machine_1": "machine_1",
                "machine_2": "machine_2", "robot": "robot"}  # fmt: skip
TYPE_LABEL = {"transport": "Transport", "polish": "Polish", "weld": "Weld", "bevel": "Bevel",
              "assemble": "Assemble"}  # fmt: skip


class Segment(Strict):
    """The code of one tree node inside an execution function (node None: free code)."""

    node: int | None = None
    description: str = ""
    code: str


class ExecutionFunction(Strict):
    name: str
    params: list[str]
    path: list[int] = Field(default_factory=list, description="Node indices, Start to End.")
    segments: list[Segment]


class WrapperFunction(Strict):
    name: str
    target: str = Field(description="The execution function it calls.")
    arguments: list[str] = Field(description="Wrapper parameters passed on, in order.")


class FunctionCall(Strict):
    function: str
    operation_type: str
    workpiece: str
    machine_1: str
    machine_2: str | None
    robot: str

    @property
    def args(self) -> tuple[str | None, ...]:
        return (self.operation_type, self.workpiece, self.machine_1, self.machine_2, self.robot)


class Program(Strict):
    execution_functions: list[ExecutionFunction]
    wrappers: list[WrapperFunction]
    calls: list[FunctionCall]
