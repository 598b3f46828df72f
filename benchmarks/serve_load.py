"""A load check of `imr serve`: N concurrent runs of the polishing example against the
server on 127.0.0.1, each submitted through the API and followed on its event stream to
the end, as the page does. All must complete with the goal reached; the latency of each
(submit to done) is reported as percentiles.

Why: the page must stay usable while several people (or tabs) run jobs. The server runs
jobs in a pool of workers (`--jobs`, 2 by default), so with more runs than workers the
later ones queue, and the latency is what a user waits.

    .venv/bin/python -m benchmarks.serve_load [--runs 8] [--workers 2] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import socket
import statistics
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import httpx
import uvicorn

from benchmarks.common import RESULTS, machine_info
from imr.serve import JobManager, create_app


def start_server(workers: int) -> tuple[str, uvicorn.Server, threading.Thread]:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    config = uvicorn.Config(create_app(JobManager(workers)), host="127.0.0.1", port=port,
                            log_level="warning")  # fmt: skip
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.05)
    return f"http://127.0.0.1:{port}", server, thread


def one_run(base: str, scene: dict[str, Any], goals: list[dict[str, Any]]) -> dict[str, Any]:
    """Submit, follow the events to the end; the time from submit to done."""
    began = time.perf_counter()
    with httpx.Client(base_url=base, timeout=300) as client:
        job = client.post("/api/jobs", json={"scene": scene, "goals": goals}).json()["job"]
        last: dict[str, Any] = {}
        with client.stream("GET", f"/api/jobs/{job}/events") as events:
            for line in events.iter_lines():
                if line.startswith("data: "):
                    last = json.loads(line.removeprefix("data: "))
    elapsed = time.perf_counter() - began
    ok = last.get("state") == "done" and bool((last.get("summary") or {}).get("ok"))
    return {"job": job, "seconds": round(elapsed, 3), "ok": ok, "error": last.get("error")}


def percentile(values: list[float], share: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(share * (len(ordered) - 1)))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=8, help="runs submitted at once")
    parser.add_argument("--workers", type=int, default=2, help="the server's job workers")
    parser.add_argument("--out", type=Path, default=RESULTS / "serve_load.json")
    args = parser.parse_args()
    meta = machine_info()
    base, server, thread = start_server(args.workers)
    try:
        with httpx.Client(base_url=base, timeout=60) as client:
            example = client.get("/api/examples/polishing").json()
            understood = client.post("/api/understand", json=example).json()
            single = one_run(base, example["scene"], understood["goals"])  # alone, for scale
        began = time.perf_counter()
        with ThreadPoolExecutor(max_workers=args.runs) as pool:
            runs = list(pool.map(lambda _: one_run(base, example["scene"], understood["goals"]),
                                 range(args.runs)))  # fmt: skip
        wall = time.perf_counter() - began
    finally:
        server.should_exit = True
        thread.join(timeout=10)
    seconds = [r["seconds"] for r in runs]
    report = {
        "benchmark": "serve_load",
        "machine": meta,
        "runs": args.runs,
        "workers": args.workers,
        "completed_ok": sum(r["ok"] for r in runs),
        "one_run_alone_s": single["seconds"],
        "wall_s": round(wall, 2),
        "latency_s": {
            "p50": percentile(seconds, 0.5),
            "p90": percentile(seconds, 0.9),
            "max": max(seconds),
            "mean": round(statistics.fmean(seconds), 3),
        },
        "throughput_runs_per_min": round(60 * args.runs / wall, 1),
        "each": runs,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    lat = report["latency_s"]
    print(f"{report['completed_ok']}/{args.runs} runs completed with the goal reached, "
          f"{args.workers} workers; alone {single['seconds']} s; latency p50 {lat['p50']} s, "
          f"p90 {lat['p90']} s, max {lat['max']} s; {wall:.1f} s in all; "
          f"wrote {args.out}")  # fmt: skip
    if report["completed_ok"] != args.runs:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
