"""Noun phrases and prepositional phrases.

phrase  := [quantifier] [determiner] ( pronoun | [count] [ordinals] words* [name]
           [numbers] ) ["'s" part-words | "of" phrase] modifier* [except phrases]
modifier:= (descriptive-word+ | "that"/"which" copula) prep phrases
phrases := phrase ( ("," | "and" | "then" | "as well as" | "plus")+ phrase )*
prep    := preposition ( process-noun | phrases )
"""

from __future__ import annotations

from typing import cast

from imr.errors import InstructionError
from imr.planners.symbolic.function_words import (
    ADVERBS,
    COORDINATORS,
    COPULAS,
    DESCRIPTIVE,
    DETERMINERS,
    EXCEPT_WORDS,
    NUMBERS,
    ORDINALS,
    POSSESSIVES,
    PREP_ROLES,
    PRONOUN_WORDS,
    QUANTIFIER_OF,
    QUANTIFIERS,
    RELATIVES,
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
from imr.planners.symbolic.syntax import Phrase, Prep, Role
from imr.planners.symbolic.wordclass import WordClasses
from imr.scene.vocabulary import OperationType


class PhraseParser(WordClasses):
    # -- phrases -------------------------------------------------------------------------

    def phrase(self) -> Phrase:
        first = self.tok()
        assert first is not None
        ph = Phrase(first.start, first.end, "")
        self._leading(ph)
        head = self.tok()
        if not self._pronoun(ph):
            self._body(ph)
        body_end = self.tokens[self.pos - 1].end
        ph = self._trailing(ph)
        last = self.tokens[self.pos - 1]
        ph.end = max(ph.end, last.end)
        ph.text = self.span_text(ph.start, ph.end)
        start = head.start if head is not None and head.start < body_end else ph.start
        ph.name = self.span_text(start, body_end)
        return ph

    def _leading(self, ph: Phrase) -> None:
        while True:
            w = self.word()
            if w in QUANTIFIER_OF and ph.quantifier is None:
                ph.quantifier = QUANTIFIER_OF[w]
            elif w in QUANTIFIERS and ph.quantifier is None and ph.determiner is None:
                ph.quantifier = w
            elif w in POSSESSIVES and ph.determiner is None:
                ph.determiner = w
            elif w in DETERMINERS and ph.determiner is None:
                if w in ("this", "that", "these", "those") and not (
                    self.is_content(1) or self.is_entity(1)
                ):
                    return
                ph.determiner = w
            else:
                return
            self.take()

    def _pronoun(self, ph: Phrase) -> bool:
        w = self.word()
        if w in ("everything", "anything") and self.word(1) == "else":
            self.take()  # "everything else": the others
            w = "others"
        if w in PRONOUN_WORDS and not (w in DETERMINERS and ph.determiner):
            ph.pronoun = "each" if w == "each_one" else w
            if w in ("everything", "anything", "whatever"):
                ph.pronoun, ph.free = "all", True
                if self.is_content(1):  # "whatever plate is on pallet 2"
                    self.take()
                    ph.quantifier, ph.pronoun = "all", None
                    self._body(ph)
                    return True
            self.take()
            return True
        if w in ("the_rest", "others") or (w == "rest" and ph.determiner == "the"):
            ph.others = True
            ph.pronoun = "others"
            self.take()
            return True
        return False

    def _body(self, ph: Phrase) -> None:
        w = self.word()
        if w in ("other", "remaining"):
            ph.others = True
            self.take()
            w = self.word()
        if (w in NUMBERS or w.isdigit()) and not self.is_prep(1):
            ph.count = NUMBERS.get(w) or int(w)
            self.take()
        if ph.determiner or ph.quantifier:
            while self.word() in ORDINALS:
                ph.ordinals.append(ORDINALS[self.take().word])
                if self.word() in ("and", ",") and self.word(1) in ORDINALS:
                    self.take()
            w = self.word()
            if ph.ordinals and (w in NUMBERS or w.isdigit()):
                ph.count = NUMBERS.get(w) or int(w)
                self.take()
        if self.word() in ("other", "remaining", "others"):
            ph.others = True
            self.take()
        while self.is_content() and not (ph.words and self.letter()):
            ph.words.append(self.take().word)
        t = self.tok()
        if t is not None and t.entity is not None:
            ph.entity = t.entity
            self.take()
            own = self.vocab.words_of(t.entity.id)  # "the Exit chute", "P1 lid"
            while self.is_content() and singular(self.word()) in own:
                self.take()
            if self.word().isdigit():  # "Pallet 3" where the scene has only "Pallet"
                ph.numbers.append(self.take().word)
            while (
                t.entity.kind == "machine"
                and self.word() in (",", "and")
                and (self.letter(1) or self.word(1).isdigit())
                and not self.starts_phrase(2)
            ):  # "polishing table B and A": the same name with another letter
                self.take()
                ph.siblings.append(self.take().word)
            if self.word() in ("to", "through", "-", "until") and self.is_range(t, self.tok(1)):
                self.take()
                ph.until = self.take().entity
        elif ph.words:
            self._numbers(ph)
        if not (ph.words or ph.entity or ph.ordinals or ph.count or ph.others):
            if ph.quantifier is not None:
                ph.pronoun = ph.quantifier
            elif ph.determiner in ("these", "those", "this", "that"):
                ph.pronoun = ph.determiner
            else:
                raise self.fail()

    def _numbers(self, ph: Phrase) -> None:
        while self.letter() and not self.starts_phrase(1):
            ph.numbers.append(self.take().word)
            if self.word() in (",", "and") and self.letter(1):
                self.take()
        while self.word().isdigit() or (self.word() in NUMBERS and ph.words):
            w = self.take().word
            ph.numbers.append(str(NUMBERS.get(w, w)))
            if self.word() in (",", "and") and self.word(1).isdigit():
                self.take()
            elif self.word() in ("to", "through", "-") and self.word(1).isdigit():
                self.take()
                low, high = int(ph.numbers[-1]), int(self.take().word)
                ph.numbers += [str(n) for n in range(low + 1, high + 1)]

    def _trailing(self, ph: Phrase) -> Phrase:
        if self.word() == "'s" and not ph.free:
            ph.end = self.take().start
            ph.text = self.span_text(ph.start, ph.end)
            part = Phrase(ph.start, ph.end, "", of=ph)
            while self.is_content():
                part.words.append(self.take().word)
            ph = part
        elif (
            self.word() == "of"
            and self.starts_phrase(1)
            and ((ph.words and singular(ph.words[-1]) in PART_NOUNS) or ph.count or ph.ordinals)
        ):
            self.take()
            ph.of = self.phrase()
        while True:
            w = self.word()
            if w in DESCRIPTIVE:
                save = self.pos
                while self.word() in DESCRIPTIVE or self.word() in ADVERBS:
                    self.take()
                if not self.is_prep():
                    self.pos = save  # "W1 and W2 still need ...": no place follows
                    return ph
                ph.modifiers.append(self.prep(descriptive=True))
            elif w in RELATIVES and self.word(1) in COPULAS:
                self.take()
                self.take()
                while self.word() in DESCRIPTIVE or self.word() in ADVERBS:
                    self.take()
                if not self.is_prep():
                    raise self.fail()
                ph.modifiers.append(self.prep(descriptive=True))
            elif w == "," and self.word(1) in ("which", "who") and self._aside():
                continue  # "L3, which is misshapen, ...": a remark
            elif self._belongs(ph) or self._state_relative(ph):
                continue
            elif (
                ph.free
                and w in COPULAS | {"'s"}
                and (self.word(1) in DESCRIPTIVE or self.is_prep(1))
            ):
                self.take()  # "whatever's sitting on the pallet", "whatever plate is on ..."
            elif ph.free and w in ("on", "in", "at", "from") and self.starts_phrase(1):
                ph.modifiers.append(self.prep(descriptive=True))  # "whatever plates on P1"
            elif w in EXCEPT_WORDS and self.starts_phrase(1) and self.word(1) != "first":
                self.take()
                ph.excluded += self.phrases()
            else:
                return ph

    def _state_relative(self, ph: Phrase) -> bool:
        """'that still need welding', 'which are already polished', 'that haven't been
        ground' (after "whatever parts"): a state that narrows the phrase, as
        "unwelded" or "polished" would."""
        k = 1 if self.word() in RELATIVES else 0
        if not k and not ph.free:
            return False
        if (ph.entity is not None and ph.entity.kind != "workpiece") or (
            ph.entity is None and self.kind(ph) == "machine"
        ):
            return False  # a state of the parts, not of a machine
        aux = 0
        negated = False
        while self.word(k) in _AUX:
            negated = negated or self.word(k) in ("'t", "not", "never")
            aux, k = aux + 1, k + 1
        participle = self.word(k)
        if not aux or not is_past_participle(participle) or VERBS[VERB_FORMS[participle]] is T:
            return False
        k += 1
        while self.word(k) in ("yet", "already", "before", "earlier"):
            k += 1
        self.pos += k
        ph.words.insert(0, f"un{participle}" if negated else participle)
        return True

    def _belongs(self, ph: Phrase) -> bool:
        """'that belong(s) to base plate 1', 'meant for B1': parts joined onto that base.
        Never of a machine: "everything on the rack that belongs to plate 2" is of the parts."""
        if (ph.entity is not None and ph.entity.kind != "workpiece") or (
            ph.entity is None and not ph.pronoun and self.kind(ph) == "machine"
        ):
            return False
        k = 1 if self.word() in RELATIVES else 0
        if (
            self.word(k) in ("belongs", "belong")
            and self.word(k + 1) in ("to", "on", "onto", "with")
        ) or (self.word(k) == "meant" and self.word(k + 1) == "for"):
            k += 2
        else:
            return False
        if not self.starts_phrase(k):
            return False
        self.pos += k
        ph.belongs = self.phrase()
        return True

    def _aside(self) -> bool:
        """Skip ', which is scratched,' when it asks for nothing."""
        end = self.pos + 2
        while end < len(self.tokens) and self.tokens[end].word != ",":
            end += 1
        if not harmless(self.tokens[self.pos + 2 : end]):
            return False
        self.notes.append(
            f"remark: {self.span_text(self.tokens[self.pos + 1].start, self.tokens[end - 1].end)!r}"
        )
        self.pos = min(end + 1, len(self.tokens))
        return True

    def phrases(self, alike: bool = False) -> list[Phrase]:
        """Coordinated phrases; with `alike` (after a preposition), only phrases that name the
        same kind of thing and have no place of their own (so that "to the belt and W2 to
        the bin" leaves "W2" to a new clause)."""
        out = [self.phrase()]
        while True:
            save = self.pos
            seps = 0
            commas_only = True
            while self.word() in {",", "then"} | COORDINATORS:
                commas_only = commas_only and self.word() == ","
                self.take()
                seps += 1
            if (
                not seps
                and self.is_entity()
                and out[-1].entity is not None
                and (
                    self.tok().entity.kind == out[-1].entity.kind == "workpiece"  # type: ignore[union-attr]
                )
            ):
                out.append(self.phrase())  # "Plates W1 W2: ...": a list without commas
                continue
            if seps and self.starts_phrase() and not self.is_verb() and not self.unknown_word():
                nxt = self.phrase()
                if commas_only and self.word() in _FINITE:  # "W3, that one was done": a subject
                    self.pos = save
                    return out
                gapping = alike and self.is_prep() and self.word() not in ("of", "for", "by")
                kinds = {self.kind(nxt), self.kind(out[0])} - {None}
                if not gapping and (not alike or len(kinds) < 2):
                    out.append(nxt)  # not "onto housing 1 and cover 2 onto housing 2"
                    continue
            self.pos = save
            return out

    def prep(self, follows: int = 0, descriptive: bool = False) -> Prep:
        t = self.take()
        role = cast(Role, PREP_ROLES[t.word])
        pp = Prep(role, t.word, t.start, t.end, follows=follows, descriptive=descriptive)
        k = 1 if self.word() in ("a", "an", "another") else 0
        if role in ("by", "for") and (
            self.word(k) in PROCESS_NOUNS or is_base_process(self.word(k))
        ):
            pp.process = self.vocab.process_of(
                self.word(k), self.named_processes
            )  # "for polishing", "for a bevel"
            self.pos += k
            pp.end = self.take().end
            return pp
        save = self.pos
        try:
            if not self.starts_phrase():
                raise self.fail()
            pp.targets = self.phrases(alike=True)
        except InstructionError:
            if role != "for":
                raise
            self.pos = save  # "for the afternoon batch": a purpose, not followed
            while not self.at_end() and self.word() not in (",", "and", "then", ":"):
                if self.word() in PROCESS_NOUNS or is_base_process(self.word()):
                    raise self.fail() from None  # a purpose asking for a process: not dropped
                self.take()
        pp.end = self.tokens[self.pos - 1].end
        pp.said = self.span_text(pp.start, pp.end)
        return pp


_AUX = frozenset(
    [
        "have",
        "has",
        "haven",
        "hasn",
        "'t",
        "not",
        "never",
        "been",
        "are",
        "aren",
        "is",
        "isn",
        "were",
        "was",
        "weren",
        "wasn",
        "already",
        "yet",
        "still",
        "got",
        "gotten",
        "being",
    ]
)
T = OperationType.TRANSPORT
_FINITE = frozenset(["is", "are", "was", "were", "'s", "'re", "has", "have", "had", "got"])
