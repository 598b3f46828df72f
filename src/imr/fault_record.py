"""Moved to `imr.execution.fault_record`; this module keeps the old import path working for one
release (new code imports `imr.execution.fault_record`)."""

from imr.execution.fault_record import (
    ROBOT,
    CellAtStop,
    FaultFile,
    RobotAtStop,
    RunFolderError,
    WorkpieceAtStop,
    check_fault_file,
)

__all__ = [
    "ROBOT",
    "CellAtStop",
    "FaultFile",
    "RobotAtStop",
    "RunFolderError",
    "WorkpieceAtStop",
    "check_fault_file",
]
