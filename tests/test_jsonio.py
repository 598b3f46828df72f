"""imr.jsonio and the error types: located, one-line problems for every input model."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from imr.errors import InputError, PlanError, Problem, SceneError
from imr.jsonio import json_path, parse_model, problems_from_validation, read_json


class Part(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str
    count: int = Field(default=1, ge=1)

    @model_validator(mode="after")
    def _not_zero_named(self) -> Part:
        if self.name == "zero":
            raise ValueError("a part cannot be called zero")
        return self


class Box(BaseModel):
    model_config = ConfigDict(extra="forbid")

    parts: list[Part]
    labels: dict[str, int] = Field(default_factory=dict)


def problems(data: object) -> list[str]:
    with pytest.raises(ValidationError) as info:
        Box.model_validate(data)
    return [str(p) for p in problems_from_validation(info.value)]


@pytest.mark.parametrize(
    ("loc", "text"),
    [
        ((), ""),
        (("robots",), "robots"),
        (("robots", 0, "devices", 1), "robots[0].devices[1]"),
        ((0, "id"), "[0].id"),
        (("points", "Photo_Point", 2), "points.Photo_Point[2]"),
    ],
)
def test_json_path(loc: tuple[int | str, ...], text: str) -> None:
    assert json_path(loc) == text


@given(st.lists(st.one_of(st.integers(0, 99), st.from_regex(r"[a-z_]{1,8}", fullmatch=True))))
def test_json_path_keeps_every_part_in_order(loc: list[int | str]) -> None:
    text = json_path(loc)
    rebuilt = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc).lstrip(".")
    assert text == rebuilt


def test_unknown_and_missing_fields_read_well() -> None:
    assert problems({"parts": [{"nam": "a"}]}) == [
        "parts[0].name: required field is missing",
        "parts[0].nam: unknown field (remove it or check its spelling)",
    ]


def test_value_errors_lose_their_prefix_and_sit_on_the_model() -> None:
    assert problems({"parts": [{"name": "a"}, {"name": "zero"}]}) == [
        "parts[1]: a part cannot be called zero"
    ]


def test_constraint_and_type_messages_are_pydantics() -> None:
    assert problems({"parts": [{"name": "a", "count": 0}], "labels": {"x": "many"}}) == [
        "parts[0].count: Input should be greater than or equal to 1",
        "labels.x: Input should be a valid integer, unable to parse string as an integer",
    ]


def test_every_problem_is_reported_not_just_the_first() -> None:
    found = problems({"parts": [{"name": "zero"}, {}, {"name": "b", "count": -1}], "x": 1})
    assert [p.split(":")[0] for p in found] == [
        "parts[0]",
        "parts[1].name",
        "parts[2].count",
        "x",
    ]


def test_parse_model_raises_the_given_error_with_the_source() -> None:
    with pytest.raises(PlanError) as info:
        parse_model(Box, {"parts": "no"}, "box.json", PlanError)
    assert info.value.source == "box.json"
    assert info.value.lines() == ["box.json: parts: Input should be a valid list"]
    assert (
        str(info.value)
        == "box.json: invalid plan (1 problem):\n  parts: Input should be a valid list"
    )


def test_parse_model_returns_the_model() -> None:
    box = parse_model(Box, {"parts": [{"name": "a"}]}, "box.json", SceneError)
    assert box.parts[0].count == 1


def test_read_json_reads_a_document(tmp_path: Path) -> None:
    path = tmp_path / "ok.json"
    path.write_text('{"a": [1, 2.5, "ü"]}', encoding="utf-8")
    assert read_json(path, SceneError) == {"a": [1, 2.5, "ü"]}


def test_read_json_locates_syntax_errors(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text('{\n  "a": 1\n  "b": 2\n}\n')
    with pytest.raises(SceneError) as info:
        read_json(path, SceneError)
    assert info.value.problems == (
        Problem("", "not valid JSON at line 3 column 3: Expecting ',' delimiter"),
    )
    assert info.value.lines() == [
        f"{path}: not valid JSON at line 3 column 3: Expecting ',' delimiter"
    ]


@pytest.mark.parametrize(("text", "where"), [("", "line 1 column 1"), ("   \n", "line 2 column 1")])
def test_read_json_on_an_empty_file(tmp_path: Path, text: str, where: str) -> None:
    path = tmp_path / "empty.json"
    path.write_text(text)
    with pytest.raises(SceneError) as info:
        read_json(path, SceneError)
    assert [str(p) for p in info.value.problems] == [f"not valid JSON at {where}: Expecting value"]


def test_read_json_on_a_missing_file_or_a_folder(tmp_path: Path) -> None:
    with pytest.raises(PlanError) as info:
        read_json(tmp_path / "nope.json", PlanError)
    assert [str(p) for p in info.value.problems] == ["cannot read file (No such file or directory)"]
    with pytest.raises(PlanError) as info:
        read_json(tmp_path, PlanError)
    assert [str(p) for p in info.value.problems] == ["cannot read file (Is a directory)"]


def test_read_json_tolerates_a_byte_order_mark(tmp_path: Path) -> None:
    """Editors on Windows often save UTF-8 with a BOM; it is not a mistake worth failing."""
    path = tmp_path / "bom.json"
    path.write_bytes(b'\xef\xbb\xbf{"a": 1}')
    assert read_json(path, SceneError) == {"a": 1}


def test_read_json_on_a_file_that_is_not_utf8(tmp_path: Path) -> None:
    """A file in another encoding is an input error, not a traceback."""
    path = tmp_path / "latin1.json"
    path.write_bytes('{"type": "gewälzt"}'.encode("latin-1"))
    with pytest.raises(SceneError) as info:
        read_json(path, SceneError)
    assert [str(p) for p in info.value.problems] == [
        "cannot read file ('utf-8' codec can't decode byte 0xe4 in position 13: "
        "invalid continuation byte)"
    ]


def test_read_json_on_absurdly_deep_nesting(tmp_path: Path) -> None:
    """json.loads raises RecursionError on absurd nesting; the user gets an input error."""
    path = tmp_path / "deep.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(SceneError):
        read_json(path, SceneError)


def test_problem_without_a_path_is_just_the_message() -> None:
    assert str(Problem("", "the file is empty")) == "the file is empty"
    assert str(Problem("a[0]", "bad")) == "a[0]: bad"


def test_input_error_counts_and_indents() -> None:
    err = InputError("f.json", [Problem("a", "x"), Problem("b", "y")])
    assert str(err) == "f.json: invalid input (2 problems):\n  a: x\n  b: y"
    assert err.lines() == ["f.json: a: x", "f.json: b: y"]
    assert issubclass(SceneError, InputError)
    assert issubclass(PlanError, InputError)
