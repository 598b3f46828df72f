"""The fixed vocabulary shared by scenes, plans and programs: devices, machine kinds,
operation types, process states, and which device each operation type needs."""

from __future__ import annotations

from enum import StrEnum


class Device(StrEnum):
    """External devices a robot can carry and switch on or off."""

    MAGNETIC_GRIPPER = "magnetic_gripper"
    VACUUM_GRIPPER = "vacuum_gripper"
    POLISHING_TOOL = "polishing_tool"
    WELDING_GUN = "welding_gun"
    BEVELING_TOOL = "beveling_tool"
    SCREWDRIVER = "screwdriver"
    ASSEMBLY_TOOL = "assembly_tool"
    HANDHELD_CAMERA = "handheld_camera"


class MachineKind(StrEnum):
    """What a machine is. The kind sets defaults (capacity); behaviour comes from fields."""

    PALLET = "pallet"
    CONVEYOR_BELT = "conveyor_belt"
    POLISHING_TABLE = "polishing_table"
    WELDING_TABLE = "welding_table"
    BEVELING_STATION = "beveling_station"
    ASSEMBLY_FIXTURE = "assembly_fixture"
    BIN = "bin"
    OTHER = "other"


class OperationType(StrEnum):
    """The five operation types of the paper (Section III-A)."""

    TRANSPORT = "transport"
    POLISH = "polish"
    WELD = "weld"
    BEVEL = "bevel"
    ASSEMBLE = "assemble"


class ProcessState(StrEnum):
    """States a workpiece gains from processing operations."""

    POLISHED = "polished"
    WELDED = "welded"
    BEVELED = "beveled"
    ASSEMBLED = "assembled"


#: Kinds whose capacity defaults to unlimited; every other kind holds one workpiece.
UNLIMITED_BY_DEFAULT = frozenset({MachineKind.CONVEYOR_BELT, MachineKind.BIN, MachineKind.PALLET})

#: For each operation type, the devices of which the robot needs at least one.
REQUIRED_DEVICES: dict[OperationType, frozenset[Device]] = {
    OperationType.TRANSPORT: frozenset({Device.MAGNETIC_GRIPPER, Device.VACUUM_GRIPPER}),
    OperationType.POLISH: frozenset({Device.POLISHING_TOOL}),
    OperationType.WELD: frozenset({Device.WELDING_GUN}),
    OperationType.BEVEL: frozenset({Device.BEVELING_TOOL}),
    OperationType.ASSEMBLE: frozenset({Device.SCREWDRIVER, Device.ASSEMBLY_TOOL}),
}

#: The state a processing operation gives its workpiece.
RESULT_STATE: dict[OperationType, ProcessState] = {
    OperationType.POLISH: ProcessState.POLISHED,
    OperationType.WELD: ProcessState.WELDED,
    OperationType.BEVEL: ProcessState.BEVELED,
    OperationType.ASSEMBLE: ProcessState.ASSEMBLED,
}
