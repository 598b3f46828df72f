"""Exact scheduling with OR-Tools CP-SAT.

One interval per operation; precedence from C; no-overlap per robot and per exclusive
machine; a cumulative per machine of finite capacity over the workpieces' stays. An
operation without a fixed robot gets one optional interval per candidate robot, exactly
one of them present, so the solver also chooses the allocation. The FIFO schedule, when
FIFO finds one, is given as a hint.
"""

from __future__ import annotations

import math
import time
from collections import defaultdict

from ortools.sat.python import cp_model

from imr.graph.model import SOURCE, TERMINAL, DisjunctiveGraph
from imr.graph.schedule_graph import left_shift
from imr.schedules import Schedule, Slot
from imr.solvers.base import SolveResult, SolverOptions, SolveStatus
from imr.solvers.fifo import FifoSolver

_STATUS = {
    cp_model.OPTIMAL: SolveStatus.OPTIMAL,
    cp_model.FEASIBLE: SolveStatus.FEASIBLE,
    cp_model.INFEASIBLE: SolveStatus.INFEASIBLE,
}


class _Model:
    def __init__(self, graph: DisjunctiveGraph) -> None:
        self.graph = graph
        self.model = cp_model.CpModel()
        self.horizon = graph.total_duration()
        self.start: dict[str, cp_model.IntVar] = {}
        self.end: dict[str, cp_model.IntVar] = {}
        self.choice: dict[str, dict[str, cp_model.IntVar]] = {}
        self.makespan = self.model.new_int_var(0, self.horizon, "makespan")
        self._operations()
        self._precedence()
        self._machines()
        self._capacity()
        self.model.add_max_equality(self.makespan, list(self.end.values()))
        self.model.minimize(self.makespan)

    def _operations(self) -> None:
        m, h = self.model, self.horizon
        by_robot: dict[str, list[cp_model.IntervalVar]] = defaultdict(list)
        for n in self.graph.nodes:
            s = m.new_int_var(0, h - n.duration, f"start_{n.index}")
            e = m.new_int_var(n.duration, h, f"end_{n.index}")
            self.start[n.id], self.end[n.id] = s, e
            interval = m.new_interval_var(s, n.duration, e, f"op_{n.index}")
            if n.robot is not None:
                by_robot[n.robot].append(interval)
            elif n.candidates:
                lits = {}
                for r in n.candidates:
                    lit = m.new_bool_var(f"alloc_{n.index}_{r}")
                    lits[r] = lit
                    name = f"op_{n.index}_{r}"
                    interval_r = m.new_optional_fixed_size_interval_var(s, n.duration, lit, name)
                    by_robot[r].append(interval_r)
                m.add_exactly_one(lits.values())
                self.choice[n.id] = lits
        for intervals in by_robot.values():
            m.add_no_overlap(intervals)

    def _precedence(self) -> None:
        for arc in self.graph.conjunctive:
            if arc.tail != SOURCE and arc.head != TERMINAL:
                self.model.add(self.end[arc.tail] <= self.start[arc.head])

    def _machines(self) -> None:
        exclusive = self.graph.resources.exclusive_machines
        by_machine: dict[str, list[cp_model.IntervalVar]] = defaultdict(list)
        for n in self.graph.nodes:
            if n.processing_machine in exclusive:
                by_machine[n.machine_1].append(
                    self.model.new_interval_var(
                        self.start[n.id], n.duration, self.end[n.id], f"mach_{n.index}"
                    )
                )
        for intervals in by_machine.values():
            self.model.add_no_overlap(intervals)

    def _capacity(self) -> None:
        m = self.model
        for machine, cap in self.graph.resources.capacity.items():
            stays = self.graph.stays_on(machine)
            if len(stays) <= cap:
                continue
            intervals = []
            for k, stay in enumerate(stays):
                s = 0 if stay.enter is None else self.start[stay.enter]
                e = self.horizon if stay.leave is None else self.end[stay.leave]
                size = m.new_int_var(0, self.horizon, f"stay_{machine}_{k}")
                intervals.append(m.new_interval_var(s, size, e, f"stay_{machine}_{k}"))
            m.add_cumulative(intervals, [1] * len(intervals), cap)

    def hint(self, schedule: Schedule) -> None:
        for slot in schedule.slots:
            self.model.add_hint(self.start[slot.op], slot.start)
            for robot, lit in self.choice.get(slot.op, {}).items():
                self.model.add_hint(lit, robot == slot.robot)

    def read(self, solver: cp_model.CpSolver) -> Schedule:
        slots = []
        for n in self.graph.nodes:
            start = solver.value(self.start[n.id])
            robot = n.robot
            if n.id in self.choice:
                robot = next(r for r, lit in self.choice[n.id].items() if solver.value(lit))
            slots.append(Slot(n.id, start, start + n.duration, robot))
        return Schedule.of(slots)


class CpSatSolver:
    """The time limit covers the whole call: building the model and the FIFO hint count."""

    name = "cpsat"

    def solve(self, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult:
        began = time.perf_counter()
        model = _Model(graph)
        warm = FifoSolver().solve(graph, options)
        if warm.schedule is not None:
            model.hint(warm.schedule)
        solver = cp_model.CpSolver()
        remaining = options.time_limit - (time.perf_counter() - began)
        solver.parameters.max_time_in_seconds = max(remaining, 0.01)
        solver.parameters.num_workers = max(options.workers, 1)
        solver.parameters.random_seed = options.seed
        code = solver.solve(model.model)
        status = _STATUS.get(code, SolveStatus.UNKNOWN)
        if status is SolveStatus.INFEASIBLE:
            message = "no schedule satisfies the constraints (proven by CP-SAT)"
            return SolveResult(self.name, status, None, None, time.perf_counter() - began, message)
        if status is SolveStatus.UNKNOWN:
            return self._fallback(warm, options, began)
        schedule = left_shift(graph, model.read(solver))
        bound = math.ceil(solver.best_objective_bound - 1e-6)
        return SolveResult(self.name, status, schedule, bound, time.perf_counter() - began)

    def _fallback(self, warm: SolveResult, options: SolverOptions, began: float) -> SolveResult:
        """CP-SAT found nothing in time: keep the FIFO schedule rather than nothing."""
        elapsed = time.perf_counter() - began
        if warm.schedule is None:
            message = f"no schedule found within {options.time_limit:g} s (FIFO is stuck too)"
            return SolveResult(
                self.name, SolveStatus.UNKNOWN, None, warm.lower_bound, elapsed, message
            )
        message = f"CP-SAT found no schedule within {options.time_limit:g} s; FIFO's is returned"
        return SolveResult(
            self.name, SolveStatus.FEASIBLE, warm.schedule, warm.lower_bound, elapsed, message
        )
