"""The LLM layer against a real local OpenAI-compatible server with scripted answers."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from imr.llm.backend import LLMConfigError, LLMUnavailableError, OpenAIBackend
from imr.llm.config import LLMConfig
from imr.llm.parse import ParseError, extract_json, extract_python, strip_thinking
from tests.llm_server import Reply, ScriptedLLM

HELLO = [{"role": "user", "content": "hello"}]
SCHEMA = {"type": "object", "properties": {"x": {"type": "integer"}}, "required": ["x"]}


def backend(server: ScriptedLLM, **overrides: Any) -> OpenAIBackend:
    config = LLMConfig(model="scripted", base_url=server.url, api_key="k", backoff=0.01)
    return OpenAIBackend(replace(config, **overrides))


def test_a_plain_answer_and_its_token_counts(llm_server: ScriptedLLM) -> None:
    llm_server.add(Reply("hi there", prompt_tokens=5, completion_tokens=2))
    llm = backend(llm_server)
    assert llm.complete(HELLO, stage="plan").text == "hi there"
    assert llm.usage.to_json() == {
        "plan": {"calls": 1, "cached": 0, "prompt_tokens": 5, "completion_tokens": 2}
    }
    assert llm_server.chat_requests[0]["messages"] == HELLO
    assert llm_server.chat_requests[0]["model"] == "scripted"


def test_structured_output_asks_for_the_json_schema(llm_server: ScriptedLLM) -> None:
    llm_server.add('{"x": 1}')
    backend(llm_server).complete(HELLO, schema=SCHEMA)
    fmt = llm_server.chat_requests[0]["response_format"]
    assert fmt == {"type": "json_schema", "json_schema": {"name": "answer", "schema": SCHEMA}}


def test_a_server_that_refuses_json_schema_gets_json_object_and_it_is_remembered(
    llm_server: ScriptedLLM,
) -> None:
    def refuse_json_schema(request: dict[str, Any]) -> Reply:
        fmt = request.get("response_format", {})
        return Reply("unsupported", 500) if fmt.get("type") == "json_schema" else Reply('{"x": 2}')

    llm_server.add(refuse_json_schema, refuse_json_schema, refuse_json_schema)
    llm = backend(llm_server)
    assert llm.complete(HELLO, schema=SCHEMA).text == '{"x": 2}'
    assert llm.complete(HELLO, schema=SCHEMA).text == '{"x": 2}'
    kinds = [r.get("response_format", {}).get("type") for r in llm_server.chat_requests]
    assert kinds == ["json_schema", "json_object", "json_object"]
    assert "JSON Schema" in llm_server.chat_requests[1]["messages"][-1]["content"]


def test_a_server_that_refuses_every_response_format_gets_the_schema_in_the_prompt(
    llm_server: ScriptedLLM,
) -> None:
    def refuse(request: dict[str, Any]) -> Reply:
        return Reply("no", 400) if "response_format" in request else Reply('{"x": 3}')

    llm_server.add(refuse, refuse, refuse)
    assert backend(llm_server).complete(HELLO, schema=SCHEMA).text == '{"x": 3}'
    assert "response_format" not in llm_server.chat_requests[-1]


def test_rate_limit_then_success_is_retried(llm_server: ScriptedLLM) -> None:
    llm_server.add(Reply("slow down", 429), Reply("slow down", 429), "ok")
    assert backend(llm_server).complete(HELLO).text == "ok"
    assert len(llm_server.chat_requests) == 3


def test_server_errors_that_persist_end_in_a_clear_error(llm_server: ScriptedLLM) -> None:
    llm_server.add(*[Reply("boom", 503)] * 3)
    with pytest.raises(LLMUnavailableError, match="kept failing after 3 attempts"):
        backend(llm_server, max_retries=2).complete(HELLO)


def test_timeouts_are_retried_then_reported(llm_server: ScriptedLLM) -> None:
    llm_server.add(Reply("late", delay=1.0), Reply("late", delay=1.0))
    with pytest.raises(LLMUnavailableError, match="APITimeoutError"):
        backend(llm_server, timeout=0.2, max_retries=1).complete(HELLO)


def test_unknown_model_and_refused_key_are_configuration_errors(llm_server: ScriptedLLM) -> None:
    llm_server.add(Reply("no such model", 404), Reply("bad key", 401))
    with pytest.raises(LLMConfigError, match="model 'scripted' is not served"):
        backend(llm_server).complete(HELLO)
    with pytest.raises(LLMConfigError, match="refused the API key"):
        backend(llm_server).complete(HELLO)


def test_an_unreachable_url_is_a_configuration_error() -> None:
    config = LLMConfig(model="m", base_url="http://127.0.0.1:9/v1", api_key="k", max_retries=1,
                       backoff=0.01)  # fmt: skip
    with pytest.raises(LLMConfigError, match=re.escape("cannot reach http://127.0.0.1:9/v1")):
        OpenAIBackend(config).complete(HELLO)


def test_a_missing_key_for_a_cloud_endpoint_is_reported_before_any_request() -> None:
    with pytest.raises(LLMConfigError, match="no API key"):
        OpenAIBackend(LLMConfig(model="gpt-4o"))
    with pytest.raises(LLMConfigError, match="no model configured"):
        OpenAIBackend(LLMConfig())


def test_the_cache_answers_a_repeat_without_a_request(
    llm_server: ScriptedLLM, tmp_path: Path
) -> None:
    llm_server.add("first answer")
    cache = tmp_path / "cache.sqlite"
    assert backend(llm_server, cache=cache).complete(HELLO).text == "first answer"
    again = backend(llm_server, cache=cache)
    done = again.complete(HELLO, stage="plan")
    assert done.text == "first answer" and done.cached
    assert len(llm_server.chat_requests) == 1
    assert again.usage.to_json()["plan"]["cached"] == 1


def test_offline_fails_clearly_on_a_cache_miss(llm_server: ScriptedLLM, tmp_path: Path) -> None:
    llm = backend(llm_server, cache=tmp_path / "c.sqlite", offline=True)
    with pytest.raises(LLMConfigError, match="--offline: no cached answer"):
        llm.complete(HELLO)
    assert llm_server.chat_requests == []


def test_config_from_environment_and_flags(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("IMR_LLM_MODEL", "qwen3:32b")
    monkeypatch.setenv("OPENAI_BASE_URL", "http://localhost:11434/v1")
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    config = LLMConfig.from_env()
    assert (config.model, config.base_url, config.configured, config.is_local) == (
        "qwen3:32b", "http://localhost:11434/v1", True, True,
    )  # fmt: skip
    assert LLMConfig.from_env(model="other").model == "other"
    monkeypatch.delenv("IMR_LLM_MODEL")
    assert not LLMConfig.from_env().configured


@pytest.mark.parametrize(
    "text",
    [
        '{"x": 1}',
        '```json\n{"x": 1}\n```',
        '<think>The user wants x. {"x": 0} is wrong.</think>\n{"x": 1}',
        'Here is the plan:\n```\n{"x": 1}\n```\nHope this helps.',
        'Sure! {"x": 1} is my answer.',
    ],
)
def test_json_is_found_in_what_models_write(text: str) -> None:
    assert extract_json(text) == {"x": 1}


def test_no_json_is_a_parse_error_fit_for_the_model() -> None:
    with pytest.raises(ParseError, match="reply with one JSON object"):
        extract_json("<think>hmm</think> I cannot do that.")


def test_python_is_found_in_fences_after_thinking() -> None:
    text = "<think>plan the code</think>\nHere:\n```python\nx = 1\n```\n"
    assert extract_python(text) == "x = 1\n"
    assert strip_thinking("<think>unterminated") == ""
    assert json.loads(json.dumps(extract_json("[1, 2]"))) == [1, 2]


def test_a_cache_written_before_finish_reasons_still_answers(tmp_path: Path) -> None:
    import sqlite3

    from imr.llm.cache import ResponseCache, cache_key

    path = tmp_path / "old.sqlite"
    parts = {"model": "m", "messages": [{"role": "user", "content": "hi"}]}
    with sqlite3.connect(path) as db:  # the table as the first release wrote it
        db.execute("CREATE TABLE answers (key TEXT PRIMARY KEY, text TEXT)")
        db.execute("INSERT INTO answers VALUES (?, ?)", (cache_key(parts), "old answer"))
    cache = ResponseCache(path)
    assert cache.get(parts) == ("old answer", None)
    cache.put(parts, "cut", "length")
    assert ResponseCache(path).get(parts) == ("cut", "length")


def test_an_old_cache_migrated_by_another_process_meanwhile_still_opens(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Bench workers open one cache at the same moment: each may see the old table, and
    the one that adds the column second must not fail (CI once lost 24 bench tests to
    "duplicate column name: finish"). Here the other process wins between the look and
    the change: the look still sees the old table, the column is already there."""
    import sqlite3

    import imr.llm.cache as cache_module

    path = tmp_path / "old.sqlite"
    with sqlite3.connect(path) as db:
        db.execute("CREATE TABLE answers (key TEXT PRIMARY KEY, text TEXT, finish TEXT)")
    monkeypatch.setattr(cache_module, "_columns", lambda db: {"key", "text"})
    cache = cache_module.ResponseCache(path)
    parts = {"model": "m", "messages": []}
    cache.put(parts, "an answer", "stop")
    assert cache.get(parts) == ("an answer", "stop")
