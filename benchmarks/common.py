"""Helpers shared by the benchmark scripts, so both record results the same way.

Every results file carries the machine and library versions it was measured with, since
wall times and CP-SAT's progress within a time limit depend on both.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import statistics
import sys
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from imr.solvers import SolveResult

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
LOCK = HERE.parent / "constraints.txt"


def installed(package: str) -> str | None:
    """The installed version of `package`, or None where it is not installed (PyJobShop
    is the optional `bench` extra)."""
    try:
        return version(package)
    except PackageNotFoundError:
        return None


def lock_digest() -> str | None:
    """The first 12 hex digits of constraints.txt's SHA-256: which pinned set the
    environment was installed from (None when the file is not beside the benchmarks)."""
    try:
        return hashlib.sha256(LOCK.read_bytes()).hexdigest()[:12]
    except OSError:
        return None


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo (Linux), else the architecture."""
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.machine()


def machine_info() -> dict[str, Any]:
    """What the timings depend on: interpreter, solver version, cores, and when (call it
    when the run starts)."""
    return {
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "python": platform.python_version(),
        "implementation": platform.python_implementation(),
        "ortools": version("ortools"),
        "pyjobshop": installed("pyjobshop"),
        "imr": installed("imr-llm"),
        "lock": lock_digest(),
        "cpu_count": os.cpu_count(),
        "platform": platform.platform(),
        "cpu_model": cpu_model(),
        "argv": sys.argv[1:],
    }


def measured_on(meta: dict[str, Any]) -> str:
    """The sentence every results page opens with, so timings are read in context."""
    libraries = f"Python {meta['python']}, OR-Tools {meta['ortools']}"
    if meta.get("pyjobshop"):
        libraries += f", PyJobShop {meta['pyjobshop']}"
    return (
        f"Measured {meta['date']} on {meta['cpu_count']} CPUs ({meta['cpu_model']}), "
        f"{libraries} (constraints.txt {meta.get('lock') or 'not found'}); whole run "
        f"{meta['elapsed_s']:.0f} s."
    )


def ratio_gap(makespan: int | None, reference: int | None) -> float | None:
    """makespan / reference - 1: how far above a bound or optimum (0 = on it)."""
    if makespan is None or not reference:
        return None
    return makespan / reference - 1


def result_record(result: SolveResult) -> dict[str, Any]:
    """The few numbers a benchmark keeps from a solve (not the whole schedule)."""
    return {
        "status": result.status.value,
        "makespan": result.makespan,
        "lower_bound": result.lower_bound,
        "wall_time": round(result.wall_time, 4),
        "message": result.message,
    }


def mean(values: list[float | None]) -> float | None:
    """Mean of the known values; None when there are none (e.g. no schedule found)."""
    known = [v for v in values if v is not None]
    return statistics.fmean(known) if known else None


def pct(value: float | None, digits: int = 1) -> str:
    return "-" if value is None else f"{100 * value:.{digits}f}"


def num(value: Any) -> str:
    return "-" if value is None else str(value)


def md_table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def write_outputs(out: Path, data: dict[str, Any], markdown: str) -> None:
    """JSON at `out`, Markdown beside it with the same stem."""
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    out.with_suffix(".md").write_text(markdown, encoding="utf-8")
    print(f"wrote {out} and {out.with_suffix('.md')}")
