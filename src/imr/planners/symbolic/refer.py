"""What a noun phrase refers to in the scene: workpieces, machines, a part of a workpiece
(which names nothing), a device or a robot.

Pronouns and definite descriptions look back: "them" is the last group of workpieces,
"the plates" the plates already mentioned (all plates when none was). Counts, "both",
ordinals and singular nouns are checked, so that "the plate" among three plates is
refused rather than guessed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from imr.errors import InstructionError
from imr.goals.joins import assemblies, base_and_parts
from imr.goals.text import listing
from imr.planners.symbolic.context import Context
from imr.planners.symbolic.lexicon import (
    GENERIC_WORKPIECE_NOUNS,
    PART_NOUNS,
    is_plural,
    singular,
    state_word,
)
from imr.planners.symbolic.scenewords import SceneWords
from imr.planners.symbolic.syntax import Phrase, Prep, not_understood
from imr.scene.models import Scene
from imr.scene.vocabulary import RESULT_STATE

RefKind = Literal["workpieces", "machines", "part", "device", "robot"]
_ID_LIKE = frozenset("0123456789")


@dataclass
class Ref:
    kind: RefKind
    ids: list[str] = field(default_factory=list)
    one: bool = False  # machines: one meant ("the bin"), not any of them ("a bin")
    tier: int = 2  # how well the words fit (2: by the head noun)


class Referrer:
    def __init__(self, scene: Scene, vocab: SceneWords, where: str) -> None:
        self.scene, self.vocab, self.where = scene, vocab, where
        self.order = {w.id: i for i, w in enumerate(scene.workpieces)}

    def _no_workpiece(self, text: str) -> InstructionError:
        ids = [w.id for w in self.scene.workpieces]
        return InstructionError(
            f"the scene has no workpiece '{text}' (it has {listing(ids)})", [text]
        )

    def _no_machine(self, text: str) -> InstructionError:
        ids = [m.id for m in self.scene.machines]
        return InstructionError(
            f"the scene has no machine '{text}' (it has {listing(ids)})", [text]
        )

    def refer(
        self, ph: Phrase, ctx: Context, machines_first: bool = False, at: list[Prep] | None = None
    ) -> Ref:
        """What `ph` names; `at` are places that narrow a description ("from pallet 2")."""
        if ph.entity is not None and ph.until is not None:
            ids = [w.id for w in self.scene.workpieces]
            a, b = sorted((ids.index(ph.entity.id), ids.index(ph.until.id)))
            return Ref("workpieces", ids[a : b + 1])
        if ph.entity is not None and ph.numbers:
            if ph.entity.kind == "workpiece":
                raise self._no_workpiece(ph.name)
            raise self._no_machine(ph.name)
        if ph.entity is not None and ph.siblings:
            return Ref("machines", [ph.entity.id, *self._siblings(ph)])
        if ph.entity is not None:
            kind = {"workpiece": "workpieces", "machine": "machines", "robot": "robot"}
            return Ref(kind[ph.entity.kind], [ph.entity.id], one=True)  # type: ignore[arg-type]
        if ph.pronoun is not None and ph.pronoun != "others":
            ids = self._pronoun(ph, ctx)
            for mod in [*ph.modifiers, *(at or [])]:  # "everything on pallet B"
                ids = self.restrict(ids, mod.targets, ctx, ph.text)
            for ex in ph.excluded:  # "everything except the angle bar"
                gone = set(self.refer(ex, ctx).ids)
                ids = [w for w in ids if w not in gone]
            return Ref("workpieces", self._belonging(ph, ids, ctx))
        if (
            ph.of is not None
            and ph.words
            and (
                singular(ph.words[-1]) in GENERIC_WORKPIECE_NOUNS or self._names_workpiece(ph.words)
            )
        ):
            owners = self.refer(ph.of, ctx)  # "B1's parts": those that go onto B1
            if owners.kind == "workpieces":
                base = self.vocab.workpieces_matching(ph.words) or []
                ids = [
                    w for w in base if self.scene.workpieces_by_id[w].assemble_onto in owners.ids
                ]
                if not ids:
                    raise self._no_workpiece(ph.text)
                return Ref("workpieces", ids)
        if ph.of is not None and (not ph.words or singular(ph.words[-1]) in PART_NOUNS):
            inner = self.refer(ph.of, ctx)
            if inner.kind == "workpieces" and (ph.count or ph.ordinals):
                inner.ids = self._pick(ph, inner.ids, anaphoric=True)
            return inner
        words = ph.words
        if words and singular(words[-1]) in PART_NOUNS and not self._names_workpiece(words):
            return Ref("part")  # "the longitudinal seam": its modifiers may be anything
        unknown = self.vocab.unknown(words)
        id_like = bool(words) and len(words) == 1 and bool(set(words[0]) & _ID_LIKE)
        designators = all(len(w) == 1 or w.isdigit() for w in unknown)
        if unknown and (len(unknown) == len(words) or designators):
            raise (
                self._no_machine(ph.name or ph.text)
                if machines_first
                else self._no_workpiece(ph.name or ph.text)
            )
        if unknown and not id_like:
            raise not_understood(unknown, self.where)
        w_tier, w_ids = self.vocab.workpieces_tiered(words) if words else (2, [])
        m = self._machines(ph) if words else None
        if m is not None and (w_ids is None or (machines_first and m.tier >= w_tier)):
            return m
        if w_ids is not None:
            return Ref("workpieces", self._workpieces(ph, ctx, at or []))
        if self.vocab.is_device(words):
            return Ref("device")
        if self.vocab.is_robot(words):
            return Ref("robot")  # "the robot": any of them
        if ph.numbers and self.vocab.machines_matching(words) is not None:
            raise self._no_machine(ph.name or ph.text)
        raise (
            self._no_machine(ph.name or ph.text)
            if machines_first
            else self._no_workpiece(ph.name or ph.text)
        )

    def _siblings(self, ph: Phrase) -> list[str]:
        assert ph.entity is not None
        stem = ph.entity.id.rsplit(" ", 1)[0].lower()
        out: list[str] = []
        for designator in ph.siblings:
            hits = [m.id for m in self.scene.machines if m.id.lower() == f"{stem} {designator}"]
            if not hits:
                raise self._no_machine(f"{ph.entity.id.rsplit(' ', 1)[0]} {designator.upper()}")
            out += hits
        return out

    def _names_workpiece(self, words: list[str]) -> bool:
        return singular(words[-1]) in {n for w in self.vocab.workpieces for n in w.heads}

    def _machines(self, ph: Phrase) -> Ref | None:
        numbers = ph.numbers or [None]  # type: ignore[list-item]
        found: list[str] = []
        for number in numbers:
            tier, hits = self.vocab.machines_tiered(ph.words, number)
            if hits is None and number is not None:
                return None
            found += [h for h in hits or [] if h not in found]
        if not found:
            return None
        if ph.ordinals:  # "the second pallet"
            n = ph.count or 1
            picked = [
                m for o in ph.ordinals for m in (found[o - 1 : o - 1 + n] if o > 0 else found[-n:])
            ]
            if len(picked) != n * len(ph.ordinals):
                raise self._no_machine(ph.name or ph.text)
            found = picked
        plural = bool(ph.words) and is_plural(ph.words[-1])
        one = ph.determiner in ("the", "this", "that") and not plural and ph.quantifier is None
        return Ref("machines", found, one=one and len(ph.numbers) <= 1, tier=tier)

    # -- workpieces ----------------------------------------------------------------------

    def _pronoun(self, ph: Phrase, ctx: Context) -> list[str]:
        if ph.pronoun in ("all", "every"):
            return list(ctx.topic or [w.id for w in self.scene.workpieces])
        ids = ctx.last or ctx.later()
        if (ph.pronoun == "both" or ph.quantifier == "both") and len(ids) != 2:
            ids = sorted(ctx.recent[:2], key=self.order.__getitem__)  # the last two named
        if not ids:
            raise InstructionError(
                f"'{ph.text}' in {self.where} refers to no workpiece named before it"
            )
        if (ph.pronoun == "both" or ph.quantifier == "both") and len(ids) != 2:
            raise InstructionError(
                f"'{ph.text}' in {self.where} means two workpieces, but it refers to "
                f"{len(ids)} ({listing(ids)})"
            )
        return list(ids)

    def _workpieces(self, ph: Phrase, ctx: Context, at: list[Prep]) -> list[str]:
        words = ph.words
        base = self.vocab.workpieces_matching(words) or []
        if ph.numbers:
            found: list[str] = []
            for number in ph.numbers:
                hits = self.vocab.by_number(base, number)
                if len(hits) != 1:
                    raise (
                        self._no_workpiece(ph.name or ph.text)
                        if not hits
                        else InstructionError(
                            f"'{ph.text}' in {self.where} could be {listing(hits)}; name one"
                        )
                    )
                found += hits
            return found
        base = self._by_state(words, base, ctx, ph)
        if ph.others:
            base = [w for w in base if w not in ctx.mentioned]
        elif ctx.topic is not None and ph.quantifier not in ("all", "every"):
            base = [w for w in base if w in ctx.topic] or base
        for mod in [*ph.modifiers, *at]:
            base = self.restrict(base, mod.targets, ctx, ph.text)
        for ex in ph.excluded:
            gone = set(self.refer(ex, ctx).ids)
            base = [w for w in base if w not in gone]
        base = self._belonging(ph, base, ctx)
        if ph.possessive:
            owners = set(ctx.last if ctx.owners is None else ctx.owners)
            base = [w for w in base if base_and_parts(self.scene, w) & owners]
        elif (
            ctx.owners
            and len(base) > 1
            and (onto := [w for w in base if base_and_parts(self.scene, w) & set(ctx.owners)])
        ):
            base = onto  # "press B1 into the motor housing": the housing B1 goes onto
        elif ctx.partners and ph.determiner in ("a", "an", "the", None) and len(base) > 1:
            mates = set(ctx.partners)
            fit = [w for w in base if base_and_parts(self.scene, w) & mates]
            if fit and len(fit) == len(
                mates & {m for w in fit for m in base_and_parts(self.scene, w)}
            ):
                return fit  # one part for each base named
        anaphoric = ph.quantifier not in ("all", "every") and (
            ph.determiner not in ("a", "an") or ctx.generic  # "when a flange is done"
        )
        return self._pick(ph, base, anaphoric, ctx)

    def _belonging(self, ph: Phrase, ids: list[str], ctx: Context) -> list[str]:
        """Those of `ids` that go onto the base that `ph.belongs` names."""
        if ph.belongs is None:
            return ids
        owners = self.refer(ph.belongs, ctx)
        kept = [w for w in ids if self.scene.workpieces_by_id[w].assemble_onto in owners.ids]
        if owners.kind != "workpieces" or not kept:
            raise InstructionError(
                f"'{ph.text}' in {self.where}: none of {listing(ids)} goes onto "
                f"{listing(owners.ids) or repr(ph.belongs.text)}"
            )
        return kept

    def _by_state(self, words: list[str], base: list[str], ctx: Context, ph: Phrase) -> list[str]:
        """'the polished plates': those polished in the scene or by an earlier clause;
        'the unpolished plates': the others."""
        for w in words:
            found = state_word(w)
            if found is None:
                continue
            op, negated = found
            state = RESULT_STATE[op]
            kept = [
                i
                for i in base
                if negated
                != (state in self.scene.workpieces_by_id[i].states or op in ctx.gained.get(i, ()))
            ]
            if not kept:
                raise InstructionError(
                    f"'{ph.text}' in {self.where}: none of {listing(base)} is {w} at that point"
                )
            base = kept
        return base

    def _pick(
        self, ph: Phrase, base: list[str], anaphoric: bool, ctx: Context | None = None
    ) -> list[str]:
        if ctx is not None and anaphoric and not ph.others:
            seen = [w for w in ctx.mentioned if w in base]
            bare_one = ph.determiner is None and len(seen) == 1 and bool(ph.words)
            bare_one = bare_one and not is_plural(ph.words[-1]) and ph.quantifier is None
            if seen and (ph.determiner or ph.quantifier in ("each", "both") or bare_one):
                base = sorted(seen, key=self.order.__getitem__)  # "impeller" after IMP-11
        if not base:
            raise self._no_workpiece(ph.name or ph.text)
        if ph.ordinals:
            n = ph.count or 1
            picked: list[str] = []
            for o in ph.ordinals:
                chunk = base[o - 1 : o - 1 + n] if o > 0 else base[-n:]
                if len(chunk) != n:
                    raise InstructionError(
                        f"'{ph.text}' in {self.where}: there are only {len(base)} ({listing(base)})"
                    )
                picked += [w for w in chunk if w not in picked]
            return picked
        wanted = 2 if ph.quantifier == "both" else ph.count
        if (
            wanted is not None
            and len(base) != wanted
            and len(assemblies(self.scene, base)) == wanted
        ):
            return base  # "both gearboxes": two housings with their covers
        if wanted is not None and len(base) != wanted:
            raise InstructionError(
                f"'{ph.text}' in {self.where} means {wanted} workpieces, but {len(base)} "
                f"fit: {listing(base)}"
            )
        singular_noun = bool(ph.words) and not is_plural(ph.words[-1]) and wanted is None
        distributive = ph.quantifier in ("each", "every", "all") or ph.possessive
        distributive = distributive or (ctx is not None and ctx.generic)
        seen_before = ctx is not None and all(w in ctx.mentioned for w in base)
        if singular_noun and len(base) > 1 and not distributive and not seen_before:
            raise InstructionError(
                f"'{ph.text}' in {self.where} could be any of {listing(base)}; name the "
                "workpieces (for example 'all ...' or their ids)"
            )
        return base

    def restrict(
        self, base: list[str], targets: list[Phrase], ctx: Context, text: str
    ) -> list[str]:
        """The workpieces of `base` that start on the machines `targets` name."""
        places: set[str] = set()
        for t in targets:
            ref = self.refer(t, ctx, machines_first=True)
            if ref.kind != "machines":
                raise InstructionError(f"'{t.text}' in {self.where} is not a machine")
            places |= set(ref.ids)
        where = self.scene.initial_location
        kept = [w for w in base if where.get(w) in places]
        if not kept:
            names = " or ".join(f"'{p}'" for p in sorted(places))
            raise InstructionError(
                f"'{text}' in {self.where}: none of {listing(base)} is on {names}"
            )
        return kept
