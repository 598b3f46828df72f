"""Instruction -> clauses, and the order in which they are to happen.

    instruction := sentence ( (. | ! | ? | ;) sentence )*
    sentence    := [topic] clause ( connective+ ( clause | gapped ) )*
    topic       := "for" phrases (":" | ",")          -- "For both shells: ..."
                 | phrases modal* "be"                -- "W1 must be polished and ..."
    clause      := [subordinate ","] verbs [phrases] adjunct* subordinate*
    verbs       := verb ( ("and" | ",") verb )*       -- "grind and polish"
    adjunct     := prep | particle | adverb | "first" | "to" clause
    subordinate := ("before" | "after" | "once" | "when") ( gerund-clause | [phrases
                   copula] state-adjective | phrases )
    gapped      := phrases adjunct*                   -- "... and W2 on table 2"

Connectives keep the written order ("and", "then", "after that", "finally", ","),
except "before that" and "first" after an earlier clause, which put their clause before
it; "A before B" keeps it and "A after B" reverses it.
"""

from __future__ import annotations

from imr.errors import InstructionError
from imr.planners.symbolic.function_words import (
    ADVERBS,
    BEFORE_THAT,
    COPULAS,
    MODALS,
    ORDINALS,
    PARTICLES,
    PREP_PARTICLES,
    SUBORDINATORS,
    THEN_WORDS,
)
from imr.planners.symbolic.lexicon import (
    PROCESS_NOUNS,
    VERB_FORMS,
    VERBS,
    is_past_participle,
    verb_form,
)
from imr.planners.symbolic.phrases import PhraseParser
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.syntax import Clause, Parsed, Phrase, Prep, Verb
from imr.planners.symbolic.tokens import sentences, tokenize
from imr.scene.models import Scene
from imr.vocabulary import OperationType

_CONNECTIVES = THEN_WORDS | BEFORE_THAT | ADVERBS | {",", ":", "and", "but", "so", "first"}
_COMPOUND_WELD = frozenset({"tack", "spot", "seam"})


class _Order:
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


class _SentenceParser(PhraseParser):
    _first = False

    def parse(self, out: _Order) -> None:
        self._skip_markers()
        forms: tuple[str, ...] = ("base",)
        topic, topic_preps, passive = self._topic()
        if passive:
            forms = ("past",)
        first_clause = len(out.clauses)
        before, fresh = False, True
        while not self.at_end():
            save = self.pos
            before = self._connectives() or before
            fresh = fresh or self.pos > save
            if self.at_end():
                break
            if self.word() in SUBORDINATORS:
                self._prefixed(out, forms, topic, topic_preps)
                before, fresh = False, False
                continue
            clause_forms = forms
            if self.word() == "to" and (self.is_verb(1) or self.word(1) == "be"):
                self.take()
                if self.word() == "be":
                    self.take()
                    clause_forms = ("past",)
            if not self.is_verb(forms=clause_forms):
                raise self.fail(verb=fresh)
            clause = self.clause(clause_forms, topic, topic_preps)
            first = self._first
            out.add(clause, before_last=before or (first and len(out.clauses) > first_clause))
            before, fresh = False, False
            self._trailing_subordinates(out, clause)
            while self._gap(out, clause):
                self._trailing_subordinates(out, out.clauses[-1])

    def _skip_markers(self) -> None:
        if self.word().isdigit() and not self.starts_phrase(1) and self.is_verb(1):
            self.take()
        while self.word() in ADVERBS or (
            self.word() in ORDINALS and self.word() != "first" and self.word(1) == ","
        ):
            self.take()
            if self.word() == ",":
                self.take()

    def _topic(self) -> tuple[list[Phrase] | None, list[Prep], bool]:
        """'For both shells on the rack:', or the subject of a passive sentence."""
        if self.word() == "for" and self.word(1) not in PROCESS_NOUNS and self.starts_phrase(1):
            self.take()
            topic, preps = self._described()
            if self.word() in (":", ","):
                self.take()
            return topic, preps, False
        if self.is_verb() or self.word() in SUBORDINATORS or not self.starts_phrase():
            return None, [], False
        save = self.pos
        try:
            topic, preps = self._described()
        except InstructionError:
            self.pos = save
            return None, [], False
        if self.word() in MODALS:
            while self.word() in MODALS:
                self.take()
            if is_past_participle(self.word()):
                return topic, preps, True
        self.pos = save
        return None, [], False

    def _described(self) -> tuple[list[Phrase], list[Prep]]:
        topic = self.phrases()
        preps: list[Prep] = []
        while self.is_prep() and self.word() != "to":
            preps.append(self.prep(follows=len(topic), descriptive=True))
        return topic, preps

    def _connectives(self) -> bool:
        before = False
        self._first = False
        while self.word() in _CONNECTIVES:
            w = self.take().word
            before = before or w in BEFORE_THAT or w == "first"
        return before

    # -- clauses -------------------------------------------------------------------------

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
            verbs.append(Verb(base, VERBS[base], t.text))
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
            if w in PREP_PARTICLES and not self.starts_phrase(1):
                self.take()
            elif self.is_prep():
                clause.preps.append(self.prep(follows=len(clause.objects)))
            elif w in PARTICLES:
                clause.together = clause.together or w == "together"
                self.take()
            elif w in ADVERBS or (w in ("all", "both", "each") and not self.starts_phrase(1)):
                self.take()
            elif w == "first" and self.word(1) in ("", ",", "and", "then", "before"):
                self._first = True
                self.take()
            else:
                break
        clause.end = self.tokens[self.pos - 1].end

    def _prefixed(
        self, out: _Order, forms: tuple[str, ...], topic: list[Phrase] | None, tp: list[Prep]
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

    def _trailing_subordinates(self, out: _Order, main: Clause) -> None:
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
        while self.word() in COPULAS or self.word() in MODALS:
            self.take()
        if is_past_participle(self.word()) and VERBS[VERB_FORMS[self.word()]] is not (
            OperationType.TRANSPORT
        ):
            sub = self.clause(("past", "base"), loose=True)
            sub.objects, sub.start = objects, start.start
            return sub
        if objects and main is not None:  # "polish W1 before W2": the same again for W2
            gapped = Clause(main.verbs, objects, [], start.start, start.end, self.sentence)
            gapped.preps = [_shifted(p) for p in main.preps]
            self._adjuncts(gapped)
            return gapped
        return None

    def _gap(self, out: _Order, main: Clause) -> bool:
        """'Move W1 to table 1 and W2 to table 2': the verbs again, for other objects."""
        save = self.pos
        before = self._connectives()
        more = self.starts_phrase() and not self.is_verb() and not self._unknown()
        more = more and bool(main.preps or main.objects)
        again = self.is_prep() and main.preps and self.word() not in ("for", "by", "with")
        if more or again:  # "... and W2 to the bin", "... to the buffer, then to the belt"
            start = self.tok()
            assert start is not None
            objects = self.phrases() if more else []
            gapped = Clause(main.verbs, objects, [], start.start, start.end, self.sentence)
            gapped.topic, gapped.topic_preps = main.topic, main.topic_preps
            self._adjuncts(gapped)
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


def parse(text: str, scene: Scene, vocab: SceneWords) -> Parsed:
    tokens = tokenize(text, scene)
    if not any(t.is_word for t in tokens):
        raise InstructionError("the instruction is empty: say which workpieces to process")
    out = _Order()
    spans: list[tuple[int, int]] = []
    for index, sentence in enumerate(sentences(tokens)):
        spans.append((sentence[0].start, sentence[-1].end))
        _SentenceParser(text, sentence, index, vocab).parse(out)
    if not out.clauses:
        raise InstructionError(
            "the instruction has no action: say what to do with which workpieces"
        )
    return Parsed(text, out.clauses, out.order, spans)
