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

from imr.errors import GoalsError
from imr.goals import Compiled, GoalSpec, compile_goals, goals_schema, parse_goals
from imr.llm import LLM, Message, ParseError, extract_json
from imr.llm.prompts import render_prompt
from imr.planners.base import PlanResult
from imr.planners.repair import ask_with_repairs
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE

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
        (spec, compiled), attempts = ask_with_repairs(
            self.llm,
            self.messages(scene, instruction),
            goals_schema(scene, for_model=True),
            lambda answer: _read(answer, scene),
            rounds=self.repair_rounds,
            repair="goal_repair",
            cut_off=CUT_OFF,
            failure="the model's goals were still unusable",
        )
        return PlanResult(
            self.name,
            compiled.plan,
            flexible=True,
            notes=compiled.notes,
            attempts=attempts,
            goals=spec,
        )


def _read(answer: str, scene: Scene) -> tuple[tuple[GoalSpec, Compiled] | None, list[str]]:
    """The goals an answer states and their compiled plan, or the problems found."""
    try:
        data: Any = extract_json(answer)
    except ParseError as exc:
        return None, [str(exc)]
    if isinstance(data, dict):
        data = {k: v for k, v in data.items() if k != "reasoning"}
    try:
        spec = parse_goals(data, "answer")
        return (spec, compile_goals(scene, spec, "answer")), []
    except GoalsError as exc:
        return None, [str(p) for p in exc.problems]
