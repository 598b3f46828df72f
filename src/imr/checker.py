"""Moved to `imr.graph.checker`; this module keeps the old import path working for one
release (new code imports `imr.graph.checker`)."""

from imr.graph.checker import (
    FOREVER,
    check_schedule,
)

__all__ = [
    "FOREVER",
    "check_schedule",
]
