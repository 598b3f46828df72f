"""The goal planner: a model asked only what must hold at the end, never how.

One call with the instruction and a summary of the scene; the answer must match the
scene's own goal schema (`imr.goals.goals_schema`: its workpiece and machine ids as
enums), so a model cannot name a machine the scene lacks. The goals are then checked and
compiled by the same deterministic router as the symbolic planner, which derives every
transport, intermediate machine and join: a model cannot leave out a transport or break
an order. Goals that name an unsuitable machine or cannot be reached go back to the
model with the reasons, for a bounded number of repair rounds.
"""

from __future__ import annotations

from typing import Any

from imr.errors import GoalsError, ModelError
from imr.goals import GoalSpec, compile_goals, goals_schema, parse_goals
from imr.llm import LLM, Message, ParseError, extract_json
from imr.llm.prompts import render_prompt
from imr.planners.base import PlanResult
from imr.scene.models import Scene
from imr.vocabulary import RESULT_STATE

PROMPTS = "imr.planners"

#: Sent back for an answer that hit the token limit (its JSON is a fragment).
CUT_OFF = (
    "The answer stopped at the length limit before it was complete. Answer again, shorter: "
    "brief reasoning, and goals only for the workpieces the instruction concerns."
)


def scene_summary(scene: Scene) -> dict[str, str]:
    """The scene as the goal question needs it: what each workpiece is and where, and
    what each machine hosts. Robots are left out: reaching goals is the router's job."""
    wps = []
    for w in scene.workpieces:
        facts = [f"type {w.type!r}", f"on {scene.initial_location.get(w.id, '?')!r}"]
        if w.states:
            facts.append("already " + ", ".join(s.value for s in w.states))
        if w.assemble_onto:
            facts.append(f"assemble onto {w.assemble_onto!r}")
        wps.append(f"- {w.id!r}: " + "; ".join(facts))
    machines = []
    for m in scene.machines:
        hosts = ", ".join(op.value for op in m.operations) or "nothing"
        machines.append(f"- {m.id!r} ({m.kind.value}): hosts {hosts}")
    cell = " - ".join(t for t in (scene.name, scene.description) if t) or "(unnamed)"
    return {
        "cell": cell,
        "workpieces": "\n".join(wps) or "(none)",
        "machines": "\n".join(machines),
    }


class GoalPlanner:
    name = "goal"

    def __init__(self, llm: LLM, repair_rounds: int = 2) -> None:
        self.llm = llm
        self.repair_rounds = repair_rounds

    def messages(self, scene: Scene, instruction: str) -> list[Message]:
        processes = ", ".join(op.value for op in RESULT_STATE)
        return [
            {
                "role": "system",
                "content": render_prompt(PROMPTS, "goal_system", processes=processes),
            },
            {
                "role": "user",
                "content": render_prompt(
                    PROMPTS, "goal_user", instruction=instruction, **scene_summary(scene)
                ),
            },
        ]

    def plan(self, scene: Scene, instruction: str) -> PlanResult:
        messages = self.messages(scene, instruction)
        schema = goals_schema(scene, for_model=True)
        problems: list[str] = []
        for attempt in range(1, self.repair_rounds + 2):
            done = self.llm.complete(messages, schema=schema, stage="plan")
            if done.truncated:
                result, problems = None, [CUT_OFF]
            else:
                result, problems = _read(done.text, scene, self.name, attempt)
            if result is not None:
                return result
            listed = "\n".join(f"- {p}" for p in problems)
            messages = [
                *messages,
                {"role": "assistant", "content": done.text},
                {"role": "user", "content": render_prompt(PROMPTS, "goal_repair", problems=listed)},
            ]
        shown = "; ".join(problems[:5]) + (
            f" (and {len(problems) - 5} more)" if len(problems) > 5 else ""
        )
        raise ModelError(
            f"the model's goals were still unusable after {self.repair_rounds} repair "
            f"round(s): {shown}"
        )


def _read(
    answer: str, scene: Scene, name: str, attempt: int
) -> tuple[PlanResult | None, list[str]]:
    try:
        data: Any = extract_json(answer)
    except ParseError as exc:
        return None, [str(exc)]
    if isinstance(data, dict):
        data = {k: v for k, v in data.items() if k != "reasoning"}
    try:
        spec: GoalSpec = parse_goals(data, "answer")
    except GoalsError as exc:
        return None, [str(p) for p in exc.problems]
    try:
        compiled = compile_goals(scene, spec, "answer")
    except GoalsError as exc:
        return None, [str(p) for p in exc.problems]
    result = PlanResult(
        name, compiled.plan, flexible=True, notes=compiled.notes, attempts=attempt, goals=spec
    )
    return result, []
