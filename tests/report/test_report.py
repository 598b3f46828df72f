"""The visual report: report.html of a successful run (the paper's polishing example), of
runs that failed (a program error, a planning error) and of a benchmark, each opened in
headless Chromium (Debian's chromium, driven by playwright) with every network request
blocked: no console errors, every section there, the step slider redrawing the cell, a
non-blank screenshot, and the paper's 6-step schedule and per-robot timeline."""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import imr.pipeline
from imr.bench.html import SECTIONS as BENCH_SECTIONS
from imr.bench.methods.base import MethodRun
from imr.bench.methods.oracle import OracleMethod
from imr.cli import app
from imr.examples import example_file
from imr.execution import execute
from imr.pipeline import RunOptions, RunResult, run
from imr.plan import load_plan
from imr.planners.base import PlanResult
from imr.report.html import FIGURES, SECTIONS
from imr.report.load import read_run
from imr.report.program_view import highlight_line
from imr.report.run_files import write_run
from imr.report.states import step_states
from imr.scene import load_scene
from tests.conftest import DATA
from tests.llm_server import ScriptedLLM

SCENE = load_scene(example_file("polishing", "scene.json"))
PLAN = load_plan(example_file("polishing", "plan.json"), SCENE)
INSTRUCTION = example_file("polishing", "instruction.txt").read_text().strip()
PAPER_TIMELINE = {
    "Robot 1": ["O1", "O4", "Wait O3", "O7", "Finish"],
    "Robot 2": ["Wait O1", "O2", "O5", "Wait O7", "O8", "Finish"],
    "Robot 3": ["Wait O2", "Wait O2", "O3", "O6", "Wait O8", "O9"],
}


class ExamplePlanner:
    name = "example plan"

    def plan(self, scene: Any, instruction: str) -> PlanResult:
        return PlanResult("example plan", PLAN)


def polishing_run(solver: str = "fifo") -> RunResult:
    """The pipeline on the polishing example, planned by its plan.json (offline)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(imr.pipeline, "get_planner", lambda name, llm=None, rounds=2: ExamplePlanner())
        result = run(SCENE, INSTRUCTION, RunOptions(planner="example", solver=solver))
    assert result.ok, result.error
    return result


def break_last_unload(source: str) -> str:
    """The last operation's wrapper calls the polishing function: its robot has no tool."""
    start = source.rindex("def operation")
    end = source.index("\n", source.index("\n", start) + 1)
    wrapper = source[start:end]
    broken = wrapper.replace("transport_2(workpiece, machine_1, machine_2, robot)",
                             "polish_1(workpiece, machine_1, robot)")  # fmt: skip
    assert broken != wrapper, wrapper
    return source.replace(wrapper, broken)


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Run directories: a successful run, a program error, and a planning error."""
    root = tmp_path_factory.mktemp("runs")
    good = polishing_run()
    write_run(good, root / "good", figures=True)
    bad = polishing_run()
    assert bad.f is not None and bad.program is not None
    bad.program = break_last_unload(bad.program)
    bad.execution = execute(SCENE, bad.f, bad.program)
    assert bad.execution.error is not None
    write_run(bad, root / "program-error")
    early = run(SCENE, INSTRUCTION, RunOptions(planner="imr"))  # no model: fails at planning
    assert early.failed_stage == "plan"
    write_run(early, root / "plan-error")
    return {"good": root / "good", "bad": root / "program-error", "early": root / "plan-error"}


# -- the browser ----------------------------------------------------------------------


@dataclass
class Opened:
    page: Any
    url: str
    errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)
    blocked: list[str] = field(default_factory=list)

    def check_offline_and_clean(self) -> None:
        assert self.errors == [], self.errors
        assert self.blocked == [], f"the report tried to fetch {self.blocked}"
        assert all(r == self.url for r in self.requests), self.requests

    def state(self) -> dict[str, Any]:
        return dict(
            self.page.evaluate("""() => ({
            discs: Object.fromEntries([...document.querySelectorAll('#state-cell g.wp')]
                .map(g => [g.dataset.wp, g.getAttribute('transform')])),
            where: Object.fromEntries([...document.querySelectorAll('#state-panel td.loc')]
                .map(td => [td.dataset.wp, td.textContent])),
            label: document.getElementById('step-label').textContent})""")
        )


def open_report(browser: Any, path: Path) -> Opened:
    """The page, with every request except the report itself aborted and recorded."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    opened = Opened(context.new_page(), path.resolve().as_uri())

    def route(r: Any) -> None:
        if r.request.url == opened.url:
            r.continue_()
        else:
            opened.blocked.append(r.request.url)
            r.abort()

    context.route("**/*", route)
    opened.page.on("console", lambda m: opened.errors.append(m.text) if m.type == "error" else 0)
    opened.page.on("pageerror", lambda e: opened.errors.append(str(e)))
    opened.page.on("request", lambda r: opened.requests.append(r.url))
    opened.page.goto(opened.url, wait_until="load")
    return opened


def assert_sections(page: Any, sections: tuple[tuple[str, str], ...]) -> None:
    for sid, _ in sections:
        assert page.locator(f"section#{sid}").count() == 1, sid
        assert page.locator(f"section#{sid} h2").is_visible(), sid


def assert_not_blank(page: Any) -> None:
    from matplotlib.image import imread

    pixels = imread(BytesIO(page.screenshot()), format="png")
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100
    assert (pixels.min(axis=(0, 1)) != pixels.max(axis=(0, 1))).any()  # more than one colour


def timeline(page: Any) -> dict[str, list[str]]:
    """The per-robot timeline table, blank cells (after Finish) left out."""
    return dict(
        page.evaluate("""() => Object.fromEntries([...document.querySelectorAll(
        'table.timeline tbody tr')].map(tr => [tr.dataset.robot,
        [...tr.querySelectorAll('td')].map(td => td.textContent).filter(t => t)]))""")
    )


def slide(opened: Opened, key: str) -> dict[str, Any]:
    opened.page.locator("#step-slider").press(key)
    return opened.state()


# -- run reports ----------------------------------------------------------------------


def test_the_polishing_report_shows_the_papers_schedule_and_timeline(
    browser: Any, runs: dict[str, Path]
) -> None:
    opened = open_report(browser, runs["good"] / "report.html")
    page = opened.page
    assert_sections(page, SECTIONS)
    assert "goal reached 6/6" in page.inner_text("#verdict")
    assert page.get_attribute("#makespan", "data-makespan") == "6"
    assert page.locator("#gantt g.bar").count() == 9
    assert timeline(page) == PAPER_TIMELINE
    assert page.locator("table.timeline thead th").count() == 1 + 6
    # G and F in the paper's style: S, T and a row per workpiece; D_M and D_R dotted.
    assert page.locator("#graph-G g.vertex").count() == 9 + 2
    assert page.locator("#graph-G path.arc-machine").count() == 3
    assert page.locator("#graph-G path.arc-robot").count() == 9
    assert page.locator("#graph-G path.arc-machine[marker-end]").count() == 0
    assert page.locator("#graph-F path.arc-robot[marker-end]").count() == 9
    assert page.locator("#graph-F path.arc-capacity").count() >= 1
    # The cell: every robot's reach, every machine, every workpiece.
    assert page.locator("#cell-svg g.reach").count() == 3
    assert page.locator("#cell-svg g.machine").count() == 3
    assert page.locator("#cell-svg g.wp").count() == 3
    # The step slider moves the workpieces from the pallet to the conveyor belt.
    start = opened.state()
    assert start["where"] == {"W1": "Pallet", "W2": "Pallet", "W3": "Pallet"}
    end = slide(opened, "End")
    assert end["where"] == {w: "Conveyor belt" for w in ("W1", "W2", "W3")}
    assert end["discs"]["W1"] != start["discs"]["W1"] and end["label"].startswith("After step 6")
    assert page.inner_text('#state-panel td.done[data-wp="W1"]') == "polished"
    assert slide(opened, "Home") == start
    # The program: each execution function links to its path in the process tree.
    links = page.locator("#program a.tree-link")
    assert links.count() == 3
    for i in range(links.count()):
        target = links.nth(i).get_attribute("href")
        assert page.locator(f"{target} li.chip").count() >= 4, target
    assert "Photo using the handheld camera" in page.inner_text("#tree-transport_1")
    assert page.locator("#program .t-skill").count() > 20
    page.locator("#program a.tree-link").first.click()
    assert page.evaluate("location.hash") == "#tree-transport_1"
    assert "No LLM calls" in page.inner_text("#outcome")
    assert_not_blank(page)
    opened.check_offline_and_clean()
    for name in FIGURES:
        assert (runs["good"] / name).read_bytes()[:4] == b"\x89PNG", name


def test_the_offline_example_run_writes_its_report(browser: Any, tmp_path: Path) -> None:
    """`imr run --example polishing --out DIR`: the symbolic planner, no model."""
    out = tmp_path / "run"
    done = CliRunner().invoke(app, ["run", "--example", "polishing", "--out", str(out)])
    assert done.exit_code == 0, done.stderr
    opened = open_report(browser, out / "report.html")
    assert_sections(opened.page, SECTIONS)
    assert timeline(opened.page) == PAPER_TIMELINE
    assert "symbolic" in opened.page.inner_text("#plan")
    assert slide(opened, "End")["where"] == {w: "Conveyor belt" for w in ("W1", "W2", "W3")}
    opened.check_offline_and_clean()


def test_a_program_error_is_reported_in_plain_words(browser: Any, runs: dict[str, Path]) -> None:
    opened = open_report(browser, runs["bad"] / "report.html")
    page = opened.page
    assert_sections(page, SECTIONS)
    verdict = page.inner_text("#verdict")
    assert "step 6" in verdict and "O9" in verdict and "polishing_tool" in verdict
    assert "precondition" in verdict
    outcome = page.inner_text("#outcome")
    assert "✘ missed\tW3 at Conveyor belt" in outcome and "(5/6 reached)" in outcome
    status = json.loads((runs["bad"] / "status.json").read_text())
    line = status["error"]["line"]
    assert page.locator(f"#program .error-line:has(#L{line})").count() == 1
    start = opened.state()
    end = slide(opened, "End")
    assert "failed in this step" in end["label"]
    assert end["where"]["W1"] == "Conveyor belt" and end["where"]["W3"] == "Polishing table 1"
    assert end["discs"] != start["discs"]
    assert "polishing_tool" in page.inner_text("#state-panel")
    assert_not_blank(page)
    opened.check_offline_and_clean()


def test_a_run_that_stopped_at_planning_says_what_is_missing(
    browser: Any, runs: dict[str, Path]
) -> None:
    opened = open_report(browser, runs["early"] / "report.html")
    page = opened.page
    assert_sections(page, SECTIONS)
    assert "planning" in page.inner_text("#verdict") and "needs a model" in page.inner_text(
        "#verdict"
    )
    for sid, words in (("graphs", "No graph.json"), ("schedule", "No schedule.json"),
                       ("timeline", "No schedule"), ("program", "No program.py")):  # fmt: skip
        assert words in page.inner_text(f"section#{sid} .missing"), sid
    assert page.locator("#cell-svg g.machine").count() == 3  # the scene is still drawn
    assert_not_blank(page)
    opened.check_offline_and_clean()


# -- the benchmark report -------------------------------------------------------------


class BrokenMethod:
    """The oracle with the polishing example's last unload broken: a failed task."""

    name = "broken"
    uses_llm = False

    def run(self, task: Any, scene: Any, llm: Any) -> MethodRun:
        outcome = OracleMethod().run(task, scene, llm)
        result = outcome.result
        assert result is not None and result.f is not None and result.program is not None
        result.program = break_last_unload(result.program)
        outcome.execution = result.execution = execute(scene, result.f, result.program)
        assert result.execution.error is not None
        outcome.failure = f"execute: {result.execution.error.sentence()}"
        return outcome


def test_the_bench_report_links_each_failure_to_its_run_report(
    browser: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import imr.bench.dataset as dataset_module
    import imr.bench.methods as methods

    monkeypatch.setattr(dataset_module, "data_dir", lambda: DATA / "bench")
    monkeypatch.setitem(methods.METHODS, "broken", BrokenMethod)
    args = ["bench", "--method", "oracle", "--method", "broken", "--task", "mini-01"]
    done = CliRunner().invoke(app, [*args, "--out", str(tmp_path)])
    assert done.exit_code == 0, done.stderr
    opened = open_report(browser, tmp_path / "report.html")
    page = opened.page
    assert_sections(page, BENCH_SECTIONS)
    header = page.inner_text("#summary thead")
    assert "Single Robot" in header and "Complex Multi-Robot" in header and "GCR" in header
    assert page.locator("#summary tr.paper").count() >= 6
    assert "IMR-LLM (GPT-4o) (paper's figures)" in page.inner_text("#summary")
    assert page.evaluate("document.getElementById('sr-chart').naturalWidth") > 0
    failure = page.locator('#failures li.failure[data-method="broken"]')
    assert failure.count() == 1 and "polishing_tool" in failure.inner_text()
    assert page.locator('#failures li.failure[data-method="oracle"]').count() == 0
    link = failure.locator("a.run-report").get_attribute("href")
    assert link == "runs/broken/mini-01/report.html"
    assert page.locator("#tasks a.run-report").count() == 2
    assert_not_blank(page)
    opened.check_offline_and_clean()
    linked = open_report(browser, tmp_path / link)
    assert_sections(linked.page, SECTIONS)
    assert "O9" in linked.page.inner_text("#verdict")
    start = linked.state()
    assert slide(linked, "End")["discs"] != start["discs"]
    linked.check_offline_and_clean()
    records = [json.loads(x) for x in (tmp_path / "records.jsonl").read_text().splitlines()]
    assert [r["run_dir"] for r in records] == ["runs/oracle/mini-01", "runs/broken/mini-01"]


# -- the command line, and the pieces -------------------------------------------------


def test_imr_run_writes_the_report_and_imr_report_rebuilds_it(
    llm_server: ScriptedLLM, tmp_path: Path
) -> None:
    plan = json.loads(example_file("polishing", "plan.json").read_text())
    llm_server.add(json.dumps({"reasoning": "load, polish, unload each", **plan}))
    out = tmp_path / "run"
    args = ["run", "--example", "polishing", "--planner", "imr", "--model", "scripted",
            "--base-url", llm_server.url, "--out", str(out)]  # fmt: skip
    done = CliRunner().invoke(app, args)
    assert done.exit_code == 0, done.stderr
    report = (out / "report.html").read_text()
    assert "<td>plan</td><td>1</td>" in report and "total" in report
    for sid, _ in SECTIONS:
        assert f'<section id="{sid}">' in report
    assert "<script src" not in report and '<link rel="stylesheet"' not in report
    assert "http://" not in report.replace("http://www.w3.org/2000/svg", "")
    (out / "report.html").unlink()
    assert not (out / "cell.png").exists()  # the run draws no PNG unless asked (--png)
    again = CliRunner().invoke(app, ["report", str(out)])
    assert again.exit_code == 0, again.stderr
    assert (out / "report.html").read_text() == report and (out / "cell.png").exists()
    missing = CliRunner().invoke(app, ["report", str(tmp_path / "nope")])
    assert missing.exit_code == 1 and "is not a directory" in missing.stderr


def test_states_come_from_the_plan_when_the_program_did_not_run(
    runs: dict[str, Path], tmp_path: Path
) -> None:
    copy = tmp_path / "run"
    shutil.copytree(runs["good"], copy)
    (copy / "trace.json").unlink()
    (copy / "status.json").unlink()
    states = step_states(read_run(copy))
    assert [s.step for s in states] == list(range(7))
    assert states[0].location["W1"] == "Pallet" and states[1].location["W1"] == "Polishing table 1"
    assert states[-1].location == {w: "Conveyor belt" for w in ("W1", "W2", "W3")}
    assert states[-1].states["W3"] == ["polished"]
    assert sorted(states[3].running) == ["O3", "O5"]


def test_the_highlighter_marks_tokens_and_never_fails() -> None:
    code, still_open = highlight_line("x = motion_plan(robot, 'home')  # go", None)
    assert '<span class="t-skill">motion_plan</span>' in code
    assert '<span class="t-str">&#x27;home&#x27;</span>' in code and '<span class="t-com">' in code
    code, still_open = highlight_line('doc = """starts here', None)
    assert still_open == '"""'
    code, still_open = highlight_line('ends here""" + 1', still_open)
    assert still_open is None and '<span class="t-num">1</span>' in code
    for garbage in ("def (", "'unterminated", "<script>alert(1)</script>", "\x00 ∑ é"):
        code, _ = highlight_line(garbage, None)
        assert "<script>" not in code


def test_a_large_run_reports_without_drawing_g_and_with_a_sampled_compact_slider(
    tmp_path: Path,
) -> None:
    """Past MAX_DRAWN_OPERATIONS, G and F are not drawn (graph.json holds them); the step
    slider stops at most MAX_FRAMES times, and each frame after the first carries only
    the discs that moved, so the report grows with the cell, not with its square."""
    from imr.report.layout import MAX_DRAWN_OPERATIONS
    from imr.report.steps import MAX_FRAMES
    from tests.conftest import polishing_with

    parts = MAX_DRAWN_OPERATIONS // 3 + 20
    scene, _ = polishing_with(parts)
    result = run(scene, "Polish all workpieces and place them on the conveyor belt.")
    assert result.ok, result.error
    write_run(result, tmp_path)
    html = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "too many to draw legibly" in html
    assert not (tmp_path / "graph_G.png").exists()
    graph = json.loads((tmp_path / "graph.json").read_text(encoding="utf-8"))
    assert len(graph["machine_groups"]["Polishing table 1"]) == parts  # every polish, one group
    start = html.index('id="state-data"')
    data = html[html.index(">", start) + 1 : html.index("</script>", start)]
    frames = json.loads(data)
    assert 2 < len(frames) <= MAX_FRAMES
    assert len(frames[0]["markers"]) == parts
    moved = [len(f["markers"]) for f in frames[1:]]
    assert max(moved) < parts / 2 and sum(moved) > 0


def test_a_crowded_machine_draws_a_few_discs_inside_the_drawing_and_says_so() -> None:
    """A pallet of 60 parts: its box shows MAX_ROWS rows, the other parts are out of
    sight until they get a place in view, and the caption says how many it draws."""
    from imr.report.states import StepState
    from imr.report.svg_cell import HIDDEN, MAX_ROWS, PER_ROW, CellDrawing
    from tests.conftest import polishing_with

    scene, _ = polishing_with(60)
    start = StepState(
        0,
        {w.id: scene.initial_location[w.id] for w in scene.workpieces},
        {w.id: [] for w in scene.workpieces},
        {r.id: None for r in scene.robots},
    )
    drawing = CellDrawing(scene, [start])
    at = drawing.markers(start)
    shown = [xy for xy in at.values() if xy != HIDDEN]
    assert len(shown) == PER_ROW * MAX_ROWS
    (px, py), (w, h) = drawing.machine_px("Pallet"), drawing.box["Pallet"]
    for x, y in shown:  # inside the pallet's box, so inside the drawing
        assert px - w / 2 < x < px + w / 2 and py - h / 2 < y < py + h / 2
    assert "up to 60 parts, 20 drawn" in drawing.svg(start, "cell")
