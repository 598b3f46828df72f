"""The paper's program generator: an LLM guided by the process tree (or, for the "w/o T"
ablation, by the program examples E), with validation and repair.

Each round the answer's program is extracted, checked statically, parsed into P, and run
by the checker (the simulator, for the pipeline). Any problem goes back to the model, for
a bounded number of repair rounds; then the report says what went wrong, round by round.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from imr.errors import ProgramFormatError
from imr.llm import LLM, Message, ParseError, extract_python
from imr.llm.prompts import render_prompt
from imr.plan.models import TaskPlan
from imr.process_tree.model import ProcessTree
from imr.program_examples import ProgramExample
from imr.programs.model import TYPE_LABEL, Program
from imr.programs.render import parse_program
from imr.sandbox import check_program
from imr.scene.models import Scene
from imr.skills import SKILL_SUMMARIES, SKILLS

#: Program source in, a problem to send back (or None when it is accepted) out.
Checker = Callable[[str], str | None]
PROMPTS = "imr.programs"


@dataclass(frozen=True)
class Attempt:
    answer: str
    problem: str | None


@dataclass(frozen=True)
class GenerationReport:
    ok: bool
    program: Program | None
    source: str | None
    attempts: tuple[Attempt, ...]

    def summary(self) -> str:
        if self.ok:
            return f"program accepted after {len(self.attempts)} answer(s)"
        last = self.attempts[-1].problem if self.attempts else "no answer"
        return f"no acceptable program after {len(self.attempts)} answer(s); last problem: {last}"


def operations_listing(plan: TaskPlan, allocation: Mapping[str, str]) -> str:
    lines = []
    for i, op in enumerate(plan.operations):
        robot = allocation[op.id]
        where = (
            repr(op.machine_1) if op.machine_2 is None else f"{op.machine_1!r} to {op.machine_2!r}"
        )
        args = [TYPE_LABEL[op.type.value], op.workpiece, op.machine_1, op.machine_2, robot]
        call = ", ".join("None" if a is None else json.dumps(a, ensure_ascii=False) for a in args)
        lines.append(
            f"{i + 1}. {op.id}: {op.type.value} {op.workpiece} at {where} by {robot!r}"
            f" -> operation{i + 1}({call})"
        )
    return "\n".join(lines)


def _examples_text(examples: Sequence[ProgramExample]) -> str:
    return "\n\n".join(
        f"Example {i + 1}: {e.instruction}\nScene (JSON):\n{e.scene.model_dump_json()}\n"
        f"Program:\n```python\n{e.program}```"
        for i, e in enumerate(examples)
    )


def first_messages(
    scene: Scene,
    plan: TaskPlan,
    allocation: Mapping[str, str],
    tree: ProcessTree | None,
    examples: Sequence[ProgramExample] = (),
) -> list[Message]:
    skills = "\n".join(f"- {SKILL_SUMMARIES[name]}" for name in SKILLS)
    common = {"scene": scene.model_dump_json(), "operations": operations_listing(plan, allocation)}
    if tree is not None:
        user = render_prompt(PROMPTS, "with_tree", tree=tree.model_dump_json(), **common)
    else:
        user = render_prompt(PROMPTS, "with_examples", examples=_examples_text(examples), **common)
    return [
        {"role": "system", "content": render_prompt(PROMPTS, "system", skills=skills)},
        {"role": "user", "content": user},
    ]


def _problem(answer: str, check: Checker) -> tuple[str | None, str | None, Program | None]:
    """(problem, source, program) for one answer."""
    try:
        source = extract_python(answer)
    except ParseError as exc:
        return str(exc), None, None
    violations = check_program(source, SKILLS)
    if violations:
        listed = "; ".join(str(v) for v in violations[:5])
        return f"The sandbox rejected the program: {listed}.", source, None
    try:
        program = parse_program(source)
    except ProgramFormatError as exc:
        listed = "; ".join(str(p) for p in exc.problems[:5])
        return f"The program does not have the required shape: {listed}.", source, None
    return check(source), source, program


CUT_OFF = (
    "The answer stopped at the length limit before the program was complete. Write it "
    "again, shorter: no comments, one execution function per kind of operation."
)


def generate_with_llm(
    llm: LLM,
    scene: Scene,
    plan: TaskPlan,
    allocation: Mapping[str, str],
    check: Checker,
    *,
    tree: ProcessTree | None = None,
    examples: Sequence[ProgramExample] = (),
    repair_rounds: int = 2,
) -> GenerationReport:
    """Ask, check, and send problems back at most `repair_rounds` times; never raises for
    a bad answer (the report says what was wrong)."""
    messages = first_messages(scene, plan, allocation, tree, examples)
    attempts: list[Attempt] = []
    for _ in range(repair_rounds + 1):
        done = llm.complete(messages, stage="program")
        answer = done.text
        problem: str | None
        if done.truncated:  # a cut-off program: its syntax error would mislead the model
            problem, source, program = CUT_OFF, None, None
        else:
            problem, source, program = _problem(answer, check)
        attempts.append(Attempt(answer, problem))
        if problem is None and program is not None:
            return GenerationReport(True, program, source, tuple(attempts))
        messages = [
            *messages,
            {"role": "assistant", "content": answer},
            {"role": "user", "content": render_prompt(PROMPTS, "repair", problem=problem or "")},
        ]
    return GenerationReport(False, None, None, tuple(attempts))
