"""Before and after on the large lines: medians over seeds of scale_bench.py results.

Why: a single seed of a time-limited search says little, and the question is whether a
change moved the whole distribution. Give it pairs of results files (each from
`scale_bench.py --sizes 1000:24 --seeds N --time-limit T --out FILE`) with a label, and
it prints one Markdown table: per label, time limit and allocation mode, the median
CP-SAT makespan, the median proved bound, and the median gap (makespan / bound - 1).

    .venv/bin/python -m benchmarks.compare_scale before-1s=a.json after-1s=b.json ...

The bound is the best one each run proved. To compare schedules across runs whose bounds
differ, the table also gives the gap to the best bound any run proved for that line
(seed and mode), which is the same yardstick for every column.
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path
from typing import Any


def load(path: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return data


def best_bounds(files: dict[str, dict[str, Any]]) -> dict[tuple[int, str], int]:
    best: dict[tuple[int, str], int] = {}
    for data in files.values():
        for run in data["runs"]:
            key = (run["seed"], run["mode"])
            bound = run["cpsat"]["lower_bound"] or 0
            best[key] = max(best.get(key, 0), bound)
    return best


def rows(files: dict[str, dict[str, Any]]) -> list[list[str]]:
    best = best_bounds(files)
    table = []
    for label, data in files.items():
        limit = data["settings"]["time_limit"]
        for mode in ("fixed", "flexible"):
            runs = [r for r in data["runs"] if r["mode"] == mode]
            spans = [r["cpsat"]["makespan"] for r in runs]
            bounds = [r["cpsat"]["lower_bound"] for r in runs]
            own = [s / b - 1 for s, b in zip(spans, bounds, strict=True)]
            common = [r["cpsat"]["makespan"] / best[r["seed"], mode] - 1 for r in runs]
            fifo = [r["fifo"]["makespan"] for r in runs]
            times = [r["cpsat"]["wall_time"] for r in runs]
            table.append(
                [
                    label,
                    f"{limit:g} s",
                    mode,
                    str(len(runs)),
                    f"{statistics.median(fifo):g}",
                    f"{statistics.median(spans):g}",
                    f"{statistics.median(bounds):g}",
                    f"{100 * statistics.median(own):.1f} %",
                    f"{100 * statistics.median(common):.1f} %",
                    f"{statistics.median(times):.2f} s",
                ]
            )
    return table


HEADER = [
    "run",
    "limit",
    "allocation",
    "seeds",
    "FIFO makespan",
    "CP-SAT makespan",
    "proved bound",
    "gap to own bound",
    "gap to best bound",
    "CP-SAT time",
]


def main(argv: list[str]) -> int:
    files = {}
    for arg in argv:
        label, _, path = arg.partition("=")
        files[label] = load(Path(path))
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    lines += ["| " + " | ".join(row) + " |" for row in rows(files)]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
