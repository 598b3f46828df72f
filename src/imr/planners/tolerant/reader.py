"""The tolerant reader itself: an instruction's sentences cut into pieces, and in each
the workpieces, processes, places and keeping words it mentions."""

from __future__ import annotations

import itertools

from imr.errors import InstructionError
from imr.goals.models import GoalSpec
from imr.planners.symbolic.function_words import (
    EXCEPT_WORDS,
    NEGATIONS,
)
from imr.planners.symbolic.lexicon import (
    AMBIGUOUS_PROCESSES,
    PROCESS_NOUNS,
    VERB_FORMS,
    VERBS,
    singular,
    state_word,
    verb_form,
)
from imr.planners.symbolic.scenewords import SceneWords, trailing_number
from imr.planners.symbolic.tokens import Token, sentences, split_words, tokenize
from imr.planners.tolerant.compose import Composer
from imr.planners.tolerant.pieces import Evidence, Piece, acts
from imr.planners.tolerant.places import PlaceReader
from imr.planners.tolerant.words import (
    ALL,
    BREAKS,
    GENERIC,
    JOINS,
    KEEP,
    LATER,
    LIKEWISE,
    NEEDS,
    NOT_NOUNS,
    NOUN_LEAD,
    ONTO,
    OUT,
    PASSIVE,
    PRONOUNS,
    REST,
    SCRAP,
    SKIP,
    STEP_WORDS,
    T,
    is_process_word,
)
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE, OperationType


class TolerantReader(PlaceReader, Composer):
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

    def pieces(self, text: str) -> list[Piece]:
        try:
            tokens = tokenize(text, self.scene)
        except InstructionError:
            return []
        out: list[Piece] = []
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
                    or (tok.entity is None and tok.word in BREAKS)
                    or (self._next_step(sentence, tok, current))
                ):
                    if current:
                        piece = self._piece(current, out)
                        verbless = not any(VERB_FORMS.get(t.word) for t in current)
                        if current[0].word == "and" and out and out[-1].keep and verbless:
                            piece.excluded += piece.parts  # "keep W1 on the rack, and W2 on ..."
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
    def _add(out: list[Piece], piece: Piece) -> None:
        """A piece that only names parts ("G3, G4, G5 -> weld") lends them to the next."""
        if out and out[-1].parts and not acts(out[-1]) and not out[-1].excluded:
            piece.parts = [*out[-1].parts, *(p for p in piece.parts if p not in out[-1].parts)]
            if piece.pronoun:
                piece.parts = out[-1].parts
            out.pop()
        out.append(piece)

    # -- one piece -----------------------------------------------------------------------

    def _piece(self, toks: list[Token], before: list[Piece]) -> Piece:
        piece = Piece()
        said = [t.word if t.entity is None else "" for t in toks]
        excepting = False
        for i, tok in enumerate(toks):
            w = said[i]
            if w in EXCEPT_WORDS and not self._connective(toks, i):
                excepting = True
                continue
            if w in KEEP or w in LATER:
                piece.keep = True
            if w in LIKEWISE:
                piece.again = True
            ids = self._workpieces_at(toks, i, piece, before)
            if ids:
                lead_prep = next((x for x in reversed(said[:i]) if x and x not in SKIP), "")
                if lead_prep in ONTO and all(x in self._bases for x in ids):
                    piece.targets.extend(ids)  # "fits on the base": where parts are joined
                elif excepting:
                    piece.excluded.extend(ids)
                else:
                    piece.parts.extend(ids)
                continue
            if excepting and (w == "already" or state_word(w)):
                piece.except_done = True  # "except those beveled before"
            lead = said[i - 1] if i else ""
            if tok.entity is not None and is_process_word(tok.word) and lead not in NOUN_LEAD:
                w = tok.word  # a machine called "Weld", used as the verb: "bevel, weld it"
            elif machine := self._machine_at(toks, i):
                self._place(piece, machine, said[:i], tok.entity is not None, excepting, before)
                continue
            if w in OUT and i == len(toks) - 1 and not piece.dests and self._exits():
                piece.dests.append(self._exits())  # "... then out", "ship it"
                continue
            if w in SCRAP and not any(tok.entity for tok in toks[i + 1 : i + 2]):
                rejects = self._rejects()
                if rejects and not piece.dests:
                    piece.dests.append(rejects)
                continue
            compound = i + 1 < len(toks) and toks[i + 1].word in self._type_words
            if (w in self._type_words and compound) or self._modifier(toks, i):
                continue  # "the welding studs", "a scratched polishing pad": not a process
            op = self._process(w, said[max(0, i - 3) : i], said[:i])
            if op is None:
                continue
            prev = said[max(0, i - 3) : i]
            negated = any(p in NEGATIONS or p in ("skip", "don't", "dont") for p in prev)
            (piece.forbidden if negated else piece.processes).append(op)
            if self._two_meanings(w):
                piece.unsure.append(op)
        self._implied_join(toks, piece)
        piece.dests = [d for d in piece.dests if not self._site(piece, d)]  # "-> PT-3 polish"
        piece.parts = [p for p in piece.parts if p not in piece.excluded]
        if piece.except_done:
            done = [p for p in piece.parts if self._has_done(p, piece.processes)]
            piece.parts = [p for p in piece.parts if p not in done]
            piece.excluded += done
        if piece.keep and not (piece.processes or piece.forbidden or piece.dests):
            if piece.pronoun and self._worked_on(piece.parts, before):
                piece.parts = []  # "..., then let it stay there": where the work left it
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
        return nxt.word in STEP_WORDS or verb_form(nxt.word) == "base"

    def _workpieces_at(
        self, toks: list[Token], i: int, piece: Piece, before: list[Piece]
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
        if w in REST or (w in ("other", "others") and i + 1 < len(toks)):
            return [x for x in self.scene.workpieces_by_id if x not in mentioned]
        nxt_word = toks[i + 1].word if i + 1 < len(toks) else ""
        quantifier = w in ("both", "these", "those") and bool(
            self.vocab.workpieces_tiered([nxt_word])[1] or nxt_word in GENERIC
        )  # "both flanges": the flanges, not the parts just named
        if w in PRONOUNS and not piece.parts and not quantifier:
            piece.pronoun = True
            last = next(
                (b.parts or b.excluded for b in reversed(before) if b.parts or b.excluded), []
            )
            return list(last)
        if w in ALL and (
            i + 1 >= len(toks) or toks[i + 1].word in GENERIC or w in ("everything", "anything")
        ):
            return list(self.scene.workpieces_by_id)
        if w in GENERIC and not any(t.word in ALL for t in toks[max(0, i - 2) : i]):
            return []
        if w in GENERIC:
            return list(self.scene.workpieces_by_id)
        if state_word(w) or VERB_FORMS.get(w):
            return []
        nxt = toks[i + 1] if i + 1 < len(toks) else None
        if nxt is not None and nxt.entity is not None and nxt.entity.kind == "workpiece":
            return []  # "gear G2", "covers C7 and C8": the type names the ids after it
        owner = self._owner(toks, i, piece, before)
        if owner is not None:
            return owner
        level, ids = self.vocab.workpieces_tiered([w])
        if level != 2 or not ids:
            return []
        numbers = self._numbers_after(toks, i)
        if numbers:  # "Hubs 3 and 4": those of the type with these numbers
            return [x for n in numbers for x in self.vocab.by_number(list(ids), n)]
        if any(t.word in ("other", "others", "rest", "remaining") for t in toks[max(0, i - 3) : i]):
            return [x for x in ids if x not in mentioned]  # "the other three plates"
        quantified = any(t.word in ALL | PRONOUNS for t in toks[max(0, i - 3) : i])
        if singular(w) == w and len(ids) > 1 and not quantified:
            return []  # "the housing" where there are several: which one is not said
        return list(ids)

    def _owner(
        self, toks: list[Token], i: int, piece: Piece, before: list[Piece]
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
        owner = toks[i - 2].entity if i >= 2 else None
        if toks[i - 1].word == "'s" and owner is not None:
            named = [owner.id]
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

    def _implied_join(self, toks: list[Token], piece: Piece) -> None:
        """'P4 + P5 into P1': parts put into or onto their base are joined to it, by the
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

    @staticmethod
    def _modifier(toks: list[Token], i: int) -> bool:
        """An -ing word before a plain noun describes it ("a scratched polishing pad")."""
        nxt = toks[i + 1] if i + 1 < len(toks) else None
        if not toks[i].word.endswith("ing") or nxt is None or nxt.entity is not None or i == 0:
            return False
        prev = toks[i - 1].word
        adjective = prev.endswith("ed") and prev not in NEEDS and len(prev) > 4  # "cracked"
        described = prev in ("a", "an", "the", "its", "their") or adjective
        w = nxt.word
        return described and w.isalpha() and w not in NOT_NOUNS and VERB_FORMS.get(w) is None

    @staticmethod
    def _in_a_run(prev: list[str]) -> bool:
        """'is to be welded, ground and beveled': a participle in a list after a request."""
        return len(prev) >= 2 and prev[-1] in (",", "and") and state_word(prev[-2]) is not None

    def _has_done(self, wp: str, ops: list[OperationType]) -> bool:
        states = self.scene.workpieces_by_id[wp].states
        return any(RESULT_STATE[op] in states for op in ops if op in RESULT_STATE)

    def _two_meanings(self, word: str) -> bool:
        """'deburr' in a cell that can both bevel and polish."""
        options = AMBIGUOUS_PROCESSES.get(VERB_FORMS.get(word, word), ())
        return sum(any(m.hosts(o) for m in self.scene.machines) for o in options) > 1

    def _process(self, w: str, prev: list[str], so_far: list[str]) -> OperationType | None:
        base = VERB_FORMS.get(w)
        if base is not None and VERBS[base] is not T:
            state = state_word(w)
            asked = any(p in PASSIVE for p in prev[-2:]) or any(p in NEEDS for p in so_far)
            if state is not None and not (asked or self._in_a_run(prev)):
                return None  # "already polished": a state, not a request
        elif w not in PROCESS_NOUNS:
            return None
        try:
            return self.vocab.process_of(w, self._besides)
        except InstructionError:
            return None  # "deburr" where it could be two processes: no guess

    # -- goals ---------------------------------------------------------------------------
