"""The static check every program passes before it runs: an allow-list over the AST.

Robot programs need very little Python: function definitions, assignments, calls to
library skills and to their own functions, subscripts of scene data, literals, and
simple `if` and `for`. Everything else (imports, attribute access beyond a few list and
dict methods, dunder names, `exec`/`eval`/`open`/`getattr` and friends, classes, `while`,
`try`, lambdas, comprehensions) is rejected with its line, before any code runs.
"""

from __future__ import annotations

import ast
import threading
from collections.abc import Iterable
from dataclasses import dataclass

SAFE_BUILTINS = frozenset(
    {
        "abs", "bool", "dict", "enumerate", "float", "int", "len", "list", "max", "min",
        "print", "range", "round", "sorted", "str", "sum", "tuple", "zip", "True", "False",
        "None",
    }
)  # fmt: skip
SAFE_METHODS = frozenset({"append", "extend", "get", "items", "keys", "values", "index"})

_ALLOWED = (
    ast.Module, ast.FunctionDef, ast.arguments, ast.arg, ast.Return, ast.Assign,
    ast.AugAssign, ast.Expr, ast.Call, ast.keyword, ast.Name, ast.Load, ast.Store,
    ast.Constant, ast.Subscript, ast.Slice, ast.Tuple, ast.List, ast.Dict, ast.If, ast.For,
    ast.Compare, ast.BoolOp, ast.UnaryOp, ast.BinOp, ast.IfExp, ast.Pass, ast.Break,
    ast.Continue, ast.JoinedStr, ast.FormattedValue, ast.Attribute,
    ast.operator, ast.boolop, ast.cmpop, ast.unaryop, ast.expr_context,
)  # fmt: skip

_NAMES = {
    ast.Import: "import", ast.ImportFrom: "import", ast.ClassDef: "class definitions",
    ast.While: "while loops", ast.Try: "try blocks", ast.With: "with blocks",
    ast.Lambda: "lambdas", ast.ListComp: "comprehensions", ast.DictComp: "comprehensions",
    ast.SetComp: "comprehensions", ast.GeneratorExp: "generator expressions",
    ast.Global: "global", ast.Nonlocal: "nonlocal", ast.Delete: "del",
    ast.AsyncFunctionDef: "async functions", ast.Await: "await", ast.Yield: "yield",
    ast.YieldFrom: "yield", ast.Raise: "raise", ast.Assert: "assert", ast.Starred: "*args",
    ast.NamedExpr: "the walrus operator", ast.Set: "sets", ast.Match: "match",
}  # fmt: skip


@dataclass(frozen=True)
class Violation:
    line: int
    message: str

    def __str__(self) -> str:
        return f"line {self.line}: {self.message}"


MAX_PROGRAM_CHARS = 200_000
#: Characters a program may add per operation of its plan beyond MAX_PROGRAM_CHARS: a
#: wrapper and a call take about 280 (a compact program about 80), so a long plan gets a
#: program in proportion, and a runaway one is still refused.
PER_OPERATION_CHARS = 400


def max_program_chars(operations: int = 0) -> int:
    """The longest program that may run for a plan of `operations` operations."""
    return MAX_PROGRAM_CHARS + PER_OPERATION_CHARS * max(operations, 0)


_PARSE_LOCK = threading.Lock()


def parse_source(source: str, filename: str = "<program>") -> ast.Module:
    """`ast.parse`, one thread at a time: CPython 3.11's parser can fail with "AST
    constructor recursion depth mismatch" when threads parse at once (the bench does)."""
    with _PARSE_LOCK:
        return ast.parse(source, filename=filename)


def _defined_functions(tree: ast.Module) -> set[str]:
    return {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}


def _check_node(node: ast.AST, callable_names: frozenset[str], called: bool) -> Iterable[str]:
    """Problems of this node alone; `called` says it is the function part of a call."""
    if not isinstance(node, _ALLOWED):
        what = _NAMES.get(type(node), type(node).__name__)
        yield f"{what} {'are' if what.endswith('s') else 'is'} not allowed in robot programs"
    elif isinstance(node, ast.Name) and node.id.startswith("__"):
        yield f"the name {node.id!r} is not allowed"
    elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load) and node.id in _FORBIDDEN:
        yield f"{node.id!r} is not allowed in robot programs"
    elif isinstance(node, ast.Attribute) and not (called and node.attr in SAFE_METHODS):
        allowed = ", ".join(sorted(SAFE_METHODS))
        yield f"attribute access '.{node.attr}' is not allowed (only calls of {allowed})"
    elif isinstance(node, ast.FunctionDef) and (node.decorator_list or node.name.startswith("__")):
        yield f"function {node.name!r} may not have decorators or a dunder name"
    elif isinstance(node, ast.Call):
        yield from _check_call(node, callable_names)
    elif isinstance(node, ast.arg) and node.arg.startswith("__"):
        yield f"the parameter name {node.arg!r} is not allowed"


def _check_call(node: ast.Call, callable_names: frozenset[str]) -> Iterable[str]:
    func = node.func
    if isinstance(func, ast.Name):
        if func.id not in callable_names and func.id not in _FORBIDDEN:
            yield f"call to {func.id!r}, which is neither a skill nor a function of the program"
    elif not isinstance(func, ast.Attribute):
        yield "only named functions may be called"


#: Parts of a construct that are reported through the construct itself, never alone.
_PARTS = (ast.alias, ast.withitem, ast.comprehension, ast.ExceptHandler, ast.match_case)


def _violations(tree: ast.Module, callable_names: frozenset[str]) -> Iterable[Violation]:
    """Walk without recursion (programs may nest deeply); nodes without a line take their
    parent's, and the parts of a rejected construct are not reported on their own."""
    stack: list[tuple[ast.AST, int, bool]] = [(tree, 1, False)]
    while stack:
        node, parent_line, called = stack.pop()
        line = getattr(node, "lineno", parent_line)
        if not isinstance(node, _PARTS):
            yield from (Violation(line, p) for p in _check_node(node, callable_names, called))
        for child in ast.iter_child_nodes(node):
            is_func = isinstance(node, ast.Call) and child is node.func
            stack.append((child, line, is_func))


_FORBIDDEN = frozenset(
    {
        "exec", "eval", "compile", "open", "getattr", "setattr", "delattr", "hasattr",
        "globals", "locals", "vars", "dir", "input", "breakpoint", "type", "object", "super",
        "memoryview", "bytearray", "exit", "quit", "help", "id", "classmethod",
        "staticmethod", "property", "isinstance", "issubclass", "iter", "next", "format",
        "chr", "ord", "hash",
    }
)  # fmt: skip


def check_program(source: str, skills: Iterable[str], operations: int = 0) -> list[Violation]:
    """Every violation of the allow-list, in line order; empty means the program may run.
    `operations`: how many operations the plan has, which sets the length limit."""
    limit = max_program_chars(operations)
    if len(source) > limit:
        return [
            Violation(
                1,
                f"the program is longer than {limit} characters (the limit for a plan of "
                f"{operations} operations)",
            )
        ]
    try:
        tree = parse_source(source)
    except SyntaxError as exc:
        return [Violation(exc.lineno or 0, f"syntax error: {exc.msg}")]
    except (RecursionError, MemoryError, ValueError):
        return [Violation(1, "the program is nested too deeply to be read")]
    callable_names = frozenset(skills) | SAFE_BUILTINS | _defined_functions(tree)
    violations = set(_violations(tree, callable_names))
    return sorted(violations, key=lambda v: (v.line, v.message))
