"""Prompt templates live in files beside the code that uses them, readable on their own.

They use `$name` placeholders (string.Template), so JSON braces need no escaping.
"""

from __future__ import annotations

from importlib import resources
from string import Template


def render_prompt(package: str, name: str, **values: str) -> str:
    """The template `prompts/<name>.md` of `package` with every placeholder filled."""
    text = (resources.files(package) / "prompts" / f"{name}.md").read_text(encoding="utf-8")
    return Template(text).substitute(values)
