"""The deterministic program generator: no model, the tree's conditions decide.

For each operation, the branch is chosen by evaluating node conditions against its robot,
machines and workpiece (`imr.process_tree.choose_branch`); the branch's snippets become
one execution function, shared by every operation with the same branch; each operation
gets a wrapper and a function call, as in the paper's figure. A plan of more than
`COMPACT_FROM` operations gets the compact form instead: one wrapper per execution
function, so the program grows by one short call per operation. A branch that does not fit, or fits twice, is an
error naming the operation and the nodes.
"""

from __future__ import annotations

from collections.abc import Mapping

from imr.plan.models import Operation, TaskPlan
from imr.process_tree import Context, ProcessTree, choose_branch
from imr.programs.model import (
    FROM_WRAPPER,
    TYPE_LABEL,
    ExecutionFunction,
    FunctionCall,
    Program,
    Segment,
    WrapperFunction,
)
from imr.scene.models import Scene

#: From this many operations on, wrappers are shared (see the module).
COMPACT_FROM = 100


def _context(scene: Scene, op: Operation, robot: str) -> Context:
    return Context(
        robot=scene.robots_by_id[robot],
        machine_1=scene.machines_by_id[op.machine_1],
        machine_2=scene.machines_by_id[op.machine_2] if op.machine_2 else None,
        workpiece=scene.workpieces_by_id[op.workpiece],
    )


def _label(op: Operation, robot: str) -> str:
    where = op.machine_1 if op.machine_2 is None else f"{op.machine_1} -> {op.machine_2}"
    return f"{op.id} ({op.type.value} {op.workpiece}, {where}, by {robot})"


def _function(tree: ProcessTree, name: str, op_type: str, path: list[int]) -> ExecutionFunction:
    segments = [
        Segment(node=i, description=tree.by_index[i].description, code=tree.by_index[i].snippet)
        for i in path
    ]
    return ExecutionFunction(
        name=name, params=tree.parameters(op_type), path=path, segments=segments
    )


def generate_program(
    scene: Scene, plan: TaskPlan, allocation: Mapping[str, str], tree: ProcessTree
) -> Program:
    """P for the plan's operations, each done by `allocation[op.id]`."""
    functions: dict[tuple[str, tuple[int, ...]], ExecutionFunction] = {}
    counts: dict[str, int] = {}
    wrappers: list[WrapperFunction] = []
    calls: list[FunctionCall] = []
    shared: dict[str, WrapperFunction] = {}  # the compact form: execution function -> wrapper
    compact = len(plan.operations) > COMPACT_FROM
    for i, op in enumerate(plan.operations):
        robot = allocation[op.id]
        kind = op.type.value
        path = choose_branch(tree, kind, _context(scene, op, robot), _label(op, robot))
        key = (kind, tuple(path))
        if key not in functions:
            counts[kind] = counts.get(kind, 0) + 1
            functions[key] = _function(tree, f"{kind}_{counts[kind]}", kind, path)
        target = functions[key]
        name = f"run_{target.name}" if compact else f"operation{i + 1}"
        if name not in shared:
            wrapper = WrapperFunction(
                name=name, target=target.name, arguments=[FROM_WRAPPER[p] for p in target.params]
            )
            wrappers.append(wrapper)
            if compact:
                shared[name] = wrapper
        calls.append(
            FunctionCall(
                function=name,
                operation_type=TYPE_LABEL[kind],
                workpiece=op.workpiece,
                machine_1=op.machine_1,
                machine_2=op.machine_2,
                robot=robot,
            )
        )
    return Program(execution_functions=list(functions.values()), wrappers=wrappers, calls=calls)
