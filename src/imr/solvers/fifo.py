"""The paper's First-In-First-Out heuristic (Section IV-A).

Time advances from event to event. At each step the operations whose predecessors have
all finished queue up in the order they became ready, ties broken by their position in O,
and each starts as soon as its robot is free, its exclusive machine is free and (for a
transport) its destination has room. With flexible allocation an operation takes the
first of its candidate robots that is free. Deterministic by construction; kept exactly
as the paper has it, for fidelity (the dispatching rules beside it do better).
"""

from __future__ import annotations

import time

from imr.graph.model import DisjunctiveGraph, Node
from imr.solvers.base import SolveResult, SolverOptions
from imr.solvers.listing import as_result, list_schedule


def first_in(node: Node, ready: int) -> tuple[float, ...]:
    return (ready, node.index)


class FifoSolver:
    name = "fifo"

    def solve(self, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult:
        began = time.perf_counter()
        return as_result(self.name, graph, list_schedule(graph, first_in), began)
