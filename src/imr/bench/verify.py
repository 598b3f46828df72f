"""Checks that authored ground truth is right, for the dataset tests and for authors:
the GT makespan is proven optimal by CP-SAT, and the deterministic program for the GT
plan runs and reaches exactly the GT Status. `python -m imr.bench.verify [TASK ...]`."""

from __future__ import annotations

import sys

from imr.bench.dataset import BenchTask, Dataset, load_dataset
from imr.errors import ImrError
from imr.execution import execute
from imr.graph import build_graph
from imr.graph.schedule_graph import orient
from imr.process_tree import default_tree
from imr.programs import generate_program, render_program
from imr.solvers import SolverOptions, SolveStatus, solve


def verify_task(dataset: Dataset, task: BenchTask, time_limit: float = 20.0) -> list[str]:
    """Every way the task's ground truth is wrong; empty when it is right."""
    scene, gt = dataset.scene_of(task), task.ground_truth
    graph = build_graph(scene, gt.plan)
    result = solve(graph, "cpsat", SolverOptions(time_limit=time_limit, workers=2))
    problems = []
    if result.status is not SolveStatus.OPTIMAL:
        problems.append(
            f"CP-SAT did not prove an optimum ({result.status.value}) in {time_limit:g} s"
        )
    elif result.makespan != gt.makespan:
        problems.append(
            f"ground_truth.makespan is {gt.makespan} but the optimum is {result.makespan}"
        )
    if result.schedule is None:
        return problems
    f = orient(graph, result.schedule)
    try:
        source = render_program(
            generate_program(scene, gt.plan, f.schedule.allocation, default_tree())
        )
    except ImrError as exc:
        return [*problems, f"no deterministic program: {exc}"]
    run = execute(scene, f, source)
    if not run.executable:
        problems.append(
            f"the deterministic program fails: {run.error.sentence() if run.error else '?'}"
        )
    elif sorted(run.status) != sorted(gt.status):
        extra = sorted(set(run.status) - set(gt.status))
        missing = sorted(set(gt.status) - set(run.status))
        problems.append(
            f"ground_truth.status differs from the run: missing {missing}, extra {extra}"
        )
    return problems


def main(argv: list[str]) -> int:
    dataset = load_dataset()
    tasks = [dataset.task(t) for t in argv] if argv else dataset.tasks
    bad = 0
    for task in tasks:
        problems = verify_task(dataset, task)
        bad += bool(problems)
        print(f"{task.id}: {'ok' if not problems else '; '.join(problems)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
