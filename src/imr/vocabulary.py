"""Moved to `imr.scene.vocabulary`; this module keeps the old import path working for one
release (new code imports `imr.scene.vocabulary`)."""

from imr.scene.vocabulary import (
    REQUIRED_DEVICES,
    RESULT_STATE,
    UNLIMITED_BY_DEFAULT,
    Device,
    MachineKind,
    OperationType,
    ProcessState,
)

__all__ = [
    "REQUIRED_DEVICES",
    "RESULT_STATE",
    "UNLIMITED_BY_DEFAULT",
    "Device",
    "MachineKind",
    "OperationType",
    "ProcessState",
]
