"""The bundled program examples E (src/imr/program_examples): each is a valid scene and
plan with a hand-written program that runs, under the FIFO schedule, to exactly the
Status its plan promises; together they cover every operation type and every variant
the skill library distinguishes; the loader reports missing files and empty folders.

Coverage is derived from the examples themselves: for each operation, the execution
function its wrapper calls is read from the program (which gripper or tool it switches,
whether it walks to the photo point before photographing) and checked against what the
operation's robot carries and what its machine has.

Every `execute` starts a sandbox process, so the module-scoped `runs` fixture starts all
of them at once on a thread pool.
"""

from __future__ import annotations

import ast
import re
import shutil
from collections.abc import Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest
from typer.testing import CliRunner

from imr.cli import app
from imr.errors import UserError
from imr.execution import ExecutionResult, execute
from imr.graph import build_graph
from imr.graph.schedule_graph import orient
from imr.plan import check_plan
from imr.plan.effects import plan_effects
from imr.plan.models import Operation
from imr.program_examples import (
    ProgramExample,
    bundled_examples_dir,
    load_example,
    load_examples,
)
from imr.programs.render import parse_program
from imr.scene.checks import check_scene
from imr.scene.vocabulary import Device, OperationType
from imr.solvers import solve

EXAMPLES: dict[str, ProgramExample] = {e.name: e for e in load_examples()}
NAMES = sorted(EXAMPLES)
FILES = {"instruction.txt", "scene.json", "plan.json", "program.py"}
TRANSPORT_PARAMS = ["workpiece_name", "machine_1", "machine_2", "robot"]
PROCESS_PARAMS = ["workpiece_name", "machine_1", "robot"]
HOME = [
    "home_path = motion_plan(robot, 'home')",
    "move_by_path(robot, home_path)",
]  # as ast.unparse writes them
GRIPPERS = {Device.MAGNETIC_GRIPPER.value, Device.VACUUM_GRIPPER.value}
ASSEMBLY_TOOLS = {Device.SCREWDRIVER.value, Device.ASSEMBLY_TOOL.value}


# -- reading a program ------------------------------------------------------------------------


@dataclass(frozen=True)
class Step:
    """How one operation is carried out, read from the execution function it runs."""

    example: str
    operation: Operation
    robot: str
    function: str
    devices: frozenset[str]  # the device literals of its control_device calls
    handheld_photo: bool  # it walks to machine_1's Photo_Point, then photographs


def _string_args(call: ast.Call) -> list[str]:
    return [a.value for a in call.args if isinstance(a, ast.Constant) and isinstance(a.value, str)]


def _calls(fn: ast.FunctionDef, name: str) -> list[ast.Call]:
    return [
        n
        for n in ast.walk(fn)
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id == name
    ]


def _walks_to_photo_point(fn: ast.FunctionDef) -> bool:
    """convert_to_robot(robot, machine_1['Points']['Photo_Point']) comes before the photo."""
    lines = [ast.unparse(s) for s in fn.body]
    photo = next(i for i, line in enumerate(lines) if "'camera', 'on'" in line)
    point = "convert_to_robot(robot, machine_1['Points']['Photo_Point'])"
    return any(point in line for line in lines[:photo])


def steps(example: ProgramExample) -> list[Step]:
    module = ast.parse(example.program)
    defs = {s.name: s for s in module.body if isinstance(s, ast.FunctionDef)}
    calls = [
        s.value
        for s in module.body
        if isinstance(s, ast.Expr)
        and isinstance(s.value, ast.Call)
        and isinstance(s.value.func, ast.Name)
    ]
    assert len(calls) == len(example.plan.operations)
    out = []
    for op, call in zip(example.plan.operations, calls, strict=True):
        assert isinstance(call.func, ast.Name)
        (body,) = defs[call.func.id].body  # a wrapper calls one execution function
        assert isinstance(body, ast.Expr) and isinstance(body.value, ast.Call)
        assert isinstance(body.value.func, ast.Name)
        fn = defs[body.value.func.id]
        devices = frozenset(_string_args(c)[0] for c in _calls(fn, "control_device"))
        out.append(
            Step(
                example=example.name,
                operation=op,
                robot=example.plan.robot_of[op.id],
                function=fn.name,
                devices=devices,
                handheld_photo=_walks_to_photo_point(fn),
            )
        )
    return out


# -- running ----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def runs() -> Iterator[dict[str, Future[ExecutionResult]]]:
    def run(example: ProgramExample) -> ExecutionResult:
        graph = build_graph(example.scene, example.plan)
        schedule = solve(graph, "fifo").schedule
        assert schedule is not None, example.name
        f = orient(graph, schedule)
        return execute(example.scene, f, example.program)

    with ThreadPoolExecutor(max_workers=4) as pool:
        yield {name: pool.submit(run, EXAMPLES[name]) for name in NAMES}


# -- each example -----------------------------------------------------------------------------


def test_between_five_and_seven_examples_with_exactly_four_files() -> None:
    assert 5 <= len(NAMES) <= 7
    for name in NAMES:
        folder = bundled_examples_dir() / name
        present = {p.name for p in folder.iterdir() if p.name != "__pycache__"}
        assert present == FILES, name


@pytest.mark.parametrize("name", NAMES)
def test_scene_and_plan_are_valid(name: str) -> None:
    e = EXAMPLES[name]
    assert check_scene(e.scene) == []
    assert check_plan(e.scene, e.plan) == []
    assert e.instruction and "\n" not in e.instruction


@pytest.mark.parametrize("name", NAMES)
def test_program_runs_to_the_plans_effects(
    name: str, runs: dict[str, Future[ExecutionResult]]
) -> None:
    e = EXAMPLES[name]
    result = runs[name].result()
    assert result.executable, result.error
    assert sorted(result.status) == plan_effects(e.scene, e.plan)


@pytest.mark.parametrize("name", NAMES)
def test_imr_validate_and_execute_accept_the_files(name: str) -> None:
    folder = bundled_examples_dir() / name
    scene, plan, program = (str(folder / f) for f in ("scene.json", "plan.json", "program.py"))
    runner = CliRunner()
    validated = runner.invoke(app, ["validate", scene, "--plan", plan])
    assert validated.exit_code == 0, validated.output
    executed = runner.invoke(app, ["execute", scene, plan, program])
    assert executed.exit_code == 0, executed.output
    assert "executable: yes" in executed.output


@pytest.mark.parametrize("name", NAMES)
def test_program_has_the_papers_form(name: str) -> None:
    """P_C: one literal call per operation, in plan order; P_W: one wrapper per call, each
    calling one execution function; P_E: the tree-free functions, each ending at home."""
    e = EXAMPLES[name]
    program = parse_program(e.program, name)
    assert "# Node" not in e.program and "Path in process tree" not in e.program
    assert [c.args[1:] for c in program.calls] == [
        (op.workpiece, op.machine_1, op.machine_2, e.plan.robot_of[op.id])
        for op in e.plan.operations
    ]
    assert [c.operation_type for c in program.calls] == [
        op.type.value.capitalize() for op in e.plan.operations
    ]
    assert [w.name for w in program.wrappers] == [
        f"operation{i + 1}" for i in range(len(e.plan.operations))
    ]
    assert [c.function for c in program.calls] == [w.name for w in program.wrappers]
    functions = {f.name: f for f in program.execution_functions}
    for wrapper, op in zip(program.wrappers, e.plan.operations, strict=True):
        fn = functions[wrapper.target]
        assert fn.name.startswith(f"{op.type.value}_")
        transport = op.type is OperationType.TRANSPORT
        assert fn.params == (TRANSPORT_PARAMS if transport else PROCESS_PARAMS)
        body = ast.parse("\n".join(s.code for s in fn.segments)).body
        assert [ast.unparse(b) for b in body[-2:]] == HOME, fn.name


# -- coverage across the examples -------------------------------------------------------------


ALL_STEPS = [s for name in NAMES for s in steps(EXAMPLES[name])]


def _robot_devices(step: Step) -> set[str]:
    return {d.value for d in EXAMPLES[step.example].scene.robots_by_id[step.robot].devices}


def test_every_operation_type_is_covered() -> None:
    assert {s.operation.type for s in ALL_STEPS} == set(OperationType)


def test_each_step_uses_devices_its_robot_carries() -> None:
    for s in ALL_STEPS:
        tools = s.devices - {"camera"}
        assert tools and tools <= _robot_devices(s), (s.example, s.operation.id)


def test_both_grippers_are_covered() -> None:
    used = {d for s in ALL_STEPS if s.operation.type is OperationType.TRANSPORT for d in s.devices}
    assert used & GRIPPERS == GRIPPERS
    for gripper in GRIPPERS:
        assert any(re.search(rf"[\"']{gripper}[\"']", EXAMPLES[n].program) for n in NAMES)


def test_both_assembly_tools_are_covered() -> None:
    used = {d for s in ALL_STEPS if s.operation.type is OperationType.ASSEMBLE for d in s.devices}
    assert used & ASSEMBLY_TOOLS == ASSEMBLY_TOOLS


def test_both_cameras_are_covered_and_fit_the_scene() -> None:
    for s in ALL_STEPS:
        machine = EXAMPLES[s.example].scene.machines_by_id[s.operation.machine_1]
        if s.handheld_photo:
            assert Device.HANDHELD_CAMERA.value in _robot_devices(s), (s.example, s.operation.id)
        else:
            assert machine.mounted_camera, (s.example, s.operation.id)
            assert Device.HANDHELD_CAMERA.value not in _robot_devices(s)
    assert {s.handheld_photo for s in ALL_STEPS} == {True, False}
    # each camera for at least one transport and at least one processing operation
    for handheld in (True, False):
        kinds = {s.operation.type for s in ALL_STEPS if s.handheld_photo is handheld}
        assert OperationType.TRANSPORT in kinds
        assert kinds - {OperationType.TRANSPORT}


def test_transport_variants_cover_every_camera_and_gripper_pair() -> None:
    pairs = {
        (s.handheld_photo, d)
        for s in ALL_STEPS
        if s.operation.type is OperationType.TRANSPORT
        for d in s.devices & GRIPPERS
    }
    assert pairs == {(h, g) for h in (True, False) for g in GRIPPERS}


def test_a_weld_onto_a_mate_is_covered() -> None:
    welds = [s for s in ALL_STEPS if s.operation.type is OperationType.WELD]
    mates = [
        EXAMPLES[s.example].scene.workpieces_by_id[s.operation.workpiece].assemble_onto
        for s in welds
    ]
    assert any(m is not None for m in mates)


def test_single_robot_and_capacity_limited_multi_robot_examples() -> None:
    single = [n for n in NAMES if len(EXAMPLES[n].scene.robots) == 1]
    assert single

    def capacity_binds(e: ProgramExample) -> bool:
        """More workpieces pass through a machine than it holds at once."""
        for m in e.scene.machines:
            arrivals = {op.workpiece for op in e.plan.operations if op.machine_2 == m.id}
            if m.capacity is not None and len(arrivals) > m.capacity:
                return True
        return False

    multi = [n for n in NAMES if len(EXAMPLES[n].scene.robots) > 1]
    assert any(capacity_binds(EXAMPLES[n]) for n in multi)


def test_shared_steps_are_written_alike() -> None:
    """Functions of one kind with the same devices and camera have the same code in every
    example, so that tree synthesis can merge them."""
    code: dict[tuple[str, frozenset[str], bool], set[str]] = {}
    for s in ALL_STEPS:
        module = ast.parse(EXAMPLES[s.example].program)
        fn = next(d for d in module.body if isinstance(d, ast.FunctionDef) and d.name == s.function)
        key = (s.operation.type.value, s.devices, s.handheld_photo)
        code.setdefault(key, set()).add("\n".join(ast.unparse(b) for b in fn.body))
    assert all(len(v) == 1 for v in code.values()), [k for k, v in code.items() if len(v) > 1]


# -- the loader's errors ----------------------------------------------------------------------


def _copy_example(dest: Path, name: str) -> Path:
    return Path(shutil.copytree(bundled_examples_dir() / name, dest / name))


def test_a_folder_without_program_py_is_named(tmp_path: Path) -> None:
    folder = _copy_example(tmp_path, NAMES[0])
    (folder / "program.py").unlink()
    with pytest.raises(UserError, match=r"program\.py") as info:
        load_examples(tmp_path)
    message = str(info.value)
    assert str(folder) in message
    assert not any(f in message for f in FILES - {"program.py"})


def test_an_empty_example_folder_names_every_file(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError) as info:
        load_example(tmp_path / "empty")
    assert all(f in str(info.value) for f in FILES)


def test_a_folder_without_examples_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="no program example"):
        load_examples(tmp_path)
    with pytest.raises(UserError, match="not a folder"):
        load_examples(tmp_path / "missing")


def test_a_copied_folder_loads_like_the_bundled_one(tmp_path: Path) -> None:
    _copy_example(tmp_path, NAMES[0])
    (tmp_path / "_draft").mkdir()  # folders starting with '_' are skipped
    (loaded,) = load_examples(tmp_path)
    assert loaded == EXAMPLES[NAMES[0]]
