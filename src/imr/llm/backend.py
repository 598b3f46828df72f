"""The OpenAI-compatible backend on the official `openai` client.

Structured output is asked for in the strongest form the server accepts, falling back
when it refuses: `response_format` json_schema, then json_object with the schema, then the
schema in the prompt only. What worked is remembered per endpoint and model. Rate limits,
timeouts, connection failures and 5xx answers are retried with exponential backoff.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

from imr.errors import ImrError, UserError
from imr.llm.cache import ResponseCache
from imr.llm.config import LOCAL_PLACEHOLDER_KEY, LLMConfig

if TYPE_CHECKING:
    import openai

Message = dict[str, str]
MODES = ("json_schema", "json_object", "prompt")


class LLMConfigError(UserError):
    """The endpoint configuration is wrong: no key, unknown model, unreachable URL."""


class LLMUnavailableError(ImrError):
    """The endpoint kept failing (rate limits, timeouts, server errors) after retries."""


class _ModeRefused(Exception):
    """The server rejected a response_format (llama.cpp answers json_schema with a 500)."""


@dataclass(frozen=True)
class Completion:
    text: str
    prompt_tokens: int = 0
    completion_tokens: int = 0
    cached: bool = False
    finish: str | None = None  # the server's finish_reason: "stop", "length", ...

    @property
    def truncated(self) -> bool:
        """The answer stopped at the token limit, not because the model was done."""
        return self.finish == "length"


@dataclass
class Usage:
    """Calls and tokens per pipeline stage, reported in every run."""

    calls: dict[str, int] = field(default_factory=dict)
    cached: dict[str, int] = field(default_factory=dict)
    prompt_tokens: dict[str, int] = field(default_factory=dict)
    completion_tokens: dict[str, int] = field(default_factory=dict)

    def add(self, stage: str, c: Completion) -> None:
        bucket = self.cached if c.cached else self.calls
        bucket[stage] = bucket.get(stage, 0) + 1
        self.prompt_tokens[stage] = self.prompt_tokens.get(stage, 0) + c.prompt_tokens
        self.completion_tokens[stage] = self.completion_tokens.get(stage, 0) + c.completion_tokens

    def to_json(self) -> dict[str, Any]:
        stages = sorted({*self.calls, *self.cached})
        return {
            s: {
                "calls": self.calls.get(s, 0),
                "cached": self.cached.get(s, 0),
                "prompt_tokens": self.prompt_tokens.get(s, 0),
                "completion_tokens": self.completion_tokens.get(s, 0),
            }
            for s in stages
        }


class LLM(Protocol):
    """Messages in, text out. `schema` asks for JSON matching a JSON Schema."""

    usage: Usage

    def complete(
        self,
        messages: Sequence[Message],
        *,
        schema: dict[str, Any] | None = None,
        stage: str = "llm",
    ) -> Completion: ...


_MODE_MEMORY: dict[tuple[str, str], int] = {}  # (endpoint, model) -> index into MODES


def _with_schema_prompt(messages: Sequence[Message], schema: dict[str, Any]) -> list[Message]:
    note = (
        "Answer with one JSON object that matches this JSON Schema, and nothing else:\n"
        + json.dumps(schema)
    )
    return [*messages, {"role": "system", "content": note}]


class OpenAIBackend:
    def __init__(
        self,
        config: LLMConfig,
        client: openai.OpenAI | None = None,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        if not config.model:
            raise LLMConfigError("no model configured: pass --model or set IMR_LLM_MODEL")
        key = config.api_key or (LOCAL_PLACEHOLDER_KEY if config.base_url else None)
        if key is None and not config.offline:
            raise LLMConfigError(
                "no API key: set OPENAI_API_KEY, or point OPENAI_BASE_URL at a local server"
            )
        self.config = config
        self.model: str = config.model
        import openai  # here, not at the top: an offline run never loads the client

        self.client = client or openai.OpenAI(
            base_url=config.endpoint(),
            api_key=key or LOCAL_PLACEHOLDER_KEY,
            timeout=config.timeout,
            max_retries=0,
        )
        self.cache = ResponseCache(config.cache) if config.cache else None
        self.usage = Usage()
        self._sleep = sleep

    def complete(
        self,
        messages: Sequence[Message],
        *,
        schema: dict[str, Any] | None = None,
        stage: str = "llm",
    ) -> Completion:
        key_parts = {"model": self.model, "messages": list(messages), "schema": schema,
                     "temperature": self.config.temperature}  # fmt: skip
        if self.config.max_tokens is not None:  # older cache entries stay valid without one
            key_parts["max_tokens"] = self.config.max_tokens
        if self.cache is not None:
            hit = self.cache.get(key_parts)
            if hit is not None:
                done = Completion(hit[0], cached=True, finish=hit[1])
                self.usage.add(stage, done)
                return done
        if self.config.offline:
            raise LLMConfigError(
                f"--offline: no cached answer for this {stage} request (run once online first)"
            )
        done = self._structured(messages, schema) if schema else self._call(messages, None)
        if self.cache is not None:
            self.cache.put(key_parts, done.text, done.finish)
        self.usage.add(stage, done)
        return done

    def _structured(self, messages: Sequence[Message], schema: dict[str, Any]) -> Completion:
        memory = (self.config.endpoint(), self.model)
        for mode in range(_MODE_MEMORY.get(memory, 0), len(MODES)):
            try:
                done = self._call(messages, schema, MODES[mode])
            except _ModeRefused:
                continue  # try a weaker form of structured output
            _MODE_MEMORY[memory] = mode
            return done
        raise LLMUnavailableError("no structured-output mode worked")  # unreachable in practice

    def _request(
        self, messages: Sequence[Message], schema: dict[str, Any] | None, mode: str
    ) -> dict[str, Any]:
        request: dict[str, Any] = {
            "model": self.model,
            "messages": list(messages),
            "temperature": self.config.temperature,
        }
        if self.config.max_tokens is not None:
            request["max_tokens"] = self.config.max_tokens
        if schema is not None and mode != "json_schema":
            request["messages"] = _with_schema_prompt(messages, schema)
        if schema is not None and mode == "json_schema":
            request["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": "answer", "schema": schema},
            }
        elif schema is not None and mode == "json_object":
            request["response_format"] = {"type": "json_object", "schema": schema}
        return request

    def _call(
        self, messages: Sequence[Message], schema: dict[str, Any] | None, mode: str = "prompt"
    ) -> Completion:
        import openai

        retryable = (openai.RateLimitError, openai.APITimeoutError, openai.APIConnectionError)
        request = self._request(messages, schema, mode)
        structured = "response_format" in request
        wait = self.config.backoff
        for attempt in range(self.config.max_retries + 1):
            try:
                return self._completion(self.client.chat.completions.create(**request))
            except openai.AuthenticationError:
                raise LLMConfigError(f"{self.config.endpoint()} refused the API key") from None
            except openai.NotFoundError:
                raise LLMConfigError(
                    f"model {self.model!r} is not served at {self.config.endpoint()} "
                    "(check --model / IMR_LLM_MODEL)"
                ) from None
            except (openai.BadRequestError, openai.UnprocessableEntityError) as exc:
                if structured:
                    raise _ModeRefused from None
                raise LLMUnavailableError(
                    f"the server rejected the request: {exc.message}"
                ) from None
            except openai.InternalServerError as exc:
                if structured:
                    raise _ModeRefused from None
                error: Exception = exc
            except retryable as exc:
                error = exc
            if attempt == self.config.max_retries:
                raise self._gave_up(error)
            self._sleep(wait)
            wait *= 2
        raise AssertionError("unreachable")

    def _gave_up(self, error: Exception) -> ImrError:
        import openai

        url = self.config.endpoint()
        if isinstance(error, openai.APIConnectionError) and not isinstance(
            error, openai.APITimeoutError
        ):
            return LLMConfigError(f"cannot reach {url} (is the server running?)")
        attempts = self.config.max_retries + 1
        return LLMUnavailableError(
            f"{url} kept failing after {attempts} attempts ({type(error).__name__})"
        )

    @staticmethod
    def _completion(response: Any) -> Completion:
        choice = response.choices[0] if response.choices else None
        text = (choice.message.content if choice is not None else None) or ""
        usage = response.usage
        return Completion(
            text,
            prompt_tokens=usage.prompt_tokens if usage else 0,
            completion_tokens=usage.completion_tokens if usage else 0,
            finish=getattr(choice, "finish_reason", None),
        )
