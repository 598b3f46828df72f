"""The kinematic cell in PyBullet: each armed robot's URDF at its base pose, each machine a
box. No dynamics: joints are set, never driven; contacts are distances between shapes.

One `Cell` owns one PyBullet client (DIRECT: no window, rendering on the CPU), so cells
in one process never share state. Use it as a context manager.
"""

from __future__ import annotations

import contextlib
import math
import random
from collections.abc import Iterator
from dataclasses import dataclass, field
from types import TracebackType
from typing import Any

from imr.errors import Problem, SceneError
from imr.scene.models import Scene
from imr.sim3d import pybullet
from imr.sim3d.arms import ArmModel, arm_model
from imr.sim3d.geometry import Box, Target, Vec, armed_robots, base_pose, machine_box

HOME_AHEAD, HOME_UP = 0.15, 0.6  # metres: the home pose's tool tip, ahead of and above the base
POSITION_TOLERANCE = 0.005  # metres: IK closer than this reaches the point
RESTARTS = 6  # random starts for IK when the home-based ones miss
ANGLE_TOLERANCE = 5.0  # degrees between the tool's axis and the one asked for
MACHINE_RGBA = (0.62, 0.66, 0.72, 1.0)
PEDESTAL_RGBA = (0.35, 0.36, 0.40, 1.0)


@dataclass
class Arm:
    """One robot's arm in the cell."""

    robot: str
    model: ArmModel
    body: int
    joints: list[int]  # movable joints, in PyBullet's order (the order IK answers in)
    lower: list[float]
    upper: list[float]
    tool: int
    base: Vec
    yaw: float
    home: list[float] = field(default_factory=list)


@dataclass(frozen=True)
class Solution:
    """The joint values IK found for a target and how far the tool ends from it."""

    q: tuple[float, ...]
    error: float  # metres from the tool tip to the target
    angle: float  # degrees between the tool axis and the target's

    @property
    def reached(self) -> bool:
        return self.error <= POSITION_TOLERANCE and self.angle <= ANGLE_TOLERANCE


def _quaternion(angles: Vec) -> Any:
    return pybullet().getQuaternionFromEuler([math.radians(a) for a in angles])


def _axis(quaternion: Any) -> Vec:
    """The z axis (the tool's direction) of a rotation."""
    m = pybullet().getMatrixFromQuaternion(quaternion)
    return (m[2], m[5], m[8])


class Cell:
    """The scene's armed robots and every machine, in a PyBullet client of their own."""

    def __init__(self, scene: Scene) -> None:
        self.pb = pybullet()
        self.scene = scene
        self.client = self.pb.connect(self.pb.DIRECT)
        self._solved: dict[tuple[str, Vec, Vec, Vec, int], Solution] = {}
        try:
            self.boxes: dict[str, Box] = {}
            self.machine_bodies: dict[str, int] = {}
            for i, machine in enumerate(scene.machines):
                if machine.position is None and not machine.points:
                    continue  # nothing says where it is; reach reports it if an arm needs it
                self._add_box(machine_box(machine, f"machines[{i}]"))
            self.arms: dict[str, Arm] = {}
            for robot in armed_robots(scene):
                self.arms[robot.id] = self._add_arm(robot.id, scene)
        except BaseException:
            self.close()
            raise

    # --- building -------------------------------------------------------------------------
    def _add_box(self, box: Box) -> None:
        pb, half = self.pb, [s / 2 for s in box.size]
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        look = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=half, rgbaColor=MACHINE_RGBA, physicsClientId=self.client
        )
        body = pb.createMultiBody(
            0, shape, look, [*box.centre, half[2]], physicsClientId=self.client
        )
        self.boxes[box.machine], self.machine_bodies[box.machine] = box, body

    def _add_pedestal(self, base: Vec) -> None:
        """A column under a raised base, drawn only: the arm's own base is what collides."""
        pb, half = self.pb, [0.09, 0.09, base[2] / 2]
        look = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=half, rgbaColor=PEDESTAL_RGBA, physicsClientId=self.client
        )
        pb.createMultiBody(0, -1, look, [base[0], base[1], half[2]], physicsClientId=self.client)

    def _add_arm(self, robot_id: str, scene: Scene) -> Arm:
        pb = self.pb
        index = next(i for i, r in enumerate(scene.robots) if r.id == robot_id)
        robot = scene.robots[index]
        assert robot.arm is not None
        where = f"robots[{index}].arm.model"
        model = arm_model(robot.arm.model, where)
        base, yaw = base_pose(robot)
        path = model.urdf
        if model.bundled:
            import pybullet_data

            path = f"{pybullet_data.getDataPath()}/{model.urdf}"
        if base[2] > 0:
            self._add_pedestal(base)
        try:
            body = pb.loadURDF(
                path,
                base,
                _quaternion((0.0, 0.0, yaw)),
                useFixedBase=True,
                physicsClientId=self.client,
            )
        except pb.error as exc:
            raise SceneError(
                "scene", [Problem(where, f"cannot load the arm {path!r} ({exc})")]
            ) from None
        joints, lower, upper = [], [], []
        for j in range(pb.getNumJoints(body, physicsClientId=self.client)):
            info = pb.getJointInfo(body, j, physicsClientId=self.client)
            if info[2] in (pb.JOINT_REVOLUTE, pb.JOINT_PRISMATIC):
                lo, hi = float(info[8]), float(info[9])
                if lo > hi:  # a joint without limits
                    lo, hi = -math.pi, math.pi
                joints.append(j)
                lower.append(lo)
                upper.append(hi)
        if not joints:
            raise SceneError("scene", [Problem(where, f"the arm {path!r} has no joints that move")])
        last = pb.getNumJoints(body, physicsClientId=self.client) - 1
        tool = model.tool_link if model.tool_link is not None else last
        arm = Arm(robot_id, model, body, joints, lower, upper, tool, base, yaw)
        arm.home = [
            0.0 if lo < -0.1 and hi > 0.1 else (lo + hi) / 2
            for lo, hi in zip(lower, upper, strict=True)
        ]
        heading = math.radians(yaw)
        ahead = (
            base[0] + HOME_AHEAD * math.cos(heading),
            base[1] + HOME_AHEAD * math.sin(heading),
            base[2] + HOME_UP,
        )
        arm.home = list(self.solve(arm, Target("home", ahead)).q)
        self.set(arm, arm.home)
        return arm

    # --- kinematics -----------------------------------------------------------------------
    def set(self, arm: Arm, q: list[float] | tuple[float, ...]) -> None:
        for joint, value in zip(arm.joints, q, strict=True):
            self.pb.resetJointState(arm.body, joint, value, physicsClientId=self.client)

    def tool_tip(self, arm: Arm) -> tuple[Vec, Vec]:
        """Where the tool's tip is and which way it points, at the arm's current joints."""
        state = self.pb.getLinkState(
            arm.body, arm.tool, computeForwardKinematics=True, physicsClientId=self.client
        )
        axis = _axis(state[5])
        x, y, z = (p + arm.model.tool_length * a for p, a in zip(state[4], axis, strict=True))
        return (x, y, z), axis

    def _seeds(self, arm: Arm, target: Target) -> list[list[float]]:
        """Where IK starts: the home pose, then the home pose with the first joint (the
        base's turn, on every serial arm) turned to face the target."""
        bearing = math.atan2(target.xyz[1] - arm.base[1], target.xyz[0] - arm.base[0])
        turn = (bearing - math.radians(arm.yaw) + math.pi) % (2 * math.pi) - math.pi
        turned = list(arm.home)
        turned[0] = min(max(arm.home[0] + turn, arm.lower[0]), arm.upper[0])
        return [list(arm.home), turned] if abs(turn) > 0.3 else [list(arm.home)]

    def solve(
        self, arm: Arm, target: Target, rounds: int = 8, restarts: int = RESTARTS
    ) -> Solution:
        """Inverse kinematics: joint values putting the tool's tip on the target with the
        target's tool angles, and how close they come. The home pose is the rest pose, so
        the answers of nearby targets are alike (motions between them stay short)."""
        key = (arm.robot, arm.base, target.xyz, target.angles, restarts)
        if key not in self._solved:
            rank = lambda s: (not s.reached, s.error, s.angle)  # noqa: E731
            best = min(
                (self._solve_from(arm, target, seed, rounds) for seed in self._seeds(arm, target)),
                key=rank,
            )
            shuffle = random.Random(len(self._solved))
            for _ in range(restarts if not best.reached else 0):
                seed = [
                    shuffle.uniform(lo, hi) for lo, hi in zip(arm.lower, arm.upper, strict=True)
                ]
                best = min(best, self._solve_from(arm, target, seed, rounds), key=rank)
                if best.reached:
                    break
            self._solved[key] = best
        self.set(arm, arm.home)
        return self._solved[key]

    def _solve_from(self, arm: Arm, target: Target, seed: list[float], rounds: int) -> Solution:
        pb = self.pb
        orientation = _quaternion(target.angles)
        axis = _axis(orientation)
        flange = [c - arm.model.tool_length * a for c, a in zip(target.xyz, axis, strict=True)]
        ranges = [hi - lo for lo, hi in zip(arm.lower, arm.upper, strict=True)]
        self.set(arm, seed)
        best = Solution(tuple(seed), math.inf, 180.0)
        for _ in range(rounds):
            if best.error < 0.05:  # close: refine without the pull towards the rest pose
                raw = pb.calculateInverseKinematics(
                    arm.body,
                    arm.tool,
                    flange,
                    orientation,
                    maxNumIterations=200,
                    residualThreshold=1e-6,
                    physicsClientId=self.client,
                )
            else:
                raw = pb.calculateInverseKinematics(
                    arm.body,
                    arm.tool,
                    flange,
                    orientation,
                    lowerLimits=arm.lower,
                    upperLimits=arm.upper,
                    jointRanges=ranges,
                    restPoses=seed,
                    maxNumIterations=200,
                    residualThreshold=1e-6,
                    physicsClientId=self.client,
                )
            q = tuple(
                min(max(v, lo), hi) for v, lo, hi in zip(raw, arm.lower, arm.upper, strict=True)
            )
            self.set(arm, q)
            tip, tool_axis = self.tool_tip(arm)
            error = math.dist(tip, target.xyz)
            cos = max(-1.0, min(1.0, sum(a * b for a, b in zip(axis, tool_axis, strict=True))))
            found = Solution(q, error, math.degrees(math.acos(cos)))
            if (found.error, found.angle) < (best.error, best.angle):
                best = found
            if best.reached and best.error < 1e-3:
                break
        return best

    @contextlib.contextmanager
    def standing_at(self, arm: Arm, base: Vec) -> Iterator[None]:
        """The arm's base moved to `base` for a moment (to try where it could stand)."""
        before = arm.base
        self._place_base(arm, base)
        try:
            yield
        finally:
            self._place_base(arm, before)

    def _place_base(self, arm: Arm, base: Vec) -> None:
        """Put the base link's frame at `base`. PyBullet moves a body by its centre of mass,
        which URDFs often put away from the link's frame, so that offset is added back."""
        pb, client = self.pb, self.client
        info = pb.getDynamicsInfo(arm.body, -1, physicsClientId=client)
        frame = _quaternion((0.0, 0.0, arm.yaw))
        position, orientation = pb.multiplyTransforms(base, frame, info[3], info[4])
        pb.resetBasePositionAndOrientation(arm.body, position, orientation, physicsClientId=client)
        arm.base = base

    # --- contacts -------------------------------------------------------------------------
    def closest(self, a: int, b: int, margin: float) -> tuple[float, Vec] | None:
        """The distance between two bodies when below `margin` (negative: they overlap) and
        where on the first they come closest; None when they are further apart."""
        points = self.pb.getClosestPoints(a, b, margin, physicsClientId=self.client)
        if not points:
            return None
        nearest = min(points, key=lambda p: p[8])
        return float(nearest[8]), tuple(nearest[5])

    # --- life -----------------------------------------------------------------------------
    def close(self) -> None:
        if self.client >= 0:
            self.pb.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> Cell:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
