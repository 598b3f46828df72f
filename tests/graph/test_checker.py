"""The independent checker catches every kind of violation, each with a clear sentence."""

from __future__ import annotations

from dataclasses import replace

import pytest

from imr.examples import example_file
from imr.graph import DisjunctiveGraph, build_graph, unallocate
from imr.graph.checker import check_schedule
from imr.graph.schedules import Schedule, Slot
from imr.plan import load_plan
from imr.scene import load_scene

# The FIFO schedule of the paper's example: (op, start, robot); every duration is 1.
PAPER = [
    ("O1", 0, "Robot 1"), ("O4", 1, "Robot 1"), ("O7", 3, "Robot 1"),
    ("O2", 1, "Robot 2"), ("O5", 2, "Robot 2"), ("O8", 4, "Robot 2"),
    ("O3", 2, "Robot 3"), ("O6", 3, "Robot 3"), ("O9", 5, "Robot 3"),
]  # fmt: skip


@pytest.fixture(scope="module")
def graph() -> DisjunctiveGraph:
    scene = load_scene(example_file("polishing", "scene.json"))
    return build_graph(scene, load_plan(example_file("polishing", "plan.json"), scene))


def schedule(**changes: tuple[int, str]) -> Schedule:
    rows = {op: (start, robot) for op, start, robot in PAPER} | changes
    return Schedule.of([Slot(op, s, s + 1, r) for op, (s, r) in rows.items()])


def test_the_paper_schedule_is_feasible(graph: DisjunctiveGraph) -> None:
    assert check_schedule(graph, schedule()) == []


def test_capacity_violation_is_reported_with_the_workpieces(graph: DisjunctiveGraph) -> None:
    # Loading W3 at step 3 while W1 and W2 are both still on the two-place table.
    problems = check_schedule(graph, schedule(O7=(2, "Robot 1")))
    assert problems == [
        "machine Polishing table 1 holds 3 workpieces at step 2 (W1, W2, W3) but its capacity is 2"
    ]


def test_a_place_freed_at_t_can_be_taken_at_t(graph: DisjunctiveGraph) -> None:
    # O3 takes W1 away during step 3 (ends at 3); O7 brings W3 from time 3: allowed.
    assert check_schedule(graph, schedule(O7=(3, "Robot 1"))) == []


def test_robot_overlap(graph: DisjunctiveGraph) -> None:
    problems = check_schedule(graph, schedule(O4=(0, "Robot 1")))
    assert "robot Robot 1: O1 [0,1) overlaps O4 [0,1)" in problems


def test_exclusive_machine_overlap(graph: DisjunctiveGraph) -> None:
    # A phantom second polisher and an unlimited table: only exclusivity is at stake.
    flexible = unallocate(graph)
    nodes = tuple(
        replace(n, candidates=(*n.candidates, "Robot 9")) if n.type == "polish" else n
        for n in flexible.nodes
    )
    roomy = replace(flexible, nodes=nodes, resources=replace(graph.resources, capacity={}))
    changed = schedule(O2=(2, "Robot 9"), O3=(3, "Robot 3"), O6=(4, "Robot 3"))
    assert check_schedule(roomy, changed) == [
        "machine Polishing table 1: O2 [2,3) overlaps O5 [2,3)"
    ]


def test_precedence(graph: DisjunctiveGraph) -> None:
    problems = check_schedule(graph, schedule(O2=(0, "Robot 2")))
    assert "O2 starts at 0 before its predecessor O1 ends at 1" in problems


def test_wrong_robot(graph: DisjunctiveGraph) -> None:
    problems = check_schedule(graph, schedule(O9=(5, "Robot 1")))
    assert "O9 runs on Robot 1 but is allocated to Robot 3" in problems


def test_flexible_robot_must_be_capable(graph: DisjunctiveGraph) -> None:
    problems = check_schedule(unallocate(graph), schedule(O2=(1, "Robot 1")))
    assert "O2 runs on Robot 1, which cannot do it (can: ['Robot 2'])" in problems


def test_missing_duplicate_and_unknown_operations(graph: DisjunctiveGraph) -> None:
    slots = [s for s in schedule().slots if s.op != "O9"]
    slots += [Slot("O1", 7, 8, "Robot 1"), Slot("O42", 0, 1, "Robot 1")]
    problems = check_schedule(graph, Schedule(tuple(slots)))
    assert "O9 is not scheduled" in problems
    assert "O1 is scheduled 2 times" in problems
    assert "O42 is scheduled but is not an operation of the plan" in problems


def test_duration_and_negative_start(graph: DisjunctiveGraph) -> None:
    slots = [s for s in schedule().slots if s.op != "O1"] + [Slot("O1", -1, 1, "Robot 1")]
    problems = check_schedule(graph, Schedule(tuple(slots)))
    assert "O1 starts at -1, before time 0" in problems
    assert "O1 lasts 2 steps but its duration is 1" in problems
