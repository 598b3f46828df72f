"""IMR-Bench's data: every ground truth is valid, optimal and executable, the tiers match
the paper's, and together the tasks exercise every branch of the process tree."""

from __future__ import annotations

from statistics import mean

import pytest

from imr.bench import Dataset, Tier, load_dataset
from imr.bench.runner import TaskRecord, run_bench
from imr.graph import build_graph
from imr.process_tree import Context, choose_branch, default_tree

DATASET = load_dataset()


@pytest.fixture(scope="module")
def oracle() -> dict[str, TaskRecord]:
    """The GT plans through CP-SAT, the deterministic generator and the simulator."""
    return {r.task: r for r in run_bench(DATASET, ["oracle"], DATASET.tasks, None, jobs=4)}


def test_the_sizes_are_the_papers() -> None:
    assert len(DATASET.scenes) == 23
    assert [len(DATASET.tier(t)) for t in Tier] == [10, 15, 25]
    robots = sorted(len(s.robots) for s in DATASET.scenes.values())
    assert robots[0] == 1 and robots[-1] == 7


@pytest.mark.parametrize(
    ("tier", "low", "high"), [(Tier.SINGLE, 2, 4), (Tier.SIMPLE, 4, 7), (Tier.COMPLEX, 10, 15)]
)
def test_average_operations_per_tier_are_near_the_papers(
    tier: Tier, low: float, high: float
) -> None:
    average = mean(len(t.ground_truth.operations) for t in DATASET.tier(tier))
    assert low <= average <= high, average


@pytest.mark.parametrize("task", [t.id for t in DATASET.tasks])
def test_each_ground_truth_is_optimal_executable_and_reaches_its_status(
    task: str, oracle: dict[str, TaskRecord]
) -> None:
    """CP-SAT proves the authored makespan optimal (SE = 1 with status optimal), the
    deterministic program runs (Exe = 1) and reaches exactly the authored Status (GCR = 1,
    no side effects): the oracle scores 1 on every metric."""
    record = oracle[task]
    assert record.details["schedule_status"] == "optimal"
    assert (record.oc, record.se, record.exe, record.gcr, record.sr) == (1, 1, 1, 1, 1), (
        record.reason
    )
    assert record.side_effects == []


def test_tasks_are_distinct_and_scenes_are_used() -> None:
    instructions = [" ".join(t.instruction.lower().split()) for t in DATASET.tasks]
    assert len(set(instructions)) == len(instructions)
    assert {t.scene for t in DATASET.tasks} == set(DATASET.scenes)


def _branches(dataset: Dataset) -> set[int]:
    tree = default_tree()
    used: set[int] = set()
    for task in dataset.tasks:
        scene = dataset.scene_of(task)
        robot_of = {a.operation: a.robot for a in task.ground_truth.allocations}
        for op in task.ground_truth.operations:
            ctx = Context(
                robot=scene.robots_by_id[robot_of[op.id]],
                machine_1=scene.machines_by_id[op.machine_1],
                machine_2=scene.machines_by_id[op.machine_2] if op.machine_2 else None,
                workpiece=scene.workpieces_by_id[op.workpiece],
            )
            used |= set(choose_branch(tree, op.type.value, ctx, op.id))
    return used


def test_every_device_and_camera_variant_is_exercised() -> None:
    """Every camera node of the process tree lies on some task's branch: both cameras,
    both grippers, both assembly tools, every operation type. (The paper's cells all have
    cameras; the taught-point branches are exercised by the camera-less example and by
    tests/skills/test_perception.py.)"""
    camera = {n.index for n in default_tree().nodes if "taught_" not in n.condition}
    assert _branches(DATASET) == camera


def test_shared_machines_and_small_capacities_occur() -> None:
    shared = small = 0
    for task in DATASET.tier(Tier.COMPLEX) + DATASET.tier(Tier.SIMPLE):
        scene = DATASET.scene_of(task)
        graph = build_graph(scene, task.ground_truth.plan)
        robots_per_machine: dict[str, set[str]] = {}
        for n in graph.nodes:
            for m in (n.machine_1, n.machine_2):
                if m is not None and n.robot is not None:
                    robots_per_machine.setdefault(m, set()).add(n.robot)
        shared += any(len(r) > 1 for r in robots_per_machine.values())
        small += any(c <= 2 for c in graph.resources.capacity.values())
    assert shared >= 20 and small >= 10
