"""The line search and the blocking bound of issue 28: schedules that pass the checker
and never get worse, the time limit held on a large line, and a bound that is never
above a proven optimum."""

from __future__ import annotations

import itertools
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from imr.examples.generate import LineSpec, generate_line, line_with_operations
from imr.graph import DisjunctiveGraph, build_graph, unallocate
from imr.graph.checker import check_schedule
from imr.solvers import SolverOptions, SolveStatus, solve
from imr.solvers.bounds import lower_bound
from imr.solvers.cpsat import CpSatSolver
from imr.solvers.dispatch import best_heuristic
from imr.solvers.line_bound import blocking_bound, bottleneck
from imr.solvers.linesearch import iterated_greedy, line_search, starts_of
from imr.solvers.permutation import Decoder
from tests.graph.test_timing import zoned_graphs
from tests.strategies import graphs

PROPERTY = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _line(target: int, stations: int, seed: int = 0) -> DisjunctiveGraph:
    return build_graph(*line_with_operations(target, stations, seed=seed))


def test_line_search_is_checked_and_no_longer_than_its_start() -> None:
    for graph in (_line(200, 8), unallocate(_line(200, 8, seed=1))):
        warm = best_heuristic(graph, SolverOptions())
        assert warm.schedule is not None
        found = line_search(graph, warm.schedule, time.perf_counter() + 1.0, seed=0)
        assert found is not None
        assert check_schedule(graph, found) == []
        assert found.makespan <= warm.schedule.makespan


def test_bottleneck_is_the_machine_that_sets_the_bound() -> None:
    graph = _line(1000, 24)
    found = bottleneck(graph)
    assert found is not None
    assert graph.resources.capacity[found.machine] == 1
    assert found.bound == lower_bound(graph)


def test_large_line_stays_within_its_time_limit() -> None:
    graph = _line(600, 16)
    assert len(graph.nodes) >= 500  # the large-model path
    limit = 3.0
    began = time.perf_counter()
    result = solve(graph, "cpsat", SolverOptions(time_limit=limit, workers=2))
    elapsed = time.perf_counter() - began
    assert result.schedule is not None  # solve has run the checker on it
    assert result.wall_time < limit + 2.0
    assert elapsed < limit + 2.0
    assert result.lower_bound is not None
    assert result.lower_bound <= result.schedule.makespan


def test_small_models_take_the_path_they_always_did() -> None:
    graph = _line(100, 6)
    assert len(graph.nodes) < 500
    options = SolverOptions(time_limit=2.0, workers=1)
    now, before = CpSatSolver().solve(graph, options), CpSatSolver(plain=True).solve(graph, options)
    assert (now.makespan, now.lower_bound) == (before.makespan, before.lower_bound)


def _optimum(graph: DisjunctiveGraph) -> int | None:
    result = solve(graph, "cpsat", SolverOptions(time_limit=5.0, workers=1))
    return result.makespan if result.status is SolveStatus.OPTIMAL else None


@PROPERTY
@given(
    st.integers(1, 4),
    st.integers(2, 5),
    st.integers(1, 2),
    st.integers(0, 10_000),
    st.booleans(),
)
def test_blocking_bound_never_exceeds_the_optimum_on_small_lines(
    workpieces: int, stations: int, capacity: int, seed: int, flexible: bool
) -> None:
    # Capacity 1 everywhere makes consecutive stays share their next one-place machine.
    spec = LineSpec(workpieces=workpieces, stations=stations, max_capacity=capacity, seed=seed)
    scene, plan = generate_line(spec)
    graph = build_graph(scene, plan)
    if flexible:
        graph = unallocate(graph)
    optimum = _optimum(graph)
    if optimum is not None:
        assert blocking_bound(graph) <= optimum


@PROPERTY
@given(graphs(), st.booleans())
def test_blocking_bound_never_exceeds_the_optimum_on_random_cells(
    graph: DisjunctiveGraph, flexible: bool
) -> None:
    if flexible:
        graph = unallocate(graph)
    optimum = _optimum(graph)
    if optimum is not None:
        assert blocking_bound(graph) <= optimum


def test_blocking_bound_is_stronger_where_pairs_are_forced_and_still_valid() -> None:
    # Two workpieces through one-place Station 1 both go on to one-place Station 3.
    spec = LineSpec(workpieces=3, stations=4, max_capacity=1, seed=42)
    graph = build_graph(*generate_line(spec))
    assert blocking_bound(graph) == lower_bound(graph) + 1 == _optimum(graph)
    # Lowered heads below 0 (seed 19) must not lift the bound above the optimum (11).
    graph = build_graph(*generate_line(LineSpec(workpieces=3, stations=4, max_capacity=1, seed=19)))
    assert blocking_bound(graph) <= 11 == _optimum(graph)


@PROPERTY
@given(st.one_of(graphs(), zoned_graphs()), st.booleans())
def test_permutation_schedules_pass_the_checker_in_every_order(
    graph: DisjunctiveGraph, flexible: bool
) -> None:
    if flexible:
        graph = unallocate(graph)
    decoder = Decoder.of(graph)
    assert decoder is not None  # the cells have no arcs between workpieces
    workpieces = sorted({n.workpiece for n in graph.nodes})
    for order in itertools.permutations(workpieces):
        state = decoder.run(list(order), record=True)
        if state is None:
            continue  # a workpiece still on a full machine blocks an earlier one for good
        schedule = decoder.schedule(state)
        assert check_schedule(graph, schedule) == []
        assert schedule.makespan == state.makespan
        # Going on from a copy of a prefix's state is decoding the whole order again.
        prefix = decoder.empty(record=True)
        assert decoder.add(prefix, order[0])
        rest = prefix.copy()
        assert all(decoder.add(rest, w) for w in order[1:])
        assert decoder.schedule(rest) == schedule
        assert prefix.slots is not None
        assert len(prefix.slots) == len(decoder.chains[order[0]])


def test_iterated_greedy_is_checked_and_no_longer_than_its_starts() -> None:
    for graph in (_line(600, 16), unallocate(_line(600, 16, seed=1))):
        decoder = Decoder.of(graph)
        assert decoder is not None
        starts = starts_of(graph, best_heuristic(graph, SolverOptions()).schedule)
        first = min(s.makespan for s in map(decoder.run, starts) if s is not None)
        order = iterated_greedy(decoder, starts, time.perf_counter() + 1.0, seed=0)
        assert order is not None and sorted(order) == sorted(starts[0])
        state = decoder.run(order, record=True)
        assert state is not None and state.makespan <= first
        assert check_schedule(graph, decoder.schedule(state)) == []


def test_line_search_uses_a_second_process_and_stays_in_time() -> None:
    graph = _line(600, 16)
    warm = best_heuristic(graph, SolverOptions())
    assert warm.schedule is not None
    began = time.perf_counter()
    found = line_search(graph, warm.schedule, began + 2.0, seed=0, workers=2)
    assert time.perf_counter() - began < 3.0
    assert found is not None and check_schedule(graph, found) == []
    assert found.makespan <= warm.schedule.makespan
