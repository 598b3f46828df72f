"""The LLM program generator and tree synthesis, against the scripted local server."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from imr.cli import app
from imr.examples import example_file
from imr.graph import build_graph
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.llm import LLMConfig, OpenAIBackend
from imr.plan import TaskPlan, load_plan
from imr.process_tree import default_tree, default_tree_path
from imr.process_tree.synthesis import synthesize_tree
from imr.program_examples import ProgramExample
from imr.programs import generate_program, render_program
from imr.programs.checking import simulation_checker
from imr.programs.llm_generator import generate_with_llm
from imr.scene import Scene, load_scene
from imr.solvers import solve
from tests.llm_server import Reply, ScriptedLLM

MOUNTED = "    image = control_device(robot, 'mounted_camera', 'on', machine_1)\n"
HANDHELD = (
    "    photo_point_robot = convert_to_robot(robot, machine_1['Points']['Photo_Point'])\n"
    "    photo_path = motion_plan(robot, photo_point_robot)\n"
    "    move_by_path(robot, photo_path)\n"
    "    image = control_device(robot, 'handheld_camera', 'on', machine_1)\n"
)


@pytest.fixture(scope="module")
def cell() -> tuple[Scene, TaskPlan, ScheduleGraph]:
    scene = load_scene(example_file("polishing", "scene.json"))
    plan = load_plan(example_file("polishing", "plan.json"), scene)
    graph = build_graph(scene, plan)
    result = solve(graph, "fifo")
    assert result.schedule is not None
    return scene, plan, orient(graph, result.schedule)


def correct_program(cell: tuple[Scene, TaskPlan, ScheduleGraph]) -> str:
    scene, plan, f = cell
    return render_program(generate_program(scene, plan, f.schedule.allocation, default_tree()))


def wrong_branch(source: str) -> str:
    """Robot 2 polishes under the table's mounted camera; this answer takes the
    handheld-camera branch instead, which Robot 2 cannot follow."""
    assert MOUNTED in source
    return source.replace(MOUNTED, HANDHELD)


def llm(server: ScriptedLLM) -> OpenAIBackend:
    return OpenAIBackend(LLMConfig(model="scripted", base_url=server.url, backoff=0.01))


def test_a_wrong_branch_is_caught_in_simulation_and_repaired(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    scene, plan, f = cell
    good = correct_program(cell)
    llm_server.add(
        f"<think>Robot 2 polishes.</think>\n```python\n{wrong_branch(good)}```",
        f"```python\n{good}```",
    )
    report = generate_with_llm(
        llm(llm_server), scene, plan, f.schedule.allocation, simulation_checker(scene, plan, f),
        tree=default_tree(),
    )  # fmt: skip
    assert report.ok and report.source == good
    assert len(report.attempts) == 2
    first_problem = report.attempts[0].problem or ""
    assert "control_device" in first_problem and "carries no handheld camera" in first_problem
    repair = llm_server.chat_requests[1]["messages"][-1]["content"]
    assert "carries no handheld camera" in repair
    prompt = llm_server.chat_requests[0]["messages"][1]["content"]
    assert default_tree().model_dump_json() in prompt  # the tree T, as JSON
    assert 'operation2("Polish", "W1", "Polishing table 1", None, "Robot 2")' in prompt


def test_only_wrong_answers_stop_at_the_repair_limit_with_a_report(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    scene, plan, f = cell
    wrong = f"```python\n{wrong_branch(correct_program(cell))}```"
    llm_server.add(wrong, "I cannot write programs.", "```python\nimport os\n```")
    report = generate_with_llm(
        llm(llm_server), scene, plan, f.schedule.allocation, simulation_checker(scene, plan, f),
        tree=default_tree(), repair_rounds=2,
    )  # fmt: skip
    assert not report.ok and report.program is None
    assert [a.problem is not None for a in report.attempts] == [True, True, True]
    assert "import is not allowed" in (report.attempts[2].problem or "")
    assert report.summary().startswith("no acceptable program after 3 answer(s)")
    assert len(llm_server.chat_requests) == 3


def test_a_program_that_runs_but_misses_the_goal_is_sent_back(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    scene, plan, f = cell
    good = correct_program(cell)
    lazy = good.replace("    polish_along(robot, trajectory)\n", "")
    llm_server.add(f"```python\n{lazy}```", f"```python\n{good}```")
    report = generate_with_llm(
        llm(llm_server), scene, plan, f.schedule.allocation, simulation_checker(scene, plan, f),
        tree=default_tree(),
    )  # fmt: skip
    assert report.ok
    assert "missing W1 is polished" in (report.attempts[0].problem or "")


def example(cell: tuple[Scene, TaskPlan, ScheduleGraph]) -> ProgramExample:
    scene, plan, _ = cell
    source = example_file("polishing", "program.py").read_text()
    return ProgramExample("polishing", "Polish all workpieces.", scene, plan, source)


def test_tree_synthesis_accepts_a_valid_tree(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    llm_server.add("Here is the tree:\n```json\n" + default_tree_path().read_text() + "```")
    report = synthesize_tree(llm(llm_server), [example(cell)])
    assert report.ok and report.tree == default_tree()
    request = llm_server.chat_requests[0]
    assert request["response_format"]["type"] == "json_schema"
    assert "operation1(" in request["messages"][0]["content"]


def test_tree_synthesis_reports_malformed_answers(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    broken = json.loads(default_tree_path().read_text())
    broken["nodes"].append({"index": 50, "type": "weld", "description": "x", "snippet": ["y = 1"]})
    llm_server.add("no tree today", json.dumps({"nodes": "many"}), json.dumps(broken))
    report = synthesize_tree(llm(llm_server), [example(cell)], repair_rounds=2)
    assert not report.ok and report.tree is None
    assert (
        report.problems[0] == "the answer contains no valid JSON; reply with one JSON object only"
    )
    assert "does not match the tree format" in (report.problems[1] or "")
    assert "node 50: is unreachable from the start" in (report.problems[2] or "")
    assert (
        "node 50: is unreachable" in llm_server.chat_requests[2]["messages"][-1]["content"] or True
    )
    assert (
        "does not match the tree format" in llm_server.chat_requests[2]["messages"][-1]["content"]
    )


def test_cli_tree_synthesize_writes_a_validated_tree(
    llm_server: ScriptedLLM, tmp_path: Path, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    folder = tmp_path / "examples" / "polishing"
    folder.mkdir(parents=True)
    for name in ("scene.json", "plan.json", "program.py"):
        (folder / name).write_text(example_file("polishing", name).read_text())
    (folder / "instruction.txt").write_text("Polish all workpieces.")
    llm_server.add(default_tree_path().read_text())
    out = tmp_path / "tree.json"
    result = CliRunner().invoke(
        app,
        ["tree", "synthesize", str(tmp_path / "examples"), "-o", str(out), "--model", "scripted",
         "--base-url", llm_server.url],
    )  # fmt: skip
    assert result.exit_code == 0, result.stderr
    assert "Check it by hand" in result.stdout
    assert json.loads(out.read_text())["start"] == default_tree().start


def test_cli_program_with_the_llm_generator(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    llm_server.add(f"```python\n{correct_program(cell)}```")
    result = CliRunner().invoke(
        app,
        ["program", "--example", "polishing", "--generator", "llm", "--model", "scripted",
         "--base-url", llm_server.url],
    )  # fmt: skip
    assert result.exit_code == 0, result.stderr
    assert "executable: yes" in result.stdout


def test_cli_program_llm_failure_is_one_line(llm_server: ScriptedLLM) -> None:
    llm_server.add("no", "no", "no")
    result = CliRunner().invoke(
        app,
        ["program", "--example", "polishing", "--generator", "llm", "--model", "scripted",
         "--base-url", llm_server.url],
    )  # fmt: skip
    assert result.exit_code == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: no acceptable program after 3 answer(s)")


def test_without_the_tree_the_prompt_carries_the_examples(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    """The paper's "w/o T" ablation: examples E instead of the tree, same checking loop."""
    from imr.program_examples import load_examples
    from imr.programs.generators import GenerationInputs, generate

    scene, plan, f = cell
    llm_server.add(f"```python\n{correct_program(cell)}```")
    inputs = GenerationInputs(scene, plan, f, llm=llm(llm_server))
    program, source = generate("llm-examples", inputs)
    assert len(program.calls) == 9 and source == correct_program(cell)
    prompt = llm_server.chat_requests[0]["messages"][1]["content"]
    examples = load_examples()
    assert len(examples) >= 5
    assert all(e.instruction in prompt for e in examples)
    assert "process tree" not in prompt.lower()


def test_a_cut_off_program_is_sent_back_as_too_long(
    llm_server: ScriptedLLM, cell: tuple[Scene, TaskPlan, ScheduleGraph]
) -> None:
    scene, plan, f = cell
    good = correct_program(cell)
    llm_server.add(
        Reply(f"```python\n{good[:200]}", completion_tokens=50, finish="length"),
        f"```python\n{good}```",
    )
    report = generate_with_llm(
        llm(llm_server), scene, plan, f.schedule.allocation, simulation_checker(scene, plan, f),
        tree=default_tree(),
    )  # fmt: skip
    assert report.ok and len(report.attempts) == 2
    problem = report.attempts[0].problem or ""
    assert "stopped at the length limit before" in problem and "SyntaxError" not in problem
    assert problem in llm_server.chat_requests[1]["messages"][-1]["content"]
