"""Moved to `imr.graph.timing`; this module keeps the old import path working for one
release (new code imports `imr.graph.timing`)."""

from imr.graph.timing import (
    MAX_DURATION,
    durations,
    process_seconds,
    seconds,
    transport_seconds,
)

__all__ = [
    "MAX_DURATION",
    "durations",
    "process_seconds",
    "seconds",
    "transport_seconds",
]
