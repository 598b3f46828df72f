"""Small HTML helpers for the reports: escaping, tables, ids, inlined files and the page
shell (styles and script inlined from the package's templates, nothing fetched)."""

from __future__ import annotations

import base64
import hashlib
import html
import json
import re
from collections.abc import Iterable, Sequence
from importlib import resources
from pathlib import Path
from typing import Any


def esc(value: object) -> str:
    return html.escape("" if value is None else str(value), quote=True)


def slug(value: str) -> str:
    """An HTML id fragment for any name: readable, and distinct for distinct names."""
    clean = re.sub(r"[^A-Za-z0-9_-]+", "-", value).strip("-") or "x"
    if clean == value:
        return clean
    return f"{clean}-{hashlib.sha1(value.encode()).hexdigest()[:6]}"


def table(
    header: Sequence[str], rows: Iterable[Sequence[object]], cls: str = "", raw: bool = False
) -> str:
    """A plain table; cells are escaped unless `raw` (then they are HTML already)."""
    cell = (lambda v: str(v)) if raw else esc
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{cell(v)}</td>" for v in r) + "</tr>" for r in rows)
    klass = f' class="{cls}"' if cls else ""
    return f"<table{klass}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def facts(rows: Iterable[tuple[str, object]]) -> str:
    """A two-column table of labelled values."""
    body = "".join(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in rows)
    return f'<table class="facts"><tbody>{body}</tbody></table>'


def missing(text: str) -> str:
    return f'<p class="missing">{esc(text)}</p>'


def section(sid: str, title: str, body: str) -> str:
    return f'<section id="{sid}"><h2>{esc(title)}</h2>\n{body}\n</section>'


def data_uri(path: Path, mime: str = "image/png") -> str:
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def script_json(element_id: str, data: Any) -> str:
    """JSON for the page's script, safe inside <script>: no '<', '>' or '&' at all, so
    neither '</script' nor '<!--' can change how the page is parsed."""
    text = json.dumps(data, separators=(",", ":"))
    text = text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    return f'<script type="application/json" id="{element_id}">{text}</script>'


def template(name: str) -> str:
    return (resources.files("imr.report") / "templates" / name).read_text(encoding="utf-8")


def page(title: str, nav: Sequence[tuple[str, str]], body: str, script: bool = True) -> str:
    links = " ".join(f'<a href="#{sid}">{esc(label)}</a>' for sid, label in nav)
    js = f"<script>\n{template('report.js')}\n</script>" if script else ""
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'
        f"<title>{esc(title)}</title>\n<style>\n{template('report.css')}\n</style></head>\n"
        f"<body><header><h1>{esc(title)}</h1><nav>{links}</nav></header>\n<main>\n{body}\n"
        f"</main>\n{js}\n</body></html>\n"
    )
