"""imr: industrial multi-robot task planning and program generation (IMR-LLM).

The pipeline's stages as functions (imported on first use, so `import imr` stays fast):

    plan = imr.plan_task(scene, "Polish all workpieces ...")     # -> PlanResult
    options = imr.readings(scene, "W2 wants a polish pls")        # readings to confirm
    plan = imr.plan_goals(scene, goals)                           # the same, from a GoalSpec
    result, f = imr.schedule(scene, plan.plan, solver="cpsat")    # -> SolveResult, F
    source = imr.generate_program(scene, plan.plan, f)            # -> program text
    outcome = imr.execute(scene, f, source)                       # -> ExecutionResult
    run = imr.run(scene, "Polish all workpieces ...")             # all of the above
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"
_API = ("plan_task", "readings", "plan_goals", "schedule", "generate_program", "execute", "run")


def __getattr__(name: str) -> Any:
    if name in _API:
        from imr import api

        return getattr(api, name)
    raise AttributeError(f"module 'imr' has no attribute {name!r}")


__all__ = ["__version__", *_API]
