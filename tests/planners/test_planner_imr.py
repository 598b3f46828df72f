"""The paper's LLM task planner against the scripted local OpenAI-compatible server."""

from __future__ import annotations

import copy
import json
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from imr.errors import ModelError
from imr.examples import example_file
from imr.goals import describe
from imr.llm import LLMConfig, OpenAIBackend
from imr.planners import get_planner
from imr.planners.imr import ImrPlanner
from imr.scene import load_scene
from tests.llm_server import Reply, ScriptedLLM

SCENE = load_scene(example_file("polishing", "scene.json"))
INSTRUCTION = example_file("polishing", "instruction.txt").read_text().strip()
PLAN: dict[str, Any] = json.loads(example_file("polishing", "plan.json").read_text())


def answer(plan: dict[str, Any], reasoning: str = "Each workpiece: load, polish, unload.") -> str:
    return json.dumps({"reasoning": reasoning, **plan})


def unreachable() -> dict[str, Any]:
    """Robot 2 cannot reach the pallet: the kind of mistake models make."""
    plan = copy.deepcopy(PLAN)
    plan["allocations"][0]["robot"] = "Robot 2"
    return plan


def planner(server: ScriptedLLM, tmp_path: Path | None = None) -> ImrPlanner:
    cache = tmp_path / "cache.sqlite" if tmp_path else None
    config = LLMConfig(model="scripted", base_url=server.url, backoff=0.01, cache=cache)
    return ImrPlanner(OpenAIBackend(config))


def test_a_correct_answer_is_accepted_in_one_call(llm_server: ScriptedLLM) -> None:
    llm_server.add(answer(PLAN))
    result = planner(llm_server).plan(SCENE, INSTRUCTION)
    assert result.plan.model_dump(mode="json")["operations"][0]["machine_2"] == "Polishing table 1"
    assert len(result.plan.operations) == 9 and result.attempts == 1
    request = llm_server.chat_requests[0]
    system, user = request["messages"][0]["content"], request["messages"][1]["content"]
    assert "General rules" in system and "step by step" in system
    assert "Example" not in system  # rules, not few-shot examples
    assert INSTRUCTION in user and '"Polishing table 1"' in user
    schema = request["response_format"]["json_schema"]["schema"]
    assert list(schema["properties"]) == ["reasoning", "operations", "allocations", "precedence"]


def test_an_unreachable_machine_is_repaired_in_a_second_call(llm_server: ScriptedLLM) -> None:
    llm_server.add(answer(unreachable()), answer(PLAN))
    result = planner(llm_server).plan(SCENE, INSTRUCTION)
    assert result.attempts == 2
    repair = llm_server.chat_requests[1]["messages"][-1]["content"]
    assert "allocations[0]: O1: 'Robot 2' cannot reach 'Pallet'" in repair
    assert "robots that can: 'Robot 1'" in repair


def test_an_answer_that_stays_wrong_ends_in_a_clear_report(llm_server: ScriptedLLM) -> None:
    wrong = copy.deepcopy(PLAN)
    wrong["precedence"][0]["operations"] = ["O1", "O2", "O3", "O1"]
    llm_server.add(answer(unreachable()), answer(wrong), "I am not sure.")
    with pytest.raises(ModelError) as info:
        planner(llm_server).plan(SCENE, INSTRUCTION)
    assert str(info.value).startswith(
        "the model's plan was still invalid after 2 repair round(s): "
        "the answer contains no valid JSON"
    )
    assert len(llm_server.chat_requests) == 3
    second_repair = llm_server.chat_requests[2]["messages"][-1]["content"]
    assert "is listed again (first in precedence[0]): a cycle" in second_repair


def test_a_wrong_start_location_is_sent_back(llm_server: ScriptedLLM) -> None:
    wrong = copy.deepcopy(PLAN)
    wrong["operations"][0]["machine_1"] = "Conveyor belt"
    wrong["allocations"][0]["robot"] = "Robot 3"
    llm_server.add(answer(wrong), answer(PLAN))
    planner(llm_server).plan(SCENE, INSTRUCTION)
    repair = llm_server.chat_requests[1]["messages"][-1]["content"]
    assert "but 'W1' is on 'Pallet' at that point" in repair


def test_thinking_and_fenced_json_parse(llm_server: ScriptedLLM) -> None:
    llm_server.add(f"<think>three workpieces, three robots</think>\n```json\n{answer(PLAN)}\n```")
    assert planner(llm_server).plan(SCENE, INSTRUCTION).attempts == 1


def test_a_rate_limit_then_success_is_retried(llm_server: ScriptedLLM) -> None:
    llm_server.add(Reply("busy", 429), answer(PLAN))
    assert len(planner(llm_server).plan(SCENE, INSTRUCTION).plan.operations) == 9
    assert len(llm_server.chat_requests) == 2


def test_cache_hits_make_no_request(llm_server: ScriptedLLM, tmp_path: Path) -> None:
    llm_server.add(answer(PLAN))
    first = planner(llm_server, tmp_path).plan(SCENE, INSTRUCTION)
    again = planner(llm_server, tmp_path)
    assert again.plan(SCENE, INSTRUCTION).plan == first.plan
    assert len(llm_server.chat_requests) == 1
    assert again.llm.usage.to_json()["plan"]["cached"] == 1


def test_the_model_planners_need_a_model(llm_server: ScriptedLLM) -> None:
    llm = OpenAIBackend(LLMConfig(model="scripted", base_url=llm_server.url))
    assert get_planner("imr", llm).name == "imr"
    for name in ("imr", "goal"):
        with pytest.raises(ModelError, match=f"the {name} planner needs a model"):
            get_planner(name, None)


def test_a_cut_off_answer_goes_back_as_too_long_not_as_parse_errors(
    llm_server: ScriptedLLM, tmp_path: Path
) -> None:
    fragment = answer(PLAN)[:300]  # what a model stopped at max_tokens leaves
    llm_server.add(Reply(fragment, completion_tokens=64, finish="length"), answer(PLAN))
    config = LLMConfig(model="scripted", base_url=llm_server.url, backoff=0.01,
                       cache=tmp_path / "c.sqlite", max_tokens=64)  # fmt: skip
    result = ImrPlanner(OpenAIBackend(config)).plan(SCENE, INSTRUCTION)
    assert result.attempts == 2
    first, second = llm_server.chat_requests
    assert first["max_tokens"] == 64
    repair = second["messages"][-1]["content"]
    assert "stopped at the length limit before" in repair and "shorter" in repair
    assert "required field" not in repair
    # the cache keeps the finish reason: the replay sends the same repair, from the cache
    replay = ImrPlanner(OpenAIBackend(replace(config, offline=True))).plan(SCENE, INSTRUCTION)
    assert replay.plan == result.plan and replay.attempts == 2


def test_the_imr_planner_states_its_plans_goals(llm_server: ScriptedLLM) -> None:
    llm_server.add(answer(PLAN))
    result = planner(llm_server).plan(SCENE, INSTRUCTION)
    assert result.goals is not None
    assert describe(SCENE, result.goals) == [
        f"{w}: polish on Polishing table 1, then Conveyor belt" for w in ("W1", "W2", "W3")
    ]
