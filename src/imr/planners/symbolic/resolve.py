"""Clauses -> intents: for each verb, which operation on which workpieces, and what the
instruction says about machines (where to process, where to go, where they are now).

A machine after a preposition is read by what the clause can do with it:

- "from"/"off"/"out of": where the workpieces are (checked, and narrowing a description);
- "to"/"into"/"onto": the destination of a move, or where to process;
- "on"/"in"/"at": where to process if the machine hosts the clause's process; otherwise
  the destination of a move (the last such phrase); otherwise where the workpieces are;
- after "arriving", "clamped", "that are" ...: where they are;
- "via"/"through": a machine to pass on the way.

A workpiece after "onto", "to" or "with" is the part's base or mate ("weld each rib onto
the base plate"); for a move, the workpiece to join ("put the cover on the housing").
"""

from __future__ import annotations

from contextlib import suppress
from dataclasses import dataclass, field

from imr.errors import InstructionError
from imr.planners.symbolic.intents import Intent, pairwise
from imr.planners.symbolic.lexicon import LLM_HINT, words
from imr.planners.symbolic.refer import Context, Referrer
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.syntax import Clause, Parsed, Phrase, Prep, Verb, quoted
from imr.scene.models import Scene
from imr.vocabulary import OperationType

T = OperationType.TRANSPORT
_JOINING = frozenset(words("join attach connect fasten affix couple"))


@dataclass
class _Places:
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


class Resolver:
    def __init__(self, scene: Scene, vocab: SceneWords, parsed: Parsed) -> None:
        self.scene, self.vocab, self.parsed = scene, vocab, parsed
        self.ctx = Context()
        self.checks: list[tuple[list[str], list[str]]] = []  # from the last object phrases
        self.notes: list[str] = []

    def intents(self) -> list[Intent]:
        per_clause: list[list[Intent]] = []
        sentence = -1
        for index, clause in enumerate(self.parsed.clauses):
            where = quoted(self.parsed.text, *self.parsed.sentences[clause.sentence])
            ref = Referrer(self.scene, self.vocab, where)
            if clause.sentence != sentence:
                sentence = clause.sentence
                self.ctx.topic = self._topic(clause, ref)
            self.ctx.ahead = lambda index=index, ref=ref: self._ahead(index, ref)
            per_clause.append(self._clause(clause, ref, where))
        return [intent for i in self.parsed.order for intent in per_clause[i]]

    def _topic(self, clause: Clause, ref: Referrer) -> list[str] | None:
        if clause.topic is None:
            return None
        self.ctx.topic = None
        ids = self._objects(clause.topic, ref)
        for pp in clause.topic_preps:
            ids = ref.restrict(ids, pp.targets, self.ctx, " ".join(p.text for p in clause.topic))
        self.ctx.mention(ids)
        return ids

    def _ahead(self, index: int, ref: Referrer) -> list[str] | None:
        """For a pronoun before its noun: 'before welding them, polish the plates'."""
        here = self.parsed.clauses[index]
        for later in self.parsed.clauses[index + 1 :]:
            if later.sentence != here.sentence:
                return None
            if later.objects:
                saved = (list(self.ctx.mentioned), list(self.ctx.last), self.ctx.ahead)
                self.ctx.ahead = None
                try:
                    return self._objects(later.objects, ref) or None
                except InstructionError:
                    return None
                finally:
                    self.ctx.mentioned, self.ctx.last, self.ctx.ahead = saved
        return None

    def _objects(
        self, phrases: list[Phrase], ref: Referrer, places: _Places | None = None
    ) -> list[str]:
        out: list[str] = []
        checks: list[tuple[list[str], list[str]]] = []
        for index, ph in enumerate(phrases):
            at = [pp for i, pp in (places.located if places else []) if i == index]
            r = ref.refer(ph, self.ctx, at=at)
            if r.kind == "robot":
                self._robot(r.ids, ph.text, ref.where)
                continue
            if r.kind == "machines":
                raise InstructionError(
                    f"'{ph.text}' in {ref.where} is a machine; name the workpieces instead "
                    "(for example 'the workpieces on ...')"
                )
            if r.kind != "workpieces":
                continue  # "the edges", "the longitudinal seam"
            ids = r.ids
            if ph.entity is not None or ph.pronoun is not None:  # a description was narrowed
                checks += [(ids, self._machine_ids(pp, ref)) for pp in at]
            out += [w for w in ids if w not in out]
            self.ctx.last = ids  # for "each housing and its cover"
        if places is not None:
            self.checks = checks
        return out

    def _clause(self, clause: Clause, ref: Referrer, where: str) -> list[Intent]:
        for robot in clause.robots:
            self._objects([robot], ref)  # refused if it names one robot
        verbs = clause.verbs
        processes = [v.op for v in verbs if v.op is not T]
        for pp in clause.preps:
            if pp.role == "by" and pp.process is not None:
                processes = [pp.process if v.base in _JOINING else v.op for v in verbs]
                processes = [p for p in processes if p is not T]
        # A first reading of the objects, for "screw each cover onto its housing"; it may
        # fail where a place narrows them, and they are read again below.
        before = list(self.ctx.last)
        with suppress(InstructionError):
            self._objects(clause.objects, ref)
        places = self._places(clause, ref, processes, any(v.op is T for v in verbs))
        self.ctx.last = before
        self.ctx.partners = places.partners  # "mount a hinge on each panel"
        self.checks = []
        objects = self._objects(clause.objects, ref, places)
        self.ctx.partners = []
        if not objects:
            objects = list(self.ctx.topic or self.ctx.last or self.ctx.later())
        for ex in places.excluded:
            gone = set(ref.refer(ex, self.ctx).ids)
            objects = [w for w in objects if w not in gone]
        if not objects:
            raise InstructionError(
                f"'{verbs[0].text}' in {where} names no workpiece; say which (for example "
                f"'{verbs[0].base} all workpieces')"
            )
        checks = list(self.checks)
        for at, pp in places.located:
            if at < 0:
                checks.append((objects, self._machine_ids(pp, ref)))
        ops = _ops(verbs, processes)
        last_move = max((i for i, op in enumerate(ops) if op is T), default=-1)
        intents: list[Intent] = []
        for i, (verb, op) in enumerate(zip(verbs, ops, strict=True)):
            if op is T and i != last_move:
                continue  # "pick up and place": one move
            intent = Intent(op, list(objects), where, verb.base)
            if op is T:
                intent.machines, intent.one, intent.via = places.dest, places.one, places.via
                intent.partners = places.partners
            else:
                intent.machines = places.hints.get(op, [])
                intent.partners = places.partners if op in _WITH_PARTNER else []
            intents.append(intent)
        for op in places.purpose:
            intents.append(Intent(op, list(objects), where, op.value, list(places.dest)))
        if clause.respectively:
            intents = [one for intent in intents for one in pairwise(intent, where)]
        intents[0].checks = checks
        self.ctx.mention(objects)
        for op in (*ops, *places.purpose):
            if op is not T:
                for w in objects:
                    self.ctx.gained.setdefault(w, set()).add(op)
        return intents

    def _places(
        self, clause: Clause, ref: Referrer, processes: list[OperationType], moves: bool
    ) -> _Places:
        out = _Places()
        unplaced: list[tuple[Prep, list[str], bool]] = []
        for pp in clause.preps:
            if pp.process is not None:
                if pp.role == "for":
                    out.purpose.append(pp.process)
                continue
            kinds, ids, one = self._targets(pp, ref)
            out.excluded += [ex for t in pp.targets for ex in t.excluded]
            if not kinds or kinds <= {"part", "device"}:
                continue
            if kinds == {"workpieces"}:
                if pp.role in ("goal", "loc", "with") and (processes or moves):
                    out.partners += [w for w in ids if w not in out.partners]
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
            elif processes and pp.role == "goal":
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
            raise _robot(text, where)
        note = "robots are chosen by the scheduler among those able to do each operation"
        if note not in self.notes:
            self.notes.append(note)

    def _hosts(self, ids: list[str], op: OperationType) -> bool:
        return any(self.scene.machines_by_id[m].hosts(op) for m in ids)

    def _hosts_of(self, op: OperationType) -> str:
        return _names([m.id for m in self.scene.machines if m.hosts(op)]) or "none"


_WITH_PARTNER = frozenset({OperationType.WELD, OperationType.ASSEMBLE})


def _ops(verbs: list[Verb], processes: list[OperationType]) -> list[OperationType]:
    """One operation per verb: transports stay, the others take `processes` in turn."""
    it = iter(processes)
    return [T if v.op is T else next(it, v.op) for v in verbs]


def _names(ids: list[str]) -> str:
    return ", ".join(f"'{i}'" for i in ids)


def _text(pp: Prep) -> str:
    return f"{pp.word.replace('_', ' ')} " + " and ".join(t.text for t in pp.targets)


def _robot(text: str, where: str) -> InstructionError:
    return InstructionError(
        f"the symbolic planner leaves robots to the scheduler and cannot follow '{text}' in "
        f"{where}; {LLM_HINT}"
    )
