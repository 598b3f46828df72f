"""The one interface every scheduler implements: a graph in, a result out."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Protocol

from imr.graph.model import DisjunctiveGraph
from imr.graph.schedules import Schedule


class SolveStatus(StrEnum):
    OPTIMAL = "optimal"  # proven optimal
    FEASIBLE = "feasible"  # a checked schedule, optimality not proven
    INFEASIBLE = "infeasible"  # proven that no schedule exists
    UNKNOWN = "unknown"  # no schedule found, nothing proven (time limit, heuristic stuck)


@dataclass(frozen=True)
class SolverOptions:
    time_limit: float = 10.0  # seconds, for solvers that search
    workers: int = 2
    seed: int = 0


@dataclass(frozen=True)
class SolveResult:
    solver: str
    status: SolveStatus
    schedule: Schedule | None
    lower_bound: int | None
    wall_time: float
    message: str = ""

    @property
    def makespan(self) -> int | None:
        return None if self.schedule is None else self.schedule.makespan

    @property
    def gap(self) -> float | None:
        """Relative gap between makespan and lower bound (0 when proven optimal)."""
        if self.makespan is None or self.lower_bound is None or self.makespan == 0:
            return None
        return (self.makespan - self.lower_bound) / self.makespan

    def to_json(self) -> dict[str, Any]:
        return {
            "solver": self.solver,
            "status": self.status.value,
            "makespan": self.makespan,
            "lower_bound": self.lower_bound,
            "wall_time": round(self.wall_time, 4),
            "message": self.message,
            "schedule": None if self.schedule is None else self.schedule.to_json(),
        }


class Solver(Protocol):
    """Orients G into a schedule. Operations whose `robot` is None but that have
    `candidates` are allocated by the solver (flexible allocation)."""

    name: str

    def solve(self, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult: ...
