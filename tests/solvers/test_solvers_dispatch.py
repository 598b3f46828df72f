"""The dispatching rules, the proved lower bounds and the large-model path of CP-SAT:
bounds never pass a brute-force optimum, rules never beat it, FIFO is the paper's."""

from __future__ import annotations

import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from imr.examples.generate import line_with_operations
from imr.graph import DisjunctiveGraph, build_graph, unallocate
from imr.graph.checker import check_schedule
from imr.graph.schedule_graph import left_shift, orient
from imr.graph.schedules import Schedule, Slot
from imr.solvers import SolverOptions, solve
from imr.solvers.bounds import heads_and_tails, jackson_preemptive, lower_bound
from imr.solvers.dispatch import Rule, priority, run_rule, sample_mwkr
from imr.solvers.listing import Priority, State, list_schedule
from tests.strategies import brute_force_optimum, graphs

PROPERTY = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
RULES = ["mwkr", "mopnr", "spt", "dispatch"]


@PROPERTY
@given(graphs(), st.booleans())
def test_bounds_and_rules_bracket_the_optimum(graph: DisjunctiveGraph, flexible: bool) -> None:
    graph = unallocate(graph) if flexible else graph
    optimum = brute_force_optimum(graph)
    if optimum is None:
        return
    assert lower_bound(graph) <= optimum
    assert heads_and_tails(graph) <= optimum
    for name in RULES:
        result = solve(graph, name)  # solve() passes every schedule through the checker
        if result.makespan is not None:
            assert result.makespan >= optimum
            assert result.status.value != "optimal" or result.makespan == optimum


def test_jackson_preemptive_schedule() -> None:
    # (head, length, tail): the second job waits for the first, then its tail of 5 counts.
    assert jackson_preemptive([(0, 3, 0), (1, 2, 5)]) == 8
    assert jackson_preemptive([(0, 3, 9), (10, 1, 0)]) == 12
    assert jackson_preemptive([]) == 0


@pytest.fixture(scope="module")
def line() -> DisjunctiveGraph:
    scene, plan = line_with_operations(300, 12, seed=0)
    return build_graph(scene, plan)


@pytest.mark.parametrize("rule", list(Rule))
def test_each_rule_schedules_a_line_and_beats_no_bound(line: DisjunctiveGraph, rule: Rule) -> None:
    outcome = run_rule(line, rule)
    assert outcome.schedule is not None
    assert check_schedule(line, outcome.schedule) == []
    assert outcome.schedule.makespan >= lower_bound(line)


def test_the_best_rule_is_no_worse_than_fifo(line: DisjunctiveGraph) -> None:
    for graph in (line, unallocate(line)):
        best, fifo = solve(graph, "dispatch"), solve(graph, "fifo")
        assert best.makespan is not None and fifo.makespan is not None
        assert best.makespan <= fifo.makespan
        assert best.message.startswith("best rule: ")


def test_sampling_stops_in_time_and_returns_a_checked_schedule(line: DisjunctiveGraph) -> None:
    began = time.perf_counter()
    outcome = sample_mwkr(line, began + 0.3, seed=1)
    assert time.perf_counter() - began < 1.0
    assert outcome.schedule is not None
    assert check_schedule(line, outcome.schedule) == []


def test_cpsat_on_a_large_line_states_a_proved_bound() -> None:
    scene, plan = line_with_operations(600, 16, seed=3)
    graph = build_graph(scene, plan)
    result = solve(graph, "cpsat", SolverOptions(time_limit=2.0, workers=1))
    assert result.schedule is not None
    assert result.lower_bound == max(lower_bound(graph), result.lower_bound or 0)
    assert result.makespan is not None and result.makespan >= result.lower_bound
    assert result.makespan <= (solve(graph, "dispatch").makespan or 0)


@pytest.mark.parametrize("flexible", [False, True])
def test_the_fast_left_shift_is_the_schedule_graph_one(
    line: DisjunctiveGraph, flexible: bool
) -> None:
    graph = unallocate(line) if flexible else line
    fifo = solve(graph, "fifo").schedule
    assert fifo is not None
    later = [
        Slot(s.op, 2 * s.start + 1, 2 * s.start + 1 + s.end - s.start, s.robot) for s in fifo.slots
    ]
    stretched = Schedule.of(later)
    start = orient(graph, stretched).earliest_starts()
    expected = Schedule.of(
        [Slot(s.op, start[s.op], start[s.op] + s.end - s.start, s.robot) for s in stretched.slots]
    )
    assert left_shift(graph, stretched) == expected


def _naive_list_schedule(graph: DisjunctiveGraph, priority: Priority) -> Schedule | None:
    """The plain list scheduler: every ready operation tried in priority order at each
    event. `list_schedule` groups the ready ones by what they need; it must agree."""
    from collections import defaultdict

    state = State(graph)
    waiting = {n.id: len(graph.predecessors[n.id]) for n in graph.nodes}
    after: dict[str, list[str]] = defaultdict(list)
    for op, preds in graph.predecessors.items():
        for p in preds:
            after[p].append(op)
    queue = [(priority(n, 0), n.id) for n in graph.nodes if waiting[n.id] == 0]
    ending: dict[int, list[str]] = defaultdict(list)
    t = 0
    while len(state.slots) < len(graph.nodes):
        queue.sort()
        for entry in list(queue):
            if state.try_start(graph.by_id[entry[1]], t):
                queue.remove(entry)
                ending[state.slots[entry[1]].end].append(entry[1])
        future = [e for e in ending if e > t]
        if not future:
            return None
        t = min(future)
        for done in ending.pop(t):
            for succ in after[done]:
                waiting[succ] -= 1
                if waiting[succ] == 0:
                    queue.append((priority(graph.by_id[succ], t), succ))
    return Schedule.of(state.slots)


@settings(max_examples=60, deadline=None)
@given(graphs(flexible=False), st.sampled_from(list(Rule)), st.booleans())
def test_grouped_list_scheduling_starts_what_trying_every_operation_would(
    graph: DisjunctiveGraph, rule: Rule, flexible: bool
) -> None:
    graph = unallocate(graph) if flexible else graph
    rank = priority(graph, rule)
    expected = _naive_list_schedule(graph, rank)
    got = list_schedule(graph, rank).schedule
    assert (got is None) == (expected is None)
    if got is not None and expected is not None:
        assert got.by_op == expected.by_op


@pytest.mark.parametrize("rule", list(Rule))
def test_grouped_list_scheduling_agrees_on_a_line_of_many_parts(rule: Rule) -> None:
    scene, plan = line_with_operations(300, 4, seed=3)
    for graph in (build_graph(scene, plan), unallocate(build_graph(scene, plan))):
        rank = priority(graph, rule)
        got, expected = list_schedule(graph, rank).schedule, _naive_list_schedule(graph, rank)
        assert got is not None and expected is not None
        assert got.by_op == expected.by_op
