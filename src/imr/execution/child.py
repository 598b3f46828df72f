"""Entry point of the sandbox process: `python -I -m imr.execution.child`.

Reads one JSON job from stdin, lowers its own limits (CPU time, address space, file
size), runs the program through the execution engine, and writes one JSON result to
stdout. The program never sees this module: it runs with a restricted namespace, after
passing the static check again here.
"""

from __future__ import annotations

import json
import resource
import sys
from typing import Any


def _limit(cpu_seconds: int, memory_mb: int) -> None:
    resource.setrlimit(resource.RLIMIT_CPU, (cpu_seconds, cpu_seconds + 1))
    memory = memory_mb * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def main() -> None:
    # imr's own modules load first, before any job arrives: a process started ahead
    # (`imr.sandbox.runner.Warm`) has them ready when the program comes.
    from imr.execution.engine import OpRun, run_program
    from imr.sandbox.static import check_program
    from imr.scene.models import Scene
    from imr.skills import SKILLS

    job: dict[str, Any] = json.load(sys.stdin)
    out = sys.stdout
    sys.stdout = sys.stderr  # nothing but the result may reach the parent's stdout

    scene = Scene.model_validate(job["scene"])
    ops = [OpRun(**{**o, "after": tuple(o["after"])}) for o in job["operations"]]
    violations = check_program(job["program"], SKILLS, len(job.get("operations") or ()))
    sys.setrecursionlimit(job["limits"]["recursion"])
    _limit(job["limits"]["cpu_seconds"], job["limits"]["memory_mb"])
    if violations:
        first = violations[0]
        result: dict[str, Any] = {
            "executable": False,
            "error": {"kind": "static", "line": first.line, "message": first.message},
        }
    else:
        result = run_program(
            scene,
            ops,
            job["program"],
            job["limits"]["output_chars"],
            faults=job.get("faults"),
            on_fault=job.get("on_fault", "continue"),
            start=job.get("start"),
        )
    out.write(json.dumps(result))
    out.flush()


if __name__ == "__main__":
    main()
