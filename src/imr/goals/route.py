"""Intents + scene -> the operations O and per-workpiece sequences Q.

Each workpiece is followed through the intents in order. A process happens where the
workpiece is if that machine hosts it (and a robot there can do it); otherwise on a
machine that does, preferring those the instruction named and, among equivalent ones,
the least loaded, so that the schedule can run them in parallel. Welding a part onto its
mate and assembling a part onto its base happen where the other one is (or both go to a
machine that hosts the process). Moves follow shortest paths in the machine graph.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import pairwise

from imr.errors import CannotDoError, InstructionError
from imr.goals.intents import Intent
from imr.goals.joins import check_capacity, joined, related
from imr.goals.paths import MachineGraph, able, probe, why_nobody
from imr.goals.text import listing, names
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType

T, W, A = OperationType.TRANSPORT, OperationType.WELD, OperationType.ASSEMBLE


@dataclass(frozen=True)
class Step:
    op: OperationType
    machine_1: str
    machine_2: str | None = None


@dataclass
class Routes:
    steps: dict[str, list[Step]]
    seen: list[str]  # workpieces in the order the plan first touches them
    notes: list[str] = field(default_factory=list)


class Router:
    def __init__(self, scene: Scene, fixed: frozenset[str] = frozenset()) -> None:
        self.scene = scene
        self.fixed = fixed  # workpieces that must stay where they are
        self.graph = MachineGraph(scene)
        self.loc = dict(scene.initial_location)
        self.steps: dict[str, list[Step]] = {w.id: [] for w in scene.workpieces}
        self.done = {
            w.id: {op for op, state in RESULT_STATE.items() if state in w.states}
            for w in scene.workpieces
        }
        self.load: Counter[str] = Counter()  # processes given to each machine
        self.arrivals: Counter[str] = Counter()  # workpieces sent to each machine
        self.picked: dict[str, Intent] = {}  # taken, destination not yet said
        self.seen: list[str] = []
        self.notes: list[str] = []
        self.bases: dict[str, tuple[str, str]] = {}  # base -> (a part joined onto it, where)
        self.spread: dict[OperationType, dict[str, list[str]]] = {}  # machines chosen among several

    def run(self, intents: list[Intent]) -> Routes:
        for intent in intents:
            self.step(intent)
        return self.finish()

    def step(self, intent: Intent) -> None:
        """Route one intent; an `InstructionError` says why it cannot be done."""
        self._check(intent)
        targets = intent.workpieces
        if intent.op in (W, A):
            targets = joined(self.scene, intent, self.notes)
        for wp in targets:
            self._see(wp)
            if intent.op is T:
                self._move(wp, intent)
            else:
                self._process(wp, intent)

    def finish(self) -> Routes:
        """Check what the intents left undone or overfull, and return the routes."""
        for wp, intent in self.picked.items():
            raise InstructionError(
                f"'{intent.verb}' in {intent.where} does not say where '{wp}' goes; name a "
                "destination (for example 'to the conveyor belt')"
            )
        check_capacity(self.scene, self.loc)
        self._check_blocked()
        for op, machines in self.spread.items():
            if len(machines) > 1:
                parts = [f"{m} ({_few(w)})" for m, w in machines.items()]
                self.notes.append(
                    f"{op.value} is spread over {' and '.join(parts)} so that it can run in "
                    "parallel"
                )
        return Routes(self.steps, self.seen, self.notes)

    def _check_blocked(self) -> None:
        """Refuse a visit to a machine that workpieces which never move fill for the whole
        plan: no schedule can make room there."""
        moved = {wp for wp, steps in self.steps.items() if any(s.op is T for s in steps)}
        for m in self.scene.machines:
            if m.capacity is None:
                continue
            staying = [
                w for w, at in self.scene.initial_location.items() if at == m.id and w not in moved
            ]
            visitors = [
                w for w, steps in self.steps.items() if any(s.machine_2 == m.id for s in steps)
            ]
            if len(staying) >= m.capacity and visitors:
                they = listing(staying)
                verb = "never leaves" if len(staying) == 1 else "never leave"
                room = f"{m.capacity} workpiece{'s' if m.capacity > 1 else ''}"
                raise InstructionError(
                    f"'{m.id}' holds {room}, and {they} {verb} it in this plan, so "
                    f"{visitors[0]} cannot be brought there; say where {staying[0]} goes "
                    "first, or use another machine"
                )

    def _see(self, wp: str) -> None:
        if wp not in self.seen:
            self.seen.append(wp)

    def _check(self, intent: Intent) -> None:
        for wps, machines in intent.checks:
            for wp in wps:
                began = self.scene.initial_location.get(wp)
                if self.loc.get(wp) not in machines and not (intent.lenient and began in machines):
                    on = names(machines)
                    hosts = any(self.scene.machines_by_id[m].hosts(intent.op) for m in machines)
                    why = "" if hosts else f", and {on} does not host {intent.op.value}"
                    raise InstructionError(
                        f"'{wp}' is on '{self.loc.get(wp)}' at that point, not on {on}{why} "
                        f"({intent.where})"
                    )

    # -- moves ---------------------------------------------------------------------------

    def _move(self, wp: str, intent: Intent) -> None:
        if intent.partners:
            others = [p for p in intent.partners if p != wp]
            family = related(self.scene, wp)
            mates = [p for p in others if p in family] or others
            if not mates:
                raise InstructionError(f"cannot put '{wp}' onto itself ({intent.where})")
            candidates, one = [self.loc[mates[0]]], True
        elif not intent.machines:
            self.picked[wp] = intent
            return
        else:
            candidates, one = intent.machines, intent.one
        self.picked.pop(wp, None)
        target = self._destination(wp, candidates, one, intent)
        if target == self.loc[wp]:
            self.notes.append(f"{wp} is already on {target}; no transport")
            return
        for stop in intent.via:
            self._go(wp, stop)
        self._go(wp, target)
        self.arrivals[target] += 1

    def _destination(self, wp: str, candidates: list[str], one: bool, intent: Intent) -> str:
        machines = self.scene.machines_by_id
        taking = [m for m in candidates if machines[m].hosts(T)]
        if not taking:
            raise InstructionError(
                f"{names(candidates)} takes no transports, so '{wp}' cannot be put there "
                f"({intent.where})"
            )
        here = self.loc[wp]
        if here in taking:
            return here
        reach = [(m, p) for m in taking if (p := self.graph.path(here, m)) is not None]
        if not reach:
            raise self.graph.unreachable(wp, here, taking[0])
        if one and len(reach) > 1:
            raise InstructionError(
                f"the destination in {intent.where} could be {names([m for m, _ in reach])}; "
                "name one"
            )
        near = {self.loc[r] for r in related(self.scene, wp) if r in self.loc}
        joined = [m for m, _ in reach if m in near]
        if joined:
            return joined[0]
        occupancy = Counter(self.loc.values())

        def key(item: tuple[str, list[str]]) -> tuple[bool, int, int, int]:
            m, path = item
            cap = machines[m].capacity
            return (
                cap is not None and occupancy[m] >= cap,
                self.arrivals[m],
                len(path),
                self.graph.index[m],
            )

        return min(reach, key=key)[0]

    def _go(self, wp: str, target: str) -> None:
        here = self.loc[wp]
        if here == target:
            return
        if wp in self.fixed:
            raise InstructionError(f"'{wp}' must stay on '{here}', but this needs it on '{target}'")
        if wp in self.bases and self.bases[wp][1] == here:
            part = self.bases.pop(wp)[0]
            self.notes.append(
                f"{wp} leaves {here} after {part} is joined onto it there; the plan orders each "
                f"workpiece's operations only, so the schedule may move {wp} first"
            )
        path = self.graph.path(here, target)
        if path is None:
            raise self.graph.unreachable(wp, here, target)
        self.steps[wp] += [Step(T, a, b) for a, b in pairwise(path)]
        if len(path) > 2:
            between = ", ".join(path[1:-1])
            self.notes.append(
                f"{wp} goes from {here} to {target} through {between}: no robot with a "
                "gripper reaches both"
            )
        self.loc[wp] = target
        self.picked.pop(wp, None)

    # -- processes -----------------------------------------------------------------------

    def _process(self, wp: str, intent: Intent) -> None:
        op = intent.op
        state = RESULT_STATE[op].value
        self.picked.pop(wp, None)
        if op in self.done[wp]:
            if RESULT_STATE[op] in self.scene.workpieces_by_id[wp].states:
                self.notes.append(f"{wp} is already {state}; no {op.value} operation")
            return  # (or the instruction asked twice: once is enough)
        base = self.scene.workpieces_by_id[wp].assemble_onto
        if op in (W, A) and base is not None:
            target = self._join(wp, base, intent)
        else:
            candidates = self._capable(wp, intent)
            here = self.loc[wp]
            if here in candidates:
                target = here
            else:
                target = self._nearest(wp, candidates, lambda m: self.graph.path(here, m))
                if len(candidates) > 1:
                    self.spread.setdefault(op, {}).setdefault(target, []).append(wp)
            self._go(wp, target)
        self.steps[wp].append(Step(op, target))
        self.done[wp].add(op)
        self.load[target] += 1

    def _capable(self, wp: str, intent: Intent) -> list[str]:
        """Machines that host the intent's process (among those named) and where a robot
        can do it."""
        op = intent.op
        hosts = [m.id for m in self.scene.machines if m.hosts(op)]
        if not hosts:
            raise CannotDoError(
                f"no machine of the scene hosts {op.value} (needed for {intent.where})"
            )
        if intent.machines:
            named = [m for m in hosts if m in intent.machines]
            if not named:
                raise InstructionError(
                    f"{names(intent.machines)} does not host {op.value} ({intent.where}); "
                    f"machines that do: {names(hosts)}"
                )
            hosts = named
        fit = [m for m in hosts if able(self.scene, op, wp, m)]
        if not fit:
            whys = "; ".join(f"on '{m}': {why_nobody(self.scene, probe(op, wp, m))}" for m in hosts)
            raise CannotDoError(f"no robot can {op.value} '{wp}' ({intent.where}): {whys}")
        return fit

    def _nearest(
        self, wp: str, candidates: list[str], path_to: Callable[[str], list[str] | None]
    ) -> str:
        reach = [(m, p) for m in candidates if (p := path_to(m)) is not None]
        if not reach:
            raise self.graph.unreachable(wp, self.loc[wp], candidates[0])
        return min(reach, key=lambda mp: (len(mp[1]), self.load[mp[0]], self.graph.index[mp[0]]))[0]

    def _join(self, wp: str, base: str, intent: Intent) -> str:
        """Where `wp` is welded or assembled onto `base`; both are brought there."""
        candidates = self._capable(wp, intent)
        at_base, at_part = self.loc[base], self.loc[wp]
        if at_base in candidates and not (wp in self.fixed and at_part in candidates):
            target = at_base
        elif at_part in candidates and self.graph.path(at_base, at_part) is not None:
            target = at_part
        else:
            roomy = [m for m in candidates if (self.scene.machines_by_id[m].capacity or 2) >= 2]
            if not roomy:
                raise InstructionError(
                    f"no machine that hosts {intent.op.value} holds both '{wp}' and '{base}' "
                    f"({intent.where})"
                )

            def both(m: str) -> list[str] | None:
                p, q = self.graph.path(at_part, m), self.graph.path(at_base, m)
                return None if p is None or q is None else p + q

            target = self._nearest(wp, roomy, both)
            if len(roomy) > 1:
                self.spread.setdefault(intent.op, {}).setdefault(target, []).append(wp)
        if self.loc[base] != target:
            self._see(base)
            self._go(base, target)
            self.notes.append(f"{base} ({wp} goes onto it) is brought to {target} first")
        self._go(wp, target)
        self.bases[base] = (wp, target)
        return target


def _few(names: list[str], shown: int = 6) -> str:
    """Names for a note: all of a few, or the first ones and how many in all."""
    if len(names) <= shown:
        return ", ".join(names)
    return f"{', '.join(names[:shown])}, ... ({len(names)} in all)"
