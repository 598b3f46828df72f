"""Readings to confirm, cells named after their processes, and hints about what was asked.

The bracket cell is a newcomer's: a "Deburr station" that bevels and a "Weld table".
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from imr.cli import app
from imr.errors import InstructionError
from imr.goals.models import GoalSpec
from imr.planners.readings import propose
from imr.planners.symbolic import SymbolicPlanner
from imr.planners.symbolic.advice import suggestions
from imr.planners.tolerant import TolerantReader
from imr.scene import Scene, parse_scene
from tests.conftest import DATA

PLANNER_DATA = DATA / "planner"
BRACKETS = PLANNER_DATA / "bracket_cell.json"


def cell(data: dict[str, Any] | None = None) -> Scene:
    return parse_scene(data or json.loads(BRACKETS.read_text()))


def ends(spec: GoalSpec) -> dict[str, tuple[list[str], str | None]]:
    """What each goal asks: its processes and its destination (stays left out)."""
    return {
        g.workpiece: ([p.type.value for p in g.processes], g.destination)
        for g in spec.goals
        if g.processes or g.destination
    }


def planned(scene: Scene, text: str) -> dict[str, tuple[list[str], str | None]]:
    result = SymbolicPlanner().plan(scene, text)
    assert result.goals is not None
    return ends(result.goals)


def refusal(scene: Scene, text: str) -> InstructionError:
    with pytest.raises(InstructionError) as info:
        SymbolicPlanner().plan(scene, text)
    return info.value


# -- cells named the way shops name them --------------------------------------------------


def test_the_newcomers_two_instructions_plan_in_the_cell_with_deburr_station_and_weld_table() -> (
    None
):
    scene = cell()
    want = {f"BR-{n}": (["bevel", "weld"], "Outfeed pallet") for n in range(1, 5)}
    assert planned(scene, "Deburr and weld all brackets, then put them on the outfeed pallet.") == (
        want
    )
    assert planned(scene, "BR-1 to BR-4: bevel, weld -> Outfeed pallet") == want


def test_a_process_at_a_machine_that_does_not_host_it_names_that_machine() -> None:
    error = refusal(cell(), "Weld BR-2 at the deburr station, then leave it there.")
    assert "'Deburr station'" in str(error) and "does not host weld" in str(error)
    assert "'Weld table'" in str(error)


_PROCESS_NAMES = {
    "bevel": ["Deburr station", "Bevel stand", "Deburr cell", "Chamfer booth"],
    "weld": ["Weld table", "Weld bay", "Welding cell", "Tack table"],
}
_PLACE_NOUNS = ["station", "table", "cell", "booth", "bench", "stand", "bay"]


@st.composite
def process_word_names(draw: st.DrawFn) -> dict[str, str]:
    """New names for the bracket cell's two processing machines, made of process words,
    and a number or code appended at times ("Weld table 2", "Deburr cell WT-3")."""
    out = {}
    for machine, op in (("Deburr station", "bevel"), ("Weld table", "weld")):
        word = draw(st.sampled_from(_PROCESS_NAMES[op]))
        if draw(st.booleans()) and " " not in word:
            word += " " + draw(st.sampled_from(_PLACE_NOUNS))
        suffix = draw(st.sampled_from(["", " 2", " B", " WT-3"]))
        out[machine] = word + suffix
    if out["Deburr station"].split()[0] == out["Weld table"].split()[0]:
        out["Weld table"] = "Weld bay"
    return out


def renamed(names: dict[str, str]) -> Scene:
    text = BRACKETS.read_text()
    for old, new in names.items():
        text = text.replace(f'"{old}"', json.dumps(new))
    return cell(json.loads(text))


NEUTRAL = {"Deburr station": "Station A", "Weld table": "Station B"}
TEMPLATES = [
    "Deburr and weld all brackets, then put them on the outfeed pallet.",
    "BR-1 to BR-4: bevel, weld -> Outfeed pallet",
    "Weld BR-2 and put it on the outfeed pallet.",
    "bevel BR-1, weld it, then outfeed pallet",
    "Chamfer BR-3, weld it and put it on the outfeed pallet. Leave BR-1 and BR-2 alone.",
    "BR-4 needs a bevel and a weld, then it goes to the outfeed pallet.",
]


@settings(max_examples=40, deadline=None)
@given(process_word_names(), st.sampled_from(TEMPLATES))
def test_names_made_of_process_words_read_the_instruction_as_neutral_names_do(
    names: dict[str, str], text: str
) -> None:
    assert reading(renamed(names), text) == reading(renamed(NEUTRAL), text)


def reading(scene: Scene, text: str) -> object:
    """The goals planned, or the readings proposed when the planner is unsure: the same
    for the same instruction whatever the machines are called."""
    try:
        return planned(scene, text)
    except InstructionError as error:
        return ("unsure", [ends(r.goals) for r in error.readings])


# -- hints about what was asked -----------------------------------------------------------


@pytest.mark.parametrize("typed", ["bevel", "Bevel", "beveling", "BR-2", "Weld"])
def test_no_suggestion_repeats_the_word_typed(typed: str) -> None:
    for line in suggestions(cell(), (typed,)):
        near = line.split("did you mean", 1)[1]
        assert f"'{typed}'" not in near and f"'{typed.lower()}'" not in near, line


def test_a_misspelt_word_gets_its_neighbour_and_a_reading_from_the_instructions_own_parts() -> None:
    error = refusal(cell(), "Bevel BR-2 and put it on the outfeed pallte")
    assert error.readings, error
    assert ends(error.readings[0].goals) == {"BR-2": (["bevel"], "Outfeed pallet")}


# -- readings -----------------------------------------------------------------------------


def two_racks() -> Scene:
    return parse_scene(
        {
            "name": "Two racks",
            "robots": [
                {
                    "id": "R1",
                    "devices": ["vacuum_gripper", "handheld_camera", "polishing_tool"],
                    "workspace": ["Infeed tray", "Polish cell", "Left rack", "Right rack"],
                }
            ],
            "machines": [
                {"id": "Infeed tray", "kind": "pallet", "workpieces": ["W1", "W2"]},
                {
                    "id": "Polish cell",
                    "kind": "polishing_table",
                    "operations": ["transport", "polish"],
                    "capacity": 1,
                },
                {"id": "Left rack", "kind": "pallet"},
                {"id": "Right rack", "kind": "pallet"},
            ],
            "workpieces": [{"id": "W1", "type": "cap"}, {"id": "W2", "type": "cap"}],
        }
    )


def test_a_noun_two_machines_share_is_settled_by_the_descriptions_other_words() -> None:
    assert planned(two_racks(), "Polish W1 and put it on the left rack.") == {
        "W1": (["polish"], "Left rack")
    }


def test_a_noun_two_machines_share_alone_becomes_readings_of_both() -> None:
    error = refusal(two_racks(), "Polish W1 and put it on the rack.")
    dests = {ends(r.goals)["W1"][1] for r in error.readings}
    assert dests == {"Left rack", "Right rack"}


def test_every_reading_compiles_and_none_repeats_another() -> None:
    scene = cell()
    readings = propose(scene, "BR-3 gets a weld, then the outfeed pallet; BR-2 needs a chamfer")
    assert readings
    seen = [ends(r.goals) for r in readings]
    assert len(seen) == len({json.dumps(s, sort_keys=True) for s in seen})


def test_the_tolerant_reader_keeps_out_what_is_excepted() -> None:
    (spec, *_) = TolerantReader(cell()).read("Bevel every bracket except BR-3.")
    assert set(ends(spec)) == {"BR-1", "BR-2", "BR-4"}


def test_imr_run_on_an_unsure_instruction_prints_readings_writes_them_and_runs_one(
    tmp_path: Path,
) -> None:
    runner = CliRunner()
    out = tmp_path / "run"
    unsure = runner.invoke(
        app, ["run", str(BRACKETS), "BR-2 needs a weld, then the outfeed pallet pls", "--out",
              str(out)],
    )  # fmt: skip
    assert unsure.exit_code == 1, unsure.output
    assert "did you mean:" in unsure.stderr and "  1. " in unsure.stderr
    first = out / "readings" / "1.goals.json"
    assert first.is_file()
    assert f"imr run {BRACKETS} --goals {first}" in unsure.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["readings"][0]["goals"] == json.loads(first.read_text())
    report = (out / "report.html").read_text()
    assert "Did you mean" in report and "readings/1.goals.json" in report
    chosen = runner.invoke(app, ["run", str(BRACKETS), "--goals", str(first)])
    assert chosen.exit_code == 0, chosen.output
    assert "goal reached" in chosen.stdout


def test_a_request_the_cell_cannot_do_gets_its_reason_and_no_reading() -> None:
    error = refusal(cell(), "Polish BR-1 and put it on the outfeed pallet.")
    assert "polish" in str(error) and error.readings == ()
