"""Faults on purpose: the simulator told to fail a skill call, as a real cell does.

A real cell fails in a few ways, and each leaves the cell in its own state:

- `not_found`: a camera does not find what it looks for (a perception skill); nothing
  moved, the part is where it was.
- `dropped`: a gripper loses the part it carries (a move while holding one); the part is
  gone from the cell (on the floor, out of reach), and the gripper is empty.
- `device_error`: a tool or gripper does not respond (`control_device`, a processing
  skill); nothing changed, the process did not happen.
- `robot_stopped`: the operator stops the robot (any skill); it stays where it is,
  holding what it holds.

A fault is asked for at one skill call of one operation (`O4:detect_object`, the first
call; `O4:detect_object#2`, the second; `:kind` to choose the kind, else the natural
one for that skill; a kind the call cannot have, such as `dropped` with an empty
gripper, falls back to the natural one), or for every skill call with a seeded
probability. The plan travels
to the sandbox as JSON (`to_json`), and `Injector` is what the skills consult there.
"""

from __future__ import annotations

import random
import re
from collections.abc import Collection
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from imr.errors import UserError

PERCEPTION = frozenset(
    {"detect_object", "detect_boundary", "detect_weld_seam", "detect_bevel_edge"}
)
PROCESSING = frozenset({"polish_along", "weld_along_seam", "bevel_along_edge", "insert_part"})
#: Where a part lies once it has been dropped: no machine, out of the plan's reach.
DROPPED = "dropped"


class FaultKind(StrEnum):
    NOT_FOUND = "not_found"
    DROPPED = "dropped"
    DEVICE_ERROR = "device_error"
    ROBOT_STOPPED = "robot_stopped"


def possible_kinds(skill: str, holding: bool) -> tuple[FaultKind, ...]:
    """The kinds of fault a call of `skill` can have (`holding`: the robot holds a part)."""
    kinds: list[FaultKind] = []
    if skill in PERCEPTION:
        kinds.append(FaultKind.NOT_FOUND)
    if skill == "move_by_path" and holding:
        kinds.append(FaultKind.DROPPED)
    if skill == "control_device" or skill in PROCESSING:
        kinds.append(FaultKind.DEVICE_ERROR)
    kinds.append(FaultKind.ROBOT_STOPPED)
    return tuple(kinds)


@dataclass(frozen=True)
class FaultAt:
    """Fail the `occurrence`-th call of `skill` within `operation`."""

    operation: str
    skill: str
    occurrence: int = 1
    kind: FaultKind | None = None  # None: the first of possible_kinds

    def __str__(self) -> str:
        text = f"{self.operation}:{self.skill}"
        text += f"#{self.occurrence}" if self.occurrence != 1 else ""
        return text + (f":{self.kind.value}" if self.kind else "")


_SPEC = re.compile(r"^(?P<op>[^:#\s]+):(?P<skill>[a-z_]+)(?:#(?P<n>\d+))?(?::(?P<kind>[a-z_]+))?$")


def parse_fault(text: str, skills: Collection[str]) -> FaultAt:
    """`O4:detect_object`, `O4:move_by_path#2`, `O4:move_by_path:dropped`. `skills`:
    the skill names a fault may name (the caller passes `imr.skills.SKILLS`: the skills
    apply the faults, so this module, below them, does not import them)."""
    match = _SPEC.match(text.strip())
    if match is None:
        raise UserError(f"--fail {text!r}: write OPERATION:SKILL[#N][:KIND], e.g. O4:detect_object")
    skill = match["skill"]
    if skill not in skills:
        raise UserError(f"--fail {text!r}: no skill {skill!r} (skills: {', '.join(skills)})")
    kind = None
    if match["kind"]:
        try:
            kind = FaultKind(match["kind"])
        except ValueError:
            names = ", ".join(k.value for k in FaultKind)
            raise UserError(f"--fail {text!r}: no fault kind {match['kind']!r} ({names})") from None
    occurrence = int(match["n"] or 1)
    if occurrence < 1:
        raise UserError(f"--fail {text!r}: #N counts calls from 1 (#1 is the first)")
    return FaultAt(match["op"], skill, occurrence, kind)


@dataclass(frozen=True)
class FaultPlan:
    """Which faults to inject: given calls, and each call with `probability` (seeded)."""

    at: tuple[FaultAt, ...] = ()
    probability: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        if not 0.0 <= self.probability <= 1.0:
            raise UserError(f"fault probability {self.probability} must be between 0 and 1")

    @property
    def active(self) -> bool:
        return bool(self.at) or self.probability > 0

    def to_json(self) -> dict[str, Any]:
        return {
            "at": [
                {
                    "operation": f.operation,
                    "skill": f.skill,
                    "occurrence": f.occurrence,
                    "kind": None if f.kind is None else f.kind.value,
                }
                for f in self.at
            ],
            "probability": self.probability,
            "seed": self.seed,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> FaultPlan:
        at = tuple(
            FaultAt(
                f["operation"],
                f["skill"],
                int(f.get("occurrence", 1)),
                None if f.get("kind") is None else FaultKind(f["kind"]),
            )
            for f in data.get("at", [])
        )
        return cls(at, float(data.get("probability", 0.0)), int(data.get("seed", 0)))


@dataclass
class Injector:
    """Decides, call by call, whether a skill fails and how (inside the sandbox)."""

    plan: FaultPlan
    calls: dict[tuple[str, str], int] = field(default_factory=dict)
    fired: bool = False

    def __post_init__(self) -> None:
        self.rng = random.Random(self.plan.seed)

    def fault_for(self, operation: str | None, skill: str, holding: bool) -> FaultKind | None:
        """The fault of this call, or None. At most one fault fires in a run: after it
        the cell is stopped, and what runs on is independent of it."""
        if self.fired or operation is None:
            return None
        key = (operation, skill)
        self.calls[key] = self.calls.get(key, 0) + 1
        kinds = possible_kinds(skill, holding)
        for wanted in self.plan.at:
            if (wanted.operation, wanted.skill, wanted.occurrence) == (
                operation,
                skill,
                self.calls[key],
            ):
                self.fired = True
                return wanted.kind if wanted.kind in kinds else kinds[0]
        if self.plan.probability > 0 and self.rng.random() < self.plan.probability:
            self.fired = True
            return self.rng.choice(kinds)
        return None
