"""Tokens of an instruction: words with their place in the text, scene names (a workpiece,
machine or robot id, however many words it has) joined into one token, and the
multi-word function phrases of the lexicon ("out of", "after that") joined likewise."""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass
from typing import Literal

from imr.planners.symbolic.function_words import MULTIWORD
from imr.planners.symbolic.lexicon import normalise
from imr.scene.models import Scene

EntityKind = Literal["workpiece", "machine", "robot"]

_TOKEN = re.compile(r"\w+(?:-\w+)*|['\u2019]\w+|->|=>|[,;:.!?]|[\"'`\u201c\u201d\u2018\u2019()]|\S")
_SPLIT_ID = re.compile(r"^([^\W\d_]+)(\d+)$")
QUOTES = frozenset("\"'`\u201c\u201d\u2018\u2019()")
SENTENCE_END = frozenset(".!?;")
#: Words written with a period that ends no sentence: "beveled at the prev. table".
ABBREVIATIONS = frozenset(
    [
        "prev",
        "approx",
        "qty",
        "nr",
        "pcs",
        "ca",
        "incl",
        "excl",
        "dwg",
        "rev",
        "std",
        "dept",
        "vs",
        "resp",
    ]
)
#: Shop-floor signs, read as the words they stand for: "W1 + W2", "W1 / W2",
#: "bevel -> Belt 2", "... | W3: ...", a dash of any width.
SIGNS = {
    "+": "and",
    "&": "and",
    "/": ",",
    "|": ";",
    "\u2014": "-",
    "\u2013": "-",
    "=>": "->",
    "\u2192": "->",
    "\u21d2": "->",
    ">": "->",
}


@dataclass(frozen=True)
class Entity:
    kind: EntityKind
    id: str


@dataclass(frozen=True)
class Token:
    text: str  # as written (several words for a joined token)
    word: str  # normalised; joined words are separated by "_"
    start: int  # character offsets in the instruction
    end: int
    entity: Entity | None = None

    @property
    def is_word(self) -> bool:
        return self.word[:1].isalnum() or self.word[:1] == "'"


def split_words(text: str) -> list[str]:
    """The normalised words of a name or phrase, as the instruction's tokens would be."""
    return [normalise(m.group()) for m in _TOKEN.finditer(text) if m.group() not in QUOTES]


def _name_variants(words: list[str]) -> set[tuple[str, ...]]:
    """'W1' may be written 'W 1' and 'Casting 1' as 'Casting1'."""
    variants = {tuple(words)}
    split: list[str] = []
    for w in words:
        m = _SPLIT_ID.match(w)
        split += [m.group(1), m.group(2)] if m else [w]
    variants.add(tuple(split))
    if len(words) >= 2 and words[-1].isdigit() and words[-2].isalpha():
        variants.add((*words[:-2], words[-2] + words[-1]))
    return variants


def scene_names(scene: Scene) -> dict[tuple[str, ...], Entity]:
    names: dict[tuple[str, ...], Entity] = {}
    groups: tuple[tuple[EntityKind, list[str]], ...] = (
        ("workpiece", [w.id for w in scene.workpieces]),
        ("machine", [m.id for m in scene.machines]),
        ("robot", [r.id for r in scene.robots]),
    )
    for kind, ids in groups:  # exact spellings first, so variants never shadow an id
        for ident in ids:
            names.setdefault(tuple(split_words(ident)), Entity(kind, ident))
    for kind, ids in groups:
        for ident in ids:
            for variant in _name_variants(split_words(ident)):
                names.setdefault(variant, Entity(kind, ident))
    return names


def _join(
    tokens: list[Token], phrases: dict[tuple[str, ...], Entity | None], text: str
) -> list[Token]:
    longest = max((len(p) for p in phrases), default=0)
    out: list[Token] = []
    i = 0
    while i < len(tokens):
        for n in range(min(longest, len(tokens) - i), 0, -1):
            span = tokens[i : i + n]
            key = tuple(t.word for t in span)
            if key in phrases and all(t.entity is None for t in span):
                entity = phrases[key]
                word = "_".join(key)
                out.append(Token(text[span[0].start : span[-1].end], word, span[0].start,
                                 span[-1].end, entity))  # fmt: skip
                i += n
                break
        else:
            out.append(tokens[i])
            i += 1
    return out


def _split_ranges(tokens: list[Token], names: dict[tuple[str, ...], Entity]) -> list[Token]:
    """'W1-W3' -> 'W1', '-', 'W3' when both ends are names of the scene."""
    out: list[Token] = []
    for t in tokens:
        left, dash, right = t.word.partition("-")
        if dash and (left,) in names and (right,) in names:
            cut = t.start + len(left)
            out += [
                Token(t.text[: len(left)], left, t.start, cut),
                Token("-", "-", cut, cut + 1),
                Token(t.text[len(left) + 1 :], right, cut + 1, t.end),
            ]
        else:
            out.append(t)
    return out


_ITEM = re.compile(r":|->|=>|\u2192|\s[-\u2013\u2014>|]\s|^\s*[-*\u2022]")


def _line_breaks(text: str) -> set[int]:
    """Where a newline ends a sentence: between lines of a work order or a list ("L1 -
    deburr - pallet 1", "K1: polish"), not where a sentence is merely wrapped."""
    lines = text.split("\n")
    breaks: set[int] = set()
    at = 0
    for before, after in itertools.pairwise(lines):
        at += len(before)
        if _ITEM.search(before) or _ITEM.search(after):
            breaks.add(at)
        at += 1
    return breaks


def tokenize(text: str, scene: Scene) -> list[Token]:
    names = scene_names(scene)
    raw: list[Token] = []
    breaks = _line_breaks(text)
    for m in _TOKEN.finditer(text):
        if m.group() in QUOTES:
            continue
        if raw and any(raw[-1].end <= b < m.start() for b in breaks):  # a work-order line ends
            raw.append(Token("\n", ";", raw[-1].end, raw[-1].end))
        word = SIGNS.get(m.group()) or normalise(m.group())
        raw.append(Token(m.group(), word, m.start(), m.end()))
    with_names = _join(_split_ranges(raw, names), dict(names), text)
    function_words: dict[tuple[str, ...], Entity | None] = dict.fromkeys(MULTIWORD)
    return _join(with_names, function_words, text)


def sentences(tokens: list[Token]) -> list[list[Token]]:
    """Split at . ! ? ; and drop list markers such as '1.' or '-' at a sentence's start."""
    out: list[list[Token]] = []
    current: list[Token] = []
    for i, tok in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else None
        if tok.text == "." and current and current[-1].word in ABBREVIATIONS and nxt:
            continue  # "at the prev. table": an abbreviation, not the end of a sentence
        if tok.word in SENTENCE_END and tok.entity is None:
            if current and not (len(current) == 1 and current[0].word.isdigit()):
                out.append(current)
            current = []
        elif not current and tok.word in {"-", "*", "\u2022"}:
            continue
        else:
            current.append(tok)
    if current:
        out.append(current)
    return out
