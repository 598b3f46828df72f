"""Ask, check, send the reasons back: the repair loop that every model planner shares.

An answer is read by the planner (`read`: the result, or the problems found); an answer
cut off at the token cap goes back as "too long" rather than as the parse errors of a
fragment. After `rounds` repairs the last problems end the loop as one `ModelError`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from imr.errors import ModelError
from imr.llm import LLM, Message
from imr.llm.prompts import render_prompt

R = TypeVar("R")
PROMPTS = "imr.planners"


def ask_with_repairs(
    llm: LLM,
    messages: list[Message],
    schema: dict[str, Any],
    read: Callable[[str], tuple[R | None, list[str]]],
    *,
    rounds: int,
    repair: str,
    cut_off: str,
    failure: str,
) -> tuple[R, int]:
    """The first usable result and the number of answers it took. `repair` names the
    prompt template (with `$problems`); `failure` begins the final error's message."""
    problems: list[str] = []
    for attempt in range(1, rounds + 2):
        done = llm.complete(messages, schema=schema, stage="plan")
        result, problems = (None, [cut_off]) if done.truncated else read(done.text)
        if result is not None:
            return result, attempt
        listed = "\n".join(f"- {p}" for p in problems)
        messages = [
            *messages,
            {"role": "assistant", "content": done.text},
            {"role": "user", "content": render_prompt(PROMPTS, repair, problems=listed)},
        ]
    shown = "; ".join(problems[:5]) + (
        f" (and {len(problems) - 5} more)" if len(problems) > 5 else ""
    )
    raise ModelError(f"{failure} after {rounds} repair round(s): {shown}")
