"""Every file the command line reads or writes, in one place: a bad path, a permission, a
full disk or a file that is not text becomes one line naming the path and what to do
(`FileProblem`, a user's mistake, exit code 1), never a traceback.

Outputs are written to a temporary name beside their place and renamed over it, so a
failure half-way leaves the old file or none, never a half-written one that looks whole.
"""

from __future__ import annotations

import contextlib
import errno
import os
from collections.abc import Callable
from pathlib import Path

from imr.errors import UserError

_ADVICE = {
    errno.ENOENT: "no such file or folder",
    errno.EACCES: "permission denied: choose a place you may write to",
    errno.EPERM: "not permitted: choose a place you may write to",
    errno.EROFS: "the file system is read-only: choose another place",
    errno.ENOTDIR: "a part of the path is a file, not a folder",
    errno.EISDIR: "it is a folder; give a file",
    errno.EEXIST: "it exists and is not a folder; give a folder",
    errno.ENOSPC: "no space left on the device: free some or write elsewhere",
    errno.EDQUOT: "over the disk quota: free some space or write elsewhere",
    errno.ENAMETOOLONG: "the name is too long",
}


class FileProblem(UserError):
    """A file or folder could not be read or written; the message says which and why."""


def describe(exc: OSError, path: str | os.PathLike[str] | None = None, doing: str = "") -> str:
    """One line for an OS error: the path, what was being done, and what to do."""
    where = path if path is not None else exc.filename
    reason = _ADVICE.get(exc.errno or -1) or (exc.strerror or str(exc)).lower()
    what = f"cannot {doing}: " if doing else ""
    return f"{where}: {what}{reason}" if where not in (None, "") else f"{what}{reason}"


def read_text(path: str | os.PathLike[str], what: str = "file") -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise FileProblem(f"{path}: not a text file (UTF-8 expected for a {what})") from None
    except OSError as exc:
        raise FileProblem(describe(exc, path, f"read the {what}")) from None


def folder(path: str | os.PathLike[str], what: str = "output folder") -> Path:
    """The folder `path`, made if missing; one clear line if it cannot be."""
    if str(path).strip() == "":
        raise FileProblem(f"the {what} is an empty name: give a folder")
    out = Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise FileProblem(f"{out}: it exists and is not a folder; give a folder") from None
    except RuntimeError:  # a loop of symbolic links
        raise FileProblem(f"{out}: a loop of symbolic links; give a folder") from None
    except OSError as exc:
        raise FileProblem(describe(exc, out, f"make the {what}")) from None
    return out


def _place(path: str | os.PathLike[str]) -> tuple[Path, bool]:
    """Where to write, and whether by a rename: a regular file (or a new one) is replaced
    whole; a device, a pipe or a terminal (/dev/null, /dev/full, a FIFO) is written to as
    it is, never replaced; a symbolic link is followed to the file it names."""
    if str(path).strip() == "":
        raise FileProblem("the output file is an empty name: give a file")
    target = Path(path)
    try:
        if target.is_symlink():
            target = target.resolve(strict=False)
        if target.is_dir():
            raise FileProblem(f"{target}: it is a folder; give a file")
        special = target.exists() and not target.is_file()
    except RuntimeError:  # a loop of symbolic links
        raise FileProblem(f"{path}: a loop of symbolic links; give a file") from None
    except OSError as exc:
        raise FileProblem(describe(exc, path, "write")) from None
    return target, not special


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write `text` to `path` whole or not at all (a temporary name, then a rename)."""
    return write_bytes(path, text.encode("utf-8"))


def write_with(path: str | os.PathLike[str], write: Callable[[Path], object]) -> Path:
    """`write(temporary_path)` (a figure's savefig, say), then the rename into place."""
    target, whole = _place(path)
    if not whole:
        try:
            write(target)
        except OSError as exc:
            raise FileProblem(describe(exc, target, "write")) from None
        return Path(path)
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp{target.suffix}")
    try:
        write(temporary)
        os.replace(temporary, target)
    except OSError as exc:
        _discard(temporary)
        raise FileProblem(describe(exc, target, "write")) from None
    return target


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    target, whole = _place(path)
    if not whole:
        try:
            with target.open("wb") as f:
                f.write(data)
        except OSError as exc:
            raise FileProblem(describe(exc, target, "write")) from None
        return Path(path)
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    try:
        temporary.write_bytes(data)
        os.replace(temporary, target)
    except OSError as exc:
        _discard(temporary)
        raise FileProblem(describe(exc, target, "write")) from None
    return Path(path)


def _discard(path: Path) -> None:
    with contextlib.suppress(OSError):
        path.unlink(missing_ok=True)
