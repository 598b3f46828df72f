"""`imr-dependency`: the paper's "w/ dependency" ablation (Table II). imr's planner
decomposes, allocates and writes Q; then, instead of the disjunctive graph and a solver,
the model writes the dependencies between operations (one call, general rules, no
repair). That dependency graph is scheduled as given, each operation as soon as all its
dependencies have finished, with the planner's robots; the checker judges the result.
Programs come from imr's tree-guided generator.
"""

from __future__ import annotations

from dataclasses import dataclass

from imr.bench.dataset import BenchTask
from imr.bench.methods.base import MethodRun
from imr.bench.methods.imr_order import imr_plan, imr_plan_prompt
from imr.bench.methods.staged import (
    PROMPTS,
    DependencyAnswer,
    StageError,
    StagePrompt,
    ask,
    dependency_cycle,
    dependency_map,
    dependency_schedule,
    follow,
    messages,
    pending,
    plan_json,
    program_prompt,
    require_llm,
    scene_json,
)
from imr.llm import LLM, Message
from imr.llm.prompts import render_prompt
from imr.scene.models import Scene


def dependency_messages(scene: Scene, instruction: str, plan: str) -> list[Message]:
    return messages(
        render_prompt(PROMPTS, "imr_dependency_system"),
        render_prompt(PROMPTS, "imr_dependency_user", scene=scene_json(scene),
                      instruction=instruction, plan=plan),
    )  # fmt: skip


@dataclass(frozen=True)
class ImrDependency:
    name: str = "imr-dependency"
    uses_llm: bool = True
    generator: str = "llm"

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        llm = require_llm(llm, self.name)
        run = MethodRun()
        try:
            plan = imr_plan(llm, scene, task.instruction)
            run.plan, run.allocation = plan, dict(plan.robot_of)
            prompt = dependency_messages(scene, task.instruction, plan_json(plan))
            answer = ask(llm, "dependencies", prompt, DependencyAnswer)
            after = dependency_map("dependencies", plan.operations, answer.dependencies)
        except StageError as exc:
            run.failure = str(exc)
            return run
        run.details["dependencies"] = after
        cycle = dependency_cycle(after)
        if cycle is not None:  # no schedule follows from it
            run.details["violation"] = f"the dependency graph has a cycle: {cycle}"
            run.failure = f"schedule: {run.details['violation']}"
            return run
        return follow(run, scene, plan, dependency_schedule(plan, after), llm, self.generator)

    def prompts(self, scene: Scene, instruction: str) -> list[StagePrompt]:
        later = pending("the plan the plan stage answered (operations, robots, Q)")
        return [
            imr_plan_prompt(scene, instruction),
            StagePrompt("dependencies", dependency_messages(scene, instruction, later), "plan"),
            program_prompt(self.generator, scene, "dependencies"),
        ]
