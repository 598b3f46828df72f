"""A response cache on disk (SQLite), keyed by model, messages and parameters.

A rerun then costs nothing, and a benchmark run once online can be replayed offline.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
from pathlib import Path
from typing import Any


def cache_key(parts: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()


def _columns(db: sqlite3.Connection) -> set[str]:
    return {str(row[1]) for row in db.execute("PRAGMA table_info(answers)")}


class ResponseCache:
    def __init__(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        with self._connect() as db:
            db.execute(
                "CREATE TABLE IF NOT EXISTS answers (key TEXT PRIMARY KEY, text TEXT, finish TEXT)"
            )
            if "finish" not in _columns(db):  # caches written before finish reasons were kept
                try:
                    db.execute("ALTER TABLE answers ADD COLUMN finish TEXT")
                except sqlite3.OperationalError as exc:  # another process just added it
                    if "duplicate column" not in str(exc):
                        raise

    def _connect(self) -> sqlite3.Connection:
        return sqlite3.connect(self.path, timeout=30)

    def get(self, parts: dict[str, Any]) -> tuple[str, str | None] | None:
        """(text, finish reason) of the cached answer, or None."""
        with self._connect() as db:
            row = db.execute(
                "SELECT text, finish FROM answers WHERE key = ?", (cache_key(parts),)
            ).fetchone()
        return None if row is None else (str(row[0]), None if row[1] is None else str(row[1]))

    def put(self, parts: dict[str, Any], text: str, finish: str | None = None) -> None:
        with self._connect() as db:
            db.execute(
                "INSERT OR REPLACE INTO answers (key, text, finish) VALUES (?, ?, ?)",
                (cache_key(parts), text, finish),
            )
