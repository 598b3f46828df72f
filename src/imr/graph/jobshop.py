"""Classic and flexible job-shop instances as disjunctive graphs.

JSSP (standard OR-Library text format): each job becomes a workpiece, each of its
operations a processing vertex on an exclusive machine `M<k>`, with no robots, so the same
solvers and checker that schedule cells can be measured against known optima.

FJSP (Brandimarte `.fjs` format): each operation may run on one of several machines, each
with its own processing time. imr's flexible allocation is the choice of a *robot* among
`Node.candidates`, so each FJSP machine becomes a candidate robot `M<k>`; see `parse_fjsp`.
"""

from __future__ import annotations

import re
from pathlib import Path

from imr.errors import InstanceFormatError, Problem
from imr.graph.build import conjunctive_arcs, machine_edges
from imr.graph.model import DisjunctiveGraph, Node, Resources
from imr.graph.timing import MAX_DURATION

_INTEGER = re.compile(r"-?[0-9]+")
_NUMBER = re.compile(r"-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")


def _ints(tokens: list[str], line_no: int, source: str) -> list[int]:
    for token in tokens:
        if not _INTEGER.fullmatch(token):
            raise InstanceFormatError(
                source, [Problem(f"line {line_no}", f"{token!r} is not an integer")]
            )
    return [int(t) for t in tokens]


def _lines(text: str, source: str) -> list[tuple[int, list[str]]]:
    """(1-based line number, tokens) of each line that is neither blank nor a comment."""
    lines = [
        (i + 1, line.split())
        for i, line in enumerate(text.splitlines())
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise InstanceFormatError(source, [Problem("", "the file is empty")])
    return lines


def _job_lines(
    lines: list[tuple[int, list[str]]], n_jobs: int, source: str
) -> list[tuple[int, list[str]]]:
    """The lines after the header, which must be one per job."""
    jobs = lines[1:]
    if len(jobs) != n_jobs:
        raise InstanceFormatError(
            source, [Problem("", f"header says {n_jobs} jobs but {len(jobs)} job lines follow")]
        )
    return jobs


def parse_jssp(text: str, name: str = "jssp", source: str = "instance") -> DisjunctiveGraph:
    """Parse `n_jobs n_machines` then one line per job of `machine time` pairs (0-based)."""
    lines = _lines(text, source)
    head_no, head = lines[0]
    dims = _ints(head, head_no, source)
    if len(dims) != 2 or min(dims) < 1:
        raise InstanceFormatError(
            source,
            [Problem(f"line {head_no}", "expected 'n_jobs n_machines' (two positive integers)")],
        )
    n_jobs, n_machines = dims
    jobs = _job_lines(lines, n_jobs, source)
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
            if not 1 <= duration <= MAX_DURATION:
                problems.append(
                    Problem(f"line {line_no}",
                            f"processing time {duration} must be 1 to {MAX_DURATION}")
                )  # fmt: skip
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


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InstanceFormatError(
            str(path), [Problem("", f"cannot read file ({exc.strerror})")]
        ) from None
    except UnicodeDecodeError:
        raise InstanceFormatError(str(path), [Problem("", "the file is not UTF-8 text")]) from None


def load_jssp(path: str | Path) -> DisjunctiveGraph:
    path = Path(path)
    return parse_jssp(_read(path), name=path.stem, source=str(path))


FJSP_MACHINE = "shop"  # machine_1 of every FJSP operation: not exclusive, the robots are


def _fjsp_header(line_no: int, tokens: list[str], source: str) -> tuple[int, int]:
    dims = tokens[:2]
    ok = (
        len(tokens) in (2, 3)
        and all(_INTEGER.fullmatch(t) and int(t) >= 1 for t in dims)
        and all(_NUMBER.fullmatch(t) for t in tokens[2:])
    )
    if not ok:
        reason = "expected 'n_jobs n_machines [avg_machines_per_operation]' (two positive "
        reason += "integers, then an optional number)"
        raise InstanceFormatError(source, [Problem(f"line {line_no}", reason)])
    return int(dims[0]), int(dims[1])


def _fjsp_job(
    j: int, line_no: int, values: list[int], n_machines: int, first_index: int
) -> tuple[list[Node], list[Problem]]:
    """One job line: `n_ops`, then per operation `k` and k `machine time` pairs."""
    where = f"line {line_no}"
    n_ops = values[0]
    if n_ops < 1:
        return [], [Problem(where, f"number of operations {n_ops} must be >= 1")]
    nodes: list[Node] = []
    problems: list[Problem] = []
    pos = 1
    for o in range(n_ops):
        if pos >= len(values):
            reason = f"the job has {n_ops} operations but the line ends after {o}"
            return nodes, [*problems, Problem(where, reason)]
        k = values[pos]
        pairs = values[pos + 1 : pos + 1 + 2 * k]
        if k < 1:
            return nodes, [
                *problems,
                Problem(where, f"operation {o + 1} has {k} machines; it needs at least 1"),
            ]
        if len(pairs) < 2 * k:
            reason = f"operation {o + 1} lists {k} machines but the line ends before their times"
            return nodes, [*problems, Problem(where, reason)]
        pos += 1 + 2 * k
        durations: dict[str, int] = {}
        for machine, time in zip(pairs[::2], pairs[1::2], strict=True):
            if not 1 <= machine <= n_machines:
                reason = f"operation {o + 1}: machine {machine} is not in 1..{n_machines}"
                problems.append(Problem(where, reason))
            elif f"M{machine}" in durations:
                reason = f"operation {o + 1} lists machine {machine} twice"
                problems.append(Problem(where, reason))
            if time < 1:
                reason = f"operation {o + 1}: processing time {time} must be >= 1"
                problems.append(Problem(where, reason))
            durations.setdefault(f"M{machine}", time)
        nodes.append(
            Node(
                id=f"J{j}.{o}",
                index=first_index + len(nodes),
                type="process",
                workpiece=f"J{j}",
                duration=min(durations.values()),
                machine_1=FJSP_MACHINE,
                robot=None,
                candidates=tuple(durations),
                durations=tuple(durations.items()),
            )
        )
    if pos < len(values):
        extra = len(values) - pos
        problems.append(Problem(where, f"{extra} numbers left after the last operation"))
    return nodes, problems


def parse_fjsp(text: str, name: str = "fjsp", source: str = "instance") -> DisjunctiveGraph:
    """Parse a flexible job-shop instance in Brandimarte's `.fjs` format.

    Line 1: `n_jobs n_machines avg` (the third number, the average number of machines per
    operation, is informational: it may be a float, or absent, and is not checked). Then
    one line per job: its number of operations, then for each operation in order `k`
    followed by k pairs `machine time` (machines 1-based). Tokens are separated by any
    whitespace.

    Job j (0-based, in file order) becomes workpiece `J<j>` with operations `J<j>.<o>`
    chained in order. Each FJSP machine k becomes a candidate *robot* `M<k>`, keeping the
    file's 1-based numbers (so `M1` is the file's machine 1, unlike `parse_jssp`'s 0-based
    `M0`): an operation has `robot=None`, `candidates` its eligible machines in file order
    and `durations` each one's time, `duration` being the shortest. No machine is
    exclusive (every operation's `machine_1` is `"shop"`): the robots' no-overlap is the
    machines' exclusivity, and the solver chooses the allocation.
    """
    lines = _lines(text, source)
    n_jobs, n_machines = _fjsp_header(*lines[0], source)
    jobs = _job_lines(lines, n_jobs, source)
    nodes: list[Node] = []
    chains: list[list[str]] = []
    problems: list[Problem] = []
    for j, (line_no, tokens) in enumerate(jobs):
        job_nodes, job_problems = _fjsp_job(
            j, line_no, _ints(tokens, line_no, source), n_machines, len(nodes)
        )
        nodes += job_nodes
        problems += job_problems
        chains.append([n.id for n in job_nodes])
    if problems:
        raise InstanceFormatError(source, problems)
    return DisjunctiveGraph(
        nodes=tuple(nodes),
        conjunctive=conjunctive_arcs(chains),
        machine_edges=(),
        robot_edges=(),
        resources=Resources(),
        name=name,
    )


def load_fjsp(path: str | Path) -> DisjunctiveGraph:
    path = Path(path)
    return parse_fjsp(_read(path), name=path.stem, source=str(path))
