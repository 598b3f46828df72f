"""`imr-order`: the paper's "w/ order" ablation (Table II). imr's planner (general rules
and chain of thought, with validation and repair) decomposes and allocates and writes each
workpiece's sequence Q; then, instead of the disjunctive graph and a solver, the model
writes the execution order directly (one call, general rules, no repair). The order
becomes the schedule the checker judges; programs come from imr's tree-guided generator.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

from imr.bench.dataset import BenchTask
from imr.bench.methods.base import MethodRun
from imr.bench.methods.staged import (
    PROMPTS,
    OrderAnswer,
    StageError,
    StagePrompt,
    ask,
    follow,
    messages,
    order_schedule,
    pending,
    plan_json,
    program_prompt,
    require_llm,
    scene_json,
)
from imr.errors import ImrError
from imr.llm import LLM, Message
from imr.llm.prompts import render_prompt
from imr.plan.models import TaskPlan
from imr.planners.imr import ImrPlanner
from imr.scene.models import Scene


def order_messages(scene: Scene, instruction: str, plan: str) -> list[Message]:
    return messages(
        render_prompt(PROMPTS, "imr_order_system"),
        render_prompt(PROMPTS, "imr_order_user", scene=scene_json(scene),
                      instruction=instruction, plan=plan),
    )  # fmt: skip


def imr_plan(llm: LLM, scene: Scene, instruction: str) -> TaskPlan:
    """imr's own planning stage; `StageError("plan", ...)` when it gives up."""
    try:
        return ImrPlanner(llm).plan(scene, instruction).plan
    except ImrError as exc:
        raise StageError("plan", str(exc)) from None


def imr_plan_prompt(scene: Scene, instruction: str) -> StagePrompt:
    planner = ImrPlanner(cast(LLM, None))  # messages() never calls the model
    return StagePrompt("plan", planner.messages(scene, instruction))


@dataclass(frozen=True)
class ImrOrder:
    name: str = "imr-order"
    uses_llm: bool = True
    generator: str = "llm"

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        llm = require_llm(llm, self.name)
        run = MethodRun()
        try:
            plan = imr_plan(llm, scene, task.instruction)
            run.plan, run.allocation = plan, dict(plan.robot_of)
            prompt = order_messages(scene, task.instruction, plan_json(plan))
            order = ask(llm, "order", prompt, OrderAnswer).order
        except StageError as exc:
            run.failure = str(exc)
            return run
        run.details["order"] = order
        return follow(run, scene, plan, order_schedule(plan, order), llm, self.generator)

    def prompts(self, scene: Scene, instruction: str) -> list[StagePrompt]:
        later = pending("the plan the plan stage answered (operations, robots, Q)")
        return [
            imr_plan_prompt(scene, instruction),
            StagePrompt("order", order_messages(scene, instruction, later), "plan"),
            program_prompt(self.generator, scene, "order"),
        ]
