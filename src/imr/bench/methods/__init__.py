"""Benchmark methods by name. A new method is one new file and one line here."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from imr.bench.methods.base import BenchMethod, MethodRun
from imr.bench.methods.imr_dependency import ImrDependency
from imr.bench.methods.imr_no_tree import IMR_NO_TREE
from imr.bench.methods.imr_order import ImrOrder
from imr.bench.methods.lamma_o import LAMMA_O
from imr.bench.methods.lamma_s import LAMMA_S
from imr.bench.methods.lip_o import LipO
from imr.bench.methods.oracle import OracleMethod
from imr.bench.methods.pipelines import AUTO, GOAL, IMR, IMR_CPSAT, SYMBOLIC, PipelineMethod
from imr.bench.methods.smart_llm import SmartLLM
from imr.errors import UnknownNameError
from imr.programs.generators import GENERATORS

METHODS: dict[str, Callable[[], BenchMethod]] = {
    "imr": lambda: IMR,
    "imr-cpsat": lambda: IMR_CPSAT,
    "symbolic": lambda: SYMBOLIC,
    "goal": lambda: GOAL,
    "auto": lambda: AUTO,
    "oracle": OracleMethod,
    "smart-llm": SmartLLM,
    "lamma-s": lambda: LAMMA_S,
    "lamma-o": lambda: LAMMA_O,
    "lip-o": LipO,
    "imr-order": ImrOrder,
    "imr-dependency": ImrDependency,
    "imr-no-tree": lambda: IMR_NO_TREE,
}


def get_method(name: str, generator: str | None = None) -> BenchMethod:
    """The method by name; `generator` swaps the program generator of imr's own pipeline
    methods (imr, imr-cpsat, symbolic, goal, auto), e.g. `tree` where LLM programs take too long."""
    if name not in METHODS:
        raise UnknownNameError("benchmark method", name, METHODS)
    method = METHODS[name]()
    if generator is not None and isinstance(method, PipelineMethod):
        if generator not in GENERATORS:
            raise UnknownNameError("program generator", generator, GENERATORS)
        uses_llm = method.planner != "symbolic" or generator != "tree"
        return replace(method, generator=generator, uses_llm=uses_llm)
    return method


__all__ = ["METHODS", "BenchMethod", "MethodRun", "get_method"]
