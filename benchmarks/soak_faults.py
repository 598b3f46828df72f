"""The fault soak: random valid cells and goals, one fault at a random skill call, the safe
stop and `imr resume`, thousands of times.

The cells and goals are those of the test suite (`tests/strategies.py`, as in
soak_e2e.py). For each case that plans (the others are refused at plan time, which
soak_e2e.py covers), a clean run lists its skill calls; one is drawn where the drawn kind
of fault can strike (a camera's call for `not_found`, a move while carrying for
`dropped`, a device's for `device_error`, any call for `robot_stopped`), with a random
stop policy. The case then runs with that fault and is resumed from the stop record, and
`tests/resume_checks.fault_and_resume` says what is wrong: the original goal not
reached, a workpiece unaccounted for, a process run twice. Anything wrong is a failure,
printed with its cell, and the script exits 1.

    .venv/bin/python -m benchmarks.soak_faults --cases 1500
"""

from __future__ import annotations

import argparse
import json
import random
import time
import traceback
from collections import Counter
from dataclasses import replace
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, given, settings

from benchmarks.common import machine_info
from imr.goals import parse_goals
from imr.pipeline import run
from imr.scene import Scene
from imr.simulator.faults import FaultAt, FaultKind
from tests.resume_checks import FAST, Outcome, fault_and_resume, fault_points
from tests.strategies import random_cells

RESULTS = Path(__file__).parent / "results"
KINDS = list(FaultKind)


def one_case(
    scene: Scene, data: dict[str, Any], rng: random.Random, tally: Counter[str], failures: list[str]
) -> None:
    goals = parse_goals(data)
    clean = run(scene, "", replace(FAST, goals=goals))
    if clean.error is not None or not clean.ok:
        tally["not run: refused at plan time"] += 1
        return
    kind = rng.choice(KINDS)
    points = fault_points(clean, kind)
    if not points:
        tally[f"not run: no call where {kind.value} can strike"] += 1
        return
    op, skill, occurrence = rng.choice(points)
    policy = rng.choice(["continue", "stop"])
    outcome = Outcome()
    try:
        problems = fault_and_resume(
            scene, goals, FaultAt(op, skill, occurrence, kind), policy, outcome
        )
    except Exception:  # a traceback: the worst outcome, kept in full
        failures.append(traceback.format_exc())
        tally["traceback"] += 1
        return
    tally[f"fault injected: {outcome.kind}"] += 1
    tally[f"policy: {policy}"] += 1
    if outcome.put_downs:
        tally["a part was put down first"] += 1
    if problems:
        tally["failure"] += 1
        if any("times" in p or "unaccounted" in p for p in problems):
            tally["lost or duplicated work"] += 1
        case = json.dumps({"scene": scene.model_dump(mode="json", exclude_defaults=True),
                           "goals": data, "fault": str(FaultAt(op, skill, occurrence, kind)),
                           "policy": policy})  # fmt: skip
        failures.append("; ".join(problems) + "\n" + case)
    elif outcome.refused:
        tally["resume refused in one line (a held part with nowhere to go)"] += 1
    elif outcome.lost:
        tally["resumed; a goal said out of reach (part dropped), the rest reached"] += 1
    elif outcome.nothing_left:
        tally["resumed; nothing was left to do"] += 1
    else:
        tally["resumed; the original goal reached"] += 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1500, help="random cells drawn")
    parser.add_argument("--seed", type=int, default=0, help="seed of the fault draws")
    parser.add_argument("--out", type=Path, default=RESULTS / "soak_faults.json")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    tally: Counter[str] = Counter()
    failures: list[str] = []
    began = time.perf_counter()

    @settings(max_examples=args.cases, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))  # fmt: skip
    @given(random_cells())
    def soak(case: tuple[Scene, dict[str, Any]]) -> None:
        one_case(*case, rng, tally, failures)

    soak()
    injected = sum(n for k, n in tally.items() if k.startswith("fault injected"))
    report = {
        "machine": machine_info(),
        "cases": args.cases,
        "runs_with_a_fault": injected,
        "wall_s": round(time.perf_counter() - began, 1),
        "outcomes": dict(sorted(tally.items())),
        "failures": tally["failure"] + tally["traceback"],
        "lost_or_duplicated_work": tally["lost or duplicated work"],
        "failure_cases": failures[:20],
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    for name, count in sorted(tally.items()):
        print(f"{count:6d}  {name}")
    print(f"{args.cases} cases, {injected} with a fault, in {report['wall_s']} s; failures "
          f"{report['failures']}, lost or duplicated work {report['lost_or_duplicated_work']}; "
          f"wrote {args.out}")  # fmt: skip
    for failure in failures[:5]:
        print(failure)
    if report["failures"]:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
