"""Atomic output: a result file is either complete or absent, never half-written."""

from __future__ import annotations

import contextlib
import json
import os
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

__all__ = [
    "atomic_write",
    "check_folder_writable",
    "check_writable",
    "native_stderr_silenced",
    "write_json",
]


#: Bytes that atomic_write's temporary file adds to an output's name (".", ".", 8, ".tmp").
TEMPORARY_EXTRA = 14


def check_writable(path: str | Path) -> Path:
    """Return ``path`` if a file can be written there (atomically), else raise ``ValueError``.

    The folder must exist and take a new file: a temporary file is created in it and
    removed, since permission bits alone do not tell (``/proc``, a read-only mount, root).
    An existing ``path`` must be a regular file (a rename would replace a device or a link
    target such as ``/dev/null``).
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ValueError(f"output '{path}': folder '{folder}' does not exist")
    # atomic_write's temporary name is ".<name>.<8 random>.tmp": it must fit the folder's
    # limit on a name's length too.
    try:
        limit = os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        limit = 255
    if len(path.name.encode()) > limit - TEMPORARY_EXTRA:
        raise ValueError(f"output '{path.name[:40]}...': the name has {len(path.name.encode())} "
                         f"bytes; at most {limit - TEMPORARY_EXTRA} in this folder")
    if path.is_dir():
        raise ValueError(f"output '{path}' is a folder, not a file")
    if path.exists() and not path.is_file():
        raise ValueError(f"output '{path}' exists and is not a regular file")
    check_folder_writable(folder, f"output '{path}': folder '{folder}'")
    return path


def check_folder_writable(folder: str | Path, what: str | None = None) -> Path:
    """Return ``folder`` if a new file can be created in it, else raise ``ValueError``."""
    folder = Path(folder)
    what = what or f"folder '{folder}'"
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"{what} is not writable")
    try:
        fd, probe = tempfile.mkstemp(prefix=".motorider-probe.", dir=folder)
    except OSError as exc:
        raise ValueError(f"{what} is not writable ({exc.strerror or exc})") from None
    os.close(fd)
    Path(probe).unlink(missing_ok=True)
    return folder


@contextlib.contextmanager
def native_stderr_silenced() -> Iterator[None]:
    """Send file descriptor 2 to ``/dev/null`` while the block runs: native libraries
    (urdfdom, TinyXML) print parse errors there that Python cannot catch; the caller
    reports the failure in its own one line."""
    sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # no fd 2: nothing to silence
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
        yield
    finally:
        sys.stderr.flush()
        os.dup2(saved, 2)
        os.close(saved)


def atomic_write(path: str | Path, write: Callable[[IO[bytes]], None]) -> None:
    """Call ``write(file)`` on a temporary file beside ``path``, then rename it into place."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        # mkstemp creates 0600; give the file the permissions a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json(path: str | Path, obj: Any) -> None:
    """Write ``obj`` as indented JSON, atomically."""
    data = json.dumps(obj, indent=1, allow_nan=False).encode("utf-8") + b"\n"
    atomic_write(path, lambda fh: fh.write(data))
