"""The disjunctive graph G = {V, C, D_M, D_R} and the schedule graph F."""

from imr.graph.build import allocate, build_graph, unallocate
from imr.graph.model import SOURCE, TERMINAL, Arc, ArcKind, DisjunctiveGraph, Node, Resources, Stay

__all__ = [
    "SOURCE",
    "TERMINAL",
    "Arc",
    "ArcKind",
    "DisjunctiveGraph",
    "Node",
    "Resources",
    "Stay",
    "allocate",
    "build_graph",
    "unallocate",
]
