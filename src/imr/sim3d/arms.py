"""The arm models a robot may name: the three PyBullet ships (KUKA LBR iiwa 7, UFactory
xArm 6, Franka Emika Panda) or any URDF file. Pure data: no PyBullet import."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from imr.errors import Problem, SceneError


@dataclass(frozen=True)
class ArmModel:
    """How to load an arm and where its tool is.

    `urdf` is relative to PyBullet's data folder for bundled arms, a path otherwise.
    `tool_link` is the link whose frame the tool hangs from (None: the last link);
    `tool_length` is how far the tool's tip is beyond that frame, along its z axis (a
    gripper or a spindle on a bare flange). `reach` is the data sheet's reach in metres from
    the shoulder, `shoulder` metres above the base, used only to explain why a point is out
    of reach (and to skip IK on points far beyond it).
    """

    name: str
    urdf: str
    bundled: bool
    tool_link: int | None
    tool_length: float
    reach: float | None
    title: str
    shoulder: float = 0.0  # metres from the base up to the shoulder, where reach is measured


BUNDLED: dict[str, ArmModel] = {
    m.name: m
    for m in (
        ArmModel("kuka_iiwa", "kuka_iiwa/model.urdf", True, 6, 0.10, 0.80, "KUKA LBR iiwa 7", 0.34),
        ArmModel("xarm6", "xarm/xarm6_robot.urdf", True, 6, 0.10, 0.70, "UFactory xArm 6", 0.267),
        ArmModel("panda", "franka_panda/panda.urdf", True, 11, 0.0, 0.855, "Franka Panda", 0.333),
    )
}


def arm_model(name: str, where: str = "arm.model") -> ArmModel:
    """The bundled model `name`, or a URDF file at that path; an input error otherwise."""
    if name in BUNDLED:
        return BUNDLED[name]
    if name.lower().endswith(".urdf"):
        path = Path(name).expanduser()
        if not path.is_file():
            raise SceneError("scene", [Problem(where, f"no URDF file at {name!r}")])
        return ArmModel(path.stem, str(path.resolve()), False, None, 0.0, None, path.name)
    choices = f"use one of {', '.join(BUNDLED)} or the path of a .urdf file"
    raise SceneError("scene", [Problem(where, f"unknown arm model {name!r}; {choices}")])
