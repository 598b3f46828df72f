"""Function words: determiners, numbers, prepositions by role, connectives and order
words, and the politeness and manner words an instruction may contain without changing
the plan."""

from __future__ import annotations

import re

from imr.planners.symbolic.lexicon import words
from imr.planners.symbolic.shopfloor_words import FILLER_PHRASES, FILLER_WORDS


def _split(phrase: str) -> tuple[str, ...]:
    """A phrase in the tokenizer's words ("you're" is "you", "'re")."""
    return tuple(re.findall(r"\w+(?:-\w+)*|'\w+", phrase.lower()))


_FILLER_KEYS = tuple(_split(p) for p in FILLER_PHRASES)
#: Politeness and time words that change nothing: "if you can", "pls", "today".
FILLERS = frozenset("_".join(k) for k in _FILLER_KEYS) | FILLER_WORDS

DETERMINERS = frozenset(words("the a an this that these those"))
POSSESSIVES = frozenset(words("its their"))
QUANTIFIERS = frozenset(words("all each every both any either"))
PRONOUNS = frozenset(words("it them they these those this"))
OTHERS = frozenset(words("rest others other remaining"))

NUMBERS: dict[str, int] = {
    w: i + 1
    for i, w in enumerate(
        words(
            "one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
            "fifteen sixteen seventeen eighteen nineteen twenty"
        )
    )
}
ORDINALS: dict[str, int] = {
    **{
        w: i + 1
        for i, w in enumerate(
            words(
                "first second third fourth fifth sixth seventh eighth ninth tenth eleventh twelfth"
            )
        )
    },
    "last": -1,
}

#: Prepositions by role. Multi-word ones are joined with "_" by the tokenizer.
GOAL_PREPS = frozenset(words("to into onto towards toward on_to in_to over_to up_to down_to"))
LOC_PREPS = frozenset(words("on in at inside upon on_top_of"))
SOURCE_PREPS = frozenset(words("from off off_of out_of away_from"))
VIA_PREPS = frozenset(words("via through by_way_of"))
WITH_PREPS = frozenset(words("with using by_means_of"))

#: Joined before anything else, so that they read as one word.
MULTIWORD: tuple[tuple[str, ...], ...] = (
    tuple(
        tuple(p.split())
        for p in (
            "on top of",
            "off of",
            "out of",
            "away from",
            "on to",
            "in to",
            "over to",
            "up to",
            "down to",
            "by way of",
            "by means of",
            "after that",
            "after this",
            "after which",
            "before that",
            "before this",
            "before doing so",
            "after doing so",
            "once done",
            "once finished",
            "when done",
            "when finished",
            "as soon as",
            "followed by",
            "as well as",
            "one by one",
            "one at a time",
            "one after the other",
            "one after another",
            "do the same",
            "repeat this",
            "repeat that",
            "the same",
            "in turn",
            "in parallel",
            "at the same time",
            "as well",
            "in the meantime",
            "in addition",
            "as it is",
            "as they are",
            "as is",
            "as delivered",
            "as supplied",
            "as it comes",
            "as they come",
            "right away",
            "straight away",
            "other than",
            "but not",
            "and not",
            "apart from",
            "except for",
            "each one",
            "each of",
            "all of",
            "both of",
            "every one of",
            "the rest",
            "i want you to",
            "i would like you to",
            "i'd like you to",
            "could you",
            "can you",
            "would you",
            "you should",
            "we need to",
            "you need to",
            "ready to go",
            "by hand",
            "seam weld",
            "seam welds",
            "seam welding",
            "seam welded",
            "spot weld",
            "spot welding",
            "spot welded",
        )
    )
    + _FILLER_KEYS
)

#: Words that join clauses and keep their order.
THEN_WORDS = frozenset(
    words(
        "then afterwards next finally subsequently thereafter later after_that after_this "
        "after_which after_doing_so followed_by once_done once_finished when_done "
        "when_finished meanwhile in_the_meantime in_addition additionally"
    )
)
#: "... then do the same for V2": the clauses before, again, for other workpieces.
REPEATS = frozenset(words("do_the_same repeat_this repeat_that repeat likewise the_same same"))
#: Words that put their clause *before* the clause just read.
BEFORE_THAT = frozenset(words("before_that before_this before_doing_so"))
SUBORDINATORS: dict[str, str] = {
    "before": "before",
    "after": "after",
    "once": "after",
    "when": "after",
    "as_soon_as": "after",
}
EXCEPT_WORDS = frozenset(
    words("except except_for excluding but other_than apart_from but_not and_not")
)
COORDINATORS = frozenset(words("and plus as_well_as"))

#: Politeness and manner: they change nothing in the plan.
ADVERBS = (
    frozenset(
        words(
            "please kindly as_it_is as_they_are as_is as_delivered as_supplied as_it_comes "
            "as_they_come right_away straight_away straight directly one_after_the_other "
            "one_after_another carefully gently thoroughly "
            "properly precisely neatly safely quickly "
            "smoothly immediately now also just simply one_by_one one_at_a_time in_turn "
            "in_parallel "
            "simultaneously at_the_same_time individually separately as_well too completely fully "
            "i_want_you_to i_would_like_you_to i_d_like_you_to could_you can_you would_you "
            "you_should we_need_to you_need_to"
        )
    )
    | FILLERS
)
PARTICLES = frozenset(words("up down out away over back together"))
#: Particles that double as prepositions; a particle only when no noun phrase follows.
PREP_PARTICLES = frozenset(words("on off in"))
#: Words that introduce where a workpiece *is*, not where it goes: "the hub clamped in the
#: fixture", "the plates that are on the pallet".
DESCRIPTIVE = frozenset(
    words(
        "arriving clamped lying sitting waiting located stored held standing resting kept placed "
        "loaded mounted positioned fixed coming delivered supplied provided found present "
        "available queued stacked currently already still now"
    )
)
RELATIVES = frozenset(words("that which"))
COPULAS = frozenset(words("are is sit sits lie lies stand stands rest rests"))

#: Prepositions that only ever carry a part of a workpiece: "along the edges".
FILLER_PREPS = frozenset(words("along around across"))
PREP_ROLES: dict[str, str] = {
    **dict.fromkeys(GOAL_PREPS, "goal"),
    **dict.fromkeys(LOC_PREPS, "loc"),
    **dict.fromkeys(SOURCE_PREPS, "source"),
    **dict.fromkeys(VIA_PREPS, "via"),
    **dict.fromkeys(WITH_PREPS, "with"),
    **dict.fromkeys(FILLER_PREPS, "loc"),
    "by": "by",
    "for": "for",
}
PRONOUN_WORDS = frozenset(
    words("it them they these those this that each_one everything anything whatever")
)
QUANTIFIER_OF = {"each_of": "each", "all_of": "all", "both_of": "both", "every_one_of": "every"}
#: Words of modal and passive phrasing: "W1 must be polished", "the plates are to be welded".
MODALS = frozenset(
    words("must should shall will need needs has have is are to be get gets been being")
)

#: Remarks: "K3 is a spare, so ...", "Bracket B1 needs no edge preparation: ...". A
#: process named in a remark must be denied or claimed done, else it is no remark.
NEGATIONS = frozenset(words("no not n't 't without never none nothing neither nor"))
CLAIMS = frozenset(
    words("already was were been came come comes arrived arrives pre upstream got by_hand")
)
NEEDS = frozenset(words("need needs require requires want wants"))
