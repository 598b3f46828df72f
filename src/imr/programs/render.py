"""Rendering P as one Python module, and parsing a module back into P.

Rendering follows the paper's figure: each execution function opens with its path in
the process tree and marks each snippet with `# Node k.`; wrappers take
`(operation_type, workpiece, machine_1, machine_2, robot)`; calls pass literal names.
Parsing accepts any module of that shape, so an LLM's program becomes the same model.
"""

from __future__ import annotations

import ast
import json
import re
import textwrap

from imr.errors import Problem, ProgramFormatError
from imr.programs.model import (
    WRAPPER_PARAMS,
    ExecutionFunction,
    FunctionCall,
    Program,
    Segment,
    WrapperFunction,
)
from imr.sandbox.static import parse_source

_PATH = re.compile(r"#\s*Start\s*->\s*(.*?)\s*->\s*End\.?\s*$")
_NODE = re.compile(r"#\s*Node\s+(\d+)\.\s*(.*)$")


def _function(f: ExecutionFunction) -> str:
    lines = [f"def {f.name}({', '.join(f.params)}):"]
    if f.path:
        route = " -> ".join(["Start", *(f"Node {i}" for i in f.path), "End"])
        lines += ["    # Path in process tree:", f"    # {route}."]
    for seg in f.segments:
        if seg.node is not None:
            lines.append(f"    # Node {seg.node}. {seg.description}".rstrip())
        lines += ["    " + line if line else "" for line in seg.code.splitlines()]
    return "\n".join(lines)


def render_program(p: Program) -> str:
    parts = [_function(f) for f in p.execution_functions]
    parts += [
        f"def {w.name}({', '.join(WRAPPER_PARAMS)}):\n    {w.target}({', '.join(w.arguments)})"
        for w in p.wrappers
    ]
    calls = "\n".join(f"{c.function}({', '.join(map(_literal, c.args))})" for c in p.calls)
    return "\n\n\n".join([*parts, calls]) + "\n"


def _literal(value: str | None) -> str:
    return "None" if value is None else json.dumps(value, ensure_ascii=False)


def _segments(source_lines: list[str], fn: ast.FunctionDef) -> tuple[list[int], list[Segment]]:
    body = source_lines[fn.lineno : fn.end_lineno or fn.lineno]
    path: list[int] = []
    segments: list[Segment] = []
    current: list[str] = []
    node: int | None = None
    description = ""

    def flush() -> None:
        code = textwrap.dedent("\n".join(current)).strip("\n")
        if code.strip():
            segments.append(Segment(node=node, description=description, code=code))

    for line in body:
        stripped = line.strip()
        if m := _PATH.search(stripped):
            path = [int(x) for x in re.findall(r"Node\s+(\d+)", m.group(1))]
        elif m := _NODE.match(stripped):
            flush()
            current, node, description = [], int(m.group(1)), m.group(2).strip()
        elif stripped.startswith("# Path in process tree"):
            continue
        else:
            current.append(line)
    flush()
    return path, segments


def _wrapper(fn: ast.FunctionDef, problems: list[Problem]) -> WrapperFunction | None:
    """A wrapper's body is one call of an execution function with its own parameters."""
    body = [
        s for s in fn.body if not (isinstance(s, ast.Expr) and isinstance(s.value, ast.Constant))
    ]
    call = body[0].value if len(body) == 1 and isinstance(body[0], ast.Expr) else None
    if (
        not isinstance(call, ast.Call)
        or not isinstance(call.func, ast.Name)
        or not all(isinstance(a, ast.Name) for a in call.args)
    ):
        message = f"wrapper {fn.name!r} must only call one execution function with its parameters"
        problems.append(Problem(f"line {fn.lineno}", message))
        return None
    args = [a.id for a in call.args if isinstance(a, ast.Name)]
    return WrapperFunction(name=fn.name, target=call.func.id, arguments=args)


def _call(stmt: ast.Expr, problems: list[Problem]) -> FunctionCall | None:
    call = stmt.value
    assert isinstance(call, ast.Call)
    try:
        args = [ast.literal_eval(a) for a in call.args]
    except ValueError:
        args = []
    if not isinstance(call.func, ast.Name) or len(args) != 5 or call.keywords:
        problems.append(Problem(f"line {stmt.lineno}", "a function call needs a name and five "
                                "literal arguments (type, workpiece, machine_1, machine_2, robot)"))  # fmt: skip
        return None
    kind, workpiece, m1, m2, robot = args
    return FunctionCall(function=call.func.id, operation_type=str(kind), workpiece=str(workpiece),
                        machine_1=str(m1), machine_2=None if m2 is None else str(m2), robot=str(robot))  # fmt: skip


def parse_program(source: str, origin: str = "program") -> Program:
    """P from a module; `ProgramFormatError` lists every line that does not fit the shape."""
    try:
        module = parse_source(source)
    except SyntaxError as exc:
        raise ProgramFormatError(
            origin, [Problem(f"line {exc.lineno}", f"syntax error: {exc.msg}")]
        ) from None
    lines = source.splitlines()
    problems: list[Problem] = []
    calls: list[FunctionCall] = []
    for stmt in module.body:
        if isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Call):
            found = _call(stmt, problems)
            if found is not None:
                calls.append(found)
        elif not isinstance(stmt, ast.FunctionDef) and not (
            isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant)
        ):
            problems.append(
                Problem(
                    f"line {stmt.lineno}", "top-level code must be function definitions or calls"
                )
            )
    defs = {s.name: s for s in module.body if isinstance(s, ast.FunctionDef)}
    called = {c.function for c in calls}
    for c in calls:
        if c.function not in defs:
            problems.append(Problem(c.function, "is called but not defined"))
    wrappers = [w for name in defs if name in called and (w := _wrapper(defs[name], problems))]
    functions = []
    for name, d in defs.items():
        if name not in called:
            path, segments = _segments(lines, d)
            params = [a.arg for a in d.args.args]
            functions.append(
                ExecutionFunction(name=name, params=params, path=path, segments=segments)
            )
    for w in wrappers:
        if w.target not in {f.name for f in functions}:
            problems.append(
                Problem(w.name, f"calls {w.target!r}, which is not an execution function")
            )
    if problems:
        raise ProgramFormatError(origin, problems)
    return Program(execution_functions=functions, wrappers=wrappers, calls=calls)
