"""Remarks an instruction makes about its workpieces, and what they may say.

"Casting C3 has already been polished, so send it ...", "K3 is a spare, so put it ...",
"Bracket B1 needs no edge preparation: weld it ...", "throw L3, which is misshapen, into
the bin": the workpieces they name are what the next clause's pronouns refer to; their
other words change nothing. A remark may name a process only to deny it ("needs no
beveling") or to say it is done ("was beveled upstream", "comes pre-chamfered"): one that
asks for a process or names a destination is no remark, and is refused as usual.
"""

from __future__ import annotations

from imr.planners.symbolic.function_words import CLAIMS, GOAL_PREPS, NEEDS, NEGATIONS
from imr.planners.symbolic.lexicon import PROCESS_NOUNS, VERB_FORMS, VERBS, state_word, verb_form
from imr.planners.symbolic.tokens import Token
from imr.scene.vocabulary import OperationType

_PHRASE_STARTS = frozenset(
    ["the", "a", "an", "this", "that", "these", "those", "its", "their", "it", "them"]
)


def harmless(tokens: list[Token]) -> bool:
    """Whether the words of a remark ask for nothing."""
    denied = False
    for i, t in enumerate(tokens):
        w = t.word
        if t.entity is not None:
            continue
        denied = denied or w in NEGATIONS or w in CLAIMS
        after = tokens[i + 1] if i + 1 < len(tokens) else None
        infinitive = (
            w == "to"
            and after is not None
            and after.entity is None
            and (after.word not in _PHRASE_STARTS)
        )  # "wants to check it": no place
        if w in GOAL_PREPS and not infinitive:
            return False  # "... to the belt": a move, not a remark
        if (
            w in NEEDS
            and not denied
            and not (after is not None and after.word in NEGATIONS | {"to"})
        ):
            return False  # "W1 just wants a polish": a request, not a remark
        base = VERB_FORMS.get(w)
        if base is not None and VERBS[base] is OperationType.TRANSPORT:
            if verb_form(w) in ("base", "third", "ing"):
                return False
            before = {x.word for x in tokens[max(0, i - 3) : i]}
            if not denied and "be" in before:
                return False  # "K3 is to be scrapped", "it has to be moved": a request
        elif (base is not None or w in PROCESS_NOUNS or state_word(w)) and not denied:
            return False
    return True
