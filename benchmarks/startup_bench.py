"""How long light commands take to start, against Python's own start, in one run.

    python benchmarks/startup_bench.py [--runs 5] [--out benchmarks/results/startup.json]

Each command runs `--runs` times in a fresh interpreter (alternating, so that machine
noise falls on all alike); the median wall time and its ratio to `python -c pass` are
printed as a Markdown table. Speed goals belong here, not in timed tests: the suite's
tests/cli/test_startup.py checks what light commands import instead.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.common import machine_info

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "src" / "imr" / "examples" / "polishing" / "scene.json"
_SCRIPT = Path(sys.executable).parent / "imr"  # the console script, as users start it
IMR = [str(_SCRIPT)] if _SCRIPT.exists() else [sys.executable, "-m", "imr.cli"]
RUN_OUT = Path(tempfile.gettempdir()) / "imr-startup-run"
COMMANDS: dict[str, list[str]] = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "imr --help": [*IMR, "--help"],
    "imr validate scene.json": [*IMR, "validate", str(SCENE)],
    "imr schema scene": [*IMR, "schema", "scene"],
    "imr examples": [*IMR, "examples"],
    # the everyday run: plan, schedule, program, sandboxed execution and the report
    "imr run --example polishing": [*IMR, "run", "--example", "polishing", "--out", str(RUN_OUT)],
}


#: As a user's shell has it: Python caches compiled modules (a sandbox that sets
#: PYTHONDONTWRITEBYTECODE would time compiling every changed module on every start).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _time(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=True, capture_output=True, env=ENV)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    meta = machine_info()
    times: dict[str, list[float]] = {name: [] for name in COMMANDS}
    for argv in COMMANDS.values():  # a warm-up: the compiled modules get cached
        _time(argv)
    for _ in range(args.runs):
        for name, argv in COMMANDS.items():
            times[name].append(_time(argv))
    base = statistics.median(times["python -c pass"])
    print("| command | median wall (s) | ratio to python -c pass |")
    print("|---|---|---|")
    rows = {}
    for name, values in times.items():
        med = statistics.median(values)
        rows[name] = {"median_s": round(med, 3), "ratio": round(med / base, 1)}
        print(f"| `{name}` | {med:.3f} | {med / base:.1f} |")
    run = rows["imr run --example polishing"]["median_s"]
    validate = rows["imr validate scene.json"]["median_s"]
    print(f"\n`imr run --example polishing` / `imr validate`: {run / validate:.2f}")
    if args.out:
        args.out.write_text(
            json.dumps({"machine": meta, "runs": args.runs, "commands": rows}, indent=2) + "\n"
        )


if __name__ == "__main__":
    main()
