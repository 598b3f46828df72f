"""What a refusal adds so that the user can reword: the nearest known words for those not
understood (a suggestion, never a silent correction), what the planner did understand of
the other sentences, and a wording that it reads.

    hint: 'plish' is not a word I know; did you mean 'polish'?
    hint: understood of the rest: W2: polish, then Conveyor belt
    hint: this wording works: "Polish W1, then move it to Conveyor belt."
"""

from __future__ import annotations

import difflib
from collections.abc import Callable

from imr.errors import ImrError, InstructionError
from imr.goals.models import GoalSpec
from imr.goals.understood import one_line
from imr.goals.wording import wording
from imr.planners.base import PlanResult
from imr.planners.symbolic.lexicon import VERB_FORMS, VERBS, singular
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.tokens import sentences, tokenize
from imr.scene.models import Scene

Plan = Callable[[Scene, str], PlanResult]


def _candidates(scene: Scene) -> dict[str, str]:
    """Known spellings (lower case) -> how to show them."""
    known = {v: v for v in VERBS if "_" not in v}
    known |= {w: w for w in SceneWords(scene).vocabulary if len(w) > 2}
    ids = [*scene.workpieces_by_id, *scene.machines_by_id]
    known |= {i.lower(): i for i in ids}
    return known


def _fold(word: str) -> str:
    """A word with case and inflection folded: 'Beveling', 'bevels' and 'bevel' are one."""
    w = word.lower()
    return VERB_FORMS.get(w, singular(w))


def suggestions(scene: Scene, words: tuple[str, ...]) -> list[str]:
    """Known words near each one not understood; never the word itself in another case
    or form (it was not understood as that, so suggesting it tells nothing)."""
    known = _candidates(scene)
    out = []
    for word in words:
        near = difflib.get_close_matches(word.lower(), list(known), n=6, cutoff=0.75)
        near = list(dict.fromkeys(n for n in near if _fold(n) != _fold(word)))
        near = [n for i, n in enumerate(near) if _fold(n) not in map(_fold, near[:i])][:3]
        if near:
            shown = " or ".join(f"'{known[n]}'" for n in near)
            out.append(f"'{word}' is not a word I know; did you mean {shown}?")
    return out


def understood(scene: Scene, text: str, plan: Plan) -> list[GoalSpec]:
    """The goals of each sentence that plans on its own (none for a single sentence)."""
    parts = sentences(tokenize(text, scene))
    if len(parts) < 2:
        return []
    out = []
    for sentence in parts:
        part = text[sentence[0].start : sentence[-1].end]
        try:
            result = plan(scene, part)
        except ImrError:
            continue
        if result.goals is not None:
            out.append(result.goals)
    return out


def advise(scene: Scene, text: str, error: InstructionError, plan: Plan) -> tuple[str, ...]:
    hints = suggestions(scene, error.words)
    for word in error.words:  # a suggested spelling that makes it all plan: say so
        for near in difflib.get_close_matches(word.lower(), list(VERBS), n=1, cutoff=0.75):
            fixed = text.replace(word, near)
            try:
                result = plan(scene, fixed)
            except ImrError:
                continue
            if result.goals is not None:
                hints.append(f'this wording works: "{wording(scene, result.goals.changed())}"')
    parts = understood(scene, text, plan)
    if parts:
        hints.append(
            "understood of the rest: " + "; ".join(one_line(scene, g.changed()) for g in parts)
        )
        merged = GoalSpec(goals=[g for spec in parts for g in spec.changed().goals])
        hints.append(f'this wording works for that part: "{wording(scene, merged)}"')
    elif not any(h.startswith("this wording") for h in hints) and error.words:
        example = _example(scene, text)
        if example:
            hints.append(f'a wording I read, for example: "{example}"')
    return tuple(dict.fromkeys(hints))


def _example(scene: Scene, text: str) -> str:
    """A short instruction built from what this one names: its parts, its actions and
    its machines, in the words the reader knows (the cell's first of each otherwise)."""
    tokens = tokenize(text, scene)
    named = [t.entity for t in tokens if t.entity is not None]
    wps = [e.id for e in named if e.kind == "workpiece"] or [w.id for w in scene.workpieces[:1]]
    if not wps:
        return ""
    wp = wps[0]
    asked = [VERBS[b] for t in tokens if (b := VERB_FORMS.get(t.word)) and b in VERBS]
    hosted = [o for m in scene.machines for o in m.operations if o.value != "transport"]
    op = next((o for o in asked if o in hosted), None) or (hosted[0] if hosted else None)
    start = scene.initial_location.get(wp)
    dests = [e.id for e in named if e.kind == "machine" and e.id != start]
    dest = dests[-1] if dests else next((m.id for m in scene.machines if m.id != start), None)
    first = f"{op.value.capitalize()} {wp}" if op else f"Move {wp} to {dest}"
    return f"{first}, then move it to {dest}." if op and dest else first + "."
