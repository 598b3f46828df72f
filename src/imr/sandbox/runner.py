"""Running a job in a separate, limited process and reading back its JSON result.

The child lowers its own CPU-time and address-space limits before any program code
runs; the parent enforces the wall-clock timeout and turns every way the child can die
(killed for CPU time, out of memory, timeout, crash, garbage on stdout) into a result
with an error of kind "limit" or "sandbox", so one bad program never takes the caller
down.
"""

from __future__ import annotations

import atexit
import json
import signal
import subprocess
import sys
import tempfile
import threading
from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class Limits:
    cpu_seconds: int = 5
    memory_mb: int = 768
    wall_seconds: float = 20.0
    recursion: int = 400
    output_chars: int = 20_000

    @classmethod
    def for_plan(cls, operations: int) -> Limits:
        """The default limits, grown with the plan: a cell of thousands of operations
        runs thousands of function calls, each a few milliseconds of simulation. They
        stay limits: a program that loops is still stopped, only later."""
        extra = max(operations - 300, 0)
        return cls(
            cpu_seconds=5 + extra // 100,
            memory_mb=768 + extra // 4,
            wall_seconds=20.0 + extra / 50,
        )


def _failure(kind: str, message: str) -> dict[str, Any]:
    return {"executable": False, "error": {"kind": kind, "message": message}}


def _explain_exit(code: int, stderr: str, limits: Limits) -> dict[str, Any]:
    if code in (-signal.SIGXCPU, -signal.SIGKILL):
        return _failure("limit", f"CPU time limit of {limits.cpu_seconds} s exceeded")
    if "MemoryError" in stderr:
        return _failure("limit", f"memory limit of {limits.memory_mb} MB exceeded")
    last = stderr.strip().splitlines()[-1:] or [f"exit code {code}"]
    return _failure("sandbox", f"the sandbox process failed: {last[0][:300]}")


#: The sandbox process's entry point: the execution engine's side of the job (named, not
#: imported: the sandbox sits below execution and runs whatever that module runs).
CHILD = "imr.execution.child"
_COMMAND = [sys.executable, "-I", "-m", CHILD]
_ENV = {"PATH": "/usr/bin:/bin", "PYTHONHASHSEED": "0"}


def _spawn(cwd: str) -> subprocess.Popen[str]:
    """A sandbox process in `cwd`, waiting for its job on stdin."""
    return subprocess.Popen(
        _COMMAND, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True, cwd=cwd, env=_ENV,
    )  # fmt: skip


class Warm:
    """A sandbox process started ahead of its job, so that its start-up (a Python and
    imr's modules) overlaps the work before it; the program's limits still apply from
    the moment the job arrives, since the process sets them itself after reading it.
    Used once; `close` stops it if no job came."""

    def __init__(self) -> None:
        self._dir = tempfile.TemporaryDirectory(prefix="imr-sandbox-")
        self.proc: subprocess.Popen[str] | None = _spawn(self._dir.name)

    def take(self) -> subprocess.Popen[str] | None:
        proc, self.proc = self.proc, None
        return proc

    def close(self) -> None:
        proc = self.take()
        if proc is not None:
            proc.kill()
            proc.communicate()
        self._dir.cleanup()

    def __enter__(self) -> Warm:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


_spare: Warm | None = None
_spare_lock = threading.Lock()


def prestart() -> None:
    """Start a sandbox process now for this process's next run (`spare`). The command
    line calls it before it loads the run command, so that the sandbox's start-up
    overlaps imr's own; a spare nobody takes is stopped at exit."""
    global _spare
    with _spare_lock:
        if _spare is None:
            _spare = Warm()
            atexit.register(_spare.close)


def spare() -> Warm:
    """The process `prestart` started, or a new one."""
    global _spare
    with _spare_lock:
        taken, _spare = _spare, None
    return taken if taken is not None else Warm()


def run_job(job: dict[str, Any], limits: Limits, warm: Warm | None = None) -> dict[str, Any]:
    """Send `job` to a sandbox process (`warm`'s, when given and unused, else a fresh
    one); always returns a result dict."""
    try:
        payload = json.dumps({**job, "limits": asdict(limits)})
    except (TypeError, ValueError) as exc:
        return _failure("sandbox", f"the job cannot be sent to the sandbox: {exc}")
    proc = warm.take() if warm is not None else None
    if proc is not None:
        return _talk(proc, payload, limits)
    with tempfile.TemporaryDirectory(prefix="imr-sandbox-") as cwd:
        return _talk(_spawn(cwd), payload, limits)


def _talk(proc: subprocess.Popen[str], payload: str, limits: Limits) -> dict[str, Any]:
    try:
        stdout, stderr = proc.communicate(payload, timeout=limits.wall_seconds)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return _failure("limit", f"wall-clock timeout of {limits.wall_seconds:g} s exceeded")
    except BaseException:  # Ctrl-C, say: the sandbox never outlives its caller
        proc.kill()
        proc.communicate()
        raise
    if proc.returncode != 0:
        return _explain_exit(proc.returncode, stderr, limits)
    try:
        result = json.loads(stdout)
    except json.JSONDecodeError:
        return _failure("sandbox", "the sandbox process returned no readable result")
    return result if isinstance(result, dict) else _failure("sandbox", "malformed result")
