"""`lamma-o`: LaMMA-P's planning (see `lamma_s`) with imr's program generation under the
operation process tree (the "llm" generator), the paper's LaMMA-O."""

from __future__ import annotations

from imr.bench.methods.lamma_s import LammaP

LAMMA_O = LammaP(name="lamma-o", generator="llm")
