"""A timed run's report reads in seconds: the Gantt fits the page up to the cycle time,
the Timeline and the step slider move by events, the cell's labels never overlap."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from typer.testing import CliRunner

from imr.cli import app
from tests.conftest import DATA

TIMED = DATA / "planner" / "bracket_cell_timed.json"
ASK = "Deburr and weld all brackets, then put them on the outfeed pallet."


def _run(tmp_path: Path, *args: str) -> Path:
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", *args, "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def _overlaps(boxes: list[list[Any]]) -> list[tuple[str, str]]:
    out = []
    for i, (a, *ra) in enumerate(boxes):
        for b, *rb in boxes[i + 1 :]:
            if (
                ra[0] < rb[2] - 0.5
                and rb[0] < ra[2] - 0.5
                and ra[1] < rb[3] - 0.5
                and (rb[1] < ra[3] - 0.5)
            ):
                out.append((a, b))
    return out


def test_a_timed_report_at_1400_px(browser: Any, tmp_path: Path) -> None:
    out = _run(tmp_path, str(TIMED), ASK)
    page = browser.new_page(viewport={"width": 1400, "height": 900})
    page.goto((out / "report.html").as_uri())
    makespan = int(page.get_attribute("#makespan", "data-makespan") or 0)
    assert makespan > 100  # seconds, not steps
    end = page.locator(f"#gantt text.gt-tick[data-t='{makespan}']")
    assert end.text_content() == f"{makespan} s"
    box = end.bounding_box()
    assert box is not None and box["x"] + box["width"] <= 1400  # the axis ends on screen
    starts_and_ends = {0}
    for row in page.eval_on_selector_all(
        "#schedule table.ops tbody tr",
        "rows => rows.map(r => [...r.cells].map(c => c.textContent))",
    ):
        starts_and_ends |= {int(row[-2]), int(row[-1])}
    columns = page.locator("table.timeline thead th").count() - 1
    assert 0 < columns <= len(starts_and_ends) - 1  # at most one column per event
    assert page.get_attribute("#step-slider", "max") == str(len(starts_and_ends) - 1)
    page.fill("#step-slider", str(len(starts_and_ends) - 1))
    page.dispatch_event("#step-slider", "input")
    assert f"At {makespan} s" in (page.text_content("#step-label") or "")
    cursor = float(page.get_attribute("#gantt-cursor", "x1") or 0)
    tick = float(page.get_attribute(f"#gantt text.gt-tick[data-t='{makespan}']", "x") or -1)
    assert abs(cursor - tick) < 1  # the cursor stands at the cycle time
    labels = page.eval_on_selector_all(
        "#state-cell text",
        "els => els.filter(e => e.textContent.trim()).map(e => {"
        " const r = e.getBoundingClientRect(); return [e.textContent, r.left, r.top, r.right,"
        " r.bottom]; })",
    )
    assert len(labels) > 10 and _overlaps(labels) == []
    assert "Robot utilisation" in (page.text_content("#timeline") or "")
    page.click("#gantt-zoom button[data-zoom='4']")  # detail: the chart widens, axis and all
    zoomed = page.locator("#gantt").bounding_box()
    assert zoomed is not None and zoomed["width"] > 4000
    assert page.locator(f"#gantt text.gt-tick[data-t='{makespan}']").count() == 1
    page.click("#gantt-zoom button[data-zoom='1']")
    page.screenshot(path=str(tmp_path / "report.png"), full_page=True)
    assert (tmp_path / "report.png").stat().st_size > 50_000
    page.close()


def test_a_unit_step_report_keeps_a_column_per_step(browser: Any, tmp_path: Path) -> None:
    out = _run(tmp_path, "--example", "polishing")
    page = browser.new_page(viewport={"width": 1400, "height": 900})
    page.goto((out / "report.html").as_uri())
    assert page.locator("table.timeline thead th").count() - 1 == 6  # the paper's 6 steps
    assert page.get_attribute("#step-slider", "max") == "6"
    labels = page.eval_on_selector_all(
        "#state-cell text",
        "els => els.filter(e => e.textContent.trim()).map(e => {"
        " const r = e.getBoundingClientRect(); return [e.textContent, r.left, r.top, r.right,"
        " r.bottom]; })",
    )
    assert _overlaps(labels) == []
    page.close()
