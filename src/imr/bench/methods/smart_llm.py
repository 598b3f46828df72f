"""`smart-llm`: SMART-LLM (Kannan et al.) adapted to the industrial scene format, as the
IMR-LLM paper runs it (Section V-B).

Stages, each one call with few-shot examples (`fewshot/`) and no repair:

1. decompose: from the cell's machines and workpieces (no robots) and the task, the
   operations and their execution order, steps of operations run in parallel. The order
   is fixed here, before any robot is known.
2. allocate: given the operations, that order, and the robots' skills (devices and
   workspaces), a robot for each operation.
3. program: few-shot program generation from specific examples (imr's program examples
   E, no process tree), through imr's "llm-examples" generator.

The order becomes the schedule (robots from stage 2), which the checker judges: two
operations of one robot in one step, a full machine, an operation before its workpiece's
previous one all make it infeasible. Q is taken from the order (see `staged`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from pydantic import Field

from imr.bench.dataset import BenchTask
from imr.bench.methods.base import MethodRun
from imr.bench.methods.fewshot import FewShotExample, load_fewshot
from imr.bench.methods.staged import (
    PROMPTS,
    StageError,
    StagePrompt,
    ask,
    cell_json,
    device_rules,
    follow,
    messages,
    operation_data,
    order_schedule,
    order_starts,
    pending,
    program_prompt,
    require_llm,
    robots_json,
    with_timing,
)
from imr.llm import LLM, Message
from imr.llm.prompts import render_prompt
from imr.plan.models import Allocation, Operation, TaskPlan
from imr.scene.models import Id, Scene, Strict


class Decomposition(Strict):
    reasoning: str = Field(default="", description="Step-by-step reasoning, written first.")
    operations: list[Operation] = Field(min_length=1)
    order: list[list[Id]] = Field(
        min_length=1,
        description="Steps in execution order; each lists the operations run in parallel.",
    )


class AllocationAnswer(Strict):
    reasoning: str = Field(default="", description="Step-by-step reasoning, written first.")
    allocations: list[Allocation]


def _decomposition_json(operations: list[Operation], order: list[list[str]]) -> str:
    return json.dumps({"operations": operation_data(operations), "order": order})


def _decompose_example(i: int, e: FewShotExample) -> str:
    answer = {"reasoning": e.reasoning.decompose, "operations": operation_data(e.operations),
              "order": e.order}  # fmt: skip
    return (
        f"Example {i}\nTask: {e.instruction}\nMachines and workpieces (JSON):\n"
        f"{cell_json(e.scene)}\nAnswer:\n{json.dumps(answer)}"
    )


def _allocate_example(i: int, e: FewShotExample) -> str:
    answer = {"reasoning": e.reasoning.allocate,
              "allocations": [a.model_dump(mode="json") for a in e.allocations]}  # fmt: skip
    return (
        f"Example {i}\nTask: {e.instruction}\nOperations and their order (JSON):\n"
        f"{_decomposition_json(e.operations, e.order)}\nRobots (JSON):\n"
        f"{robots_json(e.scene)}\nAnswer:\n{json.dumps(answer)}"
    )


def decompose_messages(scene: Scene, instruction: str) -> list[Message]:
    examples = "\n\n".join(_decompose_example(i + 1, e) for i, e in enumerate(load_fewshot()))
    return messages(
        render_prompt(PROMPTS, "smart_llm_decompose_system"),
        render_prompt(PROMPTS, "smart_llm_decompose_user", examples=examples,
                      instruction=instruction, cell=cell_json(scene)),
    )  # fmt: skip


def allocate_messages(scene: Scene, instruction: str, decomposition: str) -> list[Message]:
    examples = "\n\n".join(_allocate_example(i + 1, e) for i, e in enumerate(load_fewshot()))
    return messages(
        render_prompt(PROMPTS, "smart_llm_allocate_system", devices=device_rules()),
        render_prompt(PROMPTS, "smart_llm_allocate_user", examples=examples,
                      instruction=instruction, decomposition=decomposition,
                      robots=robots_json(scene)),
    )  # fmt: skip


@dataclass(frozen=True)
class SmartLLM:
    name: str = "smart-llm"
    uses_llm: bool = True
    generator: str = "llm-examples"

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        llm = require_llm(llm, self.name)
        run = MethodRun()
        try:
            dec = ask(llm, "decompose", decompose_messages(scene, task.instruction), Decomposition)
            run.plan, run.details["order"] = TaskPlan(operations=dec.operations), dec.order
            given = _decomposition_json(dec.operations, dec.order)
            prompt = allocate_messages(scene, task.instruction, given)
            allocations = ask(llm, "allocate", prompt, AllocationAnswer).allocations
        except StageError as exc:
            run.failure = str(exc)
            return run
        plan = with_timing(dec.operations, allocations, order_starts(dec.order))
        return follow(run, scene, plan, order_schedule(plan, dec.order), llm, self.generator)

    def prompts(self, scene: Scene, instruction: str) -> list[StagePrompt]:
        later = pending("the operations and order the decompose stage answered")
        return [
            StagePrompt("decompose", decompose_messages(scene, instruction)),
            StagePrompt("allocate", allocate_messages(scene, instruction, later), "decompose"),
            program_prompt(self.generator, scene, "allocate"),
        ]
