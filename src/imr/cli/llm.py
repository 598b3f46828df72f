"""`imr llm serve-local`: llama.cpp's OpenAI-compatible server with a local model."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from imr.cli.core import app, friendly, out
from imr.llm.local import DEFAULT_PORT, LocalModelError, start_local_server

llm_app = typer.Typer(help="Local models: an OpenAI-compatible server on this machine.")
app.add_typer(llm_app, name="llm")


@llm_app.command("serve-local")
@friendly
def serve_local_command(
    model: Annotated[
        Path | None,
        typer.Option(help="A GGUF file (default: the bundled Gemma 3 270M).", show_default=False),
    ] = None,
    port: Annotated[int, typer.Option(help="Port on 127.0.0.1.")] = DEFAULT_PORT,
    context: Annotated[int, typer.Option(help="Context length in tokens.")] = 8192,
) -> None:
    """Start llama.cpp's server on 127.0.0.1, wait until it answers, print how to use it,
    and serve until Ctrl-C."""
    server = start_local_server(model, port, context)
    assert server.process is not None
    out.print(f"llama.cpp serves {server.alias} at {server.base_url}", markup=False)
    out.print(f"export OPENAI_BASE_URL={server.base_url}", markup=False)
    out.print(f"export IMR_LLM_MODEL={server.alias}", markup=False)
    if model is None and port == DEFAULT_PORT:
        out.print("(or pass --model local to imr run / imr bench)", markup=False)
    out.print("Ctrl-C stops it.", markup=False)
    try:
        code = server.process.wait()
    except KeyboardInterrupt:
        server.stop()
        out.print("stopped.")
        return
    words = server.last_words()
    server.stop()
    raise LocalModelError(f"the server exited with code {code}: {words}")
