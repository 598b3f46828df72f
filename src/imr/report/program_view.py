"""The generated program with syntax highlighting, each execution function linked to its
path in the process tree, and those paths with each node's description.

A small line-by-line tokenizer (comments, strings, numbers, keywords, names) is enough for
robot programs and never fails, whatever the text: a program that does not parse is
still shown, highlighted as far as its tokens go.
"""

from __future__ import annotations

import keyword
import re
from dataclasses import dataclass, field
from typing import Any

from imr.report.htmlkit import esc, slug
from imr.skills import SKILLS

_PATH = re.compile(r"#\s*(?:Path in process tree:\s*)?Start\s*->\s*(.*?)\s*->\s*End\.?\s*$")
_NODE = re.compile(r"#\s*Node\s+(\d+)\.\s*(.*)$")
_DEF = re.compile(r"^def\s+([A-Za-z_]\w*)\s*\(")
_TOP_CALL = re.compile(r"^(?!def\b|class\b)([A-Za-z_]\w*)\s*\(")
_CALL = re.compile(r"\b(?!(?:if|for|while|return|not|and|or|in|print)\b)([A-Za-z_]\w*)\s*\(")
_TOKEN = re.compile(
    r"(?P<com>#.*)"
    r"|(?P<str>[rRbBuUfF]{0,2}(?:'''|\"\"\"|'(?:\\.|[^'\\\n])*'?|\"(?:\\.|[^\"\\\n])*\"?))"
    r"|(?P<num>\b(?:0[xXoObB][0-9a-fA-F_]+|\d[\d_]*(?:\.\d*)?(?:[eE][+-]?\d+)?j?)\b)"
    r"|(?P<name>[A-Za-z_]\w*)"
    r"|(?P<other>\s+|.)"
)
_CONSTANTS = frozenset({"None", "True", "False"})


@dataclass
class Function:
    name: str
    line: int
    path: list[int] = field(default_factory=list)
    path_text: str = ""  # a free-text path comment, when not "Start -> Node k -> ... -> End"
    nodes: dict[int, str] = field(default_factory=dict)  # "# Node k. ..." comments
    target: str | None = None  # for a wrapper: the execution function it calls


def functions(source: str) -> tuple[list[Function], list[Function]]:
    """Execution functions P_E and wrappers P_W (a wrapper is called at top level)."""
    lines = source.splitlines()
    found: list[Function] = []
    for i, line in enumerate(lines, 1):
        if m := _DEF.match(line):
            found.append(Function(m.group(1), i))
    for f, nxt in zip(found, [*(g.line for g in found[1:]), len(lines) + 1], strict=True):
        for text in lines[f.line : nxt - 1]:
            stripped = text.strip()
            if m := _PATH.search(stripped):
                f.path = [int(x) for x in re.findall(r"Node\s+(\d+)", m.group(1))]
            elif stripped.startswith("# Path in process tree:") and stripped[23:].strip():
                f.path_text = stripped[23:].strip()
            elif m := _NODE.match(stripped):
                f.nodes[int(m.group(1))] = m.group(2).strip()
            elif f.target is None and (m := _CALL.search(stripped)) and stripped[:1] != "#":
                f.target = m.group(1)
    # Lines, not `ast`: the report shows programs that do not parse, too (and parsing in
    # one thread while the sandbox's checker parses in another trips CPython 3.11).
    called = {m.group(1) for line in lines if (m := _TOP_CALL.match(line))}
    wrappers = [f for f in found if f.name in called]
    return [f for f in found if f.name not in called], wrappers


def highlight_line(line: str, open_string: str | None) -> tuple[str, str | None]:
    """One line as HTML spans; `open_string` is the delimiter of a triple-quoted string that
    an earlier line left open (and the returned one, what this line leaves open)."""
    out: list[str] = []
    pos = 0
    if open_string is not None:
        end = line.find(open_string)
        if end < 0:
            return f'<span class="t-str">{esc(line)}</span>', open_string
        pos = end + 3
        out.append(f'<span class="t-str">{esc(line[:pos])}</span>')
        open_string = None
    previous = ""
    for m in _TOKEN.finditer(line, pos):
        kind, text = m.lastgroup, m.group()
        if kind == "str" and text.lstrip("rRbBuUfF") in ("'''", '"""'):
            delim = text[-3:]
            end = line.find(delim, m.end())
            if end < 0:
                out.append(f'<span class="t-str">{esc(line[m.start() :])}</span>')
                return "".join(out), delim
            text = line[m.start() : end + 3]
            out.append(f'<span class="t-str">{esc(text)}</span>')
            rest, still_open = highlight_line(line[end + 3 :], None)
            return "".join(out) + rest, still_open
        out.append(_span(kind, text, previous))
        if kind != "other" or text.strip():
            previous = text
    return "".join(out), open_string


def _span(kind: str | None, text: str, previous: str) -> str:
    if kind == "name":
        if previous in ("def", "class"):
            kind = "def"
        elif keyword.iskeyword(text) and text not in _CONSTANTS:
            kind = "kw"
        elif text in _CONSTANTS:
            kind = "const"
        elif text in SKILLS:
            kind = "skill"
        else:
            return esc(text)
    elif kind == "other":
        return esc(text)
    return f'<span class="t-{kind}">{esc(text)}</span>'


def program_html(source: str, error_line: int | None, trace_lines: set[int]) -> str:
    executions, wrappers = functions(source)
    defs = {f.line: f for f in (*executions, *wrappers)}
    wrapper_names = {w.name for w in wrappers}
    rows: list[str] = []
    open_string: str | None = None
    for n, line in enumerate(source.splitlines(), 1):
        code, open_string = highlight_line(line, open_string)
        extra, anchor = "", ""
        f = defs.get(n)
        if f is not None and f.name in wrapper_names:
            anchor = f' id="fn-{slug(f.name)}"'
            if f.target:
                extra = f'<a class="jump" href="#fn-{slug(f.target)}">→ {esc(f.target)}</a>'
        elif f is not None:
            anchor = f' id="fn-{slug(f.name)}"'
            extra = f'<a class="jump tree-link" href="#tree-{slug(f.name)}">path in process tree</a>'
        elif (m := re.match(r"^([A-Za-z_]\w*)\s*\(", line)) and m.group(1) in wrapper_names:
            extra = f'<a class="jump" href="#fn-{slug(m.group(1))}">→ {esc(m.group(1))}</a>'
        cls = "line" + (" error-line" if n == error_line else "") + (
            " ran" if n in trace_lines else "")
        rows.append(f'<span class="{cls}"{anchor}><a class="ln" id="L{n}" href="#L{n}">{n}</a>'
                    f"{code}{extra}</span>")
    return "<pre class=\"code\"><code>" + "".join(rows) + "</code></pre>"


def tree_paths_html(source: str, tree: dict[str, Any] | None) -> str:
    """Each execution function's path: Start, its nodes (type, description, condition), End."""
    executions, _ = functions(source)
    nodes = {int(n["index"]): n for n in (tree or {}).get("nodes") or [] if "index" in n}
    blocks = []
    for f in executions:
        head = (f'<h4><a href="#fn-{slug(f.name)}">{esc(f.name)}</a> '
                f'<span class="muted">(line {f.line})</span></h4>')
        if not f.path:
            text = f"free-text path: {f.path_text}" if f.path_text else "no path in process tree"
            blocks.append(f'<div class="tree-path" id="tree-{slug(f.name)}">{head}'
                          f'<p class="missing">{esc(text)}</p></div>')
            continue
        chips = ['<li class="chip end">Start</li>']
        for k in f.path:
            node = nodes.get(k) or {}
            described = str(node.get("description") or f.nodes.get(k) or "(no description)")
            cond = node.get("condition")
            kind = node.get("type", "")
            chips.append(f'<li class="chip" id="tree-{slug(f.name)}-{k}"><b>Node {k}</b> '
                         f'<span class="ntype">{esc(kind)}</span><br>{esc(described)}'
                         + (f'<br><code>{esc(cond)}</code>' if cond and cond != "always" else "")
                         + "</li>")
        chips.append('<li class="chip end">End</li>')
        blocks.append(f'<div class="tree-path" id="tree-{slug(f.name)}">{head}'
                      f'<ol class="path">{"".join(chips)}</ol></div>')
    if not blocks:
        return '<p class="missing">No execution functions found in the program.</p>'
    source_note = "from tree.json" if nodes else "from the program's own node comments"
    return f'<p class="muted">Node descriptions {source_note}.</p>' + "".join(blocks)
