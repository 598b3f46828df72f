"""Program generators by name, each one small function: the deterministic tree walk, the
LLM guided by the tree (the paper's method), and the LLM guided by examples E ("w/o T")."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from imr.errors import ModelError, UnknownNameError
from imr.graph.schedule_graph import ScheduleGraph
from imr.llm import LLM
from imr.plan.models import TaskPlan
from imr.process_tree import ProcessTree, default_tree
from imr.program_examples import load_examples
from imr.programs.checking import simulation_checker
from imr.programs.deterministic import generate_program
from imr.programs.llm_generator import GenerationReport, generate_with_llm
from imr.programs.model import Program
from imr.programs.render import render_program
from imr.scene.models import Scene


@dataclass
class GenerationInputs:
    scene: Scene
    plan: TaskPlan
    f: ScheduleGraph
    tree: ProcessTree | None = None
    llm: LLM | None = None
    repair_rounds: int = 2
    reports: list[GenerationReport] = field(default_factory=list)


#: Inputs in; P and the exact source that was checked out.
Generator = Callable[[GenerationInputs], tuple[Program, str]]


def _tree(inputs: GenerationInputs) -> tuple[Program, str]:
    tree = inputs.tree or default_tree()
    program = generate_program(inputs.scene, inputs.plan, inputs.f.schedule.allocation, tree)
    return program, render_program(program)


def _llm(inputs: GenerationInputs, with_tree: bool) -> tuple[Program, str]:
    if inputs.llm is None:
        raise ModelError("the llm generator needs a model: pass --model or set IMR_LLM_MODEL")
    report = generate_with_llm(
        inputs.llm,
        inputs.scene,
        inputs.plan,
        inputs.f.schedule.allocation,
        simulation_checker(inputs.scene, inputs.plan, inputs.f),
        tree=(inputs.tree or default_tree()) if with_tree else None,
        examples=() if with_tree else load_examples(),
        repair_rounds=inputs.repair_rounds,
    )
    inputs.reports.append(report)
    if report.program is None or report.source is None:
        raise ModelError(report.summary())
    return report.program, report.source


GENERATORS: dict[str, Generator] = {
    "tree": _tree,
    "llm": lambda inputs: _llm(inputs, with_tree=True),
    "llm-examples": lambda inputs: _llm(inputs, with_tree=False),
}


def generate(name: str, inputs: GenerationInputs) -> tuple[Program, str]:
    """(P, its source) from the generator `name`."""
    if name not in GENERATORS:
        raise UnknownNameError("program generator", name, GENERATORS)
    return GENERATORS[name](inputs)
