"""The LLM options every command that may call a model shares."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from imr.llm import LLMConfig, OpenAIBackend

ModelOpt = Annotated[
    str | None, typer.Option("--model", help="Model name (or IMR_LLM_MODEL).", show_default=False)
]
BaseUrlOpt = Annotated[
    str | None,
    typer.Option(
        "--base-url", help="OpenAI-compatible endpoint (or OPENAI_BASE_URL).", show_default=False
    ),
]
CacheOpt = Annotated[
    Path | None, typer.Option("--cache", help="SQLite response cache file.", show_default=False)
]
OfflineOpt = Annotated[bool, typer.Option("--offline", help="Answer only from the cache.")]


def llm_config(
    model: str | None, base_url: str | None, cache: Path | None, offline: bool
) -> LLMConfig:
    return LLMConfig.from_env(model=model, base_url=base_url, cache=cache, offline=offline or None)


def backend(
    model: str | None, base_url: str | None, cache: Path | None, offline: bool
) -> OpenAIBackend:
    return OpenAIBackend(llm_config(model, base_url, cache, offline))
