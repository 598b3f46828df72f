"""The paper's baselines and ablations as bench methods, end to end against the scripted
local OpenAI-compatible server, on one task of each tier of the mini dataset:

- mini-02 (single): one robot bevels W1 and moves W2 (already beveled) to the belt; 4
  operations, all sequential: TS(F_GT) = 4 = |O_GT|, so SE is 1 for makespan 4, else 0.
- mini-01 (simple): the paper's polishing example; 9 operations, TS(F_GT) = 6, so
  SE = (9 - TS) / (9 - 6).
- mini-03 (complex): four robots, two one-place machines; 12 operations, TS(F_GT) = 7, so
  SE = (12 - TS) / (12 - 7).

Each case (one method on one task) talks to the server under its own model name; the
server answers each stage of it from the case's table (right answers, or the wrong ones the
case names), and program stages with the correct program for whatever operations the
prompt lists (imr's deterministic generator) unless the case spoils it. All cases run once,
with a response cache; one per method is then replayed offline. Every expected metric is
computed by hand in the comment above its case.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from importlib import resources
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from imr.bench.dataset import Dataset, load_dataset
from imr.bench.methods import get_method
from imr.bench.methods.fewshot import load_fewshot
from imr.bench.methods.prompting import method_prompts
from imr.bench.methods.staged import order_schedule, order_starts, with_timing
from imr.bench.runner import TaskRecord, run_one
from imr.cli import app
from imr.graph import build_graph
from imr.graph.checker import check_schedule
from imr.llm import LLMConfig
from imr.plan.models import Operation, TaskPlan
from imr.plan.validate import check_plan
from imr.process_tree import default_tree
from imr.programs import generate_program, render_program
from imr.programs.llm_generator import first_messages, operations_listing
from imr.solvers import SolverOptions, solve
from tests.conftest import DATA
from tests.llm_server import ScriptedLLM, serve

MINI = DATA / "bench"
DATASET: Dataset = load_dataset(MINI)
TREE = default_tree()
SINGLE, SIMPLE, COMPLEX = "mini-02", "mini-01", "mini-03"
TASKS = [SINGLE, SIMPLE, COMPLEX]
ALL = ["imr", "smart-llm", "lamma-s", "lamma-o", "lip-o", "imr-order", "imr-dependency",
       "imr-no-tree"]  # fmt: skip


def _first_line(package: str, name: str) -> str:
    text = (resources.files(package) / "prompts" / f"{name}.md").read_text(encoding="utf-8")
    return text.splitlines()[0]


#: Stage -> the first line of its system prompt (how the server tells stages apart).
STAGES = {
    "plan": _first_line("imr.planners", "imr_system"),
    "program": _first_line("imr.programs", "system"),
    **{
        name: _first_line("imr.bench.methods", f"{name}_system")
        for name in ("smart_llm_decompose", "smart_llm_allocate", "lamma_decompose",
                     "lamma_sequence", "lip_decompose", "lip_dependencies", "imr_order",
                     "imr_dependency")
    },
}  # fmt: skip
assert len(set(STAGES.values())) == len(STAGES)

# --- answers, built from a plan -----------------------------------------------------------


def gt(task: str) -> TaskPlan:
    return DATASET.task(task).ground_truth.plan


def ops(plan: TaskPlan) -> list[dict[str, Any]]:
    return [op.model_dump(mode="json", exclude_defaults=True) for op in plan.operations]


def allocations(plan: TaskPlan) -> list[dict[str, str]]:
    return [a.model_dump(mode="json") for a in plan.allocations]


def answer(**fields: Any) -> str:
    return json.dumps({"reasoning": "Step by step: ...", **fields})


def chains(plan: TaskPlan) -> dict[str, list[str]]:
    """Each operation after the one before it on its workpiece."""
    after: dict[str, list[str]] = {op.id: [] for op in plan.operations}
    for p in plan.precedence:
        for a, b in zip(p.operations, p.operations[1:], strict=False):
            after[b].append(a)
    return after


def dependencies(after: dict[str, list[str]]) -> str:
    return answer(dependencies=[{"operation": o, "after": a} for o, a in after.items()])


def with_extra(after: dict[str, list[str]], *pairs: tuple[str, str]) -> dict[str, list[str]]:
    out = {k: list(v) for k, v in after.items()}
    for op, before in pairs:
        out[op].append(before)
    return out


#: Optimal orders, by hand (see each task's notes): 4, 6 and 7 steps.
ORDER = {
    SINGLE: [["O1"], ["O2"], ["O3"], ["O4"]],
    SIMPLE: [["O1"], ["O2", "O4"], ["O3", "O5"], ["O6", "O7"], ["O8"], ["O9"]],
    COMPLEX: [["O1"], ["O2", "O4"], ["O3", "O5"], ["O6", "O7"], ["O8", "O10"], ["O9", "O11"],
              ["O12"]],
}  # fmt: skip
#: LiP-LLM's graph: each workpiece's sequence, exclusive machines, capacity.
LIP_DEPS = {
    SINGLE: chains(gt(SINGLE)),
    SIMPLE: with_extra(chains(gt(SIMPLE)), ("O7", "O3"), ("O5", "O2"), ("O8", "O5")),
    COMPLEX: with_extra(chains(gt(COMPLEX)), ("O7", "O3"), ("O10", "O6"), ("O8", "O2"),
                        ("O11", "O5")),
}  # fmt: skip
#: The ablation's graph must also serialize each robot's operations.
IMR_DEPS = {
    SINGLE: with_extra(chains(gt(SINGLE)), ("O4", "O3")),
    SIMPLE: with_extra(LIP_DEPS[SIMPLE], ("O4", "O1"), ("O7", "O4"), ("O6", "O3"), ("O9", "O6")),
    COMPLEX: with_extra(LIP_DEPS[COMPLEX], ("O4", "O1"), ("O7", "O4"), ("O10", "O7"),
                        ("O6", "O3"), ("O9", "O6"), ("O12", "O9")),
}  # fmt: skip


def correct(task: str) -> dict[str, str]:
    """The right answer of every planning stage for `task`."""
    plan = gt(task)
    return {
        "plan": answer(operations=ops(plan), allocations=allocations(plan),
                       precedence=[p.model_dump(mode="json") for p in plan.precedence]),
        "smart_llm_decompose": answer(operations=ops(plan), order=ORDER[task]),
        "smart_llm_allocate": answer(allocations=allocations(plan)),
        "lamma_decompose": answer(operations=ops(plan), allocations=allocations(plan)),
        "lamma_sequence": answer(order=ORDER[task]),
        "lip_decompose": answer(operations=ops(plan)),
        "lip_dependencies": dependencies(LIP_DEPS[task]),
        "imr_order": answer(order=ORDER[task]),
        "imr_dependency": dependencies(IMR_DEPS[task]),
    }  # fmt: skip


# --- the scripted server ------------------------------------------------------------------

_LISTED = re.compile(r"^\d+\. (\S+): .* -> operation\d+\((.*)\)$", re.MULTILINE)


def program_for(user: str) -> str:
    """imr's deterministic program for the operations a program prompt lists."""
    scene = next(s for s in DATASET.scenes.values() if f'"name":"{s.name}"' in user)
    operations, robots = [], {}
    for oid, args in _LISTED.findall(user):
        # JSON, not ast: ast is not thread-safe in CPython 3.11 and this is the server's thread
        kind, workpiece, m1, m2, robot = json.loads(f"[{args}]".replace("None", "null"))
        operations.append(Operation(id=oid, type=kind.lower(), workpiece=workpiece,
                                    machine_1=m1, machine_2=m2))  # fmt: skip
        robots[oid] = robot
    plan = TaskPlan(operations=operations)
    return render_program(generate_program(scene, plan, robots, TREE))


Transform = Callable[[str], str]


@dataclass(frozen=True)
class Case:
    """One method on one task, with the answers its prompts get and the hand-computed
    (OC, SE, Exe, GCR, SR) they must score."""

    method: str
    task: str
    expect: tuple[float, float, float, float, float]
    answers: dict[str, str | list[str]] = field(default_factory=dict)  # stage -> override
    programs: tuple[Transform, ...] = ()  # per program answer: how to spoil the right one
    reason: str | None = None  # what the record's reason must contain
    violation: str | None = None  # the first broken constraint, exactly
    calls: int | None = None  # model calls the method makes

    @property
    def name(self) -> str:
        return f"{self.method}/{self.task}"


class Answers:
    """Replies to one case's requests: planning stages from its table (a list holds an
    answer and the repairs after it), programs computed and then spoiled as asked."""

    def __init__(self, case: Case) -> None:
        self.table = {**correct(case.task), **case.answers}
        self.programs = case.programs

    def __call__(self, request: dict[str, Any]) -> str:
        messages = request["messages"]
        system, user = messages[0]["content"], messages[1]["content"]
        stage = next(k for k, first in STAGES.items() if system.startswith(first))
        rounds = sum(1 for m in messages if m["role"] == "assistant")
        if stage == "program":
            source = program_for(user)
            if rounds < len(self.programs):
                source = self.programs[rounds](source)
            return f"```python\n{source}```"
        replies = self.table[stage]
        return replies if isinstance(replies, str) else replies[min(rounds, len(replies) - 1)]


class ByModel:
    """The server's one script: each case talks to its own model name."""

    def __init__(self, cases: Sequence[Case]) -> None:
        self.cases = {model(c): Answers(c) for c in cases}

    def __call__(self, request: dict[str, Any]) -> str:
        return self.cases[request["model"]](request)


def model(case: Case) -> str:
    return f"scripted/{case.name}"


def config(case: Case, url: str, cache: Path, offline: bool = False) -> LLMConfig:
    return LLMConfig(model=model(case), base_url=url, backoff=0.01, cache=cache,
                     offline=offline)  # fmt: skip


def _run_case(name: str, url: str, cache: Path, offline: bool) -> TaskRecord:
    case = next(c for c in CASES if c.name == name)
    return run_one(case.method, DATASET.task(case.task), DATASET, config(case, url, cache, offline))


def run_cases(cases: Sequence[Case], url: str, cache: Path, offline: bool) -> list[TaskRecord]:
    """Two at a time, in processes: in threads, CPython 3.11's ast module may fail with
    "AST constructor recursion depth mismatch" when two threads parse at once."""
    with ProcessPoolExecutor(max_workers=2, mp_context=get_context("fork")) as pool:
        futures = [pool.submit(_run_case, c.name, url, cache, offline) for c in cases]
        return [f.result() for f in futures]


def metrics(r: TaskRecord) -> tuple[float, ...]:
    return (r.oc, r.se, r.exe, r.gcr, r.sr)


# --- the few-shot examples and the prompts -------------------------------------------------


def test_fewshot_examples_are_valid_optimal_and_not_from_the_benchmark() -> None:
    examples = load_fewshot()
    assert len(examples) == 2
    bench_scenes = {s.name for s in load_dataset().scenes.values()} | {
        s.name for s in DATASET.scenes.values()
    }
    for e in examples:
        assert e.scene.name not in bench_scenes
        plan = with_timing(e.operations, e.allocations, order_starts(e.order))
        assert check_plan(e.scene, plan) == []
        graph = build_graph(e.scene, plan)
        schedule = order_schedule(plan, e.order)
        assert check_schedule(graph, schedule) == []
        best = solve(graph, "cpsat", SolverOptions(time_limit=10, workers=1))
        assert schedule.makespan == best.makespan


def test_every_method_prints_its_stage_prompts() -> None:
    scene, task = DATASET.scene_of(DATASET.task(SIMPLE)), DATASET.task(SIMPLE)
    stages = {m: [s.stage for s in method_prompts(get_method(m), scene, task.instruction)]
              for m in ALL}  # fmt: skip
    assert stages == {
        "imr": ["plan", "program"],
        "smart-llm": ["decompose", "allocate", "program"],
        "lamma-s": ["decompose", "order", "program"],
        "lamma-o": ["decompose", "order", "program"],
        "lip-o": ["decompose", "dependencies", "program"],
        "imr-order": ["plan", "order", "program"],
        "imr-dependency": ["plan", "dependencies", "program"],
        "imr-no-tree": ["plan", "program"],
    }
    smart = method_prompts(get_method("smart-llm"), scene, task.instruction)
    decompose_user = smart[0].messages[1]["content"]
    assert task.instruction in decompose_user and '"Polishing table 1"' in decompose_user
    assert '"robots"' not in decompose_user.split("Now the new task.")[1]  # no robots yet
    assert all(e.instruction in decompose_user for e in load_fewshot())  # few-shot
    assert "[filled in at run time" in smart[1].messages[1]["content"]
    lip = method_prompts(get_method("lip-o"), scene, task.instruction)
    assert "General rules" in lip[0].messages[0]["content"]
    assert "Example" not in lip[0].messages[1]["content"]  # rules, not examples
    # The program stage's prompt is imr's generator's, with the listing to come.
    plan = gt(SIMPLE)
    printed = lip[2].messages[1]["content"]
    real = first_messages(scene, plan, plan.robot_of, default_tree())[1]["content"]
    listing = operations_listing(plan, plan.robot_of)
    assert re.sub(r"\[filled in at run time: [^]]*\]", lambda _: listing, printed) == real


def test_cli_bench_prompt(monkeypatch: pytest.MonkeyPatch) -> None:
    import imr.bench.dataset as dataset_module

    monkeypatch.setattr(dataset_module, "data_dir", lambda: MINI)
    shown = CliRunner().invoke(app, ["bench", "prompt", "--method", "lamma-s", COMPLEX])
    assert shown.exit_code == 0, shown.stderr
    text = shown.stdout
    assert text.startswith("# lamma-s on mini-03: 3 stage(s)")
    assert "## stage 2: order, user (takes the decompose stage's answer" in text
    assert DATASET.task(COMPLEX).instruction in text
    none = CliRunner().invoke(app, ["bench", "prompt", "--method", "oracle", COMPLEX])
    assert none.exit_code == 1 and "uses no model" in none.stderr


# --- the wrong answers, of the kinds the paper reports ---------------------------------------


def op(oid: str, kind: str, workpiece: str, m1: str, m2: str | None = None) -> dict[str, Any]:
    return {"id": oid, "type": kind, "workpiece": workpiece, "machine_1": m1,
            **({"machine_2": m2} if m2 else {})}  # fmt: skip


def robots(*pairs: tuple[str, str]) -> list[dict[str, str]]:
    return [{"operation": o, "robot": r} for o, r in pairs]


#: SMART-LLM on mini-02 bevels W2 again, though it is beveled: 6 operations, not 4.
REDUNDANT = [*ops(gt(SINGLE))[:3], op("O4", "transport", "W2", "Pallet", "Beveling station"),
             op("O5", "bevel", "W2", "Beveling station"),
             op("O6", "transport", "W2", "Beveling station", "Conveyor belt")]  # fmt: skip
#: SMART-LLM on mini-03 forgets W4's unload O12.
MISSING = ops(gt(COMPLEX))[:11]
MOUNTED = "    image = control_device(robot, 'mounted_camera', 'on', machine_1)\n"
HANDHELD = (
    "    photo_point_robot = convert_to_robot(robot, machine_1['Points']['Photo_Point'])\n"
    "    photo_path = motion_plan(robot, photo_point_robot)\n"
    "    move_by_path(robot, photo_path)\n"
    "    image = control_device(robot, 'handheld_camera', 'on', machine_1)\n"
)


def handheld_everywhere(source: str) -> str:
    """The examples' habit: photograph with a handheld camera, which Robot 2 lacks."""
    assert MOUNTED in source
    return source.replace(MOUNTED, HANDHELD)


ONE = (1.0, 1.0, 1.0, 1.0, 1.0)
CASES = [
    # imr itself, for Table I and the replay: right answers.
    Case("imr", COMPLEX, ONE, calls=2),
    # SMART-LLM. Redundant operations: 3 of the 6 match the 4 of the GT, OC = 3/(6+4-3);
    # SE = 0 as OC < 1; it runs, and W2 was beveled already, so GCR = 3/3.
    Case("smart-llm", SINGLE, (3 / 7, 0.0, 1.0, 1.0, 0.0), calls=3,
         answers={"smart_llm_decompose": answer(operations=REDUNDANT,
                                                order=[["O1"], ["O2"], ["O3"], ["O4"], ["O5"],
                                                       ["O6"]]),
                  "smart_llm_allocate": answer(allocations=robots(
                      *((f"O{i}", "Robot 1") for i in range(1, 7))))},
         reason="OC 0.43: missing [(('transport', 'W2', 'Pallet', 'Conveyor belt'), 'Robot 1')]"),
    # The order, fixed before allocation, runs W1 and W2 side by side; both loads then fall
    # to Robot 1, the only robot at the pallet: a conflicting assignment. SE = 0; F runs
    # them one after the other, so the program still does everything: Exe = GCR = 1.
    Case("smart-llm", SIMPLE, (1.0, 0.0, 1.0, 1.0, 0.0), calls=3,
         answers={"smart_llm_decompose": answer(
             operations=ops(gt(SIMPLE)),
             order=[["O1", "O4"], ["O2", "O5"], ["O3", "O6"], ["O7"], ["O8"], ["O9"]])},
         violation="robot Robot 1: O1 [0,1) overlaps O4 [0,1)"),
    # A missing operation (W4's unload): OC = 11/12, SE = 0; GCR = 7/8 (W4 never reaches
    # the belt).
    Case("smart-llm", COMPLEX, (11 / 12, 0.0, 1.0, 7 / 8, 0.0), calls=3,
         answers={"smart_llm_decompose": answer(operations=MISSING, order=ORDER[COMPLEX][:-1]),
                  "smart_llm_allocate": answer(allocations=allocations(gt(COMPLEX))[:11])}),
    # LaMMA-S / LaMMA-O (the same planning prompts; programs from E / under T).
    Case("lamma-s", SINGLE, ONE, calls=3),
    Case("lamma-o", SINGLE, ONE, calls=3),
    # A feasible but slow order, 7 steps: SE = (9 - 7)/(9 - 6).
    *(Case(m, SIMPLE, (1.0, 2 / 3, 1.0, 1.0, 0.0), calls=3,
           answers={"lamma_sequence": answer(order=[["O1"], ["O2"], ["O3", "O4"], ["O5"],
                                                    ["O6", "O7"], ["O8"], ["O9"]])},
           reason="SE 0.67: makespan 7 where 6 is optimal") for m in ("lamma-s", "lamma-o")),
    # An infeasible order: W3 polished (O8) in the step it is brought (O7). SE = 0; F still
    # runs O8 after O7, so Exe = GCR = 1.
    Case("lamma-s", COMPLEX, (1.0, 0.0, 1.0, 1.0, 0.0), calls=3,
         answers={"lamma_sequence": answer(order=[["O1"], ["O2", "O4"], ["O3", "O5"],
                                                  ["O6", "O7", "O8"], ["O10"], ["O9", "O11"],
                                                  ["O12"]])},
         violation="O8 starts at 3 before its predecessor O7 ends at 4"),
    # An order one step shorter than the optimum, because it unloads W4 (O12) with its bevel
    # (O11), by Robot 4 while it unloads W3 (O9): infeasible, SE = 0; Exe = GCR = 1.
    Case("lamma-o", COMPLEX, (1.0, 0.0, 1.0, 1.0, 0.0), calls=3,
         answers={"lamma_sequence": answer(order=[["O1"], ["O2", "O4"], ["O3", "O5"],
                                                  ["O6", "O7"], ["O8", "O10"],
                                                  ["O9", "O11", "O12"]])},
         violation="O12 starts at 5 before its predecessor O11 ends at 6"),
    # LiP-O.
    Case("lip-o", SINGLE, ONE, calls=3),
    # An incomplete dependency graph: W3's load (O7) does not wait for an unload, so the LP
    # loads it at step 2 while W1 and W2 fill the two places of the table. SE = 0, and in
    # the simulator no program can run in that order: three program answers, Exe = GCR = 0.
    Case("lip-o", SIMPLE, (1.0, 0.0, 0.0, 0.0, 0.0), calls=5,
         answers={"lip_dependencies": dependencies(
             with_extra(chains(gt(SIMPLE)), ("O5", "O2"), ("O8", "O5")))},
         violation="machine Polishing table 1 holds 3 workpieces at step 2 (W1, W2, W3) but "
                   "its capacity is 2",
         reason="program: no acceptable program after 3 answer(s)"),
    # A cyclic dependency graph: the LP allocates nothing, so OC = 0 and all else is 0.
    Case("lip-o", COMPLEX, (0.0, 0.0, 0.0, 0.0, 0.0), calls=2,
         answers={"lip_dependencies": dependencies(with_extra(LIP_DEPS[COMPLEX], ("O1", "O3")))},
         reason="allocate: the dependency graph has a cycle"),
    # imr w/ order. Bevel before load, with one robot: infeasible, and F has a cycle (Q says
    # O1 then O2, the robot's order O2 then O1), so no program runs.
    Case("imr-order", SINGLE, (1.0, 0.0, 0.0, 0.0, 0.0), calls=2,
         answers={"imr_order": answer(order=[["O2"], ["O1"], ["O3"], ["O4"]])},
         violation="O2 starts at 0 before its predecessor O1 ends at 2",
         reason="schedule graph F has a cycle"),
    # Unloading W3 (O9) in the step it is polished (O8): 5 steps, below the optimum 6, and
    # infeasible. SE = 0; Exe = GCR = 1.
    Case("imr-order", SIMPLE, (1.0, 0.0, 1.0, 1.0, 0.0), calls=3,
         answers={"imr_order": answer(order=[["O1"], ["O2", "O4"], ["O3", "O5"], ["O6", "O7"],
                                             ["O8", "O9"]])},
         violation="O9 starts at 4 before its predecessor O8 ends at 5"),
    Case("imr-order", COMPLEX, ONE, calls=3),
    # imr w/ dependency. A cycle: no schedule.
    Case("imr-dependency", SINGLE, (1.0, 0.0, 0.0, 0.0, 0.0), calls=2,
         answers={"imr_dependency": dependencies(with_extra(IMR_DEPS[SINGLE], ("O1", "O3")))},
         reason="schedule: the dependency graph has a cycle"),
    Case("imr-dependency", SIMPLE, ONE, calls=3),
    # An incomplete graph without the robots' serialization: Robot 1 loads W1 and W2 at
    # once. SE = 0; F serializes them, Exe = GCR = 1.
    Case("imr-dependency", COMPLEX, (1.0, 0.0, 1.0, 1.0, 0.0), calls=3,
         answers={"imr_dependency": dependencies(LIP_DEPS[COMPLEX])},
         violation="robot Robot 1: O1 [0,1) overlaps O4 [0,1)"),
    # imr w/o T.
    Case("imr-no-tree", SINGLE, ONE, calls=2),
    # A program in the examples' habit is caught in the simulator and repaired.
    Case("imr-no-tree", SIMPLE, ONE, calls=3, programs=(handheld_everywhere,)),
    # It stays wrong: the plan and schedule are right (SE = 1), the program never runs.
    Case("imr-no-tree", COMPLEX, (1.0, 1.0, 0.0, 0.0, 0.0), calls=4,
         programs=(handheld_everywhere,) * 3, reason="no acceptable program after 3 answer(s)"),
]  # fmt: skip


@dataclass
class Runs:
    url: str
    cache: Path
    server: ScriptedLLM
    records: dict[str, TaskRecord]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Runs]:
    """Every case once, online, two at a time, with a response cache."""
    cache = tmp_path_factory.mktemp("bench-methods") / "llm.sqlite"
    with serve() as server:
        server.add(*[ByModel(CASES)] * 1000)
        records = run_cases(CASES, server.url, cache, offline=False)
        by_name = {c.name: r for c, r in zip(CASES, records, strict=True)}
        yield Runs(server.url, cache, server, by_name)


def test_each_method_runs_on_every_tier() -> None:
    ours = {(m, t) for m in ALL if m != "imr" for t in TASKS}
    assert {(c.method, c.task) for c in CASES} == {*ours, ("imr", COMPLEX)}
    assert len(CASES) == len(ours) + 1


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_scores_equal_the_hand_computed_values(case: Case, runs: Runs) -> None:
    record = runs.records[case.name]
    assert metrics(record) == case.expect, record.reason
    if case.expect == ONE:
        assert record.reason is None and record.makespan == record.gt_makespan
    if case.reason is not None:
        assert record.reason is not None and case.reason in record.reason
    if case.violation is not None:
        assert record.details["violation"] == case.violation
        assert record.reason is not None and case.violation in record.reason
    if case.calls is not None:
        assert record.llm_calls + record.llm_cached == case.calls


#: One case per method, each going through every stage it has (repairs included), replayed.
REPLAYED = ["imr/mini-03", "smart-llm/mini-01", "lamma-s/mini-03", "lamma-o/mini-01",
            "lip-o/mini-01", "imr-order/mini-01", "imr-dependency/mini-03",
            "imr-no-tree/mini-01"]  # fmt: skip


def test_offline_replays_a_cached_run_of_every_method_exactly(runs: Runs) -> None:
    cases = [c for c in CASES if c.name in REPLAYED]
    assert sorted(c.method for c in cases) == sorted(ALL)
    runs.server.queue.clear()  # nothing answers any more
    before = len(runs.server.requests)
    replayed = run_cases(cases, runs.url, runs.cache, offline=True)
    assert len(runs.server.requests) == before
    usage = {"llm_calls", "llm_cached", "tokens", "wall_time"}
    for case, again in zip(cases, replayed, strict=True):
        first = runs.records[case.name]
        assert again.model_dump(exclude=usage) == first.model_dump(exclude=usage), case.name
        assert again.llm_calls == 0 and again.llm_cached == first.llm_calls + first.llm_cached


def test_cli_ablations_give_table_two_and_several_methods_table_one(
    runs: Runs, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """The CLI's wiring, on the records of the cases above (nothing runs again)."""
    import imr.bench.dataset as dataset_module
    import imr.cli.bench as bench_cli

    asked: list[tuple[list[str], bool]] = []

    def recorded(
        dataset: Dataset,
        methods: Sequence[str],
        tasks: Sequence[Any],
        llm_config: LLMConfig | None,
        *args: Any,
        **kwargs: Any,
    ) -> list[TaskRecord]:
        assert llm_config is not None
        asked.append((list(methods), llm_config.offline))
        return [runs.records[f"{m}/{t.id}"] for m in methods for t in tasks]  # fmt: skip

    monkeypatch.setattr(dataset_module, "data_dir", lambda: MINI)
    monkeypatch.setattr(bench_cli, "run_bench", recorded)
    common = ["--task", COMPLEX, "--model", "scripted", "--offline"]
    two = CliRunner().invoke(app, ["bench", "--ablations", *common, "--out", str(tmp_path)])
    assert two.exit_code == 0, two.stderr
    assert "| Ours (w/ dependency) (paper's figures) |" in (tmp_path / "table.md").read_text()
    assert "Table II" in (tmp_path / "report.html").read_text()
    assert asked[-1] == (["imr-order", "imr-dependency", "imr-no-tree", "imr"], True)
    ours = [line for line in two.stdout.splitlines() if line.startswith("| **")]
    assert ours == [  # the complex tier only: 0 1 1 0 for w/ dependency, Exe 0 for w/o T
        "| **imr-order** (ours) |" + " - |" * 10 + " 1.00 | 1.00 | 1.00 | 1.00 | 1.00 |",
        "| **imr-dependency** (ours) |" + " - |" * 10 + " 1.00 | 0.00 | 1.00 | 1.00 | 0.00 |",
        "| **imr-no-tree** (ours) |" + " - |" * 10 + " 1.00 | 1.00 | 0.00 | 0.00 | 0.00 |",
        "| **imr** (ours) |" + " - |" * 10 + " 1.00 | 1.00 | 1.00 | 1.00 | 1.00 |",
    ]
    assert "| Ours (w/ order) (paper's figures) | 1.00 | 1.00 | 0.90 | 0.95 | 0.90 |" in two.stdout
    assert "| SMART-LLM (paper's figures)" not in two.stdout
    assert "Our rows: model scripted." in two.stdout
    methods = ["imr", "smart-llm", "lamma-s", "lamma-o", "lip-o"]
    one = CliRunner().invoke(app, ["bench", *(f"--method={m}" for m in methods), *common])
    assert one.exit_code == 0, one.stderr
    assert asked[-1] == (methods, True)
    assert "| SMART-LLM (paper's figures) | 0.83 | 0.70 | 0.50 | 0.50 | 0.50 |" in one.stdout
    assert "| **smart-llm** (ours) |" + " - |" * 10 + " 0.92 | 0.00 | 1.00 | 0.88 | 0.00 |" in (
        one.stdout
    )
    assert "| Ours (w/ order) (paper's figures)" not in one.stdout
