"""The LLM options every command that may call a model shares."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Annotated

import typer

from imr.cli.core import command_resource
from imr.llm import LLMConfig, OpenAIBackend
from imr.llm.local import LOCAL_MODEL, resolve_local

ModelOpt = Annotated[
    str | None,
    typer.Option(
        "--model",
        help="Model name (or IMR_LLM_MODEL); 'local' runs the bundled Gemma 3 270M here.",
        show_default=False,
    ),
]
BaseUrlOpt = Annotated[
    str | None,
    typer.Option(
        "--base-url", help="OpenAI-compatible endpoint (or OPENAI_BASE_URL).", show_default=False
    ),
]
CacheOpt = Annotated[
    Path | None,
    typer.Option(
        "--cache",
        help="SQLite response cache (default: IMR_LLM_CACHE or ~/.cache/imr/llm.sqlite).",
        show_default=False,
    ),
]
NoCacheOpt = Annotated[bool, typer.Option("--no-cache", help="Do not read or write the cache.")]
OfflineOpt = Annotated[bool, typer.Option("--offline", help="Answer only from the cache.")]


def llm_config(
    model: str | None,
    base_url: str | None,
    cache: Path | None,
    offline: bool,
    no_cache: bool = False,
) -> LLMConfig:
    config = LLMConfig.from_env(
        model=model, base_url=base_url, cache=cache, offline=offline or None
    )
    config = replace(config, cache=None) if no_cache else config
    if config.model == LOCAL_MODEL:  # llama.cpp's server, up until the command ends
        config = command_resource(resolve_local(config))
    return config


def backend(
    model: str | None,
    base_url: str | None,
    cache: Path | None,
    offline: bool,
    no_cache: bool = False,
) -> OpenAIBackend:
    return OpenAIBackend(llm_config(model, base_url, cache, offline, no_cache))
