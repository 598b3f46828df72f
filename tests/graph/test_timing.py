"""Time in seconds and interference zones: durations from the scene, zones as one robot
at a time, on the bundled timed cell (optima proved by CP-SAT) and as properties against
a brute-force optimum on random cells with random zones."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from imr import examples
from imr.cli import app
from imr.errors import SceneError
from imr.graph import DisjunctiveGraph, build_graph, unallocate
from imr.graph.build import allocate, zone_edges
from imr.graph.checker import check_schedule
from imr.graph.schedule_graph import ScheduleGraph, orient
from imr.plan import load_plan
from imr.plan.models import TaskPlan
from imr.scene import load_scene, parse_scene
from imr.scene.models import Scene
from imr.solvers import SolverOptions, SolveStatus, solve
from imr.solvers.bounds import lower_bound
from tests.strategies import brute_force_optimum, graphs

EXACT = SolverOptions(time_limit=10.0, workers=1)
PROPERTY = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module")
def timed() -> tuple[Scene, TaskPlan]:
    scene = load_scene(examples.example_file("timed-cell", "scene.json"))
    return scene, load_plan(examples.example_file("timed-cell", "plan.json"), scene)


def untimed(scene: Scene) -> Scene:
    """The same cell in the paper's unit steps, and without zones."""
    data = scene.model_dump(mode="json")
    for r in data["robots"]:
        r.pop("speed"), r.pop("handling_time")
    for m in data["machines"]:
        m.pop("process_times"), m.pop("process_times_by_type")
    data["zones"] = []
    return parse_scene(data)


def test_an_untimed_scene_keeps_its_unit_steps() -> None:
    scene = load_scene(examples.example_file("polishing", "scene.json"))
    graph = build_graph(scene, load_plan(examples.example_file("polishing", "plan.json"), scene))
    assert graph.time_unit == "step" and not scene.timed
    assert all(n.duration == 1 and not n.durations for n in graph.nodes)
    assert graph.zone_edges == ()


def test_durations_come_from_positions_speeds_and_process_times(
    timed: tuple[Scene, TaskPlan],
) -> None:
    graph = build_graph(*timed)
    by_id = graph.by_id
    assert graph.time_unit == "s"
    # 2 s to pick + 2 m at 1 m/s + 2 s to place; the slow loader: 5 + 2 m at 0.1 m/s + 5
    assert dict(by_id["O1"].durations) == {"Fast loader": 6, "Slow loader": 30}
    assert by_id["O1"].duration == 6  # the shortest, for bounds
    assert dict(by_id["O4"].durations) == {"Fast loader": 7, "Slow loader": 39}  # 2.83 m
    assert by_id["O2"].duration == 20 and by_id["O3"].duration == 7  # 2 + 2.24 m + 2


def test_a_plan_may_give_its_own_duration_and_types_their_own_times(
    timed: tuple[Scene, TaskPlan],
) -> None:
    scene, plan = timed
    ops = [
        op.model_copy(update={"duration": 45}) if op.id == "O2" else op for op in plan.operations
    ]
    own = plan.model_copy(update={"operations": ops})
    assert build_graph(scene, own).by_id["O2"].duration == 45
    data = scene.model_dump(mode="json")
    data["machines"][2]["process_times_by_type"] = {"housing": {"polish": 33.2}}
    assert build_graph(parse_scene(data), plan).by_id["O5"].duration == 34  # rounded up


def test_times_and_zones_are_checked_against_the_scene(timed: tuple[Scene, TaskPlan]) -> None:
    data = timed[0].model_dump(mode="json")
    data["machines"][1]["position"] = None
    data["machines"][3]["process_times"] = {"polish": 10}
    data["zones"].append({"id": "Far", "machines": ["Nowhere"]})
    with pytest.raises(SceneError) as caught:
        parse_scene(data)
    text = "\n".join(caught.value.lines())
    assert "robots[0].speed: transport times need positions: machine 'Table A'" in text
    assert "machines[3].process_times.polish: 'Belt' does not host polish" in text
    assert "zones[1].machines[0]: unknown machine 'Nowhere'" in text


@pytest.mark.parametrize("flexible", [False, True])
def test_the_zone_changes_the_optimum_and_the_checker_sees_the_collision(
    timed: tuple[Scene, TaskPlan], flexible: bool
) -> None:
    scene, plan = timed
    zoned = build_graph(scene, plan)
    free = build_graph(scene.model_copy(update={"zones": []}), plan)
    if flexible:
        zoned, free = unallocate(zoned), unallocate(free)
    with_zone, without = solve(zoned, "cpsat", EXACT), solve(free, "cpsat", EXACT)
    assert with_zone.status is SolveStatus.OPTIMAL and with_zone.makespan == 67
    assert without.status is SolveStatus.OPTIMAL and without.makespan == 40
    assert without.schedule is not None
    collisions = [p for p in check_schedule(zoned, without.schedule) if p.startswith("zone ")]
    assert collisions and "are in it at once" in collisions[0]
    for rule in ("fifo", "mwkr", "dispatch"):  # the heuristics honour the zone too
        heuristic = solve(zoned, rule, EXACT)
        assert heuristic.makespan is not None and heuristic.makespan >= 67


@pytest.mark.parametrize(
    ("example", "with_zone", "without_zone"),
    [("timed-cell", 67, 40), ("polishing-timed", 180, 140)],
)
def test_each_timed_example_has_its_optima_proved(
    example: str, with_zone: int, without_zone: int
) -> None:
    """The paper's cell in seconds: robot 1 loading the table while robot 3 unloads it
    (and robot 2 polishes) is what the table's zone forbids."""
    scene = load_scene(examples.example_file(example, "scene.json"))
    plan = load_plan(examples.example_file(example, "plan.json"), scene)
    zoned = build_graph(scene, plan)
    free = build_graph(scene.model_copy(update={"zones": []}), plan)
    a, b = solve(zoned, "cpsat", EXACT), solve(free, "cpsat", EXACT)
    assert (a.status, a.makespan) == (SolveStatus.OPTIMAL, with_zone)
    assert (b.status, b.makespan) == (SolveStatus.OPTIMAL, without_zone)
    assert b.schedule is not None
    assert any(p.startswith("zone ") for p in check_schedule(zoned, b.schedule))


def test_the_unit_step_optimum_is_not_the_seconds_optimum(timed: tuple[Scene, TaskPlan]) -> None:
    """In steps, loading both parts at once (with the slow loader too) is optimal; in
    seconds the fast loader should load both. Every unit-optimal schedule uses the slow
    loader in parallel, so its decisions cost seconds."""
    scene, plan = timed
    no_zone = scene.model_copy(update={"zones": []})
    steps = unallocate(build_graph(untimed(no_zone), plan))
    seconds = unallocate(build_graph(no_zone, plan))
    unit = solve(steps, "cpsat", EXACT)
    best = solve(seconds, "cpsat", EXACT)
    assert unit.status is SolveStatus.OPTIMAL and unit.makespan == 3
    assert best.status is SolveStatus.OPTIMAL and best.makespan == 40
    assert unit.schedule is not None and best.schedule is not None
    assert "Slow loader" in unit.schedule.allocation.values()
    assert "Slow loader" not in best.schedule.allocation.values()
    # the unit schedule's decisions (order and robots), timed in seconds
    decided = orient(steps, unit.schedule)
    timed_graph = allocate(seconds, unit.schedule.allocation)
    again = ScheduleGraph(timed_graph, unit.schedule, decided.arcs).earliest_starts()
    span = max(again[n.id] + n.duration_on(unit.schedule.allocation[n.id]) for n in seconds.nodes)
    assert span > best.makespan


def with_zones(graph: DisjunctiveGraph, zones: dict[str, frozenset[str]]) -> DisjunctiveGraph:
    resources = replace(graph.resources, zones=zones)
    return replace(graph, resources=resources, zone_edges=zone_edges(graph.nodes, zones))


@st.composite
def zoned_graphs(draw: st.DrawFn, flexible: bool = False) -> DisjunctiveGraph:
    graph = draw(graphs(flexible=flexible))
    machines = sorted(
        {n.machine_1 for n in graph.nodes} | {n.machine_2 for n in graph.nodes if n.machine_2}
    )
    count = draw(st.integers(1, 2))
    zones = {
        f"Z{k}": frozenset(draw(st.lists(st.sampled_from(machines), min_size=1, max_size=2)))
        for k in range(count)
    }
    return with_zones(graph, zones)


@PROPERTY
@given(zoned_graphs(), st.booleans())
def test_solvers_and_bounds_agree_with_brute_force_under_zones(
    graph: DisjunctiveGraph, flexible: bool
) -> None:
    graph = unallocate(graph) if flexible else graph
    optimum = brute_force_optimum(graph)
    cpsat = solve(graph, "cpsat", EXACT)
    if optimum is None:
        assert cpsat.status is SolveStatus.INFEASIBLE
        return
    assert cpsat.makespan == optimum
    assert lower_bound(graph) <= optimum
    for rule in ("fifo", "mwkr", "spt"):
        result = solve(graph, rule, EXACT)  # every schedule passes the zone-aware checker
        assert result.makespan is None or result.makespan >= optimum


def test_the_timed_example_runs_in_seconds_and_its_report_draws_the_zone(
    tmp_path: Path,
) -> None:
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "--example", "timed-cell", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "schedule: cycle time 67 s" in result.output
    assert "O1@0-6" in result.output  # the per-robot table, in seconds
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cycle_time_s"] == 67 and summary["time_unit"] == "s"
    page = (out / "report.html").read_text()
    assert 'class="zone" data-zone="Table area"' in page and "cycle time 67 s" in page
