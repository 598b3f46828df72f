"""Reading JSON files into pydantic models with located, one-line problems.

Shared by every input model (scene, plan, later bench tasks) so that all of them report
errors the same way: `machines[2].capacity: Input should be greater than 0`.
"""

from __future__ import annotations

import difflib
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypeVar, get_args, get_origin

from pydantic import BaseModel, ValidationError

from imr.errors import InputError, Problem

M = TypeVar("M", bound=BaseModel)


def json_path(loc: Sequence[int | str]) -> str:
    """Render a pydantic location tuple as `robots[0].devices[1]`."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


_JSON_TYPES = {dict: "an object", list: "a list", str: "a string", bool: "a boolean"}


def _model_at(model: type[BaseModel] | None, loc: Sequence[int | str]) -> type[BaseModel] | None:
    """The model class that validates the object at `loc` below `model`, when it is one."""
    current: Any = model
    for part in loc:
        if isinstance(current, type) and issubclass(current, BaseModel) and isinstance(part, str):
            field = current.model_fields.get(part)
            current = field.annotation if field is not None else None
        while get_origin(current) is not None:  # list[X], dict[str, X], X | None
            args = [a for a in get_args(current) if a is not type(None)]
            current = args[-1] if args else None
            if (
                isinstance(part, str)
                and isinstance(current, type)
                and issubclass(current, BaseModel)
            ):
                break
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _unknown_field(model: type[BaseModel] | None, loc: Sequence[int | str]) -> str:
    owner = _model_at(model, loc[:-1])
    name = str(loc[-1]) if loc else ""
    if owner is None:
        return "unknown field (remove it or check its spelling)"
    close = difflib.get_close_matches(name, list(owner.model_fields), n=1)
    if close:
        return f"unknown field; did you mean {close[0]!r}?"
    return f"unknown field (valid fields: {', '.join(owner.model_fields)})"


def _message(err: Any, loc: Sequence[int | str], model: type[BaseModel] | None) -> str:
    kind, message = err["type"], err["msg"]
    if kind == "extra_forbidden":
        return _unknown_field(model, loc)
    if kind == "missing":
        return "required field is missing"
    if kind == "enum":
        return f"unknown value {err['input']!r}; use one of {err['ctx']['expected']}"
    if kind == "too_short" and err.get("ctx", {}).get("field_type") == "List":
        return f"needs at least {err['ctx']['min_length']} entry, found none"
    if kind in ("model_type", "dict_type"):
        got = _JSON_TYPES.get(
            type(err["input"]), "a number" if err["input"] is not None else "null"
        )
        return f"expected a JSON object, got {got}"
    return str(message).removeprefix("Value error, ")


def problems_from_validation(
    exc: ValidationError, model: type[BaseModel] | None = None
) -> list[Problem]:
    """One problem per pydantic error, with messages that read well on their own."""
    problems = []
    for err in exc.errors(include_url=False):
        loc = [p for p in err["loc"] if not (isinstance(p, str) and p.startswith("function-"))]
        problems.append(Problem(json_path(loc), _message(err, loc, model)))
    return problems


def read_json(path: Path, error: type[InputError]) -> Any:
    """Read a JSON document, turning I/O and syntax errors into `error`."""
    source = str(path)
    try:
        text = path.read_bytes().decode("utf-8-sig")  # tolerate a byte-order mark
    except OSError as exc:
        raise error(source, [Problem("", f"cannot read file ({exc.strerror or exc})")]) from None
    except UnicodeDecodeError as exc:
        raise error(source, [Problem("", f"cannot read file ({exc})")]) from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno} column {exc.colno}"
        raise error(source, [Problem("", f"not valid JSON at {where}: {exc.msg}")]) from None
    except RecursionError:
        raise error(source, [Problem("", "JSON is nested too deeply")]) from None
    except ValueError as exc:  # an integer with thousands of digits
        raise error(source, [Problem("", f"not usable JSON: {exc}")]) from None


def parse_model(model: type[M], data: Any, source: str, error: type[InputError]) -> M:
    """Validate already-decoded JSON against `model`, raising `error` with every problem."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise error(source, problems_from_validation(exc, model)) from None
