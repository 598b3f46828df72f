"""A run's folder says when it is not whole: interrupted while its files were written."""

from __future__ import annotations

from pathlib import Path

import pytest

from imr import examples
from imr.pipeline import RunOptions, RunResult, run
from imr.report import run_files
from imr.scene import load_scene


def _result() -> RunResult:
    scene = load_scene(examples.example_file("polishing", "scene.json"))
    ask = examples.example_file("polishing", "instruction.txt").read_text()
    return run(scene, ask, RunOptions())


def test_a_whole_run_leaves_no_incomplete_mark(tmp_path: Path) -> None:
    run_files.write_run(_result(), tmp_path)
    assert not (tmp_path / run_files.INCOMPLETE).exists()
    assert (tmp_path / "report.html").exists()


def test_an_interrupt_while_writing_leaves_the_folder_marked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def interrupted(out: Path) -> Path:
        raise KeyboardInterrupt

    monkeypatch.setattr(run_files, "build_report", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_files.write_run(_result(), tmp_path)
    mark = (tmp_path / run_files.INCOMPLETE).read_text()
    assert "did not finish" in mark and "run it again" in mark
    assert not list(tmp_path.glob(".*.tmp*"))  # no half-written file under a temporary name
