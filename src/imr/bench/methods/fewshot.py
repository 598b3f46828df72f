"""The few-shot examples of the baselines that learn from examples (SMART-LLM, LaMMA-P).

Each is a small cell of its own in imr's scene format (`fewshot/<name>.json`), written for
these prompts and never taken from IMR-Bench: an instruction, the scene, the correct
operations, allocation and execution order, and the reasoning each stage would write.
The tests check that every example is a valid plan and an optimal, feasible order.
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path

from pydantic import Field

from imr.errors import InputError
from imr.jsonio import parse_model, read_json
from imr.plan.models import Allocation, Operation
from imr.scene import Scene, parse_scene
from imr.scene.models import Id, Strict


class FewShotError(InputError):
    kind = "few-shot example"


class Reasoning(Strict):
    decompose: str = Field(description="SMART-LLM decomposition: operations and order.")
    allocate: str = Field(description="SMART-LLM allocation given the robots' skills.")
    decompose_allocate: str = Field(description="LaMMA-P: operations with their robots.")
    order: str = Field(description="LaMMA-P: the execution order.")


class FewShotExample(Strict):
    name: Id
    instruction: str
    scene: Scene
    operations: list[Operation] = Field(min_length=1)
    allocations: list[Allocation]
    order: list[list[Id]] = Field(min_length=1)
    reasoning: Reasoning


def fewshot_dir() -> Path:
    return Path(str(resources.files("imr.bench.methods") / "fewshot"))


@cache
def load_fewshot() -> tuple[FewShotExample, ...]:
    examples = []
    for path in sorted(fewshot_dir().glob("*.json")):
        data = read_json(path, FewShotError)
        data["scene"] = parse_scene(data.get("scene"), f"{path}: scene").model_dump(mode="json")
        examples.append(parse_model(FewShotExample, data, str(path), FewShotError))
    return tuple(examples)
