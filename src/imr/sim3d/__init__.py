"""The cell in 3D: real arm models check reach and collisions along the schedule.

An optional extra (`pip install 'imr-llm[sim3d]'`, PyBullet). The scene's positions,
heights and arm models become a kinematic cell (`imr.sim3d.cell`); inverse kinematics
checks that every point a robot must visit is within its arm's reach (`reach`); each
operation of the schedule becomes a joint-space motion over its time window (`motion`),
sampled in time for arm-arm and arm-machine contacts (`collisions`); keyframes render the
cell at chosen instants (`keyframes`). `check` runs the whole check on a run directory.

Only `geometry` and `arms` are importable without PyBullet: they map the scene to boxes,
points and base poses, so the mapping is testable everywhere.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from types import ModuleType

from imr.errors import UserError

EXTRA = "pip install 'imr-llm[sim3d]'"


class MissingExtraError(UserError):
    """The 3D check needs PyBullet, which the sim3d extra installs."""


def pybullet() -> ModuleType:
    """PyBullet, or a user error that says which extra installs it."""
    try:
        with quiet():
            import pybullet as pb
    except ImportError:
        raise MissingExtraError(
            f"the 3D cell needs PyBullet, which is not installed: {EXTRA}"
        ) from None
    return pb  # type: ignore[no-any-return]


@contextlib.contextmanager
def quiet() -> Iterator[None]:
    """Silence file descriptor 2 for a moment: PyBullet's C code prints its build time
    there, past sys.stderr, when it is imported."""
    sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # no real stdout (an embedding host): nothing to silence
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
            yield
            _flush_c_stdio()  # while fd 2 is still the null device
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _flush_c_stdio() -> None:
    """Flush C's stdio buffers, where a C extension's printf waits when stdout is a pipe."""
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):  # no C library to reach: the text may show, no harm
        pass


def available() -> bool:
    """PyBullet is installed (the sim3d extra)."""
    try:
        pybullet()
    except MissingExtraError:
        return False
    return True
