"""Scene validation: the bad scenes of tests/data/bad_scenes, defaults, schema, properties.

Each `bad_scenes/NAME.json` has a hand-written `NAME.expected` with the lines
`imr validate tests/data/bad_scenes/NAME.json` must print (see tests/data/README.md).
Here the same lines are checked through the library, without the CLI's `error: ` prefix.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import BaseModel

from imr import examples
from imr.errors import Problem, SceneError
from imr.scene import Scene, check_scene, load_scene, parse_scene
from imr.scene.models import Machine, Robot, Workpiece
from imr.scene.vocabulary import UNLIMITED_BY_DEFAULT, MachineKind
from tests.conftest import DATA

ROOT = DATA.parent.parent
BAD_SCENES = DATA / "bad_scenes"
CASES = sorted(p.name for p in BAD_SCENES.glob("*.json"))
POLISHING = json.loads(examples.example_file("polishing", "scene.json").read_text())


def relative(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def expected_lines(json_file: Path) -> list[str]:
    """The authored `error: FILE: PROBLEM` lines of `json_file`'s `.expected` file."""
    return json_file.with_suffix(".expected").read_text(encoding="utf-8").splitlines()


def expected_problems(json_file: Path) -> list[str]:
    """The expected lines without their `error: FILE: ` prefix."""
    prefix = f"error: {relative(json_file)}: "
    lines = expected_lines(json_file)
    assert all(line.startswith(prefix) for line in lines), f"every line starts with {prefix!r}"
    return [line.removeprefix(prefix) for line in lines]


def minimal_scene() -> dict[str, Any]:
    return {
        "robots": [{"id": "R1", "devices": ["magnetic_gripper"], "workspace": ["P", "B"]}],
        "machines": [
            {"id": "P", "kind": "pallet", "workpieces": ["W1"]},
            {"id": "B", "kind": "conveyor_belt"},
        ],
        "workpieces": [{"id": "W1", "type": "plate"}],
    }


def problems_of(data: Any) -> list[str]:
    try:
        parse_scene(data, "s.json")
    except SceneError as exc:
        return [str(p) for p in exc.problems]
    return []


# -- the data files themselves -----------------------------------------------------------------


def test_there_are_enough_bad_scenes() -> None:
    assert len(CASES) >= 15


def test_every_bad_scene_has_an_expected_file_and_vice_versa() -> None:
    jsons = {p.stem for p in BAD_SCENES.glob("*.json")}
    expected = {p.stem for p in BAD_SCENES.glob("*.expected")}
    assert jsons == expected


@pytest.mark.parametrize("name", CASES)
def test_expected_files_are_well_formed(name: str) -> None:
    problems = expected_problems(BAD_SCENES / name)
    assert problems, "an expected file lists at least one problem"
    assert all(p.strip() == p and p for p in problems)


# -- every bad scene, through the library ------------------------------------------------------


@pytest.mark.parametrize("name", CASES)
def test_bad_scene_problems(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    path = Path("tests/data/bad_scenes") / name
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.source == str(path)
    assert [str(p) for p in info.value.problems] == expected_problems(ROOT / path)
    assert [f"error: {line}" for line in info.value.lines()] == expected_lines(ROOT / path)


def test_scene_error_message_counts_problems() -> None:
    with pytest.raises(SceneError) as info:
        load_scene(BAD_SCENES / "several_problems.json")
    first = str(info.value).splitlines()[0]
    assert first.endswith("several_problems.json: invalid scene (4 problems):")


# -- good scenes -------------------------------------------------------------------------------


def test_bundled_example_loads() -> None:
    scene = load_scene(examples.example_file("polishing", "scene.json"))
    assert [r.id for r in scene.robots] == ["Robot 1", "Robot 2", "Robot 3"]
    assert [m.id for m in scene.machines] == ["Pallet", "Polishing table 1", "Conveyor belt"]
    assert scene.initial_location == {"W1": "Pallet", "W2": "Pallet", "W3": "Pallet"}
    assert scene.machines_by_id["Polishing table 1"].capacity == 2
    assert scene.machines_by_id["Pallet"].capacity is None
    assert check_scene(scene) == []


def test_test_copy_of_the_example_scene_is_valid() -> None:
    assert load_scene(DATA / "polishing_scene.json").robots_by_id.keys() == {
        "Robot 1",
        "Robot 2",
        "Robot 3",
    }


def test_minimal_scene_is_valid() -> None:
    assert problems_of(minimal_scene()) == []


@pytest.mark.parametrize("kind", list(MachineKind))
def test_capacity_default_depends_on_kind(kind: MachineKind) -> None:
    machine = Machine.model_validate({"id": "M", "kind": kind.value})
    unlimited = {MachineKind.PALLET, MachineKind.CONVEYOR_BELT, MachineKind.BIN}
    assert unlimited == UNLIMITED_BY_DEFAULT
    assert machine.capacity == (None if kind in unlimited else 1)


def test_polishing_table_holds_one_when_capacity_is_omitted() -> None:
    data = minimal_scene()
    data["machines"].append({"id": "T", "kind": "polishing_table", "workpieces": ["W2"]})
    data["workpieces"].append({"id": "W2", "type": "plate"})
    assert problems_of(data) == []
    data["workpieces"].append({"id": "W3", "type": "plate", "location": "T"})
    assert problems_of(data) == [
        "machines[2].workpieces: 2 workpieces at the start exceed capacity 1"
    ]


@pytest.mark.parametrize(("given", "stored"), [(None, None), (3, 3), (1, 1)])
def test_explicit_capacity_wins_over_the_default(given: int | None, stored: int | None) -> None:
    machine = Machine.model_validate({"id": "T", "kind": "polishing_table", "capacity": given})
    assert machine.capacity == stored


def test_unlimited_pallet_takes_any_number_of_workpieces() -> None:
    data = minimal_scene()
    data["machines"][0]["workpieces"] = [f"W{i}" for i in range(1, 51)]
    data["workpieces"] = [{"id": f"W{i}", "type": "plate"} for i in range(1, 51)]
    assert problems_of(data) == []


def test_location_alone_places_a_workpiece() -> None:
    data = minimal_scene()
    data["workpieces"].append({"id": "W2", "type": "plate", "location": "B"})
    scene = parse_scene(data)
    assert scene.initial_location == {"W1": "P", "W2": "B"}


def test_ids_are_stripped() -> None:
    data = minimal_scene()
    data["robots"][0]["workspace"] = [" P", "B "]
    assert parse_scene(data).robots[0].workspace == ["P", "B"]


@pytest.mark.parametrize(
    ("where", "path", "model"),
    [
        ([], "colour", Scene),
        (["robots", 0], "robots[0].colour", Robot),
        (["machines", 1], "machines[1].colour", Machine),
        (["workpieces", 0], "workpieces[0].colour", Workpiece),
    ],
)
def test_unknown_fields_are_rejected_at_every_level(
    where: list[Any], path: str, model: type[BaseModel]
) -> None:
    data = minimal_scene()
    target: Any = data
    for key in where:
        target = target[key]
    target["colour"] = "red"
    valid = ", ".join(model.model_fields)
    assert problems_of(data) == [f"{path}: unknown field (valid fields: {valid})"]


@pytest.mark.parametrize(
    ("where", "typo", "meant"),
    [
        ([], "robot", "robots"),
        (["robots", 0], "device", "devices"),
        (["machines", 1], "capasity", "capacity"),
    ],
)
def test_unknown_fields_suggest_the_closest_name(where: list[Any], typo: str, meant: str) -> None:
    data = minimal_scene()
    target: Any = data
    for key in where:
        target = target[key]
    target[typo] = target.pop(meant, 1)
    problems = problems_of(data)
    assert any(p.endswith(f"{typo}: unknown field; did you mean {meant!r}?") for p in problems)


def test_scenes_are_immutable() -> None:
    scene = parse_scene(minimal_scene())
    with pytest.raises(ValueError, match="frozen"):
        scene.robots[0].id = "R2"  # type: ignore[misc]


def test_round_trip_through_json_keeps_the_scene() -> None:
    scene = load_scene(examples.example_file("polishing", "scene.json"))
    assert parse_scene(scene.model_dump(mode="json")) == scene


# -- JSON Schema -------------------------------------------------------------------------------


def _objects(schema: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    found = [("Scene", schema)]
    found += [(name, d) for name, d in schema.get("$defs", {}).items() if "properties" in d]
    return found


def test_schema_forbids_additional_properties_everywhere() -> None:
    schema = Scene.model_json_schema()
    objects = dict(_objects(schema))
    assert {"Scene", "Robot", "Machine", "Workpiece"} <= objects.keys()
    for name, obj in objects.items():
        assert obj.get("additionalProperties") is False, name


def test_schema_names_required_fields_and_kinds() -> None:
    schema = Scene.model_json_schema()
    assert set(schema["required"]) == {"robots", "machines"}
    assert schema["properties"]["robots"]["minItems"] == 1
    defs = schema["$defs"]
    assert set(defs["Machine"]["required"]) == {"id", "kind"}
    assert set(defs["MachineKind"]["enum"]) == {k.value for k in MachineKind}
    assert defs["Machine"]["properties"]["capacity"]["anyOf"][0]["minimum"] == 1


# -- properties --------------------------------------------------------------------------------

_SECTIONS = ("robots", "machines", "workpieces")
_ENTITIES = [(s, i) for s in _SECTIONS for i in range(len(POLISHING[s]))]


@settings(max_examples=60, deadline=None)
@given(
    pair=st.lists(st.sampled_from(_ENTITIES), min_size=2, max_size=2, unique=True),
    padded=st.booleans(),
)
def test_copying_an_id_always_reports_the_later_copy(
    pair: list[tuple[str, int]], padded: bool
) -> None:
    """Give entity `dst` the id of `src` (maybe with spaces around it, which ids shed): the
    copy later in the document is reported, as a duplicate in its own section or as a clash
    with the earlier section, exactly once, whatever else breaks."""
    (src_section, src_index), (dst_section, dst_index) = pair
    data = copy.deepcopy(POLISHING)
    ident = data[src_section][src_index]["id"]
    data[dst_section][dst_index]["id"] = f"  {ident} " if padded else ident

    def order(entity: tuple[str, int]) -> tuple[int, int]:
        return _SECTIONS.index(entity[0]), entity[1]

    first, later = sorted(pair, key=order)
    if first[0] == later[0]:
        expected = Problem(f"{later[0]}[{later[1]}].id", f"duplicate id {ident!r}")
    else:
        expected = Problem(
            f"{later[0]}[{later[1]}].id",
            f"id {ident!r} is already used by {first[0]}[{first[1]}]",
        )
    with pytest.raises(SceneError) as info:
        parse_scene(data)
    problems = info.value.problems
    assert expected in problems
    id_problems = [p for p in problems if p.path.endswith(".id")]
    assert id_problems == [expected]


@settings(max_examples=30, deadline=None)
@given(
    robot=st.integers(0, 2),
    machine=st.sampled_from(["Pallet", "Polishing table 1", "Conveyor belt"]),
    typo=st.text(alphabet="xyz ", min_size=1, max_size=3),
)
def test_any_misspelt_workspace_entry_is_reported_where_it_is(
    robot: int, machine: str, typo: str
) -> None:
    data = copy.deepcopy(POLISHING)
    bad = machine + typo.rstrip() if typo.strip() else machine + "x"
    data["robots"][robot]["workspace"].append(bad)
    index = len(data["robots"][robot]["workspace"]) - 1
    assert problems_of(data) == [f"robots[{robot}].workspace[{index}]: unknown machine {bad!r}"]
