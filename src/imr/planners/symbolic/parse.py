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
from imr.planners.symbolic.constructions import CONSTRUCTIONS, Sentence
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
    is_past_participle,
)
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.shopfloor import ShopFloorParser
from imr.planners.symbolic.shopfloor_words import LATER_WORDS
from imr.planners.symbolic.syntax import Parsed, Phrase, Prep
from imr.planners.symbolic.tokens import sentences, tokenize
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType

_SUBJECT_MODALS = MODALS | frozenset({"can", "may", "could", "might", "would", "'ll"})
_CAUSATIVES = frozenset({"use", "have", "let", "get", "make", "ask", "tell", "instruct"})


class _SentenceParser(ShopFloorParser):
    _stuck = -1  # where the last round of the sentence loop began
    read_by: list[str]  # the constructions that read this sentence's steps
    robots: list[Phrase]

    def parse(self, out: Order, forbidden: list[OperationType]) -> None:
        self.read_by = []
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
        sentence = Sentence(out, forms, topic, topic_preps, self.robots, before, mode != "needs")
        while not self.at_end():
            save = self.pos
            if save == self._stuck:
                raise self.fail()  # no construction moved on from here
            self._stuck = save
            sentence.before = self._connectives() or sentence.before
            sentence.fresh = sentence.fresh or self.pos > save or self.pos == start
            if self.at_end():
                break
            self.read_by.append(next(c.name for c in CONSTRUCTIONS if c.read(self, sentence)))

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
    read_by: list[str] = []
    for index, sentence in enumerate(sentences(tokens)):
        spans.append((sentence[0].start, sentence[-1].end))
        parser = _SentenceParser(text, sentence, index, vocab)
        parser.parse(out, forbidden)
        notes += parser.notes
        read_by += parser.read_by
    if all(c.remark and not c.stays for c in out.clauses):
        raise InstructionError(
            "the instruction has no action: say what to do with which workpieces"
        )
    return Parsed(text, out.clauses, out.order, spans, notes, forbidden, read_by)
