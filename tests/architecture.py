"""The layers of `src/imr` and the rule for imports between them, as data and checks.

The rule: a module may import from its own layer or a layer below it, never from one
above, and no two parts may import each other (directly or round a loop). Lazy imports
inside functions count (they are dependencies all the same); imports under
`if TYPE_CHECKING:` do not (they only name types). tests/test_architecture.py checks the
tree against it, and docs/architecture.md shows it as a picture drawn from `LAYERS` and
the imports found. Refresh the picture after changing either:

    .venv/bin/python -m tests.architecture --write
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "imr"
DOC = ROOT / "docs" / "architecture.md"
BEGIN, END = "<!-- layers: begin (tests/architecture.py --write) -->", "<!-- layers: end -->"


@dataclass(frozen=True)
class Layer:
    name: str
    what: str
    parts: tuple[str, ...]  # top-level modules and packages of imr


#: Bottom to top. Data flows up: scene -> goals -> plan -> graph -> schedule -> program ->
#: execution -> metrics.
LAYERS: tuple[Layer, ...] = (
    Layer("core", "errors, file I/O, JSON reading, the LLM client, the sandbox",
          ("errors", "files", "jsonio", "llm", "sandbox")),
    Layer("model", "what a cell is and what is asked of it: the scene (with the shop-floor "
          "vocabulary), goals, plan, the simulated world, example cells and generated ones",
          ("scene", "goals", "plan", "simulator", "examples", "program_examples")),
    Layer("reading and graphs", "instructions read into plans; the disjunctive graph with "
          "timing, schedules, the checker and job-shop instances; the atomic skills",
          ("planners", "graph", "skills")),
    Layer("scheduling and the process tree", "solvers over G; the operation process tree",
          ("solvers", "process_tree")),
    Layer("execution", "running a program in the sandbox along F, and its fault records; "
          "the 3D cell that checks reach and collisions along F (the sim3d extra)",
          ("execution", "sim3d")),
    Layer("programs", "program generation from the tree, deterministic or by a model",
          ("programs",)),
    Layer("pipeline", "the whole job, stage by stage", ("pipeline",)),
    Layer("results", "the Python API, resuming after a fault, the run report",
          ("api", "resume", "report")),
    Layer("services", "the web app and IMR-Bench", ("serve", "bench")),
    Layer("entry points", "the command line and the package itself", ("cli", "imr")),
)  # fmt: skip

#: Modules that moved into a package, kept at their old path for one release: each only
#: re-exports its new home, and counts as part of it.
MOVED: dict[str, str] = {
    "checker": "graph",
    "jobshop": "graph",
    "timing": "graph",
    "schedules": "graph",
    "vocabulary": "scene",
    "fault_record": "execution",
    "generate": "examples",
}

Edges = dict[tuple[str, str], list[str]]  # (from part, to part) -> "module -> module"


def part_of(module: str) -> str:
    """`imr.graph.build` -> `graph`; `imr` -> `imr`; a moved module -> its new home."""
    pieces = module.split(".")
    part = pieces[1] if len(pieces) > 1 else "imr"
    return MOVED.get(part, part)


def _module(path: Path, root: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    return ".".join(rel.parts).removesuffix(".__init__")


def _imported(tree: ast.Module) -> Iterable[str]:
    """Every imr module a module imports, wherever the import stands, except under
    `if TYPE_CHECKING:`."""
    typing_only: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            typing_only |= {id(n) for n in ast.walk(node)}
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == "imr":  # from imr import examples: the subpackage
                yield from (f"imr.{a.name}" for a in node.names)
            else:
                yield node.module


def imports(root: Path = PACKAGE) -> Edges:
    """The imports between imr's parts under `root` (a folder named imr)."""
    edges: Edges = defaultdict(list)
    for path in sorted(root.rglob("*.py")):
        here = _module(path, root)
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for target in _imported(tree):
            if target != "imr" and not target.startswith("imr."):
                continue
            a, b = part_of(here), part_of(target)
            if a != b:
                edges[a, b].append(f"{here} -> {target}")
    return dict(edges)


def layer_of(layers: tuple[Layer, ...] = LAYERS) -> dict[str, int]:
    return {part: i for i, layer in enumerate(layers) for part in layer.parts}


def upward(edges: Edges, layers: tuple[Layer, ...] = LAYERS) -> list[str]:
    """Each import from a part to one in a higher layer, or to or from a part no layer
    lists, in words."""
    level = layer_of(layers)
    out = []
    for (a, b), where in sorted(edges.items()):
        if a not in level or b not in level:
            unknown = a if a not in level else b
            out.append(f"{where[0]}: '{unknown}' is in no layer (add it to LAYERS)")
        elif level[b] > level[a]:
            out.append(
                f"{where[0]}: {layers[level[a]].name} imports from {layers[level[b]].name}, "
                "a layer above it"
            )
    return out


def loops(edges: Edges) -> list[list[str]]:
    """Parts that import each other, round a loop (each loop once, from its first part)."""
    after: dict[str, set[str]] = defaultdict(set)
    for a, b in edges:
        after[a].add(b)
    found: list[list[str]] = []
    seen: set[tuple[str, ...]] = set()

    def walk(path: list[str]) -> None:
        for nxt in sorted(after[path[-1]]):
            if nxt == path[0]:
                key = tuple(sorted(path))
                if key not in seen:
                    seen.add(key)
                    found.append([*path, nxt])
            elif nxt not in path and nxt > path[0]:
                walk([*path, nxt])

    for start in sorted(after):
        walk([start])
    return found


def mermaid(layers: tuple[Layer, ...] = LAYERS) -> str:
    """The layers top down, each with its parts; an arrow reads "may import from"."""
    lines = ["```mermaid", "flowchart TB"]
    for i in reversed(range(len(layers))):
        layer = layers[i]
        lines.append(f'  L{i}["{i}. {layer.name}<br/>{" · ".join(layer.parts)}"]')
    lines += [f"  L{i} --> L{i - 1}" for i in reversed(range(1, len(layers)))]
    lines.append("```")
    return "\n".join(lines)


def table(edges: Edges, layers: tuple[Layer, ...] = LAYERS) -> str:
    """Each layer's parts, what it is for, and the layers it does import from."""
    level = layer_of(layers)
    uses: dict[int, set[int]] = defaultdict(set)
    for a, b in edges:
        if a in level and b in level and level[a] != level[b]:
            uses[level[a]].add(level[b])
    rows = ["| layer | parts (`src/imr/...`) | what | imports from layers |", "|---|---|---|---|"]
    for i in reversed(range(len(layers))):
        layer = layers[i]
        parts = ", ".join(f"`{p}`" for p in layer.parts)
        below = ", ".join(str(j) for j in sorted(uses[i], reverse=True)) or "none"
        rows.append(f"| {i}. {layer.name} | {parts} | {layer.what} | {below} |")
    moved = ", ".join(f"`imr.{old}` (now in `imr.{new}`)" for old, new in MOVED.items())
    rows += ["", f"Old paths kept for one release, each only re-exporting its new home: {moved}."]
    return "\n".join(rows)


def generated(edges: Edges | None = None) -> str:
    """What docs/architecture.md holds between its markers."""
    edges = imports() if edges is None else edges
    return "\n".join([BEGIN, mermaid(), "", table(edges), END])


def write_doc() -> None:
    text = DOC.read_text(encoding="utf-8")
    start, end = text.index(BEGIN), text.index(END) + len(END)
    DOC.write_text(text[:start] + generated() + text[end:], encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Check imr's import layers; --write the doc.")
    p.add_argument("--write", action="store_true", help="refresh docs/architecture.md")
    args = p.parse_args(argv)
    edges = imports()
    problems = upward(edges) + [" -> ".join(loop) + ": a loop" for loop in loops(edges)]
    for line in problems:
        print(line)
    if args.write:
        write_doc()
        print(f"wrote {DOC}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
