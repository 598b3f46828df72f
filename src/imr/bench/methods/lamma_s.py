"""`lamma-s`: LaMMA-P (Zhang et al.) adapted to the industrial scene format, with
SMART-LLM's program generation, as the IMR-LLM paper runs it (Section V-B).

Stages, each one call with few-shot examples (`fewshot/`) and no repair:

1. decompose: from the whole scene (robots included) and the task, the operations and a
   robot for each, together.
2. order: given those operations and robots, the execution order, steps of operations run
   in parallel. Coming after allocation, it can account for the robots; it is still the
   model that writes the schedule.
3. program: as in `smart-llm` ("llm-examples": examples E, no process tree). `lamma-o` is
   the same with programs under the process tree.

The order becomes the schedule, which the checker judges; Q is taken from the order.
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
    OrderAnswer,
    StageError,
    StagePrompt,
    allocation_data,
    ask,
    device_rules,
    follow,
    messages,
    operation_data,
    order_schedule,
    order_starts,
    pending,
    program_prompt,
    require_llm,
    scene_json,
    with_timing,
)
from imr.llm import LLM, Message
from imr.llm.prompts import render_prompt
from imr.plan.models import Allocation, Operation, TaskPlan
from imr.scene.models import Scene, Strict


class AllocatedOperations(Strict):
    reasoning: str = Field(default="", description="Step-by-step reasoning, written first.")
    operations: list[Operation] = Field(min_length=1)
    allocations: list[Allocation]


def _plan_json(operations: list[Operation], allocations: list[Allocation]) -> str:
    return json.dumps(
        {"operations": operation_data(operations), "allocations": allocation_data(allocations)}
    )


def _decompose_example(i: int, e: FewShotExample) -> str:
    answer = {"reasoning": e.reasoning.decompose_allocate,
              "operations": operation_data(e.operations),
              "allocations": allocation_data(e.allocations)}  # fmt: skip
    return (
        f"Example {i}\nTask: {e.instruction}\nScene (JSON):\n{scene_json(e.scene)}\n"
        f"Answer:\n{json.dumps(answer)}"
    )


def _order_example(i: int, e: FewShotExample) -> str:
    answer = {"reasoning": e.reasoning.order, "order": e.order}
    return (
        f"Example {i}\nTask: {e.instruction}\nScene (JSON):\n{scene_json(e.scene)}\n"
        f"Operations and their robots (JSON):\n{_plan_json(e.operations, e.allocations)}\n"
        f"Answer:\n{json.dumps(answer)}"
    )


def decompose_messages(scene: Scene, instruction: str) -> list[Message]:
    examples = "\n\n".join(_decompose_example(i + 1, e) for i, e in enumerate(load_fewshot()))
    return messages(
        render_prompt(PROMPTS, "lamma_decompose_system", devices=device_rules()),
        render_prompt(PROMPTS, "lamma_decompose_user", examples=examples,
                      instruction=instruction, scene=scene_json(scene)),
    )  # fmt: skip


def order_messages(scene: Scene, instruction: str, plan: str) -> list[Message]:
    examples = "\n\n".join(_order_example(i + 1, e) for i, e in enumerate(load_fewshot()))
    return messages(
        render_prompt(PROMPTS, "lamma_sequence_system"),
        render_prompt(PROMPTS, "lamma_sequence_user", examples=examples,
                      instruction=instruction, scene=scene_json(scene), plan=plan),
    )  # fmt: skip


@dataclass(frozen=True)
class LammaP:
    name: str = "lamma-s"
    generator: str = "llm-examples"
    uses_llm: bool = True

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        llm = require_llm(llm, self.name)
        run = MethodRun()
        try:
            prompt = decompose_messages(scene, task.instruction)
            drafted = ask(llm, "decompose", prompt, AllocatedOperations)
            ops, allocations = drafted.operations, drafted.allocations
            run.plan = TaskPlan(operations=ops, allocations=allocations)
            run.allocation = {a.operation: a.robot for a in allocations}
            prompt = order_messages(scene, task.instruction, _plan_json(ops, allocations))
            order = ask(llm, "order", prompt, OrderAnswer).order
        except StageError as exc:
            run.failure = str(exc)
            return run
        run.details["order"] = order
        plan = with_timing(ops, allocations, order_starts(order))
        return follow(run, scene, plan, order_schedule(plan, order), llm, self.generator)

    def prompts(self, scene: Scene, instruction: str) -> list[StagePrompt]:
        later = pending("the operations and robots the decompose stage answered")
        return [
            StagePrompt("decompose", decompose_messages(scene, instruction)),
            StagePrompt("order", order_messages(scene, instruction, later), "decompose"),
            program_prompt(self.generator, scene, "order"),
        ]


LAMMA_S = LammaP()
