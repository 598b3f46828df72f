"""Solvers, parametrised over every registered backend, against the paper's example,
the independent checker and a brute-force optimum on random small cells."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings

from imr.errors import UnknownNameError
from imr.examples import example_file
from imr.graph import DisjunctiveGraph, build_graph, unallocate
from imr.graph.schedule_graph import orient
from imr.graph.schedules import robot_timeline
from imr.plan import load_plan
from imr.scene import load_scene
from imr.solvers import SOLVERS, SolverOptions, SolveStatus, get_solver, solve
from tests.strategies import brute_force_optimum, graphs

FAST = SolverOptions(time_limit=5.0, workers=1)
PROPERTY = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module")
def polishing() -> DisjunctiveGraph:
    scene = load_scene(example_file("polishing", "scene.json"))
    return build_graph(scene, load_plan(example_file("polishing", "plan.json"), scene))


@pytest.mark.parametrize("solver", sorted(SOLVERS))
def test_paper_polishing_example_takes_six_steps(polishing: DisjunctiveGraph, solver: str) -> None:
    result = solve(polishing, solver, FAST)
    assert result.makespan == 6
    assert result.status in (SolveStatus.OPTIMAL, SolveStatus.FEASIBLE)


@pytest.mark.parametrize("solver", sorted(SOLVERS))
def test_polishing_example_flexible_is_still_six(polishing: DisjunctiveGraph, solver: str) -> None:
    # Only robot 1 reaches the pallet, only robot 2 polishes, only robot 3 reaches the belt.
    result = solve(unallocate(polishing), solver, FAST)
    assert result.makespan == 6
    assert result.schedule is not None
    assert result.schedule.allocation["O2"] == "Robot 2"


def test_cpsat_proves_six_is_optimal(polishing: DisjunctiveGraph) -> None:
    result = solve(polishing, "cpsat", FAST)
    assert result.status is SolveStatus.OPTIMAL
    assert result.lower_bound == 6


def test_fifo_reproduces_the_paper_execution_panel(polishing: DisjunctiveGraph) -> None:
    result = solve(polishing, "fifo", FAST)
    assert result.schedule is not None
    f = orient(polishing, result.schedule)
    rows = {
        robot: [c.label() for c in cells]
        for robot, cells in robot_timeline(result.schedule, f.waits_for()).items()
    }
    assert rows["Robot 1"] == ["O1", "O4", "Wait O3", "O7", "Finish", "Finish"]
    assert rows["Robot 2"] == ["Wait O1", "O2", "O5", "Wait O7", "O8", "Finish"]
    assert rows["Robot 3"] == ["Wait O2", "Wait O2", "O3", "O6", "Wait O8", "O9"]


def test_capacity_is_what_makes_it_six(polishing: DisjunctiveGraph) -> None:
    """With room for three workpieces on the table, the same plan fits in five steps."""
    from dataclasses import replace

    roomy = replace(polishing, resources=replace(polishing.resources, capacity={}))
    assert solve(roomy, "cpsat", FAST).makespan == 5


def test_unknown_solver_lists_the_valid_names() -> None:
    assert {"cpsat", "dispatch", "fifo"} <= set(SOLVERS)
    names = ", ".join(sorted(SOLVERS))  # a new solver joins the list by its registry line
    with pytest.raises(UnknownNameError, match=f"choose one of: {names}"):
        get_solver("gurobi")


def test_fifo_is_deterministic(polishing: DisjunctiveGraph) -> None:
    first = solve(polishing, "fifo").schedule
    assert all(solve(polishing, "fifo").schedule == first for _ in range(3))


@PROPERTY
@given(graphs())
def test_solvers_agree_with_brute_force(graph: DisjunctiveGraph) -> None:
    """solve() runs the checker on every schedule, so reaching the asserts means it passed."""
    fifo = solve(graph, "fifo", FAST)
    cpsat = solve(graph, "cpsat", FAST)
    optimum = brute_force_optimum(graph)
    if optimum is None:
        assert cpsat.status is SolveStatus.INFEASIBLE
        assert fifo.schedule is None
    else:
        assert cpsat.status is SolveStatus.OPTIMAL
        assert cpsat.makespan == optimum
        if fifo.makespan is not None:
            assert cpsat.makespan <= fifo.makespan
            assert fifo.lower_bound is not None and fifo.lower_bound <= optimum


@PROPERTY
@given(graphs(flexible=True))
def test_flexible_allocation_agrees_with_brute_force(graph: DisjunctiveGraph) -> None:
    fifo = solve(graph, "fifo", FAST)
    cpsat = solve(graph, "cpsat", FAST)
    optimum = brute_force_optimum(graph)
    if optimum is None:
        assert cpsat.status is SolveStatus.INFEASIBLE
    else:
        assert cpsat.makespan == optimum
        if fifo.makespan is not None:
            assert cpsat.makespan <= fifo.makespan


@PROPERTY
@given(graphs())
def test_fixed_allocation_is_never_better_than_flexible(graph: DisjunctiveGraph) -> None:
    fixed = solve(graph, "cpsat", FAST)
    flexible = solve(unallocate(graph), "cpsat", FAST)
    if fixed.makespan is not None:
        assert flexible.makespan is not None
        assert flexible.makespan <= fixed.makespan


def test_each_solver_has_a_name_matching_its_registry_key() -> None:
    for name in SOLVERS:
        assert get_solver(name).name == name


def test_cpsat_keeps_the_fifo_schedule_when_it_runs_out_of_time() -> None:
    from imr.examples.generate import line_with_operations

    scene, plan = line_with_operations(1000, stations=24)
    result = solve(build_graph(scene, plan), "cpsat", SolverOptions(time_limit=0.01, workers=1))
    assert result.status is SolveStatus.FEASIBLE
    assert result.schedule is not None
    assert "schedule is returned" in result.message


def test_ctrl_c_stays_with_imr_after_a_cp_sat_solve() -> None:
    """CP-SAT must not take SIGINT over (its default), so a later Ctrl-C reaches imr."""
    import signal

    from imr.examples import example_file
    from imr.graph import build_graph
    from imr.plan import load_plan
    from imr.scene import load_scene
    from imr.solvers import SolverOptions, solve

    scene = load_scene(example_file("polishing", "scene.json"))
    plan = load_plan(example_file("polishing", "plan.json"), scene)
    solve(build_graph(scene, plan), "cpsat", SolverOptions(time_limit=1))
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
