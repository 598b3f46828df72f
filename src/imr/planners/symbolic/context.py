"""What the instruction has said so far, for pronouns and definite descriptions."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from imr.scene.vocabulary import OperationType


@dataclass
class Context:
    """What the instruction has said so far, for pronouns and definite descriptions."""

    mentioned: list[str] = field(default_factory=list)
    recent: list[str] = field(default_factory=list)  # the latest named first
    last: list[str] = field(default_factory=list)
    topic: list[str] | None = None
    gained: dict[str, set[OperationType]] = field(default_factory=dict)  # by earlier clauses
    #: the next clause's objects, for "before welding them, polish the plates"
    ahead: Callable[[], list[str] | None] | None = None

    #: in "once a spacer is finished", "a spacer" is any spacer
    generic: bool = False
    #: the machines named last, for "there"
    place: list[str] = field(default_factory=list)
    #: the clause's own objects while its places are read, for "onto its housing"
    owners: list[str] | None = None
    #: the bases or mates the clause names, for "mount a hinge on each panel"
    partners: list[str] = field(default_factory=list)

    def later(self) -> list[str]:
        return (self.ahead() if self.ahead else None) or []

    def mention(self, ids: list[str]) -> None:
        self.mentioned += [i for i in ids if i not in self.mentioned]
        self.recent = [*ids, *(i for i in self.recent if i not in ids)]
        self.last = list(ids)
