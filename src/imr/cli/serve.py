"""`imr serve`: the cell in the browser, on this machine."""

from __future__ import annotations

import ipaddress
from typing import Annotated

import typer

from imr.cli.core import app, friendly, out
from imr.cli.llm_options import BaseUrlOpt, CacheOpt, ModelOpt, NoCacheOpt, OfflineOpt, llm_config
from imr.errors import UserError


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@app.command("serve")
@friendly
def serve_command(
    port: Annotated[
        int, typer.Option(help="Port to listen on, 0 to 65535 (0: any free one).", min=0, max=65535)
    ] = 8300,
    host: Annotated[str, typer.Option(help="Address to bind (loopback by default).")] = "127.0.0.1",
    allow_remote: Annotated[
        bool, typer.Option(help="Allow a non-loopback --host (anyone who reaches it can run jobs).")
    ] = False,
    jobs: Annotated[int, typer.Option(help="Runs at once, each in a worker.")] = 2,
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    cache: CacheOpt = None,
    offline: OfflineOpt = False,
    no_cache: NoCacheOpt = False,
) -> None:
    """Serve the web app: load a cell, check what was understood, watch it run."""
    if not _loopback(host) and not allow_remote:
        raise UserError(f"--host {host} is not a loopback address: add --allow-remote to serve it")
    if jobs < 1:
        raise UserError("--jobs must be at least 1")
    import uvicorn

    from imr.llm import OpenAIBackend
    from imr.serve import JobManager, create_app

    config = llm_config(model, base_url, cache, offline, no_cache)
    llm = OpenAIBackend(config) if config.configured else None
    where = f"with model {config.model}" if llm else "offline (no model: the offline planner)"
    out.print(f"imr serve: http://{host}:{port}/ {where}; Ctrl-C stops it", markup=False)
    hosts = None if allow_remote else ["127.0.0.1", "localhost", "::1", "[::1]", host]
    manager = JobManager(jobs)
    app = create_app(manager, llm, allowed_hosts=hosts)
    try:
        uvicorn.run(app, host=host, port=port, log_level="warning")
    finally:  # however it stops (Ctrl-C, a port in use, an error): its job files go
        manager.close()
