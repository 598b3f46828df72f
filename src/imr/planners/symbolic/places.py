"""What the prepositional phrases of a clause say about machines (see
`imr.planners.symbolic.resolve` for how each preposition is read)."""

from __future__ import annotations

from dataclasses import dataclass, field

from imr.errors import InstructionError
from imr.planners.symbolic.context import Context
from imr.planners.symbolic.lexicon import LLM_HINT
from imr.planners.symbolic.refer import Referrer
from imr.planners.symbolic.syntax import Clause, Phrase, Prep
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType

T = OperationType.TRANSPORT


@dataclass
class Places:
    hints: dict[OperationType, list[str]] = field(default_factory=dict)
    dest: list[str] = field(default_factory=list)
    one: bool = False
    via: list[str] = field(default_factory=list)
    partners: list[str] = field(default_factory=list)
    purpose: list[OperationType] = field(default_factory=list)
    #: where the workpieces of the object phrase at an index are (-1: all objects)
    located: list[tuple[int, Prep]] = field(default_factory=list)
    #: "... on both pallets except the brackets": the exception belongs to the objects
    excluded: list[Phrase] = field(default_factory=list)


class PlaceReader:
    scene: Scene
    ctx: Context
    notes: list[str]

    def places(
        self, clause: Clause, ref: Referrer, processes: list[OperationType], moves: bool
    ) -> Places:
        out = Places()
        unplaced: list[tuple[Prep, list[str], bool]] = []
        for pp in clause.preps:
            if pp.process is not None:
                if pp.role == "for":
                    out.purpose.append(pp.process)
                continue
            if pp.there:
                if not self.ctx.place:
                    raise InstructionError(f"'{pp.word}' in {ref.where} names no machine before it")
                kinds, ids, one = {"machines"}, list(self.ctx.place), True
            elif pp.role == "for":  # "for inspection", "for the afternoon batch"
                try:
                    kinds, ids, one = self._targets(pp, ref) if pp.targets else (set(), [], False)
                except InstructionError:
                    kinds = set()
                if kinds != {"workpieces"}:
                    self.notes.append(f"not followed: {pp.said!r}")
                    continue
            else:
                kinds, ids, one = self._targets(pp, ref)
            out.excluded += [ex for t in pp.targets for ex in t.excluded]
            if not kinds or kinds <= {"part", "device"}:
                continue
            if kinds == {"workpieces"}:
                if pp.role in ("goal", "loc", "with") and (processes or moves):
                    out.partners += [w for w in ids if w not in out.partners]
                    self.ctx.mentioned += [w for w in ids if w not in self.ctx.mentioned]
                    continue
                raise InstructionError(f"cannot place '{_text(pp)}' in {ref.where}; {LLM_HINT}")
            hosted = [op for op in processes if self._hosts(ids, op)]
            at = min(pp.follows, len(clause.objects)) - 1
            if pp.role == "source":
                out.located.append((at, pp))
            elif pp.role == "via":
                out.via = ids
            elif pp.descriptive:
                out.located.append((at, pp))
            elif hosted and not (moves and pp.role == "goal"):
                for op in hosted:
                    out.hints[op] = [m for m in ids if self.scene.machines_by_id[m].hosts(op)]
            elif moves and pp.role == "goal":
                out.dest, out.one = ids, one
            elif moves and pp.role == "loc":
                unplaced.append((pp, ids, one))
            elif processes and (pp.role == "goal" or (pp.word == "at" and self._empty(ids))):
                raise InstructionError(
                    f"{_names(ids)} in {ref.where} does not host {processes[-1].value}; "
                    f"machines that do: {self._hosts_of(processes[-1])}"
                )
            else:
                out.located.append((at, pp))
        if moves and unplaced and not out.dest:
            pp, out.dest, out.one = unplaced.pop()
        for pp, _, _ in unplaced:
            out.located.append((min(pp.follows, len(clause.objects)) - 1, pp))
        if moves and not out.dest and out.hints:
            out.dest = next(iter(out.hints.values()))
        if out.dest or out.hints:
            self.ctx.place = out.dest or next(iter(out.hints.values()))
        return out

    def _machine_ids(self, pp: Prep, ref: Referrer) -> list[str]:
        return self._targets(pp, ref)[1]

    def _targets(self, pp: Prep, ref: Referrer) -> tuple[set[str], list[str], bool]:
        kinds: set[str] = set()
        ids: list[str] = []
        one = True
        for t in pp.targets:
            r = ref.refer(t, self.ctx, machines_first=pp.role != "with")
            if r.kind == "robot":
                self._robot(r.ids, f"{pp.word} {t.text}", ref.where)
                continue
            kinds.add(r.kind)
            ids += [i for i in r.ids if i not in ids]
            one = one and r.one
        if len(kinds) > 1 and not kinds <= {"part", "device"}:
            raise InstructionError(f"cannot place '{_text(pp)}' in {ref.where}; {LLM_HINT}")
        return kinds, ids, one

    def _robot(self, ids: list[str], text: str, where: str) -> None:
        """A named robot is refused (the solver chooses robots); "the robot" is not."""
        if ids:
            raise robot_refused(text, where)
        note = "robots are chosen by the scheduler among those able to do each operation"
        if note not in self.notes:
            self.notes.append(note)

    def _hosts(self, ids: list[str], op: OperationType) -> bool:
        return any(self.scene.machines_by_id[m].hosts(op) for m in ids)

    def _empty(self, ids: list[str]) -> bool:
        """No workpiece starts there: 'weld W1 at the rack' cannot say where W1 is."""
        return not any(
            self.scene.initial_location.get(w) in ids for w in self.scene.workpieces_by_id
        )

    def _hosts_of(self, op: OperationType) -> str:
        return _names([m.id for m in self.scene.machines if m.hosts(op)]) or "none"


def _names(ids: list[str]) -> str:
    return ", ".join(f"'{i}'" for i in ids)


def _text(pp: Prep) -> str:
    return f"{pp.word.replace('_', ' ')} " + " and ".join(t.text for t in pp.targets)


def robot_refused(text: str, where: str) -> InstructionError:
    return InstructionError(
        f"the symbolic planner leaves robots to the scheduler and cannot follow '{text}' in "
        f"{where}; {LLM_HINT}"
    )
