"""Runs of the pipeline for the web app: each in a worker thread, with its progress per
stage, its files in a directory of the server's own (named by the job's random id, never
by anything in a request), and its failure as one line.

Threads suffice: the solver releases the interpreter while it searches, and programs run
in the sandbox's own process. `JobManager` keeps the latest jobs only, so a server left
running does not fill its disk.
"""

from __future__ import annotations

import secrets
import shutil
import tempfile
import threading
import traceback
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from imr.errors import ImrError, InputError
from imr.goals import GoalSpec
from imr.pipeline import STAGES, RunOptions, run
from imr.scene.models import Scene

#: The stages a page sees: the pipeline's, then writing the run's files and report.
JOB_STAGES = (*STAGES, "report")


@dataclass
class Job:
    id: str
    directory: Path
    state: str = "queued"  # queued, running, done, failed
    stages: dict[str, str] = field(default_factory=lambda: dict.fromkeys(JOB_STAGES, "waiting"))
    error: str | None = None
    summary: dict[str, Any] | None = None
    version: int = 0  # bumped at every change, for the event stream
    changed: threading.Condition = field(default_factory=threading.Condition)

    def to_json(self) -> dict[str, Any]:
        with self.changed:  # never half an update
            return self._json()

    def _json(self) -> dict[str, Any]:
        return {
            "job": self.id,
            "state": self.state,
            "stages": dict(self.stages),
            "error": self.error,
            "summary": self.summary,
            "report": f"/api/jobs/{self.id}/report",
            "download": f"/api/jobs/{self.id}/files.zip",
        }

    def update(self, **changes: Any) -> None:
        with self.changed:
            for key, value in changes.items():
                setattr(self, key, value)
            self.version += 1
            self.changed.notify_all()

    def stage(self, name: str, status: str) -> None:
        with self.changed:
            self.stages[name] = status
            self.version += 1
            self.changed.notify_all()

    @property
    def finished(self) -> bool:
        return self.state in ("done", "failed")


class JobManager:
    """At most `4 * workers` unfinished jobs (more are refused, so nobody can queue work
    without end), and the latest `keep` finished ones with their files."""

    def __init__(self, workers: int = 2, keep: int = 50, root: Path | None = None) -> None:
        self.pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="imr-job")
        self.root = root or Path(tempfile.mkdtemp(prefix="imr-serve-"))
        self.keep = keep
        self.backlog = 4 * workers
        self.jobs: OrderedDict[str, Job] = OrderedDict()
        self.lock = threading.Lock()
        self.closed = False

    def submit(self, scene: Scene, goals: GoalSpec, options: RunOptions) -> Job | None:
        """The new job, or None when too many are unfinished (or the server is closing)."""
        job_id = secrets.token_hex(8)
        job = Job(job_id, self.root / job_id)
        with self.lock:
            unfinished = sum(not j.finished for j in self.jobs.values())
            if self.closed or unfinished >= self.backlog:
                return None
            self.jobs[job_id] = job
            done = [k for k, j in self.jobs.items() if j.finished]
            for old in done[: max(0, len(self.jobs) - self.keep)]:  # only finished ones go
                shutil.rmtree(self.jobs.pop(old).directory, ignore_errors=True)
            self.pool.submit(self._run, job, scene, goals, options)
        return job

    def get(self, job_id: str) -> Job | None:
        with self.lock:
            return self.jobs.get(job_id)

    def close(self) -> None:
        """Cancel what has not started, wait for what runs, then remove every run's files."""
        with self.lock:
            self.closed = True
        try:
            self.pool.shutdown(wait=True, cancel_futures=True)
        finally:  # a second Ctrl-C while waiting still removes the files
            shutil.rmtree(self.root, ignore_errors=True)

    def _run(self, job: Job, scene: Scene, goals: GoalSpec, options: RunOptions) -> None:
        job.update(state="running")
        try:
            result = run(scene, "", _with_goals(options, goals), lambda s, e: _progress(job, s, e))
            if result.error is not None:
                job.stage(result.failed_stage or "plan", "failed")
            job.stage("report", "running")
            from imr.report.run_files import write_run  # matplotlib: loaded on first run

            write_run(result, job.directory)
            job.stage("report", "done")
            summary = result.summary()
            keep = (
                "ok",
                "goal",
                "reached",
                "missed",
                "makespan",
                "time_unit",
                "cycle_time_s",
                "stop",
            )
            error = _one_line(result.error) if result.error is not None else None
            if error is None and result.execution is not None and result.execution.error:
                error = f"program: {result.execution.error.sentence()}"
            job.update(
                state="done" if error is None else "failed",
                error=error,
                summary={k: summary.get(k) for k in keep},
            )
        except ImrError as exc:
            _failed(job, _one_line(exc))
        except Exception as exc:  # a bug: one line for the page, the trace for the log
            traceback.print_exc()
            _failed(job, f"internal error (please report): {_one_line(exc)}")


def _failed(job: Job, error: str) -> None:
    """The job failed: the stage it was in failed with it."""
    with job.changed:
        for stage, status in job.stages.items():
            if status == "running":
                job.stages[stage] = "failed"
    job.update(state="failed", error=error)


def _progress(job: Job, stage: str, event: str) -> None:
    job.stage(stage, "running" if event == "start" else "done")


def _with_goals(options: RunOptions, goals: GoalSpec) -> RunOptions:
    return replace(options, goals=goals, goals_source="the goals of the page")


def _one_line(error: BaseException) -> str:
    if isinstance(error, InputError):
        return "; ".join(error.lines())
    return " ".join(str(error).split())
