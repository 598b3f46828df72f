"""From pieces to goals: each workpiece's processes in the order asked, its last
destination, what joins onto which base, and the parts kept out as goals that stay."""

from __future__ import annotations

from imr.goals.models import GoalSpec, ProcessGoal, WorkpieceGoal
from imr.planners.tolerant.pieces import Evidence, Piece
from imr.planners.tolerant.words import JOINS
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType


class Composer:
    scene: Scene
    evidence: Evidence
    _bases: set[str]

    def _compose(self, pieces: list[Piece], pick: dict[int, str]) -> GoalSpec | None:
        order: list[str] = []
        processes: dict[str, list[OperationType]] = {}
        dest: dict[str, str] = {}
        sites: dict[str, dict[OperationType, str]] = {}
        kept = {p for piece in pieces for p in piece.excluded}
        named_kept = kept & self.evidence.named
        last: list[str] = []
        previous: list[OperationType] = []
        pending: list[OperationType] = []
        for index, piece in enumerate(pieces):
            if piece.again and not piece.processes:
                piece.processes = list(previous)  # "W5 likewise", "the same once more for W5"
            if pending and piece.parts and not piece.processes:
                piece.processes = pending  # "fit: P4 + P5 into P1"
            pending = []
            if piece.processes and not piece.parts and not last and not piece.dests:
                pending = list(piece.processes)  # a heading that names the work only
                continue
            bases_only = all(p in self._bases for p in piece.parts)
            if bases_only and JOINS & set(piece.processes) and (piece.parts or piece.targets):
                scope = [*(piece.parts or last), *piece.targets]  # "..., bolt it onto W1"
            else:
                scope = piece.parts or (last if piece.processes or piece.dests else [])
            scope = [
                p for p in scope if p not in kept or (p in piece.parts and p not in named_kept)
            ]
            last = [p for p in scope if p not in piece.targets] or last
            previous = piece.processes or previous
            scope = self._joined([*scope, *piece.targets], piece.processes)
            for wp in scope:
                if wp not in order:
                    order.append(wp)
                mine = processes.setdefault(wp, [])
                mine += [op for op in piece.processes if op not in mine]
                mine[:] = [op for op in mine if op not in piece.forbidden]
                sites.setdefault(wp, {}).update(piece.sites)
                if piece.dests:
                    chosen = piece.dests[-1][0] if len(piece.dests[-1]) == 1 else pick.get(index)
                    if chosen is not None:
                        dest[wp] = chosen
        goals = [
            g
            for wp in order
            if (g := self._goal(wp, processes[wp], dest.get(wp), sites.get(wp, {})))
        ]
        goals += [
            WorkpieceGoal(workpiece=wp, stays=True)
            for wp in sorted(named_kept)
            if all(g.workpiece != wp for g in goals)
        ]
        if not any(g.processes or g.destination for g in goals):
            return None
        return GoalSpec(goals=goals)

    def _joined(self, scope: list[str], ops: list[OperationType]) -> list[str]:
        """'fit the nut and the washer into W1': of the parts named, those that go
        onto a base named beside them; the base itself receives nothing."""
        if not JOINS & set(ops):
            return scope
        onto = {w: self.scene.workpieces_by_id[w].assemble_onto for w in scope}
        bases = {w for w in scope if any(b == w for b in onto.values())}
        if not bases:
            return scope
        return [w for w in scope if onto[w] in bases]

    def _goal(
        self,
        wp: str,
        ops: list[OperationType],
        dest: str | None,
        sites: dict[OperationType, str],
    ) -> WorkpieceGoal | None:
        piece = self.scene.workpieces_by_id[wp]
        base = piece.assemble_onto
        kept = [
            op
            for op in dict.fromkeys(ops)
            if not (op in JOINS and base is None and wp in self._bases)  # parts go onto it
            and any(m.hosts(op) for m in self.scene.machines)
            and RESULT_STATE[op] not in piece.states
        ]
        if dest == self.scene.initial_location.get(wp) and not kept:
            dest = None
        if dest and any(self.scene.machines_by_id[dest].hosts(op) for op in kept):
            dest = None  # "to the jig and get bolted onto W1": where it happens
        if not kept and dest is None:
            return None
        return WorkpieceGoal(
            workpiece=wp,
            processes=[ProcessGoal(type=op, machine=sites.get(op)) for op in kept],
            destination=dest,
            onto=base if any(op in JOINS for op in kept) else None,
        )
