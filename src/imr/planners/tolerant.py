"""The tolerant reader: the goals an instruction most likely means, read from what it
mentions rather than from its grammar.

The symbolic planner's parser reads a closed grammar and refuses what falls outside it.
This reader is built apart from it, on purpose: it looks only for the things a goal is
made of, sentence by sentence: which workpieces (by id, range, type, position, "all",
"the rest", a pronoun), which processes (verbs and process nouns, unless negated or a
state: "already polished"), where to (a machine after "to", "onto", or after "on" with a
verb of putting), and which parts are kept out ("except", "leave", "not", "stays").
It never plans by itself: what it reads becomes readings for the user to confirm
(`imr.planners.readings`), and a cross-check of the strict reading before that runs
alone. An ambiguous description ("the rack" in a cell with two racks) gives one variant
per machine it may mean, never the first match.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field

from imr.errors import InstructionError
from imr.goals.models import GoalSpec, ProcessGoal, WorkpieceGoal
from imr.planners.symbolic.function_words import (
    EXCEPT_WORDS,
    GOAL_PREPS,
    LOC_PREPS,
    NEGATIONS,
    SOURCE_PREPS,
)
from imr.planners.symbolic.lexicon import (
    AMBIGUOUS_PROCESSES,
    PROCESS_NOUNS,
    VERB_FORMS,
    VERBS,
    singular,
    state_word,
    verb_form,
    words,
)
from imr.planners.symbolic.scenewords import SceneWords, trailing_number
from imr.planners.symbolic.tokens import Token, sentences, split_words, tokenize
from imr.scene.models import Scene
from imr.vocabulary import RESULT_STATE, OperationType

T = OperationType.TRANSPORT
_LETTERS = re.compile(r"[\W_\d]+")
JOINS = frozenset({OperationType.WELD, OperationType.ASSEMBLE})
#: Where one piece of a sentence ends and the next begins ("polish W1, then W2 to the bin").
_BREAKS = frozenset({",", ";", ":", "then", "and_then", "after_that", "afterwards", "next"})
_KEEP = frozenset(
    words(
        "leave leaves left skip skipped keep keeps hold holds held stay stays remain "
        "remains wait waits untouched alone ignore"
    )
)
_LATER = frozenset(words("later tomorrow tomorrows monday next_shift hold"))
_ALL = frozenset(words("all everything every each whole entire"))
_REST = frozenset(words("rest others remaining the_rest"))
_PRONOUNS = frozenset(words("it them they those these both"))
_GENERIC = frozenset(words("part parts piece pieces workpiece workpieces item items"))
_PUT = frozenset(
    words(
        "put puts place places set sets leave leaves drop drops load loads stage stages "
        "park parks stack stacks send sends move moves bring brings take takes ship ships "
        "return go goes end ends stick sticks hang unload transfer deliver"
    )
)
_SKIP = frozenset(words("the a an this that our its their other same straight back"))
_WHATEVER = frozenset(words("whatever whatever's what's everything anything all"))
_ONES = frozenset(words("ones one parts pieces rest others"))
_PREPS = GOAL_PREPS | LOC_PREPS | SOURCE_PREPS | {"->", "down"}
_NOUN_LEAD = _SKIP | _PREPS
_STEP_WORDS = frozenset(
    words("first then also before after afterwards please do make don't dont it they them")
)
#: Verbs that send a part to where rejects go: "L4 - scrap", "reject it".
_SCRAP = frozenset(words("scrap scrapped reject rejected"))
_LIKEWISE = frozenset(words("likewise same ditto too"))
_ONTO = frozenset(words("onto on_to into in_to on in to"))
_AGAIN = frozenset(words("again rework redo re-do"))
_PASSIVE = frozenset(words("be been being get gets getting got needs need to_be"))


@dataclass
class _Piece:
    """What one piece of a sentence says."""

    parts: list[str] = field(default_factory=list)
    excluded: list[str] = field(default_factory=list)
    processes: list[OperationType] = field(default_factory=list)
    forbidden: list[OperationType] = field(default_factory=list)
    dests: list[list[str]] = field(default_factory=list)  # each: the machines it may mean
    keep: bool = False  # a keeping word: its parts stay out of the job
    by_id: list[str] = field(default_factory=list)  # parts named by their id
    unsure: list[OperationType] = field(default_factory=list)  # from words of two meanings
    pronoun: bool = False
    again: bool = False  # "likewise", "the same for ...": the last step's processes
    targets: list[str] = field(default_factory=list)  # bases parts go onto ("on the frame")
    except_done: bool = False  # "except the one already done": those with the state


@dataclass
class Evidence:
    """What the whole instruction mentions: the cross-check of a strict reading."""

    named: set[str] = field(default_factory=set)  # workpieces named by id
    kept: set[str] = field(default_factory=set)  # workpieces kept out of the job
    processes: set[OperationType] = field(default_factory=set)
    forbidden: set[OperationType] = field(default_factory=set)
    dests: set[str] = field(default_factory=set)  # machines named by id as destinations
    #: processes asked of each workpiece (named by id, or by a pronoun for one so named)
    asked: dict[str, set[OperationType]] = field(default_factory=dict)


class TolerantReader:
    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.vocab = SceneWords(scene)
        self.evidence = Evidence()
        self._bases = {w.assemble_onto for w in scene.workpieces if w.assemble_onto}
        self._besides: frozenset[OperationType] = frozenset()
        self._type_words = {x for w in scene.workpieces for x in split_words(w.type)}

    # -- the whole instruction -----------------------------------------------------------

    def read(self, text: str, limit: int = 3) -> list[GoalSpec]:
        """Up to `limit` goal specs, one per way of reading its ambiguous descriptions."""
        pieces = self.pieces(text)
        ambiguous = [i for i, p in enumerate(pieces) if p.dests and len(p.dests[-1]) > 1]
        options = [pieces[i].dests[-1] for i in ambiguous]
        out: list[GoalSpec] = []
        for pick in itertools.islice(itertools.product(*options), limit * 2):
            spec = self._compose(pieces, dict(zip(ambiguous, pick, strict=True)))
            if spec is not None and spec not in out:
                out.append(spec)
        return out[:limit]

    def pieces(self, text: str) -> list[_Piece]:
        try:
            tokens = tokenize(text, self.scene)
        except InstructionError:
            return []
        out: list[_Piece] = []
        for sentence in sentences(tokens):
            self._besides = frozenset(
                VERBS[b]
                for t in sentence
                if t.entity is None
                and (b := VERB_FORMS.get(t.word)) is not None
                and b not in AMBIGUOUS_PROCESSES
                and VERBS[b] is not T
            )  # "deburr and polish": the deburring is not the polish
            current: list[Token] = []
            for tok in [*sentence, None]:
                if (
                    tok is None
                    or (tok.entity is None and tok.word in _BREAKS)
                    or (self._next_step(sentence, tok, current))
                ):
                    if current:
                        piece = self._piece(current, out)
                        verbless = not any(VERB_FORMS.get(t.word) for t in current)
                        if current[0].word == "and" and out and out[-1].keep and verbless:
                            piece.excluded += piece.parts  # "leave A in the tray, and B on ..."
                            piece.parts, piece.dests, piece.keep = [], [], True
                        self._add(out, piece)
                    current = []
                else:
                    current.append(tok)
        for piece in out:
            for wp in self._joined(piece.parts, piece.processes):
                if wp in self.evidence.named and wp not in piece.excluded:
                    asked = set(piece.processes) - set(piece.unsure)
                    self.evidence.asked.setdefault(wp, set()).update(asked)
        return out

    @staticmethod
    def _next_step(sentence: list[Token], tok: Token, current: list[Token]) -> bool:
        """'Polish W1 and bevel W2': 'and' before a verb, once a part is named, starts
        the next step (not so in 'deburr and weld all brackets')."""
        if tok.entity is not None or tok.word not in ("and", "&"):
            return False
        at = sentence.index(tok)
        nxt = sentence[at + 1] if at + 1 < len(sentence) else None
        if nxt is None or nxt.entity is not None or verb_form(nxt.word) != "base":
            return False
        return any(t.entity is not None and t.entity.kind == "workpiece" for t in current)

    @staticmethod
    def _add(out: list[_Piece], piece: _Piece) -> None:
        """A piece that only names parts ("G3, G4, G5 -> weld") lends them to the next."""
        if out and out[-1].parts and not _acts(out[-1]) and not out[-1].excluded:
            piece.parts = [*out[-1].parts, *(p for p in piece.parts if p not in out[-1].parts)]
            if piece.pronoun:
                piece.parts = out[-1].parts
            out.pop()
        out.append(piece)

    # -- one piece -----------------------------------------------------------------------

    def _piece(self, toks: list[Token], before: list[_Piece]) -> _Piece:
        piece = _Piece()
        said = [t.word if t.entity is None else "" for t in toks]
        excepting = False
        for i, tok in enumerate(toks):
            w = said[i]
            if w in EXCEPT_WORDS and not self._connective(toks, i):
                excepting = True
                continue
            if w in _KEEP or w in _LATER:
                piece.keep = True
            if w in _LIKEWISE:
                piece.again = True
            ids = self._workpieces_at(toks, i, piece, before)
            if ids:
                lead_prep = next((x for x in reversed(said[:i]) if x and x not in _SKIP), "")
                if lead_prep in _ONTO and all(x in self._bases for x in ids):
                    piece.targets.extend(ids)  # "goes on the frame": where parts are joined
                elif excepting:
                    piece.excluded.extend(ids)
                else:
                    piece.parts.extend(ids)
                continue
            if excepting and (w == "already" or state_word(w)):
                piece.except_done = True  # "except the one that was already done"
            lead = said[i - 1] if i else ""
            if tok.entity is not None and _is_process_word(tok.word) and lead not in _NOUN_LEAD:
                w = tok.word  # a machine called "Weld", used as the verb: "bevel, weld it"
            elif machine := self._machine_at(toks, i):
                self._place(piece, machine, said[:i], tok.entity is not None, excepting, before)
                continue
            if w in _SCRAP and not any(tok.entity for tok in toks[i + 1 : i + 2]):
                rejects = self._rejects()
                if rejects and not piece.dests:
                    piece.dests.append(rejects)
                continue
            compound = i + 1 < len(toks) and toks[i + 1].word in self._type_words
            if w in self._type_words and compound:
                continue  # "the mounting brackets": part of a type, not a process
            op = self._process(w, said[max(0, i - 3) : i])
            if op is None:
                continue
            prev = said[max(0, i - 3) : i]
            negated = any(p in NEGATIONS or p in ("skip", "don't", "dont") for p in prev)
            (piece.forbidden if negated else piece.processes).append(op)
            if self._two_meanings(w):
                piece.unsure.append(op)
        self._implied_join(toks, piece)
        if piece.except_done:
            done = [p for p in piece.parts if self._has_done(p, piece.processes)]
            piece.parts = [p for p in piece.parts if p not in done]
            piece.excluded += done
        if piece.keep and not (piece.processes or piece.forbidden or piece.dests):
            if piece.pronoun and self._worked_on(piece.parts, before):
                piece.parts = []  # "..., then leave it there": where the work left it
            else:
                piece.excluded += piece.parts
                piece.parts = []
        self.evidence.kept.update(piece.excluded)
        self.evidence.processes.update(piece.processes)
        self.evidence.forbidden.update(piece.forbidden)
        return piece

    @staticmethod
    def _connective(toks: list[Token], i: int) -> bool:
        """'..., but first polish them': 'but' joining two steps, not an exception."""
        nxt = toks[i + 1] if i + 1 < len(toks) else None
        if toks[i].word != "but" or nxt is None or nxt.entity is not None:
            return False
        return nxt.word in _STEP_WORDS or verb_form(nxt.word) == "base"

    @staticmethod
    def _worked_on(parts: list[str], before: list[_Piece]) -> bool:
        return any(set(parts) & set(b.parts) and (b.processes or b.dests) for b in before)

    def _place(
        self,
        piece: _Piece,
        machine: list[str],
        said: list[str],
        by_id: bool,
        excepting: bool,
        before: list[_Piece],
    ) -> None:
        """A machine named in a piece: where its parts go, where they are, or where a
        process happens."""
        prep = next((w for w in reversed(said) if w and w not in _SKIP), "")
        held = self._held(machine)
        at = len(said) - 1 - said[::-1].index(prep) if prep in said else -1
        negated = at > 0 and said[at - 1] in ("not", "never")
        if prep in _PREPS and (negated or "nothing" in said[:at]):
            return  # "not on the conveyor", "nothing goes in the scrap bin": no destination
        if prep in _KEEP or prep in ("touch", "clear"):  # "leave pallet 1 alone"
            piece.keep = True
            piece.excluded += sorted(held, key=list(self.scene.workpieces_by_id).index)
            return
        where = prep in LOC_PREPS or prep in SOURCE_PREPS
        if where and piece.keep and piece.pronoun and self._worked_on(piece.parts, before):
            done = {op for b in before if set(b.parts) & set(piece.parts) for op in b.processes}
            there = [m for m in machine if any(self.scene.machines_by_id[m].hosts(o) for o in done)]
            piece.dests.append(there or machine)  # "polish W1 ... leave it on the table"
            return
        if where and (piece.keep or any(w in _ONES for w in said[-3:])) and not piece.processes:
            piece.parts = piece.parts or sorted(held, key=list(self.scene.workpieces_by_id).index)
            return  # "the ones on the infeed can stay", "leave them on the pallet"
        if where and (piece.parts or said[-4:]) and any(w in _WHATEVER for w in said[-4:]):
            piece.parts = piece.parts or sorted(held, key=list(self.scene.workpieces_by_id).index)
            return  # "whatever is on Buffer 3"
        if prep in SOURCE_PREPS or (where and piece.parts and set(piece.parts) & held):
            narrowed = [p for p in piece.parts if p in held or p in piece.by_id]
            if not excepting:
                piece.parts = narrowed or piece.parts
            return
        if where and any(self.scene.machines_by_id[m].hosts(op) for m in machine for op in
                         piece.processes):  # fmt: skip
            return  # "polish W1 on Polish cell 2": where it happens
        if not any(self.scene.machines_by_id[m].hosts(T) for m in machine):
            return
        piece.dests.append(machine)
        if len(machine) == 1 and by_id:
            self.evidence.dests.add(machine[0])

    def _workpieces_at(
        self, toks: list[Token], i: int, piece: _Piece, before: list[_Piece]
    ) -> list[str]:
        tok = toks[i]
        if tok.entity is not None:
            if tok.entity.kind != "workpiece":
                return []
            self.evidence.named.add(tok.entity.id)
            piece.by_id.append(tok.entity.id)
            return self._range(toks, i) or [tok.entity.id]
        w = tok.word
        mentioned = [p for b in before for p in b.parts]
        if w in _REST or (w in ("other", "others") and i + 1 < len(toks)):
            return [x for x in self.scene.workpieces_by_id if x not in mentioned]
        nxt_word = toks[i + 1].word if i + 1 < len(toks) else ""
        quantifier = w in ("both", "these", "those") and bool(
            self.vocab.workpieces_tiered([nxt_word])[1] or nxt_word in _GENERIC
        )  # "both flanges": the flanges, not the parts just named
        if w in _PRONOUNS and not piece.parts and not quantifier:
            piece.pronoun = True
            last = next(
                (b.parts or b.excluded for b in reversed(before) if b.parts or b.excluded), []
            )
            return list(last)
        if w in _ALL and (
            i + 1 >= len(toks) or toks[i + 1].word in _GENERIC or w in ("everything", "anything")
        ):
            return list(self.scene.workpieces_by_id)
        if w in _GENERIC and not any(t.word in _ALL for t in toks[max(0, i - 2) : i]):
            return []
        if w in _GENERIC:
            return list(self.scene.workpieces_by_id)
        if state_word(w) or VERB_FORMS.get(w):
            return []
        nxt = toks[i + 1] if i + 1 < len(toks) else None
        if nxt is not None and nxt.entity is not None and nxt.entity.kind == "workpiece":
            return []  # "bracket L1", "housings A1 and A2": the type names the ids after it
        owner = self._owner(toks, i, piece, before)
        if owner is not None:
            return owner
        level, ids = self.vocab.workpieces_tiered([w])
        if level != 2 or not ids:
            return []
        numbers = self._numbers_after(toks, i)
        if numbers:  # "Shells 1 and 2": those of the type with these numbers
            return [x for n in numbers for x in self.vocab.by_number(list(ids), n)]
        if any(t.word in ("other", "others", "rest", "remaining") for t in toks[max(0, i - 3) : i]):
            return [x for x in ids if x not in mentioned]  # "the other two shells"
        quantified = any(t.word in _ALL | _PRONOUNS for t in toks[max(0, i - 3) : i])
        if singular(w) == w and len(ids) > 1 and not quantified:
            return []  # "the housing" where there are several: which one is not said
        return list(ids)

    def _owner(
        self, toks: list[Token], i: int, piece: _Piece, before: list[_Piece]
    ) -> list[str] | None:
        """'its gusset', 'their seals', "Hub 2's bearing": the parts of that type that are
        joined onto the base just named."""
        if i == 0 or toks[i - 1].word not in ("its", "their", "'s"):
            return None
        level, ids = self.vocab.workpieces_tiered([toks[i].word])
        if level != 2 or not ids:
            return None
        named = [*piece.parts, *piece.targets] or next(
            ([*b.parts, *b.targets] for b in reversed(before) if b.parts or b.targets), []
        )
        if toks[i - 1].word == "'s" and i >= 2 and toks[i - 2].entity is not None:
            named = [toks[i - 2].entity.id]
        bases = [w for w in named if w in self._bases]
        if not bases:
            return None
        owned = [x for x in ids if self.scene.workpieces_by_id[x].assemble_onto in bases]
        return owned or None

    @staticmethod
    def _numbers_after(toks: list[Token], i: int) -> list[str]:
        out: list[str] = []
        for t in toks[i + 1 :]:
            if t.entity is None and t.word.isdigit():
                out.append(t.word)
            elif t.word not in ("and", ",", "&", "to") or not out:
                break
        return out

    def _range(self, toks: list[Token], i: int) -> list[str]:
        """'BR-1 to BR-4', 'W1-W3': the ids of the series between them."""
        if i + 2 >= len(toks) or toks[i + 1].word not in ("to", "-", "through", "thru"):
            return []
        last = toks[i + 2].entity
        first = toks[i].entity
        if first is None or last is None or last.kind != "workpiece":
            return []
        a, b = trailing_number(first.id), trailing_number(last.id)
        if a is None or b is None or a[0] != b[0] or int(a[1]) >= int(b[1]):
            return []
        out = []
        for wp in self.scene.workpieces_by_id:
            n = trailing_number(wp)
            if n is not None and n[0] == a[0] and int(a[1]) <= int(n[1]) <= int(b[1]):
                out.append(wp)
        return out

    def _machine_at(self, toks: list[Token], i: int) -> list[str]:
        """The machines a name or a description starting here may mean."""
        tok = toks[i]
        if tok.entity is not None:
            return [tok.entity.id] if tok.entity.kind == "machine" else []
        lead = toks[i - 1].word if i else ""
        if i and lead not in _SKIP and lead not in _PREPS and lead not in ("and", "-"):
            return []
        if toks[i].word in _SKIP or toks[i].word in _WHATEVER or toks[i].word in _GENERIC:
            return []
        words: list[str] = []
        for t in toks[i:]:
            if t.entity is not None or (not t.word.isalnum() and "-" not in t.word):
                break
            if t.word in EXCEPT_WORDS or t.word in ("and", "then", "with", "for"):
                break
            words.append(t.word)
        for n in range(len(words), 0, -1):
            if _is_process_word(words[n - 1]):
                continue  # "a weld", "deburr BR-1": the process, not the "Weld table"
            level, ids = self.vocab.machines_tiered(words[:n])
            indefinite = (
                toks[i - 1].word in ("a", "an", "any") or singular(words[n - 1]) != words[n - 1]
            )
            if ids and level >= 1 and len(ids) > 1 and indefinite:
                return []  # "to a fixture", "the assembly fixtures": any of them will do
            if ids and level >= 1:
                if "other" in words[:n] or toks[i - 1].word == "other":
                    return ids
                return list(ids)
        return []

    def _rejects(self) -> list[str]:
        """Where rejects go: the machines named for scrap or rejects."""
        return [
            m.id
            for m in self.scene.machines
            if {"scrap", "reject", "rejects", "quarantine"} & set(_LETTERS.split(m.id.lower()))
        ]

    def _implied_join(self, toks: list[Token], piece: _Piece) -> None:
        """'B1 + S1 into H1': parts put into or onto their base are joined to it, by the
        join the base's machine hosts."""
        if JOINS & set(piece.processes):
            return
        for i, tok in enumerate(toks[1:], 1):
            base = tok.entity.id if tok.entity and tok.entity.kind == "workpiece" else None
            if base in self._bases and toks[i - 1].word in ("into", "onto", "in_to", "on_to"):
                at = self.scene.initial_location.get(base, "")
                hosted = (
                    [op for op in JOINS if self.scene.machines_by_id[at].hosts(op)] if at else []
                )
                if len(hosted) == 1:
                    piece.processes.append(hosted[0])
                return

    def _has_done(self, wp: str, ops: list[OperationType]) -> bool:
        states = self.scene.workpieces_by_id[wp].states
        return any(RESULT_STATE[op] in states for op in ops if op in RESULT_STATE)

    def _two_meanings(self, word: str) -> bool:
        """'deburr' in a cell that can both bevel and polish."""
        options = AMBIGUOUS_PROCESSES.get(VERB_FORMS.get(word, word), ())
        return sum(any(m.hosts(o) for m in self.scene.machines) for o in options) > 1

    def _held(self, machines: list[str]) -> set[str]:
        return {w for w, m in self.scene.initial_location.items() if m in machines}

    def _process(self, w: str, prev: list[str]) -> OperationType | None:
        base = VERB_FORMS.get(w)
        if base is not None and VERBS[base] is not T:
            state = state_word(w)
            if state is not None and not any(p in _PASSIVE for p in prev[-2:]):
                return None  # "already polished": a state, not a request
        elif w not in PROCESS_NOUNS:
            return None
        try:
            return self.vocab.process_of(w, self._besides)
        except InstructionError:
            return None  # "deburr" where it could be two processes: no guess

    # -- goals ---------------------------------------------------------------------------

    def _compose(self, pieces: list[_Piece], pick: dict[int, str]) -> GoalSpec | None:
        order: list[str] = []
        processes: dict[str, list[OperationType]] = {}
        dest: dict[str, str] = {}
        kept = {p for piece in pieces for p in piece.excluded}
        named_kept = kept & self.evidence.named
        last: list[str] = []
        previous: list[OperationType] = []
        pending: list[OperationType] = []
        for index, piece in enumerate(pieces):
            if piece.again and not piece.processes:
                piece.processes = list(previous)  # "K2 likewise", "same again for K2"
            if pending and piece.parts and not piece.processes:
                piece.processes = pending  # "press-fit: B1 + S1 into H1"
            pending = []
            if piece.processes and not piece.parts and not last and not piece.dests:
                pending = list(piece.processes)  # a heading that names the work only
                continue
            bases_only = all(p in self._bases for p in piece.parts)
            if bases_only and JOINS & set(piece.processes) and (piece.parts or piece.targets):
                scope = [*(piece.parts or last), *piece.targets]  # "..., screw onto Housing 1"
            else:
                scope = piece.parts or (last if piece.processes or piece.dests else [])
            scope = [
                p for p in scope if p not in kept or (p in piece.parts and p not in named_kept)
            ]
            last = [p for p in scope if p not in piece.targets] or last
            previous = piece.processes or previous
            scope = self._joined([*scope, *piece.targets], piece.processes)
            for wp in scope:
                if wp not in order:
                    order.append(wp)
                mine = processes.setdefault(wp, [])
                mine += [op for op in piece.processes if op not in mine]
                mine[:] = [op for op in mine if op not in piece.forbidden]
                if piece.dests:
                    chosen = piece.dests[-1][0] if len(piece.dests[-1]) == 1 else pick.get(index)
                    if chosen is not None:
                        dest[wp] = chosen
        goals = [g for wp in order if (g := self._goal(wp, processes[wp], dest.get(wp)))]
        goals += [
            WorkpieceGoal(workpiece=wp, stays=True)
            for wp in sorted(named_kept)
            if all(g.workpiece != wp for g in goals)
        ]
        if not any(g.processes or g.destination for g in goals):
            return None
        return GoalSpec(goals=goals)

    def _joined(self, scope: list[str], ops: list[OperationType]) -> list[str]:
        """'press the bearing and the seal into hub 2': of the parts named, those that go
        onto a base named beside them; the base itself receives nothing."""
        if not JOINS & set(ops):
            return scope
        onto = {w: self.scene.workpieces_by_id[w].assemble_onto for w in scope}
        bases = {w for w in scope if any(b == w for b in onto.values())}
        if not bases:
            return scope
        return [w for w in scope if onto[w] in bases]

    def _goal(self, wp: str, ops: list[OperationType], dest: str | None) -> WorkpieceGoal | None:
        piece = self.scene.workpieces_by_id[wp]
        base = piece.assemble_onto
        kept = [
            op
            for op in dict.fromkeys(ops)
            if not (op in JOINS and base is None and wp in self._bases)  # parts go onto it
            and any(m.hosts(op) for m in self.scene.machines)
            and RESULT_STATE[op] not in piece.states
        ]
        if dest == self.scene.initial_location.get(wp) and not kept:
            dest = None
        if dest and any(self.scene.machines_by_id[dest].hosts(op) for op in kept):
            dest = None  # "into FX-7 and get screwed onto HSG-114": where it happens
        if not kept and dest is None:
            return None
        return WorkpieceGoal(
            workpiece=wp,
            processes=[ProcessGoal(type=op) for op in kept],
            destination=dest,
            onto=base if any(op in JOINS for op in kept) else None,
        )


def _acts(piece: _Piece) -> bool:
    return bool(piece.processes or piece.forbidden or piece.dests or piece.keep)


def _is_process_word(word: str) -> bool:
    base = VERB_FORMS.get(word)
    return word in PROCESS_NOUNS or (base is not None and VERBS[base] is not T)
