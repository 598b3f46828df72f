"""Running a program against the simulated cell, step by step, in F's order.

This module runs **inside the sandbox process only** (`imr.execution.child`). It defines
the program's functions, matches each function call P_C to the operation it performs,
then walks the steps: at each step it releases what finished operations held, starts the
operations whose F-predecessors have all finished, and runs each one's function call.
Operations of one step run one after another, which cannot break each other: the
capacity rule reserves a place from the start of a transport, so what is physically on a
machine never exceeds what the schedule allowed.
"""

from __future__ import annotations

import ast
import builtins
import io
import traceback
from collections import defaultdict, deque
from dataclasses import dataclass
from typing import Any

from imr.sandbox.static import SAFE_BUILTINS, parse_source
from imr.scene.models import Scene
from imr.simulator.faults import FaultPlan, Injector
from imr.simulator.world import PROGRAM_FILENAME, ConflictError, FaultError, SkillError, World
from imr.skills import bind

_TYPE_ALIASES = {
    "transport": "transport", "transportation": "transport",
    "polish": "polish", "polishing": "polish",
    "weld": "weld", "welding": "weld",
    "bevel": "bevel", "beveling": "bevel", "bevelling": "bevel",
    "assemble": "assemble", "assembly": "assemble",
}  # fmt: skip


MAX_MESSAGE = 2_000  # characters of an error message that go back to the host


@dataclass(frozen=True)
class OpRun:
    """One operation as the executor runs it: what it is, who does it, when, after what."""

    id: str
    index: int
    type: str
    workpiece: str
    machine_1: str
    machine_2: str | None
    robot: str
    start: int
    end: int
    after: tuple[str, ...]


class ProgramFault(Exception):
    """The program's shape is wrong (calls that match no operation, and the like)."""

    def __init__(self, message: str, line: int | None = None, operation: str | None = None):
        super().__init__(message)
        self.line, self.operation = line, operation


def _program_line(exc: BaseException) -> int | None:
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if f.filename == PROGRAM_FILENAME]
    return frames[-1].lineno if frames else None


def _split(tree: ast.Module) -> tuple[ast.Module, list[ast.Call]]:
    """Definitions to execute once, and the top-level function calls P_C."""
    defs: list[ast.stmt] = []
    calls: list[ast.Call] = []
    for stmt in tree.body:
        if isinstance(stmt, ast.FunctionDef) or (
            isinstance(stmt, ast.Assign) and _is_literal(stmt.value)
        ):
            defs.append(stmt)
        elif isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Call):
            calls.append(stmt.value)
        elif isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant):
            continue  # a docstring
        else:
            raise ProgramFault(
                "top-level statements must be function definitions, function calls or constants",
                stmt.lineno,
            )
    return ast.Module(body=defs, type_ignores=[]), calls


def _is_literal(node: ast.expr) -> bool:
    try:
        ast.literal_eval(node)
    except (ValueError, TypeError, SyntaxError, RecursionError, MemoryError):
        return False
    return True


def _literal_args(call: ast.Call) -> tuple[str, list[Any]]:
    if not isinstance(call.func, ast.Name) or call.keywords:
        raise ProgramFault(
            "a function call must be name(arg, ...) with literal arguments", call.lineno
        )
    try:
        return call.func.id, [ast.literal_eval(a) for a in call.args]
    except ValueError:
        raise ProgramFault("function call arguments must be literals", call.lineno) from None


def _key(args: list[Any]) -> tuple[Any, ...] | None:
    """What a call says it does, as (type, workpiece, machine_1, machine_2, robot)."""
    if len(args) != 5 or not isinstance(args[0], str):
        return None
    if not all(a is None or isinstance(a, str) for a in args[1:]):
        return None
    return (_TYPE_ALIASES.get(args[0].strip().lower()), *args[1:])


def _assign_calls(calls: list[ast.Call], ops: list[OpRun]) -> dict[str, tuple[str, list[Any], int]]:
    """Match each function call to the first unmatched operation with the same arguments."""
    waiting: dict[tuple[Any, ...], deque[OpRun]] = defaultdict(deque)
    for o in ops:
        waiting[(o.type, o.workpiece, o.machine_1, o.machine_2, o.robot)].append(o)
    assigned: dict[str, tuple[str, list[Any], int]] = {}
    for call in calls:
        name, args = _literal_args(call)
        key = _key(args)
        queue = waiting.get(key) if key is not None else None
        if not queue:
            raise ProgramFault(
                f"function call {name}{tuple(args)!r} matches no operation of the plan "
                "(expected (type, workpiece, machine_1, machine_2, robot))",
                call.lineno,
            )
        assigned[queue.popleft().id] = (name, args, call.lineno)
    for op in ops:
        if op.id not in assigned:
            raise ProgramFault(
                f"no function call runs {op.id} ({op.type} {op.workpiece} on {op.machine_1!r} "
                f"by {op.robot!r})",
                operation=op.id,
            )
    return assigned


@dataclass
class Stop:
    """What a fault left: the operations that completed, the one it interrupted, those
    not started because they depend on it through F (or, with `stop`, all the rest)."""

    policy: str
    fault: dict[str, Any]
    completed: list[str]
    interrupted: str
    skipped: list[str]


class Engine:
    def __init__(
        self,
        scene: Scene,
        ops: list[OpRun],
        program: str,
        output_limit: int,
        faults: dict[str, Any] | None = None,
        on_fault: str = "continue",
        start: dict[str, Any] | None = None,
    ) -> None:
        self.world = World(scene)
        self.ops = sorted(ops, key=lambda o: (o.start, o.index))
        self.program = program
        self.output = io.StringIO()
        self.output_limit = output_limit
        self.faults = FaultPlan.from_json(faults) if faults else None
        self.on_fault = on_fault
        self.start = start or {}
        if self.start.get("state"):
            self.world.start_from(self.start["state"])
        self.reserved: dict[str, set[str]] = defaultdict(set)
        for wid, state in self.world.workpieces.items():
            self.reserved[state.location].add(wid)
        self.completed: list[str] = []
        self.blocked: set[str] = set()
        self.stop: Stop | None = None

    def _print(self, *args: Any, **_: Any) -> None:
        room = self.output_limit - self.output.tell()
        if room > 0:
            self.output.write((" ".join(str(a) for a in args) + "\n")[:room])

    def _namespace(self) -> dict[str, Any]:
        safe = {name: getattr(builtins, name) for name in SAFE_BUILTINS if hasattr(builtins, name)}
        safe["print"] = self._print
        return {"__builtins__": safe, **bind(self.world)}

    def _release(self, ending: list[OpRun]) -> None:
        for op in ending:
            if op.id in self.blocked:
                continue
            for machine, holder in list(self.world.busy.items()):
                if holder == op.id:
                    del self.world.busy[machine]
            if op.machine_2 is not None:
                self.reserved[op.machine_1].discard(op.workpiece)

    def _admit(self, op: OpRun, t: int, done: set[str], running: dict[str, OpRun]) -> None:
        """Run-time checks of what the schedule should have guaranteed."""
        late = [p for p in op.after if p not in done]
        if late:
            raise ConflictError(f"{op.id} starts at step {t + 1} before {', '.join(late)} finished")
        other = running.get(op.robot)
        if other is not None and other.end > t:
            raise ConflictError(f"{op.robot!r} is still doing {other.id} when {op.id} starts")
        if op.machine_2 is not None:
            cap = self.world.scene.machines_by_id[op.machine_2].capacity
            self.reserved[op.machine_2].add(op.workpiece)
            if cap is not None and len(self.reserved[op.machine_2]) > cap:
                held = ", ".join(sorted(self.reserved[op.machine_2]))
                raise ConflictError(
                    f"capacity overflow: {op.machine_2!r} holds {cap} but {held} "
                    f"have a place on it when {op.id} starts"
                )

    def run(self) -> dict[str, Any]:
        tree = parse_source(self.program, PROGRAM_FILENAME)
        defs, calls = _split(tree)
        namespace = self._namespace()
        exec(compile(defs, PROGRAM_FILENAME, "exec"), namespace)  # sandboxed: see module doc
        assigned = _assign_calls(calls, self.ops)
        self._put_down()
        if self.faults is not None and self.faults.active:
            self.world.injector = Injector(self.faults)
        machines = self.world.machine_data
        done: set[str] = set()
        running: dict[str, OpRun] = {}
        horizon = max((o.end for o in self.ops), default=0)
        starting: dict[int, list[OpRun]] = defaultdict(list)
        ending: dict[int, list[OpRun]] = defaultdict(list)
        for o in self.ops:  # already in (start, index) order
            starting[o.start].append(o)
            ending[o.end].append(o)
        for t in sorted({0, *starting, *ending}):  # nothing happens between these instants
            self._release(ending.get(t, []))
            done |= {o.id for o in ending.get(t, [])}
            for op in starting.get(t, []):
                if self._held_back(op):
                    continue
                self.world.step, self.world.operation, self.world.operation_robot = (
                    t,
                    op.id,
                    op.robot,
                )
                self._admit(op, t, done, running)
                running[op.robot] = op
                name, args, _line = assigned[op.id]
                function = namespace.get(name)
                if not callable(function):
                    raise ProgramFault(f"the program defines no function {name!r}", _line, op.id)
                try:
                    function(*[machines.get(a, a) if isinstance(a, str) else a for a in args])
                except FaultError as fault:
                    self._stopped(op, fault)
                    continue
                self.completed.append(op.id)
        self.world.operation = self.world.operation_robot = None
        return {"steps": horizon}

    def _held_back(self, op: OpRun) -> bool:
        """After a fault: nothing that depends on the failed operation through F starts
        (with the `stop` policy, nothing starts at all)."""
        if self.stop is None:
            return False
        if self.on_fault == "stop" or any(p in self.blocked for p in op.after):
            self.blocked.add(op.id)
            self.stop.skipped.append(op.id)
            return True
        return False

    def _stopped(self, op: OpRun, fault: FaultError) -> None:
        self.blocked.add(op.id)
        self.world.injector = None  # one fault per run: the cell is being stopped
        record = {
            "kind": fault.kind,
            "operation": op.id,
            "skill": fault.skill,
            "step": op.start + 1,
            "robot": op.robot,
            "message": fault.message,
            "operation_data": {
                "type": op.type,
                "workpiece": op.workpiece,
                "machine_1": op.machine_1,
                "machine_2": op.machine_2,
            },
        }
        self.stop = Stop(self.on_fault, record, self.completed, op.id, [])

    def _put_down(self) -> None:
        """Before a resumed plan: each part left in a gripper goes down where resume chose."""
        skills = bind(self.world)
        for p in self.start.get("put_downs", []):
            robot, machine = p["robot"], self.world.machine_data[p["machine"]]
            self.world.operation, self.world.operation_robot = f"put-down {p['workpiece']}", robot
            for device in sorted(self.world.robots[robot].devices_on):
                skills["control_device"](robot, device, "off", machine)
            point = skills["convert_to_robot"](robot, machine["Points"]["Place_Point"])
            skills["move_by_path"](robot, skills["motion_plan"](robot, point))
            skills["control_device"](robot, p["gripper"], "off", machine)
            self.reserved[p["machine"]].add(p["workpiece"])
        self.world.operation = self.world.operation_robot = None
        if self.start:
            self.world.initial = self.world.snapshot()["workpieces"]


def run_program(
    scene: Scene,
    ops: list[OpRun],
    program: str,
    output_limit: int = 20_000,
    faults: dict[str, Any] | None = None,
    on_fault: str = "continue",
    start: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Execute and describe the outcome as JSON-ready data (never raises for program faults)."""
    engine = Engine(scene, ops, program, output_limit, faults, on_fault, start)
    error: dict[str, Any] | None = None
    steps = 0
    try:
        steps = engine.run()["steps"]
    except SkillError as exc:
        error = _error("skill", engine, exc.message, exc, skill=exc.skill)
    except ConflictError as exc:
        error = _error("conflict", engine, str(exc), exc, skill=exc.skill)
    except ProgramFault as exc:
        error = _error("structure", engine, str(exc), exc, line=exc.line, operation=exc.operation)
    except (RecursionError, MemoryError) as exc:
        what = "recursion too deep" if isinstance(exc, RecursionError) else "memory limit reached"
        error = _error("limit", engine, what, exc)
    except Exception as exc:  # the program's own Python error: reported, never raised
        error = _error("runtime", engine, f"{type(exc).__name__}: {exc}", exc)
    world = engine.world
    stop = engine.stop
    return {
        "stop": None
        if stop is None
        else {
            "policy": stop.policy,
            "fault": stop.fault,
            "completed": stop.completed,
            "interrupted": stop.interrupted,
            "skipped": stop.skipped,
            "state": world.stop_state(),
        },
        "executable": error is None,
        "error": error,
        "steps": steps,
        "trace": world.trace,
        "final_state": world.snapshot(),
        "status": [str(f) for f in world.status()],
        "output": engine.output.getvalue(),
    }


def _error(
    kind: str,
    engine: Engine,
    message: str,
    exc: BaseException,
    *,
    skill: str | None = None,
    line: int | None = None,
    operation: str | None = None,
) -> dict[str, Any]:
    world = engine.world
    return {
        "kind": kind,
        "operation": operation or world.operation,
        "robot": world.operation_robot,
        "step": world.step + 1 if world.operation else None,
        "skill": skill,
        "line": line if line is not None else _program_line(exc),
        "message": message if len(message) <= MAX_MESSAGE else message[:MAX_MESSAGE] + " [...]",
    }
