"""Benchmark methods by name. A new method is one new file and one line here."""

from __future__ import annotations

from collections.abc import Callable

from imr.bench.methods.base import BenchMethod, MethodRun
from imr.bench.methods.oracle import OracleMethod
from imr.bench.methods.pipelines import IMR, IMR_CPSAT, SYMBOLIC
from imr.errors import UnknownNameError

METHODS: dict[str, Callable[[], BenchMethod]] = {
    "imr": lambda: IMR,
    "imr-cpsat": lambda: IMR_CPSAT,
    "symbolic": lambda: SYMBOLIC,
    "oracle": OracleMethod,
}


def get_method(name: str) -> BenchMethod:
    if name not in METHODS:
        raise UnknownNameError("benchmark method", name, METHODS)
    return METHODS[name]()


__all__ = ["METHODS", "BenchMethod", "MethodRun", "get_method"]
