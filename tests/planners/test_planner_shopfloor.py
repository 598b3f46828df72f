"""The shop-floor constructions of the symbolic planner, one or more cases each (see the
table in `imr.planners.symbolic.shopfloor`). Each case is graded like the paraphrase tier:
the plan must reach exactly the expected goals, nothing else moved or processed. The
sentences are written for these tests, not taken from any benchmark batch."""

# ruff: noqa: E501  (the tables below read best one case per line)

from __future__ import annotations

import json
from functools import cache
from typing import Any

import pytest

from imr.bench.paraphrase import end_state_problems
from imr.errors import InstructionError
from imr.goals.models import GoalSpec
from imr.planners.symbolic import SymbolicPlanner
from imr.scene import Scene
from tests.conftest import DATA, ROOT

PLANNER_DATA = DATA / "planner"


BENCH = ROOT / "src" / "imr" / "bench" / "data" / "scenes"


@cache
def scene(name: str) -> Scene:
    """A planner test scene, or "bench:S09" for one of IMR-Bench's scenes."""
    path = (
        BENCH / f"{name[6:]}.json" if name.startswith("bench:") else PLANNER_DATA / f"{name}.json"
    )
    return Scene.model_validate(json.loads(path.read_text()))


def goal(wp: str, *processes: str, to: str | None = None) -> dict[str, Any]:
    return {"workpiece": wp, "processes": list(processes), "destination": to}


def stays(wp: str) -> dict[str, Any]:
    return {"workpiece": wp, "stays": True}


BELT, BIN = "Conveyor belt", "Scrap bin"

#: (construction, scene, instruction, the goals it must reach)
CASES: list[tuple[str, str, str, list[dict[str, Any]]]] = [
    ("heading", "cell", "Night shift: polish W1.", [goal("W1", "polish")]),
    ("heading", "cell", "WO 1234 / CELL-7\nW1: polish -> conveyor belt", [goal("W1", "polish", to=BELT)]),
    ("place heading", "cell", "On pallet 2: polish the steel plate.", [goal("W4", "polish")]),
    ("declarative remark", "cell", "The welder was down last night. Polish W1.", [goal("W1", "polish")]),
    ("declarative remark", "cell", "W2 came back from inspection with a dent, scrap it.", [goal("W2", to=BIN)]),
    ("remark and destination", "cell", "W2 is bent - scrap bin.", [goal("W2", to=BIN)]),
    ("claim", "cell", "W3 - beveled by hand already, move it to the conveyor belt.", [goal("W3", to=BELT)]),
    ("kept subject", "cell", "Polish W1. W2 stays on pallet 1.", [goal("W1", "polish"), stays("W2")]),
    ("kept subject", "cell", "Polish W1; W2 can wait till tomorrow.", [goal("W1", "polish"), stays("W2")]),
    ("kept subject", "cell", "Polish W1. W2 is on hold.", [goal("W1", "polish"), stays("W2")]),
    ("kept object", "cell", "Polish the steel plates on pallet 1, but don't touch W2.", [goal("W1", "polish")]),
    ("kept object", "cell", "Polish W4. Leave pallet 1 alone.", [goal("W4", "polish"), stays("W1"), stays("W2"), stays("W3")]),
    ("kept object", "cell", "Bevel W3 and leave it at the beveling station.", [goal("W3", "bevel", to="Beveling station")]),
    ("exception", "cell", "Polish the steel plates on pallet 1 and put them on the conveyor belt - all except W2.", [goal("W1", "polish", to=BELT)]),
    ("deferred", "cell", "Bevel W3. The steel plates will be polished later.", [goal("W3", "bevel")]),
    ("forbidden process", "cell", "No welding today. Polish W1.", [goal("W1", "polish")]),
    ("bare destination", "cell", "W1: bevel -> conveyor belt", [goal("W1", "bevel", to=BELT)]),
    ("bare destination", "cell", "W1: polish, then conveyor belt.", [goal("W1", "polish", to=BELT)]),
    ("signs", "cell", "W1 + W2: polish -> conveyor belt", [goal("W1", "polish", to=BELT), goal("W2", "polish", to=BELT)]),
    ("list without commas", "cell", "W1 W2: polish > conveyor belt", [goal("W1", "polish", to=BELT), goal("W2", "polish", to=BELT)]),
    ("light verb", "cell", "Give W1 a quick polish.", [goal("W1", "polish")]),
    ("light verb", "cell", "W3 gets a bevel.", [goal("W3", "bevel")]),
    ("subject pronoun", "cell", "Polish W1 and W2, after that they go on the conveyor belt.", [goal("W1", "polish", to=BELT), goal("W2", "polish", to=BELT)]),
    ("work-order step", "cell", "W1: polish only -> conveyor belt", [goal("W1", "polish", to=BELT)]),
    ("work-order step", "cell", "W3: no polish, bevel -> conveyor belt", [goal("W3", "bevel", to=BELT)]),
    ("deburr beside another process", "cell", "Deburr and polish W3.", [goal("W3", "bevel", "polish")]),
    ("state relative", "cell", "Move the parts on pallet 2 that aren't polished yet to the conveyor belt.", [goal("W4", to=BELT)]),
    ("whatever", "cell", "Whatever is on pallet 2 goes to the conveyor belt.", [goal("W4", to=BELT), goal("W5", to=BELT)]),
    ("everything else", "cell", "Polish W1. Everything else stays on pallet 1.", [goal("W1", "polish"), stays("W2"), stays("W3")]),
    ("named destination", "cell", "Polish W1 and bin it.", [goal("W1", "polish", to=BIN)]),
    ("fillers", "cell", "When you get a chance, could you polish W1 please? Thanks!", [goal("W1", "polish")]),
    ("request as question", "cell", "Could W1 get a polish?", [goal("W1", "polish")]),
    ("subject that goes", "cell", "The aluminium bracket on pallet 1 goes to the scrap bin.", [goal("W3", to=BIN)]),
    ("parts that belong", "joining", "Weld the ribs that belong to B1.", [goal("R1", "weld"), goal("R2", "weld")]),
    ("possessive parts", "joining", "Assemble H1's cover.", [goal("C1", "assemble")]),
    ("repeat with its base", "joining", "Assemble C1 onto H1. Same again for C2, on H2.", [goal("C1", "assemble"), goal("C2", "assemble")]),
    ("repeat of a subject", "joining", "C1: assemble onto H1. C2 likewise, onto H2.", [goal("C1", "assemble"), goal("C2", "assemble")]),
]  # fmt: skip

#: (construction, scene, instruction, words the refusal must contain)
REFUSALS = [
    ("deburr in a cell that bevels and polishes", "cell", "Deburr W1.", "could mean bevel or polish"),
    ("idle stop", "cell", "Move W1 to the welding table, then to the conveyor belt.", "nothing done there"),
    ("contradiction", "cell", "Polish W1. Don't touch W1.", "keeps W1 out of the job"),
    ("forbidden and asked", "cell", "No polishing today. Polish W1.", "says no polish"),
    ("repeat onto the wrong base", "joining", "Assemble C1 onto H1. Same again for C2, on H1.", "joins it onto another part"),
    ("a remark never swallows a request", "cell", "W2 is to be scrapped.", ""),
    ("an unknown verb before a part", "cell", "Quarantine-tag W2 in the scrap bin.", "cannot understand"),
    ("a request in a purpose", "cell", "Move W1 to the polishing table for a buff.", ""),
    ("a part put on its base, placed or fixed?", "bench:S09", "Put both cable glands on the motor housing.", "without saying whether to assemble"),
    ("no process asked, and asked", "cell", "Don't polish W1. Polish W1 and W2.", "says no polish for W1"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("construction", "name", "text", "goals"), CASES, ids=lambda x: str(x)[:50]
)
def test_construction_reaches_exactly_its_goals(
    construction: str, name: str, text: str, goals: list[dict[str, Any]]
) -> None:
    cell = scene(name)
    result = SymbolicPlanner().plan(cell, text)
    problems = end_state_problems(cell, GoalSpec.model_validate({"goals": goals}), result.plan)
    assert problems == [], f"{construction}: {text!r}: {problems}"


@pytest.mark.parametrize(
    ("construction", "name", "text", "words"), REFUSALS, ids=lambda x: str(x)[:50]
)
def test_construction_refuses_rather_than_guess(
    construction: str, name: str, text: str, words: str
) -> None:
    cell = scene(name)
    try:
        result = SymbolicPlanner().plan(cell, text)
    except InstructionError as exc:
        assert words in str(exc), f"{construction}: {exc}"
        return
    # Some of these are understood correctly instead; never as something else.
    expected = {
        "a remark never swallows a request": [goal("W2", to=BIN)],
        "a request in a purpose": [goal("W1", "polish")],
    }[construction]
    assert end_state_problems(cell, GoalSpec.model_validate({"goals": expected}), result.plan) == []


def test_a_misspelled_verb_gets_a_suggestion_never_a_silent_correction() -> None:
    with pytest.raises(InstructionError) as info:
        SymbolicPlanner().plan(scene("cell"), "plish W1 and put it on the conveyor belt")
    assert "cannot understand 'plish'" in str(info.value)
    assert info.value.hints[0].startswith("'plish' is not a word I know; did you mean 'polish'")
    assert 'this wording works: "Polish W1, then move it to Conveyor belt."' in info.value.hints


def test_a_refusal_says_what_it_understood_of_the_rest() -> None:
    with pytest.raises(InstructionError) as info:
        SymbolicPlanner().plan(scene("cell"), "Polish W1. Frobnicate W2.")
    hints = info.value.hints
    assert "understood of the rest: W1: polish" in hints
    assert 'this wording works for that part: "Polish W1."' in hints


def test_a_refusal_with_nothing_understood_offers_a_wording_in_the_cells_names() -> None:
    with pytest.raises(InstructionError) as info:
        SymbolicPlanner().plan(scene("cell"), "Frobnicate everything.")
    assert any(
        h.startswith('a wording I read, for example: "') and "W1" in h for h in info.value.hints
    )


def test_a_relative_clause_after_a_place_is_of_the_parts_not_the_machine() -> None:
    """'everything on pallet 2 that belongs to B1': the parts that go onto B1."""
    cell = scene("joining")
    result = SymbolicPlanner().plan(cell, "Weld everything on the parts rack that belongs to B1.")
    spec = GoalSpec.model_validate({"goals": [goal("R1", "weld"), goal("R2", "weld")]})
    assert end_state_problems(cell, spec, result.plan) == []


def test_a_part_joined_onto_itself_is_refused() -> None:
    with pytest.raises(InstructionError, match="onto itself"):
        SymbolicPlanner().plan(scene("joining"), "Take R1 off the rack. Weld it onto it.")
