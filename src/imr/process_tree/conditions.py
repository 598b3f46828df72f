"""Machine-checkable node conditions, so a branch can be chosen without a model.

A condition is `always`, or clauses joined by `and`, each optionally preceded by `not`:

    robot carries <device>              e.g. robot carries handheld_camera
    machine_1 has mounted_camera        (or machine_2; also taught_pick, taught_polish, ...)
    workpiece has assemble_onto

They are checked against the operation's robot, machines and workpiece.
"""

from __future__ import annotations

from dataclasses import dataclass

from imr.scene.models import Machine, Robot, Workpiece
from imr.scene.vocabulary import RESULT_STATE, Device


class ConditionError(ValueError):
    """A condition that does not follow the grammar."""


@dataclass(frozen=True)
class Context:
    robot: Robot
    machine_1: Machine
    machine_2: Machine | None
    workpiece: Workpiece


@dataclass(frozen=True)
class Clause:
    negated: bool
    subject: str  # robot, machine_1, machine_2, workpiece
    verb: str  # carries, has
    obj: str

    def holds(self, ctx: Context) -> bool:
        return self._truth(ctx) != self.negated

    def _truth(self, ctx: Context) -> bool:
        if self.subject == "robot":
            return Device(self.obj) in ctx.robot.devices
        if self.subject == "workpiece":
            return ctx.workpiece.assemble_onto is not None
        machine = ctx.machine_1 if self.subject == "machine_1" else ctx.machine_2
        if machine is None:
            return False
        if self.obj == "mounted_camera":
            return machine.mounted_camera
        if self.obj == "taught_pick":
            return machine.taught_pick
        return self.obj.removeprefix("taught_") in {op.value for op in machine.taught_paths}

    def __str__(self) -> str:
        return f"{'not ' if self.negated else ''}{self.subject} {self.verb} {self.obj}"


#: What a machine can have: a camera, taught pick points, a taught path per process.
MACHINE_FEATURES = {
    "mounted_camera",
    "taught_pick",
    *(f"taught_{op.value}" for op in RESULT_STATE),
}

_FORMS = {
    ("robot", "carries"): {d.value for d in Device},
    ("machine_1", "has"): MACHINE_FEATURES,
    ("machine_2", "has"): MACHINE_FEATURES,
    ("workpiece", "has"): {"assemble_onto"},
}


def parse_condition(text: str) -> tuple[Clause, ...]:
    """The clauses of a condition; `always` (or empty) has none."""
    text = " ".join(text.split())
    if text in ("", "always"):
        return ()
    clauses = []
    for part in text.split(" and "):
        words = part.split(" ")
        negated = words[:1] == ["not"]
        words = words[1:] if negated else words
        if len(words) != 3 or (words[0], words[1]) not in _FORMS:
            raise ConditionError(
                f"cannot read {part!r}: use 'robot carries DEVICE', 'machine_1 has "
                "FEATURE', 'machine_2 has FEATURE' (mounted_camera, taught_pick, "
                "taught_PROCESS) or 'workpiece has assemble_onto', joined by 'and', each "
                "optionally after 'not'"
            )
        allowed = _FORMS[words[0], words[1]]
        if words[2] not in allowed:
            raise ConditionError(f"unknown {words[2]!r} in {part!r}; use one of {sorted(allowed)}")
        clauses.append(Clause(negated, words[0], words[1], words[2]))
    return tuple(clauses)


def holds(clauses: tuple[Clause, ...], ctx: Context) -> bool:
    return all(c.holds(ctx) for c in clauses)
