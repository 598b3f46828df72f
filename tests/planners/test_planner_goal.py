"""The goal planner and `auto` against the scripted local OpenAI-compatible server."""

from __future__ import annotations

import json
from typing import Any

import pytest

from imr.errors import InstructionError, ModelError
from imr.examples import example_file
from imr.llm import LLMConfig, OpenAIBackend
from imr.planners import get_planner
from imr.planners.goal import CUT_OFF, GoalPlanner
from imr.scene import load_scene
from tests.llm_server import Reply, ScriptedLLM

SCENE = load_scene(example_file("polishing", "scene.json"))
INSTRUCTION = example_file("polishing", "instruction.txt").read_text().strip()
ALL_POLISHED = [
    {"workpiece": w, "processes": [{"type": "polish", "machine": None}],
     "destination": "Conveyor belt", "stays": False, "onto": None}
    for w in ("W1", "W2", "W3")
]  # fmt: skip
#: Words the symbolic planner does not read (it refuses them, naming the words).
UNREAD = "Get every casting shiny, then let them ride off on the conveyor belt."


def answer(goals: list[dict[str, Any]], reasoning: str = "All three: polish, then belt.") -> str:
    return json.dumps({"reasoning": reasoning, "goals": goals})


def backend(server: ScriptedLLM) -> OpenAIBackend:
    return OpenAIBackend(LLMConfig(model="scripted", base_url=server.url, backoff=0.01))


def test_a_correct_goal_answer_becomes_the_routed_plan(llm_server: ScriptedLLM) -> None:
    llm_server.add(answer(ALL_POLISHED))
    result = GoalPlanner(backend(llm_server)).plan(SCENE, INSTRUCTION)
    assert result.planner == "goal" and result.attempts == 1 and result.flexible
    assert len(result.plan.operations) == 9
    assert result.goals is not None and [g.workpiece for g in result.goals.goals] == [
        "W1",
        "W2",
        "W3",
    ]
    (request,) = llm_server.chat_requests
    system, user = (m["content"] for m in request["messages"][:2])
    assert "step by step" in system and "deterministic planner" in system
    assert "'W1': type" in user and INSTRUCTION in user
    schema = request["response_format"]["json_schema"]["schema"]
    assert schema["$defs"]["WorkpieceGoal"]["properties"]["workpiece"]["enum"] == ["W1", "W2", "W3"]


def test_a_goal_on_an_unsuitable_machine_is_repaired_from_the_reasons(
    llm_server: ScriptedLLM,
) -> None:
    wrong = [dict(g) for g in ALL_POLISHED]
    wrong[1] = {**wrong[1], "processes": [{"type": "polish", "machine": "Conveyor belt"}]}
    llm_server.add(answer(wrong), answer(ALL_POLISHED))
    result = GoalPlanner(backend(llm_server)).plan(SCENE, INSTRUCTION)
    assert result.attempts == 2 and len(result.plan.operations) == 9
    repair = llm_server.chat_requests[1]["messages"]
    assert repair[-2]["role"] == "assistant" and repair[-2]["content"] == answer(wrong)
    assert (
        "- goals[1].processes[0].machine: 'Conveyor belt' does not host polish; machines that "
        "do: 'Polishing table 1'" in repair[-1]["content"]
    )


def test_an_unreachable_destination_goes_back_with_the_routers_reason(
    llm_server: ScriptedLLM,
) -> None:
    data = SCENE.model_dump(mode="json")
    data["machines"].append({"id": "Far bin", "kind": "bin"})
    scene = type(SCENE).model_validate(data)
    far = [{**ALL_POLISHED[0], "destination": "Far bin"}]
    llm_server.add(answer(far), answer(ALL_POLISHED))
    result = GoalPlanner(backend(llm_server)).plan(scene, INSTRUCTION)
    assert result.attempts == 2
    assert (
        "goals[0]: no robot can bring 'W1' from 'Polishing table 1' to 'Far bin'"
        in (llm_server.chat_requests[1]["messages"][-1]["content"])
    )


def test_an_answer_that_stays_unusable_ends_in_one_clear_line(llm_server: ScriptedLLM) -> None:
    llm_server.add("I would polish them.", answer([]), answer([{"workpiece": "W1"}]))
    with pytest.raises(ModelError) as caught:
        GoalPlanner(backend(llm_server), repair_rounds=2).plan(SCENE, INSTRUCTION)
    message = str(caught.value)
    assert "\n" not in message
    assert message == (
        "the model's goals were still unusable after 2 repair round(s): goals: nothing to do: "
        "every goal already holds"
    )
    assert len(llm_server.chat_requests) == 3
    assert "goals: needs at least 1 entry" in llm_server.chat_requests[2]["messages"][-1]["content"]


def test_a_cut_off_answer_goes_back_as_too_long(llm_server: ScriptedLLM) -> None:
    llm_server.add(Reply('{"reasoning": "W1 then W2 then', finish="length"), answer(ALL_POLISHED))
    result = GoalPlanner(backend(llm_server)).plan(SCENE, INSTRUCTION)
    assert result.attempts == 2
    assert CUT_OFF in llm_server.chat_requests[1]["messages"][-1]["content"]


# -- auto --------------------------------------------------------------------------------


def test_auto_asks_no_model_when_the_symbolic_planner_understands(llm_server: ScriptedLLM) -> None:
    result = get_planner("auto", backend(llm_server)).plan(SCENE, INSTRUCTION)
    assert result.planner == "symbolic" and llm_server.chat_requests == []


def test_auto_asks_the_model_for_goals_when_the_symbolic_planner_refuses(
    llm_server: ScriptedLLM,
) -> None:
    with pytest.raises(InstructionError):
        get_planner("symbolic").plan(SCENE, UNREAD)
    llm_server.add(answer(ALL_POLISHED))
    result = get_planner("auto", backend(llm_server)).plan(SCENE, UNREAD)
    assert result.planner == "goal" and len(result.plan.operations) == 9
    assert result.notes[0].startswith("the symbolic planner refused (")
    assert UNREAD in llm_server.chat_requests[0]["messages"][1]["content"]


def test_auto_without_a_model_keeps_the_symbolic_refusal() -> None:
    with pytest.raises(InstructionError, match="cannot understand"):
        get_planner("auto", None).plan(SCENE, UNREAD)


def test_auto_says_both_reasons_when_the_model_fails_too(llm_server: ScriptedLLM) -> None:
    llm_server.add("no", "no", "no")
    with pytest.raises(ModelError) as caught:
        get_planner("auto", backend(llm_server)).plan(SCENE, UNREAD)
    assert str(caught.value).startswith("the symbolic planner refused (cannot understand")
    assert "and the model's goals were still unusable after 2 repair round(s)" in str(caught.value)
