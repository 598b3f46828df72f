"""Constructions of shop-floor writing, beside the grammar of `parse` and `clauses`.

Each construction is a method below, named in this table, with its tests in
tests/planners/test_planner_shopfloor.py:

| construction       | example                                       | reads as                  |
|--------------------|-----------------------------------------------|---------------------------|
| heading            | "Late shift: ...", "WO 1234 - ..."            | nothing (noted)           |
| place heading      | "On pallet 2, polish the plates ..."          | the parts there           |
| declarative remark | "The welder was down last night, ..."         | nothing; names for "it"   |
| claim              | "W3 - beveled by hand already, ..."           | nothing                   |
| kept subject       | "W2 stays on pallet 1", "W3 is on hold"       | W2 is not touched (keep)  |
| kept object        | "Don't touch W3", "leave the others alone"    | W3 is not touched (keep)  |
| exception          | "..., all except W2", "not W5, though"        | W2 is not touched (keep)  |
| deferred           | "The caps will be fitted later"               | not touched (keep)        |
| forbidden process  | "No welding today."                           | no weld anywhere (keep)   |
| bare destination   | "... -> Belt 2", "polish, then conveyor belt"  | a move there              |
| light verb         | "give W1 a polish", "W3 gets a bevel"         | the process               |
| causative          | "get R1 welded on", "have them end up on P2"  | the process, the move     |
| no such process    | "don't bevel W2", "no work on that one"       | none for them (keep)      |
| subject pronoun    | "..., after that they go to the belt"         | a move of them            |
| work-order step    | "polish only", "no deburr"                    | the step; nothing         |

(keep): in `imr.planners.symbolic.keep`.

A construction only ever *drops* words that ask for nothing or reads them as keeping a
part out of the job; whatever it cannot place is left to the grammar, which refuses.
"""

from __future__ import annotations

from imr.errors import InstructionError
from imr.planners.symbolic.function_words import (
    ADVERBS,
    GOAL_PREPS,
    MODALS,
)
from imr.planners.symbolic.keep import KeepParser, T
from imr.planners.symbolic.lexicon import (
    STATE_ADJECTIVES,
    VERB_FORMS,
    VERBS,
    is_past_participle,
    process_word,
)
from imr.planners.symbolic.remark_words import harmless
from imr.planners.symbolic.remarks import SEPARATORS
from imr.planners.symbolic.shopfloor_words import (
    HEADING_WORDS,
    KEEP_VERBS,
    LATER_WORDS,
    STATE_VERBS,
    STAY_VERBS,
)
from imr.planners.symbolic.syntax import Clause, Phrase, Prep, Verb
from imr.planners.symbolic.tokens import Token

_CLAIM_WORDS = frozenset({"already", "by_hand", "upstream", "previously", "prev", "pre", "earlier"})


class ShopFloorParser(KeepParser):
    # -- headings and remarks --------------------------------------------------------------

    def _heading_prefix(self) -> list[Prep] | None:
        """'Late shift:', 'WO 1234 / CELL-7', 'List, pallet 2:' (the parts on
        that conveyor): words before a colon or dash that name no workpiece and ask nothing.
        Returns the places it names (empty for a plain heading), None if there is none."""
        end = next(
            (i for i, t in enumerate(self.tokens) if t.entity is None and t.word in (":", "-")),
            None,
        )
        if end is None or end >= len(self.tokens) - 1:  # a line of its own: "WO 1234 / CELL-7"
            end = len(self.tokens) if end is None else end
            if not self._heading_words(self.tokens[:end]) or any(
                t.word == "->" or t.word in GOAL_PREPS for t in self.tokens
            ):
                return None
            self.notes.append(
                f"heading: {self.span_text(self.tokens[0].start, self.tokens[-1].end)!r}"
            )
            self.pos = len(self.tokens)
            return []
        if end == 0:
            return None
        head = self.tokens[:end]
        places = [t for t in head if t.entity is not None]
        if not self._heading_words(head):
            return None
        self.notes.append(f"heading: {self.span_text(head[0].start, head[-1].end)!r}")
        self.pos = end + 1
        if len(places) > 1:
            raise self.fail()
        if places:
            t = places[0]
            here = [Phrase(t.start, t.end, t.text, entity=t.entity)]
            return [Prep("loc", "on", t.start, t.end, here, descriptive=True)]
        return []

    def _nothing_else(self) -> Clause | None:
        """'Nothing more for tray 3 today', "that's it for those": no request."""
        start = self.pos
        if not (self.word() == "nothing" or (self.word() == "that" and self.word(1) == "'s"
                                              and self.word(2) == "all")):  # fmt: skip
            return None
        end = self._segment_end()
        if any(t.entity is not None or t.word in GOAL_PREPS for t in self.tokens[start:end]):
            return None  # "nothing else goes to the belt but W1": not a remark
        self.pos = end
        return self._stays_clause([], [], start, nothing=True)

    def _subject_pronoun(self) -> Phrase | None:
        """'..., after that they go to the belt', 'so it can go on to ...':
        a pronoun subject before its verb; the verb's object."""
        if self.word() not in ("it", "they"):
            return None
        k = 1
        while self.word(k) in MODALS | ADVERBS | {
            "can",
            "will",
            "'ll",
            "then",
            "both",
            "all",
            "only",
        }:
            k += 1
        if not self.is_verb(k, ("base", "third")):
            return None
        ph = self.phrase()
        self.pos += k - 1
        return ph

    @staticmethod
    def _heading_words(head: list[Token]) -> bool:
        """Whether `head` is only heading words ("Late shift", "For the day crew"),
        codes ("WO 4471", "WZ-3") and machines: it names no part and asks nothing."""
        for t in head:
            if t.entity is not None:
                if t.entity.kind != "machine":
                    return False
                continue
            code = any(c.isdigit() for c in t.text) or (t.text.isupper() and len(t.text) <= 4)
            if not (t.word in HEADING_WORDS or code or not t.is_word or t.word == "'s"):
                return False
        return True

    def _declarative(self) -> Clause | None:
        """'The welder was down last night', 'W2 is bent', 'W3 came back from
        final inspection with a crack': a segment that states and asks nothing. Its
        workpieces are what the next pronoun means."""
        start = self.pos
        end = self._segment_end()
        seg = self.tokens[start:end]
        if len(seg) < 2 or not any(t.entity is None and t.word in STATE_VERBS for t in seg[1:]):
            return None
        first = seg[0]
        if first.entity is None and (
            VERB_FORMS.get(first.word) is not None or first.word in KEEP_VERBS | {"leave"}
        ):
            return None  # an imperative
        k = next(i for i, t in enumerate(seg) if i and t.entity is None and t.word in STATE_VERBS)
        if any(
            t.entity is None
            and (self.is_prep(start + i - self.pos) or (i and t.word in ("it", "them")))
            for i, t in enumerate(seg[:k])
        ):
            return None  # "Put it in QB-1, it's ...": an imperative before the statement
        words = {t.word for t in seg if t.entity is None}
        about_parts = first.entity is not None or first.word in ("it", "they", "them")
        kept = LATER_WORDS | STAY_VERBS | {"hold"} if about_parts else frozenset()
        if words & (kept | {"->"}) or not harmless(seg):
            return None  # "The caps will be fitted later" keeps them out: not a remark
        if not self._machines_described(seg):
            return None
        objects = [
            Phrase(t.start, t.end, t.text, entity=t.entity)
            for t in seg
            if t.entity is not None and t.entity.kind == "workpiece"
        ]
        try:  # "The plates weren't started": what the next "them" means
            subject = self.phrases()
            if all(self._names_workpieces(p) for p in subject):
                objects = subject
        except InstructionError:
            pass
        self.pos = end
        clause = Clause([], objects, [], first.start, seg[-1].end, self.sentence, remark=True)
        self.notes.append(f"remark: {self.span_text(first.start, seg[-1].end)!r}")
        return clause

    def _claim(self) -> bool:
        """'beveled by hand already', 'already beveled and fine', 'pre-beveled
        upstream': a process said to be done, in a work-order step."""
        end = self._segment_end()
        seg = self.tokens[self.pos : end]
        words = {t.word for t in seg if t.entity is None}
        lead = [t.word for t in seg[:2]]
        participle = any(is_past_participle(w) and VERBS[VERB_FORMS[w]] is not T for w in lead)
        rest = [t for t in seg if not (t.entity is None and t.word in STATE_ADJECTIVES)]
        if not (participle and words & _CLAIM_WORDS) or not harmless(rest):
            return False
        self.notes.append(f"remark: {self.span_text(seg[0].start, seg[-1].end)!r}")
        self.pos = end
        return True

    # -- work-order steps ------------------------------------------------------------------

    def _bare_move(self) -> Clause | None:
        """'-> Belt 2', 'then conveyor belt', 'straight into the scrap bin', 'into the
        rework bin with it': a destination where a verb would be, read as a move there."""
        start = self.pos
        arrow = self.word() == "->"
        if arrow:
            self.take()
        while self.word() in ADVERBS or self.word() in ("out", "back", "then"):
            self.take()
        prep = self.word() if self.word() in GOAL_PREPS | {"on", "in"} else None
        if prep is not None:
            self.take()
        if not self.starts_phrase():
            self.pos = start
            return None
        at = self.pos
        try:
            target = self.phrase()
        except InstructionError:
            self.pos = start
            return None
        if self.kind(target) != "machine" or self.vocab.is_robot(target.words):
            self.pos = start
            return None
        if not (arrow or prep or self.at_end() or self.word() in SEPARATORS):
            self.pos = start
            return None
        if not (arrow or prep) and target.words and process_word(target.words[-1]):
            self.pos = start  # "fine polishing" can name a table too: here a process, not a place
            return None
        first = self.tokens[start]
        verb = Verb("move", T, first.text)
        goal = Prep("goal", prep or "to", self.tokens[at].start, target.end, [target])
        clause = Clause([verb], [], [goal], first.start, target.end, self.sentence)
        if self.word() == "with" and self.word(1) in ("it", "them"):  # "into the bin with it"
            self.take()
            clause.objects = [self.phrase()]
        self._adjuncts(clause)
        return clause

    def _parts_after(self, verbs: tuple[str, ...]) -> list[Phrase] | None:
        """The workpieces after one of `verbs` ("give them ...", "get W1 ..."), read on;
        None, and nothing read, when no such verb and parts are here."""
        start = self.pos
        if self.word() not in verbs or not self.starts_phrase(1):
            return None
        self.take()
        try:
            objects = self.phrases()
        except InstructionError:
            objects = []
        if not objects or not all(self._names_workpieces(p) for p in objects):
            self.pos = start
            return None
        return objects

    def _give(self) -> Clause | None:
        """'give it a weld', 'give the lids a quick bevel': the process, on them."""
        start = self.pos
        objects = self._parts_after(("give", "gave"))
        if objects is None:
            return None
        if self.word() not in ("a", "an", "another"):
            self.pos = start
            return None
        k = 1
        while self.word(k) in ("quick", "light", "good", "final", "proper", "fresh", "new"):
            k += 1
        op = self._process_word(k)
        if op is None:
            self.pos = start
            return None
        t = self.tokens[self.pos + k]
        self.pos += k + 1
        base = VERB_FORMS.get(t.word, t.word)
        verb = Verb(base, self.vocab.process_of(t.word, self.named_processes), t.text)
        clause = Clause([verb], objects, [], self.tokens[start].start, t.end, self.sentence)
        self._adjuncts(clause)
        return clause

    def _causative(self) -> Clause | None:
        """'get R1 and R2 welded onto B1', 'have W1 polished', 'have them end up
        on the belt': the process (or the move) on those parts."""
        start = self.pos
        objects = self._parts_after(("get", "have", "gets", "has"))
        if objects is None:
            return None
        if self.word() == "end" and self.word(1) == "up" and self.is_prep(2):
            t = self.take()
            self.take()
            clause = Clause([Verb("move", T, t.text)], objects, [], t.start, t.end, self.sentence)
            self._adjuncts(clause)
            return clause
        if not (is_past_participle(self.word()) and self._process_word() is not None) and not (
            is_past_participle(self.word()) and VERB_FORMS.get(self.word()) in ("put", "moved")
        ):
            self.pos = start
            return None
        clause = self.clause(("past",), loose=True)
        clause.objects = objects
        return clause

    def _step_extras(self) -> bool:
        """'only' after a step ('polish only'), 'no deburr' in a step list: nothing to do."""
        if self.word() in ("only", "just"):
            self.take()
            return True
        if self.word() in ("no", "without") and self._process_word(1) is not None:
            self.take()
            self.take()
            return True
        return False
