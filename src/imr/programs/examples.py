"""Moved to `imr.program_examples` (tree synthesis uses them too, and sits below the
programs); this module keeps the old import path working."""

from imr.program_examples import (
    ProgramExample,
    bundled_examples_dir,
    load_example,
    load_examples,
)

__all__ = ["ProgramExample", "bundled_examples_dir", "load_example", "load_examples"]
