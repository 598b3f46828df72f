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
    def interrupted(out: Path, figures: bool = False) -> Path:
        raise KeyboardInterrupt

    monkeypatch.setattr(run_files, "build_report", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_files.write_run(_result(), tmp_path)
    mark = (tmp_path / run_files.INCOMPLETE).read_text()
    assert "did not finish" in mark and "run it again" in mark
    assert not list(tmp_path.glob(".*.tmp*"))  # no half-written file under a temporary name


def test_a_run_writes_no_png_unless_asked_and_imr_report_draws_them(tmp_path: Path) -> None:
    """The PNG figures need matplotlib, whose import takes longer than a small run: the
    everyday run leaves them out (report.html has them as SVG); `--png` and `imr report`
    draw them, the Gantt chart included."""
    from typer.testing import CliRunner

    from imr.cli import app
    from imr.report.html import FIGURES

    plain, drawn = tmp_path / "plain", tmp_path / "drawn"
    for out, extra in ((plain, []), (drawn, ["--png"])):
        done = CliRunner().invoke(app, ["run", "--example", "polishing", "--out", str(out), *extra])
        assert done.exit_code == 0, done.output
    assert (plain / "report.html").is_file()
    assert not any((plain / name).exists() for name in FIGURES)
    assert all((drawn / name).read_bytes()[:4] == b"\x89PNG" for name in FIGURES)
    assert CliRunner().invoke(app, ["report", str(plain)]).exit_code == 0
    assert all((plain / name).read_bytes()[:4] == b"\x89PNG" for name in FIGURES)
