"""Getting JSON and code out of what models actually write.

Models wrap answers in code fences, precede them with reasoning (Qwen3 and other
thinking models write `<think>...</think>` first), or add a sentence after. These helpers
find the payload and say clearly when there is none.
"""

from __future__ import annotations

import json
import re
from typing import Any

_THINK = re.compile(r"<think>.*?(</think>|$)", re.DOTALL | re.IGNORECASE)
_FENCE = re.compile(r"```[ \t]*([A-Za-z0-9_+-]*)[ \t]*\n(.*?)```", re.DOTALL)


class ParseError(ValueError):
    """The answer holds no usable payload; the message is fit to send back to the model."""


def strip_thinking(text: str) -> str:
    return _THINK.sub("", text).strip()


def _fenced(text: str, languages: tuple[str, ...]) -> list[str]:
    return [body for lang, body in _FENCE.findall(text) if lang.lower() in languages]


def extract_json(text: str) -> Any:
    """The JSON value in an answer: fenced, bare, or the first balanced object or list."""
    body = strip_thinking(text)
    candidates = [*_fenced(body, ("json", "")), body]
    for candidate in candidates:
        try:
            return json.loads(candidate)
        except json.JSONDecodeError:
            pass
    decoder = json.JSONDecoder()
    for i, ch in enumerate(body):
        if ch in "{[":
            try:
                return decoder.raw_decode(body, i)[0]
            except json.JSONDecodeError:
                continue
    raise ParseError("the answer contains no valid JSON; reply with one JSON object only")


def extract_python(text: str) -> str:
    """The Python program in an answer: the fenced block(s), or the whole answer."""
    body = strip_thinking(text)
    blocks = _fenced(body, ("python", "py", ""))
    if blocks:
        return "\n\n".join(b.strip("\n") for b in blocks) + "\n"
    if "def " in body or "(" in body:
        return body + "\n"
    raise ParseError("the answer contains no Python program; reply with one ```python block")
