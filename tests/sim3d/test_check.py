"""The whole 3D check on a run folder: the polishing example with arm models passes."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

from imr import examples
from imr.errors import UserError
from imr.pipeline import RunOptions, run
from imr.report.run_files import write_run
from imr.scene import load_scene
from imr.sim3d.check import KEYFRAMES, RESULT, check_cell, check_run
from imr.sim3d.keyframes import WIDTH

pytestmark = pytest.mark.sim3d


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    scene = load_scene(examples.example_file("polishing-3d", "scene.json"))
    instruction = examples.example_file("polishing-3d", "instruction.txt").read_text()
    result = run(scene, instruction, RunOptions())
    assert result.error is None and not result.missed
    out = tmp_path_factory.mktemp("run")
    write_run(result, out)
    return out


def test_the_polishing_example_with_arm_models_passes(run_dir: Path) -> None:
    result = check_run(run_dir)
    assert result.ok, result.lines()
    assert [r.robot for r in result.reach] == ["Robot 1", "Robot 2", "Robot 3"]
    assert all(set(r.listed) <= set(r.reaches) for r in result.reach)
    assert result.samples > 100
    saved = json.loads((run_dir / RESULT).read_text())
    assert saved["ok"] is True and saved["contacts"] == []
    assert len(saved["keyframes"]) == 6  # one per distinct operation start
    assert all((run_dir / KEYFRAMES / k["file"]).is_file() for k in saved["keyframes"])


def test_a_tighter_layout_fails_the_same_schedule(run_dir: Path) -> None:
    scene = load_scene(run_dir / "scene.json")
    data = scene.model_dump(mode="json")
    data["robots"][1]["position"] = [0.0, -0.35]  # the polisher pushed in over the table
    rows = json.loads((run_dir / "schedule.json").read_text())["schedule"]
    result = check_cell(type(scene).model_validate(data), rows, seconds=False)
    assert not result.ok
    assert result.lines()[-1].startswith("3D check FAILED")


def test_a_scene_without_arm_models_has_nothing_to_check() -> None:
    scene = load_scene(examples.example_file("polishing", "scene.json"))
    with pytest.raises(UserError, match="no robot names an arm model"):
        check_cell(scene, [], seconds=False)


def test_a_folder_that_is_not_a_run_is_refused(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"has no scene\.json"):
        check_run(tmp_path)


# The README's screenshot (docs/sim3d.png) is the one this test takes. Refresh it with
# `IMR_REFRESH_SCREENSHOT=1 .venv/bin/pytest tests/sim3d/test_check.py -k browser`.
SCREENSHOT = Path(__file__).resolve().parents[2] / "docs" / "sim3d.png"


def test_the_report_shows_the_keyframes_in_a_browser(
    run_dir: Path, browser: Any, tmp_path: Path
) -> None:
    from imr.report.html import build_report
    from imr.sim3d.check import check_run

    assert check_run(run_dir).ok
    page_file = build_report(run_dir, figures=False)
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    page.goto(page_file.as_uri())
    section = page.locator("#check3d")
    assert "Passed: every point is within reach" in section.inner_text()
    loaded = page.eval_on_selector_all(
        "#check3d figure.keyframe img", "imgs => imgs.map(i => i.complete && i.naturalWidth)"
    )
    assert loaded == [WIDTH] * 6  # every keyframe decoded, at its full width
    page.add_style_tag(content="header { position: static !important; }")
    section.scroll_into_view_if_needed()
    shot = SCREENSHOT if os.environ.get("IMR_REFRESH_SCREENSHOT") else tmp_path / "sim3d.png"
    section.screenshot(path=str(shot))
    import matplotlib.image

    pixels = matplotlib.image.imread(shot)[..., :3]
    assert pixels.shape[0] > 500 and float(pixels.std()) > 0.1  # not blank
    page.close()
