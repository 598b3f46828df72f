"""Random production lines with valid plans, for scale benchmarks and property tests.

A line is a pallet, a row of processing stations (polishing, welding, beveling in turn)
and a conveyor belt. Each workpiece leaves the pallet, visits some stations in line order
(skipping at most one at a time), is processed at each, and ends on the conveyor. One
processing robot per station (more with `robots_per_station`) and one carrier robot per
window of three consecutive machines do the work, so every transport and process has a
capable robot. Everything is drawn from `random.Random(seed)`: same seed, same line.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from imr.plan.capability import capable_robots
from imr.plan.models import Allocation, Operation, Precedence, TaskPlan
from imr.scene.models import Machine, Robot, Scene, Workpiece
from imr.scene.vocabulary import Device, MachineKind, OperationType

_STATIONS = (
    (MachineKind.POLISHING_TABLE, OperationType.POLISH, Device.POLISHING_TOOL),
    (MachineKind.WELDING_TABLE, OperationType.WELD, Device.WELDING_GUN),
    (MachineKind.BEVELING_STATION, OperationType.BEVEL, Device.BEVELING_TOOL),
)


@dataclass(frozen=True)
class LineSpec:
    workpieces: int = 5
    stations: int = 3
    robots_per_station: int = 1
    max_duration: int = 3
    max_capacity: int = 2
    seed: int = 0
    timed: bool = False  # positions, speeds and process times: durations in seconds


def _machines(spec: LineSpec, rng: random.Random) -> list[Machine]:
    pallet = Machine(
        id="Pallet",
        kind=MachineKind.PALLET,
        workpieces=[f"W{i + 1}" for i in range(spec.workpieces)],
    )
    stations = [
        Machine(
            id=f"Station {k + 1}",
            kind=_STATIONS[k % 3][0],
            operations=[OperationType.TRANSPORT, _STATIONS[k % 3][1]],
            capacity=rng.randint(1, spec.max_capacity),
        )
        for k in range(spec.stations)
    ]
    conveyor = Machine(id="Conveyor", kind=MachineKind.CONVEYOR_BELT)
    line = [pallet, *stations, conveyor]
    if not spec.timed:
        return line
    timing = random.Random(spec.seed + 1_000_003)  # apart, so untimed lines stay as they were
    return [
        m.model_copy(
            update={
                "position": (1.5 * i, 0.0),
                "process_times": {op: float(timing.randint(20, 90)) for op in m.operations[1:]},
            }
        )
        for i, m in enumerate(line)
    ]


def _robots(spec: LineSpec, line: list[Machine]) -> list[Robot]:
    robots = _untimed_robots(spec, line)
    if not spec.timed:
        return robots
    timing = random.Random(spec.seed + 2_000_003)
    return [
        r.model_copy(update={"speed": round(timing.uniform(0.5, 1.5), 2), "handling_time": 2.0})
        if r.id.startswith("Carrier")
        else r
        for r in robots
    ]


def _untimed_robots(spec: LineSpec, line: list[Machine]) -> list[Robot]:
    robots = []
    for k in range(spec.stations):
        for r in range(spec.robots_per_station):
            suffix = "" if spec.robots_per_station == 1 else chr(ord("a") + r)
            robots.append(
                Robot(
                    id=f"Worker {k + 1}{suffix}",
                    devices=[_STATIONS[k % 3][2], Device.HANDHELD_CAMERA],
                    workspace=[line[k + 1].id],
                )
            )
    for i in range(len(line) - 1):
        window = [m.id for m in line[i : i + 3]]
        robots.append(
            Robot(
                id=f"Carrier {i + 1}",
                devices=[Device.MAGNETIC_GRIPPER, Device.HANDHELD_CAMERA],
                workspace=window,
            )
        )
    return robots


def _route(spec: LineSpec, rng: random.Random) -> list[int]:
    """Station positions (1..stations) a workpiece visits, in line order."""
    route: list[int] = []
    here = 0
    while True:
        here += rng.choice((1, 2))
        if here > spec.stations:
            return route
        route.append(here)


def generate_line(spec: LineSpec) -> tuple[Scene, TaskPlan]:
    """A valid scene and plan (allocation drawn among capable robots)."""
    rng = random.Random(spec.seed)
    line = _machines(spec, rng)
    scene = Scene(
        name=f"line-w{spec.workpieces}-s{spec.stations}-seed{spec.seed}",
        robots=_robots(spec, line),
        machines=line,
        workpieces=[Workpiece(id=f"W{i + 1}", type="plate") for i in range(spec.workpieces)],
    )
    operations: list[Operation] = []
    precedence: list[Precedence] = []
    for w in range(spec.workpieces):
        wid, here, chain = f"W{w + 1}", 0, []
        for stop in [*_route(spec, rng), len(line) - 1]:
            ops = [
                Operation(
                    id=f"O{len(operations) + 1}",
                    type=OperationType.TRANSPORT,
                    workpiece=wid,
                    machine_1=line[here].id,
                    machine_2=line[stop].id,
                )
            ]
            if stop < len(line) - 1:
                ops.append(
                    Operation(
                        id=f"O{len(operations) + 2}",
                        type=_STATIONS[(stop - 1) % 3][1],
                        workpiece=wid,
                        machine_1=line[stop].id,
                        **_duration(spec, rng.randint(1, spec.max_duration)),
                    )
                )
            operations += ops
            chain += [op.id for op in ops]
            here = stop
        precedence.append(Precedence(workpiece=wid, operations=chain))
    allocations = [
        Allocation(operation=op.id, robot=rng.choice(capable_robots(scene, op)))
        for op in operations
    ]
    return scene, TaskPlan(operations=operations, allocations=allocations, precedence=precedence)


def _duration(spec: LineSpec, steps: int) -> dict[str, int]:
    """A process's duration in steps; a timed line leaves it to the station's times."""
    return {} if spec.timed else {"duration": steps}


def line_with_operations(
    target: int, stations: int, robots_per_station: int = 1, seed: int = 0, timed: bool = False
) -> tuple[Scene, TaskPlan]:
    """A line with about `target` operations, adding workpieces until it has them."""
    # Each workpiece has about 2 * (2/3 * stations) + 1 operations on average.
    per_workpiece = max(1.0, 2 * stations * 2 / 3 + 1)
    workpieces = max(1, round(target / per_workpiece))
    return generate_line(
        LineSpec(
            workpieces=workpieces,
            stations=stations,
            robots_per_station=robots_per_station,
            seed=seed,
            timed=timed,
        )
    )


def polishing_cell(parts: int) -> Scene:
    """The bundled polishing example's cell with `parts` steel plates on its pallet: the
    paper's cell at any size, for tests and benchmarks of large cells."""
    from imr.examples import example_file
    from imr.scene import load_scene

    scene = load_scene(example_file("polishing", "scene.json"))
    ids = [f"W{i + 1}" for i in range(parts)]
    data = scene.model_dump(exclude_defaults=True)
    for m in data["machines"]:
        if m.get("workpieces"):
            m["workpieces"] = ids
    data["workpieces"] = [{"id": i, "type": "steel plate"} for i in ids]
    return Scene.model_validate(data)
