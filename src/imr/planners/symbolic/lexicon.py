"""The symbolic planner's closed vocabulary: verbs and their forms, function words, order
words, and the few open classes (filler nouns, harmless adverbs) it may skip.

Everything else an instruction contains must be a name or a description from the scene
(`imr.planners.symbolic.scenewords`); a word found in neither is reported, never guessed.
"""

from __future__ import annotations

from imr.scene.vocabulary import MachineKind, OperationType


def words(text: str) -> list[str]:
    """The words of a space-separated list (how the tables below are written)."""
    return text.split()


T, P, W, B, A = (
    OperationType.TRANSPORT,
    OperationType.POLISH,
    OperationType.WELD,
    OperationType.BEVEL,
    OperationType.ASSEMBLE,
)

#: Base forms of the verbs, by the operation they ask for. Spellings are normalised first
#: (`VARIANTS`), so British forms need no entry.
VERBS: dict[str, OperationType] = {
    **dict.fromkeys(
        words("polish grind sand buff smooth smoothen deburr burnish hone lap abrade refinish"),
        P,
    ),
    **dict.fromkeys(words("weld tack braze tack-weld spot-weld seam-weld seam_weld spot_weld"), W),
    **dict.fromkeys(words("bevel chamfer"), B),
    **dict.fromkeys(
        words(
            "assemble mount fit attach screw fasten install insert press press-fit bolt rivet "
            "join connect affix snap clip plug couple"
        ),
        A,
    ),
    **dict.fromkeys(
        words(
            "move place put transport carry bring deliver take transfer load unload offload stack "
            "drop lay send set position convey shift relocate return remove fetch lift store "
            "deposit dump feed pick hand pass leave ship dispatch collect grab stow throw toss "
            "clear stage route forward go scrap discard reject park stick chuck quarantine "
            "empty pull pack bin"
        ),
        T,
    ),
}

#: Verbs whose process depends on the cell: "deburr" is a bevel on a beveling station and a
#: polish on a polishing table; where the scene has both (and names neither for it), asked.
AMBIGUOUS_PROCESSES: dict[str, tuple[OperationType, ...]] = {"deburr": (B, P)}

#: Forms that the regular rules below get wrong.
_IRREGULAR: dict[str, tuple[str, ...]] = {
    "put": ("put", "puts", "putting"),
    "set": ("set", "sets", "setting"),
    "take": ("took", "taken", "takes", "taking"),
    "bring": ("brought", "brings", "bringing"),
    "lay": ("laid", "lays", "laying"),
    "send": ("sent", "sends", "sending"),
    "grind": ("ground", "grinds", "grinding"),
    "leave": ("left", "leaves", "leaving"),
    "feed": ("fed", "feeds", "feeding"),
    "drop": ("dropped", "drops", "dropping"),
    "fit": ("fit", "fitted", "fits", "fitting"),
    "transfer": ("transferred", "transfers", "transferring"),
    "bevel": ("beveled", "bevels", "beveling"),
    "rivet": ("riveted", "rivets", "riveting"),
    "ship": ("shipped", "ships", "shipping"),
    "snap": ("snapped", "snaps", "snapping"),
    "clip": ("clipped", "clips", "clipping"),
    "plug": ("plugged", "plugs", "plugging"),
    "lap": ("lapped", "laps", "lapping"),
    "grab": ("grabbed", "grabs", "grabbing"),
    "throw": ("threw", "thrown", "throws", "throwing"),
    "go": ("goes", "went", "gone", "going"),
    "scrap": ("scrapped", "scraps", "scrapping"),
    "stick": ("stuck", "sticks", "sticking"),
    "bin": ("binned", "bins", "binning"),
}

#: Words with another spelling, mapped to the one the lexicon uses.
VARIANTS: dict[str, str] = {
    "bevelled": "beveled",
    "bevelling": "beveling",
    "aluminum": "aluminium",
    "gray": "grey",
    "center": "centre",
    "tackweld": "tack-weld",
    "spotweld": "spot-weld",
    "pressfit": "press-fit",
    "workpiece's": "workpiece",
    "work-piece": "workpiece",
    "work-pieces": "workpieces",
    "conveyer": "conveyor",
    "conv": "conveyor",
    "'em": "them",
    "em": "them",
    "evry": "every",
    "whatevers": "whatever",
    "afterward": "afterwards",
    "onto": "onto",
    "firstly": "first",
    "lastly": "finally",
}


def _regular(base: str) -> tuple[str, ...]:
    if base.endswith(("s", "sh", "ch", "x", "z", "o")):
        third = base + "es"
    elif base.endswith("y") and base[-2:-1] not in "aeiou":
        third = base[:-1] + "ies"
    else:
        third = base + "s"
    if base.endswith("e") and not base.endswith("ee"):
        ing, past = base[:-1] + "ing", base + "d"
    elif base.endswith("y") and base[-2:-1] not in "aeiou":
        ing, past = base + "ing", base[:-1] + "ied"
    else:
        ing, past = base + "ing", base + "ed"
    return third, ing, past


def _forms() -> dict[str, str]:
    out: dict[str, str] = {}
    for base in VERBS:
        out[base] = base
        for form in _IRREGULAR.get(base, _regular(base)):
            out.setdefault(form, base)
    return out


#: Every form of every verb -> its base form.
VERB_FORMS: dict[str, str] = _forms()

#: The state a finished process leaves, by adjective (past participles of the verbs).
STATE_ADJECTIVES: dict[str, OperationType] = {
    form: VERBS[base]
    for form, base in VERB_FORMS.items()
    if form.endswith(("ed", "ground", "fit")) and VERBS[base] is not T
}

#: Adjectives that describe a workpiece without narrowing which one it is.
NEUTRAL_ADJECTIVES = frozenset(
    words("finished processed completed done treated machined ready worked new incoming single own")
)

#: Nouns naming the process itself: "for polishing", "by welding", "the polishing".
PROCESS_NOUNS: dict[str, OperationType] = {
    **{f: VERBS[b] for f, b in VERB_FORMS.items() if f.endswith("ing") and VERBS[b] is not T},
    "assembly": A,
    "polish": P,
    "weld": W,
    "bevel": B,
    "chamfer": B,
}

#: Words every scene may use for a workpiece, whatever its type.
GENERIC_WORKPIECE_NOUNS = frozenset(
    words("workpiece part piece item component product object unit blank")
)

#: Nouns for a part *of* a workpiece: "the edges of the brackets", "the longitudinal seam".
#: A phrase headed by one of them names no workpiece, so its modifiers may be anything.
PART_NOUNS = frozenset(
    words(
        "edge seam surface face side contour outline joint corner burr top bottom rim border "
        "perimeter end groove profile area flank line weld bevel chamfer"
    )
)

#: How people call each machine kind (besides the words of the machines' ids).
KIND_NAMES: dict[MachineKind, tuple[str, ...]] = {
    MachineKind.PALLET: ("pallet", "tray", "rack", "skid"),
    MachineKind.CONVEYOR_BELT: ("conveyor belt", "conveyor", "belt", "conveyor line", "line"),
    MachineKind.POLISHING_TABLE: ("polishing table", "polishing station", "polishing cell"),
    MachineKind.WELDING_TABLE: ("welding table", "welding station", "welding cell"),
    MachineKind.BEVELING_STATION: ("beveling station", "beveling table", "beveling cell"),
    MachineKind.ASSEMBLY_FIXTURE: ("assembly fixture", "fixture", "assembly station", "jig"),
    MachineKind.BIN: ("bin", "box", "container", "crate"),
    MachineKind.OTHER: (),
}
GENERIC_MACHINE_NOUNS = frozenset(words("machine station table cell"))

#: Words for the devices a robot carries: "with the polishing tool" changes nothing.
DEVICE_WORDS = frozenset(
    words(
        "tool gripper gun screwdriver camera torch magnetic vacuum welding polishing beveling "
        "assembly handheld suction magnet"
    )
)
ROBOT_NOUNS = frozenset(words("robot arm manipulator"))

#: The operations named in messages.
KNOWN_ACTIONS = "polish, weld, bevel, assemble and moving"
LLM_HINT = "for free-form instructions configure an LLM (--model or IMR_LLM_MODEL)"


#: "rough-polish", "fine-grind", "pre-chamfered": the verb without its manner.
VERB_PREFIXES = frozenset(words("rough fine finish pre re hand machine precision"))
#: Verbs that say where the workpiece goes: "scrap it" -> the scene's scrap bin.
TO_BIN = frozenset(words("scrap discard reject"))
#: Verbs that name their destination by a machine of the scene: "pack it" -> the one
#: machine whose name says packing, "bin it" and "quarantine them" -> the one bin so named.
NAMED_DESTINATION = frozenset(words("pack bin quarantine"))
#: Canonical verbs: their operation never depends on the scene.
CANONICAL = frozenset(words("polish weld bevel assemble"))


def normalise(word: str) -> str:
    """Lower case, one spelling, no manner prefix on a verb."""
    word = word.lower().replace("\u2019", "'")
    word = VARIANTS.get(word, word)
    prefix, dash, rest = word.partition("-")
    if dash and prefix in VERB_PREFIXES and rest in VERB_FORMS:
        return rest
    return word


def forms_of(base: str) -> frozenset[str]:
    """Every form of the verb `base` ('deburr' -> deburr, deburrs, deburring, deburred)."""
    return frozenset(f for f, b in VERB_FORMS.items() if b == base)


def singular(word: str) -> str:
    """A crude singular, applied alike to the instruction's words and the scene's."""
    if len(word) <= 3 or word.endswith(("ss", "us", "is")) or not word.endswith("s"):
        return word
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "xes", "sses", "zes")):
        return word[:-2]
    return word[:-1]


def is_plural(word: str) -> bool:
    return singular(word) != word


def state_word(word: str) -> tuple[OperationType, bool] | None:
    """(process, negated) for 'polished' or 'unpolished' / 'non-polished', else None."""
    if word in STATE_ADJECTIVES:
        return STATE_ADJECTIVES[word], False
    for prefix in ("un", "non-", "not-"):
        if word.startswith(prefix) and word[len(prefix) :] in STATE_ADJECTIVES:
            return STATE_ADJECTIVES[word[len(prefix) :]], True
    return None


def verb_form(word: str) -> str | None:
    """'base', 'ing', 'third' or 'past' for a form of a lexicon verb, else None."""
    base = VERB_FORMS.get(word)
    if base is None:
        return None
    if word == base:
        return "base"
    if word.endswith("ing"):
        return "ing"
    if word.endswith("s") and not word.endswith("ed"):
        return "third"
    return "past"


def process_word(word: str) -> OperationType | None:
    """The process a form of a process verb or a process noun names ('polished',
    'polishing', 'chamfer'), else None."""
    base = VERB_FORMS.get(word)
    if base is not None and VERBS[base] is not T:
        return VERBS[base]
    return PROCESS_NOUNS.get(word)


def is_base_process(word: str) -> bool:
    """'chamfer', 'buff': the base form of a process verb, as a noun in "a buff"."""
    return VERB_FORMS.get(word) == word and VERBS[word] is not T


def is_past_participle(word: str) -> bool:
    base = VERB_FORMS.get(word)
    return base is not None and (verb_form(word) == "past" or base in ("put", "set", "fit"))
