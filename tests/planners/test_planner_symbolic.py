"""The symbolic planner: many phrasings of each operation type over small scenes
(tests/data/planner/) and the bundled ones, each with the exact operations (type,
workpiece, machine 1, machine 2) in plan order and the per-workpiece sequences; refusals
with their messages; routing through an intermediate machine; spreading over equivalent
tables; skipping processes already done; the bundled example instructions against their
hand-written plans; and, for every plan, a CP-SAT schedule and the instruction's goals in
the plan's effects.

Expected routes are written by hand as `route(workpiece, start, step, ...)`, where a step
is an operation type (done where the workpiece is) or '> Machine' (a transport there).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from imr.errors import InstructionError
from imr.graph import build_graph
from imr.plan import check_plan
from imr.plan.effects import plan_effects
from imr.plan.models import TaskPlan
from imr.planners.base import PlanResult
from imr.planners.symbolic import SymbolicPlanner
from imr.scene import Scene, load_scene
from imr.solvers import SolverOptions, solve
from tests.conftest import DATA, ROOT

SCENES = {
    "cell": DATA / "planner" / "cell.json",
    "relay": DATA / "planner" / "relay.json",
    "joining": DATA / "planner" / "joining.json",
    "door": DATA / "planner" / "door.json",
    "finishing": DATA / "planner" / "finishing.json",
    "paper": ROOT / "src/imr/examples/polishing/scene.json",
    "capacity_one": DATA / "programs/polish_capacity_one/scene.json",
    "polish_bevel": DATA / "programs/single_robot_polish_bevel/scene.json",
    "weld_mate": DATA / "programs/weld_with_mate/scene.json",
    "two_tools": DATA / "programs/assembly_two_tools/scene.json",
    "gearbox": ROOT / "src/imr/program_examples/gearbox_cover_screwing/scene.json",
    "valves": ROOT / "src/imr/program_examples/valve_body_polishing/scene.json",
    "castings": ROOT / "src/imr/program_examples/casting_polishing_line/scene.json",
}
EXAMPLES = sorted(p.parent for p in (ROOT / "src/imr/program_examples").glob("*/scene.json"))
EXAMPLES.append(ROOT / "src/imr/examples/polishing")

Op = tuple[str, str, str, str | None]  # type, workpiece, machine_1, machine_2


@cache
def scene(name: str) -> Scene:
    return load_scene(SCENES[name])


def route(wp: str, start: str, *steps: str) -> list[Op]:
    out: list[Op] = []
    here = start
    for step in steps:
        if step.startswith(">"):
            there = step[1:].strip()
            out.append(("transport", wp, here, there))
            here = there
        else:
            out.append((step, wp, here, None))
    return out


def ops_of(plan: TaskPlan) -> list[Op]:
    return [(o.type.value, o.workpiece, o.machine_1, o.machine_2) for o in plan.operations]


def sequences(ops: list[Op]) -> list[tuple[str, list[str]]]:
    """Q as the plan must write it: each workpiece's operations O1, O2, ... in order."""
    out: dict[str, list[str]] = {}
    for i, (_, wp, _, _) in enumerate(ops):
        out.setdefault(wp, []).append(f"O{i + 1}")
    return list(out.items())


def plan(scene_name: str, instruction: str) -> PlanResult:
    return SymbolicPlanner().plan(scene(scene_name), instruction)


@dataclass(frozen=True)
class Case:
    scene: str
    instruction: str
    ops: list[Op]

    def __str__(self) -> str:
        return f"{self.scene}: {self.instruction}"


def case(scene_name: str, instruction: str, *routes: list[Op]) -> Case:
    return Case(scene_name, instruction, [op for r in routes for op in r])


# -- the cell: two polishing tables, a beveling station, a welding table ---------------------

P1, P2 = "Pallet 1", "Pallet 2"
TA, TB = "> Polishing table A", "> Polishing table B"
BEV, WT, BELT, BIN = "> Beveling station", "> Welding table", "> Conveyor belt", "> Scrap bin"
W1_POLISH_BELT = route("W1", P1, TA, "polish", BELT)

POLISH = [
    case("cell", "Polish W1 and place it on the conveyor belt.", W1_POLISH_BELT),
    case("cell", "Grind W1, then put it on the belt.", W1_POLISH_BELT),
    case("cell", "Buff W1 and afterwards transport it to the conveyor.", W1_POLISH_BELT),
    case("cell", "W1 must be polished and placed on the conveyor belt.", W1_POLISH_BELT),
    case(
        "cell",
        "Please carefully polish W1 and then finally deliver it to the belt.",
        W1_POLISH_BELT,
    ),
    case(
        "cell",
        "Load W1 onto polishing table A, polish it and unload it onto the belt.",
        W1_POLISH_BELT,
    ),
    case(
        "cell",
        "Sand W1 on polishing table B and move it to the conveyor belt.",
        route("W1", P1, TB, "polish", BELT),
    ),
    case("cell", "Smooth W2 at Polishing table B.", route("W2", P1, TB, "polish")),
    case(
        "cell",
        "Grind the aluminium bracket on pallet 1 and drop it into the scrap bin.",
        route("W3", P1, TA, "polish", BIN),
    ),
    case(
        "cell",
        "Polish the steel plates on pallet 1 and stack them on pallet 2.",
        route("W1", P1, TA, "polish", "> Pallet 2"),
        route("W2", P1, TB, "polish", "> Pallet 2"),
    ),
    case(
        "cell",
        "Polish workpiece 1 and workpiece 4.",
        route("W1", P1, TA, "polish"),
        route("W4", P2, TB, "polish"),
    ),
    case(
        "cell",
        "Polish the second and third workpieces and transport them to the conveyor belt.",
        route("W2", P1, TA, "polish", BELT),
        route("W3", P1, TB, "polish", BELT),
    ),
    case("cell", "Polish the first workpiece.", route("W1", P1, TA, "polish")),
    case(
        "cell",
        "polish   w1 ,   W2 and w4 then place them onto the conveyor belt",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
        route("W4", P2, TA, "polish", BELT),
    ),
    case(
        "cell",
        "Polish W1 and W2 and leave them on the tables.",
        route("W1", P1, TA, "polish"),
        route("W2", P1, TB, "polish"),
    ),
    case("cell", "Polish W1 on the pallet.", route("W1", P1, TA, "polish")),
    case(
        "cell",
        "Polish workpieces 1 and 2 and place them on the conveyor belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
    ),
    case(
        "cell",
        "Polish all workpieces except W5 and put them on the conveyor belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
        route("W3", P1, TA, "polish", BELT),
        route("W4", P2, TB, "polish", BELT),
    ),
    case(
        "cell",
        "Polish W1 and the other steel plates and place them on the belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
        route("W4", P2, TA, "polish", BELT),
    ),
]

MOVE = [
    case("cell", "Move W1 to Pallet 2.", route("W1", P1, "> Pallet 2")),
    case("cell", "Put W4 on pallet 1.", route("W4", P2, "> Pallet 1")),
    case("cell", "Transfer W2 onto the welding table.", route("W2", P1, WT)),
    case("cell", "Carry W1 to the beveling station.", route("W1", P1, BEV)),
    case("cell", "Bring W3 to polishing table B.", route("W3", P1, TB)),
    case("cell", "Take W4 from pallet 2 to pallet 1.", route("W4", P2, "> Pallet 1")),
    case(
        "cell", "Pick up W2 from pallet 1 and place it on pallet 2.", route("W2", P1, "> Pallet 2")
    ),
    case("cell", "Unload W1 from pallet 1 onto pallet 2.", route("W1", P1, "> Pallet 2")),
    case("cell", "Lay W4 on the welding table.", route("W4", P2, WT)),
    case("cell", "Transfer W1 via the welding table to the belt.", route("W1", P1, WT, BELT)),
    case(
        "cell",
        "Move W1 to the belt and W2 to the bin.",
        route("W1", P1, WT, BELT),
        route("W2", P1, WT, BIN),
    ),
    case(
        "cell",
        "Put W1 and W2 in the bin and W4 on the belt.",
        route("W1", P1, WT, BIN),
        route("W2", P1, WT, BIN),
        route("W4", P2, WT, BELT),
    ),
    case(
        "relay",
        "Move casting 2 to the outfeed.",
        route("Casting 2", "Infeed", "> Buffer", "> Outfeed"),
    ),
    case(
        "relay",
        "Move Casting 1 to the buffer, then to the outfeed.",
        route("Casting 1", "Infeed", "> Buffer", "> Outfeed"),
    ),
]

BEVEL = [
    case("cell", "Bevel W1.", route("W1", P1, BEV, "bevel")),
    case(
        "cell",
        "Chamfer W3 at the beveling station and carry it to the scrap bin.",
        route("W3", P1, BEV, "bevel", BIN),
    ),
    case(
        "cell", "Bevel the edges of W2 and put it on the belt.", route("W2", P1, BEV, "bevel", BELT)
    ),
    case("cell", "Bring W2 to the beveling station for beveling.", route("W2", P1, BEV, "bevel")),
    case(
        "cell",
        "Bevel the first two steel plates and put them on the belt.",
        route("W1", P1, BEV, "bevel", BELT),
        route("W2", P1, BEV, "bevel", BELT),
    ),
    case("cell", "Bevel the last workpiece.", route("W5", P2, BEV, "bevel")),
    case(
        "polish_bevel",
        "Polish and bevel the first steel plate, then place it on the belt.",
        route(
            "W1", "Pallet", "> Polishing table", "polish", "> Beveling station", "bevel", "> Belt"
        ),
    ),
]

RIBS = route("B1", "Parts rack", WT)
R1_WELD = route("R1", "Parts rack", WT, "weld")
R2_WELD = route("R2", "Parts rack", WT, "weld")

WELD = [
    case(
        "cell",
        "Weld W1 on the welding table, and afterwards place it on the conveyor belt.",
        route("W1", P1, WT, "weld", BELT),
    ),
    case(
        "cell",
        "Take W1 from pallet 1 to the welding table and weld it.",
        route("W1", P1, WT, "weld"),
    ),
    case("joining", "Weld each rib onto the base plate.", RIBS, R1_WELD, R2_WELD),
    case(
        "joining",
        "Weld the stiffener ribs to the base plate on the welding table.",
        RIBS,
        R1_WELD,
        R2_WELD,
    ),
    case("joining", "Weld the ribs.", RIBS, R1_WELD, R2_WELD),
    case("joining", "Tack-weld R1 onto B1.", RIBS, R1_WELD),
    case("joining", "Tack weld R2 to the base plate.", RIBS, R2_WELD),
    case("joining", "Join R1 to B1 by welding.", RIBS, R1_WELD),
    case("joining", "Weld R1 and R2 together with B1.", RIBS, R1_WELD, R2_WELD),
    case("joining", "Weld B1 onto R1.", RIBS, R1_WELD),
    case("joining", "Weld the frame.", route("F1", "Parts rack", WT, "weld")),
    case(
        "joining",
        "Weld all workpieces on the parts rack.",
        RIBS,
        R1_WELD,
        R2_WELD,
        route("F1", "Parts rack", WT, "weld"),
    ),
    case(
        "joining",
        "Spot-weld both stiffener ribs onto B1 and put them in the finished bin.",
        RIBS,
        R1_WELD + route("R1", "Welding table", "> Finished bin"),
        R2_WELD + route("R2", "Welding table", "> Finished bin"),
    ),
    case(
        "weld_mate",
        "Weld W1 and W3.",
        route("W2", "Pallet", "> Welding table"),
        route("W1", "Pallet", "> Welding table", "weld"),
        route("W3", "Welding jig", "weld"),
    ),
]

F1, F2 = "> Fixture 1", "> Fixture 2"
PAIR1 = route("H1", "Housing pallet", F1) + route("C1", "Cover belt", F1, "assemble")
PAIR2 = route("H2", "Housing pallet", F2) + route("C2", "Cover belt", F2, "assemble")
PAIR2_IN_1 = route("H2", "Housing pallet", F1) + route("C2", "Cover belt", F1, "assemble")

ASSEMBLE = [
    case("joining", "Screw each cover onto its housing.", PAIR1, PAIR2),
    case("joining", "Screw the covers onto their housings.", PAIR1, PAIR2),
    case("joining", "Mount C1 on H1.", PAIR1),
    case("joining", "Fit cover C2 onto housing H2.", PAIR2_IN_1),
    case(
        "joining",
        "Attach C1 to H1 in fixture 2.",
        route("H1", "Housing pallet", F2),
        route("C1", "Cover belt", F2, "assemble"),
    ),
    case("joining", "Fasten the gearbox covers.", PAIR1, PAIR2),
    case("joining", "Install C1.", PAIR1),
    case("joining", "Insert C2 into H2.", PAIR2_IN_1),
    case("joining", "Assemble H1.", PAIR1),
    case("joining", "Bring H1 and C1 to fixture 1, then screw C1 onto H1.", PAIR1),
    case(
        "joining",
        "Put each gearbox housing and its cover into an assembly fixture and screw "
        "the cover onto the housing.",
        PAIR1,
        PAIR2,
    ),
    case(
        "joining",
        "Bring each housing and its cover to a fixture, and screw them together.",
        PAIR1,
        PAIR2,
    ),
    case(
        "two_tools",
        "Assemble P1 and P2 onto the base.",
        route("Base", "Rack", "> Fixture"),
        route("P1", "Pallet", "> Fixture", "assemble"),
        route("P2", "Pallet", "> Fixture", "assemble"),
    ),
    case(
        "two_tools",
        "Screw the cover onto the housing and insert the bracket.",
        route("Base", "Rack", "> Fixture"),
        route("P1", "Pallet", "> Fixture", "assemble"),
        route("P2", "Pallet", "> Fixture", "assemble"),
    ),
]

ORDER = [
    case("cell", "Place W1 on the belt after polishing it.", W1_POLISH_BELT),
    case("cell", "Before welding W2, polish it.", route("W2", P1, TA, "polish", WT, "weld")),
    case("cell", "Polish W1 before welding it.", route("W1", P1, TA, "polish", WT, "weld")),
    case("cell", "Put W1 on the belt, but first polish it.", W1_POLISH_BELT),
    case(
        "cell",
        "Move W1 to the conveyor belt. Before that, bevel it.",
        route("W1", P1, BEV, "bevel", BELT),
    ),
    case("cell", "Polish W1. First, bevel it.", route("W1", P1, BEV, "bevel", TA, "polish")),
    case(
        "cell",
        "Polish W1; bevel it; put it on the belt.",
        route("W1", P1, TA, "polish", BEV, "bevel", BELT),
    ),
    case(
        "cell",
        "Bevel W1 after polishing it, then put it on the belt.",
        route("W1", P1, TA, "polish", BEV, "bevel", BELT),
    ),
    case("cell", "First, polish W1. Then, move it to the belt.", W1_POLISH_BELT),
    case(
        "cell",
        "Polish W1, then bevel it, then weld it and finally put it into the scrap bin.",
        route("W1", P1, TA, "polish", BEV, "bevel", WT, "weld", BIN),
    ),
    case(
        "cell",
        "Grind and chamfer W1 and place it on the belt.",
        route("W1", P1, TA, "polish", BEV, "bevel", BELT),
    ),
    case(
        "cell",
        "Bevel W1 and W2, then weld them.",
        route("W1", P1, BEV, "bevel", WT, "weld"),
        route("W2", P1, BEV, "bevel", WT, "weld"),
    ),
]

PAPER = [
    op
    for w in ("W1", "W2", "W3")
    for op in route(w, "Pallet", "> Polishing table 1", "polish", "> Conveyor belt")
]
PAPER_PHRASINGS = [
    "Polish all workpieces and place them on the conveyor belt.",
    "Polish every workpiece, then put each one on the conveyor.",
    "Polish the three steel plates and move them to the belt.",
    "Grind W1, W2 and W3 and transport them to the conveyor belt.",
    "Each workpiece should be polished and then placed on the conveyor belt.",
    "All workpieces must be polished and delivered to the conveyor belt.",
    "Polish workpieces 1 to 3 and put them on the belt.",
    "Polish W1-W3 and put them on the belt.",
    "For each workpiece: polish it, then place it on the conveyor belt.",
    "Place all workpieces on the conveyor belt after polishing them.",
    "Before placing them on the conveyor belt, polish all workpieces.",
    "1. Polish all workpieces. 2. Place them on the conveyor belt.",
    "Pick up every plate from the pallet, polish it, and put it on the conveyor belt.",
    "Place the workpieces on the conveyor belt once they are polished.",
    "Polish all workpieces and, once polished, place them on the conveyor belt.",
    "Could you polish all of the plates and then deliver them to the conveyor belt?",
    "Take all plates from the pallet, polish them on polishing table 1 and put them onto the "
    "conveyor belt.",
]
REFERENCES = [
    *(case("paper", text, PAPER) for text in PAPER_PHRASINGS),
    case(
        "paper",
        "Polish all workpieces except W2 and put them on the conveyor belt.",
        PAPER[:3],
        PAPER[6:],
    ),
    case("paper", "Polish the last two workpieces and place them on the belt.", PAPER[3:]),
    case(
        "paper",
        "Polish W1 and W3, and put the other plate on the conveyor belt.",
        route("W1", "Pallet", "> Polishing table 1", "polish"),
        route("W3", "Pallet", "> Polishing table 1", "polish"),
        route("W2", "Pallet", "> Polishing table 1", "> Conveyor belt"),
    ),
    case(
        "cell",
        "Polish both aluminium brackets and place them on the belt.",
        route("W3", P1, TA, "polish", BELT),
        route("W5", P2, WT, BELT),
    ),
    case(
        "capacity_one",
        "Polish the aluminium covers one by one and then place them onto the belt.",
        *(route(w, "Pallet", "> Polishing table", "polish", "> Belt") for w in ("W1", "W2")),
    ),
]

RACK, JIG_A, JIG_B, TOTE = "Input rack", "> Jig A", "> Jig B", "> Tote"
DEBURR = "> Deburring cell"
MORE = [
    case(
        "cell",
        "Move W1 and W2 to polishing table B and polishing table A respectively, polish them "
        "and put them on the belt.",
        route("W1", P1, TB, "polish", BELT),
        route("W2", P1, TA, "polish", BELT),
    ),
    case(
        "cell",
        "Polish W1 and W2 on polishing table B and A respectively.",
        route("W1", P1, TB, "polish"),
        route("W2", P1, TA, "polish"),
    ),
    case(
        "cell",
        "Polish W1 and W2 on polishing tables B and A, respectively.",
        route("W1", P1, TB, "polish"),
        route("W2", P1, TA, "polish"),
    ),
    case("cell", "Use the robot to polish W1 and put it on the belt.", W1_POLISH_BELT),
    case("cell", "The robots should polish W1 and then place it on the belt.", W1_POLISH_BELT),
    case("cell", "Polish W1. It should then be placed on the belt.", W1_POLISH_BELT),
    case("cell", "Polish W1 using the polishing tool and put it on the belt.", W1_POLISH_BELT),
    case(
        "cell", "Afterwards, W1 should be placed on the conveyor belt.", route("W1", P1, WT, BELT)
    ),
    case("cell", "Move the unpolished brackets to the scrap bin.", route("W3", P1, WT, BIN)),
    case("cell", "Move W1 to the second pallet.", route("W1", P1, "> Pallet 2")),
    case("cell", "Polish W1 with polishing table B.", route("W1", P1, TB, "polish")),
    case("cell", "Polish and then weld W1.", route("W1", P1, TA, "polish", WT, "weld")),
    case("cell", "Take W1 off the pallet and onto the welding table.", route("W1", P1, WT)),
    case(
        "cell",
        "Polish every workpiece on both pallets except the brackets and W4, then put them on "
        "the belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
    ),
    case(
        "cell",
        "Move W4 and W5 from pallet 2 to pallet 1.",
        route("W4", P2, "> Pallet 1"),
        route("W5", P2, "> Pallet 1"),
    ),
    case(
        "door",
        "Deburr both door panels in the deburring cell, then mount a hinge on each panel in a "
        "jig and put the finished doors into the tote.",
        route("Panel-01", RACK, DEBURR, "polish", JIG_A, TOTE),
        route("Hinge-01", RACK, JIG_A, "assemble"),
        route("Panel-02", RACK, DEBURR, "polish", JIG_B, TOTE),
        route("Hinge-02", RACK, JIG_B, "assemble"),
    ),
    case(
        "door",
        "Weld the frame at the spot welder and place it in the tote.",
        route("Frame-01", RACK, "> Spot welder", "weld", TOTE),
    ),
    case("door", "Move Panel-01 from the input rack to jig A.", route("Panel-01", RACK, JIG_A)),
    case(
        "door",
        "Screw the hinges onto the panels.",
        route("Panel-01", RACK, JIG_A),
        route("Hinge-01", RACK, JIG_A, "assemble"),
        route("Panel-02", RACK, JIG_B),
        route("Hinge-02", RACK, JIG_B, "assemble"),
    ),
    case("door", "Deburr panel 1.", route("Panel-01", RACK, DEBURR, "polish")),
    case(
        "door",
        "Attach hinge 2 to panel 2 in jig B.",
        route("Panel-02", RACK, JIG_B),
        route("Hinge-02", RACK, JIG_B, "assemble"),
    ),
    case(
        "door",
        "Polish the panels, fit their hinges and drop everything into the tote.",
        route("Panel-01", RACK, DEBURR, "polish", JIG_A, TOTE),
        route("Hinge-01", RACK, JIG_A, "assemble", TOTE),
        route("Panel-02", RACK, DEBURR, "polish", JIG_B, TOTE),
        route("Hinge-02", RACK, JIG_B, "assemble", TOTE),
        route("Frame-01", RACK, TOTE),
    ),
]

GEAR1 = route("Housing 1", "Housing pallet", "> Assembly fixture 1") + route(
    "Cover 1", "Cover conveyor", "> Assembly fixture 1", "assemble"
)
GEAR2 = route("Housing 2", "Housing pallet", "> Assembly fixture 2") + route(
    "Cover 2", "Cover conveyor", "> Assembly fixture 2", "assemble"
)
VALVES = [
    op
    for v in ("V1", "V2")
    for op in route(v, "Roller conveyor", "> Polishing table", "polish", "> Finished goods pallet")
]
CASTINGS = [
    op
    for c in ("Casting 1", "Casting 2", "Casting 3")
    for op in route(c, "Infeed conveyor", "> Polishing cell", "polish", "> Finished parts bin")
]
AGAIN = [
    case("gearbox", "Assemble both gearboxes.", GEAR1, GEAR2),
    case("gearbox", "Screw cover 1 onto housing 1 and cover 2 onto housing 2.", GEAR1, GEAR2),
    case(
        "gearbox",
        "Bring the housings to the assembly fixtures, then screw the covers onto them.",
        GEAR1,
        GEAR2,
    ),
    case(
        "gearbox",
        "Place Housing 1 in assembly fixture 1 and Housing 2 in assembly fixture 2, then screw "
        "their covers on.",
        GEAR1,  # each base and its part together in O
        GEAR2,
    ),
    case(
        "valves",
        "Take V1 from the roller conveyor, polish it on the polishing table and stack it on the "
        "finished goods pallet; do the same for V2.",
        VALVES,
    ),
    case("valves", "Polish V1 and put it on the pallet. Repeat this for V2.", VALVES),
    case("valves", "Polish V1 and put it on the pallet, then the same for V2.", VALVES),
    case(
        "valves",
        "Polish both valve bodies, one after the other, and place them on the finished goods "
        "pallet.",
        VALVES,
    ),
    case(
        "castings",
        "Move the pump castings from the infeed conveyor to the polishing cell one at a time, "
        "polish them there and unload them into the bin.",
        CASTINGS,
    ),
    case("castings", "Polish the castings and throw them into the bin.", CASTINGS),
    case(
        "castings",
        "Polish casting 2 first, then castings 1 and 3, and put all of them into the finished "
        "parts bin.",
        CASTINGS[3:6],
        CASTINGS[:3],
        CASTINGS[6:],
    ),
]

ROUGH, FINE, XFER = "> Rough polishing table", "> Fine polishing table", "> Transfer table"
REMARKS = [
    case("cell", "W5 is already polished, so put it on the belt.", route("W5", P2, WT, BELT)),
    case("cell", "W3 is scratched; drop it into the scrap bin.", route("W3", P1, WT, BIN)),
    case("cell", "W1 needs no beveling: polish it and put it on the belt.", W1_POLISH_BELT),
    case(
        "cell",
        "Process W1 completely: bevel it, weld it and put it on the belt.",
        route("W1", P1, BEV, "bevel", WT, "weld", BELT),
    ),
    case("door", "Hinge-02 is a spare, so put it into the tote.", route("Hinge-02", RACK, TOTE)),
    case("cell", "Throw W3, which is misshapen, into the scrap bin.", route("W3", P1, WT, BIN)),
    case("cell", "Scrap W4.", route("W4", P2, WT, BIN)),
    case("finishing", "Scrap W3.", route("W3", "Rack", "> Reject bin")),
    case(
        "cell",
        "W2 only needs polishing; afterwards put it on the belt.",
        route("W2", P1, TA, "polish", BELT),
    ),
    case(
        "cell",
        "W1 needs its edges beveled before it goes onto the conveyor belt.",
        route("W1", P1, BEV, "bevel", BELT),
    ),
    case(
        "cell",
        "Both steel plates on pallet 1 need their edges chamfered and then polished.",
        route("W1", P1, BEV, "bevel", TA, "polish"),
        route("W2", P1, BEV, "bevel", TB, "polish"),
    ),
    case(
        "cell",
        "Polish W1 and W2. When a plate is done, put it on the belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
    ),
    case(
        "cell",
        "Weld W1 without beveling it and put it on the belt.",
        route("W1", P1, WT, "weld", BELT),
    ),
    case(
        "cell",
        "Polish W1 and W2 (no beveling needed), then put both on the belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
    ),
    case("cell", "Put W4 on the belt as it is.", route("W4", P2, WT, BELT)),
    case(
        "cell",
        "Polish all steel plates but not W4, then put them on the belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, TB, "polish", BELT),
    ),
    case("cell", "Send W1 straight down the conveyor belt.", route("W1", P1, WT, BELT)),
    case("cell", "Route W2 over the welding table to the scrap bin.", route("W2", P1, WT, BIN)),
    case(
        "cell",
        "Polish W1 and bevel W2; put both on the belt.",
        route("W1", P1, TA, "polish", BELT),
        route("W2", P1, BEV, "bevel", BELT),
    ),
    case(
        "cell",
        "Polish W1. Meanwhile, bevel W2.",
        route("W1", P1, TA, "polish"),
        route("W2", P1, BEV, "bevel"),
    ),
    case(
        "cell",
        "Polish W1 and drop it in the scrap bin for a later check.",
        route("W1", P1, TA, "polish", BIN),
    ),
    case(
        "finishing",
        "Deburr W1 and then polish it.",
        route("W1", "Rack", "> Deburring station", "bevel", ROUGH, "polish"),
    ),
    case(
        "finishing",
        "Rough-polish W2 and fine-polish W3.",
        route("W2", "Rack", ROUGH, "polish"),
        route("W3", "Rack", XFER, FINE, "polish"),
    ),
    case("finishing", "Grind W1.", route("W1", "Rack", ROUGH, "polish")),
    case(
        "finishing",
        "Deburr and fine-polish W1, then send it down the belt.",
        route("W1", "Rack", "> Deburring station", "bevel", XFER, FINE, "polish", "> Belt"),
    ),
]

CASES = [*POLISH, *MOVE, *BEVEL, *WELD, *ASSEMBLE, *ORDER, *REFERENCES, *MORE, *AGAIN, *REMARKS]


def _example_ops(folder: Path) -> list[Op]:
    data = json.loads((folder / "plan.json").read_text())
    return [
        (o["type"], o["workpiece"], o["machine_1"], o.get("machine_2")) for o in data["operations"]
    ]


# -- derived operations ------------------------------------------------------------------------


@pytest.mark.parametrize("c", CASES, ids=str)
def test_phrasing_gives_exact_operations_and_sequences(c: Case) -> None:
    result = plan(c.scene, c.instruction)
    assert ops_of(result.plan) == c.ops
    assert [(p.workpiece, p.operations) for p in result.plan.precedence] == sequences(c.ops)
    assert [o.id for o in result.plan.operations] == [f"O{i + 1}" for i in range(len(c.ops))]
    assert result.plan.allocations == []
    assert result.flexible is True
    assert result.planner == "symbolic"
    assert all(o.duration == 1 for o in result.plan.operations)
    assert check_plan(scene(c.scene), result.plan, flexible=True) == []


def test_there_are_many_phrasings_of_each_operation_type() -> None:
    for group in (POLISH, MOVE, BEVEL, WELD, ASSEMBLE, ORDER):
        assert len(group) >= 7
    assert len(CASES) >= 60


@pytest.mark.parametrize("folder", EXAMPLES, ids=lambda p: p.name)
def test_bundled_example_instruction_gives_its_hand_written_plan(folder: Path) -> None:
    """The same operations as the example's plan.json, in the same order (durations aside)."""
    example_scene = load_scene(folder / "scene.json")
    result = SymbolicPlanner().plan(example_scene, (folder / "instruction.txt").read_text())
    assert ops_of(result.plan) == _example_ops(folder)
    expected_q = json.loads((folder / "plan.json").read_text())["precedence"]
    assert [(p.workpiece, p.operations) for p in result.plan.precedence] == [
        (q["workpiece"], q["operations"]) for q in expected_q
    ]


@pytest.mark.parametrize(
    ("scene_name", "instruction"),
    [
        ("weld_mate", "Weld the bracket onto the base plate and weld the frame."),
        ("weld_mate", "Weld all workpieces."),
        ("two_tools", "Mount both parts from the pallet onto Base in the fixture."),
        ("capacity_one", "Polish both covers and put them on the belt."),
        (
            "polish_bevel",
            "Take W1 from the pallet, polish it, bevel it and deliver it to the belt.",
        ),
    ],
)
def test_program_test_cells_give_their_hand_written_plans(
    scene_name: str, instruction: str
) -> None:
    folder = SCENES[scene_name].parent
    assert ops_of(plan(scene_name, instruction).plan) == _example_ops(folder)


# -- refusals ----------------------------------------------------------------------------------

HINT = "for free-form instructions configure an LLM (--model or IMR_LLM_MODEL)"
ACTIONS = "known actions are polish, weld, bevel, assemble and moving"
PAPER_MACHINES = "(it has Pallet, Polishing table 1, Conveyor belt)"

REFUSALS = [
    (
        "paper",
        "paint the plates red",
        f"cannot understand 'paint' in \"paint the plates red\": {ACTIONS}; {HINT}",
    ),
    (
        "paper",
        "Polish the plates and then paint them.",
        "cannot understand 'paint' in \"Polish the plates and then paint them\": "
        f"{ACTIONS}; {HINT}",
    ),
    (
        "paper",
        "Polish the shiny plates.",
        f"cannot understand 'shiny' in \"Polish the shiny plates\"; {HINT}",
    ),
    (
        "paper",
        "Polish all workpieces twice.",
        f"cannot understand 'twice' in \"Polish all workpieces twice\"; {HINT}",
    ),
    ("paper", "Polish W9.", "the scene has no workpiece 'W9' (it has W1, W2, W3)"),
    (
        "paper",
        "Polish W1 and W7, then put them on the belt.",
        "the scene has no workpiece 'W7' (it has W1, W2, W3)",
    ),
    (
        "paper",
        "Polish workpiece 7.",
        "the scene has no workpiece 'workpiece 7' (it has W1, W2, W3)",
    ),
    ("paper", "Polish the gears.", "the scene has no workpiece 'gears' (it has W1, W2, W3)"),
    ("paper", "Move W1 to the oven.", f"the scene has no machine 'oven' {PAPER_MACHINES}"),
    (
        "paper",
        "Polish W1 and put it on pallet 3.",
        f"the scene has no machine 'pallet 3' {PAPER_MACHINES}",
    ),
    (
        "paper",
        "Polish the plate.",
        "'the plate' in \"Polish the plate\" could be any of W1, W2, W3; name the workpieces "
        "(for example 'all ...' or their ids)",
    ),
    (
        "paper",
        "Polish the two plates.",
        "'the two plates' in \"Polish the two plates\" means 2 workpieces, but 3 fit: W1, W2, W3",
    ),
    ("paper", "Polish them.", "'them' in \"Polish them\" refers to no workpiece named before it"),
    (
        "paper",
        "Polish.",
        "'Polish' in \"Polish\" names no workpiece; say which "
        "(for example 'polish all workpieces')",
    ),
    (
        "paper",
        "Polish W1, W2 and W3.",
        "'Polishing table 1' holds 2 workpieces, but the plan would leave 3 there (W1, W2, W3); "
        "say where they go afterwards",
    ),
    (
        "paper",
        "Put all plates on the belt, then polish them.",
        "no robot can bring 'W1' from 'Conveyor belt' to 'Polishing table 1': 'Robot 3' cannot "
        "locate W1 on 'Conveyor belt': it carries no handheld_camera, and 'Conveyor belt' has no "
        "mounted camera and no taught pick points (taught_pick); add one of them, and no chain "
        "of machines linked by such robots connects them",
    ),
    (
        "cell",
        "Polish W1 with Polisher B.",
        "the symbolic planner leaves robots to the scheduler and cannot follow 'with Polisher B' "
        f'in "Polish W1 with Polisher B"; {HINT}',
    ),
    (
        "cell",
        "Polish W1 on pallet 2.",
        "'W1' is on 'Pallet 1' at that point, not on 'Pallet 2', and 'Pallet 2' does not host "
        'polish ("Polish W1 on pallet 2")',
    ),
    (
        "cell",
        "Polish W1 and move it from pallet 1 to the belt.",
        "'W1' is on 'Polishing table A' at that point, not on 'Pallet 1' "
        '("Polish W1 and move it from pallet 1 to the belt")',
    ),
    (
        "cell",
        "Move W3 to polishing table C.",
        "the scene has no machine 'polishing table C' (it has Pallet 1, Pallet 2, Polishing table "
        "A, Polishing table B, Beveling station, Welding table, Conveyor belt, Scrap bin)",
    ),
    (
        "cell",
        "Polish the steel plates on the welding table.",
        "'the steel plates' in \"Polish the steel plates on the welding table\": "
        "none of W1, W2, W4 is on 'Welding table'",
    ),
    (
        "relay",
        "Bevel Casting 1.",
        'no machine of the scene hosts bevel (needed for "Bevel Casting 1")',
    ),
    (
        "relay",
        "Assemble Casting 1.",
        "'Casting 1' has no base to be assembled onto (no assemble_onto in the scene) "
        '("Assemble Casting 1")',
    ),
    (
        "relay",
        "Put the castings into the quarantine bin.",
        "no robot can bring 'Casting 1' from 'Infeed' to 'Quarantine bin': no robot with a gripper "
        "reaches both, and no chain of machines linked by such robots connects them",
    ),
    (
        "relay",
        "Weld Casting 2.",
        "no robot can weld 'Casting 2' (\"Weld Casting 2\"): on 'Weld bench': 'Robot A' cannot "
        "reach 'Weld bench' (its workspace: 'Infeed', 'Buffer'); 'Robot B' carries no welding_gun, "
        "which weld needs; 'Inspector' cannot reach 'Weld bench' (its workspace: 'Quarantine bin', "
        "'Outfeed'); 'Welder' cannot reach 'Weld bench' (its workspace: 'Buffer')",
    ),
    (
        "relay",
        "Take casting 1 off the infeed.",
        "'take' in \"Take casting 1 off the infeed\" does not say where 'Casting 1' goes; name a "
        "destination (for example 'to the conveyor belt')",
    ),
    (
        "weld_mate",
        "Move W3 to the welding table.",
        "'W3' is on 'Welding jig', which takes no transports, so it cannot be moved",
    ),
    (
        "joining",
        "Weld R1 onto F1.",
        "the scene puts 'R1' onto 'B1', not onto 'F1' (\"Weld R1 onto F1\")",
    ),
    (
        "joining",
        "Weld F1 onto B1.",
        "the scene does not say that 'F1' goes onto 'B1' (it has no assemble_onto) "
        '("Weld F1 onto B1")',
    ),
    (
        "cell",
        "Use Polisher A to polish W1.",
        "the symbolic planner leaves robots to the scheduler and cannot follow 'Polisher A' in "
        f'"Use Polisher A to polish W1"; {HINT}',
    ),
    (
        "cell",
        "Move W1, W2 and W4 to the welding table and the beveling station respectively.",
        "'respectively' in \"Move W1, W2 and W4 to the welding table and the beveling station "
        'respectively" pairs 3 workpieces with 2 places',
    ),
    (
        "cell",
        "Polish W1 and W2 on polishing table B and C respectively.",
        "the scene has no machine 'Polishing table C' (it has Pallet 1, Pallet 2, Polishing "
        "table A, Polishing table B, Beveling station, Welding table, Conveyor belt, Scrap bin)",
    ),
    (
        "paper",
        "Polish W1 there.",
        "'there' in \"Polish W1 there\" names no machine before it",
    ),
    (
        "paper",
        "Do the same for W2.",
        '"Do the same for W2" repeats nothing said before it',
    ),
    (
        "cell",
        "W1 needs polishing badly.",
        f"cannot understand 'badly' in \"W1 needs polishing badly\"; {HINT}",
    ),
    (
        "cell",
        "W1 is to the left: bevel it.",
        f"cannot understand 'W1' in \"W1 is to the left: bevel it\": {ACTIONS}; {HINT}",
    ),
    (
        "cell",
        "Polish W1 without polishing it.",
        '"Polish W1 without polishing it" asks for polish and for none',
    ),
    (
        "cell",
        "Polish W1 or W2.",
        f"cannot understand 'or', 'W2' in \"Polish W1 or W2\"; {HINT}",
    ),
    (
        "cell",
        "Do not move W1.",
        "nothing to do for 'Do not move W1.': every goal already holds",
    ),
    (  # a stop at a processing machine with nothing done there: the process, or not?
        "cell",
        "Deliver W1 to the welding table, then to the conveyor belt.",
        "W1 is sent to 'Welding table', which does weld, and on again with nothing done "
        "there; say 'weld it on Welding table' or leave the stop out",
    ),
    (
        "cell",
        "Move W1 from pallet 1 to the welding table, and then back to pallet 1.",
        "W1 is sent to 'Welding table', which does weld, and on again with nothing done "
        "there; say 'weld it on Welding table' or leave the stop out",
    ),
    (
        "cell",
        "Polish W1 if it is rough.",
        f"cannot understand 'if', 'it', 'is', 'rough' in \"Polish W1 if it is rough\"; {HINT}",
    ),
    (
        "joining",
        "Assemble F1.",
        "'F1' has no base to be assembled onto (no assemble_onto in the scene) (\"Assemble F1\")",
    ),
    (
        "cell",
        "Move W3 to the polishing table.",
        "the destination in \"Move W3 to the polishing table\" could be 'Polishing table A' or "
        "'Polishing table B'; name one",
    ),
    (  # a cell that bevels and polishes: deburring could be either
        "cell",
        "Deburr the aluminium bracket on pallet 1.",
        "'deburr' could mean bevel or polish in this cell; say which (for example 'bevel ...')",
    ),
]


@pytest.mark.parametrize(
    ("scene_name", "instruction", "message"), REFUSALS, ids=lambda x: str(x)[:60]
)
def test_refusal_says_what_it_could_not_place(
    scene_name: str, instruction: str, message: str
) -> None:
    with pytest.raises(InstructionError) as info:
        plan(scene_name, instruction)
    assert str(info.value) == message


@pytest.mark.parametrize("instruction", ["", "   ", "\n\t", ".", "...", "?!", '""'])
def test_empty_instruction_is_refused(instruction: str) -> None:
    with pytest.raises(InstructionError, match="the instruction is empty"):
        plan("paper", instruction)


# -- routing, spreading, skipping ---------------------------------------------------------


def test_a_move_no_robot_can_make_goes_through_an_intermediate_machine() -> None:
    """Robot A reaches the infeed and the buffer, Robot B the buffer, grinder and outfeed."""
    result = plan("relay", "Polish Casting 1 and put it on the outfeed.")
    assert ops_of(result.plan) == route(
        "Casting 1", "Infeed", "> Buffer", "> Grinder", "polish", "> Outfeed"
    )
    assert result.notes == (
        "Casting 1 goes from Infeed to Grinder through Buffer: no robot with a gripper reaches "
        "both",
    )


def test_equivalent_polishing_tables_share_the_workpieces() -> None:
    result = plan("cell", "Polish W1, W2 and W4 and put them on the conveyor belt.")
    tables = [o.machine_1 for o in result.plan.operations if o.type.value == "polish"]
    assert tables == ["Polishing table A", "Polishing table B", "Polishing table A"]
    assert result.notes == (
        "polish is spread over Polishing table A (W1, W4) and Polishing table B (W2) so that it "
        "can run in parallel",
    )
    one_table = plan("cell", "Polish W1, W2 and W4 on table A and put them on the conveyor belt.")
    assert {o.machine_1 for o in one_table.plan.operations if o.type.value == "polish"} == {
        "Polishing table A"
    }
    spans = [
        solve(build_graph(scene("cell"), p.plan), "cpsat", SolverOptions(time_limit=5)).makespan
        for p in (result, one_table)
    ]
    assert spans == [6, 9]  # table B polishes W2 while table A is loaded again


def test_a_named_table_is_preferred_over_spreading() -> None:
    result = plan("cell", "Polish W1 and W2 on polishing table B, then put them on the belt.")
    assert ops_of(result.plan) == [
        *route("W1", P1, TB, "polish", BELT),
        *route("W2", P1, TB, "polish", BELT),
    ]
    assert result.notes == ()


def test_a_process_already_done_is_skipped_with_a_note() -> None:
    result = plan("cell", "Polish W5 and put it on the belt.")
    assert ops_of(result.plan) == route("W5", P2, WT, BELT)
    assert result.notes == (
        "W5 is already polished; no polish operation",
        "W5 goes from Pallet 2 to Conveyor belt through Welding table: no robot with a gripper "
        "reaches both",
    )


def test_nothing_left_to_do_is_refused() -> None:
    with pytest.raises(InstructionError) as info:
        plan("cell", "Polish W5.")
    assert str(info.value) == (
        "nothing to do for 'Polish W5.': W5 is already polished; no polish operation"
    )


def test_a_workpiece_already_at_its_destination_stays() -> None:
    result = plan("cell", "Polish W1 and put it on polishing table A.")
    assert ops_of(result.plan) == route("W1", P1, TA, "polish")
    assert result.notes == ("W1 is already on Polishing table A; no transport",)


def test_a_mate_is_brought_before_its_part_is_welded() -> None:
    result = plan("weld_mate", "Weld the bracket onto the base plate.")
    assert ops_of(result.plan) == [
        *route("W2", "Pallet", "> Welding table"),
        *route("W1", "Pallet", "> Welding table", "weld"),
    ]
    assert result.notes == ("W2 (W1 goes onto it) is brought to Welding table first",)


def test_a_base_leaving_before_its_part_is_assembled_is_pointed_out() -> None:
    result = plan("joining", "Screw C1 onto H1, then move H1 to the finished bin.")
    assert ops_of(result.plan) == [
        *route("H1", "Housing pallet", F1, "> Finished bin"),
        *route("C1", "Cover belt", F1, "assemble"),
    ]
    assert (
        "H1 leaves Fixture 1 after C1 is joined onto it there; the plan orders each workpiece's "
        "operations only, so the schedule may move H1 first"
    ) in result.notes


# -- end to end: a schedule, and the instruction's goals in the plan's effects ------------------


def goals_of(scene_name: str, ops: list[Op]) -> set[str]:
    """Where each workpiece ends and which states it gains, read from the expected routes."""
    where: dict[str, str] = {}
    gained: dict[str, set[str]] = {}
    states = {"polish": "polished", "weld": "welded", "bevel": "beveled", "assemble": "assembled"}
    for op_type, wp, _, machine_2 in ops:
        if machine_2 is not None:
            where[wp] = machine_2
        else:
            gained.setdefault(wp, set()).add(states[op_type])
    start = scene(scene_name).initial_location
    facts = {f"{wp} at {m}" for wp, m in where.items() if m != start[wp]}
    return facts | {f"{wp} is {s}" for wp, ss in gained.items() for s in ss}


@pytest.mark.parametrize("c", CASES, ids=str)
def test_every_plan_has_a_schedule_and_reaches_the_goals(c: Case) -> None:
    the_scene = scene(c.scene)
    result = plan(c.scene, c.instruction)
    solved = solve(build_graph(the_scene, result.plan), "cpsat", SolverOptions(time_limit=5))
    assert solved.schedule is not None, solved.message
    assert goals_of(c.scene, c.ops) <= set(plan_effects(the_scene, result.plan))


@pytest.mark.parametrize(
    ("scene_name", "instruction"),
    [
        ("weld_mate", "Weld the bracket onto the base plate and weld the frame."),
        ("two_tools", "Screw the cover onto the housing and insert the bracket."),
        ("capacity_one", "Polish both covers and put them on the belt."),
        ("polish_bevel", "Polish W1, bevel it and put it on the belt."),
    ],
)
def test_effects_are_the_hand_written_status_of_the_program_cells(
    scene_name: str, instruction: str
) -> None:
    expected = json.loads((SCENES[scene_name].parent / "expected_status.json").read_text())
    result = plan(scene_name, instruction)
    assert plan_effects(scene(scene_name), result.plan) == sorted(expected)
    solved = solve(
        build_graph(scene(scene_name), result.plan), "cpsat", SolverOptions(time_limit=5)
    )
    assert solved.schedule is not None


@pytest.mark.parametrize("folder", EXAMPLES, ids=lambda p: p.name)
def test_bundled_example_plans_schedule_as_well_as_the_hand_written_ones(folder: Path) -> None:
    """Durations aside, the same makespan as the example's own plan with flexible robots."""
    example_scene = load_scene(folder / "scene.json")
    result = SymbolicPlanner().plan(example_scene, (folder / "instruction.txt").read_text())
    data = json.loads((folder / "plan.json").read_text())
    for o in data["operations"]:
        o.pop("duration", None)
    data["allocations"] = []
    theirs = TaskPlan.model_validate(data)
    spans = [
        solve(build_graph(example_scene, p), "cpsat", SolverOptions(time_limit=5)).makespan
        for p in (result.plan, theirs)
    ]
    assert spans[0] is not None and spans[0] == spans[1]


# -- the same plan however it is said ---------------------------------------------------------

POLISH_VERBS = ["Polish", "Grind", "Sand", "Buff", "Smooth", "Deburr", "polish"]
POLISH_ING = {
    "Polish": "polishing",
    "Grind": "grinding",
    "Sand": "sanding",
    "Buff": "buffing",
    "Smooth": "smoothing",
    "Deburr": "deburring",
    "polish": "polishing",
}
MOVE_VERBS = [
    "place",
    "put",
    "move",
    "transport",
    "carry",
    "bring",
    "deliver",
    "transfer",
    "drop",
    "stack",
    "set",
    "lay",
    "send",
    "load",
    "take",
]
MOVE_ING = {
    "place": "placing",
    "put": "putting",
    "move": "moving",
    "transport": "transporting",
    "carry": "carrying",
    "bring": "bringing",
    "deliver": "delivering",
    "transfer": "transferring",
    "drop": "dropping",
    "stack": "stacking",
    "set": "setting",
    "lay": "laying",
    "send": "sending",
    "load": "loading",
    "take": "taking",
}
ALL = [
    "all workpieces",
    "every workpiece",
    "each workpiece",
    "all the workpieces",
    "all of the workpieces",
    "the three steel plates",
    "all plates",
    "W1, W2 and W3",
    "workpieces 1, 2 and 3",
    "the workpieces on the pallet",
    "all three plates",
    "the plates from the pallet",
    "every single plate",
]
THEM = [
    "them",
    "each one",
    "all of them",
    "the plates",
    "the polished plates",
    "each of them",
    "these",
    "the workpieces",
]
BELT_PLACES = [
    "on the conveyor belt",
    "onto the conveyor belt",
    "to the conveyor belt",
    "on the belt",
    "onto the conveyor",
    "to the Conveyor belt",
    "on to the belt",
    "over to the conveyor",
    "on the conveyor belt carefully",
]
THEN = [
    " and ",
    ", then ",
    " and then ",
    ". Then ",
    ", and afterwards ",
    "; after that, ",
    ". Finally, ",
    ", and finally ",
    ", next ",
    " and subsequently ",
]


@st.composite
def paper_instructions(draw: st.DrawFn) -> str:
    verb, move = draw(st.sampled_from(POLISH_VERBS)), draw(st.sampled_from(MOVE_VERBS))
    objects, them = draw(st.sampled_from(ALL)), draw(st.sampled_from(THEM))
    place = draw(st.sampled_from(BELT_PLACES))
    form = draw(st.integers(0, 3))
    if form == 0:
        return f"{verb} {objects}{draw(st.sampled_from(THEN))}{move} {them} {place}."
    if form == 1:
        return f"{move.capitalize()} {objects} {place} after {POLISH_ING[verb]} them."
    if form == 2:
        return f"Before {MOVE_ING[move]} them {place}, {verb.lower()} {objects}."
    return f"{move.capitalize()} {objects} {place}, but first {verb.lower()} them."


@settings(max_examples=150, deadline=None)
@given(paper_instructions())
def test_synonyms_determiners_connectives_and_order_words_give_the_same_plan(text: str) -> None:
    assert ops_of(plan("paper", text).plan) == PAPER, text


@settings(max_examples=40, deadline=None)
@given(st.permutations(["W1", "W2", "W3"]))
def test_the_order_of_mentions_orders_the_plan_not_its_routes(order: list[str]) -> None:
    text = f"Polish {order[0]}, {order[1]} and {order[2]} and put them on the conveyor belt."
    result = plan("paper", text)
    assert [p.workpiece for p in result.plan.precedence] == order
    by_wp = {w: [op for op in PAPER if op[1] == w] for w in order}
    assert ops_of(result.plan) == [op for w in order for op in by_wp[w]]


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_case_and_spacing_do_not_matter(data: st.DataObject) -> None:
    base = "Polish all workpieces and place them on the conveyor belt."
    words = base.split(" ")
    cased = [
        "".join(c.upper() if data.draw(st.booleans()) else c.lower() for c in w) for w in words
    ]
    gaps = [data.draw(st.sampled_from([" ", "  ", "\t", " \n ", "   "])) for _ in words[1:]]
    text = data.draw(st.sampled_from(["", " ", "\n"])) + cased[0]
    text += "".join(g + w for g, w in zip(gaps, cased[1:], strict=True))
    assert ops_of(plan("paper", text).plan) == PAPER, text


CELL_MOVES = {
    "Pallet 2": ["to pallet 2", "onto Pallet 2", "on pallet 2", "over to pallet 2"],
    "Welding table": ["to the welding table", "onto the welding table", "on the welding table"],
    "Beveling station": [
        "to the beveling station",
        "on the beveling station",
        "into the bevelling station",
    ],
    "Polishing table B": ["to polishing table B", "onto Polishing table B", "on table B"],
}


@settings(max_examples=80, deadline=None)
@given(
    st.sampled_from(MOVE_VERBS),
    st.sampled_from(sorted(CELL_MOVES)),
    st.sampled_from(
        ["W1", "workpiece 1", "the first workpiece", "W1 from pallet 1", "the first steel plate"]
    ),
    st.data(),
)
def test_every_transport_verb_moves_to_the_named_machine(
    verb: str, machine: str, wp: str, data: st.DataObject
) -> None:
    place = data.draw(st.sampled_from(CELL_MOVES[machine]))
    text = f"{verb.capitalize()} {wp} {place}."
    assert ops_of(plan("cell", text).plan) == route("W1", P1, f"> {machine}"), text


def test_remarks_and_purposes_not_followed_are_noted() -> None:
    assert plan("cell", "W1 needs no beveling: polish it.").notes == (
        "remark: 'needs no beveling'",
    )
    assert plan("cell", "Polish W1 for a later check.").notes == (
        "not followed: 'for a later check'",
    )


def test_a_generic_robot_is_not_a_choice_of_robot() -> None:
    result = plan("cell", "Use the robot to polish W1 and put it on the belt.")
    assert result.notes == (
        "robots are chosen by the scheduler among those able to do each operation",
    )


# -- never a crash: any words give a checked plan or an InstructionError ------------------------


def _split(text: str) -> list[str]:
    return text.split()


FUZZ_WORDS = sorted(
    {
        *_split(
            "polish grind weld tack bevel chamfer assemble screw mount move put place take bring "
            "drop stack the a all each every both it them these and then , . ; before after once "
            "first finally to on into onto from off at via with for except of 's by be must should "
            "polished welding polishing 1 2 two second last other rest back up together - through "
            "respectively that are currently use robot edges seam"
        ),
    }
)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(sorted(SCENES)), st.data())
def test_any_words_give_a_checked_plan_or_an_instruction_error(
    scene_name: str, data: st.DataObject
) -> None:
    the_scene = scene(scene_name)
    names = [w.id for w in the_scene.workpieces] + [m.id for m in the_scene.machines]
    names += [w.type for w in the_scene.workpieces] + [r.id for r in the_scene.robots]
    words = data.draw(st.lists(st.sampled_from(FUZZ_WORDS + names), min_size=1, max_size=14))
    try:
        result = SymbolicPlanner().plan(the_scene, " ".join(words))
    except InstructionError as e:
        assert str(e)
        return
    assert check_plan(the_scene, result.plan, flexible=True) == []
