"""Each metric of Section V-A on hand-computed cases, edge cases included."""

from __future__ import annotations

from typing import Any

import pytest

from imr.bench.dataset import GroundTruth
from imr.bench.metrics import (
    goal_condition_recall,
    operation_consistency,
    scheduling_efficiency,
    side_effects,
    success,
)
from imr.plan.models import Operation


def op(
    oid: str, kind: str, wp: str, m1: str, m2: str | None = None, duration: int = 1
) -> Operation:
    return Operation(id=oid, type=kind, workpiece=wp, machine_1=m1, machine_2=m2, duration=duration)


# W1: load, polish, unload; W2: load. Four GT operations, optimal makespan 3.
GT_OPS = [
    op("O1", "transport", "W1", "Pallet", "Table"),
    op("O2", "polish", "W1", "Table"),
    op("O3", "transport", "W1", "Table", "Belt"),
    op("O4", "transport", "W2", "Pallet", "Belt"),
]


def gt(
    makespan: int = 3,
    alternatives: dict[str, list[str]] | None = None,
    ops: list[Operation] | None = None,
) -> GroundTruth:
    robots = {"O1": "R1", "O2": "R2", "O3": "R3", "O4": "R1"}
    ops = ops or GT_OPS
    data: dict[str, Any] = {
        "operations": [o.model_dump(mode="json") for o in ops],
        "allocations": [
            {
                "operation": o.id,
                "robot": robots.get(o.id, "R1"),
                "alternatives": (alternatives or {}).get(o.id, []),
            }
            for o in ops
        ],
        "precedence": [
            {"workpiece": "W1", "operations": [o.id for o in ops if o.workpiece == "W1"]}
        ],
        "makespan": makespan,
        "status": ["W1 at Belt", "W1 is polished", "W2 at Belt"],
    }
    return GroundTruth.model_validate(data)


ALLOC = {"O1": "R1", "O2": "R2", "O3": "R3", "O4": "R1"}


def test_oc_is_one_for_the_ground_truth_itself() -> None:
    assert operation_consistency(GT_OPS, ALLOC, gt()) == 1.0


def test_oc_ignores_ids_and_order() -> None:
    renamed = [o.model_copy(update={"id": f"X{i}"}) for i, o in enumerate(reversed(GT_OPS))]
    alloc = {f"X{i}": ALLOC[o.id] for i, o in enumerate(reversed(GT_OPS))}
    assert operation_consistency(renamed, alloc, gt()) == 1.0


def test_oc_with_a_missing_operation_is_three_quarters() -> None:
    # 3 matched; union = 3 + 4 - 3 = 4.
    assert operation_consistency(GT_OPS[:3], ALLOC, gt()) == 3 / 4


def test_oc_with_a_wrong_robot_and_an_extra_operation() -> None:
    ops = [*GT_OPS, op("O5", "polish", "W2", "Table")]
    alloc = {**ALLOC, "O2": "R9", "O5": "R2"}
    # matched O1, O3, O4 = 3; union = 5 + 4 - 3 = 6.
    assert operation_consistency(ops, alloc, gt()) == 3 / 6


def test_oc_accepts_a_listed_alternative_robot() -> None:
    alloc = {**ALLOC, "O4": "R3"}
    assert operation_consistency(GT_OPS, alloc, gt()) == 3 / 5
    assert operation_consistency(GT_OPS, alloc, gt(alternatives={"O4": ["R3"]})) == 1.0


def test_oc_takes_the_best_match_among_identical_operations() -> None:
    # Two identical GT transports, one accepting R1 or R2, the other only R1. A greedy
    # matcher that gives R1 to the first would miss; the maximum matching finds both.
    twins = [
        op("O1", "transport", "W1", "Pallet", "Table"),
        op("O2", "transport", "W1", "Pallet", "Table"),
    ]
    truth = gt(ops=twins, alternatives={"O1": ["R2"]})
    truth = truth.model_copy(
        update={
            "allocations": [
                truth.allocations[0],
                truth.allocations[1].model_copy(update={"robot": "R1"}),
            ]
        }
    )
    assert operation_consistency(twins, {"O1": "R1", "O2": "R2"}, truth) == 1.0


def test_oc_of_nothing_generated_is_zero() -> None:
    assert operation_consistency([], {}, gt()) == 0.0


@pytest.mark.parametrize(
    ("oc", "feasible", "makespan", "expected"),
    [
        (1.0, True, 3, 1.0),  # optimal
        (1.0, True, 4, 0.0),  # (4 - 4) / (4 - 3): as bad as doing everything in sequence
        (1.0, False, 3, 0.0),  # infeasible
        (0.75, True, 3, 0.0),  # OC < 1
        (1.0, True, None, 0.0),  # no schedule
        (1.0, True, 9, 0.0),  # worse than sequential: bounded below by 0
    ],
)
def test_se_by_the_papers_formula(
    oc: float, feasible: bool, makespan: int | None, expected: float
) -> None:
    assert scheduling_efficiency(oc, feasible, makespan, gt()) == expected


def test_se_in_between() -> None:
    # 6 unit operations, optimum 2: a makespan of 4 scores (6 - 4) / (6 - 2) = 0.5.
    six = [op(f"O{i}", "transport", f"W{i}", "Pallet", "Belt") for i in range(1, 7)]
    assert scheduling_efficiency(1.0, True, 4, gt(makespan=2, ops=six)) == 0.5


def test_se_when_the_ground_truth_is_fully_sequential() -> None:
    # |O_GT| = TS(F_GT) = 4: meeting it scores 1, anything else 0 (no division by zero).
    assert scheduling_efficiency(1.0, True, 4, gt(makespan=4)) == 1.0
    assert scheduling_efficiency(1.0, True, 5, gt(makespan=4)) == 0.0


def test_se_uses_durations_for_the_sequential_makespan() -> None:
    # Durations 2, 2, 2, 2: sequential 8; optimum 6; a makespan of 7 scores 0.5.
    long = [o.model_copy(update={"duration": 2}) for o in GT_OPS]
    assert scheduling_efficiency(1.0, True, 7, gt(makespan=6, ops=long)) == 0.5


def test_gcr_side_effects_and_sr() -> None:
    truth = gt()
    status = ["W1 at Belt", "W1 is polished", "W2 is polished"]
    assert goal_condition_recall(status, truth) == 2 / 3
    assert side_effects(status, truth) == ["W2 is polished"]
    assert goal_condition_recall([], truth) == 0.0
    assert success(1.0, 1.0) == 1.0
    assert success(1.0, 2 / 3) == 0.0
    assert success(0.5, 1.0) == 0.0
