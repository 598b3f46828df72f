"""The methods that are imr's own pipeline with different settings: `imr` (the paper's:
rules + chain-of-thought planning, disjunctive graph + FIFO, tree-guided LLM programs),
`imr-cpsat` (the same with the exact solver), `symbolic` (offline planner and
deterministic tree programs, no model), `goal` (a model asked for the goals only, compiled
by the symbolic planner's router; tree-guided LLM programs) and `auto` (symbolic, the goal
planner where symbolic refuses; tree-walk programs, as `imr run` by default)."""

from __future__ import annotations

from dataclasses import dataclass

from imr.bench.dataset import BenchTask
from imr.bench.methods.base import MethodRun
from imr.llm import LLM
from imr.pipeline import RunOptions, run
from imr.scene.models import Scene


@dataclass(frozen=True)
class PipelineMethod:
    name: str
    planner: str
    solver: str
    generator: str
    uses_llm: bool

    def run(self, task: BenchTask, scene: Scene, llm: LLM | None) -> MethodRun:
        options = RunOptions(  # the bench scores each solver as it is: no fallback
            planner=self.planner,
            solver=self.solver,
            generator=self.generator,
            llm=llm,
            fallback=False,
        )
        return MethodRun.from_pipeline(run(scene, task.instruction, options))


IMR = PipelineMethod("imr", planner="imr", solver="fifo", generator="llm", uses_llm=True)
IMR_CPSAT = PipelineMethod(
    "imr-cpsat", planner="imr", solver="cpsat", generator="llm", uses_llm=True
)
SYMBOLIC = PipelineMethod(
    "symbolic", planner="symbolic", solver="cpsat", generator="tree", uses_llm=False
)
GOAL = PipelineMethod("goal", planner="goal", solver="cpsat", generator="llm", uses_llm=True)
AUTO = PipelineMethod("auto", planner="auto", solver="cpsat", generator="tree", uses_llm=True)
