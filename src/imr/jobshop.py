"""Moved to `imr.graph.jobshop`; this module keeps the old import path working for one
release (new code imports `imr.graph.jobshop`)."""

from imr.graph.jobshop import (
    FJSP_MACHINE,
    load_fjsp,
    load_jssp,
    parse_fjsp,
    parse_jssp,
)

__all__ = [
    "FJSP_MACHINE",
    "load_fjsp",
    "load_jssp",
    "parse_fjsp",
    "parse_jssp",
]
