"""The tolerant reader's words: where a piece of a sentence ends, which words keep parts
out of the job, which name all of them, and so on (the strict reader's lexicon besides)."""

from __future__ import annotations

import re

from imr.planners.symbolic.function_words import GOAL_PREPS, LOC_PREPS, SOURCE_PREPS
from imr.planners.symbolic.lexicon import PROCESS_NOUNS, VERB_FORMS, VERBS, words
from imr.scene.vocabulary import OperationType

T = OperationType.TRANSPORT
LETTERS = re.compile(r"[\W_\d]+")
JOINS = frozenset({OperationType.WELD, OperationType.ASSEMBLE})
#: Where one piece of a sentence ends and the next begins ("polish W1, then W2 to the bin").
BREAKS = frozenset({",", ";", ":", "then", "and_then", "after_that", "afterwards", "next"})
KEEP = frozenset(
    words(
        "leave leaves left skip skipped keep keeps hold holds held stay stays remain "
        "remains wait waits untouched alone ignore"
    )
)
LATER = frozenset(words("later tomorrow tomorrows monday next_shift hold"))
ALL = frozenset(words("all everything every each whole entire"))
REST = frozenset(words("rest others remaining the_rest"))
PRONOUNS = frozenset(words("it them they those these both"))
GENERIC = frozenset(words("part parts piece pieces workpiece workpieces item items"))
PUT = frozenset(
    words(
        "put puts place places set sets leave leaves drop drops load loads stage stages "
        "park parks stack stacks send sends move moves bring brings take takes ship ships "
        "return go goes end ends stick sticks hang unload transfer deliver"
    )
)
SKIP = frozenset(words("the a an this that our its their other same straight back"))
WHATEVER = frozenset(words("whatever whatever's what's everything anything all"))
ONES = frozenset(words("ones one parts pieces rest others"))
PREPS = GOAL_PREPS | LOC_PREPS | SOURCE_PREPS | {"->", "down"}
NOUN_LEAD = SKIP | PREPS
STEP_WORDS = frozenset(
    words("first then also before after afterwards please do make don't dont it they them")
)
#: Verbs that send a part to where rejects go: "W6 - scrap", "reject it".
SCRAP = frozenset(words("scrap scrapped reject rejected"))
LIKEWISE = frozenset(words("likewise same ditto too"))
ONTO = frozenset(words("onto on_to into in_to on in to for"))
#: Words after an -ing word that show it is the verb, not a modifier ("polishing it").
NOT_NOUNS = PREPS | frozenset(
    words(
        "and or then it them both all of the a an first only before after please now next "
        "no not today tomorrow time work again too also as"
    )
)
#: A last word that sends a part out of the cell: "..., then out", "ship it".
OUT = frozenset(words("out ship shipped"))
EXIT_WORDS = frozenset(words("out outfeed outbound outgoing exit shipping"))
NEEDS = frozenset(words("need needs want wants require requires"))
AGAIN = frozenset(words("again rework redo re-do"))
PASSIVE = frozenset(words("be been being get gets getting got needs need to_be"))


def is_process_word(word: str) -> bool:
    base = VERB_FORMS.get(word)
    return word in PROCESS_NOUNS or (base is not None and VERBS[base] is not T)
