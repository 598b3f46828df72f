"""The sandbox for untrusted robot programs: a static allow-list check, then a separate
process with CPU-time, memory and wall-clock limits."""

from imr.sandbox.runner import Limits, Warm, prestart, run_job, spare
from imr.sandbox.static import Violation, check_program

__all__ = ["Limits", "Violation", "Warm", "check_program", "prestart", "run_job", "spare"]
