"""`imr bench prompt --method M TASK`: the prompts method M sends for a task, stage by
stage, so that a reader can compare them with the paper's."""

from __future__ import annotations

from typing import Annotated

import typer

from imr.bench import load_dataset
from imr.bench.methods import METHODS, get_method
from imr.bench.methods.prompting import method_prompts
from imr.cli.bench import bench_app
from imr.cli.core import friendly, out


@bench_app.command("prompt")
@friendly
def show_prompts(
    task_id: Annotated[str, typer.Argument(help="Task id, e.g. single-01.")],
    method: Annotated[str, typer.Option("--method", help=f"One of: {', '.join(METHODS)}.")] = "imr",
) -> None:
    """Print the first prompt of each stage of a method, filled in for a task."""
    dataset = load_dataset()
    task = dataset.task(task_id)
    chosen = get_method(method)
    stages = method_prompts(chosen, dataset.scene_of(task), task.instruction)
    out.print(f"# {chosen.name} on {task.id}: {len(stages)} stage(s)", markup=False)
    for i, stage in enumerate(stages, start=1):
        for message in stage.messages:
            content = message["content"].rstrip("\n")
            note = (
                f" (takes the {stage.depends_on} stage's answer where it says [filled in ...])"
                if stage.depends_on and "[filled in at run time" in content
                else ""
            )
            out.print(f"\n## stage {i}: {stage.stage}, {message['role']}{note}\n", markup=False)
            out.print(content, markup=False)
