"""Moved to `imr.graph.schedules`; this module keeps the old import path working for one
release (new code imports `imr.graph.schedules`)."""

from imr.graph.schedules import (
    FINISH,
    WAIT,
    Cell,
    Schedule,
    Slot,
    robot_timeline,
)

__all__ = [
    "FINISH",
    "WAIT",
    "Cell",
    "Schedule",
    "Slot",
    "robot_timeline",
]
