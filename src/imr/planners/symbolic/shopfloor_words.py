"""Words of shop-floor writing: politeness and time fillers, the words that keep a part
out of the job ("leave", "hold", "not today"), the words of declarative remarks, and
headings ("Late shift:", "WO 1234"). The constructions that use them are in
`imr.planners.symbolic.shopfloor`."""

from __future__ import annotations

from imr.planners.symbolic.lexicon import words

#: Multi-word fillers, joined by the tokenizer into one word each.
FILLER_PHRASES: tuple[str, ...] = (
    "when you get a chance",
    "when you get a sec",
    "when you get a second",
    "when you get a minute",
    "when you get a moment",
    "when you have a minute",
    "when you have a moment",
    "when you have time",
    "if you can",
    "if possible",
    "for me",
    "as normal",
    "as usual",
    "for now",
    "for today",
    "this shift",
    "this morning",
    "this afternoon",
    "while you're at it",
    "while you are at it",
    "could someone",
    "could somebody",
    "can someone",
    "can somebody",
    "would someone",
    "would you mind",
    "would you please",
    "thank you",
    "until further notice",
    "till further notice",
    "as soon as possible",
    "when done",
    "when it's done",
    "when they're done",
    "once they're done",
    "once it's done",
    "when you're done",
    "the normal route",
    "as is",
    "ready to go",
    "i.e.",
    "thanks a lot",
    "thank you very much",
    "many thanks",
    "hi all",
    "hi team",
    "hello all",
    "when you've got a minute",
    "when you have a sec",
    "as-is",
)
#: One-word fillers.
FILLER_WORDS = frozenset(words("pls plz thanks thx cheers today asap ok okay"))

#: "Don't touch W3", "leave the others alone", "hold W2 back": verbs that keep a part out.
KEEP_VERBS = frozenset(words("touch move process run use bother disturb start handle"))
#: "W2 stays", "the base's parts stay on the rack", "W4 can wait": a subject kept out.
STAY_VERBS = frozenset(
    words("stay stays remain remains wait waits sit sits hold holds keep keeps rest rests")
)
#: "... come later", "... not today", "... for Monday": not part of this job.
LATER_WORDS = frozenset(words("later tomorrow tomorrows tomorrow's afterwards_later next_shift"))
#: "leave W1 alone", "leave them where they are", "as it is".
LEAVE_ENDINGS = frozenset(words("alone untouched be put"))
#: Words that name the job itself: "not for this batch", "not this job", "not in the run".
JOB_WORDS = frozenset(words("wo job order run batch list lot ticket"))

#: Words a declarative remark is recognised by: it states, it does not ask.
STATE_VERBS = frozenset(
    words(
        "is are was were 's 're has have had got gets came come comes ran went ended arrived "
        "failed measured isn aren wasn weren hasn haven hadn didn doesn don been belongs belong "
        "looks look seems seem wants want"
    )
)
#: Words that begin a heading: "Late shift:", "Heads up:", "WO 1234 -", "For the day crew:".
HEADING_WORDS = frozenset(
    words(
        "shift night late lates early earlies day days morning afternoon evening crew handover "
        "hand-over handing heads up note notes nb fyi wo priority priorities from for the to "
        "over sort list order cell line station bay plan today tonight week changeover team "
        "a an of and with on rev revision job handover hi hello all note nights lates here "
        "kit only sorting evening earlies"
    )
)
