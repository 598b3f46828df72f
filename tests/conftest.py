"""Shared fixtures, and a guard that fails any network access other than loopback.

Tests may start their own servers on 127.0.0.1 (the LLM layer's tests do); anything else
(a real API, a package index, DNS for a remote host) is a bug in the test.
"""

from __future__ import annotations

import socket
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from imr.plan import TaskPlan
    from imr.scene import Scene

ROOT = Path(__file__).resolve().parents[1]  # the repository
DATA = Path(__file__).parent / "data"
_LOOPBACK = {"127.0.0.1", "::1", "localhost"}
_real_connect = socket.socket.connect
_real_create_connection = socket.create_connection
_real_getaddrinfo = socket.getaddrinfo


class NetworkAccessError(AssertionError):
    pass


def _host(address: Any) -> str | None:
    if isinstance(address, tuple) and address:
        return str(address[0])
    return None  # AF_UNIX paths and the like stay local


def _guarded_connect(self: socket.socket, address: Any) -> Any:
    host = _host(address)
    if host is not None and host not in _LOOPBACK:
        raise NetworkAccessError(f"test tried to connect to {address!r}")
    return _real_connect(self, address)


def _guarded_getaddrinfo(host: Any, *args: Any, **kwargs: Any) -> Any:
    if host is not None and str(host) not in _LOOPBACK:
        raise NetworkAccessError(f"test tried to resolve {host!r}")
    return _real_getaddrinfo(host, *args, **kwargs)


@pytest.fixture(autouse=True)
def no_network(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.setattr(socket.socket, "connect", _guarded_connect)
    monkeypatch.setattr(socket, "getaddrinfo", _guarded_getaddrinfo)
    yield


@pytest.fixture
def data_dir() -> Path:
    return DATA


@pytest.fixture
def llm_server() -> Iterator[Any]:
    """A scripted OpenAI-compatible server on 127.0.0.1 (see tests/llm_server.py)."""
    from tests.llm_server import serve

    with serve() as server:
        yield server


@pytest.fixture(autouse=True)
def isolated_llm_environment(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """No test sees the developer's model settings or shares an LLM response cache."""
    for name in ("IMR_LLM_MODEL", "OPENAI_BASE_URL", "OPENAI_API_KEY", "IMR_LLM_CACHE"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg-cache"))


# -- the browser (the report's and the web app's tests) ---------------------------------

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    if not CHROMIUM.exists():
        pytest.fail(f"Chromium is missing at {CHROMIUM}: the report tests open reports in "
                    "headless Chromium. Install it with `apt-get install -y chromium` (as root; "
                    ".ci/run does this).", pytrace=False)  # fmt: skip
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail("playwright is missing: install the dev tools (pip install -e '.[dev]')")
    with sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS, headless=True)
        yield chromium
        chromium.close()


def polishing_with(parts: int) -> tuple[Scene, TaskPlan]:
    """The polishing example's cell with `parts` plates, and the plan its goals compile to."""
    from imr.examples.generate import polishing_cell
    from imr.goals import GoalSpec, compile_goals

    grown = polishing_cell(parts)
    ids = [w.id for w in grown.workpieces]
    wanted = {"processes": ["polish"], "destination": "Conveyor belt"}
    goals = GoalSpec.model_validate({"goals": [{"workpiece": i, **wanted} for i in ids]})
    return grown, compile_goals(grown, goals).plan
