"""Schedulers: orient the disjunctive graph G into a schedule, checked independently.

Add a solver by writing one module with a class that has `name` and `solve(graph,
options)`, and one line in `SOLVERS`. `fifo` is the paper's heuristic; `mwkr`, `mopnr`
and `spt` are classic dispatching rules on the same engine, `dispatch` the best of them
all; `cpsat` is exact and starts from that best heuristic schedule.
"""

from __future__ import annotations

from collections.abc import Callable

from imr.errors import ScheduleCheckError, UnknownNameError
from imr.graph.checker import check_schedule
from imr.graph.model import DisjunctiveGraph
from imr.solvers.base import Solver, SolveResult, SolverOptions, SolveStatus
from imr.solvers.dispatch import BestRuleSolver, DispatchSolver, Rule
from imr.solvers.fifo import FifoSolver


def _cpsat() -> Solver:
    """CP-SAT, imported when first asked for: OR-Tools (with numpy and pandas) takes a
    good part of a second to load, which a FIFO run never needs."""
    from imr.solvers.cpsat import CpSatSolver

    return CpSatSolver()


SOLVERS: dict[str, Callable[[], Solver]] = {
    "fifo": FifoSolver,
    "cpsat": _cpsat,
    "mwkr": lambda: DispatchSolver(Rule.MWKR),
    "mopnr": lambda: DispatchSolver(Rule.MOPNR),
    "spt": lambda: DispatchSolver(Rule.SPT),
    "dispatch": BestRuleSolver,
}


def get_solver(name: str) -> Solver:
    try:
        return SOLVERS[name]()
    except KeyError:
        raise UnknownNameError("solver", name, SOLVERS) from None


def solve(
    graph: DisjunctiveGraph, solver: str = "fifo", options: SolverOptions | None = None
) -> SolveResult:
    """Run `solver` on `graph` and pass its schedule through the independent checker."""
    result = get_solver(solver).solve(graph, options or SolverOptions())
    if result.schedule is not None:
        violations = check_schedule(graph, result.schedule)
        if violations:
            raise ScheduleCheckError(solver, violations)
    return result


__all__ = [
    "SOLVERS",
    "SolveResult",
    "SolveStatus",
    "Solver",
    "SolverOptions",
    "get_solver",
    "solve",
]
