"""Exact scheduling with OR-Tools CP-SAT.

One interval per operation; precedence from C; no-overlap per robot and per exclusive
machine; a cumulative per machine of finite capacity over the workpieces' stays. An
operation without a fixed robot gets one optional interval per candidate robot, exactly
one of them present, so the solver also chooses the allocation.

It starts from the best heuristic schedule (FIFO or a dispatching rule) as a hint, and
the makespan is bounded below by the relaxations of `imr.solvers.bounds`: redundant for
the search, but proved, so the result states a bound even when the search has not
improved on it. On large models (`LARGE_MODEL` operations or more) proving optimality is
out of reach within seconds and the bound comes from those relaxations anyway, so every
worker improves the schedule by large-neighbourhood search instead (CP-SAT's
`use_lns_only`): on the ~1,000-operation lines of benchmarks/scale_bench.py that finds
shorter schedules in the same time than the default portfolio.
"""

from __future__ import annotations

import math
import time
from collections import defaultdict

from ortools.sat.python import cp_model

from imr.graph.model import SOURCE, TERMINAL, DisjunctiveGraph
from imr.graph.schedule_graph import left_shift
from imr.graph.schedules import Schedule, Slot
from imr.solvers.base import SolveResult, SolverOptions, SolveStatus
from imr.solvers.bounds import heads, lower_bound, tails
from imr.solvers.dispatch import best_heuristic, sample_mwkr
from imr.solvers.line_bound import blocking_bound
from imr.solvers.linesearch import line_search

#: From this many operations on, search only for better schedules (see the module).
LARGE_MODEL = 500
#: The share of the time limit that large models spend on randomized dispatching first.
SAMPLING_SHARE = 0.4
#: The share of the time limit that large models spend on the line search instead
#: (`imr.solvers.linesearch`, one search per worker): it improves on randomized MWKR,
#: so it gets more. CP-SAT's LNS still takes a few steps off its schedule in the rest
#: (on the 1,000-operation lines, 0.85 left it no time for that and gained nothing).
LINE_SHARE = 0.6
#: Seconds per operation kept back from the search for reading and left-shifting the
#: solution, so that the whole call stays within its time limit.
FINISH_PER_OPERATION = 1e-4

_STATUS = {
    cp_model.OPTIMAL: SolveStatus.OPTIMAL,
    cp_model.FEASIBLE: SolveStatus.FEASIBLE,
    cp_model.INFEASIBLE: SolveStatus.INFEASIBLE,
}


class _Model:
    def __init__(self, graph: DisjunctiveGraph, bound: int = 0, horizon: int | None = None) -> None:
        """`bound`: a proved lower bound on the makespan; `horizon`: the makespan of a
        known schedule, so nothing longer need be looked at. With the heads and tails of
        `imr.solvers.bounds` they narrow every operation's window to where it can lie in
        a schedule no longer than that."""
        self.graph = graph
        self.model = cp_model.CpModel()
        self.horizon = graph.total_duration()
        if horizon is not None:
            self.horizon = min(self.horizon, horizon)
        self.heads, self.tails = heads(graph), tails(graph)
        self.start: dict[str, cp_model.IntVar] = {}
        self.end: dict[str, cp_model.IntVar] = {}
        self.choice: dict[str, dict[str, cp_model.IntVar]] = {}
        self.interval: dict[str, cp_model.IntervalVar] = {}
        self.makespan = self.model.new_int_var(min(bound, self.horizon), self.horizon, "makespan")
        self._operations()
        self._precedence()
        self._machines()
        self._zones()
        self._capacity()
        self.model.add_max_equality(self.makespan, list(self.end.values()))
        self.model.minimize(self.makespan)

    def _operations(self) -> None:
        m, h = self.model, self.horizon
        by_robot: dict[str, list[cp_model.IntervalVar]] = defaultdict(list)
        for n in self.graph.nodes:
            shortest = n.duration_on(n.robot) if n.robot is not None else n.duration
            earliest = self.heads[n.id]
            latest = max(earliest, h - self.tails[n.id] - shortest)
            s = m.new_int_var(earliest, latest, f"start_{n.index}")
            e = m.new_int_var(earliest + shortest, max(h, latest + shortest), f"end_{n.index}")
            self.start[n.id], self.end[n.id] = s, e
            if n.robot is not None or not n.candidates:
                interval = m.new_interval_var(s, shortest, e, f"op_{n.index}")
                self.interval[n.id] = interval
                if n.robot is not None:
                    by_robot[n.robot].append(interval)
                continue
            lits = {}
            for r in n.candidates:
                lit = m.new_bool_var(f"alloc_{n.index}_{r}")
                lits[r] = lit
                size = n.duration_on(r)
                interval_r = m.new_optional_interval_var(s, size, e, lit, f"op_{n.index}_{r}")
                by_robot[r].append(interval_r)
            m.add_exactly_one(lits.values())
            self.choice[n.id] = lits
            if n.durations:
                size_var = m.new_int_var(n.duration, h, f"size_{n.index}")
                self.interval[n.id] = m.new_interval_var(s, size_var, e, f"op_{n.index}")
            else:
                self.interval[n.id] = m.new_interval_var(s, n.duration, e, f"op_{n.index}")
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
                by_machine[n.machine_1].append(self.interval[n.id])
        for intervals in by_machine.values():
            self.model.add_no_overlap(intervals)

    def _zones(self) -> None:
        """One robot at a time in each interference zone."""
        by_zone: dict[str, list[cp_model.IntervalVar]] = defaultdict(list)
        for n in self.graph.nodes:
            for zone in self.graph.zones_of(n):
                by_zone[zone].append(self.interval[n.id])
        for intervals in by_zone.values():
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
            slots.append(Slot(n.id, start, start + n.duration_on(robot), robot))
        return Schedule.of(slots)


class CpSatSolver:
    """The time limit covers the whole call: building the model and the FIFO hint count."""

    name = "cpsat"

    def __init__(self, plain: bool = False) -> None:
        """`plain`: large models start from randomized MWKR instead of the line search
        (the behaviour before it, kept for benchmarks/line_bench.py to compare)."""
        self.plain = plain

    def solve(self, graph: DisjunctiveGraph, options: SolverOptions) -> SolveResult:
        began = time.perf_counter()
        proved = lower_bound(graph)
        large = len(graph.nodes) >= LARGE_MODEL
        if large and not self.plain:
            proved = max(proved, blocking_bound(graph))
        warm = best_heuristic(graph, options, proved)
        if large:
            if self.plain:
                until = began + SAMPLING_SHARE * options.time_limit
                sampled = sample_mwkr(graph, until, options.seed).schedule
            else:
                until = began + LINE_SHARE * options.time_limit
                sampled = line_search(graph, warm.schedule, until, options.seed, options.workers)
            if sampled is not None and (warm.makespan is None or sampled.makespan < warm.makespan):
                label = "mwkr" if self.plain else "line"
                warm = SolveResult(label, SolveStatus.FEASIBLE, sampled, proved, 0.0)
        model = _Model(graph, proved, warm.makespan)
        if warm.schedule is not None:
            model.hint(warm.schedule)
        solver = cp_model.CpSolver()
        finish = FINISH_PER_OPERATION * len(graph.nodes)
        remaining = options.time_limit - (time.perf_counter() - began) - finish
        solver.parameters.max_time_in_seconds = max(remaining, 0.01)
        solver.parameters.num_workers = max(options.workers, 1)
        solver.parameters.random_seed = options.seed
        solver.parameters.use_lns_only = large
        solver.parameters.catch_sigint_signal = False  # Ctrl-C stays with imr (its message)
        code = solver.solve(model.model)
        status = _STATUS.get(code, SolveStatus.UNKNOWN)
        if status is SolveStatus.INFEASIBLE:
            message = "no schedule satisfies the constraints (proven by CP-SAT)"
            return SolveResult(self.name, status, None, None, time.perf_counter() - began, message)
        if status is SolveStatus.UNKNOWN:
            return self._fallback(warm, options, began)
        schedule = left_shift(graph, model.read(solver))
        bound = max(proved, math.ceil(solver.best_objective_bound - 1e-6))
        if bound >= schedule.makespan:
            status = SolveStatus.OPTIMAL
        return SolveResult(self.name, status, schedule, bound, time.perf_counter() - began)

    def _fallback(self, warm: SolveResult, options: SolverOptions, began: float) -> SolveResult:
        """CP-SAT found nothing in time: keep the best heuristic schedule rather than
        nothing."""
        elapsed = time.perf_counter() - began
        if warm.schedule is None:
            message = (
                f"no schedule found within {options.time_limit:g} s "
                "(FIFO and the dispatching rules are stuck too)"
            )
            return SolveResult(
                self.name, SolveStatus.UNKNOWN, None, warm.lower_bound, elapsed, message
            )
        message = (
            f"CP-SAT found no schedule within {options.time_limit:g} s; "
            f"the {warm.solver} schedule is returned"
        )
        return SolveResult(
            self.name, SolveStatus.FEASIBLE, warm.schedule, warm.lower_bound, elapsed, message
        )
