"""`imr serve`: the cell in the browser (see `imr.serve.app`)."""

from imr.serve.app import create_app
from imr.serve.jobs import JobManager

__all__ = ["JobManager", "create_app"]
