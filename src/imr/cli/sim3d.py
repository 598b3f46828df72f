"""`imr check3d RUN_DIR`: the 3D check of a run (reach, collisions along its schedule,
keyframes), and the pieces `imr run --sim3d` and `imr validate` share with it. Needs the
sim3d extra; without it, says which extra to install."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from imr.cli.core import EXIT_INPUT, app, err, friendly, out

if TYPE_CHECKING:
    from imr.pipeline import RunResult
    from imr.sim3d.check import Check3D

MarginOpt = Annotated[
    float,
    typer.Option(help="Report arms closer than this to each other or to a machine, in cm.", min=0),
]
EveryOpt = Annotated[
    float | None,
    typer.Option(
        help="Draw a keyframe every this many seconds (steps in an untimed cell) instead of "
        "at each operation's start.",
        min=0,
    ),
]


def print_check(result: Check3D) -> None:
    """The check's lines: contacts and unreachable points on stderr, the rest on stdout."""
    for line in result.lines():
        failing = line.startswith(
            ("collision", "too close", "suggested zone", "error", "  ", "3D check FAILED")
        )
        (err if failing and not result.ok else out).print(line, markup=False, soft_wrap=True)


def finish(run_dir: Path, result: Check3D, fail: bool = True) -> None:
    """Rebuild the run's report (its keyframes next to the step slider), then fail on a
    collision or an unreachable point."""
    if (run_dir / "report.html").is_file():
        from imr.report.html import build_report

        build_report(run_dir, figures=False)
    if result.keyframes:
        out.print(
            f"wrote {len(result.keyframes)} keyframes to {run_dir / 'keyframes'}", markup=False
        )
    if fail and not result.ok:
        raise typer.Exit(EXIT_INPUT)


def check_result(result: RunResult, out_dir: Path | None) -> bool:
    """`imr run --sim3d`: check the run just made (its folder, with --out, for keyframes
    and the report); whether it passed."""
    if out_dir is not None:
        from imr.sim3d.check import check_run

        checked = check_run(out_dir)
        print_check(checked)
        finish(out_dir, checked, fail=False)
        return checked.ok
    from imr.graph.export import schedule_rows
    from imr.sim3d.check import check_cell

    assert result.f is not None
    seconds = result.graph is not None and result.graph.time_unit == "s"
    checked = check_cell(result.scene, schedule_rows(result.f), seconds)
    print_check(checked)
    return checked.ok


def run_check(run_dir: Path, margin_cm: float, every: float | None, keyframes: bool) -> None:
    from imr.sim3d.check import check_run

    result = check_run(run_dir, margin_cm / 100, every, draw=keyframes)
    print_check(result)
    finish(run_dir, result)


@app.command("check3d")
@friendly
def check3d_command(
    run_dir: Annotated[Path, typer.Argument(help="The --out folder of `imr run`.")],
    margin: MarginOpt = 2.0,
    every: EveryOpt = None,
    keyframes: Annotated[
        bool, typer.Option(help="Draw keyframes (keyframes/*.png, shown in report.html).")
    ] = True,
) -> None:
    """Check a run in 3D: arm reach, collisions along its schedule, keyframes (sim3d extra)."""
    run_check(run_dir, margin, every, keyframes)
