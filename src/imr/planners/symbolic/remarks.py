"""Sentences that begin with a remark or a heading, and "X needs polishing" (see
`imr.planners.symbolic.remark_words` for what a remark may say)."""

from __future__ import annotations

from imr.planners.symbolic.clauses import ClauseParser
from imr.planners.symbolic.function_words import (
    DETERMINERS,
    GOAL_PREPS,
    LOC_PREPS,
    NEEDS,
    NEGATIONS,
    POSSESSIVES,
    PRONOUNS,
    SOURCE_PREPS,
)
from imr.planners.symbolic.lexicon import (
    PART_NOUNS,
    PROCESS_NOUNS,
    VERB_FORMS,
    VERBS,
    is_base_process,
    is_past_participle,
    singular,
)
from imr.planners.symbolic.remark_words import harmless
from imr.planners.symbolic.syntax import Clause, Phrase, Prep, Verb
from imr.planners.symbolic.tokens import Token
from imr.scene.vocabulary import OperationType

#: Where a segment of a sentence ends: a remark, a kept part, a work-order step.
SEPARATORS = frozenset({",", ":", "-", "->", ";", "so", "but"})


class RemarkParser(ClauseParser):
    """Sentences that begin with a remark, a heading, or "X needs polishing"."""

    pending: Clause  # the clause a remark or a "needs" sentence begins with

    def _needs(self, topic: list[Phrase], preps: list[Prep]) -> Clause | None:
        """'Q2 only needs welding', 'Lid 4 needs its rim polished before ...'."""
        save = self.pos
        while self.word() in ("only", "just", "also", "still", "both", "all", "each"):
            self.take()
        light = self.word() in ("get", "gets") and self.word(1) in ("a", "an", "another")
        if (self.word() not in NEEDS and not light) or self.word(1) in NEGATIONS:
            self.pos = save
            return None
        self.take()
        start = self.tok()
        if start is None:
            self.pos = save
            return None
        if self.word() in POSSESSIVES or self.word() in DETERMINERS or self.word() in PRONOUNS:
            self.take()  # "its rim polished", "them welded": done to `topic`
            while (
                self.is_content()
                and not self._process_participle()
                and not is_base_process(self.word())  # "a weld" beside a "Weld table"
            ):
                self.take()
        verbs: list[Verb] = []
        noun = self.tokens[self.pos - 1].word in ("a", "an", "another")  # "wants a lap"
        while (
            (w := self.word()) in PROCESS_NOUNS
            or is_past_participle(w)
            or (noun and is_base_process(w))
        ):
            base = VERB_FORMS.get(w, {"assembly": "assemble"}.get(w, w))
            if VERBS.get(base) is OperationType.TRANSPORT:
                break
            verbs.append(
                Verb(base, self.vocab.process_of(w, self.named_processes), self.take().text)
            )
            while self.word() in ("and", ",", "then", "and_then") and (
                self.word(1) in PROCESS_NOUNS
                or is_past_participle(self.word(1))
                or self.word(1) == "then"
                or (self.word(1) in ("a", "an") and is_base_process(self.word(2)))
            ):
                self.take()
                if self.word() in ("a", "an"):  # "needs a bevel and then a polish"
                    self.take()
                    noun = True
        if not verbs:
            self.pos = save
            return None
        clause = Clause(verbs, topic, [], start.start, start.end, self.sentence)
        clause.preps = list(preps)  # "both plates on pallet 1 need ...": they narrow
        self._adjuncts(clause)
        return clause

    def _process_participle(self) -> bool:
        w = self.word()
        return is_past_participle(w) and VERBS[VERB_FORMS[w]] is not OperationType.TRANSPORT

    def _remark(
        self,
        topic: list[Phrase],
        start: int,
        lead: list[Token] | None = None,
        preps: list[Prep] | None = None,
    ) -> Clause | None:
        """'K3 is a spare, so ...', 'Bushing S2 is cracked; ...': the workpieces it names."""
        if not all(self._names_workpieces(p) for p in topic) or any(
            self.vocab.unknown(p.words) for p in topic
        ):
            return None  # "paint the plates red", "paint W1 red": no remarks about a "paint"
        end = self.pos
        while end < len(self.tokens) and not self._separator(end):
            end += 1
        words = [*(lead or []), *self.tokens[self.pos : end]]
        if not words or not harmless(words) or not self._machines_described(words):
            return None
        self.pos = end
        if self._separator(end):
            self.take()
            if self.word() in ("so", "then"):
                self.take()
        first = self.tokens[start]
        clause = Clause([], topic, list(preps or []), first.start, words[-1].end, self.sentence)
        clause.remark = True
        self.notes.append(f"remark: {self.span_text(words[0].start, words[-1].end)!r}")
        return clause

    def _machines_described(self, seg: list[Token]) -> bool:
        """Machines in a remark only say where something is or was ('on Pallet A',
        'off pallet 1'), never where it goes ('..., scrap bin')."""
        for i, t in enumerate(seg):
            if t.entity is None or t.entity.kind != "machine":
                continue
            j = i - 1
            while (
                j >= 0
                and seg[j].entity is None
                and (seg[j].word in DETERMINERS or self.is_content_word(seg[j].word))
            ):
                j -= 1
            before = seg[j].word if j >= 0 and seg[j].entity is None else ""
            if before not in LOC_PREPS | SOURCE_PREPS | {"by", "with", "at", "near", "beside"}:
                return False
        return True

    def is_content_word(self, word: str) -> bool:
        return word.isalpha() and word not in GOAL_PREPS and word not in SEPARATORS

    def _names_workpieces(self, ph: Phrase) -> bool:
        if ph.entity is not None:
            return ph.entity.kind == "workpiece"
        if ph.pronoun is not None or (ph.words and singular(ph.words[-1]) in PART_NOUNS):
            return True  # "it", "its face"
        return bool(ph.words) and self.vocab.workpieces_matching(ph.words) is not None

    def _separator(self, i: int) -> bool:
        t = self.tokens[i] if i < len(self.tokens) else None
        if t is None or t.entity is not None:
            return False
        nxt = self.tokens[i + 1].word if i + 1 < len(self.tokens) else ""
        return t.word == ":" or t.word == "so" or (t.word == "," and nxt in ("so", "then"))

    def _heading(self) -> Clause | None:
        """'Run brackets B1, B2 and B3 through the whole line: bevel each one ...'."""
        colon = next(
            (i for i in range(self.pos, len(self.tokens)) if self.tokens[i].word == ":"), None
        )
        if colon is None:
            return None
        for i in range(self.pos, colon):
            t = self.tokens[i]
            if t.entity is not None and t.entity.kind == "workpiece":
                lead = self.tokens[self.pos : i]
                at = self.pos
                self.pos = i
                topic = self.phrases()
                clause = self._remark(topic, start=at, lead=lead)
                if clause is not None:
                    return clause
                self.pos = at
                return None
        return None
