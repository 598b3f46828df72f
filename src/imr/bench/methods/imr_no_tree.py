"""`imr-no-tree`: the paper's "w/o T" ablation (Table II). imr's planning (rules and chain
of thought, disjunctive graph, FIFO), with programs generated from the program examples E
instead of the process tree T (the "llm-examples" generator, same checking and repair)."""

from __future__ import annotations

from imr.bench.methods.pipelines import PipelineMethod

IMR_NO_TREE = PipelineMethod(
    "imr-no-tree", planner="imr", solver="fifo", generator="llm-examples", uses_llm=True
)
