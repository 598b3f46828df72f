"""Showing a tree to the engineer who checks it: as a rich tree, or as Graphviz DOT."""

from __future__ import annotations

import json

from rich.tree import Tree

from imr.process_tree.model import ProcessTree, TreeNode


def _label(n: TreeNode) -> str:
    cond = "" if n.condition == "always" else f" [yellow]if {n.condition}[/]"
    return f"[bold]Node {n.index}[/] [cyan]{n.type}[/]: {n.description}{cond}"


def rich_tree(tree: ProcessTree, snippets: bool = False) -> Tree:
    """Shared nodes appear under each parent; their children are shown once, then referred to."""
    root = Tree(f"[bold]Start[/] ({tree.name or 'process tree'})")
    shown: set[int] = set()

    def add(parent: Tree, index: int) -> None:
        n = tree.by_index[index]
        if index in shown:
            parent.add(f"[dim]Node {index} (see above)[/]")
            return
        shown.add(index)
        branch = parent.add(_label(n))
        if snippets:
            for line in n.snippet.splitlines():
                branch.add(f"[green]{line}[/]")
        for child in n.next:
            add(branch, child)
        if not n.next:
            branch.add("[bold]End[/]")

    for first in tree.start:
        add(root, first)
    return root


def tree_to_dot(tree: ProcessTree) -> str:
    lines = ["digraph T {", '  rankdir=TB; node [shape=box, fontname="Helvetica"];',
             '  start [label="Start", shape=circle]; end [label="End", shape=circle];']  # fmt: skip
    for n in tree.nodes:
        label = f"Node {n.index} ({n.type})\\n{n.description}"
        if n.condition != "always":
            label += f"\\nif {n.condition}"
        lines.append(f"  n{n.index} [label={json.dumps(label).replace(chr(92) * 2, chr(92))}];")
    lines += [f"  start -> n{i};" for i in tree.start]
    for n in tree.nodes:
        lines += [f"  n{n.index} -> n{i};" for i in n.next] or [f"  n{n.index} -> end;"]
    return "\n".join([*lines, "}"]) + "\n"
