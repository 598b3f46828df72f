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


class ResponseCache:
    def __init__(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        with self._connect() as db:
            db.execute("CREATE TABLE IF NOT EXISTS answers (key TEXT PRIMARY KEY, text TEXT)")

    def _connect(self) -> sqlite3.Connection:
        return sqlite3.connect(self.path, timeout=30)

    def get(self, parts: dict[str, Any]) -> str | None:
        with self._connect() as db:
            row = db.execute(
                "SELECT text FROM answers WHERE key = ?", (cache_key(parts),)
            ).fetchone()
        return None if row is None else str(row[0])

    def put(self, parts: dict[str, Any], text: str) -> None:
        with self._connect() as db:
            db.execute(
                "INSERT OR REPLACE INTO answers (key, text) VALUES (?, ?)", (cache_key(parts), text)
            )
