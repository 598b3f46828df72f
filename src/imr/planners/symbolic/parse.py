"""Instruction -> clauses, and the order in which they are to happen.

    instruction := sentence ( (. | ! | ? | ;) sentence )*
    sentence    := [marker] [opening] clause ( connective+ ( clause | gapped | repeat ) )*
    opening     := "for" phrases (":" | ",")                 -- "For both shells: ..."
                 | phrases modal+ participle ...             -- "W1 must be polished and ..."
                 | ("use" | "have" | "let") robot ["to"]      -- "Use the robot to ..."
                 | robot [modal] verb ...                    -- "The robots should polish ..."
                 | phrases ["only"] "needs" process+         -- "V3 only needs polishing"
                 | phrases remark (":" | ", so" | "so" | end) -- "K3 is a spare, so ..."
                 | words phrases words ":"                   -- "Run B1 through the line: ..."
    clause      := [subordinate ","] verbs [phrases] adjunct* subordinate*
    verbs       := verb ( ("and" | "," | "and then") verb )*  -- "grind and polish"
    adjunct     := prep | particle | adverb | "first" | "there" | "respectively"
                 | ("without" | "no") process                -- "without beveling"
                 | path-particle machine                      -- "ship it down the chute"
                 | "to" clause                                -- "... to polish them"
    subordinate := ("before" | "after" | "once" | "when" | "as soon as") ( gerund-clause
                 | [phrases copula] participle | phrases copula "done" | phrases verb ...
                 | phrases )                                 -- "polish W1 before W2"
    gapped      := phrases adjunct* | prep adjunct*            -- "... and W2 on table 2"
    repeat      := ("do the same" | "repeat this" | "likewise") ("for" | "with") phrases

Connectives keep the written order ("and", "then", "after that", "finally", "meanwhile",
","), except "before that" and "first" after an earlier clause, which put their clause
before it; "A before B" keeps it and "A after B" reverses it. Remarks ask for nothing
(`imr.planners.symbolic.remark_words`); their workpieces are what the next pronoun means.
"""

from __future__ import annotations

from imr.errors import InstructionError
from imr.planners.symbolic.clauses import Order
from imr.planners.symbolic.function_words import (
    ADVERBS,
    EXCEPT_WORDS,
    GOAL_PREPS,
    MODALS,
    ORDINALS,
    SUBORDINATORS,
    THEN_WORDS,
)
from imr.planners.symbolic.lexicon import (
    PROCESS_NOUNS,
    VERB_PREFIXES,
    is_past_participle,
)
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.shopfloor import ShopFloorParser
from imr.planners.symbolic.shopfloor_words import LATER_WORDS
from imr.planners.symbolic.syntax import Parsed, Phrase, Prep
from imr.planners.symbolic.tokens import sentences, tokenize
from imr.scene.models import Scene
from imr.vocabulary import OperationType

_MANNERS = VERB_PREFIXES | frozenset({"quick", "light", "final", "good", "proper"})
_SUBJECT_MODALS = MODALS | frozenset({"can", "may", "could", "might", "would", "'ll"})
_CAUSATIVES = frozenset({"use", "have", "let", "get", "make", "ask", "tell", "instruct"})


class _SentenceParser(ShopFloorParser):
    _stuck = -1  # where the last round of the sentence loop began
    robots: list[Phrase]

    def parse(self, out: Order, forbidden: list[OperationType]) -> None:
        polite_ing = self.word() == "would_you_mind"  # "would you mind moving W1 ..."
        self._skip_markers()
        if self._forbidden(forbidden):
            return
        place = self._heading_prefix()
        start = self.pos
        before = self._connectives() and bool(out.clauses)
        forms: tuple[str, ...] = ("ing", "base") if polite_ing else ("base",)
        topic, topic_preps, mode = self._topic()
        if place and topic is None:  # "On PAL-IN, ...", "Buffer 3 - ...": the parts there
            topic, topic_preps = [Phrase(place[0].start, place[0].end, "", pronoun="all")], place
        if mode == "passive":
            forms = ("past", "third")
        elif mode in ("robot", "subject"):
            forms = ("base", "third")
        elif mode in ("needs", "remark"):
            out.add(self.pending, before_last=before or (self._first and bool(out.clauses)))
            before = False
            if mode == "needs":
                forms = ("past", "third", "base")
                self._trailing_subordinates(out, self.pending)
        elif (heading := self._heading()) is not None:
            out.add(heading, before_last=before)
            before = False
        robots = self.robots
        fresh = mode != "needs"
        while not self.at_end():
            save = self.pos
            if save == self._stuck:
                raise self.fail()  # no rule moved on from here
            self._stuck = save
            before = self._connectives() or before
            fresh = fresh or self.pos > save or self.pos == start
            if self.at_end():
                break
            if self.word() in SUBORDINATORS:
                self._prefixed(out, forms, topic, topic_preps)
                before, fresh = False, False
                continue
            again = self.repeat()
            if again is not None:
                out.add(again, before_last=before)
                before, fresh = False, False
                continue
            if self.word() == "->" and self.is_verb(1, forms):  # "bevel -> seam weld"
                self.take()
                continue
            if self._step_extras() or self._claim():
                continue
            subject = self._subject_pronoun()  # "..., then they go on the belt"
            if subject is not None:
                clause = self.clause(("base", "third"), topic, topic_preps)
                clause.objects = clause.objects or [subject]
                out.add(clause, before_last=before)
                before, fresh = False, False
                self._trailing_subordinates(out, clause)
                continue
            shop = (
                self._not_processed()
                or self._kept_object()
                or self._give()
                or self._causative()
                or self._nothing_else()
                or self._declarative()
                or self._bare_move()
            )
            if shop is not None:
                shop.topic, shop.topic_preps = topic, list(topic_preps)
                out.add(shop, before_last=before and not shop.remark)
                before, fresh = False, False
                if shop.verbs:
                    self._trailing_subordinates(out, shop)
                continue
            clause_forms = forms
            if self.word() in _MANNERS and self.is_verb(1, clause_forms):
                manner = self.take().word  # "fine polish", "quick grind": a manner
                self.manner = manner if manner in VERB_PREFIXES else None
            if self.word() == "to" and (self.is_verb(1) or self.word(1) == "be"):
                self.take()
                if self.word() == "be":
                    self.take()
                    clause_forms = ("past",)
            if not self.is_verb(forms=clause_forms):
                raise self.fail(verb=fresh)
            clause = self.clause(clause_forms, topic, topic_preps)
            clause.robots = robots
            first = self._first
            # "... first": before the clause just read, also one of an earlier sentence
            out.add(clause, before_last=before or (first and bool(out.clauses)))
            before, fresh = False, False
            self._trailing_subordinates(out, clause)
            while self._gap(out, clause):
                self._trailing_subordinates(out, out.clauses[-1])

    def _skip_markers(self) -> None:
        if self.word().isdigit() and not self.starts_phrase(1) and self.is_verb(1):
            self.take()
        if self.word() in ("only", "just") and self.starts_phrase(1):
            self.take()  # "Only W2 is needed": nothing else is asked anyway
        while self.word() in ADVERBS or (
            self.word() in ORDINALS and self.word() != "first" and self.word(1) == ","
        ):
            self.take()
            if self.word() == ",":
                self.take()

    def _topic(self) -> tuple[list[Phrase] | None, list[Prep], str]:
        """'For both shells on the rack:', the subject of a passive sentence ('W1 must be
        polished'), or a robot ('use the robot to', 'the robots should'): (topic, its
        places, 'passive' | 'robot' | '')."""
        self.robots: list[Phrase] = []
        if self.word() == "for" and self.word(1) not in PROCESS_NOUNS and self.starts_phrase(1):
            self.take()
            topic, preps = self._described()
            if self.word() in (":", ","):
                self.take()
            return topic, preps, ""
        if self.word() in _CAUSATIVES and self.starts_phrase(1):
            save = self.pos
            self.take()
            robots = self.phrases()
            if (self.word() == "to" and self.is_verb(1)) or self.is_verb():
                if self.word() == "to":
                    self.take()
                self.robots = robots
                return None, [], "robot"
            self.pos = save
        if self.word() in ("could", "can", "would", "will") and self.starts_phrase(1):
            self.take()  # "could W1 have a polish?": a request
        if self.is_verb() or self.word() in SUBORDINATORS or not self.starts_phrase():
            return None, [], ""
        save = self.pos
        try:
            topic, preps = self._described()
        except InstructionError:
            self.pos = save
            return None, [], ""
        after = self.pos
        parts = all(self._names_workpieces(p) for p in topic)
        if parts:
            if self.word() == ":" and self.word(1) in ("same", "the_same", "likewise", "ditto"):
                self.take()
            if self.word() in ("same", "the_same", "likewise", "ditto", "too"):
                self.take()  # "C2 likewise, onto H2", "C2: same, H2"
                self.pending = self.repeated(topic, self.tokens[save])
                return None, [], "remark"
            kept = self._kept_subject(topic, preps, save)  # "B2 stays on Pallet A"
            if kept is not None:
                self.pending = kept
                return None, [], "remark"
            plain = all(pp.role in ("loc", "source") for pp in preps) and not any(
                self.vocab.unknown(p.words) for p in topic
            )
            while self.word() in ADVERBS and self.word(1) in (":", "-", "->"):
                self.take()  # "Just A2 today - ..."
            if plain and self.word() in GOAL_PREPS and self.starts_phrase(1):
                return topic, preps, ""  # "W4 into the bin": a move, read next
            if plain and self.word() in (":", "-", "->") and self.pos + 1 < len(self.tokens):
                if self.word() != "->":  # "HSG-114 -> DB-2": the arrow is a move
                    self.take()
                return topic, preps, ""  # "W1: polish, then ...", "W2 - bevel it"
        modal = False
        while self.word() in _SUBJECT_MODALS or self.word() in ADVERBS or self.word() in THEN_WORDS:
            modal = modal or self.word() in MODALS
            self.take()
        if modal and is_past_participle(self.word()):
            if parts and set(self._words_between(self.pos, len(self.tokens))) & LATER_WORDS:
                self.pos = len(self.tokens)  # "The caps will be fitted later": not now
                self.pending = self._stays_clause(topic, preps, save)
                return None, [], "remark"
            return topic, preps, "passive"
        if self.is_verb(forms=("base", "third")) and all(self._robot(p) for p in topic):
            self.robots = topic  # "the robots should polish ...", "Robot 1 polishes ..."
            return None, [], "robot"
        if parts and self.is_verb(forms=("base", "third")):
            return topic, preps, "subject"  # "The flange on the right rack goes on the cart"
        self.pos = after
        needs = self._needs(topic, preps)
        if needs is not None:
            self.pending = needs
            return None, [], "needs"
        remark = self._remark(topic, start=save, preps=preps)
        if remark is not None:
            self.pending = remark
            return None, [], "remark"
        self.pos = save
        return None, [], ""

    def _robot(self, ph: Phrase) -> bool:
        if ph.entity is not None:
            return ph.entity.kind == "robot"
        return self.vocab.is_robot(ph.words)

    def _described(self) -> tuple[list[Phrase], list[Prep]]:
        """Phrases and where they are: 'G5 on the left rack and G6 on the right rack'."""
        topic = self.phrases()
        preps: list[Prep] = []
        while True:
            while self.is_prep() and self.word() not in GOAL_PREPS:
                preps.append(self.prep(follows=len(topic), descriptive=True))
                if self.word() in EXCEPT_WORDS and self.starts_phrase(1):
                    self.take()  # "Everything on pallet 1 except W3"
                    topic[-1].excluded += self.phrases()
                self._belongs(topic[-1])
            if not (preps and self.word() in (",", "and") and self.is_entity(1)):
                return topic, preps
            self.take()
            topic += self.phrases()


def parse(text: str, scene: Scene, vocab: SceneWords) -> Parsed:
    tokens = tokenize(text, scene)
    if not any(t.is_word for t in tokens):
        raise InstructionError("the instruction is empty: say which workpieces to process")
    out = Order()
    spans: list[tuple[int, int]] = []
    notes: list[str] = []
    forbidden: list[OperationType] = []
    for index, sentence in enumerate(sentences(tokens)):
        spans.append((sentence[0].start, sentence[-1].end))
        parser = _SentenceParser(text, sentence, index, vocab)
        parser.parse(out, forbidden)
        notes += parser.notes
    if all(c.remark and not c.stays for c in out.clauses):
        raise InstructionError(
            "the instruction has no action: say what to do with which workpieces"
        )
    return Parsed(text, out.clauses, out.order, spans, notes, forbidden)
