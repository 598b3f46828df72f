"""Which workpieces a weld or an assembly acts on, how workpieces are related by
`assemble_onto`, and whether the machines can hold what the plan leaves on them."""

from __future__ import annotations

from imr.errors import InstructionError
from imr.goals.intents import Intent
from imr.goals.text import listing, names
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType


def related(scene: Scene, wp: str) -> set[str]:
    """Its base, its parts, and the other parts of its base."""
    base = scene.workpieces_by_id[wp].assemble_onto
    family = {wp} if base is None else {wp, base}
    out = {p for f in family for p in scene.parts_onto.get(f, ())}
    return (out | family) - {wp}


def base_and_parts(scene: Scene, wp: str) -> set[str]:
    """What `wp` is joined with: its base and its parts."""
    out = set(scene.parts_onto.get(wp, ()))
    base = scene.workpieces_by_id[wp].assemble_onto
    return out | ({base} if base else set())


def assemblies(scene: Scene, ids: list[str]) -> set[str]:
    """The assemblies `ids` form, each named by its bottom base ("both gearboxes")."""
    wps = scene.workpieces_by_id
    roots: set[str] = set()
    for wid in ids:
        seen = {wid}
        while (up := wps[wid].assemble_onto) is not None and up not in seen:
            wid = up
            seen.add(up)
        roots.add(wid)
    return roots


def joined(scene: Scene, intent: Intent, notes: list[str]) -> list[str]:
    """The parts to weld or assemble: a base named with its parts is their mate, a base
    named alone stands for its parts (assembly), a reversed pair is turned."""
    wps = scene.workpieces_by_id
    chosen = intent.workpieces
    out: list[str] = []
    for wp in chosen:
        base = wps[wp].assemble_onto
        parts = list(scene.parts_onto.get(wp, ()))
        named = [p for p in parts if p in chosen or p in intent.partners]
        if base is not None:
            if intent.partners and base not in intent.partners:
                raise InstructionError(
                    f"the scene puts '{wp}' onto '{base}', not onto "
                    f"{names(intent.partners)} ({intent.where})"
                )
            out.append(wp)
        elif named:
            notes.append(f"{wp} is the base of {', '.join(named)}; no {intent.op.value} of its own")
            out += [p for p in named if p not in chosen]
        elif intent.partners:
            raise InstructionError(
                f"the scene does not say that '{wp}' goes onto {names(intent.partners)} "
                f"(it has no assemble_onto) ({intent.where})"
            )
        elif intent.op is OperationType.ASSEMBLE and parts:
            notes.append(f"assembling {wp} means mounting {', '.join(parts)} onto it")
            out += parts
        elif intent.op is OperationType.ASSEMBLE:
            raise InstructionError(
                f"'{wp}' has no base to be assembled onto (no assemble_onto in the scene) "
                f"({intent.where})"
            )
        else:
            out.append(wp)
    return list(dict.fromkeys(out))


def check_capacity(scene: Scene, where: dict[str, str]) -> None:
    """Refuse a plan that leaves more workpieces on a machine than it holds."""
    here: dict[str, list[str]] = {}
    for wp in (w.id for w in scene.workpieces):
        if wp in where:
            here.setdefault(where[wp], []).append(wp)
    for m in scene.machines:
        left = here.get(m.id, [])
        if m.capacity is not None and len(left) > m.capacity:
            raise InstructionError(
                f"'{m.id}' holds {m.capacity} workpiece{'s' if m.capacity > 1 else ''}, but the "
                f"plan would leave {len(left)} there ({listing(left)}); say where they go "
                "afterwards"
            )
