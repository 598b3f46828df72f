"""A real local model, end to end: llama.cpp's OpenAI-compatible server with the bundled
Gemma 3 270M, driven through the ordinary backend.

A 270M model mostly plans wrongly. These tests do not ask it to be right: they assert that
every answer it gives is parsed or rejected with a reason, that nothing invalid reaches
the scheduler or the simulator, that the cache replays a run without a request, and that
`imr run` ends in a clear report. The tests marked `local_llm` need the `local` extra
(the README's test command installs it); `pytest -m "not local_llm"` leaves them out.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import openai
import pytest
import typer
from typer.testing import CliRunner

from imr import pipeline
from imr.cli import app
from imr.cli.core import command_resource, friendly
from imr.errors import InternalError, ModelError
from imr.examples import example_file
from imr.execution import execute as real_execute
from imr.graph import build_graph as real_graph
from imr.llm import Completion, LLMConfig, Message, OpenAIBackend, Usage
from imr.llm import backend as backend_module
from imr.llm.local import (
    BUNDLED_ALIAS,
    LOCAL_MAX_TOKENS,
    LocalModelError,
    LocalServer,
    free_port,
    resolve_local,
    served_models,
    start_local_server,
)
from imr.pipeline import RunOptions, run
from imr.plan.validate import check_plan
from imr.planners.goal import GoalPlanner
from imr.planners.imr import CUT_OFF, ImrPlanner, _read
from imr.programs.render import parse_program
from imr.sandbox.static import check_program
from imr.scene import load_scene
from imr.skills import SKILLS

local_llm = pytest.mark.local_llm
#: Short answers keep each call to seconds; a cut-off answer is one more mistake to reject.
TEST_MAX_TOKENS = 256


@pytest.fixture(scope="module")
def server() -> Iterator[LocalServer]:
    started = start_local_server(port=free_port())
    yield started
    started.stop()


@pytest.fixture(scope="module")
def shared_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The planner's answers, kept for the pipeline test (the same prompt): one model call
    fewer per round for the suite, and the pipeline still sees only real answers."""
    return tmp_path_factory.mktemp("local-llm") / "cache.sqlite"


@pytest.fixture(autouse=True)
def fresh_mode_memory(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(backend_module, "_MODE_MEMORY", {})


def polishing() -> tuple[Any, str]:
    scene = load_scene(example_file("polishing", "scene.json"))
    return scene, example_file("polishing", "instruction.txt").read_text().strip()


@dataclass
class Recording:
    """The real backend, with every request's messages and every answer kept."""

    inner: OpenAIBackend
    requests: list[list[Message]] = field(default_factory=list)
    answers: list[Completion] = field(default_factory=list)
    usage: Usage = field(init=False)

    def __post_init__(self) -> None:
        self.usage = self.inner.usage

    def complete(
        self, messages: Sequence[Message], *, schema: dict[str, Any] | None = None,
        stage: str = "llm",
    ) -> Completion:  # fmt: skip
        self.requests.append(list(messages))
        done = self.inner.complete(messages, schema=schema, stage=stage)
        self.answers.append(done)
        return done


def backend(server: LocalServer, cache: Path | None = None) -> OpenAIBackend:
    return OpenAIBackend(server.config(LLMConfig(cache=cache, max_tokens=TEST_MAX_TOKENS)))


# -- without a server --------------------------------------------------------------------


def test_a_model_other_than_local_passes_through() -> None:
    config = LLMConfig(model="gpt-4o", base_url="http://127.0.0.1:9/v1")
    with resolve_local(config) as resolved:
        assert resolved == config


def test_offline_local_needs_no_server_and_uses_the_bundled_alias(tmp_path: Path) -> None:
    with resolve_local(LLMConfig(model="local", offline=True, cache=tmp_path / "c")) as c:
        assert c.model == BUNDLED_ALIAS
        assert c.max_tokens == LOCAL_MAX_TOKENS
        assert c.base_url is not None and c.base_url.startswith("http://127.0.0.1:")


def test_a_missing_gguf_file_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(LocalModelError, match="no such GGUF file"):
        start_local_server(tmp_path / "nope.gguf")


def test_nothing_listening_is_no_models() -> None:
    assert served_models(f"http://127.0.0.1:{free_port()}/v1", timeout=0.5) is None


def test_max_tokens_from_the_environment_must_be_a_count(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("IMR_LLM_MAX_TOKENS", "300")
    assert LLMConfig.from_env().max_tokens == 300
    monkeypatch.setenv("IMR_LLM_MAX_TOKENS", "lots")
    with pytest.raises(Exception, match="IMR_LLM_MAX_TOKENS"):
        LLMConfig.from_env()


def test_serve_local_with_a_missing_model_is_one_line(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["llm", "serve-local", "--model", str(tmp_path / "x.gguf")])
    assert result.exit_code == 1
    assert result.stderr.strip() == f"error: {tmp_path / 'x.gguf'}: no such GGUF file"


def test_a_command_resource_is_left_when_the_command_ends_even_on_an_error() -> None:
    left: list[str] = []

    @contextmanager
    def resource() -> Iterator[str]:
        try:
            yield "server"
        finally:
            left.append("left")

    @friendly
    def command() -> None:
        assert command_resource(resource()) == "server" and not left
        raise ModelError("the model misbehaved")

    with pytest.raises(typer.Exit):
        command()
    assert left == ["left"]
    with pytest.raises(InternalError, match="outside a @friendly command"):
        command_resource(resource())


# -- with llama.cpp's server and the bundled model ---------------------------------------


@local_llm
def test_structured_output_falls_back_to_json_object_and_remembers_it(
    server: LocalServer,
) -> None:
    schema = {  # bounded, so that the grammar cannot let the model ramble past the cap
        "type": "object",
        "properties": {"robot": {"enum": ["Robot 1", "Robot 2"]}, "busy": {"type": "boolean"}},
        "required": ["robot", "busy"],
    }
    llm = backend(server)
    messages = [{"role": "user", "content": "Which robot polishes W1, and is it busy? JSON."}]
    answer = json.loads(llm.complete(messages, schema=schema).text)
    assert answer["robot"] in ("Robot 1", "Robot 2") and isinstance(answer["busy"], bool)
    # llama.cpp refuses json_schema with HTTP 500 and accepts json_object with a schema
    assert backend_module._MODE_MEMORY[(server.base_url, server.alias)] == 1
    assert llm.usage.calls == {"llm": 1} and llm.usage.completion_tokens["llm"] > 0


@local_llm
def test_every_planner_answer_is_a_valid_plan_or_rejected_with_reasons(
    server: LocalServer, shared_cache: Path
) -> None:
    scene, instruction = polishing()
    llm = Recording(backend(server, shared_cache))
    try:
        result = ImrPlanner(llm).plan(scene, instruction)
    except ModelError as exc:
        assert "still invalid after 2 repair round(s)" in str(exc)
        assert len(llm.answers) == 3
    else:
        assert check_plan(scene, result.plan) == []
        assert len(llm.answers) == result.attempts
    for i, done in enumerate(llm.answers):
        plan, problems = _read(done.text, scene)
        assert (plan is None) == bool(problems), done.text
        assert all(isinstance(p, str) and p for p in problems)
        if (plan is None or done.truncated) and i + 1 < len(llm.requests):
            repair = llm.requests[i + 1][-1]["content"]  # what went back to the model
            assert (CUT_OFF if done.truncated else problems[0]) in repair


@local_llm
def test_the_goal_planners_answers_name_only_the_scenes_ids(server: LocalServer) -> None:
    """The per-scene schema, enforced by llama.cpp's grammar: whatever the model means,
    it can only name this scene's workpieces and machines."""
    scene, instruction = polishing()
    llm = Recording(backend(server))
    try:
        result = GoalPlanner(llm).plan(scene, instruction)
    except ModelError as exc:
        assert "still unusable after 2 repair round(s)" in str(exc)
        assert len(llm.answers) == 3
    else:
        assert check_plan(scene, result.plan, flexible=True) == []
        assert len(llm.answers) == result.attempts and result.goals is not None
    machines = set(scene.machines_by_id)
    for done in llm.answers:
        if done.truncated:
            continue
        for goal in json.loads(done.text)["goals"]:
            assert goal["workpiece"] in scene.workpieces_by_id, done.text
            assert goal.get("destination") in machines | {None}, done.text
            for process in goal.get("processes", []):
                assert process.get("machine") in machines | {None}, done.text


@local_llm
def test_no_invalid_plan_or_program_reaches_the_scheduler_or_the_simulator(
    server: LocalServer, shared_cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    scene, instruction = polishing()
    graphs: list[Any] = []
    executed: list[str] = []

    def guarded_graph(scene_: Any, plan: Any) -> Any:  # the scheduler's only way in
        assert check_plan(scene_, plan) == []
        graphs.append(plan)
        return real_graph(scene_, plan)

    def guarded_execute(scene_: Any, f: Any, source: str) -> Any:  # the simulator's
        assert check_program(source, SKILLS) == []
        parse_program(source)
        executed.append(source)
        return real_execute(scene_, f, source)

    monkeypatch.setattr(pipeline, "build_graph", guarded_graph)
    monkeypatch.setattr(pipeline, "execute", guarded_execute)
    llm = backend(server, shared_cache)
    result = run(scene, instruction, RunOptions(planner="imr", generator="llm", llm=llm))
    assert len(graphs) == (result.planned is not None)
    assert len(executed) == (result.execution is not None)
    if result.planned is None:
        assert result.failed_stage == "plan" and result.graph is None
    else:
        assert check_plan(scene, result.planned.plan) == []
    if result.failed_stage == "program":  # the checker rejected every program it wrote
        assert result.execution is None
        assert str(result.error).startswith("no acceptable program after")
    if result.execution is not None:  # only a program that passed the simulation check
        assert result.execution.executable and not result.missed
    assert result.error is not None or result.ok
    plan_usage = result.summary()["llm_usage"]["plan"]
    assert plan_usage["calls"] + plan_usage["cached"] >= 1


@local_llm
def test_imr_run_with_the_local_model_ends_in_a_report_and_replays_from_the_cache(
    tmp_path: Path,
) -> None:
    args = ["run", "--example", "polishing", "--planner", "imr", "--generator", "llm",
            "--model", "local", "--cache", str(tmp_path / "cache.sqlite")]  # fmt: skip
    env = {"IMR_LLM_MAX_TOKENS": str(TEST_MAX_TOKENS)}
    first = CliRunner().invoke(app, [*args, "--out", str(tmp_path / "first")], env=env)
    assert first.exit_code in (0, 1, 3), first.output  # done, bad answer, no schedule
    assert "Traceback" not in first.output
    assert first.exception is None or isinstance(first.exception, SystemExit)
    assert first.exit_code == 0 or "\nerror: " in "\n" + first.output
    summary = json.loads((tmp_path / "first" / "summary.json").read_text())
    assert (tmp_path / "first" / "report.html").is_file()
    made = summary["llm_usage"]["plan"]["calls"]
    assert made >= 1 and summary["llm_usage"]["plan"]["cached"] == 0
    # --offline: no server is started and any request it had to make would fail the run
    again = CliRunner().invoke(app, [*args, "--offline", "--out", str(tmp_path / "again")], env=env)
    assert again.exit_code == first.exit_code, again.output
    replay = json.loads((tmp_path / "again" / "summary.json").read_text())
    assert replay["llm_usage"]["plan"]["calls"] == 0
    assert replay["llm_usage"]["plan"]["cached"] == made
    assert replay["error"] == summary["error"] and replay["reached"] == summary["reached"]


@local_llm
def test_serve_local_prints_the_endpoint_answers_and_stops_on_ctrl_c() -> None:
    port = free_port()
    command = [sys.executable, "-c", "from imr.cli import main; main()",
               "llm", "serve-local", "--port", str(port)]  # fmt: skip
    env = {**os.environ, "COLUMNS": "200", "PYTHONUNBUFFERED": "1"}
    process = subprocess.Popen(command, stdout=subprocess.PIPE, text=True, env=env)
    assert process.stdout is not None
    lines: list[str] = []
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and not any("OPENAI_BASE_URL" in x for x in lines):
        line = process.stdout.readline()
        if not line:
            break
        lines.append(line.strip())
    url = f"http://127.0.0.1:{port}/v1"
    assert f"export OPENAI_BASE_URL={url}" in lines, lines
    client = openai.OpenAI(base_url=url, api_key="not-needed")
    assert BUNDLED_ALIAS in [m.id for m in client.models.list().data]
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=30) == 0
    assert served_models(url, timeout=0.5) is None


@local_llm
def test_a_file_that_is_not_a_model_ends_the_server_with_its_reason(tmp_path: Path) -> None:
    bad = tmp_path / "notes.gguf"
    bad.write_bytes(b"these are not weights" * 100)
    with pytest.raises(LocalModelError, match="exited with code") as caught:
        start_local_server(bad, port=free_port(), ready_timeout=60)
    message = str(caught.value)
    assert "Failed to load model from file" in message and "notes.gguf" in message
    assert "\n" not in message  # one line, not the server's traceback


@local_llm
def test_a_wrong_port_for_a_running_server_is_refused(server: LocalServer) -> None:
    with pytest.raises(LocalModelError, match="already in use"):
        start_local_server(port=server.port)


@local_llm
def test_a_plain_text_answer_reports_its_usage_and_finish_reason(server: LocalServer) -> None:
    llm = OpenAIBackend(replace(server.config(LLMConfig()), max_tokens=16, cache=None))
    done = llm.complete([{"role": "user", "content": "Say hello."}])
    # the 270M model may well answer nothing at all (seen here): legal, and for the
    # planner just one more answer to reject; the usage and finish reason still come back
    assert done.prompt_tokens > 0 and done.completion_tokens <= 16
    assert done.finish in ("stop", "length") and done.truncated == (done.finish == "length")
