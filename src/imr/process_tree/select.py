"""Choosing an operation's branch of the tree without a model: at each step, the one
child whose type fits the operation and whose condition holds. No fit, or more than one,
is an error that names the operation and the nodes; the selection never guesses."""

from __future__ import annotations

from imr.errors import BranchError
from imr.process_tree.conditions import Context, holds, parse_condition
from imr.process_tree.model import ProcessTree


def _describe(tree: ProcessTree, indices: list[int], op_type: str) -> str:
    parts = []
    for i in indices:
        n = tree.by_index[i]
        if n.fits(op_type):
            parts.append(f"node {i} ({n.condition})")
    return ", ".join(parts) or "no node of a fitting type"


def choose_branch(tree: ProcessTree, op_type: str, ctx: Context, label: str) -> list[int]:
    """The node indices of the unique path for an operation described by `label`."""
    path: list[int] = []
    options = tree.start
    while True:
        fitting = [
            i
            for i in options
            if tree.by_index[i].fits(op_type)
            and holds(parse_condition(tree.by_index[i].condition), ctx)
        ]
        where = "Start" if not path else f"node {path[-1]}"
        if not fitting:
            raise BranchError(
                f"no branch of the process tree fits {label}: after {where}, none of "
                f"{_describe(tree, options, op_type)} holds"
            )
        if len(fitting) > 1:
            both = ", ".join(f"node {i} ({tree.by_index[i].condition})" for i in fitting)
            raise BranchError(f"more than one branch fits {label} after {where}: {both}")
        path.append(fitting[0])
        options = tree.by_index[fitting[0]].next
        if not options:
            return path
        if len(path) > len(tree.nodes):
            raise BranchError(f"the tree loops for {label}")
