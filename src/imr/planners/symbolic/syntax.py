"""What the parser makes of an instruction: clauses of verbs, noun phrases and
prepositional phrases, still in words (resolving them against the scene comes later)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from imr.errors import InstructionError
from imr.planners.symbolic.lexicon import KNOWN_ACTIONS, LLM_HINT
from imr.planners.symbolic.tokens import Entity, Token
from imr.scene.vocabulary import OperationType

Role = Literal["goal", "loc", "source", "via", "with", "by", "for"]


@dataclass
class Phrase:
    """A noun phrase: a name, a pronoun, or a description ("the three steel plates")."""

    start: int  # character offsets in the instruction
    end: int
    text: str
    entity: Entity | None = None
    pronoun: str | None = None  # "it", "them", "each", "both", "all", ...
    words: list[str] = field(default_factory=list)  # normalised content words
    determiner: str | None = None  # the, a, an, this, these, those, its, their
    quantifier: str | None = None  # all, each, every, both, any, either
    count: int | None = None
    ordinals: list[int] = field(default_factory=list)  # 1-based; -1 is "last"
    numbers: list[str] = field(default_factory=list)  # "workpieces 1 and 2"
    of: Phrase | None = None  # "the edges of <of>", "<of>'s surface"
    modifiers: list[Prep] = field(default_factory=list)  # "held in the jig"
    excluded: list[Phrase] = field(default_factory=list)  # "all plates except W2"
    belongs: Phrase | None = None  # "the ribs that belong to B1"
    free: bool = False  # "whatever ...": a relative clause may follow without "that"
    others: bool = False  # "the other plates", "the rest"
    until: Entity | None = None  # "W1 to W3", "W1-W3": the last of a range
    siblings: list[str] = field(default_factory=list)  # "table B and A": "a" names "table A"
    name: str = ""  # the text without its determiner: "oven" of "the oven"

    @property
    def possessive(self) -> bool:
        return self.determiner in ("its", "their")


@dataclass
class Prep:
    role: Role
    word: str
    start: int
    end: int
    targets: list[Phrase] = field(default_factory=list)
    process: OperationType | None = None  # "for polishing", "by welding"
    follows: int = 0  # how many object phrases precede it
    descriptive: bool = False  # where something is, not where it goes
    said: str = ""  # a purpose the planner does not follow: "for the next cycle"
    there: bool = False  # "polish them there": the machine named last


@dataclass
class Verb:
    base: str
    op: OperationType
    text: str
    manner: str | None = None  # "rough" of "rough-polish": a machine may be named for it


@dataclass
class Clause:
    verbs: list[Verb]
    objects: list[Phrase]
    preps: list[Prep]
    start: int
    end: int
    sentence: int
    topic: list[Phrase] | None = None
    topic_preps: list[Prep] = field(default_factory=list)
    respectively: bool = False
    gapped: bool = False  # "... and W2 to the bin": the verbs of the clause before
    repeat: bool = False  # "do the same for V2": the clauses before, for `objects`
    #: a remark ("Z9 is a reject"), or "once a spacer is finished": names workpieces, does nothing
    remark: bool = False
    #: "leave C3 alone", "B2 stays on Pallet A", "the seals come later": kept out of the job
    stays: bool = False
    #: "leave them on the belt": stays if they are there and nothing moved them, else a move
    leave: bool = False
    without: list[OperationType] = field(default_factory=list)  # "without polishing"
    robots: list[Phrase] = field(default_factory=list)  # "use Robot 2 to ...": not followed


@dataclass
class Parsed:
    """Clauses in the order they were written, and the order they are to happen in."""

    text: str
    clauses: list[Clause]
    order: list[int]
    sentences: list[tuple[int, int]]  # character span of each sentence
    notes: list[str] = field(default_factory=list)  # words read as remarks, and so on
    #: processes the instruction says not to do at all: "No welding today."
    forbidden: list[OperationType] = field(default_factory=list)
    #: the constructions that read each step, in the order read (`constructions`)
    read_by: list[str] = field(default_factory=list)


def quoted(text: str, start: int, end: int) -> str:
    return '"' + " ".join(text[start:end].split()) + '"'


def not_understood(words: list[str], where: str, verb: bool = False) -> InstructionError:
    shown = ", ".join(f"'{w}'" for w in words)
    hint = f": known actions are {KNOWN_ACTIONS}; {LLM_HINT}" if verb else f"; {LLM_HINT}"
    return InstructionError(f"cannot understand {shown} in {where}{hint}", words)


class Cursor:
    """A position in one sentence's tokens, with the instruction text for messages."""

    def __init__(self, text: str, tokens: list[Token], sentence: int) -> None:
        self.text = text
        self.tokens = tokens
        self.pos = 0
        self.sentence = sentence
        self.notes: list[str] = []

    def tok(self, k: int = 0) -> Token | None:
        i = self.pos + k
        return self.tokens[i] if 0 <= i < len(self.tokens) else None

    def word(self, k: int = 0) -> str:
        t = self.tok(k)
        return "" if t is None or t.entity is not None else t.word

    def at_end(self) -> bool:
        return self.pos >= len(self.tokens)

    def take(self) -> Token:
        t = self.tokens[self.pos]
        self.pos += 1
        return t

    def where(self) -> str:
        if not self.tokens:
            return '""'
        return quoted(self.text, self.tokens[0].start, self.tokens[-1].end)

    def span_text(self, start: int, end: int) -> str:
        return " ".join(self.text[start:end].split())

    def fail(self, verb: bool = False) -> InstructionError:
        """The words from here to the next comma or connective, as not understood."""
        words: list[str] = []
        for t in self.tokens[self.pos :]:
            if t.word in {",", ":", "and", "then"} and words:
                break
            words.append(t.text)
            if verb:
                break
        return not_understood(words or ["(nothing)"], self.where(), verb)
