"""Hypothesis strategies for small random cells and plans, and a brute-force optimum.

Instances are small enough (at most 6 operations, durations 1-2) to enumerate every
schedule, and free enough (random routes between machines of small capacity) that some
of them have no schedule at all.
"""

from __future__ import annotations

from collections.abc import Iterator
from itertools import product
from typing import Any

from hypothesis import strategies as st

from imr.graph import DisjunctiveGraph, build_graph, unallocate
from imr.graph.build import allocate
from imr.graph.checker import check_schedule
from imr.graph.schedules import Schedule, Slot
from imr.plan import TaskPlan, capable_robots, check_plan
from imr.scene import Scene, check_scene

MACHINES = ["Pallet", "Table A", "Table B", "Belt"]
PROCESS = {"Table A": "polish", "Table B": "weld"}
TOOL = {"polish": "polishing_tool", "weld": "welding_gun", "transport": "magnetic_gripper"}


@st.composite
def cells(draw: st.DrawFn, max_ops: int = 6) -> tuple[Scene, TaskPlan]:
    """A valid scene and plan with random routes, capacities, robots and allocation."""
    cap_a = draw(st.integers(1, 2))
    cap_b = draw(st.integers(1, 2))
    cap_belt = draw(st.sampled_from([None, 1, 2, 3]))
    n_wp = draw(st.integers(1, 3))
    workpieces = [f"W{i + 1}" for i in range(n_wp)]
    placed: dict[str, list[str]] = {m: [] for m in MACHINES}
    for w in workpieces:
        where = draw(st.sampled_from(["Pallet", "Pallet", "Table A", "Table B"]))
        limit = {"Table A": cap_a, "Table B": cap_b}.get(where)
        placed[where if limit is None or len(placed[where]) < limit else "Pallet"].append(w)
    location = {w: m for m, ws in placed.items() for w in ws}
    operations: list[dict[str, Any]] = []
    precedence = []
    for w in workpieces:
        chain = []
        for _ in range(draw(st.integers(1, 3))):
            if len(operations) >= max_ops:
                break
            here = location[w]
            op: dict[str, Any] = {"id": f"O{len(operations) + 1}", "workpiece": w}
            op["duration"] = draw(st.integers(1, 2))
            if here in PROCESS and draw(st.booleans()):
                op |= {"type": PROCESS[here], "machine_1": here}
            else:
                there = draw(st.sampled_from([m for m in MACHINES if m != here]))
                op |= {"type": "transport", "machine_1": here, "machine_2": there}
                location[w] = there
            operations.append(op)
            chain.append(op["id"])
        if chain:
            precedence.append({"workpiece": w, "operations": chain})
    if not operations:
        operations.append(
            {
                "id": "O1",
                "type": "transport",
                "workpiece": workpieces[0],
                "machine_1": location[workpieces[0]],
                "machine_2": "Belt" if location[workpieces[0]] != "Belt" else "Pallet",
            }
        )
        precedence = [{"workpiece": workpieces[0], "operations": ["O1"]}]
    n_robots = draw(st.integers(1, 3))
    robots = [
        {
            "id": f"R{r + 1}",
            "devices": sorted(
                set(draw(st.lists(st.sampled_from(list(TOOL.values())), max_size=2)))
                | {"handheld_camera"}  # these cells are about scheduling, not sight
            ),
            "workspace": sorted(set(draw(st.lists(st.sampled_from(MACHINES), max_size=4)))),
        }
        for r in range(n_robots)
    ]
    for op in operations:  # make sure someone can do each operation
        needs = {op["machine_1"], op.get("machine_2") or op["machine_1"]}
        if not any(
            needs <= set(r["workspace"]) and TOOL[op["type"]] in r["devices"] for r in robots
        ):
            helper = robots[draw(st.integers(0, n_robots - 1))]
            helper["workspace"] = sorted(set(helper["workspace"]) | needs)
            helper["devices"] = sorted(set(helper["devices"]) | {TOOL[op["type"]]})
    scene = Scene.model_validate(
        {
            "robots": robots,
            "machines": [
                {"id": "Pallet", "kind": "pallet", "workpieces": placed["Pallet"]},
                {
                    "id": "Table A",
                    "kind": "polishing_table",
                    "operations": ["transport", "polish"],
                    "capacity": cap_a,
                    "exclusive": draw(st.booleans()),
                    "workpieces": placed["Table A"],
                },
                {
                    "id": "Table B",
                    "kind": "welding_table",
                    "operations": ["transport", "weld"],
                    "capacity": cap_b,
                    "exclusive": True,
                    "workpieces": placed["Table B"],
                },
                {
                    "id": "Belt",
                    "kind": "conveyor_belt",
                    "capacity": cap_belt,
                    "workpieces": placed["Belt"],
                },
            ],
            "workpieces": [{"id": w, "type": "plate"} for w in workpieces],
        }
    )
    plan = TaskPlan.model_validate({"operations": operations, "precedence": precedence})
    allocations = [
        {"operation": op.id, "robot": draw(st.sampled_from(capable_robots(scene, op)))}
        for op in plan.operations
    ]
    plan = TaskPlan.model_validate({**plan.model_dump(mode="json"), "allocations": allocations})
    assert not check_scene(scene), check_scene(scene)
    assert not check_plan(scene, plan), check_plan(scene, plan)
    return scene, plan


@st.composite
def graphs(draw: st.DrawFn, flexible: bool = False) -> DisjunctiveGraph:
    scene, plan = draw(cells())
    graph = build_graph(scene, plan)
    return unallocate(graph) if flexible else graph


def _allocations(graph: DisjunctiveGraph) -> Iterator[dict[str, str]]:
    free = [n for n in graph.nodes if n.robot is None and n.candidates]
    for choice in product(*(n.candidates for n in free)):
        yield {n.id: r for n, r in zip(free, choice, strict=True)}


def _fits(graph: DisjunctiveGraph, horizon: int) -> Schedule | None:
    """Some schedule with makespan <= horizon, by depth-first search over start times."""
    nodes = list(graph.nodes)
    preds = graph.predecessors
    exclusive = graph.resources.exclusive_machines
    start: dict[str, int] = {}

    def clashes(i: int, s: int) -> bool:
        n = nodes[i]
        for m in nodes[:i]:
            t = start[m.id]
            overlap = s < t + m.duration and t < s + n.duration
            if not overlap:
                continue
            if n.robot is not None and n.robot == m.robot:
                return True
            same_machine = n.machine_1 == m.machine_1 and n.machine_1 in exclusive
            if same_machine and not n.is_transport and not m.is_transport:
                return True
        return False

    def search(i: int) -> Schedule | None:
        if i == len(nodes):
            schedule = Schedule.of(
                [Slot(n.id, start[n.id], start[n.id] + n.duration, n.robot) for n in nodes]
            )
            return None if check_schedule(graph, schedule) else schedule
        n = nodes[i]
        earliest = max((start[p] + graph.by_id[p].duration for p in preds[n.id]), default=0)
        for s in range(earliest, horizon - n.duration + 1):
            if not clashes(i, s):
                start[n.id] = s
                found = search(i + 1)
                if found is not None:
                    return found
                del start[n.id]
        return None

    # Chains are listed in O order, so predecessors always come first in `nodes`.
    return search(0)


def brute_force_optimum(graph: DisjunctiveGraph) -> int | None:
    """The smallest makespan of any schedule that the checker accepts, or None."""
    best: int | None = None
    for allocation in _allocations(graph):
        allocated = allocate(graph, allocation) if allocation else graph
        limit = graph.total_duration() if best is None else best - 1
        for horizon in range(1, limit + 1):
            if _fits(allocated, horizon) is not None:
                best = horizon
                break
    return best


@st.composite
def goal_cells(draw: st.DrawFn) -> tuple[Scene, dict[str, Any]]:
    """A random valid cell (some parts welded onto a base) and random goals for it, as
    JSON: ids from the scene, machines that may or may not suit, reachable or not."""
    scene, _ = draw(cells())
    data = scene.model_dump(mode="json")
    ids = [w["id"] for w in data["workpieces"]]
    if len(ids) > 1 and draw(st.booleans()):
        data["workpieces"][1]["assemble_onto"] = ids[0]
    scene = Scene.model_validate(data)
    goals = []
    for wp in draw(st.lists(st.sampled_from(ids), min_size=1, max_size=len(ids), unique=True)):
        processes = [
            {"type": kind, "machine": draw(st.sampled_from([None, None, None, *MACHINES]))}
            for kind in draw(st.lists(st.sampled_from(["polish", "weld"]), unique=True))
        ]
        goal: dict[str, Any] = {"workpiece": wp, "processes": processes}
        goal["destination"] = draw(st.sampled_from([None, *MACHINES]))
        if not processes and goal["destination"] is None:
            goal["destination"] = draw(st.sampled_from(MACHINES))
        goal["stays"] = draw(st.booleans()) and goal["destination"] is None
        base = scene.workpieces_by_id[wp].assemble_onto
        if base and any(p["type"] == "weld" for p in processes) and draw(st.booleans()):
            goal["onto"] = base
        goals.append(goal)
    return scene, {"goals": goals}


@st.composite
def sighted_goal_cells(draw: st.DrawFn) -> tuple[Scene, dict[str, Any]]:
    """`goal_cells` with every way of seeing a part varied: handheld cameras on some
    robots, mounted cameras, taught pick points and taught paths on some machines."""
    scene, goals = draw(goal_cells())
    data = scene.model_dump(mode="json")
    for robot in data["robots"]:
        if not draw(st.booleans()):
            robot["devices"] = [d for d in robot["devices"] if d != "handheld_camera"]
    for machine in data["machines"]:
        machine["mounted_camera"] = draw(st.booleans())
        machine["taught_pick"] = draw(st.booleans())
        hosted = [op for op in machine["operations"] if op != "transport"]
        machine["taught_paths"] = [op for op in hosted if draw(st.booleans())]
    return Scene.model_validate(data), goals


PROCESSES = ["polish", "weld", "bevel", "assemble"]
GRIPPERS = ["magnetic_gripper", "vacuum_gripper"]
TOOLS = ["polishing_tool", "welding_gun", "beveling_tool", "screwdriver", "assembly_tool"]


@st.composite
def random_cells(draw: st.DrawFn) -> tuple[Scene, dict[str, Any]]:
    """A random valid cell and random goals for it: 1 to 7 robots with any grippers, tools
    and cameras; a pallet, a belt, a buffer and 1 to 3 stations hosting any processes,
    with capacities 1 to 3, mounted cameras, taught pick points and paths or none; robots
    that reach overlapping windows of the line (so moves need hand-overs); parts joined
    onto bases; goals with processes in any order, destinations, parts that stay."""
    stations = draw(st.integers(1, 3))
    line = ["Pallet", "Buffer", *[f"Station {i + 1}" for i in range(stations)], "Belt"]
    machines: list[dict[str, Any]] = []
    for mid in line:
        hosted = (
            []
            if mid in ("Pallet", "Buffer", "Belt")
            else draw(st.lists(st.sampled_from(PROCESSES), min_size=1, unique=True))
        )
        machines.append(
            {
                "id": mid,
                "kind": {"Pallet": "pallet", "Belt": "conveyor_belt"}.get(mid, "other"),
                "operations": ["transport", *hosted],
                "capacity": None if mid in ("Pallet", "Belt") else draw(st.integers(1, 3)),
                "mounted_camera": draw(st.booleans()),
                "taught_pick": draw(st.booleans()),
                "taught_paths": [p for p in hosted if draw(st.booleans())],
            }
        )
    n_wp = draw(st.integers(1, 4))
    wps = [f"W{i + 1}" for i in range(n_wp)]
    machines[0]["workpieces"] = wps
    workpieces: list[dict[str, Any]] = [{"id": w, "type": "part"} for w in wps]
    for i in range(1, n_wp):
        if draw(st.integers(0, 2)) == 0:
            workpieces[i]["assemble_onto"] = wps[draw(st.integers(0, i - 1))]
    robots: list[dict[str, Any]] = []

    def sight(devices: set[str]) -> list[str]:
        return sorted(devices | ({"handheld_camera"} if draw(st.booleans()) else set()))

    for i in range(len(line) - 1):  # carriers, mostly one per pair of neighbours
        if draw(st.integers(0, 5)) > 0:
            grip = {draw(st.sampled_from(GRIPPERS))}
            robots.append({"devices": sight(grip), "workspace": line[i : i + 2]})
    tool_for = {
        "polish": ["polishing_tool"],
        "weld": ["welding_gun"],
        "bevel": ["beveling_tool"],
        "assemble": ["screwdriver", "assembly_tool"],
    }
    for m in machines:  # one worker per station, mostly with the tools its processes need
        hosted = [op for op in m["operations"] if op != "transport"]
        tools = {draw(st.sampled_from(tool_for[op])) for op in hosted if draw(st.integers(0, 4))}
        if tools:
            robots.append({"devices": sight(tools), "workspace": [m["id"]]})
    if not robots or draw(st.booleans()):  # and someone anywhere, with anything
        start = draw(st.integers(0, len(line) - 1))
        devices = set(draw(st.lists(st.sampled_from([*GRIPPERS, *TOOLS]), max_size=3)))
        robots.append({"devices": sight(devices), "workspace": line[start : start + 3]})
    robots = [{"id": f"R{i + 1}", **r} for i, r in enumerate(robots[:7])]
    scene = Scene.model_validate({"robots": robots, "machines": machines, "workpieces": workpieces})
    assert not check_scene(scene), check_scene(scene)
    goals = []
    for wp in draw(st.lists(st.sampled_from(wps), min_size=1, max_size=n_wp, unique=True)):
        kinds = draw(st.lists(st.sampled_from(PROCESSES), max_size=2, unique=True))
        if scene.workpieces_by_id[wp].assemble_onto is None:
            kinds = [k for k in kinds if k != "assemble"]
        goal: dict[str, Any] = {"workpiece": wp, "processes": kinds}
        goal["destination"] = draw(st.sampled_from([None, None, *line]))
        goal["stays"] = goal["destination"] is None and not kinds and draw(st.booleans())
        if not kinds and goal["destination"] is None and not goal["stays"]:
            goal["destination"] = "Belt"
        goals.append(goal)
    return scene, {"goals": goals}


@st.composite
def timed_cells(draw: st.DrawFn) -> tuple[Scene, dict[str, Any]]:
    """A random cell of `random_cells` given times: machine positions on a line, process
    times per machine, robot speeds and handling times (some robots without a speed)."""
    scene, goals = draw(random_cells())
    data = scene.model_dump(mode="json", exclude_defaults=True)
    for i, machine in enumerate(data["machines"]):
        machine["position"] = [float(i) * draw(st.sampled_from([0.5, 1.0, 2.5])), 0.0]
        hosted = [op for op in machine.get("operations", []) if op != "transport"]
        machine["process_times"] = {op: draw(st.sampled_from([4, 12.5, 40])) for op in hosted}
    for robot in data["robots"]:
        if draw(st.booleans()):
            robot["speed"] = draw(st.sampled_from([0.25, 0.5, 1.0]))
        robot["handling_time"] = draw(st.sampled_from([1.0, 3.0]))
    return Scene.model_validate(data), goals
