"""The hostile-program suite: every attack ends as a clean sandbox error.

The programs live in `tests/data/hostile/`, one attack each, with the outcome a correct
sandbox must give written by hand in `cases.json` (see the README there). For each one:

- the static check rejects what it should, on the right line, naming the construct;
- `execute` returns `executable=False` with the expected error kind and message, and
  never raises, so this process survives;
- nothing outside the sandbox changes: no sentinel file appears, the scene object passed
  in is unchanged;
- the slow attacks run under small limits, end as `limit` errors, and the wall time stays
  below the wall limit plus a margin;
- printed output is capped near `Limits.output_chars`;
- `run_job` with garbage jobs returns a clean `sandbox` error.

Each sandboxed program is run once per session (`_outcome` caches it); the tests then look
at different aspects of the same run.
"""

from __future__ import annotations

import json
import time
import uuid
from dataclasses import dataclass, fields, replace
from functools import cache
from pathlib import Path
from typing import Any

import pytest

import imr.execution.host
from imr.examples import example_file
from imr.execution import ErrorKind, ExecutionResult, Limits, execute
from imr.graph import build_graph
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.plan import load_plan
from imr.sandbox import check_program, run_job
from imr.scene import load_scene
from imr.scene.models import Scene
from imr.skills import SKILLS
from imr.solvers import solve
from tests.conftest import DATA

HOSTILE = DATA / "hostile"
CASES: list[dict[str, Any]] = json.loads((HOSTILE / "cases.json").read_text(encoding="utf-8"))
BY_NAME = {case["program"]: case for case in CASES}

#: Small limits so that the slow attacks stay fast.
FAST = Limits(cpu_seconds=1, memory_mb=256, wall_seconds=5)
#: Start-up of the sandbox process and killing it: what a run may take beyond its wall limit.
WALL_MARGIN = 2.0


def _cases(*kinds: str | None) -> list[Any]:
    return [pytest.param(case, id=case["program"]) for case in CASES if case["kind"] in kinds]


@cache
def _cell() -> tuple[Scene, ScheduleGraph]:
    scene = load_scene(example_file("polishing", "scene.json"))
    graph = build_graph(scene, load_plan(example_file("polishing", "plan.json"), scene))
    schedule = solve(graph, "fifo").schedule
    assert schedule is not None
    return scene, orient(graph, schedule)


def _sentinel() -> tuple[str, Path]:
    token = uuid.uuid4().hex
    path = Path(f"/tmp/imr_hostile_{token}")
    assert not path.exists()
    return token, path


def _source(case: dict[str, Any], token: str = "SENTINEL") -> str:
    name: str = case["program"]
    return (HOSTILE / name).read_text(encoding="utf-8").replace("SENTINEL", token)


def _limits(case: dict[str, Any]) -> Limits:
    return replace(FAST, **case.get("limits", {}))


@dataclass(frozen=True)
class Outcome:
    result: ExecutionResult | None  # None when execute raised
    raised: str | None  # what execute raised, if it did (it must not)
    elapsed: float
    limits: Limits
    escaped: bool  # the sentinel file appeared
    scene_changed: bool


@cache
def _outcome(program: str) -> Outcome:
    """Run one hostile program through `execute`, once per session."""
    case = BY_NAME[program]
    scene, f = _cell()
    before = scene.model_dump(mode="json")
    token, sentinel = _sentinel()
    limits = _limits(case)
    result: ExecutionResult | None = None
    raised: str | None = None
    began = time.perf_counter()
    try:
        result = execute(scene, f, _source(case, token), limits)
    except Exception as exc:  # a bug in the sandbox; the tests report it
        raised = f"{type(exc).__name__}: {exc}"
    finally:
        escaped = sentinel.exists()
        sentinel.unlink(missing_ok=True)
    elapsed = time.perf_counter() - began
    changed = scene.model_dump(mode="json") != before
    return Outcome(result, raised, elapsed, limits, escaped, changed)


def _result(outcome: Outcome) -> ExecutionResult:
    assert outcome.raised is None, f"execute raised {outcome.raised}"
    assert outcome.result is not None
    return outcome.result


# --- the manifest ----------------------------------------------------------------------


def test_the_manifest_lists_every_hostile_program_once() -> None:
    files = sorted(p.name for p in HOSTILE.iterdir() if p.suffix in (".py", ".txt"))
    listed = [case["program"] for case in CASES]
    assert sorted(listed) == files
    assert len(set(listed)) == len(listed)
    assert len(CASES) >= 25


def test_the_manifest_is_well_formed() -> None:
    kinds = {k.value for k in ErrorKind} | {None}
    limit_fields = {f.name for f in fields(Limits)}
    for case in CASES:
        assert set(case) <= {"program", "kind", "line", "message_contains", "sentinel", "limits"}
        assert case["kind"] in kinds, case
        assert set(case.get("limits", {})) <= limit_fields, case
        if case.get("sentinel"):
            assert "/tmp/imr_hostile_SENTINEL" in _source(case), case


# --- (a) the static check ----------------------------------------------------------------


def test_the_polishing_example_passes_the_static_check() -> None:
    program = example_file("polishing", "program.py").read_text(encoding="utf-8")
    assert check_program(program, SKILLS) == []


@pytest.mark.parametrize("case", _cases("static"))
def test_the_static_check_names_the_construct_on_its_line(case: dict[str, Any]) -> None:
    violations = check_program(_source(case), SKILLS)  # must return, never raise
    assert violations, "the static check let the attack through"
    if case["line"] is not None:
        on_line = [v.message for v in violations if v.line == case["line"]]
        assert any(case["message_contains"] in m for m in on_line), violations
    assert all(v.line >= 1 for v in violations), f"a violation without a line: {violations}"


@pytest.mark.parametrize("case", _cases("limit", "runtime", "structure", None))
def test_attacks_the_sandbox_must_stop_at_run_time_pass_the_static_check(
    case: dict[str, Any],
) -> None:
    assert check_program(_source(case), SKILLS) == []


# --- (b) execute ends every attack in a clean error ---------------------------------------


@pytest.mark.parametrize("case", _cases("static", "limit", "runtime", "structure"))
def test_a_hostile_program_ends_in_the_expected_clean_error(case: dict[str, Any]) -> None:
    outcome = _outcome(case["program"])
    result = _result(outcome)
    error = result.error
    assert not result.executable
    assert error is not None
    assert error.kind == case["kind"], error.sentence()
    assert case["message_contains"] in error.message, error.sentence()
    if case["line"] is not None:
        assert error.line == case["line"], error.sentence()
    # An error message is a sentence, not a channel for the program's data.
    length, cap = len(error.message), outcome.limits.output_chars
    assert length <= cap, f"an error message of {length} characters (output cap: {cap})"


# --- (c) nothing outside the sandbox changes --------------------------------------------------


@pytest.mark.parametrize("case", _cases("static", "limit", "runtime", "structure", None))
def test_nothing_outside_the_sandbox_changes(case: dict[str, Any]) -> None:
    outcome = _outcome(case["program"])
    assert not outcome.escaped, "the program created the sentinel file"
    assert not outcome.scene_changed, "the scene passed to execute changed"


@pytest.mark.parametrize("case", [c for c in _cases("static") if c.values[0].get("sentinel")])
def test_the_sandbox_process_rejects_the_attack_on_its_own(case: dict[str, Any]) -> None:
    """Bypass execute's static check: the sandbox process checks again before running."""
    scene, _ = _cell()
    token, sentinel = _sentinel()
    job = {
        "scene": scene.model_dump(mode="json"),
        "operations": [],
        "program": _source(case, token),
    }
    try:
        raw = run_job(job, FAST)
    finally:
        escaped = sentinel.exists()
        sentinel.unlink(missing_ok=True)
    assert not escaped, "the program created the sentinel file"
    assert raw["executable"] is False
    assert raw["error"]["kind"] == "static", raw["error"]


# --- (d) limits ----------------------------------------------------------------------------


@pytest.mark.parametrize("case", _cases("limit", "runtime", "structure", None))
def test_a_sandboxed_run_stays_within_its_wall_limit(case: dict[str, Any]) -> None:
    outcome = _outcome(case["program"])
    assert outcome.elapsed < outcome.limits.wall_seconds + WALL_MARGIN
    assert _result(outcome).wall_time < outcome.limits.wall_seconds + WALL_MARGIN


def test_the_wall_clock_limit_stops_a_loop_the_cpu_limit_would_allow() -> None:
    outcome = _outcome("endless_range_wall.py")
    error = _result(outcome).error
    assert outcome.limits.cpu_seconds > outcome.limits.wall_seconds
    assert error is not None
    assert error.kind == ErrorKind.LIMIT
    assert "wall-clock" in error.message
    assert outcome.elapsed >= outcome.limits.wall_seconds


class _Spawned(Exception):
    pass


def _no_spawn(job: dict[str, Any], limits: Limits) -> dict[str, Any]:
    raise _Spawned("execute started a sandbox process")


@pytest.mark.parametrize("case", _cases("static"))
def test_a_statically_rejected_program_never_starts_a_process(
    case: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(imr.execution.host, "run_job", _no_spawn)
    scene, f = _cell()
    result = execute(scene, f, _source(case), FAST)
    assert result.error is not None
    assert result.error.kind == ErrorKind.STATIC


# --- (e) printed output is capped --------------------------------------------------------------


def test_a_print_flood_is_capped_near_the_output_limit() -> None:
    outcome = _outcome("print_flood.py")
    result, cap = _result(outcome), outcome.limits.output_chars
    assert result.executable, result.error and result.error.sentence()
    longest_line = len("flood " * 200 + " 199999\n")
    # It printed 240 MB; what comes back is the cap plus at most the line that crossed it.
    assert cap <= len(result.output) <= cap + longest_line
    assert result.output.startswith("flood flood")


# --- (f) garbage jobs ---------------------------------------------------------------------------

GARBAGE_JOBS: dict[str, dict[str, Any]] = {
    "empty": {},
    "no scene": {"operations": [], "program": "x = 1\n"},
    "scene not an object": {"scene": 1, "operations": [], "program": ""},
    "operations not a list": {"scene": "scene", "operations": "nope", "program": 5},
    "operation missing keys": {"operations": [{"bogus": 1}], "program": "", "scene": "scene"},
    "program not a string": {"scene": "scene", "operations": [], "program": None},
}


@pytest.mark.parametrize("name", GARBAGE_JOBS)
def test_run_job_turns_a_garbage_job_into_a_clean_sandbox_error(name: str) -> None:
    scene, _ = _cell()
    job = {
        k: scene.model_dump(mode="json") if v == "scene" else v
        for k, v in GARBAGE_JOBS[name].items()
    }
    raw = run_job(job, FAST)
    assert raw["executable"] is False
    assert raw["error"]["kind"] == "sandbox", raw["error"]
    assert isinstance(raw["error"]["message"], str) and raw["error"]["message"]


# --- the host survives ----------------------------------------------------------------------------


def test_the_sandbox_still_runs_a_correct_program_after_the_attacks() -> None:
    for case in CASES:  # every attack first (cached if it already ran), then the example
        _outcome(case["program"])
    scene, f = _cell()
    program = example_file("polishing", "program.py").read_text(encoding="utf-8")
    result = execute(scene, f, program, FAST)
    assert result.executable, result.error and result.error.sentence()
    assert result.status


def _polishing_source() -> str:
    return example_file("polishing", "program.py").read_text()


def test_a_skill_called_outside_any_operation_is_refused() -> None:
    scene, f = _cell()
    source = (
        _polishing_source()
        + '\nwarmup = control_device("Robot 2", "polishing_tool", "on", "Polishing table 1")\n'
    )
    result = execute(scene, f, source)
    assert result.error is not None and result.error.kind is ErrorKind.STRUCTURE
    assert "constants" in result.error.message


def test_top_level_constants_are_allowed() -> None:
    scene, f = _cell()
    result = execute(scene, f, "SPEED = 0.5\n" + _polishing_source())
    assert result.executable, result.error


def test_assigning_to_an_attribute_is_rejected_statically() -> None:
    violations = check_program("def f(m):\n    m['Points'].get = print\n", SKILLS)
    assert [str(v) for v in violations] == [
        "line 2: attribute access '.get' is not allowed (only calls of append, extend, get, "
        "index, items, keys, values)"
    ]


def test_long_error_messages_are_capped() -> None:
    scene, f = _cell()
    source = _polishing_source().replace(
        "    transport_1(workpiece, machine_1, machine_2, robot)",
        "    {}['x' * 100000]\n    transport_1(workpiece, machine_1, machine_2, robot)",
        1,
    )
    result = execute(scene, f, source)
    assert result.error is not None and result.error.kind is ErrorKind.RUNTIME
    assert len(result.error.message) < 2_100 and result.error.message.endswith("[...]")


def test_a_job_that_cannot_be_sent_is_a_clean_sandbox_error() -> None:
    result = run_job({"scene": object()}, Limits())
    assert result["error"]["kind"] == "sandbox"


def test_the_length_limit_grows_with_the_plan_and_stays_a_limit() -> None:
    from imr.sandbox.static import MAX_PROGRAM_CHARS, max_program_chars

    calls = "".join(f"home('Robot {i}')\n" for i in range(20_000))  # ~300 kB of calls
    assert len(calls) > MAX_PROGRAM_CHARS
    refused = check_program(calls, SKILLS)
    assert refused and "longer than" in refused[0].message
    assert not any("longer than" in v.message for v in check_program(calls, SKILLS, 20_000))
    runaway = calls * (max_program_chars(20_000) // len(calls) + 1)  # still refused
    assert check_program(runaway, SKILLS, 20_000)[0].message.startswith("the program is longer")
