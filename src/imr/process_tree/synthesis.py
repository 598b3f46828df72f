"""Tree synthesis (Section IV-B): an LLM segments the example programs by function,
merges identical nodes, and refines the descriptions of differing ones by the scene.

The answer is validated like any tree (`check_tree`); problems go back to the model for a
bounded number of rounds. The result still needs the manual check the paper requires:
`imr tree synthesize` prints it for that.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from pydantic import ValidationError

from imr.jsonio import problems_from_validation
from imr.llm import LLM, Message, ParseError, extract_json
from imr.llm.prompts import render_prompt
from imr.process_tree.model import ProcessTree
from imr.process_tree.validate import check_tree
from imr.program_examples import ProgramExample

PROMPTS = "imr.process_tree"


@dataclass(frozen=True)
class SynthesisReport:
    ok: bool
    tree: ProcessTree | None
    problems: tuple[str | None, ...]  # per answer; None for the accepted one

    def summary(self) -> str:
        if self.ok:
            return f"tree accepted after {len(self.problems)} answer(s)"
        return (
            f"no valid tree after {len(self.problems)} answer(s); last problem: {self.problems[-1]}"
        )


def _examples_text(examples: Sequence[ProgramExample]) -> str:
    return "\n\n".join(
        f"Example {i + 1} ({e.name}): {e.instruction}\nScene (JSON):\n"
        f"{e.scene.model_dump_json()}\nProgram:\n```python\n{e.program}```"
        for i, e in enumerate(examples)
    )


def _problem(answer: str) -> tuple[str | None, ProcessTree | None]:
    try:
        data = extract_json(answer)
    except ParseError as exc:
        return str(exc), None
    try:
        tree = ProcessTree.model_validate(data)
    except ValidationError as exc:
        listed = "; ".join(str(p) for p in problems_from_validation(exc, ProcessTree)[:8])
        return f"it does not match the tree format: {listed}", None
    problems = check_tree(tree)
    if problems:
        return "; ".join(str(p) for p in problems[:8]), None
    return None, tree


def synthesize_tree(
    llm: LLM, examples: Sequence[ProgramExample], *, repair_rounds: int = 2
) -> SynthesisReport:
    messages: list[Message] = [
        {
            "role": "user",
            "content": render_prompt(PROMPTS, "synthesize", examples=_examples_text(examples)),
        }
    ]
    schema = ProcessTree.model_json_schema()
    problems: list[str | None] = []
    for _ in range(repair_rounds + 1):
        answer = llm.complete(messages, schema=schema, stage="tree").text
        problem, tree = _problem(answer)
        problems.append(problem)
        if tree is not None:
            return SynthesisReport(True, tree, tuple(problems))
        messages = [
            *messages,
            {"role": "assistant", "content": answer},
            {"role": "user", "content": render_prompt(PROMPTS, "repair", problem=problem or "")},
        ]
    return SynthesisReport(False, None, tuple(problems))
