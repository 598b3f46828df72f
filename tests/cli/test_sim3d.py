"""`imr check3d`, `imr run --sim3d` and the reach lines of `imr validate`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from imr import examples
from imr.cli import app
from tests.conftest import DATA

TWO_ARMS = DATA / "sim3d" / "two_arms.json"
MOVE = "Move A1 and B1 to the buffer"


def _invoke(*args: str) -> Result:
    return CliRunner().invoke(app, list(args))


@pytest.mark.sim3d
def test_run_sim3d_checks_the_example_and_puts_keyframes_in_the_report(tmp_path: Path) -> None:
    result = _invoke("run", "--example", "polishing-3d", "--sim3d", "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    assert "3D check passed: 0 unreachable point(s), 0 contact(s)" in result.stdout
    assert "Robot 2 (UFactory xArm 6) really reaches: Polishing table 1" in result.stdout
    assert len(list((tmp_path / "keyframes").glob("keyframe_*.png"))) == 6
    page = (tmp_path / "report.html").read_text()
    assert '<a href="#check3d">3D check</a>' in page
    assert page.count('<figure class="keyframe"><img src="data:image/png;base64,') == 6
    assert page.index('id="state"') < page.index('id="check3d"') < page.index('id="program"')


@pytest.mark.sim3d
def test_check3d_fails_on_a_collision_with_one_line_per_contact(tmp_path: Path) -> None:
    ran = _invoke("run", str(TWO_ARMS), MOVE, "--out", str(tmp_path))
    assert ran.exit_code == 0, ran.output
    result = _invoke("check3d", str(tmp_path), "--no-keyframes")
    assert result.exit_code == 1
    contacts = [line for line in result.stderr.splitlines() if line.startswith("collision")]
    assert len(contacts) == 1
    assert "O1 transport A1 Left pallet -> Buffer" in contacts[0]
    assert "O2 transport B1 Right pallet -> Buffer" in contacts[0]
    assert " (closest at step 0." in contacts[0] and " overlap by " in contacts[0]
    assert " cm at (" in contacts[0]  # where they meet
    zone = 'suggested zone: {"id": "zone Buffer", "machines": ["Buffer"]}'
    assert f'{zone}  (add it to the scene\'s "zones"; with it the same plan takes 2 steps' in (
        result.stderr
    )
    saved = json.loads((tmp_path / "check3d.json").read_text())
    assert saved["ok"] is False and saved["keyframes"] == []
    assert saved["makespan"] == 1 and saved["zoned_makespan"] == 2
    assert not list(tmp_path.glob("keyframes/*.png"))
    drawn = _invoke("check3d", str(tmp_path))
    frames = json.loads((tmp_path / "check3d.json").read_text())["keyframes"]
    assert drawn.exit_code == 1 and [bool(k["contact"]) for k in frames] == [False, True]
    assert _invoke("check3d", str(tmp_path), "--no-keyframes").exit_code == 1
    assert not list(tmp_path.glob("keyframes/*.png"))  # no stale pictures of the last check


@pytest.mark.sim3d
def test_run_sim3d_without_out_checks_in_memory_and_exits_1_on_contact() -> None:
    result = _invoke("run", str(TWO_ARMS), MOVE, "--sim3d")
    assert result.exit_code == 1
    assert "goal reached: 2/2" in result.stdout
    assert "3D check FAILED: 0 unreachable point(s), 1 contact(s)" in result.stderr


@pytest.mark.sim3d
def test_validate_lists_each_unreachable_point_and_exits_1(tmp_path: Path) -> None:
    data = json.loads(TWO_ARMS.read_text())
    data["machines"][1]["position"] = [1.8, 0.5]
    data["machines"][1]["points"]["Place_Point"] = [1.8, 0.5, 0.62]
    scene = tmp_path / "far.json"
    scene.write_text(json.dumps(data))
    result = _invoke("validate", str(scene))
    assert result.exit_code == 1
    assert "reach: Left arm (KUKA LBR iiwa 7) really reaches: Left pallet, Buffer" in result.output
    assert "Right arm cannot reach Right pallet.Place_Point at (1.80, 0.50, 0.62)" in result.output
    assert "an arm cannot reach a point of its workspace" in result.stderr
    assert "ok:" not in result.output  # a scene an arm cannot work is not ok
    assert (
        "1.35 m from its shoulder, beyond the KUKA LBR iiwa 7's reach of 0.80 m (with the "
        "tool, 0.90 m)\n"
    ) in result.output
    assert (
        "no base within 40 cm of this one, nor higher or lower, reaches every point of "
        "Right pallet, Buffer" in result.output
    )
    ok = _invoke("validate", str(examples.example_file("polishing-3d", "scene.json")))
    assert ok.exit_code == 0, ok.output
    assert "reach: Robot 3 (Franka Panda) really reaches: Polishing table 1, Conveyor belt" in (
        ok.stdout
    )


def test_without_the_extra_the_commands_say_which_extra_to_install(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "pybullet", None)  # import pybullet -> ImportError
    checked = _invoke("validate", str(TWO_ARMS))
    assert checked.exit_code == 0, checked.output
    assert "note: robots name arm models; to check their reach: pip install 'imr-llm[sim3d]'" in (
        checked.output
    )
    ran = _invoke("run", str(TWO_ARMS), MOVE, "--out", str(tmp_path))
    assert ran.exit_code == 0, ran.output  # scenes with arm models run as any other
    result = _invoke("check3d", str(tmp_path))
    assert result.exit_code == 1
    assert result.stderr.strip() == (
        "error: the 3D cell needs PyBullet, which is not installed: pip install 'imr-llm[sim3d]'"
    )


def test_check3d_on_a_folder_that_is_no_run(tmp_path: Path) -> None:
    result = _invoke("check3d", str(tmp_path))
    assert result.exit_code == 1
    assert "has no scene.json" in result.stderr
    missing = _invoke("check3d", str(tmp_path / "nowhere"))
    assert missing.exit_code == 1 and "nowhere does not exist" in missing.stderr
    (tmp_path / "scene.json").write_text("{}")
    a_file = _invoke("check3d", str(tmp_path / "scene.json"))
    assert a_file.exit_code == 1 and "is a file, not a folder" in a_file.stderr


def test_check3d_on_broken_run_files_says_which(tmp_path: Path) -> None:
    (tmp_path / "scene.json").write_text(TWO_ARMS.read_text())
    for schedule, summary in (
        ('{"schedule": 5}', "{}"),
        ('{"schedule": []}', "[]"),
        ("{not json", "{}"),
    ):
        (tmp_path / "schedule.json").write_text(schedule)
        (tmp_path / "summary.json").write_text(summary)
        result = _invoke("check3d", str(tmp_path))
        assert result.exit_code == 1, result.output
        assert "schedule.json" in result.stderr and "Traceback" not in result.output
    (tmp_path / "schedule.json").write_text('{"schedule": [{"operation": "O1", "start": 0}]}')
    (tmp_path / "summary.json").write_text("{}")
    result = _invoke("check3d", str(tmp_path))
    assert result.exit_code == 1
    assert "schedule.json: schedule[0]: 'start' and 'end' must be numbers" in result.stderr
