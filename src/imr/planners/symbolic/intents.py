"""An intent: one operation the instruction asks for, on some workpieces, with what it
says about machines. The resolver makes them; the router turns them into operations."""

from __future__ import annotations

from dataclasses import dataclass, field

from imr.errors import InstructionError
from imr.vocabulary import OperationType


@dataclass
class Intent:
    op: OperationType
    workpieces: list[str]
    where: str  # the sentence, quoted, for messages
    verb: str
    machines: list[str] = field(default_factory=list)  # process: any of; move: destination
    one: bool = False  # the destination was named as one machine
    via: list[str] = field(default_factory=list)
    partners: list[str] = field(default_factory=list)  # base or mate; for a move: join them
    checks: list[tuple[list[str], list[str]]] = field(default_factory=list)  # (wps, on any of)
    lenient: bool = False  # "F1 from the left rack and F2 from the right rack": where they began


def pairwise(intent: Intent, where: str) -> list[Intent]:
    """'Move W1 and W2 to A and B respectively': W1 to A, W2 to B."""
    if not intent.machines and not intent.partners:
        return [intent]
    places = intent.machines or intent.partners
    if len(places) != len(intent.workpieces):
        raise InstructionError(
            f"'respectively' in {where} pairs {len(intent.workpieces)} workpieces with "
            f"{len(places)} places"
        )
    out: list[Intent] = []
    for wp, place in zip(intent.workpieces, places, strict=True):
        one = Intent(intent.op, [wp], where, intent.verb, via=intent.via, one=True)
        if intent.machines:
            one.machines = [place]
        else:
            one.partners = [place]
        out.append(one)
    return out
