"""The paraphrase tier: instructions written by people who never saw the planner's code,
each with its authored end state (a goal spec), graded as success, refusal or WRONG.

`imr bench --tier paraphrase [--batch batch-1]` runs it; see `data/paraphrase/README.md`
for how the batches were written and why a WRONG plan counts far worse than a refusal.
"""

from imr.bench.paraphrase.dataset import (
    ParaphraseBatch,
    ParaphraseTask,
    batch_names,
    load_batch,
)
from imr.bench.paraphrase.grade import Outcome, end_state_problems
from imr.bench.paraphrase.runner import ParaphraseRecord, run_paraphrase, summarize

__all__ = [
    "Outcome",
    "ParaphraseBatch",
    "ParaphraseRecord",
    "ParaphraseTask",
    "batch_names",
    "end_state_problems",
    "load_batch",
    "run_paraphrase",
    "summarize",
]
