"""An intent: one operation asked for, on some workpieces, with what is said about
machines. The symbolic planner's resolver and the goal compiler make them; the router
turns them into operations."""

from __future__ import annotations

from dataclasses import dataclass, field

from imr.scene.vocabulary import OperationType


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
    lenient: bool = False  # "P1 from the top shelf and P2 from the lower one": where they began
