"""Classic job-shop instances (standard OR-Library text format) as disjunctive graphs.

Each job becomes a workpiece, each of its operations a processing vertex on an exclusive
machine `M<k>`, with no robots, so the same solvers and checker that schedule cells can be
measured against known optima.
"""

from __future__ import annotations

import re
from pathlib import Path

from imr.errors import InstanceFormatError, Problem
from imr.graph.build import conjunctive_arcs, machine_edges
from imr.graph.model import DisjunctiveGraph, Node, Resources

_INTEGER = re.compile(r"-?[0-9]+")


def _ints(tokens: list[str], line_no: int, source: str) -> list[int]:
    for token in tokens:
        if not _INTEGER.fullmatch(token):
            raise InstanceFormatError(
                source, [Problem(f"line {line_no}", f"{token!r} is not an integer")]
            )
    return [int(t) for t in tokens]


def parse_jssp(text: str, name: str = "jssp", source: str = "instance") -> DisjunctiveGraph:
    """Parse `n_jobs n_machines` then one line per job of `machine time` pairs (0-based)."""
    lines = [
        (i + 1, line.split())
        for i, line in enumerate(text.splitlines())
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise InstanceFormatError(source, [Problem("", "the file is empty")])
    head_no, head = lines[0]
    dims = _ints(head, head_no, source)
    if len(dims) != 2 or min(dims) < 1:
        raise InstanceFormatError(
            source,
            [Problem(f"line {head_no}", "expected 'n_jobs n_machines' (two positive integers)")],
        )
    n_jobs, n_machines = dims
    jobs = lines[1:]
    if len(jobs) != n_jobs:
        raise InstanceFormatError(
            source, [Problem("", f"header says {n_jobs} jobs but {len(jobs)} job lines follow")]
        )
    nodes: list[Node] = []
    chains: list[list[str]] = []
    problems: list[Problem] = []
    for j, (line_no, tokens) in enumerate(jobs):
        values = _ints(tokens, line_no, source)
        if len(values) % 2 or not values:
            problems.append(Problem(f"line {line_no}", "expected pairs of 'machine time'"))
            continue
        chain = []
        for k in range(0, len(values), 2):
            machine, duration = values[k], values[k + 1]
            if not 0 <= machine < n_machines:
                problems.append(
                    Problem(f"line {line_no}", f"machine {machine} is not in 0..{n_machines - 1}")
                )
            if duration < 1:
                problems.append(
                    Problem(f"line {line_no}", f"processing time {duration} must be >= 1")
                )
            op_id = f"J{j}.{k // 2}"
            nodes.append(Node(op_id, len(nodes), "process", f"J{j}", duration, f"M{machine}"))
            chain.append(op_id)
        chains.append(chain)
    if problems:
        raise InstanceFormatError(source, problems)
    exclusive = frozenset(f"M{m}" for m in range(n_machines))
    vertices = tuple(nodes)
    return DisjunctiveGraph(
        nodes=vertices,
        conjunctive=conjunctive_arcs(chains),
        machine_edges=machine_edges(vertices, exclusive),
        robot_edges=(),
        resources=Resources(exclusive_machines=exclusive),
        name=name,
    )


def load_jssp(path: str | Path) -> DisjunctiveGraph:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InstanceFormatError(
            str(path), [Problem("", f"cannot read file ({exc.strerror})")]
        ) from None
    return parse_jssp(text, name=path.stem, source=str(path))
