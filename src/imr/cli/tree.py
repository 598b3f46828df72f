"""`imr tree validate|show|synthesize`: the operation process tree."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from imr.cli.app import app, friendly, out
from imr.process_tree import default_tree_path, load_tree
from imr.process_tree.render import rich_tree, tree_to_dot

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
        dot.write_text(tree_to_dot(loaded), encoding="utf-8")
        out.print(f"DOT written to {dot}")
