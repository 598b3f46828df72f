"""The metrics of Section V-A, exactly, plus what the paper leaves out (side effects).

- OC: intersection over union of generated and ground-truth allocations, an allocation
  being an operation (type, workpiece, machine 1, machine 2) with its robot. A generated
  allocation matches a GT one with the same operation whose robot is the GT robot or one
  of its listed alternatives; the best matching counts (a maximum bipartite matching).
- SE: 0 if the schedule is infeasible; 1 if TS(F_gen) = TS(F_GT); otherwise
  (|O_GT| - TS(F_gen)) / (|O_GT| - TS(F_GT)) bounded to [0, 1]; and 0 unless OC = 1.
  |O_GT| is the makespan of doing every GT operation one after another; with unit
  durations, as in the paper, that is the number of operations. We use the sum of the
  GT durations so that longer operations keep the formula meaningful. When
  |O_GT| = TS(F_GT) (the GT plan is fully sequential) the fraction is undefined: a
  generated schedule then scores 1 if it meets TS(F_GT) and 0 otherwise.
- Exe: the program ran in the simulator without error.
- GCR: |Status(P_gen) ∩ Status(P_GT)| / |Status(P_GT)|.
- SR: 1 when SE = 1 and GCR = 1.
- Side effects (beyond the paper): states the program changed that the GT does not.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import networkx as nx

from imr.bench.dataset import GroundTruth
from imr.plan.models import Operation

OperationKey = tuple[str, str, str, str | None]


def operation_key(op: Operation) -> OperationKey:
    return (op.type.value, op.workpiece, op.machine_1, op.machine_2)


def operation_consistency(
    operations: Sequence[Operation], allocation: Mapping[str, str], gt: GroundTruth
) -> float:
    """OC: IoU of (operation, robot) pairs, counting alternatives as matches."""
    generated = [(operation_key(op), allocation.get(op.id)) for op in operations]
    gt_ops = gt.operations_by_id
    truth = [
        (operation_key(gt_ops[a.operation]), {a.robot, *a.alternatives}) for a in gt.allocations
    ]
    graph = nx.Graph()
    left = [("gen", i) for i in range(len(generated))]
    graph.add_nodes_from(left)
    graph.add_nodes_from(("gt", j) for j in range(len(truth)))
    for i, (key, robot) in enumerate(generated):
        for j, (gt_key, robots) in enumerate(truth):
            if key == gt_key and robot in robots:
                graph.add_edge(("gen", i), ("gt", j))
    matched = len(nx.bipartite.maximum_matching(graph, top_nodes=left)) // 2 if graph.edges else 0
    union = len(generated) + len(truth) - matched
    return matched / union if union else 1.0


def scheduling_efficiency(
    oc: float, feasible: bool, makespan: int | None, gt: GroundTruth
) -> float:
    """SE, as defined above; `makespan` is TS(F_gen)."""
    if oc < 1.0 or not feasible or makespan is None:
        return 0.0
    if makespan == gt.makespan:
        return 1.0
    serial = sum(op.duration for op in gt.operations)
    if serial == gt.makespan:
        return 0.0
    return min(1.0, max(0.0, (serial - makespan) / (serial - gt.makespan)))


def goal_condition_recall(status: Iterable[str], gt: GroundTruth) -> float:
    goal = set(gt.status)
    return len(goal & set(status)) / len(goal)


def side_effects(status: Iterable[str], gt: GroundTruth) -> list[str]:
    return sorted(set(status) - set(gt.status))


def success(se: float, gcr: float) -> float:
    return 1.0 if se == 1.0 and gcr == 1.0 else 0.0
