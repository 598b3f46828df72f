"""How ids appear in messages: quoted alternatives, and lists cut to a readable length."""

from __future__ import annotations


def names(ids: list[str]) -> str:
    """'A' or 'B': the machines a message offers as alternatives."""
    return " or ".join(f"'{i}'" for i in ids)


def listing(ids: list[str], limit: int = 12) -> str:
    """A, B and C, with the tail counted rather than shown past `limit`."""
    shown = ", ".join(ids[:limit])
    return shown + (f" and {len(ids) - limit} more" if len(ids) > limit else "")
