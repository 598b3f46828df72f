"""The words a scene lends an instruction: its workpieces' types and ids, its machines'
ids and kinds, its robots' ids; and matching a description against them.

A description matches a workpiece when its head noun is the head of the workpiece's type
("the plates" for "steel plate"; failing that any word of it: "the base" for "steel base
plate") or a generic noun ("the parts"), and every other word is a word of the type or id.
Machines likewise, with the words of their ids first ("the rack" for "Shell rack") and
the names of their kind second ("the conveyor" for a conveyor belt).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from imr.errors import InstructionError
from imr.planners.symbolic.lexicon import (
    AMBIGUOUS_PROCESSES,
    CANONICAL,
    DEVICE_WORDS,
    GENERIC_MACHINE_NOUNS,
    GENERIC_WORKPIECE_NOUNS,
    KIND_NAMES,
    NEUTRAL_ADJECTIVES,
    PART_NOUNS,
    PROCESS_NOUNS,
    ROBOT_NOUNS,
    VERB_FORMS,
    VERBS,
    forms_of,
    singular,
    state_word,
)
from imr.planners.symbolic.tokens import split_words
from imr.scene.models import Scene
from imr.scene.vocabulary import MachineKind, OperationType

_TRAILING_NUMBER = re.compile(r"^(.*?)[\s_-]*0*(\d+)$")
_PREFIX_WORDS = frozenset({"w", "wp", "p", "workpiece", "part", "piece", "item"})


def _words(text: str) -> tuple[str, ...]:
    return tuple(singular(w) for w in split_words(text))


def trailing_number(ident: str) -> tuple[str, str] | None:
    """('W', '1') for 'W1', ('casting', '3') for 'Casting 3'."""
    m = _TRAILING_NUMBER.match(ident.strip().lower())
    return (m.group(1).strip(), m.group(2)) if m else None


@dataclass(frozen=True)
class Named:
    id: str
    words: frozenset[str]  # of the id and type (workpieces) or id and kind names (machines)
    heads: frozenset[str]  # nouns that alone name it
    weak_heads: frozenset[str]  # nouns that name it when nothing names anything better
    number: str | None


class SceneWords:
    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.workpieces = [self._workpiece(w.id, w.type) for w in scene.workpieces]
        self.machines = [self._machine(m.id, m.kind) for m in scene.machines]
        self.robot_words = frozenset(w for r in scene.robots for w in _words(r.id)) | ROBOT_NOUNS
        kind_words = {w for names in KIND_NAMES.values() for n in names for w in _words(n)}
        self.vocabulary: frozenset[str] = frozenset(
            {w for n in self.workpieces + self.machines for w in n.words}
            | kind_words
            | GENERIC_WORKPIECE_NOUNS
            | GENERIC_MACHINE_NOUNS
            | self.robot_words
        )

    @staticmethod
    def _workpiece(ident: str, type_: str) -> Named:
        type_words, id_words = _words(type_), _words(ident)
        named = trailing_number(ident)
        head = [w for w in id_words if not w.isdigit()][-1:] if len(id_words) > 1 else []
        return Named(
            ident,
            frozenset(type_words) | frozenset(id_words),
            frozenset(type_words[-1:]) | frozenset(head),
            frozenset(type_words),
            named[1] if named else None,
        )

    @staticmethod
    def _machine(ident: str, kind: MachineKind) -> Named:
        id_words = list(_words(ident))
        designator = None  # "1" of "Table 1", "b" of "Weld station B"
        if len(id_words) > 1 and (id_words[-1].isdigit() or len(id_words[-1]) == 1):
            designator = id_words.pop().lstrip("0") or "0"
        elif (named := trailing_number(ident)) is not None:
            designator = named[1]
        id_words = [w for w in id_words if not w.isdigit()]
        names = [_words(n) for n in KIND_NAMES.get(kind, ())]
        return Named(
            ident,
            frozenset(id_words) | {w for n in names for w in n},
            frozenset(id_words[-1:]),
            frozenset(id_words) | {n[-1] for n in names},
            designator,
        )

    # -- workpieces ----------------------------------------------------------------------

    def workpieces_matching(self, words: list[str]) -> list[str] | None:
        """Ids of the workpieces a description names, or None if its words name none."""
        return self.workpieces_tiered(words)[1]

    def workpieces_tiered(self, words: list[str]) -> tuple[int, list[str] | None]:
        """How well (2: by its head noun, 1: by another word, 0: generic) and which."""
        ws = [singular(w) for w in words if w not in NEUTRAL_ADJECTIVES and not state_word(w)]
        ws = [p for w in ws for p in self._parts(w)]
        if not ws:
            return 0, [n.id for n in self.workpieces]
        head, mods = ws[-1], set(ws[:-1])
        fits = [n for n in self.workpieces if all(_fits(m, n.words) for m in mods)]
        if head in GENERIC_WORKPIECE_NOUNS:
            return 0, [n.id for n in fits] or None
        strong = [n.id for n in fits if head in n.heads]
        weak = [n.id for n in fits if head in n.weak_heads]
        return (2, strong) if strong else (1, weak or None)

    def by_number(self, ids: list[str], number: str) -> list[str]:
        """Among `ids`, the workpiece numbered `number` ('workpiece 2' -> 'W2')."""
        named = {n.id: n for n in self.workpieces}
        hits = [
            i for i in ids if named[i].number == number.lstrip("0") or named[i].number == number
        ]
        if len(hits) > 1:
            preferred = [i for i in hits if (trailing_number(i) or ("", ""))[0] in _PREFIX_WORDS]
            hits = preferred or hits
        return hits

    # -- machines ------------------------------------------------------------------------

    def machines_matching(self, words: list[str], number: str | None = None) -> list[str] | None:
        return self.machines_tiered(words, number)[1]

    def machines_tiered(
        self, words: list[str], number: str | None = None
    ) -> tuple[int, list[str] | None]:
        ws = [singular(w) for w in words]
        if not ws:
            return 0, None
        head, mods = ws[-1], set(ws[:-1])
        fits = [n for n in self.machines if mods <= n.words]
        if number is not None:
            fits = [n for n in fits if n.number == number.lstrip("0") or n.number == number]
            fits = [n for n in fits if head in n.weak_heads or head in GENERIC_MACHINE_NOUNS]
            return 2, [n.id for n in fits] or None
        strong = [n.id for n in fits if head in n.heads]
        weak = [n.id for n in fits if head in n.weak_heads]
        generic = [n.id for n in fits if head in GENERIC_MACHINE_NOUNS] if not mods else []
        if strong:
            return 2, strong
        return (1, weak) if weak else (0, generic or None)

    def process_of(
        self, word: str, besides: frozenset[OperationType] = frozenset()
    ) -> OperationType:
        """The process a verb or process noun asks for. A synonym that names a machine of
        the scene means what that machine does: 'deburr' at a deburring station that
        bevels is a bevel, at a deburring table that polishes a polish. `besides` are the
        processes the sentence names in other words."""
        base = VERB_FORMS.get(word, word)
        op = VERBS.get(base) or PROCESS_NOUNS[word]
        if base in CANONICAL or op is OperationType.TRANSPORT:
            return op
        forms = forms_of(base)
        done = {
            o
            for m in self.scene.machines
            if forms & set(split_words(m.id))
            for o in m.operations
            if o is not OperationType.TRANSPORT
        }
        if len(done) == 1:
            return done.pop()
        if base in AMBIGUOUS_PROCESSES:  # "deburr": an edge broken by a bevel or by polishing
            options = AMBIGUOUS_PROCESSES[base]
            hosted = {o for o in options for m in self.scene.machines if m.hosts(o)}
            if len(hosted) > 1 and len(hosted - besides) == 1:
                hosted -= besides  # "deburr and polish W3": the deburring is not the polish
            if len(hosted) != 1:
                either = " or ".join(sorted(o.value for o in AMBIGUOUS_PROCESSES[base]))
                raise InstructionError(
                    f"'{word}' could mean {either} in this cell; say which (for example "
                    f"'{sorted(o.value for o in AMBIGUOUS_PROCESSES[base])[0]} ...')"
                )
            return hosted.pop()
        return op

    def words_of(self, ident: str) -> frozenset[str]:
        """The words that may follow an id and still name the same thing."""
        for n in self.workpieces:
            if n.id == ident:
                return n.words | GENERIC_WORKPIECE_NOUNS
        for n in self.machines:
            if n.id == ident:
                return n.words | GENERIC_MACHINE_NOUNS
        return frozenset()

    # -- others --------------------------------------------------------------------------

    def is_device(self, words: list[str]) -> bool:
        return bool(words) and all(singular(w) in DEVICE_WORDS for w in words)

    def is_robot(self, words: list[str]) -> bool:
        return bool(words) and singular(words[-1]) in ROBOT_NOUNS

    def unknown(self, words: list[str]) -> list[str]:
        known = self.vocabulary | NEUTRAL_ADJECTIVES | PART_NOUNS | DEVICE_WORDS
        return [
            w
            for w in words
            if not state_word(w)
            and not all(p in known or any(_fits(p, {k}) for k in known) for p in self._parts(w))
        ]

    def _parts(self, word: str) -> list[str]:
        """'l-brackets' -> 'l', 'bracket' when the scene knows no 'l-bracket'."""
        word = singular(word)
        if "-" not in word or word in self.vocabulary:
            return [word]
        return [singular(p) for p in word.split("-") if p]


def _fits(word: str, scene_words: frozenset[str] | set[str]) -> bool:
    """A word of a description fits a scene word it equals or begins ('l' of 'l-shaped')."""
    return word in scene_words or any(w.startswith(word + "-") for w in scene_words)
