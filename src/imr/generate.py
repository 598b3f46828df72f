"""Moved to `imr.examples.generate`; this module keeps the old import path working for one
release (new code imports `imr.examples.generate`)."""

from imr.examples.generate import (
    LineSpec,
    generate_line,
    line_with_operations,
)

__all__ = [
    "LineSpec",
    "generate_line",
    "line_with_operations",
]
