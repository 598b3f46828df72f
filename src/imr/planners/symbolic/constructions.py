"""The constructions a sentence is read by, as one ordered table.

Inside a sentence the parser stands at some word and tries each construction in the
order of `CONSTRUCTIONS`; the first that reads something there wins, adds what it read
to the sentence's clauses and the parser goes on after it. A construction is one
function `(parser, sentence) -> bool`: True when it read something (and moved on), False
when it does not apply here (and moved nothing). Its words live in the lexicon
(`lexicon`, `function_words`, `shopfloor_words`, `remark_words`); its row says why it
stands where it stands; `tests/planners/test_planner_constructions.py` reads each row's example.

To add one: write the function, put its row where its `why` holds, add its example.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from imr.planners.symbolic.clauses import Order
from imr.planners.symbolic.function_words import SUBORDINATORS
from imr.planners.symbolic.lexicon import VERB_PREFIXES
from imr.planners.symbolic.syntax import Clause, Phrase, Prep

if TYPE_CHECKING:
    from imr.planners.symbolic.shopfloor import ShopFloorParser

_MANNERS = VERB_PREFIXES | frozenset({"quick", "light", "final", "good", "proper"})


@dataclass
class Sentence:
    """What the constructions of one sentence share: the clauses read so far, the verb
    forms the sentence's opening allows, its topic ("For both shells: ..."), the robots
    it names, and two flags: the next clause goes before the last ("before that"), and
    nothing was read since the last clause (a missing verb is then the complaint)."""

    out: Order
    forms: tuple[str, ...]
    topic: list[Phrase] | None
    topic_preps: list[Prep]
    robots: list[Phrase] = field(default_factory=list)
    before: bool = False
    fresh: bool = True

    def added(self) -> None:
        self.before, self.fresh = False, False


Read = Callable[["ShopFloorParser", Sentence], bool]


@dataclass(frozen=True)
class Construction:
    name: str
    read: Read
    example: str  # a sentence this construction reads (its test)
    why: str  # why it stands where it stands in the order


# -- the constructions, in the order they are tried ---------------------------------------


def subordinate_first(p: ShopFloorParser, s: Sentence) -> bool:
    """'Once W1 is polished, move it to the belt': the subordinate clause, then the main."""
    if p.word() not in SUBORDINATORS:
        return False
    p._prefixed(s.out, s.forms, s.topic, s.topic_preps)
    s.added()
    return True


def repeat(p: ShopFloorParser, s: Sentence) -> bool:
    """'Do the same for W2': the last clause again, for other workpieces."""
    again = p.repeat()
    if again is None:
        return False
    s.out.add(again, before_last=s.before)
    s.added()
    return True


def arrow_before_verb(p: ShopFloorParser, s: Sentence) -> bool:
    """'bevel -> seam weld': an arrow between two steps is a 'then'."""
    if p.word() == "->" and p.is_verb(1, s.forms):
        p.take()
        return True
    return False


def step_extras(p: ShopFloorParser, s: Sentence) -> bool:
    """Words around a step that ask for nothing: 'as usual', 'I have checked them'."""
    return p._step_extras() or p._claim()


def subject_pronoun(p: ShopFloorParser, s: Sentence) -> bool:
    """'..., then it moves to the tray': a pronoun subject and its verb."""
    subject = p._subject_pronoun()
    if subject is None:
        return False
    clause = p.clause(("base", "third"), s.topic, s.topic_preps)
    clause.objects = clause.objects or [subject]
    s.out.add(clause, before_last=s.before)
    s.added()
    p._trailing_subordinates(s.out, clause)
    return True


def _shop(read: Callable[[ShopFloorParser], Clause | None]) -> Read:
    """A shop-floor construction: one reader of the parser that returns a clause or None."""

    def construction(p: ShopFloorParser, s: Sentence) -> bool:
        shop = read(p)
        if shop is None:
            return False
        shop.topic, shop.topic_preps = s.topic, list(s.topic_preps)
        s.out.add(shop, before_last=s.before and not shop.remark)
        s.added()
        if shop.verbs:
            p._trailing_subordinates(s.out, shop)
        return True

    construction.__doc__ = read.__doc__
    return construction


def verb_clause(p: ShopFloorParser, s: Sentence) -> bool:
    """The imperative clause: '[manner] verb [objects] [places]', and the gapped clauses
    after it ('polish W1 on table 1 and W2 on table 2'). It never declines: where no verb
    stands, the sentence is refused here."""
    forms = s.forms
    if p.word() in _MANNERS and p.is_verb(1, forms):
        manner = p.take().word  # "fine polish", "quick grind": a manner
        p.manner = manner if manner in VERB_PREFIXES else None
    if p.word() == "to" and (p.is_verb(1) or p.word(1) == "be"):
        p.take()
        if p.word() == "be":
            p.take()
            forms = ("past",)
    if not p.is_verb(forms=forms):
        raise p.fail(verb=s.fresh)
    clause = p.clause(forms, s.topic, s.topic_preps)
    clause.robots = s.robots
    first = p._first
    # "... first": before the clause just read, also one of an earlier sentence
    s.out.add(clause, before_last=s.before or (first and bool(s.out.clauses)))
    s.added()
    p._trailing_subordinates(s.out, clause)
    while p._gap(s.out, clause):
        p._trailing_subordinates(s.out, s.out.clauses[-1])
    return True


def _row(name: str, read: Read, example: str, why: str) -> Construction:
    return Construction(name, read, example, why)


def _shop_row(name: str, method: str, example: str, why: str) -> Construction:
    def read(p: ShopFloorParser) -> Clause | None:
        result: Clause | None = getattr(p, method)()
        return result

    read.__doc__ = method
    return _row(name, _shop(read), example, why)


CONSTRUCTIONS: tuple[Construction, ...] = (
    _row("subordinate first", subordinate_first, "Once W1 is polished, move it to the belt.",
         "A sentence that opens with 'once', 'after', 'before' is read whole from there."),
    _row("repeat", repeat, "Polish W1. Do the same for W2.",
         "'do the same' would otherwise read as a verb 'do' with an object 'the same'."),
    _row("arrow before a verb", arrow_before_verb, "W1: bevel -> polish.",
         "An arrow before a verb joins steps; before a machine it is a move (read later)."),
    _row("step extras", step_extras, "W1: bevel only, then the belt.",
         "'only', 'no deburr' in a step list ask for nothing; taken before a verb is sought."),
    _row("subject pronoun", subject_pronoun,
         "W3 still needs a bevel, then it moves to the scrap bin.",
         "'they go' is a clause with a subject, not an imperative 'go' with no object."),
    _shop_row("not processed", "_not_processed", "Move W1 to the belt, but don't polish it.",
              "A negated process must be seen before its verb is read as a request."),
    _shop_row("kept object", "_kept_object", "Polish W1 and leave W2 where it is.",
              "'leave W2 where it is' keeps a part; read before 'leave' as a move."),
    _shop_row("give", "_give", "Give W1 a polish.",
              "'give W1 a polish': 'give' is not a move here; read before moves."),
    _shop_row("causative", "_causative", "Have W1 polished.",
              "'have W1 polished': no imperative 'have'; read before the verb clause."),
    _shop_row("nothing else", "_nothing_else", "Polish W1 and nothing else.",
              "'nothing else' asks for nothing; read before it could be an object."),
    _shop_row("declarative", "_declarative", "Bevel W3. W2 came back chipped, scrap it.",
              "A segment that states and asks nothing; its parts are what a pronoun means next."),
    _shop_row("bare move", "_bare_move", "W1 to the belt.",
              "A part and a destination with no verb: the last try before a verb."),
    _row("verb clause", verb_clause, "Polish W1 and put it on the belt.",
         "The imperative: last, because it refuses a sentence that has no verb."),
)  # fmt: skip
