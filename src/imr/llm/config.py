"""An LLM endpoint is configuration, not a class: a model name, a base URL and a key.

Flags win over the environment: `IMR_LLM_MODEL`, `OPENAI_BASE_URL`, `OPENAI_API_KEY`,
`IMR_LLM_MAX_TOKENS`.
Any OpenAI-compatible server works by URL: OpenAI, vLLM, Ollama, llama.cpp, LM Studio.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path

from imr.errors import UserError

DEFAULT_BASE_URL = "https://api.openai.com/v1"


def default_cache_path() -> Path:
    if os.environ.get("IMR_LLM_CACHE"):
        return Path(os.environ["IMR_LLM_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "imr" / "llm.sqlite"


def _int_env(name: str) -> int | None:
    value = os.environ.get(name, "").strip()
    if not value:
        return None
    if not value.isdigit() or int(value) < 1:
        raise UserError(f"{name}={value!r}: expected a whole number of tokens, at least 1")
    return int(value)


LOCAL_PLACEHOLDER_KEY = "not-needed"  # local servers accept any key


@dataclass(frozen=True)
class LLMConfig:
    model: str | None = None
    base_url: str | None = None
    api_key: str | None = None
    temperature: float = 0.0
    timeout: float = 120.0  # seconds per request
    max_retries: int = 4  # on rate limits, timeouts and 5xx
    backoff: float = 1.0  # first wait in seconds, doubled each retry
    cache: Path | None = None  # SQLite response cache; None disables it
    offline: bool = False  # answer only from the cache
    max_tokens: int | None = None  # generation cap per answer; None: the server's own

    @classmethod
    def from_env(cls, **flags: object) -> LLMConfig:
        """Flags given (not None) override the environment. The response cache is on by
        default, in `IMR_LLM_CACHE` or `$XDG_CACHE_HOME/imr/llm.sqlite`."""
        env = cls(
            model=os.environ.get("IMR_LLM_MODEL") or None,
            base_url=os.environ.get("OPENAI_BASE_URL") or None,
            api_key=os.environ.get("OPENAI_API_KEY") or None,
            cache=default_cache_path(),
            max_tokens=_int_env("IMR_LLM_MAX_TOKENS"),
        )
        given = {k: v for k, v in flags.items() if v is not None}
        return replace(env, **given)  # type: ignore[arg-type]

    @property
    def configured(self) -> bool:
        """A model is named; without one, imr uses its offline paths."""
        return bool(self.model)

    @property
    def is_local(self) -> bool:
        url = self.base_url or ""
        return any(h in url for h in ("://127.0.0.1", "://localhost", "://[::1]"))

    def endpoint(self) -> str:
        return self.base_url or DEFAULT_BASE_URL
