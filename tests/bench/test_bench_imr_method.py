"""The `imr` bench method end to end against the scripted local server, on real tasks of
each tier, with answers written for them (some wrong in the ways the paper describes);
every metric is checked against the value computed by hand."""

from __future__ import annotations

import copy
import json
from typing import Any

import pytest

from imr.bench import load_dataset
from imr.bench.dataset import BenchTask
from imr.bench.runner import TaskRecord, run_bench
from imr.graph import build_graph
from imr.graph.schedule_graph import orient
from imr.llm import LLMConfig
from imr.plan.models import TaskPlan
from imr.process_tree import default_tree
from imr.programs import generate_program, render_program
from imr.solvers import solve
from tests.llm_server import ScriptedLLM

DATASET = load_dataset()


def plan_answer(plan: dict[str, Any]) -> str:
    return json.dumps({"reasoning": "Follow each workpiece from where it lies.", **plan})


def gt_plan(task: BenchTask) -> dict[str, Any]:
    return task.ground_truth.plan.model_dump(mode="json")


def program_answer(task: BenchTask, plan: dict[str, Any]) -> str:
    """A correct program for the plan under FIFO, as a model guided by the tree would write
    it (the tree walk writes exactly that program)."""
    scene = DATASET.scene_of(task)
    parsed = TaskPlan.model_validate(plan)
    graph = build_graph(scene, parsed)
    schedule = solve(graph, "fifo").schedule
    assert schedule is not None
    f = orient(graph, schedule)
    return (
        "```python\n"
        + render_program(generate_program(scene, parsed, f.schedule.allocation, default_tree()))
        + "```"
    )


def op(oid: str, kind: str, m1: str, m2: str | None) -> dict[str, Any]:
    return {"id": oid, "type": kind, "workpiece": "C3", "machine_1": m1, "machine_2": m2}


def run(server: ScriptedLLM, task: BenchTask) -> TaskRecord:
    config = LLMConfig(model="scripted", base_url=server.url, backoff=0.01)
    [record] = run_bench(DATASET, ["imr"], [task], config, jobs=1)
    return record


def metrics(r: TaskRecord) -> tuple[float, float, float, float, float]:
    return (r.oc, r.se, r.exe, r.gcr, r.sr)


def test_single_robot_task_answered_right_scores_one(llm_server: ScriptedLLM) -> None:
    task = DATASET.task("single-01")
    llm_server.add(plan_answer(gt_plan(task)), program_answer(task, gt_plan(task)))
    record = run(llm_server, task)
    assert metrics(record) == (1, 1, 1, 1, 1)
    assert record.makespan == 3 and record.llm_calls == 2 and record.tokens == 2 * (11 + 7)


def test_a_missing_operation_costs_oc_se_and_gcr(llm_server: ScriptedLLM) -> None:
    """simple-01 (the paper's polishing cell): the model forgets W3's unload (O9).
    By hand: OC = 8 matched / (8 + 9 - 8) = 8/9; SE = 0 because OC < 1; the program runs;
    GCR = 5/6 (W3 never reaches the conveyor); SR = 0."""
    task = DATASET.task("simple-01")
    plan = gt_plan(task)
    last = plan["precedence"][2]["operations"][-1]
    plan["operations"] = [o for o in plan["operations"] if o["id"] != last]
    plan["allocations"] = [a for a in plan["allocations"] if a["operation"] != last]
    plan["precedence"][2]["operations"] = plan["precedence"][2]["operations"][:-1]
    llm_server.add(plan_answer(plan), program_answer(task, plan))
    record = run(llm_server, task)
    assert metrics(record) == pytest.approx((8 / 9, 0, 1, 5 / 6, 0))
    assert record.reason is not None and record.reason.startswith("OC 0.89")


def test_a_redundant_operation_costs_oc(llm_server: ScriptedLLM) -> None:
    """single-02: C3 is already polished; the model polishes it again on its way.
    By hand: the GT has 4 operations (C3 moved straight to the conveyor, C2 loaded, polished
    and put back); the answer replaces C3's move by three operations, so it has 6, of which
    C2's 3 match. OC = 3 / (6 + 4 - 3) = 3/7."""
    task = DATASET.task("single-02")
    plan = gt_plan(task)
    c3 = next(p for p in plan["precedence"] if p["workpiece"] == "C3")
    direct = next(o for o in plan["operations"] if o["id"] == c3["operations"][0])
    table = "Polishing table 1"
    extra = [
        op("X1", "transport", direct["machine_1"], table),
        op("X2", "polish", table, None),
        op("X3", "transport", table, direct["machine_2"]),
    ]
    plan["operations"] = [o for o in plan["operations"] if o["id"] != direct["id"]] + extra
    plan["allocations"] = [a for a in plan["allocations"] if a["operation"] != direct["id"]] + [
        {"operation": x["id"], "robot": "Robot 1"} for x in extra
    ]
    c3["operations"] = ["X1", "X2", "X3"]
    llm_server.add(plan_answer(plan), program_answer(task, plan))
    record = run(llm_server, task)
    assert record.oc == pytest.approx(3 / 7) and record.se == 0 and record.sr == 0
    assert record.gcr == 1.0 and record.side_effects == []  # "C3 is polished" is already true


def test_fifo_on_a_complex_task_is_feasible_but_not_optimal(llm_server: ScriptedLLM) -> None:
    """complex-02 with a perfect plan: the paper's FIFO needs 7 steps where 6 is optimal.
    By hand: SE = (|O_GT| - TS_gen) / (|O_GT| - TS_GT) = (13 - 7) / (13 - 6) = 6/7."""
    task = DATASET.task("complex-02")
    llm_server.add(plan_answer(gt_plan(task)), program_answer(task, gt_plan(task)))
    record = run(llm_server, task)
    assert metrics(record) == pytest.approx((1, 6 / 7, 1, 1, 0))
    assert record.makespan == 7
    assert record.reason == "SE 0.86: makespan 7 where 6 is optimal"


def test_an_unreachable_allocation_is_repaired_and_then_scores_one(llm_server: ScriptedLLM) -> None:
    task = DATASET.task("single-01")
    wrong = copy.deepcopy(gt_plan(task))
    wrong["operations"][0]["machine_1"] = "Scrap bin"  # C1 is not there
    llm_server.add(
        plan_answer(wrong), plan_answer(gt_plan(task)), program_answer(task, gt_plan(task))
    )
    record = run(llm_server, task)
    assert metrics(record) == (1, 1, 1, 1, 1) and record.llm_calls == 3


def test_a_model_that_never_gives_a_usable_plan_scores_zero_with_the_reason(
    llm_server: ScriptedLLM,
) -> None:
    task = DATASET.task("single-01")
    llm_server.add("no", "no", "no")
    record = run(llm_server, task)
    assert metrics(record) == (0, 0, 0, 0, 0)
    assert record.reason is not None and record.reason.startswith(
        "plan: the model's plan was still invalid"
    )
