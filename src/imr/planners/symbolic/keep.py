"""Parts an instruction keeps out of the job: "leave C3 alone", "B2 stays on Pallet A",
"W4 can wait", "the caps will be fitted later", "not W5", "No welding today." (see the
table in `imr.planners.symbolic.shopfloor`). A kept part is never touched: the router
holds it where it is, and a clause that asks for it by its id is a contradiction."""

from __future__ import annotations

from imr.errors import InstructionError
from imr.planners.symbolic.function_words import (
    ADVERBS,
    EXCEPT_WORDS,
    GOAL_PREPS,
    LOC_PREPS,
    MODALS,
)
from imr.planners.symbolic.lexicon import (
    process_word,
)
from imr.planners.symbolic.remark_words import harmless
from imr.planners.symbolic.remarks import SEPARATORS, RemarkParser
from imr.planners.symbolic.shopfloor_words import (
    JOB_WORDS,
    KEEP_VERBS,
    LATER_WORDS,
    LEAVE_ENDINGS,
    STAY_VERBS,
)
from imr.planners.symbolic.syntax import Clause, Phrase, Prep
from imr.scene.vocabulary import OperationType

T = OperationType.TRANSPORT
PROCESSES = tuple(op for op in OperationType if op is not T)
_NOT = frozenset({"not", "'t", "never", "no"})
#: "not for this ticket", "not yet", "hands off": not part of this job.
_NOT_NOW = JOB_WORDS | LATER_WORDS | frozenset({"yet", "today", "touched", "today's"})


class KeepParser(RemarkParser):
    # -- helpers -------------------------------------------------------------------------

    def _segment_end(self, start: int | None = None) -> int:
        i = self.pos if start is None else start
        while i < len(self.tokens) and (
            self.tokens[i].entity is not None or self.tokens[i].word not in SEPARATORS
        ):
            i += 1
        return i

    def _words_between(self, start: int, end: int) -> list[str]:
        return [t.word for t in self.tokens[start:end] if t.entity is None]

    def _process_word(self, k: int = 0) -> OperationType | None:
        return process_word(self.word(k))

    def _stays_clause(
        self, objects: list[Phrase], preps: list[Prep], start: int, nothing: bool = False
    ) -> Clause:
        """A clause that keeps `objects` out of the job (`nothing`: a remark only)."""
        first = self.tokens[start]
        end = self.tokens[max(self.pos - 1, start)].end
        clause = Clause([], objects, preps, first.start, end, self.sentence, remark=True)
        clause.stays = not nothing
        return clause

    def _skip_to_separator(self) -> None:
        """The rest of a segment that asks for nothing: "for now", "until Monday"."""
        end = self._segment_end()
        if not harmless(self.tokens[self.pos : end]):
            raise self.fail()
        self.pos = end

    # -- parts kept out of the job -----------------------------------------------------------

    def _kept_subject(self, topic: list[Phrase], preps: list[Prep], start: int) -> Clause | None:
        """'W2 stays put', 'the base's parts stay on the rack', 'W4 can wait until
        Monday', 'W3 and W4 are on hold', 'the plates come later', 'The caps
        will be fitted later', 'Gussets are for tomorrow', 'B3 - hold', 'CVR-7 not on this
        order', 'others untouched'."""
        save = self.pos
        if self.word() in (":", "-"):
            self.take()
        while self.word() in ADVERBS or self.word() in ("still", "both", "all", "just", "only"):
            self.take()
        while self.word() in MODALS | {"can", "will", "may", "could", "'ll"} and self.word(1):
            if self.word() in ("is", "are") and self.word(1) == "on":
                break  # "H3 is on hold"
            self.take()
        end = self._segment_end()
        words = self._words_between(self.pos, end)
        if not words:
            self.pos = save
            return None
        w = words[0]
        kept = (
            w in STAY_VERBS
            or w in ("untouched", "hold")
            or (w in MODALS | {"can", "will", "may"} and "wait" in words)
            or ("hold" in words and ("on" in words or w == "hold"))
            or bool(set(words) & LATER_WORDS)
            or (w in _NOT | {"is", "are", "isn", "aren"} and bool(set(words) & _NOT_NOW))
        )
        goes = any(
            w in GOAL_PREPS and not (w == "to" and nxt == "be")
            for w, nxt in zip(words, [*words[1:], ""], strict=True)
        )
        if not kept or goes:
            self.pos = save
            return None
        place: list[Prep] = []
        while self.pos < end:
            if self.word() in ("on", "in", "at") and self.starts_phrase(1):
                pp = self.prep(descriptive=True)
                if all(self.kind(t) == "machine" for t in pp.targets):
                    place.append(pp)
                continue
            if self.tok() is not None and self.tok().entity is not None:  # type: ignore[union-attr]
                self.pos = save
                return None
            self.take()
        return self._stays_clause(topic, preps + place, start)

    def _not_processed(self) -> Clause | None:
        """'skip welding those', "no need to bevel it", 'do NOT weld', 'no
        processing', 'no more work on that one': these parts get no such process (moves stay
        allowed); asking for it elsewhere is a contradiction."""
        start = self.pos
        ops: list[OperationType] = []
        if self.word() in ("don", "do", "dont") and self.word(1) in _NOT:
            self.pos += 2
            if self.word() in ("bother", "waste"):
                self.take()
            op = self._process_word()
            if op is None:
                self.pos = start
                return None
            self.take()
            ops = [op]
        elif self.word() == "no" and self.word(1) in ("processing", "more", "work"):
            self.take()
            while self.word() in ("more", "work", "processing", "on"):
                self.take()
            ops = list(PROCESSES)
        else:
            return None
        objects = self.phrases() if self.starts_phrase() else []
        if not all(self._names_workpieces(p) for p in objects):
            self.pos = start
            return None
        self._skip_to_separator()
        clause = self._stays_clause(objects, [], start, nothing=True)
        clause.without = ops
        return clause

    def _kept_object(self) -> Clause | None:
        """ "Don't touch W3", "do not move the plates", "leave the others alone", "leave
        W2 where it is", "hold W2 back", "skip W4", "not W5, though", "no plates"."""
        start = self.pos
        w = self.word()
        if w in ("don", "do", "dont") and self.word(1) in _NOT:
            self.take()
            self.take()
            if self.word() not in KEEP_VERBS:
                self.pos = start
                return None
            self.take()
            if self.word() in ("with", "on"):
                self.take()
        elif (w in ("all", "everything") and self.word(1) in EXCEPT_WORDS) or (
            w in EXCEPT_WORDS and self.starts_phrase(1)
        ):  # "..., all except A2", "except L2": out of what was just asked
            self.pos += 1 if w in EXCEPT_WORDS else 2
            objects = self.phrases()
            if not all(self._names_workpieces(p) for p in objects):
                self.pos = start
                return None
            if self.word() == "," and self.word(1) in ("which", "who"):
                self._aside()  # "..., which stays where it is"
            return self._stays_clause(objects, [], start)
        elif w in ("never",) and self.word(1) in KEEP_VERBS:
            self.take()
            self.take()
        elif w in ("hold", "skip", "not", "no", "leave", "keep", "but_not", "and_not") and (
            self.starts_phrase(1)
        ):
            self.take()
            if w in ("skip", "no") and self._process_word(int(self.word() == "the")):
                self.pos += 1 + int(self.word() == "the")  # "skip the polish": nothing to do
                self._skip_to_separator()
                return self._stays_clause([], [], start, nothing=True)
        else:
            return None
        if not self.starts_phrase():
            self.pos = start
            return None
        try:
            objects = self.phrases()
        except InstructionError:
            self.pos = start
            return None
        if w in ("leave", "don", "do", "dont", "never") and all(
            self.kind(p) == "machine" for p in objects
        ):  # "Leave pallet 2 alone": what is on it
            objects = [_on(p) for p in objects]
        if not all(p.others or self._names_workpieces(p) for p in objects):
            self.pos = start
            return None
        places: list[Prep] = []
        if w in ("leave", "keep"):
            if self.word() in LEAVE_ENDINGS | {"back"} or self.word() == "as_is":
                self.take()
            elif self.word() == "where" or (self.word() == "in" and self.word(1) == "place"):
                while self.pos < self._segment_end():
                    self.take()
            elif self.word() in LOC_PREPS and self.starts_phrase(1):
                pp = self.prep(descriptive=True)
                self._skip_to_separator()  # "... till Monday", "... for the next shift"
                clause = self._stays_clause(objects, [pp], start)
                clause.leave = True  # stays if they are there already, else a move
                return clause
            else:
                self.pos = start
                return None
        elif w == "hold" and self.word() == "back":
            self.take()
        while self.word() in ("on", "in", "at") and self.starts_phrase(1):
            places.append(self.prep(descriptive=True))
        self._skip_to_separator()
        return self._stays_clause(objects, places, start)

    def _forbidden(self, out_forbidden: list[OperationType]) -> bool:
        """'No beveling for now.', 'no welding this shift': a process not to be done at all."""
        if self.word() not in ("no", "without") or self._process_word(1) is None:
            return False
        if self.pos != 0:
            return False
        op = self._process_word(1)
        save = self.pos
        self.take()
        self.take()
        if self._segment_end() != len(self.tokens) or not harmless(self.tokens[self.pos :]):
            self.pos = save
            return False
        self.pos = len(self.tokens)
        assert op is not None
        out_forbidden.append(op)
        return True


def _on(machine: Phrase) -> Phrase:
    """'everything on <machine>', for "leave the exit tray alone"."""
    where = Prep("loc", "on", machine.start, machine.end, [machine], descriptive=True)
    return Phrase(machine.start, machine.end, machine.text, pronoun="all", modifiers=[where])
