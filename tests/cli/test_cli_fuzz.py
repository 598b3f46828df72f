"""The command-line fuzz, bounded: a few cases of each kind of mistake (output places,
corrupted run folders, bad option values, bad files, odd scenes), each must end with one
line and a documented exit code, never a traceback. The full fuzz (`benchmarks/cli_fuzz.py`,
600+ cases) is a benchmark; its numbers are in benchmarks/README.md."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from benchmarks.cli_fuzz import (
    devices_intact,
    make_fixtures,
    new_workspace,
    quick_cases,
    remove_workspace,
    run_all,
)


@pytest.fixture(scope="module")
def workspace() -> Iterator[Path]:
    root = new_workspace()
    yield root
    remove_workspace(root)


def test_a_few_cases_of_every_kind_of_mistake_end_cleanly(workspace: Path) -> None:
    before = devices_intact()
    cases = quick_cases(make_fixtures(workspace))
    assert len(cases) >= 25
    results = run_all(cases, jobs=2)
    bad = [f"{r.case.kind} {r.case.name}: {r.cls}: {r.to_json().get('stderr_tail')}"
           for r in results if r.cls != "clean"]  # fmt: skip
    assert bad == [], "\n".join(bad)
    assert devices_intact() == before == []  # /dev/null and /dev/full are still devices
