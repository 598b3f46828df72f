"""The symbolic cell simulator that robot programs run against."""

from imr.simulator.world import (
    PROGRAM_FILENAME,
    ConflictError,
    Fact,
    MachineData,
    SkillError,
    World,
)

__all__ = ["PROGRAM_FILENAME", "ConflictError", "Fact", "MachineData", "SkillError", "World"]
