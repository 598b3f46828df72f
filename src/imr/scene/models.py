"""The scene S = {R, M, W} of Section III-B as strict pydantic models.

These models check shapes and values only. Cross-references (a robot's workspace names a
real machine, a workpiece sits on exactly one machine, ...) are checked by
`imr.scene.checks`, which `imr.scene.parse_scene` always runs.
"""

from __future__ import annotations

from functools import cached_property
from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    PositiveFloat,
    StringConstraints,
    model_validator,
)

from imr.scene.vocabulary import (
    UNLIMITED_BY_DEFAULT,
    Device,
    MachineKind,
    OperationType,
    ProcessState,
)

Id = Annotated[str, StringConstraints(strip_whitespace=True, min_length=1)]


def _point_length(value: tuple[float, ...]) -> tuple[float, ...]:
    if len(value) not in (3, 6):
        raise ValueError(
            f"a point needs 3 numbers (x, y, z) or 6 (x, y, z, rx, ry, rz), not {len(value)}"
        )
    return value


Point = Annotated[tuple[float, ...], AfterValidator(_point_length)]  # x, y, z [, rx, ry, rz]
Position = tuple[float, float]


class Strict(BaseModel):
    """Base for input models: unknown fields are errors, instances are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Arm(Strict):
    """The arm's kinematic model and how its base stands in the cell, for the 3D check
    (`imr check3d`, the sim3d extra): the base sits at the robot's `position`, `height`
    metres above the floor, turned `yaw` degrees about the vertical."""

    model: Id = Field(
        description="A bundled arm (kuka_iiwa, xarm6, panda) or the path of a URDF file."
    )
    height: float = Field(default=0.0, description="Base height above the floor, in metres.")
    yaw: float = Field(
        default=0.0, description="Base rotation about the vertical, in degrees (0: facing +x)."
    )


class Robot(Strict):
    """A robot arm: what it carries and which machines it can reach."""

    id: Id
    devices: list[Device] = Field(
        default_factory=list, description="External devices the robot carries and controls."
    )
    workspace: list[Id] = Field(
        default_factory=list, description="Ids of the machines inside the robot's reach."
    )
    position: Position | None = Field(default=None, description="Optional layout position.")
    speed: float | None = Field(
        default=None,
        gt=0,
        description="Travel speed in layout units (metres) per second. With it, a transport "
        "lasts handling time + distance between the machines' positions / speed + handling "
        "time, in seconds.",
    )
    handling_time: float = Field(
        default=0.0,
        ge=0,
        description="Seconds to pick a part, and again to place it (camera, approach, grasp).",
    )
    arm: Arm | None = Field(
        default=None,
        description="Optional arm model and base pose for the 3D check; needs 'position'.",
    )

    def carries(self, device: Device) -> bool:
        return device in self.devices

    def reaches(self, machine_id: str) -> bool:
        return machine_id in self.workspace


class Machine(Strict):
    """A machine of the cell: a pallet, a conveyor belt, a processing table, a bin, ..."""

    id: Id
    kind: MachineKind
    operations: list[OperationType] = Field(
        default_factory=lambda: [OperationType.TRANSPORT],
        description="Operation types the machine hosts; 'transport' means workpieces can be "
        "picked from and placed on it.",
    )
    exclusive: bool = Field(
        default=True,
        description="Serves one processing operation at a time (transports are limited by "
        "capacity instead).",
    )
    capacity: int | None = Field(
        default=None,
        ge=1,
        description="Workpieces it holds at once; null means unlimited. When omitted: "
        "unlimited for pallets, conveyor belts and bins, 1 for every other kind.",
    )
    mounted_camera: bool = Field(default=False, description="A camera is mounted above it.")
    taught_pick: bool = Field(
        default=False,
        description="Parts on it sit at known positions (nests, locating pins, a tray), so a "
        "robot picks them at taught points, without a camera.",
    )
    taught_paths: list[OperationType] = Field(
        default_factory=list,
        description="Processes whose tool path is taught on this machine (polish, weld, bevel, "
        "assemble; the fixture holds the part), so they run without a camera.",
    )
    workpieces: list[Id] = Field(
        default_factory=list, description="Ids of the workpieces on it at the start."
    )
    points: dict[Id, Point] = Field(
        default_factory=dict, description="Named points (photo point, place point, ...)."
    )
    process_times: dict[OperationType, float] = Field(
        default_factory=dict,
        description='Seconds each process takes on this machine, e.g. {"polish": 90}.',
    )
    process_times_by_type: dict[str, dict[OperationType, float]] = Field(
        default_factory=dict,
        description="Seconds per process for one workpiece type (its 'type'), overriding "
        'process_times: {"housing": {"polish": 120}}.',
    )
    position: Position | None = Field(default=None, description="Optional layout position.")
    size: tuple[PositiveFloat, PositiveFloat, PositiveFloat] | None = Field(
        default=None,
        description="Its box in the 3D check: length (along x), width (along y) and height, "
        "in metres; a machine holding several parts has its places spread along the longer "
        "side. When omitted: 0.4 m square (0.3 m per place along x), as high as its lowest "
        "point less 2 cm.",
    )

    @model_validator(mode="before")
    @classmethod
    def _default_capacity(cls, data: Any) -> Any:
        if isinstance(data, dict) and "capacity" not in data:
            try:
                kind = MachineKind(str(data.get("kind")))
            except ValueError:
                return data  # the kind error is reported by field validation
            data = {**data, "capacity": None if kind in UNLIMITED_BY_DEFAULT else 1}
        return data

    def hosts(self, op_type: OperationType) -> bool:
        return op_type in self.operations


class Workpiece(Strict):
    """A part to be processed."""

    id: Id
    type: str = Field(min_length=1, description="Free-form part type, e.g. 'steel plate'.")
    location: Id | None = Field(
        default=None,
        description="Machine it starts on. Optional: machines list their workpieces; when "
        "given, both must agree.",
    )
    states: list[ProcessState] = Field(
        default_factory=list, description="Process states it already has."
    )
    assemble_onto: Id | None = Field(
        default=None, description="For assembly: the workpiece this part is mounted onto."
    )


class Zone(Strict):
    """An interference zone: the access area of one or more machines, entered by one robot
    at a time (the cell's interlocks). An operation that reaches into a machine of the
    zone holds the zone for its whole duration (a transport: both its ends' zones)."""

    id: Id
    machines: list[Id] = Field(min_length=1, description="Machines whose access area it is.")


class Scene(Strict):
    """An industrial cell: robots R, machines M and workpieces W."""

    name: str = ""
    description: str = ""
    robots: list[Robot] = Field(min_length=1)
    machines: list[Machine] = Field(min_length=1)
    workpieces: list[Workpiece] = Field(default_factory=list)
    zones: list[Zone] = Field(
        default_factory=list,
        description="Interference zones: regions that at most one robot occupies at a time.",
    )

    @property
    def timed(self) -> bool:
        """The scene gives times (process times or robot speeds): schedules are in seconds."""
        return any(m.process_times or m.process_times_by_type for m in self.machines) or any(
            r.speed is not None for r in self.robots
        )

    @cached_property
    def robots_by_id(self) -> dict[str, Robot]:
        return {r.id: r for r in self.robots}

    @cached_property
    def machines_by_id(self) -> dict[str, Machine]:
        return {m.id: m for m in self.machines}

    @cached_property
    def workpieces_by_id(self) -> dict[str, Workpiece]:
        return {w.id: w for w in self.workpieces}

    @cached_property
    def parts_onto(self) -> dict[str, list[str]]:
        """Workpiece id -> the workpieces assembled or welded onto it, in scene order."""
        out: dict[str, list[str]] = {}
        for w in self.workpieces:
            if w.assemble_onto is not None:
                out.setdefault(w.assemble_onto, []).append(w.id)
        return out

    @cached_property
    def initial_location(self) -> dict[str, str]:
        """Workpiece id -> id of the machine it starts on."""
        where = {w.id: w.location for w in self.workpieces if w.location is not None}
        for machine in self.machines:
            for wp in machine.workpieces:
                where[wp] = machine.id
        return {k: v for k, v in where.items() if v is not None}
