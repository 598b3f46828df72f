"""Executing a program P in the simulated cell, following the schedule graph F.

`execute` is the only way imr runs a program: it checks the program statically, then
hands scene, operations and program to a sandbox process, which runs the engine
(`imr.execution.engine`) and returns an `ExecutionResult`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from imr.execution.host import ON_FAULT, execute
    from imr.execution.result import (
        ErrorKind,
        ExecutionError,
        ExecutionResult,
        FaultRecord,
        StopRecord,
        TraceEntry,
    )
    from imr.sandbox import Limits

#: Where each name lives: loaded when first used, so that the sandbox process, which
#: imports `imr.execution.engine` only, does not load the host side and its models.
_HOME = {
    "ON_FAULT": "imr.execution.host",
    "execute": "imr.execution.host",
    "ErrorKind": "imr.execution.result",
    "ExecutionError": "imr.execution.result",
    "ExecutionResult": "imr.execution.result",
    "FaultRecord": "imr.execution.result",
    "StopRecord": "imr.execution.result",
    "TraceEntry": "imr.execution.result",
    "Limits": "imr.sandbox",
}


def __getattr__(name: str) -> Any:
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOME[name]), name)
    globals()[name] = value
    return value


__all__ = [
    "ON_FAULT",
    "ErrorKind",
    "ExecutionError",
    "ExecutionResult",
    "FaultRecord",
    "Limits",
    "StopRecord",
    "TraceEntry",
    "execute",
]
