"""`imr run` and the Python API: every stage, the files a run writes, clean failures."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import imr
from imr.cli import app
from imr.examples import example_file
from imr.graph import build_graph
from imr.llm import LLMConfig, OpenAIBackend
from imr.pipeline import RunOptions, run
from imr.plan import load_plan
from imr.programs import parse_program
from imr.scene import load_scene
from tests.llm_server import ScriptedLLM

SCENE = load_scene(example_file("polishing", "scene.json"))
INSTRUCTION = example_file("polishing", "instruction.txt").read_text().strip()
PLAN: dict[str, Any] = json.loads(example_file("polishing", "plan.json").read_text())
ANSWER = json.dumps({"reasoning": "load, polish, unload each", **PLAN})


def llm(server: ScriptedLLM) -> OpenAIBackend:
    return OpenAIBackend(LLMConfig(model="scripted", base_url=server.url, backoff=0.01))


def imr_run(server: ScriptedLLM) -> list[str]:
    return ["run", "--example", "polishing", "--planner", "imr", "--model", "scripted",
            "--base-url", server.url]  # fmt: skip


def invoke(*args: str) -> Any:
    return CliRunner().invoke(app, list(args))


def test_a_run_with_the_imr_planner_reaches_every_goal(llm_server: ScriptedLLM) -> None:
    llm_server.add(ANSWER)
    stages: list[tuple[str, str]] = []
    result = run(
        SCENE,
        INSTRUCTION,
        RunOptions(planner="imr", llm=llm(llm_server)),
        lambda s, e: stages.append((s, e)),
    )
    assert result.error is None, result.error
    assert result.ok and result.solved is not None and result.solved.makespan == 6
    assert result.reached == result.goal and len(result.goal) == 6
    assert [s for s, e in stages if e == "done"] == [
        "plan",
        "graph",
        "schedule",
        "program",
        "execute",
    ]
    assert result.summary()["llm_usage"]["plan"]["calls"] == 1


def test_the_cli_writes_files_that_load_back(llm_server: ScriptedLLM, tmp_path: Path) -> None:
    llm_server.add(ANSWER)
    out = tmp_path / "run"
    result = invoke(*imr_run(llm_server), "--solver", "cpsat", "--out", str(out), "--png")
    assert result.exit_code == 0, result.stderr
    assert "goal reached: 6/6" in result.stdout and "Wait O" in result.stdout
    assert "LLM: 1 calls" in result.stdout
    names = {p.name for p in out.iterdir()}
    assert {"plan.json", "graph.json", "graph.dot", "schedule.json", "gantt.png", "program.py",
            "trace.json", "status.json", "summary.json"} <= names  # fmt: skip
    plan = load_plan(out / "plan.json", SCENE)
    assert len(plan.allocations) == 9
    assert len(build_graph(SCENE, plan).nodes) == 9
    assert json.loads((out / "schedule.json").read_text())["makespan"] == 6
    assert len(parse_program((out / "program.py").read_text()).calls) == 9
    status = json.loads((out / "status.json").read_text())
    assert status["missed"] == [] and status["executable"]
    summary = json.loads((out / "summary.json").read_text())
    assert (
        summary["ok"]
        and summary["planner"] == "imr"
        and set(summary["timings_s"]) >= {"plan", "execute"}
    )
    assert json.loads((out / "graph.json").read_text())["schedule_graph"]
    assert (out / "gantt.png").read_bytes()[:4] == b"\x89PNG"


def test_a_model_that_keeps_failing_ends_in_one_line(
    llm_server: ScriptedLLM, tmp_path: Path
) -> None:
    llm_server.add("no", "still no", "never")
    result = invoke(*imr_run(llm_server), "--out", str(tmp_path / "r"))
    assert result.exit_code == 1
    lines = result.stderr.strip().splitlines()
    assert lines[-1].startswith("error: plan: the model's plan was still invalid after 2 repair")
    assert "Traceback" not in result.stderr + result.stdout
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["failed_stage"] == "plan" and not summary["ok"]


def test_a_bad_scene_is_one_clear_line(tmp_path: Path) -> None:
    bad = tmp_path / "scene.json"
    bad.write_text('{"robots": [], "machines": []}')
    result = invoke("run", str(bad), "Polish everything")
    assert result.exit_code == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"error: {bad}: robots: needs at least 1 entry")


def test_run_needs_an_instruction() -> None:
    result = invoke("run", str(example_file("polishing", "scene.json")))
    assert result.exit_code == 1
    assert 'give SCENE and "INSTRUCTION"' in result.stderr


def test_the_python_api_has_the_same_stages(llm_server: ScriptedLLM) -> None:
    llm_server.add(ANSWER)
    planned = imr.plan_task(SCENE, INSTRUCTION, planner="imr", llm=llm(llm_server))
    solved, f = imr.schedule(SCENE, planned.plan, solver="cpsat")
    source = imr.generate_program(SCENE, planned.plan, f)
    outcome = imr.execute(SCENE, f, source)
    assert solved.makespan == 6 and outcome.executable and len(outcome.status) == 6
    with pytest.raises(AttributeError):
        _ = imr.nothing_here


def test_a_second_run_is_answered_from_the_cache(llm_server: ScriptedLLM, tmp_path: Path) -> None:
    llm_server.add(ANSWER)
    cache = str(tmp_path / "cache.sqlite")
    first = invoke(*imr_run(llm_server), "--cache", cache)
    second = invoke(*imr_run(llm_server), "--cache", cache)
    offline = invoke(*imr_run(llm_server), "--cache", cache, "--offline")
    assert first.exit_code == second.exit_code == offline.exit_code == 0, second.stderr
    assert len(llm_server.chat_requests) == 1
    assert "LLM: 0 calls, 0 tokens, 1 cached" in second.stdout


def test_offline_without_a_cached_answer_fails_clearly(
    llm_server: ScriptedLLM, tmp_path: Path
) -> None:
    result = invoke(*imr_run(llm_server), "--cache", str(tmp_path / "empty.sqlite"), "--offline")
    assert result.exit_code == 1 and llm_server.chat_requests == []
    assert (
        result.stderr.strip()
        .splitlines()[-1]
        .startswith("error: plan: --offline: no cached answer")
    )


def _bundled_cells() -> list[Any]:
    from imr import examples
    from imr.program_examples import bundled_examples_dir

    cells = [
        (
            name,
            examples.example_file(name, "scene.json"),
            examples.example_file(name, "instruction.txt").read_text(),
        )
        for name in examples.names()
    ]
    for folder in sorted(
        p for p in bundled_examples_dir().iterdir() if (p / "scene.json").is_file()
    ):
        cells.append((folder.name, folder / "scene.json", (folder / "instruction.txt").read_text()))
    return cells


@pytest.mark.parametrize(
    ("name", "scene", "instruction"),
    _bundled_cells(),
    ids=lambda v: v if isinstance(v, str) and "/" not in v and len(v) < 40 else "",
)
def test_offline_runs_on_every_bundled_scene_reach_every_goal(
    name: str, scene: Path, instruction: str, tmp_path: Path
) -> None:
    """No LLM configured: the symbolic planner, the exact solver's choice of robots and the
    deterministic program; every goal state is reached and the files load back."""
    out = tmp_path / name
    result = invoke("run", str(scene), instruction.strip(), "--out", str(out))
    assert result.exit_code == 0, result.stderr
    assert "planner: symbolic (the offline default" in result.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ok"] and summary["missed"] == [] and summary["goal"]
    loaded = load_scene(out / "scene.json")
    plan = load_plan(out / "plan.json", loaded)
    assert len(plan.allocations) == len(plan.operations) == summary["operations"]
    assert parse_program((out / "program.py").read_text()).calls
    assert json.loads((out / "status.json").read_text())["reached"] == summary["goal"]


@pytest.mark.parametrize(
    ("instruction", "says"),
    [
        ("Paint the plates red.", "cannot understand"),
        ("Polish W9 and put it on the conveyor belt.", "W9"),
        ("   ", "the instruction is empty"),
    ],
)
def test_a_bad_instruction_is_one_clear_line(instruction: str, says: str) -> None:
    result = invoke("run", str(example_file("polishing", "scene.json")), instruction)
    assert result.exit_code == 1
    assert "Traceback" not in result.stderr + result.stdout
    lines = [line for line in result.stderr.strip().splitlines() if not line.startswith("hint: ")]
    assert lines[-1].startswith("error: ") and says in lines[-1]  # then hints, if any


# -- goals -------------------------------------------------------------------------------


def write_goals(path: Path, goals: Any) -> str:
    path.write_text(json.dumps(goals))
    return str(path)


def test_the_main_job_says_what_it_understood_before_the_plan() -> None:
    result = invoke("run", "--example", "polishing")
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    start = lines.index("understood:")
    assert lines[start + 1 : start + 4] == [
        f"  {w}: polish, then Conveyor belt" for w in ("W1", "W2", "W3")
    ]
    assert start < next(i for i, line in enumerate(lines) if "Plan (symbolic planner)" in line)


def test_run_with_goals_reaches_them_and_writes_them_back(tmp_path: Path) -> None:
    goals = {"goals": [{"workpiece": "W2", "processes": ["polish"], "destination": "Conveyor belt"},
                       {"workpiece": "W3", "stays": True}]}  # fmt: skip
    out = tmp_path / "run"
    result = invoke("run", "--example", "polishing", "--goals",
                    write_goals(tmp_path / "goals.json", goals), "--out", str(out))  # fmt: skip
    assert result.exit_code == 0, result.stderr
    assert (
        "goals (given):\n  W2: polish, then Conveyor belt\n  W3: stays on Pallet" in result.stdout
    )
    assert "goal reached: 2/2" in result.stdout and "planner: none (goals from" in result.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ok"] and summary["understood"] == [
        "W2: polish, then Conveyor belt",
        "W3: stays on Pallet",
    ]
    assert json.loads((out / "goals.json").read_text())["goals"][0]["workpiece"] == "W2"
    assert "<h3>Understood</h3>" in (out / "report.html").read_text()


def test_a_runs_goals_json_replans_to_the_same_end(tmp_path: Path) -> None:
    first = tmp_path / "first"
    assert invoke("run", "--example", "polishing", "--out", str(first)).exit_code == 0
    again = invoke("run", "--example", "polishing", "--goals", str(first / "goals.json"))
    assert again.exit_code == 0, again.stderr
    assert "goal reached: 6/6" in again.stdout


@pytest.mark.parametrize(
    ("goals", "line"),
    [
        (
            [{"workpiece": "W9", "destination": "Conveyor belt"}],
            "goals[0].workpiece: unknown workpiece 'W9'; the scene has W1, W2, W3",
        ),
        (
            [{"workpiece": "W1", "processes": [{"type": "polish", "machine": "Grinder"}]}],
            "goals[0].processes[0].machine: unknown machine 'Grinder'; machines that host polish: "
            "'Polishing table 1'",
        ),
        (
            [{"workpiece": "W1", "processes": ["polish"], "stays": True}],
            "goals[0].processes[0]: W1 must stay on 'Pallet', which does not host polish; drop "
            "'stays' or the process",
        ),
    ],
)
def test_goals_the_cell_cannot_meet_are_refused_in_one_line(
    tmp_path: Path, goals: Any, line: str
) -> None:
    path = write_goals(tmp_path / "goals.json", goals)
    result = invoke("run", "--example", "polishing", "--goals", path)
    assert result.exit_code == 1 and "Traceback" not in result.stderr + result.stdout
    assert result.stderr.strip().splitlines()[-1] == f"error: plan: {path}: {line}"


def test_an_unreachable_goal_is_refused_in_one_line(tmp_path: Path) -> None:
    data = SCENE.model_dump(mode="json")
    data["machines"].append({"id": "Far bin", "kind": "bin"})
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(data))
    path = write_goals(tmp_path / "goals.json", [{"workpiece": "W1", "destination": "Far bin"}])
    result = invoke("run", str(scene), "--goals", path)
    assert result.exit_code == 1
    assert result.stderr.strip().splitlines() == [
        f"error: plan: {path}: goals[0]: no robot can bring 'W1' from 'Pallet' to 'Far bin': no "
        "robot with a gripper reaches both, and no chain of machines linked by such robots "
        "connects them"
    ]


def test_goals_and_an_instruction_together_are_refused(tmp_path: Path) -> None:
    path = write_goals(tmp_path / "goals.json", [{"workpiece": "W1", "stays": True}])
    result = invoke(
        "run", str(example_file("polishing", "scene.json")), "Polish W1", "--goals", path
    )
    assert result.exit_code == 1
    assert result.stderr.strip() == "error: give an instruction or --goals, not both"


def test_the_python_api_plans_from_goals() -> None:
    from imr.goals import load_goals

    goals = load_goals(example_file("polishing", "goals.json"))
    planned = imr.plan_goals(SCENE, goals)
    solved, f = imr.schedule(SCENE, planned.plan, solver="cpsat")
    outcome = imr.execute(SCENE, f, imr.generate_program(SCENE, planned.plan, f))
    assert planned.goals == goals and solved.makespan == 6
    assert outcome.executable and sorted(outcome.status) == sorted(
        [f"{w} at Conveyor belt" for w in ("W1", "W2", "W3")]
        + [f"{w} is polished" for w in ("W1", "W2", "W3")]
    )


def test_the_goal_planner_runs_the_main_job_and_says_what_the_model_understood(
    llm_server: ScriptedLLM,
) -> None:
    goals = [{"workpiece": w, "processes": [{"type": "polish", "machine": None}],
              "destination": "Conveyor belt", "stays": False, "onto": None}
             for w in ("W1", "W2", "W3")]  # fmt: skip
    llm_server.add(json.dumps({"reasoning": "all three", "goals": goals}))
    result = invoke("run", "--example", "polishing", "--planner", "goal", "--model", "scripted",
                    "--base-url", llm_server.url, "--solver", "cpsat")  # fmt: skip
    assert result.exit_code == 0, result.stderr
    assert "understood:\n  W1: polish, then Conveyor belt\n" in result.stdout
    assert "planner: goal\n" in result.stdout and "goal reached: 6/6" in result.stdout


def test_when_fifo_gets_stuck_cpsat_takes_over_outside_the_bench() -> None:
    """W2 must pass through the one-place buffer where W1 is to end: FIFO moves W1 in
    first and is stuck; the plan has a schedule (W2 through first), which CP-SAT finds."""
    from imr.goals import parse_goals
    from imr.scene import Scene

    scene = Scene.model_validate(
        {
            "robots": [
                {"id": "R1", "devices": ["magnetic_gripper"], "workspace": ["Pallet", "Buffer"]},
                {"id": "R2", "devices": ["magnetic_gripper"], "workspace": ["Buffer", "Station"]},
            ],
            "machines": [
                {"id": "Pallet", "kind": "pallet", "taught_pick": True, "workpieces": ["W1", "W2"]},
                {"id": "Buffer", "kind": "other", "capacity": 1, "mounted_camera": True},
                {"id": "Station", "kind": "other", "capacity": 1},
            ],
            "workpieces": [{"id": "W1", "type": "part"}, {"id": "W2", "type": "part"}],
        }
    )
    goals = parse_goals([{"workpiece": "W1", "destination": "Buffer"},
                         {"workpiece": "W2", "destination": "Station"}])  # fmt: skip
    strict = run(scene, "", RunOptions(solver="fifo", goals=goals, fallback=False))
    assert strict.failed_stage == "schedule" and "FIFO is stuck" in str(strict.error)
    helped = run(scene, "", RunOptions(solver="fifo", goals=goals))
    assert helped.ok, helped.error
    assert helped.schedule_note is not None and helped.schedule_note.startswith("fifo got stuck")
    assert helped.summary()["schedule_note"] == helped.schedule_note


def test_the_python_api_offers_readings_and_plans_the_one_picked() -> None:
    assert imr.readings(SCENE, "Polish all workpieces and place them on the conveyor belt.") == []
    offered = imr.readings(SCENE, "W2 wants a polish, then the conveyor belt pls")
    assert offered and offered[0].wording == "Polish W2, then move it to Conveyor belt."
    planned = imr.plan_goals(SCENE, offered[0].goals)
    assert {op.workpiece for op in planned.plan.operations} == {"W2"}
