"""The paper's task planner (Section IV-A): one LLM call with general rules and chain of
thought, no few-shot examples, producing O, A and Q together.

The answer is validated against the scene (`imr.plan.check_plan`); unreachable machines,
missing devices, cycles and wrong start locations go back to the model, for a bounded
number of repair rounds. Prompts live in `prompts/`.
"""

from __future__ import annotations

from typing import Any

from pydantic import Field, ValidationError

from imr.goals.understood import goals_from_plan
from imr.jsonio import problems_from_validation
from imr.llm import LLM, Message, ParseError, extract_json
from imr.llm.prompts import render_prompt
from imr.plan.models import TaskPlan
from imr.plan.validate import check_plan
from imr.planners.base import PlanResult
from imr.planners.repair import ask_with_repairs
from imr.scene.models import Scene
from imr.scene.vocabulary import REQUIRED_DEVICES

PROMPTS = "imr.planners"


class PlannerAnswer(TaskPlan):
    """What the model is asked for: its reasoning, then the plan."""

    reasoning: str = Field(default="", description="Step-by-step reasoning, written first.")


def _device_rules() -> str:
    return "\n".join(
        f"   - {kind.value}: {' or '.join(sorted(d.value for d in devices))}"
        for kind, devices in REQUIRED_DEVICES.items()
    )


def _schema() -> dict[str, Any]:
    schema = PlannerAnswer.model_json_schema()
    order = ["reasoning", "operations", "allocations", "precedence"]
    schema["properties"] = {k: schema["properties"][k] for k in order}
    return schema


class ImrPlanner:
    name = "imr"

    def __init__(self, llm: LLM, repair_rounds: int = 2) -> None:
        self.llm = llm
        self.repair_rounds = repair_rounds

    def messages(self, scene: Scene, instruction: str) -> list[Message]:
        return [
            {
                "role": "system",
                "content": render_prompt(PROMPTS, "imr_system", devices=_device_rules()),
            },
            {
                "role": "user",
                "content": render_prompt(
                    PROMPTS, "imr_user", scene=scene.model_dump_json(), instruction=instruction
                ),
            },
        ]

    def plan(self, scene: Scene, instruction: str) -> PlanResult:
        plan, attempts = ask_with_repairs(
            self.llm,
            self.messages(scene, instruction),
            _schema(),
            lambda answer: _read(answer, scene),
            rounds=self.repair_rounds,
            repair="repair",
            cut_off=CUT_OFF,
            failure="the model's plan was still invalid",
        )
        return PlanResult(self.name, plan, attempts=attempts, goals=goals_from_plan(scene, plan))


#: Sent back for an answer that hit the token limit: whatever JSON it holds is a fragment,
#: and its errors would mislead the model.
CUT_OFF = (
    "The answer stopped at the length limit before it was complete. Answer again, shorter: "
    "brief reasoning, and only the operations the instruction asks for."
)


def _read(answer: str, scene: Scene) -> tuple[TaskPlan | None, list[str]]:
    try:
        data = extract_json(answer)
    except ParseError as exc:
        return None, [str(exc)]
    try:
        parsed = PlannerAnswer.model_validate(data)
    except ValidationError as exc:
        return None, [str(p) for p in problems_from_validation(exc, PlannerAnswer)]
    plan = TaskPlan.model_validate(parsed.model_dump(exclude={"reasoning"}))
    problems = [str(p) for p in check_plan(scene, plan)]
    return (None, problems) if problems else (plan, [])
