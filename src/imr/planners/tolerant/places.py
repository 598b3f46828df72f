"""Where a machine named in a piece puts its parts: where they go, where they are, where a
process happens, or which parts a keeping word holds ("leave pallet 1 alone")."""

from __future__ import annotations

from imr.planners.symbolic.function_words import EXCEPT_WORDS, LOC_PREPS, SOURCE_PREPS
from imr.planners.symbolic.lexicon import singular
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.tokens import Token
from imr.planners.tolerant.pieces import Evidence, Piece
from imr.planners.tolerant.words import (
    EXIT_WORDS,
    GENERIC,
    KEEP,
    LETTERS,
    ONES,
    PREPS,
    SKIP,
    WHATEVER,
    is_process_word,
)
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType

T = OperationType.TRANSPORT


class PlaceReader:
    scene: Scene
    vocab: SceneWords
    evidence: Evidence

    @staticmethod
    def _worked_on(parts: list[str], before: list[Piece]) -> bool:
        return any(set(parts) & set(b.parts) and (b.processes or b.dests) for b in before)

    def _place(
        self,
        piece: Piece,
        machine: list[str],
        said: list[str],
        by_id: bool,
        excepting: bool,
        before: list[Piece],
    ) -> None:
        """A machine named in a piece: where its parts go, where they are, or where a
        process happens."""
        prep = next((w for w in reversed(said) if w and w not in SKIP), "")
        held = self._held(machine)
        at = len(said) - 1 - said[::-1].index(prep) if prep in said else -1
        negated = at > 0 and said[at - 1] in ("not", "never")
        if prep in PREPS and (negated or "nothing" in said[:at]):
            return  # "not to the belt", "nothing goes to the reject bin": no destination
        if prep in KEEP or prep in ("touch", "clear"):  # "leave pallet 1 alone"
            piece.keep = True
            piece.excluded += sorted(held, key=list(self.scene.workpieces_by_id).index)
            return
        where = prep in LOC_PREPS or prep in SOURCE_PREPS
        if where and piece.keep and piece.pronoun and self._worked_on(piece.parts, before):
            done = {op for b in before if set(b.parts) & set(piece.parts) for op in b.processes}
            there = [m for m in machine if any(self.scene.machines_by_id[m].hosts(o) for o in done)]
            piece.dests.append(there or machine)  # "polish W1 ... let it stay on the table"
            return
        if where and (piece.keep or any(w in ONES for w in said[-3:])) and not piece.processes:
            piece.parts = piece.parts or sorted(held, key=list(self.scene.workpieces_by_id).index)
            return  # "the ones on the tray may wait", "keep them on the rack"
        if where and (piece.parts or said[-4:]) and any(w in WHATEVER for w in said[-4:]):
            order = list(self.scene.workpieces_by_id)
            on = [p for p in piece.parts if p in held]
            piece.parts = on or sorted(held, key=order.index)
            return  # "whatever sits on the tray", "everything on Rack 2"
        if prep in SOURCE_PREPS or (where and piece.parts and set(piece.parts) & held):
            narrowed = [p for p in piece.parts if p in held or p in piece.by_id]
            if not excepting:
                piece.parts = narrowed or piece.parts
            return
        if where and self._site(piece, machine):
            return  # "polish W1 on Polish cell 2": where it happens
        if not any(self.scene.machines_by_id[m].hosts(T) for m in machine):
            return
        piece.dests.append(machine)
        if len(machine) == 1 and by_id:
            self.evidence.dests.add(machine[0])

    def _exits(self) -> list[str]:
        """Where finished parts leave the cell: the machines named for it."""
        return [m.id for m in self.scene.machines if EXIT_WORDS & set(LETTERS.split(m.id.lower()))]

    def _site(self, piece: Piece, machine: list[str]) -> bool:
        """Whether `machine` is where one of the piece's processes happens; pinned in the
        goals when the cell has more than one machine for it ("on the fine polishing
        table", "polish (T-2)")."""
        hosted = [
            op for op in piece.processes
            if any(self.scene.machines_by_id[m].hosts(op) for m in machine)
        ]  # fmt: skip
        for op in hosted:
            hosts = [m for m in self.scene.machines if m.hosts(op)]
            if len(machine) == 1 and len(hosts) > 1:
                piece.sites[op] = machine[0]
        return bool(hosted)

    def _machine_at(self, toks: list[Token], i: int) -> list[str]:
        """The machines a name or a description starting here may mean."""
        tok = toks[i]
        if tok.entity is not None:
            return [tok.entity.id] if tok.entity.kind == "machine" else []
        lead = toks[i - 1].word if i else ""
        if i and lead not in SKIP and lead not in PREPS and lead not in ("and", "-"):
            return []
        if toks[i].word in SKIP or toks[i].word in WHATEVER or toks[i].word in GENERIC:
            return []
        words: list[str] = []
        for t in toks[i:]:
            if t.entity is not None or (not t.word.isalnum() and "-" not in t.word):
                break
            if t.word in EXCEPT_WORDS or t.word in ("and", "then", "with", "for"):
                break
            words.append(t.word)
        for n in range(len(words), 0, -1):
            if is_process_word(words[n - 1]):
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
            if {"scrap", "reject", "rejects", "quarantine"} & set(LETTERS.split(m.id.lower()))
        ]

    def _held(self, machines: list[str]) -> set[str]:
        return {w for w, m in self.scene.initial_location.items() if m in machines}
