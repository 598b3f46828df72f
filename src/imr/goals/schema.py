"""The JSON Schema of goal specs, made for one scene: its workpiece and machine ids are
enums, and each field offers only the machines that can serve it (destinations take
transports, a process names a machine that hosts some process). As the target of a
model's structured output, it keeps the model from naming what the scene lacks; shown by
`imr schema goals --scene`, it lists what a person may write."""

from __future__ import annotations

import copy
from typing import Any

from imr.goals.models import GoalSpec
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType


def goals_schema(scene: Scene | None = None, for_model: bool = False) -> dict[str, Any]:
    """GoalSpec's schema; with a scene, ids restricted to that scene's.

    `for_model` makes it a structured-output target: a first field for the model's chain
    of thought, and every field of a goal required (null, false or [] where nothing
    applies), so that a model decides each one instead of stopping after the id (a
    grammar-constrained model may end an object as soon as the schema allows), as
    strict structured-output modes also demand."""
    schema = copy.deepcopy(GoalSpec.model_json_schema())
    if for_model:
        schema["properties"] = {
            "reasoning": {
                "type": "string",
                "description": "Step-by-step reasoning, written first.",
            },
            **schema["properties"],
        }
        schema["required"] = ["reasoning", *schema.get("required", [])]
        for model in schema["$defs"].values():
            if "properties" in model:
                model["required"] = list(model["properties"])
    if scene is None:
        return schema
    defs = schema["$defs"]
    workpieces = [w.id for w in scene.workpieces]
    processes = [op.value for op in RESULT_STATE if any(m.hosts(op) for m in scene.machines)]
    hosting = [m.id for m in scene.machines if any(m.hosts(op) for op in RESULT_STATE)]
    takers = [m.id for m in scene.machines if m.hosts(OperationType.TRANSPORT)]
    goal = defs["WorkpieceGoal"]["properties"]
    _restrict(goal["workpiece"], workpieces)
    _restrict(goal["destination"], takers)
    _restrict(goal["onto"], sorted({w.assemble_onto for w in scene.workpieces if w.assemble_onto}))
    process = defs["ProcessGoal"]["properties"]
    process["type"] = {
        "type": "string",
        "enum": processes,
        "description": process["type"].get("description", ""),
    }
    _restrict(process["machine"], hosting)
    defs.pop("OperationType", None)
    return schema


def _restrict(prop: dict[str, Any], values: list[str]) -> None:
    """Put an enum on the string branch of `prop` (a plain string or string-or-null);
    with no values, only null is left."""
    branches = prop.get("anyOf")
    if branches is None:
        prop.pop("minLength", None)
        prop["enum"] = values
        return
    strings = [b for b in branches if b.get("type") == "string"]
    for b in strings:
        b.pop("minLength", None)
        b["enum"] = values
    if not values:
        prop["anyOf"] = [b for b in branches if b.get("type") != "string"]
