"""The `goal` and `auto` bench methods end to end against the scripted local server, on a
real single-robot task (single-01: C1 to the polishing table, polished, to the belt; 3
operations, one robot), every metric computed by hand."""

from __future__ import annotations

import json
from typing import Any

from imr.bench import load_dataset
from imr.bench.methods import get_method
from imr.bench.methods.prompting import method_prompts
from imr.bench.runner import TaskRecord, run_bench
from imr.llm import LLMConfig
from tests.llm_server import ScriptedLLM

DATASET = load_dataset()
TASK = DATASET.task("single-01")
POLISH = {"type": "polish", "machine": "Polishing table 1"}


def goals(*entries: dict[str, Any]) -> str:
    return json.dumps({"reasoning": "C1 only.", "goals": list(entries)})


def run(server: ScriptedLLM, method: str) -> TaskRecord:
    config = LLMConfig(model="scripted", base_url=server.url, backoff=0.01)
    [record] = run_bench(DATASET, [method], [TASK], config, jobs=1, generator="tree")
    return record


def metrics(r: TaskRecord) -> tuple[float, float, float, float, float]:
    return (r.oc, r.se, r.exe, r.gcr, r.sr)


def test_right_goals_score_one_in_one_call(llm_server: ScriptedLLM) -> None:
    llm_server.add(
        goals({"workpiece": "C1", "processes": [POLISH], "destination": "Conveyor belt"})
    )
    record = run(llm_server, "goal")
    assert metrics(record) == (1, 1, 1, 1, 1), record.reason
    assert record.llm_calls == 1 and record.makespan == 3


def test_a_goal_without_its_destination_costs_the_last_transport(llm_server: ScriptedLLM) -> None:
    """The model forgets the belt. By hand: the plan has the GT's first two operations,
    OC = 2 / (2 + 3 - 2) = 2/3; SE = 0 as OC < 1; it runs; GCR = 1/2 (polished, not on
    the belt); SR = 0."""
    llm_server.add(goals({"workpiece": "C1", "processes": [POLISH]}))
    record = run(llm_server, "goal")
    assert metrics(record) == (2 / 3, 0, 1, 0.5, 0)


def test_auto_asks_no_model_for_an_instruction_the_symbolic_planner_reads(
    llm_server: ScriptedLLM,
) -> None:
    record = run(llm_server, "auto")
    assert metrics(record) == (1, 1, 1, 1, 1), record.reason
    assert record.llm_calls == 0 and llm_server.chat_requests == []


def test_the_goal_methods_print_the_goal_question() -> None:
    scene = DATASET.scene_of(TASK)
    for name in ("goal", "auto"):
        stages = method_prompts(get_method(name), scene, TASK.instruction)
        assert stages[0].stage == "plan"
        assert "state what must" in stages[0].messages[0]["content"]
        assert TASK.instruction in stages[0].messages[1]["content"]
    assert [s.stage for s in method_prompts(get_method("goal"), scene, TASK.instruction)] == [
        "plan",
        "program",
    ]
