"""One rooted exception hierarchy, so callers (and the CLI) can tell whose fault an error is.

- `UserError`: what the user gave us is wrong (scene, plan, instance file, option). The
  message says where and how to fix it.
- `ModelError`: an LLM answered something unusable even after repair.
- `InternalError`: imr itself is wrong (a solver produced a schedule the checker rejects).
  These are bugs; please report them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Problem:
    """One thing wrong with an input, located by a JSON-style path such as `machines[2].id`."""

    path: str
    message: str

    def __str__(self) -> str:
        return f"{self.path}: {self.message}" if self.path else self.message


class ImrError(Exception):
    """Root of every error imr raises on purpose."""


class UserError(ImrError):
    """The input is wrong; the message says what to change."""


class InputError(UserError):
    """An input file has one or more located problems."""

    kind = "input"

    def __init__(self, source: str, problems: Iterable[Problem]) -> None:
        self.source = source
        self.problems = tuple(problems)
        lines = "\n".join(f"  {p}" for p in self.problems)
        count = len(self.problems)
        noun = "problem" if count == 1 else "problems"
        super().__init__(f"{source}: invalid {self.kind} ({count} {noun}):\n{lines}")

    def lines(self) -> list[str]:
        """One self-contained line per problem, prefixed by the source, for the CLI."""
        return [f"{self.source}: {p}" for p in self.problems]


class SceneError(InputError):
    """The scene JSON is malformed or inconsistent."""

    kind = "scene"


class PlanError(InputError):
    """The task plan is malformed or does not fit the scene."""

    kind = "plan"


class GoalsError(InputError):
    """A goal specification names what the scene lacks, or asks for what this cell cannot
    do; each problem is located in the spec (`goals[1].destination`)."""

    kind = "goals"


class TreeError(InputError):
    """An operation process tree is malformed."""

    kind = "process tree"


class ProgramFormatError(InputError):
    """A program does not have the P_C / P_W / P_E shape."""

    kind = "program"


class BranchError(UserError):
    """No branch of the process tree fits an operation, or more than one does."""


class InstanceFormatError(InputError):
    """A job-shop instance file does not follow the standard text format."""

    kind = "job-shop instance"


class InstructionError(UserError):
    """The instruction cannot be turned into a plan: words a planner could not place, or a
    workpiece or machine the scene does not have. The message says which; `words` are the
    words not understood (for suggestions) and `hints` what would help the user reword."""

    def __init__(self, message: str, words: Iterable[str] = ()) -> None:
        super().__init__(message)
        self.words = tuple(words)
        self.hints: tuple[str, ...] = ()
        #: readings to confirm (`imr.planners.readings.Reading`), best first: what the
        #: instruction may mean where the planner could not settle on one meaning
        self.readings: tuple[Any, ...] = ()


class CannotDoError(InstructionError):
    """The instruction was understood, but the cell cannot do it: no machine hosts the
    process, or no robot can reach or handle the part. Its reason is the answer; no
    rewording or reading would help."""


class UnknownNameError(UserError, KeyError):
    """A registry was asked for a name it does not have."""

    def __init__(self, what: str, name: str, valid: Iterable[str]) -> None:
        self.what, self.name, self.valid = what, name, sorted(valid)
        super().__init__(f"unknown {what} {name!r}; choose one of: {', '.join(self.valid)}")

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0])


class ModelError(ImrError):
    """A language model's answer could not be used, even after repair rounds."""


class InternalError(ImrError):
    """imr broke one of its own guarantees. This is a bug."""


class ScheduleCheckError(InternalError):
    """The independent checker rejected a schedule that a solver returned."""

    def __init__(self, solver: str, violations: Iterable[str]) -> None:
        self.solver = solver
        self.violations = tuple(violations)
        shown = "; ".join(self.violations[:5])
        more = f" (and {len(self.violations) - 5} more)" if len(self.violations) > 5 else ""
        super().__init__(f"solver {solver!r} returned an invalid schedule: {shown}{more}")
