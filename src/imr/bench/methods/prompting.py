"""The prompts a benchmark method sends for a task, stage by stage, for `imr bench prompt`.

For each stage, the first prompt (repairs come only after a wrong answer), with the scene
and instruction filled in; where a stage takes an earlier stage's answer, a placeholder
`[filled in at run time: ...]` marks it.
"""

from __future__ import annotations

from typing import Protocol, cast, runtime_checkable

from imr.bench.methods.base import BenchMethod
from imr.bench.methods.imr_order import imr_plan_prompt
from imr.bench.methods.pipelines import PipelineMethod
from imr.bench.methods.staged import StagePrompt, program_prompt
from imr.errors import UserError
from imr.llm import LLM
from imr.planners.goal import GoalPlanner
from imr.scene.models import Scene


def goal_plan_prompt(scene: Scene, instruction: str) -> StagePrompt:
    """The goal planner's question (under `auto`, asked only when symbolic refuses)."""
    planner = GoalPlanner(cast(LLM, None))  # messages() never calls the model
    return StagePrompt("plan", planner.messages(scene, instruction))


@runtime_checkable
class Prompted(Protocol):
    def prompts(self, scene: Scene, instruction: str) -> list[StagePrompt]: ...


def method_prompts(method: BenchMethod, scene: Scene, instruction: str) -> list[StagePrompt]:
    if isinstance(method, Prompted):
        return method.prompts(scene, instruction)
    if isinstance(method, PipelineMethod) and method.uses_llm:
        stages = []
        if method.planner == "imr":
            stages.append(imr_plan_prompt(scene, instruction))
        if method.planner in ("goal", "auto"):
            stages.append(goal_plan_prompt(scene, instruction))
        if method.generator in ("llm", "llm-examples"):
            stages.append(program_prompt(method.generator, scene, "plan"))
        return stages
    raise UserError(f"method {method.name!r} uses no model, so it sends no prompts")
