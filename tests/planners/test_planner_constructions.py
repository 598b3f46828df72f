"""The construction table: each row's example is read by that row, and the table's order
is what the parser tries (a new construction is one function, one row, one example)."""

from __future__ import annotations

import pytest

from imr.planners.symbolic import SymbolicPlanner
from imr.planners.symbolic.constructions import CONSTRUCTIONS
from imr.planners.symbolic.parse import parse
from imr.planners.symbolic.scenewords import SceneWords
from imr.scene import load_scene
from tests.conftest import DATA

SCENE = load_scene(DATA / "planner" / "cell.json")


@pytest.mark.parametrize("row", CONSTRUCTIONS, ids=[c.name for c in CONSTRUCTIONS])
def test_each_rows_example_is_read_by_that_row_and_plans(row: object) -> None:
    from imr.planners.symbolic.constructions import Construction

    assert isinstance(row, Construction)
    parsed = parse(row.example, SCENE, SceneWords(SCENE))
    assert row.name in parsed.read_by, (row.example, parsed.read_by)
    result = SymbolicPlanner().plan(SCENE, row.example)
    assert result.goals is not None and result.plan.operations


def test_every_row_says_why_it_stands_where_it_stands_and_names_are_unique() -> None:
    names = [c.name for c in CONSTRUCTIONS]
    assert len(set(names)) == len(names)
    assert all(c.why and c.example and c.read.__doc__ for c in CONSTRUCTIONS)
    assert names[-1] == "verb clause"  # the one that refuses comes last


def test_a_sentence_with_no_construction_that_reads_it_is_refused_at_its_words() -> None:
    from imr.errors import InstructionError

    with pytest.raises(InstructionError, match="cannot understand 'Frobnicate'"):
        parse("Frobnicate W1.", SCENE, SceneWords(SCENE))
