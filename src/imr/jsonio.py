"""Reading JSON files into pydantic models with located, one-line problems.

Shared by every input model (scene, plan, later bench tasks) so that all of them report
errors the same way: `machines[2].capacity: Input should be greater than 0`.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypeVar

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


def problems_from_validation(exc: ValidationError) -> list[Problem]:
    """One problem per pydantic error, with messages that read well on their own."""
    problems = []
    for err in exc.errors(include_url=False):
        loc = [p for p in err["loc"] if not (isinstance(p, str) and p.startswith("function-"))]
        message = err["msg"]
        if err["type"] == "extra_forbidden":
            message = "unknown field (remove it or check its spelling)"
        elif err["type"] == "missing":
            message = "required field is missing"
        elif message.startswith("Value error, "):
            message = message.removeprefix("Value error, ")
        problems.append(Problem(json_path(loc), message))
    return problems


def read_json(path: Path, error: type[InputError]) -> Any:
    """Read a JSON document, turning I/O and syntax errors into `error`."""
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise error(source, [Problem("", f"cannot read file ({exc.strerror or exc})")]) from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno} column {exc.colno}"
        raise error(source, [Problem("", f"not valid JSON at {where}: {exc.msg}")]) from None


def parse_model(model: type[M], data: Any, source: str, error: type[InputError]) -> M:
    """Validate already-decoded JSON against `model`, raising `error` with every problem."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise error(source, problems_from_validation(exc)) from None
