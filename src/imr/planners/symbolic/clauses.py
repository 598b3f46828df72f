"""Clauses: verbs, their objects and adjuncts, subordinate clauses ("before welding
them", "once polished") and gapped clauses ("... and W2 to the bin"), and the order in
which they are to happen (see `imr.planners.symbolic.parse` for the grammar)."""

from __future__ import annotations

from imr.errors import InstructionError
from imr.planners.symbolic.function_words import (
    ADVERBS,
    BEFORE_THAT,
    COPULAS,
    EXCEPT_WORDS,
    MODALS,
    PARTICLES,
    PREP_PARTICLES,
    REPEATS,
    SUBORDINATORS,
    THEN_WORDS,
)
from imr.planners.symbolic.lexicon import (
    NEUTRAL_ADJECTIVES,
    PROCESS_NOUNS,
    VERB_FORMS,
    VERB_PREFIXES,
    VERBS,
    is_past_participle,
    verb_form,
)
from imr.planners.symbolic.phrases import PhraseParser
from imr.planners.symbolic.syntax import Clause, Phrase, Prep, Role, Verb
from imr.planners.symbolic.tokens import Token
from imr.scene.vocabulary import OperationType

_CONNECTIVES = THEN_WORDS | BEFORE_THAT | ADVERBS | {",", ":", "-", "and", "but", "so", "first"}
_COMPOUND_WELD = frozenset({"tack", "spot", "seam"})
PATH_PARTICLES = frozenset({"down", "up", "along", "across", "over", "past", "out"})


class Order:
    """Clauses as written, and their order in time."""

    def __init__(self) -> None:
        self.clauses: list[Clause] = []
        self.order: list[int] = []
        self._last = -1

    def add(self, clause: Clause, before_last: bool = False) -> None:
        self.clauses.append(clause)
        index = len(self.clauses) - 1
        if before_last and self.order:
            self.order.insert(self._last, index)
        else:
            self.order.append(index)
            self._last = len(self.order) - 1


class ClauseParser(PhraseParser):
    _first = False  # the last clause read said "first"
    manner: str | None = None  # "fine" of "fine polish", for the next verb

    def _connectives(self) -> bool:
        before = False
        self._first = False
        while self.word() in _CONNECTIVES:
            w = self.take().word
            before = before or w in BEFORE_THAT or w == "first"
        return before

    # -- clauses -------------------------------------------------------------------------

    def _machine_follows(self) -> bool:
        if not self.starts_phrase(1):
            return False
        save = self.pos
        self.take()
        try:
            return self.kind(self.phrase()) == "machine"
        except InstructionError:
            return False
        finally:
            self.pos = save

    def repeat(self) -> Clause | None:
        """'do the same for V2', 'repeat this for W3', 'likewise for the brackets'."""
        w = self.word()
        again = int(w in ("same", "the_same") and self.word(1) == "again")  # "same again for P5"
        if w not in REPEATS or (
            w in ("repeat", "same", "likewise", "the_same")
            and not (self.word(1 + again) in ("for", "with") or w == "repeat")
        ):
            return None
        start = self.take()
        self.pos += again
        if self.word() in ("for", "with", "to"):
            self.take()
        if not self.starts_phrase():
            raise self.fail()
        objects = self.phrases()
        return self.repeated(objects, start)

    def repeated(self, objects: list[Phrase], start: Token) -> Clause:
        """The repeat for `objects`, with the base they go onto if one follows: '..., on
        H2', ', Housing 2' (checked against the scene, never a new pairing)."""
        clause = Clause([], objects, [], start.start, start.end, self.sentence, repeat=True)
        save = self.pos
        if self.word() == ",":
            self.take()
        if self.word() in ("on", "onto", "into", "to", "in"):
            self.take()
        if (self.starts_phrase() and save < self.pos) or self.word() in ("on", "onto"):
            try:
                base = self.phrase()
            except InstructionError:
                base = None
            if (
                base is not None
                and self.kind(base) == "workpiece"
                and (self.at_end() or self.word() in (",", ";"))
            ):
                clause.preps = [Prep("goal", "onto", base.start, base.end, [base])]
            else:
                self.pos = save
        else:
            self.pos = save
        clause.end = self.tokens[self.pos - 1].end
        return clause

    def clause(
        self,
        forms: tuple[str, ...],
        topic: list[Phrase] | None = None,
        topic_preps: list[Prep] | None = None,
        loose: bool = False,
    ) -> Clause:
        start = self.tok()
        assert start is not None
        verbs: list[Verb] = []
        while self.is_verb(forms=forms) or (loose and verb_form(self.word()) in forms):
            t = self.take()
            base = VERB_FORMS[t.word]
            if loose:  # "after polishing and beveling them": one form throughout
                forms = (verb_form(t.word) or "base",)
            if base in _COMPOUND_WELD and VERB_FORMS.get(self.word()) == "weld":
                base = "weld"
                self.take()
            prefix, dash, _ = t.text.lower().partition("-")
            manner = prefix if dash and prefix in VERB_PREFIXES else self.manner
            self.manner = None
            verbs.append(
                Verb(base, self.vocab.process_of(base, self.named_processes), t.text, manner)
            )
            while self.word() in PARTICLES or (
                self.word() in PREP_PARTICLES and not self.starts_phrase(1)
            ):
                self.take()
            if self.word() in ("and", ",", "or") and (
                self.is_verb(1, forms) or (loose and verb_form(self.word(1)) in forms)
            ):
                if self.take().word == "or":
                    raise self.fail()
                continue
            break
        if not verbs:
            raise self.fail(verb=True)
        objects = self.phrases() if self.starts_phrase() else []
        clause = Clause(verbs, objects, [], start.start, start.end, self.sentence)
        clause.topic, clause.topic_preps = topic, list(topic_preps or [])
        self._adjuncts(clause)
        return clause

    def _adjuncts(self, clause: Clause) -> None:
        self._first = False
        while not self.at_end():
            w = self.word()
            if w == "to" and (self.is_verb(1) or self.word(1) == "be"):
                break
            if w in ("there", "here"):  # "polish them there": the machine named last
                t = self.take()
                there = Prep("loc", w, t.start, t.end, follows=len(clause.objects), there=True)
                clause.preps.append(there)
            elif w == "respectively" or (w == "," and self.word(1) == "respectively"):
                clause.respectively = True  # "move W1 and W2 to A and B respectively"
                self.take()
                if w == ",":
                    self.take()
            elif w == "," and self.word(1) in ("without", "no") and self.word(2) in PROCESS_NOUNS:
                self.take()  # "without <process>"
            elif w in ("without", "no") and self.word(1) in PROCESS_NOUNS:
                self.take()  # "without beveling", "(no beveling required)": nothing to add
                clause.without.append(self.vocab.process_of(self.take().word, self.named_processes))
                while self.word() in ("it", "them", "needed", "required", "necessary"):
                    self.take()
            elif w in PATH_PARTICLES and self._machine_follows():
                t = self.take()  # "send them down the belt", "route it over the table"
                role: Role = "via" if w in ("over", "past", "across") else "goal"
                path = Prep(role, w, t.start, t.end, self.phrases(), follows=len(clause.objects))
                clause.preps.append(path)
            elif w in PREP_PARTICLES and not self.starts_phrase(1):
                self.take()
            elif self.is_prep():
                clause.preps.append(self.prep(follows=len(clause.objects)))
            elif clause.objects and clause.preps and self._state_relative(clause.objects[-1]):
                pass  # "the lids on tray 4 that still need welding": of the parts
            elif (
                w in PARTICLES  # "pick the plates up", "weld them together"
                or w in ADVERBS
                or (w in ("all", "both", "each") and not self.starts_phrase(1))  # "them all"
            ):
                self.take()
            elif w == "first" and self.word(1) in ("", ",", "and", "then", "before"):
                self._first = True
                self.take()
            else:
                break
        clause.end = self.tokens[self.pos - 1].end

    def _prefixed(
        self, out: Order, forms: tuple[str, ...], topic: list[Phrase] | None, tp: list[Prep]
    ) -> None:
        """'Before welding them, polish the plates': the subordinate clause comes first."""
        relation = SUBORDINATORS[self.take().word]
        sub = self._subordinate(None)
        if sub is None:
            raise self.fail()
        if self.word() == ",":
            self.take()
        if not self.is_verb(forms=forms):
            raise self.fail(verb=True)
        out.add(sub)
        main = self.clause(forms, topic, tp)
        out.add(main, before_last=relation == "before")
        self._trailing_subordinates(out, main)

    def _trailing_subordinates(self, out: Order, main: Clause) -> None:
        if self.word() in ("after", "afterwards") and self.word(1) in ("", ",", ";"):
            self.take()  # "Move it to the belt after": then, as written
        while self.word() in SUBORDINATORS:
            relation = SUBORDINATORS[self.take().word]
            sub = self._subordinate(main)
            if sub is None:
                raise self.fail()
            out.add(sub, before_last=relation == "after")

    def _subordinate(self, main: Clause | None) -> Clause | None:
        while self.word() in ("being", "having", "you", "we", "been"):
            self.take()
        if verb_form(self.word()) in ("ing", "base"):
            return self.clause(("ing", "base"), main.topic if main else None, loose=True)
        if is_past_participle(self.word()) and VERBS[VERB_FORMS[self.word()]] is not (
            OperationType.TRANSPORT
        ):  # "once polished"
            return self.clause(("past", "base"), loose=True)
        start = self.tok()
        if start is None:
            return None
        objects = self.phrases() if self.starts_phrase() else []
        while self.word() in COPULAS or self.word() in MODALS or self.word() in ("'s", "'re"):
            self.take()  # "before it's welded onto the frame"
        if objects and self.word() in NEUTRAL_ADJECTIVES:  # "once a spacer is finished"
            end = self.take()
            return Clause([], objects, [], start.start, end.end, self.sentence, remark=True)
        if objects and verb_form(self.word()) in ("third", "base"):  # "before it goes ..."
            sub = self.clause(("third", "base"), loose=True)
            sub.objects, sub.start = objects, start.start
            return sub
        if is_past_participle(self.word()) and VERBS[VERB_FORMS[self.word()]] is not (
            OperationType.TRANSPORT
        ):
            sub = self.clause(("past", "base"), loose=True)
            sub.objects, sub.start = objects, start.start
            return sub
        if objects and main is not None:  # "weld P1 before P2": the same again for P2
            gapped = Clause(main.verbs, objects, [], start.start, start.end, self.sentence)
            gapped.preps = [_shifted(p) for p in main.preps]
            self._adjuncts(gapped)
            return gapped
        return None

    def _gap(self, out: Order, main: Clause) -> bool:
        """'Move W1 to table 1 and W2 to table 2': the verbs again, for other objects."""
        save = self.pos
        before = self._connectives()
        if self.word() in ("all", "everything") and self.word(1) in EXCEPT_WORDS:
            self.pos = save  # "..., all except A2": an exception, not more work
            return False
        more = self.starts_phrase() and not self.is_verb() and not self.unknown_word()
        more = more and not (is_past_participle(self.word()) and self.is_prep(1))  # "fitted into"
        more = more and bool(main.preps or main.objects)
        if self.word() in PARTICLES and self.is_prep(1):  # "..., then back to the belt"
            self.take()
        again = self.is_prep() and main.preps and self.word() not in ("for", "by", "with")
        again = again and not (self.word() == "to" and (self.is_verb(1) or self.word(1) == "be"))
        if more or again:  # "... and W2 to the bin", "... to the buffer, then to the belt"
            start = self.tok()
            assert start is not None
            objects = self.phrases() if more else []
            gapped = Clause(main.verbs, objects, [], start.start, start.end, self.sentence)
            gapped.topic, gapped.topic_preps = main.topic, main.topic_preps
            gapped.gapped = True
            at = self.pos
            self._adjuncts(gapped)
            if self.pos == at and not objects:
                self.pos = save
                return False
            if not gapped.preps and main.preps:
                gapped.preps = [_shifted(p) for p in main.preps]
            out.add(gapped, before_last=before)
            return True
        self.pos = save
        return False


def _shifted(prep: Prep) -> Prep:
    """A copy of `prep` placed after the objects of a gapped clause."""
    return Prep(prep.role, prep.word, prep.start, prep.end, prep.targets, prep.process, 99,
                prep.descriptive)  # fmt: skip
