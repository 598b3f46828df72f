"""The runner and its scores on a mini dataset (the paper's example, ground truth by hand):
the oracle scores 1 everywhere, and each kind of mistake lowers the metric it should."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from imr.bench.dataset import Dataset, load_dataset
from imr.bench.methods import get_method
from imr.bench.methods.base import MethodRun
from imr.bench.report import PAPER_TABLE_I, markdown_table, sr_chart, usage_table
from imr.bench.runner import run_bench, score
from imr.cli import app
from imr.execution import execute
from imr.graph import build_graph
from imr.graph.schedule_graph import orient
from imr.graph.schedules import Schedule, Slot
from tests.conftest import DATA, ROOT

MINI = DATA / "bench"


@pytest.fixture(scope="module")
def mini() -> Dataset:
    return load_dataset(MINI)


def test_the_oracle_scores_one_on_every_metric(mini: Dataset) -> None:
    records = run_bench(mini, ["oracle"], mini.tasks, None)
    assert [r.tier for r in records] == ["simple", "single", "complex"]
    for record in records:
        assert (record.oc, record.se, record.exe, record.gcr, record.sr) == (1, 1, 1, 1, 1)
        assert record.reason is None and record.side_effects == []
    assert [r.makespan for r in records] == [6, 4, 7]


def oracle_run(mini: Dataset) -> MethodRun:
    task = mini.tasks[0]
    return get_method("oracle").run(task, mini.scene_of(task), None)


def test_removing_an_operation_lowers_oc_and_zeroes_se(mini: Dataset) -> None:
    run = oracle_run(mini)
    assert run.plan is not None
    run.plan = run.plan.model_copy(update={"operations": run.plan.operations[:-1]})
    record = score("oracle", mini.tasks[0], run, {}, 0.0)
    assert record.oc == 8 / 9 and record.se == 0.0 and record.sr == 0.0
    assert record.reason is not None and record.reason.startswith("OC 0.89: missing")


def test_a_worse_schedule_lowers_se(mini: Dataset) -> None:
    run = oracle_run(mini)
    run.makespan = 7  # (9 - 7) / (9 - 6)
    record = score("oracle", mini.tasks[0], run, {}, 0.0)
    assert record.oc == 1.0 and record.se == pytest.approx(2 / 3) and record.sr == 0.0
    assert record.reason == "SE 0.67: makespan 7 where 6 is optimal"


def test_an_infeasible_schedule_scores_se_zero(mini: Dataset) -> None:
    run = oracle_run(mini)
    run.feasible = False
    assert score("oracle", mini.tasks[0], run, {}, 0.0).se == 0.0


def test_a_program_with_a_failing_step_has_exe_zero_and_gcr_below_one(mini: Dataset) -> None:
    task = mini.tasks[0]
    scene = mini.scene_of(task)
    graph = build_graph(scene, task.ground_truth.plan)
    order = ["O1", "O4", "O2", "O5", "O3", "O7", "O6", "O8", "O9"]
    starts = {"O1": 0, "O4": 1, "O2": 1, "O5": 2, "O3": 2, "O7": 3, "O6": 3, "O8": 4, "O9": 5}
    robot = {a.operation: a.robot for a in task.ground_truth.allocations}
    f = orient(graph, Schedule.of([Slot(o, starts[o], starts[o] + 1, robot[o]) for o in order]))
    program = (ROOT / "src/imr/examples/polishing/program.py").read_text()
    # The last unload calls the polishing function, which fails at its first skill after
    # everything but W3's unload is done.
    last = "def operation9(operation_type, workpiece, machine_1, machine_2, robot):\n"
    broken = program.replace(last + "    transport_2(workpiece, machine_1, machine_2, robot)",
                             last + "    polish_1(workpiece, machine_1, robot)")  # fmt: skip
    assert broken != program
    run = oracle_run(mini)
    run.execution = execute(scene, f, broken)
    record = score("oracle", task, run, {}, 0.0)
    assert run.execution.error is not None and run.execution.error.operation == "O9"
    assert record.exe == 0.0 and record.gcr == pytest.approx(5 / 6) and record.sr == 0.0
    assert record.reason == "GCR 0.83: missing ['W3 at Conveyor belt']"


def test_a_crashing_method_is_a_scored_row(mini: Dataset, monkeypatch: pytest.MonkeyPatch) -> None:
    from imr.bench.methods.oracle import OracleMethod

    def explode(*args: object) -> MethodRun:
        raise RuntimeError("boom")

    monkeypatch.setattr(OracleMethod, "run", explode)
    [record] = run_bench(mini, ["oracle"], [mini.task("mini-01")], None)
    assert record.sr == 0.0 and record.reason == "internal: RuntimeError: boom"


def test_methods_that_need_a_model_say_so(mini: Dataset) -> None:
    from imr.errors import ModelError

    with pytest.raises(ModelError, match="method 'imr' needs a model"):
        run_bench(mini, ["imr"], mini.tasks, None)


def test_the_table_has_the_papers_layout_and_figures(mini: Dataset, tmp_path: Path) -> None:
    records = run_bench(mini, ["oracle"], [mini.task("mini-01")], None)
    table = markdown_table(records, PAPER_TABLE_I)
    lines = table.splitlines()
    assert lines[0].startswith(
        "| method | Single Robot OC | SE | Exe | GCR | SR | Simple Multi-Robot OC"
    )
    assert (
        "| **oracle** (ours) | - | - | - | - | - | 1.00 | 1.00 | 1.00 | 1.00 | 1.00 | - |" in table
    )
    assert "| IMR-LLM (GPT-4o) (paper's figures) | 1.00 | 1.00 | 0.90 | 0.98 | 0.90 |" in table
    chart = sr_chart(records, tmp_path / "sr.png")
    assert chart.read_bytes()[:4] == b"\x89PNG"


def test_the_cli_lists_shows_and_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import imr.bench.dataset as dataset_module

    monkeypatch.setattr(dataset_module, "data_dir", lambda: MINI)
    runner = CliRunner()
    listed = runner.invoke(app, ["bench", "list"])
    assert listed.exit_code == 0 and "mini-01" in listed.stdout
    shown = runner.invoke(app, ["bench", "show", "mini-01"])
    assert (
        "optimal makespan: 6" in shown.stdout
        and "O2: polish W1 Polishing table 1 by Robot 2" in shown.stdout
    )
    missing = runner.invoke(app, ["bench", "show", "nope"])
    assert missing.exit_code == 1 and "unknown benchmark task 'nope'" in missing.stderr
    done = runner.invoke(app, ["bench", "--method", "oracle", "--out", str(tmp_path)])
    assert done.exit_code == 0, done.stderr
    records = [json.loads(line) for line in (tmp_path / "records.jsonl").read_text().splitlines()]
    assert (
        records[0]["sr"] == 1.0
        and (tmp_path / "table.md").exists()
        and (tmp_path / "sr.png").exists()
    )


def test_generator_swaps_the_programs_of_imrs_pipeline_methods_only() -> None:
    from imr.bench.methods.pipelines import PipelineMethod
    from imr.errors import UnknownNameError

    imr = get_method("imr", "tree")
    assert isinstance(imr, PipelineMethod) and imr.generator == "tree" and imr.uses_llm
    symbolic = get_method("symbolic", "llm")
    assert isinstance(symbolic, PipelineMethod) and symbolic.uses_llm  # now it needs a model
    assert get_method("oracle", "tree").name == "oracle"
    with pytest.raises(UnknownNameError, match="tree"):
        get_method("imr", "trees")


def test_the_usage_table_sums_calls_tokens_and_time_per_tier(mini: Dataset) -> None:
    [record] = run_bench(mini, ["oracle"], [mini.task("mini-01")], None)
    first = {"llm_calls": 3, "llm_cached": 1, "tokens": 900, "wall_time": 10.0}
    second = {"llm_calls": 2, "tokens": 100, "wall_time": 20.0}
    rows = [record.model_copy(update=first), record.model_copy(update=second)]
    table = usage_table(rows).splitlines()
    assert table[0].startswith("| method | tier | tasks | LLM calls | cached | tokens |")
    assert table[2] == f"| oracle | {record.tier} | 2 | 5 | 1 | 1000 | 30 | 15.0 |"
