"""What the tolerant reader finds: one `Piece` per stretch of a sentence between breaks
("polish W1, then W2 to the bin" has two), and the `Evidence` of the whole instruction."""

from __future__ import annotations

from dataclasses import dataclass, field

from imr.scene.vocabulary import OperationType


@dataclass
class Piece:
    """What one piece of a sentence says."""

    parts: list[str] = field(default_factory=list)
    excluded: list[str] = field(default_factory=list)
    processes: list[OperationType] = field(default_factory=list)
    forbidden: list[OperationType] = field(default_factory=list)
    dests: list[list[str]] = field(default_factory=list)  # each: the machines it may mean
    keep: bool = False  # a keeping word: its parts stay out of the job
    by_id: list[str] = field(default_factory=list)  # parts named by their id
    unsure: list[OperationType] = field(default_factory=list)  # from words of two meanings
    pronoun: bool = False
    again: bool = False  # "likewise", "the same for ...": the last step's processes
    targets: list[str] = field(default_factory=list)  # bases parts go onto ("fits on the base")
    sites: dict[OperationType, str] = field(default_factory=dict)  # where a process must be
    except_done: bool = False  # "except those beveled before": those with the state


@dataclass
class Evidence:
    """What the whole instruction mentions: the cross-check of a strict reading."""

    named: set[str] = field(default_factory=set)  # workpieces named by id
    kept: set[str] = field(default_factory=set)  # workpieces kept out of the job
    processes: set[OperationType] = field(default_factory=set)
    forbidden: set[OperationType] = field(default_factory=set)
    dests: set[str] = field(default_factory=set)  # machines named by id as destinations
    #: processes asked of each workpiece (named by id, or by a pronoun for one so named)
    asked: dict[str, set[OperationType]] = field(default_factory=dict)


def acts(piece: Piece) -> bool:
    return bool(piece.processes or piece.forbidden or piece.dests or piece.keep)
