"""An interrupted bench keeps every finished task's record and goes on from them."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path


def _bench(out: Path, *extra: str) -> subprocess.Popen[str]:
    argv = [sys.executable, "-m", "imr.cli", "bench", "--tier", "single", "--jobs", "1",
            "--out", str(out), *extra]  # fmt: skip
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_an_interrupted_bench_keeps_its_records_and_goes_on_to_the_same_table(
    tmp_path: Path,
) -> None:
    whole = tmp_path / "whole"
    assert _bench(whole).wait(timeout=300) == 0
    cut = tmp_path / "cut"
    run = _bench(cut)
    records = cut / "records.jsonl"
    deadline = time.monotonic() + 120
    while not (records.is_file() and len(records.read_text().splitlines()) >= 2):
        assert time.monotonic() < deadline and run.poll() is None, "no records came"
        time.sleep(0.1)
    run.send_signal(signal.SIGINT)
    _, stderr = run.communicate(timeout=60)
    assert run.returncode == 130, stderr
    assert "interrupted: " in stderr and "Traceback" not in stderr
    kept = records.read_text().splitlines()
    assert 2 <= len(kept) < 10
    again = _bench(cut)
    _, stderr = again.communicate(timeout=300)
    assert again.returncode == 0, stderr
    assert f"{len(kept)} records there are kept" in stderr
    assert json.loads((cut / "summary.json").read_text()) == json.loads(
        (whole / "summary.json").read_text()
    )

    def scores(folder: Path) -> list[tuple[str, str, float, float]]:
        rows = [json.loads(line) for line in (folder / "records.jsonl").read_text().splitlines()]
        return [(r["method"], r["task"], r["sr"], r["gcr"]) for r in rows]

    assert scores(cut) == scores(whole)  # the same tasks, in the same order, scored alike
    table = (whole / "table.md").read_text().split("\n\n")[0]  # the metrics (not timings)
    assert (cut / "table.md").read_text().split("\n\n")[0] == table
