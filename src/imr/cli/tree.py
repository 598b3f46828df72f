"""`imr tree validate|show|synthesize`: the operation process tree."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from imr.cli.core import app, err, friendly, out
from imr.cli.llm_options import BaseUrlOpt, CacheOpt, ModelOpt, NoCacheOpt, OfflineOpt, backend
from imr.errors import UserError
from imr.files import write_text
from imr.process_tree import default_tree_path, load_tree
from imr.process_tree.render import rich_tree, tree_to_dot
from imr.process_tree.synthesis import synthesize_tree
from imr.program_examples import load_examples

tree_app = typer.Typer(
    help="Validate, show and synthesize operation process trees.", no_args_is_help=True
)
app.add_typer(tree_app, name="tree")

TreeArg = Annotated[
    Path | None,
    typer.Argument(help="Tree JSON file (default: the bundled tree).", show_default=False),
]


@tree_app.command("validate")
@friendly
def validate_tree(tree: TreeArg = None) -> None:
    """Check a tree: snippets, variables along every path, reachability, coverage."""
    path = tree or default_tree_path()
    loaded = load_tree(path)
    out.print(f"ok: {path}: {len(loaded.nodes)} nodes, every operation type has a complete path")


@tree_app.command("show")
@friendly
def show_tree(
    tree: TreeArg = None,
    snippets: Annotated[bool, typer.Option(help="Also print each node's snippet.")] = False,
    dot: Annotated[Path | None, typer.Option(help="Write Graphviz DOT to this file.")] = None,
) -> None:
    """Print a tree (rich), optionally with snippets; --dot writes Graphviz."""
    loaded = load_tree(tree or default_tree_path())
    out.print(rich_tree(loaded, snippets=snippets))
    if dot is not None:
        write_text(dot, tree_to_dot(loaded))
        out.print(f"DOT written to {dot}")


@tree_app.command("synthesize")
@friendly
def synthesize(
    examples_dir: Annotated[Path, typer.Argument(help="Folder of program examples E.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Where to write the tree JSON.")],
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    cache: CacheOpt = None,
    offline: OfflineOpt = False,
    no_cache: NoCacheOpt = False,
    rounds: Annotated[int, typer.Option(help="Repair rounds after the first answer.")] = 2,
) -> None:
    """Ask an LLM to build a tree from example programs; validate it; print it for review."""
    report = synthesize_tree(
        backend(model, base_url, cache, offline, no_cache),
        load_examples(examples_dir),
        repair_rounds=rounds,
    )
    for i, problem in enumerate(report.problems, 1):
        if problem is not None:
            err.print(f"answer {i}: {problem}", markup=False)
    if report.tree is None:
        raise UserError(report.summary())
    write_text(output, report.tree.model_dump_json(indent=2) + "\n")
    out.print(rich_tree(report.tree))
    out.print(f"{report.summary()}; written to {output}. Check it by hand before using it.")
