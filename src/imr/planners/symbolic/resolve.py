"""Clauses -> intents: for each verb, which operation on which workpieces, and what the
instruction says about machines (where to process, where to go, where they are now).

A machine after a preposition is read by what the clause can do with it:

- "from"/"off"/"out of": where the workpieces are (checked, and narrowing a description);
- "to"/"into"/"onto": the destination of a move, or where to process;
- "on"/"in"/"at": where to process if the machine hosts the clause's process; otherwise
  the destination of a move (the last such phrase); otherwise where the workpieces are;
- after "arriving", "clamped", "that are" ...: where they are;
- "via"/"through": a machine to pass on the way.

A workpiece after "onto", "to" or "with" is the part's base or mate ("weld each tab onto
the main panel"); for a move, the workpiece to join ("put the cover on the housing").
"""

from __future__ import annotations

from contextlib import suppress

from imr.errors import InstructionError
from imr.goals.intents import Intent
from imr.planners.symbolic.context import Context
from imr.planners.symbolic.lexicon import NAMED_DESTINATION, TO_BIN, words
from imr.planners.symbolic.places import PlaceReader, Places
from imr.planners.symbolic.refer import Referrer
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.syntax import Clause, Parsed, Phrase, Verb, quoted
from imr.scene.models import Scene
from imr.scene.vocabulary import MachineKind, OperationType

T = OperationType.TRANSPORT
_JOINING = frozenset(words("join attach connect fasten affix couple"))


class Resolver(PlaceReader):
    def __init__(self, scene: Scene, vocab: SceneWords, parsed: Parsed) -> None:
        self.scene, self.vocab, self.parsed = scene, vocab, parsed
        self.ctx = Context()
        self.checks: list[tuple[list[str], list[str]]] = []  # from the last object phrases
        self.notes: list[str] = []
        #: workpieces the instruction keeps out of the job, and the sentence that says so
        self.fixed: dict[str, str] = {}
        self.acted: set[str] = set()  # workpieces an earlier clause asked something of
        self.by_name: set[str] = set()  # workpieces a clause that asks something names by id
        #: processes the instruction says a workpiece must not get: "don't bevel W2"
        self.without: dict[str, tuple[set[OperationType], str]] = {}

    def intents(self) -> list[Intent]:
        per_clause: list[list[Intent]] = []
        sentence, topic = -1, None
        for index, clause in enumerate(self.parsed.clauses):
            where = quoted(self.parsed.text, *self.parsed.sentences[clause.sentence])
            ref = Referrer(self.scene, self.vocab, where)
            if clause.sentence != sentence or (
                clause.topic is not None and clause.topic is not topic
            ):
                sentence, topic = clause.sentence, clause.topic
                self.ctx.topic = self._topic(clause, ref)
            self.ctx.ahead = lambda index=index, ref=ref: self._ahead(index, ref)
            if clause.repeat:
                per_clause.append(self._repeat(index, per_clause, ref))
            else:
                per_clause.append(self._clause(clause, ref, where))
        return [intent for i in self.parsed.order for intent in per_clause[i]]

    def _left(self, clause: Clause, ref: Referrer, where: str) -> list[Intent] | None:
        """'leave them on the belt': a move there when an earlier clause worked on them
        (they are elsewhere by then); None when they stay where they are."""
        objects = self._objects(clause.objects, ref) or list(self.ctx.last)
        if not objects or not set(objects) & self.acted or set(objects) & set(self.fixed):
            return None  # "not HNG-3 though, ... leave it on Table B": it stays
        if not set(objects) <= self.acted:
            raise InstructionError(
                f"{where}: some of {', '.join(objects)} were worked on and some were not; "
                "say where each goes"
            )
        dest = self._machine_ids(clause.preps[0], ref)
        self.ctx.mention(objects)
        return [Intent(T, objects, where, "leave", dest, one=len(dest) == 1)]

    def _repeat(self, index: int, done: list[list[Intent]], ref: Referrer) -> list[Intent]:
        """'... then do the same for V2': the clauses of this sentence so far (or all that
        was asked of the workpieces of the sentence before), in their order, for others."""
        clauses = self.parsed.clauses
        here = clauses[index].sentence
        earlier = [i for i in range(index) if clauses[i].sentence == here and not clauses[i].repeat]
        if not earlier:  # all that was asked of the workpieces the sentence before was about
            before = {w for i in range(index) if clauses[i].sentence == here - 1 for x in done[i]
                      for w in x.workpieces}  # fmt: skip
            earlier = [
                i for i in range(index)
                if not clauses[i].repeat and any(set(x.workpieces) & before for x in done[i])
            ]  # fmt: skip
        if not earlier:
            raise InstructionError(f"{ref.where} repeats nothing said before it")
        objects = self._objects(clauses[index].objects, ref)
        for pp in clauses[index].preps:  # "same again for C2, on H2": its own base, checked
            bases = set(ref.refer(pp.targets[0], self.ctx).ids)
            wrong = [
                w for w in objects if self.scene.workpieces_by_id[w].assemble_onto not in bases
            ]
            if wrong:
                raise InstructionError(
                    f"{ref.where} puts {', '.join(wrong)} onto {pp.targets[0].text}, but the "
                    "scene joins it onto another part"
                )
        copies: list[Intent] = []
        for i in (i for i in self.parsed.order if i in earlier):
            for old in done[i]:
                partners = [] if old.op is not T else old.partners
                copies.append(
                    Intent(
                        old.op,
                        list(objects),
                        old.where,
                        old.verb,
                        list(old.machines),
                        old.one,
                        list(old.via),
                        partners,
                    )
                )
        self.ctx.mention(objects)
        return copies

    def _manner(self, verb: Verb, op: OperationType) -> list[str]:
        """'rough-polish' on a machine whose name says 'rough', when the scene has one."""
        if verb.manner is None:
            return []
        return [
            m.id
            for m in self.scene.machines
            if m.hosts(op) and verb.manner in m.id.lower().replace("-", " ").split()
        ]

    def _bins(self, verb: str, where: str) -> list[str]:
        """Where 'scrap', 'discard' or 'reject' sends a workpiece: the scene's bin, or the
        bins named for it ('Scrap bin', 'Reject bin')."""
        bins = [m.id for m in self.scene.machines if m.kind is MachineKind.BIN]
        named = [
            b for b in bins if {"scrap", "reject", "waste", "discard"} & set(b.lower().split())
        ]
        if not (named or bins):
            raise InstructionError(f"'{verb}' in {where} needs a bin, and the scene has none")
        return named or bins

    def _named_by(self, verb: str, where: str) -> list[str]:
        """Where 'pack it' or 'bin it' puts a workpiece: the one machine named for it
        ('Packing table', 'Quarantine box'), or for 'bin' the scene's only bin."""
        named = [
            m.id
            for m in self.scene.machines
            if any(w.startswith(verb) for w in m.id.lower().replace("-", " ").split())
        ]
        if not named and verb == "bin":
            named = [m.id for m in self.scene.machines if m.kind is MachineKind.BIN]
        if len(named) != 1:
            options = ", ".join(f"'{m}'" for m in named) or "no machine is named for it"
            raise InstructionError(f"'{verb}' in {where} does not say where: {options}; name it")
        return named

    def _topic(self, clause: Clause, ref: Referrer) -> list[str] | None:
        if clause.topic is None:
            return None
        self.ctx.topic = None
        near = Places(
            located=[(i, pp) for i in range(len(clause.topic)) for pp in clause.topic_preps]
        )  # "The plate on pallet 2 goes ...": narrowed before it must be one
        ids = self._objects(clause.topic, ref, near)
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
        self, phrases: list[Phrase], ref: Referrer, places: Places | None = None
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
        if not clause.verbs:  # a remark: it names what the next clause's pronouns mean
            self.ctx.generic = True  # "once a spacer is finished": each spacer
            near = Places(
                located=[(min(p.follows, len(clause.objects)) - 1, p) for p in clause.preps]
            )
            if clause.leave:
                moved = self._left(clause, ref, where)
                if moved is not None:
                    return moved
            try:
                objects = self._objects(clause.objects, ref, near)
                if clause.stays and not objects:
                    objects = list(self.ctx.topic or self.ctx.last)
            finally:
                self.ctx.generic = False
            if clause.without and not clause.stays:
                for w in objects or self.ctx.last:
                    self.without.setdefault(w, (set(), where))[0].update(clause.without)
            if clause.stays:
                if not objects:
                    raise InstructionError(f"{where} keeps no workpiece named before it")
                for w in objects:
                    self.fixed.setdefault(w, where)
                self.ctx.mentioned += [w for w in objects if w not in self.ctx.mentioned]
            elif objects:
                self.ctx.mention(objects)
            return []
        for robot in clause.robots:
            self._objects([robot], ref)  # refused if it names one robot
        verbs = clause.verbs
        processes = [v.op for v in verbs if v.op is not T]
        for pp in clause.preps:
            if pp.role == "by" and pp.process is not None:
                processes = [pp.process if v.base in _JOINING else v.op for v in verbs]
                processes = [p for p in processes if p is not T]
        # A first reading of the objects, for "fit each lid onto its box"; it may
        # fail where a place narrows them, and they are read again below.
        before = list(self.ctx.last)
        with suppress(InstructionError):
            self.ctx.owners = self._objects(clause.objects, ref) or None
        self.ctx.last = before  # "screw the covers onto them": them are not the covers
        places = self.places(clause, ref, processes, any(v.op is T for v in verbs))
        self.ctx.owners = None
        self.ctx.partners = places.partners  # "mount a hinge on each panel"
        self.checks = []
        objects = self._objects(clause.objects, ref, places)
        self.ctx.partners = []
        if not objects:
            objects = list(self.ctx.topic or self.ctx.last or self.ctx.later())
        for ex in places.excluded:
            gone = set(ref.refer(ex, self.ctx).ids)
            objects = [w for w in objects if w not in gone]
        if set(places.partners) & set(objects):  # "weld it onto it": onto what?
            raise InstructionError(
                f"{where} joins {', '.join(sorted(set(places.partners) & set(objects)))} onto "
                "itself; name the part it goes onto"
            )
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
        for op in clause.without:
            if op in ops or op in places.purpose:
                raise InstructionError(f"{where} asks for {op.value} and for none")
        last_move = max((i for i, op in enumerate(ops) if op is T), default=-1)
        intents: list[Intent] = []
        for i, (verb, op) in enumerate(zip(verbs, ops, strict=True)):
            if op is T and i != last_move:
                continue  # "pick up and place": one move
            intent = Intent(op, list(objects), where, verb.base)
            if op is T:
                intent.machines, intent.one, intent.via = places.dest, places.one, places.via
                intent.partners = places.partners
                if verb.base in TO_BIN and not intent.machines and not intent.partners:
                    intent.machines = self._bins(verb.base, where)  # "scrap it"
                elif verb.base in NAMED_DESTINATION and not intent.machines:
                    intent.machines, intent.one = self._named_by(verb.base, where), True
            else:
                intent.machines = places.hints.get(op, []) or self._manner(verb, op)
                intent.partners = places.partners if op in _WITH_PARTNER else []
            intent.lenient = clause.gapped
            intents.append(intent)
        for op in places.purpose:
            intents.append(Intent(op, list(objects), where, op.value, list(places.dest)))
        if clause.respectively:
            intents = [one for intent in intents for one in pairwise(intent, where)]
        if intents:
            intents[0].checks = checks
        self.acted |= set(objects)
        self.by_name |= {p.entity.id for p in clause.objects if p.entity is not None}
        self.ctx.mention(objects)
        if clause.gapped:  # "W1 to A and W2 to B, then polish them": them are both
            self.ctx.last = [*dict.fromkeys([*before, *objects])]
        for op in (*ops, *places.purpose):
            if op is not T:
                for w in objects:
                    self.ctx.gained.setdefault(w, set()).add(op)
        return intents


_WITH_PARTNER = frozenset({OperationType.WELD, OperationType.ASSEMBLE})


def _ops(verbs: list[Verb], processes: list[OperationType]) -> list[OperationType]:
    """One operation per verb: transports stay, the others take `processes` in turn."""
    it = iter(processes)
    return [T if v.op is T else next(it, v.op) for v in verbs]


def pairwise(intent: Intent, where: str) -> list[Intent]:
    """'Move W1 and W2 to A and B respectively': W1 to A, W2 to B."""
    if not intent.machines and not intent.partners:
        return [intent]
    places = intent.machines or intent.partners
    if len(places) != len(intent.workpieces):
        raise InstructionError(
            f"'respectively' in {where} pairs {len(intent.workpieces)} workpieces with "
            f"{len(places)} places"
        )
    out: list[Intent] = []
    for wp, place in zip(intent.workpieces, places, strict=True):
        one = Intent(intent.op, [wp], where, intent.verb, via=intent.via, one=True)
        if intent.machines:
            one.machines = [place]
        else:
            one.partners = [place]
        out.append(one)
    return out
