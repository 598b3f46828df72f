"""The report's 3D section, built from check3d.json and keyframes/*.png only."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from imr import examples
from imr.pipeline import RunOptions, run
from imr.report.html import build_report
from imr.report.keyframes import check3d_section
from imr.report.run_files import write_run
from imr.scene import load_scene

PNG = bytes.fromhex(
    "89504e470d0a1a0a0000000d4948445200000001000000010806000000"
    "1f15c4890000000d49444154789c6360f8cfc0f01f0005000201e2e0b3a10000000049454e44ae426082"
)


@pytest.fixture(scope="module")
def plain_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    scene = load_scene(examples.example_file("polishing", "scene.json"))
    result = run(scene, "Polish all workpieces and place them on the conveyor belt.", RunOptions())
    out = tmp_path_factory.mktemp("run")
    write_run(result, out)
    return out


def _checked(base: Path, tmp: Path, data: dict[str, object]) -> Path:
    folder = tmp / "run"
    shutil.copytree(base, folder)
    (folder / "keyframes").mkdir()
    (folder / "keyframes" / "keyframe_01.png").write_bytes(PNG)
    (folder / "check3d.json").write_text(json.dumps(data))
    return folder


def test_no_3d_section_without_a_3d_check(plain_run: Path) -> None:
    page = build_report(plain_run, figures=False).read_text()
    assert 'id="check3d"' not in page and "3D check" not in page


def test_a_failed_check_lists_its_contacts_and_shows_the_keyframes(
    plain_run: Path, tmp_path: Path
) -> None:
    data = {
        "ok": False, "margin_m": 0.02, "seconds": False, "samples": 30, "wall_time": 1.2,
        "reach": [{"robot": "Robot 1", "model": "Franka Panda", "workspace": ["Pallet"],
                   "reaches": [], "unreachable": [{"robot": "Robot 1", "point": "Pallet.P",
                                                   "reason": "1.20 m from its base",
                                                   "line": "Robot 1 cannot reach Pallet.P: "
                                                           "1.20 m from its base"}]}],
        "contact_lines": ["collision at step 1.50: Robot 1 (<O4>) and Robot 2 (O2) overlap"],
        "keyframes": [
            {"time": 1.5, "file": "keyframe_01.png", "doing": {"Robot 1": "O4 transport"}},
            {"time": 2.5, "file": "../summary.json", "doing": {}},
        ],
    }  # fmt: skip
    folder = _checked(plain_run, tmp_path, data)
    page = build_report(folder, figures=False).read_text()
    assert '<a href="#check3d">3D check</a>' in page
    assert "Failed: 1 unreachable point(s), 1 contact(s)." in page
    assert "Robot 1 (&lt;O4&gt;) and Robot 2 (O2) overlap" in page  # escaped
    assert "Robot 1 cannot reach Pallet.P: 1.20 m from its base" in page
    assert page.count('<figure class="keyframe">') == 1  # a file outside keyframes/ is not read
    assert "<b>step 1.50</b> Robot 1: O4 transport" in page


def test_an_unreadable_check_says_so(plain_run: Path, tmp_path: Path) -> None:
    folder = _checked(plain_run, tmp_path, {})
    (folder / "check3d.json").write_text("{not json")
    assert "check3d.json is unreadable." in check3d_section(folder)
