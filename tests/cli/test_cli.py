"""The `imr` command line, driven through typer's CliRunner (which keeps stderr apart).

Commands run with the repository root as working directory so that the file names they
print are the relative ones written in tests/data/**/*.expected.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner, Result

from imr import examples
from imr.cli import app
from tests.conftest import DATA

ROOT = DATA.parent.parent
BAD_SCENES = sorted(p.name for p in (DATA / "bad_scenes").glob("*.json"))
BAD_PLANS = sorted(p.name for p in (DATA / "bad_plans").glob("*.json"))
SCENE = "tests/data/polishing_scene.json"
SCENE_OK = f"ok: {SCENE}: 3 robots, 3 machines, 3 workpieces"
_ANSI = re.compile(r"\x1b\[[0-9;]*m")

# Three identical jobs on M0 (2 steps), M1 (1), M2 (1). M0 must run all three back to back,
# so the last job leaves M0 at 6 at the earliest and still needs M1 and M2: makespan >= 8.
# Running them in a pipeline (M0 0-2, 2-4, 4-6; M1 2-3, 4-5, 6-7; M2 3-4, 5-6, 7-8)
# reaches 8, so 8 is optimal, while the machine-load and job-length bounds only give 6.
TINY_JSSP = """\
# three jobs, three machines
3 3
0 2 1 1 2 1
0 2 1 1 2 1
0 2 1 1 2 1
"""


def plain(text: str) -> str:
    """The text without ANSI styling (rich adds it when the test run has a terminal)."""
    return _ANSI.sub("", text)


def expected_lines(folder: str, name: str) -> list[str]:
    return (DATA / folder / name).with_suffix(".expected").read_text().splitlines()


@pytest.fixture
def invoke(monkeypatch: pytest.MonkeyPatch) -> Any:
    monkeypatch.chdir(ROOT)
    runner = CliRunner()

    def run(*args: str) -> Result:
        return runner.invoke(app, list(args))

    return run


def assert_no_traceback(result: Result) -> None:
    assert "Traceback" not in result.output
    # An uncaught exception would be kept here instead of a clean SystemExit.
    exc = result.exception
    assert exc is None or isinstance(exc, SystemExit), f"{type(exc).__name__}: {exc}"


# -- validate ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name", BAD_SCENES)
def test_validate_bad_scene_prints_exactly_the_expected_lines(invoke: Any, name: str) -> None:
    result = invoke("validate", f"tests/data/bad_scenes/{name}")
    assert_no_traceback(result)
    assert result.stderr.splitlines() == expected_lines("bad_scenes", name)
    assert result.stdout == ""
    assert result.exit_code == 1


@pytest.mark.parametrize("name", BAD_PLANS)
def test_validate_bad_plan_prints_exactly_the_expected_lines(invoke: Any, name: str) -> None:
    result = invoke("validate", SCENE, "--plan", f"tests/data/bad_plans/{name}")
    assert_no_traceback(result)
    assert result.stderr.splitlines() == expected_lines("bad_plans", name)
    assert plain(result.stdout).splitlines() == [SCENE_OK]
    assert result.exit_code == 1


def test_validate_good_example(invoke: Any) -> None:
    result = invoke(
        "validate",
        "src/imr/examples/polishing/scene.json",
        "--plan",
        "src/imr/examples/polishing/plan.json",
    )
    assert result.exit_code == 0, result.output
    assert plain(result.stdout).splitlines() == [
        "ok: src/imr/examples/polishing/scene.json: 3 robots, 3 machines, 3 workpieces",
        "ok: src/imr/examples/polishing/plan.json: 9 operations, 9 allocations",
    ]
    assert result.stderr == ""


def test_validate_flexible_accepts_a_plan_without_allocations(invoke: Any) -> None:
    plan = "tests/data/bad_plans/no_allocations.json"
    result = invoke("validate", SCENE, "--plan", plan, "--flexible")
    assert result.exit_code == 0, result.output
    assert f"ok: {plan}: 9 operations, 0 allocations" in plain(result.stdout)


def test_validate_a_missing_file(invoke: Any) -> None:
    result = invoke("validate", "no/such/scene.json")
    assert_no_traceback(result)
    assert result.exit_code == 1
    assert result.stderr == (
        "error: no/such/scene.json: cannot read file (No such file or directory)\n"
    )


def test_validate_a_bad_scene_does_not_go_on_to_the_plan(invoke: Any) -> None:
    result = invoke(
        "validate", "tests/data/bad_scenes/empty_robots.json", "--plan", "no/such/plan.json"
    )
    assert result.exit_code == 1
    assert result.stderr.splitlines() == expected_lines("bad_scenes", "empty_robots.json")


# -- schema and examples -----------------------------------------------------------------------


@pytest.mark.parametrize(("which", "title"), [("scene", "Scene"), ("plan", "TaskPlan")])
def test_schema_prints_json_schema(invoke: Any, which: str, title: str) -> None:
    result = invoke("schema", which)
    assert result.exit_code == 0, result.output
    schema = json.loads(plain(result.stdout))
    assert schema["title"] == title
    assert schema["additionalProperties"] is False
    assert schema["$defs"]


def test_schema_of_something_else_is_a_usage_error(invoke: Any) -> None:
    result = invoke("schema", "robot")
    assert result.exit_code == 2


def test_examples_lists_the_bundled_cells(invoke: Any) -> None:
    result = invoke("examples")
    assert result.exit_code == 0, result.output
    lines = plain(result.stdout).splitlines()
    assert "polishing: Polish all workpieces and place them on the conveyor belt." in lines
    listed = [line.split(":", 1)[0] for line in lines]
    assert listed == examples.names()  # every bundled cell, by its folder (a new one too)


# -- schedule ----------------------------------------------------------------------------------


def test_schedule_example_with_fifo_prints_the_timeline(invoke: Any) -> None:
    result = invoke("schedule", "--example", "polishing")
    assert result.exit_code == 0, result.output
    out = plain(result.stdout)
    # The paper's execution panel: robot 1 loads O1, O4, waits for O3 to free the table.
    assert "Wait O3" in out
    assert "Finish" in out
    assert "makespan 6 steps (feasible" in out
    assert "by fifo" in out


def test_schedule_example_with_cpsat_is_optimal(invoke: Any) -> None:
    result = invoke("schedule", "--example", "polishing", "--solver", "cpsat")
    assert result.exit_code == 0, result.output
    out = plain(result.stdout)
    # CP-SAT may serve the (symmetric) workpieces in another order than FIFO, so which
    # operation robot 1 waits for is not fixed; that it waits, and finishes, is.
    assert re.search(r"Wait O\d", out)
    assert "Finish" in out
    assert "makespan 6 steps (optimal, lower bound 6) by cpsat" in out


@pytest.mark.parametrize("solver", ["fifo", "cpsat"])
def test_schedule_json(invoke: Any, solver: str) -> None:
    result = invoke("schedule", "--example", "polishing", "--solver", solver, "--json")
    assert result.exit_code == 0, result.output
    doc = json.loads(plain(result.stdout))
    assert doc["makespan"] == 6
    assert doc["solver"] == solver
    assert len(doc["schedule"]) == 9
    assert {s["operation"] for s in doc["schedule"]} == {f"O{i}" for i in range(1, 10)}
    assert max(s["end"] for s in doc["schedule"]) == 6
    assert doc["allocation"]["O2"] == "Robot 2"


def test_schedule_files_match_the_example(invoke: Any) -> None:
    result = invoke(
        "schedule", SCENE, "src/imr/examples/polishing/plan.json", "--json", "--solver", "cpsat"
    )
    assert result.exit_code == 0, result.output
    assert json.loads(plain(result.stdout))["makespan"] == 6


def test_schedule_flexible_lets_the_solver_allocate(invoke: Any) -> None:
    result = invoke(
        "schedule", SCENE, "tests/data/bad_plans/no_allocations.json", "--flexible", "--json"
    )
    assert result.exit_code == 0, result.output
    doc = json.loads(plain(result.stdout))
    assert doc["allocation"]["O2"] == "Robot 2"
    assert doc["makespan"] >= 6


def test_schedule_writes_a_gantt_png(invoke: Any, tmp_path: Path) -> None:
    target = tmp_path / "x.png"
    result = invoke("schedule", "--example", "polishing", "--gantt", str(target))
    assert result.exit_code == 0, result.output
    data = target.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    assert len(data) > 1000
    assert f"Gantt chart written to {target}" in plain(result.stdout)


def test_schedule_gantt_with_an_unknown_extension_is_a_clean_error(
    invoke: Any, tmp_path: Path
) -> None:
    """An unsupported chart format is refused before solving, in one line."""
    result = invoke("schedule", "--example", "polishing", "--gantt", str(tmp_path / "x.txt"))
    assert_no_traceback(result)
    assert result.exit_code in (1, 2)
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "txt" in lines[0]


def test_schedule_without_inputs_is_one_line(invoke: Any) -> None:
    result = invoke("schedule")
    assert_no_traceback(result)
    assert result.exit_code == 1
    assert result.stderr == (
        "error: give SCENE and PLAN files, or --example NAME (see `imr examples`)\n"
    )


def test_schedule_with_a_scene_but_no_plan_is_one_line(invoke: Any) -> None:
    result = invoke("schedule", SCENE)
    assert result.exit_code == 1
    assert len(result.stderr.splitlines()) == 1


def test_schedule_unknown_example(invoke: Any) -> None:
    result = invoke("schedule", "--example", "welding")
    assert_no_traceback(result)
    assert result.exit_code == 1
    names = ", ".join(examples.names())
    assert {"polishing", "timed-cell"} <= set(examples.names())
    assert result.stderr == f"error: unknown example 'welding'; choose one of: {names}\n"


def test_schedule_unknown_solver_is_a_usage_error(invoke: Any) -> None:
    result = invoke("schedule", "--example", "polishing", "--solver", "nope")
    assert result.exit_code == 2
    assert "nope" in result.stderr
    assert result.stdout == ""


def test_schedule_bad_plan_prints_the_validate_lines(invoke: Any) -> None:
    result = invoke("schedule", SCENE, "tests/data/bad_plans/robot_cannot_reach.json")
    assert_no_traceback(result)
    assert result.exit_code == 1
    assert result.stderr.splitlines() == expected_lines("bad_plans", "robot_cannot_reach.json")


# -- graph -------------------------------------------------------------------------------------


def test_graph_dot(invoke: Any) -> None:
    result = invoke("graph", "--example", "polishing", "--format", "dot")
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("digraph")
    for op in ("O1", "O9"):
        assert f'"{op}"' in result.stdout


def test_graph_json_without_solving_has_no_schedule(invoke: Any) -> None:
    result = invoke("graph", "--example", "polishing")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert len(doc["vertices"]) == 9
    assert "schedule_graph" not in doc


def test_graph_solved_json_has_the_schedule_graph(invoke: Any) -> None:
    result = invoke("graph", "--example", "polishing", "--solve", "cpsat", "--format", "json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    arcs = doc["schedule_graph"]
    assert arcs
    assert all({"from", "to", "kind"} <= arc.keys() for arc in arcs)
    assert max(s["end"] for s in doc["schedule"]) == 6


def test_graph_solved_dot(invoke: Any) -> None:
    result = invoke("graph", "--example", "polishing", "--solve", "fifo", "--format", "dot")
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("digraph")


# -- jssp --------------------------------------------------------------------------------------


def _instance(tmp_path: Path, text: str, name: str = "tiny.txt") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_jssp_tiny_instance_is_solved_optimally(invoke: Any, tmp_path: Path) -> None:
    result = invoke("jssp", _instance(tmp_path, TINY_JSSP), "--json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["instance"] == "tiny"
    assert (doc["jobs"], doc["operations"]) == (3, 9)
    assert doc["status"] == "optimal"
    assert doc["makespan"] == 8
    assert doc["lower_bound"] == 8


def test_jssp_fifo_finds_some_schedule(invoke: Any, tmp_path: Path) -> None:
    result = invoke("jssp", _instance(tmp_path, TINY_JSSP), "--solver", "fifo", "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["makespan"] >= 8


def test_jssp_plain_output(invoke: Any, tmp_path: Path) -> None:
    result = invoke("jssp", _instance(tmp_path, TINY_JSSP))
    assert result.exit_code == 0, result.output
    assert "status=optimal makespan=8" in plain(result.stdout)


@pytest.mark.parametrize(
    ("text", "problems"),
    [
        ("3 3\n0 2 1 1 2 1\n0 2 3 1 2 1\n0 2 1 1 2 1\n", ["line 3: machine 3 is not in 0..2"]),
        ("3 3\n0 2 1 1 2 1\n0 2 1 x 2 1\n0 2 1 1 2 1\n", ["line 3: 'x' is not an integer"]),
        (
            "3 3\n0 2 1 1 2 1\n0 2 1 0 2 1\n0 2 1 1 2 1\n",
            ["line 3: processing time 0 must be 1 to 1000000000"],
        ),
        ("3 3\n0 2 1 1 2 1\n0 2 1\n0 2 1 1 2 1\n", ["line 3: expected pairs of 'machine time'"]),
        ("3\n0 2 1 1 2 1\n", ["line 1: expected 'n_jobs n_machines' (two positive integers)"]),
        ("3 3\n0 2 1 1 2 1\n", ["header says 3 jobs but 1 job lines follow"]),
        ("# nothing here\n\n", ["the file is empty"]),
        ("3 3\n0 2 1 1 2 1\n0 --3 1 1 2 1\n0 2 1 1 2 1\n", ["line 3: '--3' is not an integer"]),
    ],
    ids=["machine", "token", "time", "odd", "header", "jobs", "empty", "double-minus"],
)
def test_jssp_malformed_instance_is_located(
    invoke: Any, tmp_path: Path, text: str, problems: Sequence[str]
) -> None:
    path = _instance(tmp_path, text, "bad.txt")
    result = invoke("jssp", path)
    assert_no_traceback(result)
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f"error: {path}: {p}" for p in problems]


def test_jssp_missing_file(invoke: Any) -> None:
    result = invoke("jssp", "no/such/ft06.txt")
    assert result.exit_code == 1
    assert (
        result.stderr == "error: no/such/ft06.txt: cannot read file (No such file or directory)\n"
    )


# -- the installed console script --------------------------------------------------------------


def _imr_script() -> str:
    beside = Path(sys.executable).parent / "imr"
    found = str(beside) if beside.exists() else shutil.which("imr")
    if found is None:
        pytest.skip("the imr console script is not installed")
    return found


def test_console_script_reports_a_bad_scene_without_traceback() -> None:
    name = "duplicate_machine_id.json"
    proc = subprocess.run(
        [_imr_script(), "validate", f"tests/data/bad_scenes/{name}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr + proc.stdout
    assert proc.stderr.splitlines() == expected_lines("bad_scenes", name)
    assert proc.stderr.splitlines() == [
        "error: tests/data/bad_scenes/duplicate_machine_id.json: machines[2].id: "
        "duplicate id 'Pallet 1'"
    ]


def test_schedule_json_names_every_operations_machines(invoke: Any) -> None:
    result = invoke("schedule", "--example", "polishing", "--json")
    rows = {r["operation"]: r for r in json.loads(result.stdout)["schedule"]}
    assert rows["O1"] == {
        "operation": "O1",
        "type": "transport",
        "workpiece": "W1",
        "machine_1": "Pallet",
        "machine_2": "Polishing table 1",
        "robot": "Robot 1",
        "start": 0,
        "end": 1,
    }
    assert rows["O2"]["machine_2"] is None


def test_schema_goals_for_a_scene_lists_its_ids(invoke: Any) -> None:
    result = invoke("schema", "goals", "--scene", SCENE)
    assert result.exit_code == 0, result.output
    schema = json.loads(plain(result.stdout))
    assert schema["$defs"]["WorkpieceGoal"]["properties"]["workpiece"]["enum"] == [
        "W1",
        "W2",
        "W3",
    ]
    generic = json.loads(plain(invoke("schema", "goals").stdout))
    assert generic["title"] == "GoalSpec" and "enum" not in json.dumps(
        generic["$defs"]["WorkpieceGoal"]
    )


def test_schema_scene_option_is_for_goals_only(invoke: Any) -> None:
    result = invoke("schema", "plan", "--scene", SCENE)
    assert result.exit_code == 1
    assert result.stderr.strip() == "error: --scene goes with `imr schema goals` only"


def test_validate_checks_goals_against_the_cell(invoke: Any, tmp_path: Path) -> None:
    example = "src/imr/examples/polishing"
    ok = invoke("validate", f"{example}/scene.json", "--goals", f"{example}/goals.json")
    assert ok.exit_code == 0, ok.output
    assert plain(ok.stdout).splitlines()[-1] == (
        f"ok: {example}/goals.json: 3 goals, reached by 9 operations"
    )
    bad = tmp_path / "goals.json"
    bad.write_text(json.dumps([{"workpiece": "W1", "destination": "Polishing table 2"}]))
    result = invoke("validate", f"{example}/scene.json", "--goals", str(bad))
    assert_no_traceback(result)
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [
        f"error: {bad}: goals[0].destination: unknown machine 'Polishing table 2'; the scene "
        "has Pallet, Polishing table 1, Conveyor belt"
    ]


def test_every_commands_help_names_only_the_arguments_it_has() -> None:
    """An option's help that says "instead of SCENE and PLAN" must be on a command that
    takes SCENE and PLAN."""
    import typer.main

    from imr.cli import COMMAND_MODULES, load_commands

    load_commands(COMMAND_MODULES)

    def commands(group: Any, prefix: str) -> list[tuple[str, Any]]:
        found: list[tuple[str, Any]] = []
        for name, cmd in group.commands.items():
            if hasattr(cmd, "commands"):
                found += commands(cmd, f"{prefix}{name} ")
            else:
                found.append((prefix + name, cmd))
        return found

    every = commands(typer.main.get_command(app), "")

    def arguments(cmd: Any) -> set[str]:
        return {p.name.upper() for p in cmd.params if p.param_type_name == "argument" and p.name}

    names = {a for _, cmd in every for a in arguments(cmd)}  # SCENE, PLAN, INSTRUCTION, ...
    assert {"SCENE", "PLAN", "INSTRUCTION"} <= names
    checked = 0
    for name, cmd in every:
        for param in cmd.params:
            said = set(re.findall(r"\b[A-Z][A-Z_]{2,}\b", getattr(param, "help", None) or ""))
            wrong = (said & names) - arguments(cmd)
            assert not wrong, f"imr {name} --{param.name}: help names {wrong}, not its arguments"
            checked += 1
    assert checked > 50


# -- files, options and odd scenes: one line, never a traceback (issue 27) ---------------


def _no_traceback(result: Result) -> None:
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_output_places_that_cannot_be_written_are_one_line_each(
    invoke: Any, tmp_path: Path
) -> None:
    a_file = tmp_path / "afile"
    a_file.write_text("x")
    for out, words in (
        (str(a_file), "not a folder"),
        (str(a_file / "sub"), "a part of the path is a file"),
        ("/proc/imr-nowhere", "cannot make the output folder"),
    ):
        result = invoke("run", "--example", "polishing", "--out", out)
        _no_traceback(result)
        assert result.exit_code == 1 and words in result.stderr, (out, result.stderr)
        assert len(result.stderr.strip().splitlines()) == 1


def test_a_binary_program_is_refused_by_name(invoke: Any, tmp_path: Path) -> None:
    program = tmp_path / "bin.py"
    program.write_bytes(b"\x00\xff\xfe")
    example = ROOT / "src" / "imr" / "examples" / "polishing"
    result = invoke(
        "execute", str(example / "scene.json"), str(example / "plan.json"), str(program)
    )
    _no_traceback(result)
    assert result.exit_code == 1 and "bin.py: not a text file" in result.stderr


@pytest.mark.parametrize(
    ("spec", "words"),
    [("O99:detect_object", "no operation 'O99'"), ("O4:detect_object#0", "counts calls from 1"),
     ("O4:detect_object#9", "no such call happened")],
)  # fmt: skip
def test_a_fault_that_cannot_fire_is_refused(invoke: Any, spec: str, words: str) -> None:
    result = invoke("run", "--example", "polishing", "--fail", spec)
    _no_traceback(result)
    assert result.exit_code == 1 and words in result.stderr, result.stderr


def test_nan_and_infinite_numbers_are_refused_by_the_schema(invoke: Any, tmp_path: Path) -> None:
    scene = json.loads((ROOT / "src/imr/examples/polishing-timed/scene.json").read_text())
    scene["machines"][0]["position"] = [float("nan"), 0.0]
    scene["robots"][0]["speed"] = float("inf")
    path = tmp_path / "nan.json"
    path.write_text(json.dumps(scene))
    result = invoke("validate", str(path))
    assert result.exit_code == 1
    assert "machines[0].position[0]: Input should be a finite number" in result.stderr
    assert "robots[0].speed: Input should be a finite number" in result.stderr


def test_a_scene_whose_ids_hold_an_emoji_runs_end_to_end(invoke: Any, tmp_path: Path) -> None:
    text = (ROOT / "src/imr/examples/polishing/scene.json").read_text()
    path = tmp_path / "emoji.json"
    path.write_text(text.replace('"W1"', '"W\U0001f600"'), encoding="utf-8")
    out = tmp_path / "run"
    ask = "Polish all workpieces and place them on the conveyor belt."
    result = invoke("run", str(path), ask, "--out", str(out))
    assert result.exit_code == 0, result.output
    assert "goal reached: 6/6" in result.stdout
    assert "W\U0001f600" in (out / "program.py").read_text(encoding="utf-8")
    assert "W\U0001f600" in (out / "report.html").read_text(encoding="utf-8")


def test_an_empty_path_option_is_a_usage_error() -> None:
    completed = subprocess.run(
        [sys.executable, "-m", "imr.cli", "run", "--example", "polishing", "--out", ""],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert completed.returncode == 2
    assert (
        completed.stderr.strip() == "error: --out is empty: give a path (or leave the option out)"
    )


@pytest.mark.parametrize(
    ("args", "code", "words"),
    [
        (["bench", "list", "--tier", "foo"], 1, "choose one of: all, single, simple, complex"),
        (["bench", "list", "--tier", "paraphrase"], 1, "imr bench --tier paraphrase"),
        (["serve", "--port", "70000"], 2, "less than or equal to 65535"),
        (["schedule", "--example", "polishing", "--workers", "99999999999999999999"], 2, "64"),
        (["schedule", "--example", "polishing", "--time-limit", "nan"], 2, "not a time limit"),
    ],
)
def test_option_values_are_checked_with_the_valid_choices(
    invoke: Any, args: list[str], code: int, words: str
) -> None:
    result = invoke(*args)
    _no_traceback(result)
    assert result.exit_code == code and words in plain(result.output), result.output
