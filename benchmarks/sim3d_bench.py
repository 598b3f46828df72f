"""How long the 3D check takes on the bundled polishing cell with arm models (issue 30).

    .venv/bin/python -m benchmarks.sim3d_bench [--runs 5] [--out benchmarks/results/sim3d.json]

It writes the JSON and, beside it, the same table as Markdown (results/sim3d.md).

Plans and runs `polishing-3d` once, then times `check_run` on its folder `--runs` times in
this process, each stage apart (building the cell, reach, motions, collisions, keyframes),
and once more as users start it, `imr check3d DIR`, in a fresh interpreter. Goal: under
10 s on 2 cores for the whole check with keyframes. Needs the sim3d extra.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.common import RESULTS, installed, machine_info, measured_on
from imr import examples
from imr.pipeline import RunOptions, run
from imr.report.run_files import write_run
from imr.scene import load_scene
from imr.sim3d.cell import Cell
from imr.sim3d.collisions import find_contacts
from imr.sim3d.keyframes import instants, render
from imr.sim3d.motion import Timeline, plan_motions, windows
from imr.sim3d.reach import check_reach

_SCRIPT = Path(sys.executable).parent / "imr"


def _prepare(folder: Path) -> None:
    scene = load_scene(examples.example_file("polishing-3d", "scene.json"))
    text = examples.example_file("polishing-3d", "instruction.txt").read_text()
    write_run(run(scene, text, RunOptions()), folder)


def _stages(folder: Path) -> dict[str, float]:
    """One check, each stage timed apart."""
    scene = load_scene(folder / "scene.json")
    rows = json.loads((folder / "schedule.json").read_text())["schedule"]
    times: dict[str, float] = {}
    start = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal start
        now = time.perf_counter()
        times[name] = now - start
        start = now

    with Cell(scene) as cell:
        lap("build the cell")
        check_reach(cell)
        lap("reach (IK on every point)")
        timeline = Timeline(cell, plan_motions(cell, windows(rows)))
        lap("motions (IK on each operation's points)")
        samples = timeline.sample_times()
        find_contacts(cell, timeline, samples)
        lap(f"collisions ({len(samples)} instants)")
        render(cell, timeline, instants(timeline), folder / "keyframes", seconds=False)
        lap("keyframes (6 PNG)")
    times["whole check"] = sum(times.values())
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--out", type=Path, default=RESULTS / "sim3d.json")
    args = parser.parse_args()
    started_all = time.perf_counter()
    folder = Path(tempfile.mkdtemp(prefix="imr-sim3d-"))
    _prepare(folder)
    _stages(folder)  # warm-up: the arm models' meshes, the font
    runs = [_stages(folder) for _ in range(args.runs)]
    medians = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
    command = [str(_SCRIPT), "check3d", str(folder)]
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    cli = time.perf_counter() - started
    if done.returncode != 0:
        raise SystemExit(f"imr check3d failed: {done.stderr}")
    started_all = time.perf_counter() - started_all
    meta = machine_info() | {"elapsed_s": started_all, "pybullet": installed("pybullet")}
    table = [f"| stage | median of {args.runs} (s) |", "|---|---|"]
    table += [f"| {name} | {value:.2f} |" for name, value in medians.items()]
    table.append(f"| `imr check3d DIR`, a fresh process, keyframes included | {cli:.2f} |")
    verdict = done.stdout.strip().splitlines()[-2]
    page = [
        "# The 3D check of the polishing cell with arm models (issue 30)",
        "",
        f"{measured_on(meta)} PyBullet {meta['pybullet']}.",
        "",
        "`polishing-3d` (3 arms, 9 operations, makespan 6 steps), checked by "
        "`benchmarks/sim3d_bench.py`. Goal: the whole check under 10 s on 2 cores.",
        "",
        *table,
        "",
        f"The check's verdict: `{verdict}`",
    ]
    print("\n".join(table))
    result = {
        "machine": meta,
        "runs": args.runs,
        "median_s": medians,
        "cli_s": cli,
        "verdict": verdict,
    }
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    args.out.with_suffix(".md").write_text("\n".join(page) + "\n")
    print(f"wrote {args.out} and {args.out.with_suffix('.md')}")


if __name__ == "__main__":
    main()
