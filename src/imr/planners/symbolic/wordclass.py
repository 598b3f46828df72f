"""Word classes in context: is the token here a verb that starts a clause, a content
word of a noun phrase, the start of a phrase? They depend on the scene's vocabulary
("polishing" is a content word in "the polishing table", "press" a verb in "press the
bearing")."""

from __future__ import annotations

from functools import cached_property

from imr.planners.symbolic.function_words import (
    ADVERBS,
    BEFORE_THAT,
    COORDINATORS,
    DESCRIPTIVE,
    DETERMINERS,
    EXCEPT_WORDS,
    MODALS,
    NUMBERS,
    ORDINALS,
    OTHERS,
    PARTICLES,
    POSSESSIVES,
    PREP_PARTICLES,
    PREP_ROLES,
    PRONOUN_WORDS,
    QUANTIFIER_OF,
    QUANTIFIERS,
    RELATIVES,
    SUBORDINATORS,
    THEN_WORDS,
)
from imr.planners.symbolic.lexicon import (
    AMBIGUOUS_PROCESSES,
    VERB_FORMS,
    VERBS,
    singular,
    verb_form,
)
from imr.planners.symbolic.scenewords import SceneWords, trailing_number
from imr.planners.symbolic.shopfloor_words import LATER_WORDS, STATE_VERBS, STAY_VERBS
from imr.planners.symbolic.syntax import Cursor, Phrase
from imr.planners.symbolic.tokens import Token
from imr.scene.vocabulary import OperationType

T = OperationType.TRANSPORT

_FUNCTION = (
    DETERMINERS
    | POSSESSIVES
    | QUANTIFIERS
    | frozenset(QUANTIFIER_OF)
    | PRONOUN_WORDS
    | frozenset(PREP_ROLES)
    | COORDINATORS
    | THEN_WORDS
    | BEFORE_THAT
    | frozenset(SUBORDINATORS)
    | EXCEPT_WORDS
    | ADVERBS
    | PARTICLES
    | PREP_PARTICLES
    | RELATIVES
    | frozenset(ORDINALS)
    | frozenset(NUMBERS)
    | OTHERS
    | frozenset(
        {"of", "or", "nor", "not", "'s", "the_rest", "there", "here", "so", "first"}
        | {"respectively"}
    )
)


#: Words that follow a subject and are no part of it: "Caps stay on the rack".
_NOT_NOUNS = (
    STAY_VERBS
    | LATER_WORDS
    | STATE_VERBS
    | frozenset(
        {"come", "comes", "only", "untouched", "both", "not", "need", "needs", "wants", "want"}
        | {"can", "could", "may", "might", "would", "'ll", "else", "where", "till", "until"}
    )
)


class WordClasses(Cursor):
    def __init__(self, text: str, tokens: list[Token], sentence: int, vocab: SceneWords) -> None:
        super().__init__(text, tokens, sentence)
        self.vocab = vocab

    @cached_property
    def named_processes(self) -> frozenset[OperationType]:
        """The processes this sentence names by words that mean one process only."""
        out = set()
        for t in self.tokens:
            base = VERB_FORMS.get(t.word)
            if base is not None and base not in AMBIGUOUS_PROCESSES and VERBS[base] is not T:
                out.add(VERBS[base])
        return frozenset(out)

    # -- word classes --------------------------------------------------------------------

    def is_entity(self, k: int = 0) -> bool:
        t = self.tok(k)
        return t is not None and t.entity is not None

    def is_prep(self, k: int = 0) -> bool:
        return self.word(k) in PREP_ROLES

    def is_verb(self, k: int = 0, forms: tuple[str, ...] = ("base",)) -> bool:
        """A verb that starts a clause here (not a scene word used as a noun)."""
        t = self.tok(k)
        if t is not None and t.entity is not None:  # a machine called "Press": "Press W1 ..."
            return (
                "_" not in t.word
                and verb_form(t.word) in forms
                and (self.starts_phrase(k + 1) or self.is_prep(k + 1) or self._process_in_a_list(k))
            )
        w = self.word(k)
        if verb_form(w) not in forms:
            return False
        if singular(w) not in self.vocab.vocabulary:
            return True
        if self._process_in_a_list(k):
            return True  # "Deburr and weld ..." beside a "Deburr station", a "Weld table"
        return self.starts_phrase(k + 1) or self.is_prep(k + 1) or self.word(k + 1) in PARTICLES

    def _process_in_a_list(self, k: int) -> bool:
        """A process verb that a machine's name also uses ("Weld table"), followed by what
        continues a list of steps (another verb, a comma, an arrow, the end): a verb.
        Alone or before a noun it may name the machine ("the weld table", "Weld: W1")."""
        t = self.tok(k)
        base = VERB_FORMS.get(t.word) if t is not None else None
        if base is None or VERBS[base] is T:
            return False
        nxt = self.tok(k + 1)
        if nxt is None:
            return self.tok(k - 1) is not None  # "BR-1: bevel, weld" ends on a verb
        if nxt.word in (",", "->", "then", "and_then"):
            return True
        return nxt.word in ("and", "&") and self.is_verb(k + 2, ("base",))

    def is_content(self, k: int = 0) -> bool:
        t = self.tok(k)
        if t is None or t.entity is not None or not t.is_word:
            return False
        w = t.word
        if w in _FUNCTION or w.isdigit() or w in MODALS:
            return False
        if w in _NOT_NOUNS and singular(w) not in self.vocab.vocabulary:
            return False  # "the caps stay", "the plates come later"
        if w in DESCRIPTIVE and (self.is_prep(k + 1) or self.word(k + 1) in DESCRIPTIVE):
            return False
        form = verb_form(w)
        return form not in ("base", "third") or singular(w) in self.vocab.vocabulary

    def starts_phrase(self, k: int = 0) -> bool:
        t = self.tok(k)
        if t is None:
            return False
        if t.entity is not None:
            return True
        w = t.word
        if w in ("that", "this") and self.is_prep(k + 1):
            return False
        return (
            w in DETERMINERS
            or w in POSSESSIVES
            or w in QUANTIFIERS
            or w in QUANTIFIER_OF
            or w in PRONOUN_WORDS
            or w in NUMBERS
            or w in OTHERS
            or w == "the_rest"
            or w.isdigit()
            or self.is_content(k)
        )

    @staticmethod
    def is_range(first: Token, last: Token | None) -> bool:
        """'W1 to W3': two workpiece ids of one series, in increasing order."""
        if last is None or first.entity is None or last.entity is None:
            return False
        if first.entity.kind != "workpiece" or last.entity.kind != "workpiece":
            return False
        a, b = trailing_number(first.entity.id), trailing_number(last.entity.id)
        return a is not None and b is not None and a[0] == b[0] and int(a[1]) < int(b[1])

    def letter(self, k: int = 0) -> bool:
        """A capital letter after a noun names one of a series: "table A", "bin B"."""
        t = self.tok(k)
        return t is not None and len(t.text) == 1 and t.text.isupper() and t.text.isalpha()

    def unknown_word(self) -> bool:
        """A word neither of the lexicon nor of the scene: after "and", an unknown verb
        more likely than a noun ("polish the plates and then paint them")."""
        t = self.tok()
        return (
            t is not None
            and t.entity is None
            and self.is_content()
            and singular(t.word) not in self.vocab.vocabulary
            and bool(self.vocab.unknown([t.word]))
            and not any(c.isdigit() for c in t.word)  # "W7" is a name, if an unknown one
        )

    def kind(self, ph: Phrase) -> str | None:
        """'workpiece' or 'machine' when a phrase plainly names one, else None."""
        if ph.entity is not None:
            return ph.entity.kind
        if not ph.words:
            return "workpiece" if ph.pronoun else None
        wp = self.vocab.workpieces_matching(ph.words) is not None
        machine = self.vocab.machines_matching(ph.words) is not None
        return None if wp == machine else ("workpiece" if wp else "machine")
