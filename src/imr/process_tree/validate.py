"""`imr tree validate`: a tree must be well-formed before any program is built from it.

Every index is unique and every reference resolves; there is no cycle; every node is
reachable from the start; every condition parses; every snippet parses, passes the
sandbox's static check and calls only library skills; along every path, a snippet uses
only the execution function's parameters (the tree's contract) and what earlier nodes on
that path define; and every operation type has at least one complete path.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Iterator

from imr.errors import Problem
from imr.process_tree.conditions import ConditionError, parse_condition
from imr.process_tree.model import ProcessTree, TreeNode
from imr.sandbox.static import check_program, parse_source
from imr.scene.vocabulary import OperationType
from imr.skills import SKILLS


def _node(n: TreeNode) -> str:
    return f"node {n.index}"


def _references(tree: ProcessTree) -> Iterable[Problem]:
    seen: set[int] = set()
    for n in tree.nodes:
        if n.index in seen:
            yield Problem(_node(n), "duplicate index")
        seen.add(n.index)
    for i in tree.start:
        if i not in tree.by_index:
            yield Problem("start", f"refers to node {i}, which does not exist")
    for n in tree.nodes:
        for i in n.next:
            if i not in tree.by_index:
                yield Problem(_node(n), f"next refers to node {i}, which does not exist")


def _shape(tree: ProcessTree) -> Iterable[Problem]:
    after = {n.index: [i for i in n.next if i in tree.by_index] for n in tree.nodes}
    cycle = _cycle(after)
    if cycle:
        yield Problem("tree", f"has a cycle: {' -> '.join(map(str, cycle))}")
        return
    reachable: set[int] = set()
    todo = [s for s in tree.start if s in after]
    while todo:
        i = todo.pop()
        if i not in reachable:
            reachable.add(i)
            todo += after[i]
    for n in tree.nodes:
        if n.index not in reachable:
            yield Problem(_node(n), "is unreachable from the start")


def _cycle(after: dict[int, list[int]]) -> list[int]:
    """The nodes of one cycle in order, or [] (a depth-first search; trees are small)."""
    state: dict[int, int] = {}  # 1: on the current path, 2: done
    path: list[int] = []

    def visit(i: int) -> list[int]:
        state[i] = 1
        path.append(i)
        for j in after.get(i, ()):
            if state.get(j) == 1:
                return path[path.index(j) :]
            if j not in state and (found := visit(j)):
                return found
        state[i] = 2
        path.pop()
        return []

    for i in after:
        if i not in state and (found := visit(i)):
            return found
    return []


def _snippet(n: TreeNode) -> Iterable[Problem]:
    try:
        parse_condition(n.condition)
    except ConditionError as exc:
        yield Problem(_node(n), f"condition: {exc}")
    try:
        body = parse_source(n.snippet)
    except SyntaxError as exc:
        yield Problem(_node(n), f"snippet line {exc.lineno}: syntax error: {exc.msg}")
        return
    for v in check_program(n.snippet, SKILLS):
        yield Problem(_node(n), f"snippet {v}")
    for stmt in body.body:
        if isinstance(stmt, ast.FunctionDef):
            yield Problem(_node(n), f"snippet line {stmt.lineno}: defines a function")
    for call in (c for c in ast.walk(body) if isinstance(c, ast.Call)):
        if not (isinstance(call.func, ast.Name) and call.func.id in SKILLS):
            name = call.func.id if isinstance(call.func, ast.Name) else ast.unparse(call.func)
            yield Problem(_node(n), f"snippet line {call.lineno}: {name!r} is not a library skill")


def paths(tree: ProcessTree, op_type: str) -> Iterator[list[int]]:
    """Every complete path (start to a node with no next) that `op_type` may follow."""

    def walk(index: int, path: list[int]) -> Iterator[list[int]]:
        node = tree.by_index.get(index)
        if node is None or not node.fits(op_type) or index in path:
            return
        if not node.next:
            yield [*path, index]
        for child in node.next:
            yield from walk(child, [*path, index])

    for first in tree.start:
        yield from walk(first, [])


def _names(snippet: str) -> tuple[set[str], set[str]]:
    """(names the snippet reads before assigning them, names it assigns)."""
    try:
        tree = parse_source(snippet)
    except SyntaxError:
        return set(), set()
    loads = {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)
    }
    stores = {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)
    }
    return loads - stores, stores


def _dataflow(tree: ProcessTree) -> Iterable[Problem]:
    reported: set[tuple[int, str]] = set()
    for op_type in OperationType:
        complete = list(paths(tree, op_type.value))
        if not complete:
            yield Problem("tree", f"no complete path for {op_type.value} operations")
        for path in complete:
            defined = set(tree.parameters(op_type.value))
            for index in path:
                loads, stores = _names(tree.by_index[index].snippet)
                for name in sorted(loads - defined - set(SKILLS)):
                    if (index, name) not in reported:
                        reported.add((index, name))
                        route = " -> ".join(["Start", *map(str, path), "End"])
                        yield Problem(
                            f"node {index}",
                            f"uses {name!r}, which no earlier node defines on the "
                            f"{op_type.value} path {route}",
                        )
                defined |= stores


def check_tree(tree: ProcessTree) -> list[Problem]:
    problems = list(_references(tree))
    if problems:
        return problems
    problems += _shape(tree)
    for n in tree.nodes:
        problems += _snippet(n)
    if not any(p.path == "tree" and "cycle" in p.message for p in problems):
        problems += _dataflow(tree)
    return problems
