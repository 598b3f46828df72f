"""G = {V, C, D_M, D_R} built in explicit steps, its exports, and the schedule graph F."""

from __future__ import annotations

import json
from dataclasses import replace

import networkx as nx
import pytest
from hypothesis import given, settings

from imr.examples import example_file
from imr.graph import SOURCE, TERMINAL, ArcKind, DisjunctiveGraph, build_graph, unallocate
from imr.graph.checker import check_schedule
from imr.graph.export import graph_to_dot, graph_to_json, schedule_graph_to_dot
from imr.graph.schedule_graph import left_shift, orient
from imr.graph.schedules import Schedule, Slot
from imr.plan import TaskPlan, load_plan
from imr.scene import Scene, load_scene
from imr.solvers import solve
from tests.strategies import graphs


@pytest.fixture(scope="module")
def cell() -> tuple[Scene, TaskPlan]:
    scene = load_scene(example_file("polishing", "scene.json"))
    return scene, load_plan(example_file("polishing", "plan.json"), scene)


@pytest.fixture(scope="module")
def graph(cell: tuple[Scene, TaskPlan]) -> DisjunctiveGraph:
    return build_graph(*cell)


def test_vertices_follow_the_operations(graph: DisjunctiveGraph) -> None:
    assert [n.id for n in graph.nodes] == [f"O{i}" for i in range(1, 10)]
    assert graph.by_id["O2"].robot == "Robot 2"
    assert graph.by_id["O1"].candidates == ("Robot 1",)


def test_conjunctive_arcs_chain_each_workpiece_from_source_to_terminal(
    graph: DisjunctiveGraph,
) -> None:
    arcs = {(a.tail, a.head) for a in graph.conjunctive}
    assert {(SOURCE, "O1"), ("O1", "O2"), ("O2", "O3"), ("O3", TERMINAL)} <= arcs
    assert len(arcs) == 12


def test_machine_edges_join_processing_on_the_exclusive_table(graph: DisjunctiveGraph) -> None:
    pairs = {(a.tail, a.head) for a in graph.machine_edges}
    assert pairs == {("O2", "O5"), ("O2", "O8"), ("O5", "O8")}
    assert {a.resource for a in graph.machine_edges} == {"Polishing table 1"}


def test_robot_edges_join_operations_of_the_same_robot(graph: DisjunctiveGraph) -> None:
    assert len(graph.robot_edges) == 9
    robot_1 = {(a.tail, a.head) for a in graph.robot_edges if a.resource == "Robot 1"}
    assert robot_1 == {("O1", "O4"), ("O1", "O7"), ("O4", "O7")}


def test_non_exclusive_machine_has_no_machine_edges(cell: tuple[Scene, TaskPlan]) -> None:
    scene, plan = cell
    data = scene.model_dump(mode="json")
    data["machines"][1]["exclusive"] = False
    relaxed = build_graph(Scene.model_validate(data), plan)
    assert relaxed.machine_edges == ()


def test_stays_follow_each_workpiece(graph: DisjunctiveGraph) -> None:
    w1 = [(s.machine, s.enter, s.leave) for s in graph.stays if s.workpiece == "W1"]
    assert w1 == [
        ("Pallet", None, "O1"),
        ("Polishing table 1", "O1", "O3"),
        ("Conveyor belt", "O3", None),
    ]
    assert graph.resources.capacity == {"Polishing table 1": 2}


def test_unallocate_drops_robot_edges_but_keeps_candidates(graph: DisjunctiveGraph) -> None:
    free = unallocate(graph)
    assert free.robot_edges == ()
    assert free.flexible
    assert all(n.robot is None and n.candidates for n in free.nodes)


def test_json_export_round_trips_through_json(graph: DisjunctiveGraph) -> None:
    doc = json.loads(json.dumps(graph_to_json(graph)))
    assert len(doc["vertices"]) == 9
    assert len(doc["machine_disjunctive"]) == 3
    assert doc["conjunctive"][0] == {
        "from": "S",
        "to": "O1",
        "kind": "conjunctive",
        "resource": None,
    }


def test_dot_export_draws_disjunctive_edges_dotted_and_undirected(graph: DisjunctiveGraph) -> None:
    dot = graph_to_dot(graph)
    assert dot.startswith("digraph G {")
    assert '"O2" -> "O5" [color="#e65100", style=dotted, dir=none' in dot
    assert '"O1" -> "O4" [color="#1565c0", style=dotted, dir=none' in dot
    assert 'subgraph "cluster_W1"' in dot


def test_schedule_graph_orients_every_edge_by_start_time(graph: DisjunctiveGraph) -> None:
    result = solve(graph, "fifo")
    assert result.schedule is not None
    f = orient(graph, result.schedule)
    # C, then each resource's next operation only: 3 polishes on the table (2 arcs), three
    # robots with 3 operations each (2 arcs each), and one capacity arc.
    assert len(f.arcs) == 12 + 2 + 3 * 2 + 1
    full = list(f.oriented_edges())
    assert len(full) == 3 + 9  # every edge of D_M and D_R, oriented
    for arc in full:
        assert result.schedule.by_op[arc.tail].start < result.schedule.by_op[arc.head].start
        assert nx.has_path(f.digraph, arc.tail, arc.head)  # implied by the sparse F
    capacity = [(a.tail, a.head) for a in f.arcs if a.kind is ArcKind.CAPACITY]
    assert capacity == [("O3", "O7")]  # W3 enters the two-place table after W1 leaves
    assert f.earliest_starts() == {s.op: s.start for s in result.schedule.slots}
    starts = result.schedule.by_op
    for arc in f.arcs:
        if arc.kind is not ArcKind.CONJUNCTIVE:
            assert starts[arc.tail].start < starts[arc.head].start
    assert nx.is_directed_acyclic_graph(f.digraph)
    assert "dir=none" not in schedule_graph_to_dot(f)


def test_waits_for_names_the_capacity_release(graph: DisjunctiveGraph) -> None:
    result = solve(graph, "fifo")
    assert result.schedule is not None
    waits = orient(graph, result.schedule).waits_for()
    assert waits["O7"] == "O3"  # W3 waits for W1 to leave the two-place table
    assert waits["O2"] == "O1"
    assert waits["O1"] is None


@settings(max_examples=30, deadline=None)
@given(graphs(flexible=True))
def test_f_is_acyclic_and_left_shift_keeps_feasibility(graph: DisjunctiveGraph) -> None:
    result = solve(graph, "cpsat")
    if result.schedule is None:
        return
    orient(graph, result.schedule)  # raises InternalError on a cycle
    delayed = Schedule.of(
        [replace(s, start=s.start + 3, end=s.end + 3) for s in result.schedule.slots]
    )
    assert check_schedule(graph, delayed) == []
    shifted = left_shift(graph, delayed)
    assert check_schedule(graph, shifted) == []
    assert shifted.makespan <= result.schedule.makespan


def test_partner_arcs_make_assembly_wait_for_its_base_and_keep_it_there() -> None:
    from imr.program_examples import bundled_examples_dir, load_example

    example = load_example(bundled_examples_dir() / "gearbox_cover_screwing")
    graph = build_graph(example.scene, example.plan)
    partner = [(a.tail, a.head, a.resource) for a in graph.conjunctive if a.resource]
    ops = {op.id: op for op in example.plan.operations}
    for tail, head, resource in partner:
        assert resource is not None and resource.startswith("partner ")
        assert ops[tail].type.value == "transport" and ops[head].type.value == "assemble"
        assert ops[tail].machine_2 == ops[head].machine_1  # the base arrives where it is assembled
    assert len(partner) == 2
    for solver in ("fifo", "cpsat"):
        result = solve(graph, solver)
        assert result.schedule is not None
        slots = result.schedule.by_op
        assert all(slots[t].end <= slots[h].start for t, h, _ in partner)


@settings(max_examples=40, deadline=None)
@given(graphs(flexible=True))
def test_sparse_f_implies_every_oriented_edge_and_runs_feasibly(graph: DisjunctiveGraph) -> None:
    """F keeps each resource's next operation and one capacity arc per stay: linear in
    the operations. It must still order every pair G's edges name, and starting each
    operation once its F-predecessors end must be a schedule the checker accepts."""
    result = solve(graph, "fifo")
    if result.schedule is None:
        return
    f = orient(graph, result.schedule)
    per_stay = sum(len(f.graph.stays_on(m)) for m in f.graph.resources.capacity)
    resource_arcs = [a for a in f.arcs if a.kind is not ArcKind.CONJUNCTIVE]
    zones = sum(len(f.graph.zones_of(n)) for n in f.graph.nodes)
    assert len(resource_arcs) <= 2 * len(f.graph.nodes) + zones + per_stay
    for arc in f.oriented_edges():
        assert nx.has_path(f.digraph, arc.tail, arc.head)
    start = f.earliest_starts()
    shifted = Schedule.of(
        [Slot(s.op, start[s.op], start[s.op] + s.end - s.start, s.robot) for s in f.schedule.slots]
    )
    assert check_schedule(f.graph, shifted) == []
    assert shifted.makespan <= result.schedule.makespan
